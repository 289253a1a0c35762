//! Branches of hunting cycles by pseudo-arclength continuation, against what they were not
//! built from:
//!
//! * a located fold against plain shooting on either side of it: above the fold two cycles
//!   (one stable, one unstable) whose amplitudes part like `√(V − V_f)` (the saddle-node normal
//!   form), below it none near the fold's;
//! * the branch's end at the Hopf point against the averaged amplitude law
//!   (`r = −σ(V − V_c)/a` for Shen–Hedrick–Elkins, derived without integration);
//! * the fold found from both ends of the branch (from the small cycle near the Hopf point and
//!   from the large cycle at the top speed) and by the study's ramp-downs, which must decay below
//!   it within the lag their rate causes.

use hunting::branch::{Branch, BranchEnd, BranchSettings, GrazedLimit, continue_branch};
use hunting::cycles::shooting_options;
use hunting::{
    Cycle, Flange, HopfPoint, HuntingVehicle, NonlinearVehicle, Nonlinearity, hopf_point, linear_critical_speed,
    shoot_cycle, study,
};
use std::f64::consts::PI;
use std::path::Path;

const FLANGE: Flange = Flange { clearance: 0.0075, stiffness: 1.0e7 };

fn model(file: &str, flange: Option<Flange>) -> NonlinearVehicle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    let v = raildyn::Vehicle::from_file(&path).unwrap();
    let law = hunting::CreepLaw::ShenHedrickElkins;
    NonlinearVehicle::new(&v, Nonlinearity { creep_law: law, friction_coefficient: 0.3, flange }).unwrap()
}

/// `V_c`, `ω` and the Hopf analysis (without the flange, as the study makes it).
fn hopf(file: &str) -> (f64, f64, HopfPoint) {
    let smooth = model(file, None);
    let (vc, w) = linear_critical_speed(&smooth, 1.0, 1000.0).unwrap().unwrap();
    (vc, w, hopf_point(&smooth, vc, w, 0).unwrap())
}

/// The cycle at `speed` shot from the averaged prediction.
fn small_cycle(m: &NonlinearVehicle, h: &HopfPoint, w: f64, speed: f64) -> Cycle {
    let r = h.predicted_amplitude(speed).unwrap();
    shoot_cycle(m, &h.cycle_state(r, 0.0), 2.0 * PI / w, speed, 0, &shooting_options()).unwrap()
}

/// Continuation settings; the state's arclength weight is the size a cycle of 1 cm would have.
fn settings(start: &Cycle, speed_range: (f64, f64), max_points: usize) -> BranchSettings {
    BranchSettings {
        speed_range,
        max_speed_step: (speed_range.1 - speed_range.0) / 12.0,
        min_state_amplitude: 0.0,
        state_scale: start.orbit.initial_state.amax() * 0.01 / start.amplitude,
        period_scale: start.period,
        max_points,
        reference_axle: 0,
        shooting: shooting_options(),
    }
}

/// The flexible bogie with flange, from the small unstable cycle below its subcritical Hopf
/// point down to (and a few points past) the fold.
fn bogie_branch_through_the_fold() -> (NonlinearVehicle, f64, HopfPoint, Branch) {
    let (vc, w, h) = hopf("flexible-bogie.toml");
    assert_eq!(h.kind, hunting::HopfType::Subcritical);
    let m = model("flexible-bogie.toml", Some(FLANGE));
    let start = small_cycle(&m, &h, w, vc - 0.01);
    let branch = continue_branch(&m, &start, false, &settings(&start, (55.0, 100.0), 24), "Hopf").unwrap();
    (m, vc, h, branch)
}

#[test]
fn fold_located_by_continuation_has_two_cycles_above_it_and_none_below() {
    let (m, _, _, branch) = bogie_branch_through_the_fold();
    assert_eq!(branch.folds.len(), 1, "{} points, ended: {}", branch.points.len(), branch.end);
    let fold = &branch.folds[0];
    assert!(fold.refined);
    let vf = fold.point.speed;
    // The unstable branch from the Hopf point turns stable at the fold.
    let (before, after) = (&branch.points[fold.after], &branch.points[fold.after + 1]);
    assert!(!branch.points[0].stable && !before.stable && after.stable, "{before:?} {after:?}");
    assert!(before.speed > vf && after.speed > vf, "the fold is the branch's lowest speed");
    let options = shooting_options();
    // Above: the cycles shot from the points either side of the fold stay distinct.
    let split = |delta: f64| {
        let speed = vf + delta;
        let unstable = shoot_cycle(&m, &before.initial_state, before.period, speed, 0, &options).unwrap();
        let stable = shoot_cycle(&m, &after.initial_state, after.period, speed, 0, &options).unwrap();
        assert!(!unstable.stable && stable.stable, "V = {speed}");
        assert!(stable.amplitude > fold.point.amplitude && fold.point.amplitude > unstable.amplitude, "V = {speed}");
        stable.amplitude - unstable.amplitude
    };
    let (near, far) = (split(0.004), split(0.016));
    // A saddle-node: the amplitudes part as √(V − V_f), so 4× the distance doubles the split.
    assert!((far / near / 2.0 - 1.0).abs() < 0.1, "split {near} at 0.004, {far} at 0.016");
    // Below: no cycle near the fold's.
    for delta in [0.004, 0.016] {
        let below = shoot_cycle(&m, &fold.point.initial_state, fold.point.period, vf - delta, 0, &options);
        if let Ok(c) = below {
            assert!(
                (c.amplitude / fold.point.amplitude - 1.0).abs() > 0.1,
                "a cycle of amplitude {} at V_f − {delta}",
                c.amplitude
            );
        }
    }
}

#[test]
fn branch_leaves_and_reaches_the_hopf_point_on_the_averaged_amplitude_law() {
    // Subcritical: the branch's first points below V_c.
    let (_, vc, h, branch) = bogie_branch_through_the_fold();
    for p in branch.points.iter().take_while(|p| vc - p.speed < 0.05) {
        let predicted = h.predicted_amplitude(p.speed).unwrap();
        assert!((p.amplitude / predicted - 1.0).abs() < 0.05, "V = {}: {} vs {predicted}", p.speed, p.amplitude);
    }
    // Supercritical: continued down from a larger cycle, the wheelset's branch ends at V_c.
    let (vc, w, h) = hopf("hunting-wheelset.toml");
    let m = model("hunting-wheelset.toml", None);
    let start = small_cycle(&m, &h, w, vc + 0.5);
    let mut s = settings(&start, (0.5 * vc, 1.3 * vc), 200);
    s.min_state_amplitude = 0.02 * start.orbit.initial_state.amax();
    let branch = continue_branch(&m, &start, false, &s, "start").unwrap();
    assert_eq!(branch.end, BranchEnd::HopfPoint);
    assert!(branch.folds.is_empty());
    let near: Vec<_> = branch.points.iter().filter(|p| p.speed - vc < 0.05).collect();
    assert!(near.len() >= 2, "{} points near V_c", near.len());
    for p in near {
        assert!(p.stable && p.speed > vc);
        let predicted = h.predicted_amplitude(p.speed).unwrap();
        assert!((p.amplitude / predicted - 1.0).abs() < 0.05, "V = {}: {} vs {predicted}", p.speed, p.amplitude);
    }
}

#[test]
fn study_finds_the_fold_from_both_ends_and_the_ramp_downs_decay_below_it() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/flexible-bogie.toml");
    let table = "\n[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\nfriction_coefficient = 0.3\n\
                 flange_clearance = 0.0075\nflange_stiffness = 1.0e7\nramp_rate = 1.0\n\
                 speed_range = [65.0, 95.0]\nbranch_steps = 12\n";
    let text = std::fs::read_to_string(path).unwrap() + table;
    let s = study(&HuntingVehicle::from_toml_str(&text, "flexible-bogie.toml").unwrap()).unwrap();
    let nc = s.nonlinear_critical.as_ref().unwrap();
    let fold = nc.fold.as_ref().expect("a fold");
    // The same fold from the other end of the branch (from the Hopf point).
    let other = s.branches[1].folds.first().expect("the Hopf point's branch turns at the fold");
    assert!((other.point.speed - fold.point.speed).abs() < 1e-6, "{} vs {}", other.point.speed, fold.point.speed);
    assert!((other.point.amplitude / fold.point.amplitude - 1.0).abs() < 1e-4);
    // Ramps: below the fold, within the lag the rate causes, closer at half the rate.
    let decays: Vec<f64> = s.ramps.iter().map(|r| r.ramp.decay_speed.unwrap()).collect();
    for r in &s.ramps {
        assert_eq!(r.agrees, Some(true), "{:?} vs expected {:?}", r.ramp.decay_speed, r.expected_decay_speed);
    }
    assert!(decays[0] < decays[1] && decays[1] < nc.speed, "{decays:?} vs the fold at {}", nc.speed);
}

/// The hunting wheelset with a flange at δ = 2 mm, whose supercritical branch (cycles of
/// 0.73 mm at V_c + 0.02) grows into the flange within a few hundredths of a m/s. With the stiffer
/// flange the branch has a corner at the grazing sharper than the continuation's turning test
/// allows at any step (it stopped there, as the coach's branches did, before a step across a
/// grazing was exempted from it).
#[test]
fn a_grazing_of_the_flange_is_located_where_shooting_gives_an_amplitude_of_delta_and_the_branch_goes_past_it() {
    for stiffness in [1.0e7, 1.0e8] {
        grazing_of_the_wheelset_flange(stiffness);
    }
}

fn grazing_of_the_wheelset_flange(stiffness: f64) {
    let delta = 0.002;
    let (vc, w, h) = hopf("hunting-wheelset.toml");
    let m = model("hunting-wheelset.toml", Some(Flange { clearance: delta, stiffness }));
    let start = small_cycle(&m, &h, w, vc + 0.02);
    assert!(start.amplitude < 0.5 * delta, "{}", start.amplitude);
    let branch = continue_branch(&m, &start, true, &settings(&start, (0.5 * vc, 1.3 * vc), 200), "start").unwrap();
    assert_eq!(branch.end, BranchEnd::SpeedRange, "k_f = {stiffness}");
    // A symmetric cycle touches both flanges at once: +δ by its largest, −δ by its least y_w.
    assert_eq!(branch.grazings.len(), 2, "{:?}", branch.grazings);
    let g = &branch.grazings[0];
    assert!(branch.grazings.iter().all(|x| x.refined && x.axle == 0 && x.limit == GrazedLimit::Flange));
    assert!(branch.grazings.iter().all(|x| x.point.speed == g.point.speed));
    let touched: Vec<f64> = branch.grazings.iter().map(|x| x.touches).collect();
    assert!(touched.contains(&delta) && touched.contains(&-delta), "{touched:?}");
    // Shooting at the located speed from its cycle: the largest |y_w| is δ. Tolerance 1e-7 δ:
    // the shooting's and the amplitude's sampling accuracy (rtol 1e-10, a parabola through
    // eight samples per step), not the root finder's (1e-10 of the step in arclength).
    let options = shooting_options();
    let at = shoot_cycle(&m, &g.point.initial_state, g.point.period, g.point.speed, 0, &options).unwrap();
    assert!((at.amplitude / delta - 1.0).abs() < 1e-7, "{} vs δ = {delta}", at.amplitude);
    assert!((g.point.amplitude / delta - 1.0).abs() < 1e-7, "{}", g.point.amplitude);
    // Either side of it, shooting gives cycles inside and beyond the clearance.
    let side = |dv: f64| shoot_cycle(&m, &g.point.initial_state, g.point.period, g.point.speed + dv, 0, &options);
    assert!(side(-1e-4).unwrap().amplitude < delta && side(1e-4).unwrap().amplitude > delta);
    // The branch before it stays off the flange, after it runs into it, to the top of the range.
    let (before, after) = branch.points.split_at(g.after + 1);
    assert!(before.iter().all(|p| p.amplitude < delta && p.speed < g.point.speed));
    assert!(after.len() >= 5 && after.iter().all(|p| p.amplitude > delta && p.speed > g.point.speed));
    assert!(after.last().unwrap().speed > 1.2 * vc && after.iter().all(|p| p.stable));
}

/// The wheelset's study with the flange at 2 mm: the grazing is met by the branch from the top
/// speed (going down) and by the branch from the Hopf point (going up), and both locate the same
/// cycle; both branches are of the one mode's family.
#[test]
fn study_finds_the_grazing_from_both_ends_and_labels_the_branches_by_their_mode() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/hunting-wheelset.toml");
    let text = std::fs::read_to_string(path).unwrap().replace("flange_clearance = 0.0075", "flange_clearance = 0.002")
        + "report_speeds = [70.0]\n";
    assert!(text.contains("flange_clearance = 0.002"));
    let s = study(&HuntingVehicle::from_toml_str(&text, "hunting-wheelset.toml").unwrap()).unwrap();
    assert_eq!(s.linear_hopf.len(), 1, "a wheelset has one hunting mode");
    assert!((s.linear_hopf[0].speed / s.linear_critical_speed - 1.0).abs() < 1e-9);
    assert_eq!(s.branches.len(), 2);
    let grazing = |b: &Branch| b.grazings.iter().find(|g| g.maximum).expect("a grazing").point.clone();
    let (down, up) = (grazing(&s.branches[0]), grazing(&s.branches[1]));
    // Located from either side to 1e-10 of a step in arclength; the two agree far closer than
    // the speed step (45 m/s / 40) or the amplitude's sampling (1e-7 δ).
    assert!((down.speed - up.speed).abs() < 1e-6, "{} vs {}", down.speed, up.speed);
    assert!((down.amplitude / 0.002 - 1.0).abs() < 1e-7 && (up.amplitude / 0.002 - 1.0).abs() < 1e-7);
    for b in &s.branches {
        let family = b.family.as_ref().expect("labelled");
        assert_eq!(family.mode, Some(0), "{family:?}");
        assert!(family.assurance.is_some_and(|mac| mac > 0.99), "{family:?}");
    }
    // The reported cycle, on a branch, of that branch's family, and its own shape agrees.
    let f = s.report_families[0].as_ref().expect("a cycle at 70 m/s");
    assert!(f.on_branch && f.family.as_ref().unwrap().mode == Some(0), "{f:?}");
    assert_eq!(f.shape.as_ref().unwrap().mode, Some(0), "{f:?}");
}
