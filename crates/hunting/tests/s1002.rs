//! The S1002/60E1 wheelset (`vehicles/hunting-s1002-wheelset.toml`, nonlinear wheel–rail geometry
//! from the profile pair) near the fold of cycles where its hunting ends, the nonlinear critical
//! speed, checked against a method it was not built from: a ramp-down by time integration against
//! the decay speed predicted from the continued branch (the fold's saddle-node normal form, read
//! off the cycles and their Floquet multipliers, passed at the ramp's rate: Airy's law).
//!
//! Also against the profile crate's equivalent conicity (EN 15302), which the model never uses: the
//! cycle at the fold hunts at Klingel's frequency with λ_e at its amplitude (0.70, against the
//! centre's 0.11: the contact jump at 0.25 mm), and the fold lies where λ_e peaks.
//!
//! What the test found (15 Dec 2026): the motion does not die out at the linear rate σ(V_c − V)
//! from the fold on, as the study's expected decay speed assumed; it first passes the fold's
//! bottleneck, `ΔV_f = 2.3381·rate^{2/3}/|ac|^{1/3}` (1.36 m/s at 1 % of V_c per second, against the
//! 0.46 m/s the linear decay accounts for), which `hunting::study` now adds. The linear rate is
//! itself only an extrapolation here: at 46–48 m/s the equilibrium's spectral abscissa is about
//! −4.8/s, while σ(V_c − V) gives about −8/s; the test's tolerance includes that difference.
//!
//! The whole study of the file (from above V_c, 83 m/s, down) takes minutes; this test starts on
//! the stable branch of small cycles (0.4 mm, bounded by the contact jump) just above the fold,
//! at 48.3 m/s, so it takes seconds.

use hunting::branch::BranchPoint;
use hunting::branch::{BranchSettings, continue_branch};
use hunting::cycles::shooting_options;
use hunting::study::{fold_passage_lag, table_warnings};
use hunting::{HuntingVehicle, NonlinearVehicle, Nonlinearity, RampSettings, hopf_point, linear_critical_speed};
use hunting::{WheelRailGeometry, ramp_down, shoot_cycle};
use numeric::{Dopri5Options, SpeedDependentSystem};
use std::path::Path;

fn s1002() -> (HuntingVehicle, NonlinearVehicle) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/hunting-s1002-wheelset.toml");
    let file = HuntingVehicle::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let vehicle =
        NonlinearVehicle::with_geometry(&file.vehicle, file.nonlinear.nonlinearity.clone(), &file.nonlinear.geometry)
            .unwrap_or_else(|e| panic!("{e}"));
    (file, vehicle)
}

fn integrator() -> Dopri5Options {
    Dopri5Options { rtol: 1e-8, atol: 1e-11, max_steps: 20_000_000, ..Dopri5Options::default() }
}

#[test]
fn ramp_down_decays_where_the_folds_normal_form_says() {
    let (file, vehicle) = s1002();
    let upper = 100.0 * file.vehicle.reference_speed();
    let (vc, omega) = linear_critical_speed(&vehicle, upper * 1e-4, upper).unwrap().unwrap();
    let smooth = vehicle.with_nonlinearity(Nonlinearity { flange: None, ..file.nonlinear.nonlinearity.clone() });
    let sigma = hopf_point(&smooth, vc, omega, 0).unwrap().growth_rate_slope;
    let start_speed = 48.3;
    let rate = 0.01 * vc; // the study's default
    let settings = |rate: f64| RampSettings {
        start_speed,
        end_speed: 40.0,
        rate,
        initial_amplitude: 5e-4,
        settle_time: 40.0 * 2.0 * std::f64::consts::PI / omega,
        reference_axle: 0,
        integrator: integrator(),
        history_stride: 1000,
        stop_when_decayed: true,
    };
    let ramps = [ramp_down(&vehicle, &settings(rate)).unwrap(), ramp_down(&vehicle, &settings(rate / 2.0)).unwrap()];
    // The branch through the fold, continued from the settled motion's cycle.
    let options = shooting_options();
    let (settled, period) = (&ramps[0].settled_state, ramps[0].settled_period.unwrap());
    let start = shoot_cycle(&vehicle, settled, period, start_speed, 0, &options).unwrap();
    assert!(start.stable, "the cycle at {start_speed} m/s: {start:?}");
    let scale = start.orbit.initial_state.amax();
    let branch_settings = BranchSettings {
        speed_range: (47.0, 48.6),
        max_speed_step: 0.1,
        min_state_amplitude: 1e-2 * scale,
        state_scale: scale,
        period_scale: start.period,
        max_points: 200,
        reference_axle: 0,
        shooting: options.clone(),
    };
    let branch = continue_branch(&vehicle, &start, false, &branch_settings, "48.3 m/s").unwrap();
    let fold = branch.folds.first().expect("the branch turns at a fold");
    assert!(fold.refined && (fold.point.max_multiplier - 1.0).abs() < 1e-6, "{fold:?}");
    let (before, after) = (&branch.points[fold.after], &branch.points[fold.after + 1]);
    assert!(before.stable && !after.stable, "stable above the fold, unstable after it");
    assert!(
        ramps[0].settled_amplitude > fold.point.amplitude && ramps[0].settled_amplitude < 2.0 * fold.point.amplitude
    );
    // The normal form's own small parameter: the passage's amplitude scale over the fold's,
    // ε = u_s/A_f with u_s = rate^{1/3}|ac|^{1/3}/|c|; c from the multiplier next to the fold.
    let u = before.amplitude - fold.point.amplitude;
    let c = (before.max_multiplier.ln() / (2.0 * u * before.period)).abs();
    for (ramp, r) in ramps.iter().zip([rate, rate / 2.0]) {
        let decay = ramp.decay_speed.expect("the motion decays");
        let passage = fold_passage_lag(&branch, fold, r).expect("a normal form");
        let ac_cbrt = 2.338107410459767 * r.powf(2.0 / 3.0) / passage;
        let epsilon = r.cbrt() * ac_cbrt / c / fold.point.amplitude;
        // Then the linear decay from the fold's amplitude to the threshold, as the study has it
        // (σ(V_c − V)), and by the equilibrium's own spectral abscissa at that speed.
        let log = (fold.point.amplitude / ramp.threshold).ln();
        let from = |v: f64| vc - ((vc - v).powi(2) + 2.0 * log * r / sigma).sqrt();
        let expected = from(fold.point.speed - passage);
        let without_passage = from(fold.point.speed);
        let abscissa = numeric::eigenvalues(&vehicle.linear_system().state_matrix(expected)).unwrap()[0].re;
        let tail_by_eigenvalue = r * log / -abscissa;
        let tail_by_sigma = fold.point.speed - passage - expected;
        let tolerance = epsilon * passage + (tail_by_eigenvalue - tail_by_sigma).abs();
        eprintln!(
            "rate {r}: decayed at {decay}, expected {expected} (passage {passage}, ε {epsilon}, tail {tail_by_sigma} \
             by σ, {tail_by_eigenvalue} by the spectral abscissa {abscissa}), without the passage {without_passage}; \
             tolerance {tolerance}"
        );
        assert!(epsilon < 0.3, "the normal form holds: ε = {epsilon}");
        assert!((decay - expected).abs() <= tolerance, "decayed at {decay}, expected {expected} ± {tolerance}");
        // The linear decay alone (the study's criterion before) does not account for the lag.
        assert!((decay - without_passage).abs() > 2.0 * tolerance, "{decay} vs {without_passage}");
    }
    // The cycle's frequency at the fold against Klingel's kinematic frequency V/(2π)·√(λ_e/(r₀l))
    // with the profile crate's equivalent conicity (EN 15302, Method 1) at the cycle's amplitude.
    let symbol = |name: &str| file.vehicle.symbols().into_iter().find(|(s, _)| s == name).unwrap().1;
    let (r0, l) = (symbol("r0"), symbol("l"));
    let WheelRailGeometry::Profiles(table) = vehicle.geometry() else { panic!("profiles expected") };
    let mm = table.mm_per_unit;
    let points: Vec<(f64, f64)> = table.delta_r_table().map(|(y, d)| (y * mm, d * mm)).collect();
    let delta_r = profile::DeltaR::from_points(&points).unwrap();
    let conicity = profile::EquivalentConicity::new(&delta_r).unwrap();
    let klingel = |v: f64, lambda: f64| v / (2.0 * std::f64::consts::PI) * (lambda / (r0 * l)).sqrt();
    let at_fold = conicity.at(fold.point.amplitude * mm);
    let (lambda, regression) = (at_fold.klingel.unwrap(), at_fold.regression.unwrap());
    let frequency = 1.0 / fold.point.period;
    let predicted = klingel(fold.point.speed, lambda);
    // Klingel's frequency neglects inertia and suspension: at V_c the linear model's own frequency
    // departs from it (with λ = ½Δr′(0), the centre's conicity) by `dynamic`; the tolerance adds the
    // two methods' spread of λ_e at this amplitude (f ∝ √λ).
    let centre = conicity.at(0.02).klingel.unwrap();
    let dynamic = ((omega / (2.0 * std::f64::consts::PI)) / klingel(vc, centre) - 1.0).abs();
    let tolerance = dynamic + 0.5 * (regression / lambda - 1.0).abs();
    eprintln!(
        "fold at {} m/s, {} mm: {frequency} Hz; Klingel with λ_e = {lambda} (regression {regression}): {predicted} Hz, \
         with the centre's {centre}: {} Hz; tolerance {tolerance} (dynamic {dynamic})",
        fold.point.speed,
        fold.point.amplitude * mm,
        klingel(fold.point.speed, centre)
    );
    assert!((frequency / predicted - 1.0).abs() <= tolerance, "{frequency} Hz vs Klingel's {predicted} ± {tolerance}");
    assert!((frequency / klingel(fold.point.speed, centre) - 1.0).abs() > 10.0 * tolerance);
    // The fold lies where the equivalent conicity peaks (the describing-function picture: the
    // quasi-linear critical speed is lowest where λ_e is largest).
    let peak = (0..=200)
        .map(|k| 0.2 + 0.002 * k as f64)
        .max_by(|a, b| conicity.at(*a).klingel.unwrap_or(0.0).total_cmp(&conicity.at(*b).klingel.unwrap_or(0.0)))
        .unwrap();
    let apart = (fold.point.amplitude * mm / peak - 1.0).abs();
    assert!(apart <= tolerance, "the fold at {} mm, λ_e's peak at {peak} mm", fold.point.amplitude * mm);
    // Halving the rate shrinks the lag behind the fold, by about 2^{2/3} (the passage's law).
    let lags: Vec<f64> = ramps.iter().map(|r| fold.point.speed - r.decay_speed.unwrap()).collect();
    let ratio = lags[0] / lags[1];
    assert!(ratio > 1.4 && ratio < 2.0, "lags {lags:?}: ratio {ratio}");
}

#[test]
fn a_cycle_beyond_the_geometry_table_is_warned_of() {
    let (file, vehicle) = s1002();
    let WheelRailGeometry::Profiles(table) = vehicle.geometry() else { panic!("profiles expected") };
    let inside = BranchPoint {
        speed: 90.0,
        amplitude: 0.9 * table.range,
        period: 0.08,
        stable: true,
        max_multiplier: 0.5,
        residual: 0.0,
        trivial_defect: 0.0,
        initial_state: vec![0.0; 4],
    };
    let outside = BranchPoint { amplitude: 1.03 * table.range, speed: 100.0, ..inside.clone() };
    let branch = hunting::branch::Branch {
        origin: "the large-amplitude cycle at the top speed".into(),
        points: vec![outside.clone(), inside.clone()],
        folds: Vec::new(),
        grazings: Vec::new(),
        end: hunting::branch::BranchEnd::SpeedRange,
        family: None,
    };
    assert!(table_warnings(&vehicle, &[], &inside, &[]).is_empty());
    let warnings = table_warnings(&vehicle, std::slice::from_ref(&branch), &outside, &[(95.0, Ok(inside))]);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0].starts_with(
            "the cycle at the top speed: 1 of 1 cycles leave the ±8.000 mm geometry table (up to 8.240 mm, at V = 100.00)"
        ),
        "{warnings:?}"
    );
    assert!(
        warnings[1].starts_with("the branch from the large-amplitude cycle at the top speed: 1 of 2 cycles"),
        "{warnings:?}"
    );
    // The linear geometry has no table to leave.
    let linear = NonlinearVehicle::new(&file.vehicle, file.nonlinear.nonlinearity.clone()).unwrap();
    assert!(table_warnings(&linear, &[branch], &outside, &[]).is_empty());
}
