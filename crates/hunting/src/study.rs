//! The whole hunting study of one vehicle file, as `cargo xtask hunting` reports it.
//!
//! 1. The linear critical speed `V_c` and frequency from raildyn's linear system (eigenvalue
//!    scan on `[10⁻⁴, 1] × 100 V₀`, as `analyze` does for the assembled vehicles).
//! 2. The Hopf type at `V_c` from the creep law's leading term ([`crate::hopf`]), without flange.
//! 3. The large-amplitude cycle at the top of the speed range: settle by simulation from a
//!    displaced wheelset ([`crate::ramp`]), then shoot from the settled state.
//! 4. Branches by pseudo-arclength continuation ([`crate::branch`]), through folds: from that
//!    cycle down in speed, and from a small cycle near the Hopf point (shot from the averaged
//!    amplitude) away from it. The nonlinear critical speed is the lowest speed at which a
//!    stable cycle of the large-amplitude branch exists: the located fold of cycles where the
//!    stable branch turns, or `V_c` where it shrinks into a supercritical Hopf point with no fold
//!    below.
//!    Every branch and reported cycle is labelled by the family (linear mode) it belongs to, and
//!    every further Hopf point of the equilibrium in the range (another mode crossing into
//!    instability, [`crate::families`]) starts a branch of its own in the same way, unless a
//!    traced branch is already of its family.
//! 5. Ramp-downs at the file's rate (default [`DEFAULT_RAMP_FRACTION`] × `V_c` per second) and half
//!    of it, from the top of the range, the independent second method. The speed where the
//!    motion decays lags the nonlinear critical speed `V_nl`; once the cycle is gone the motion
//!    decays at the equilibrium's own rate, its spectral abscissa `α(V)` (the least-damped
//!    eigenvalue's real part, `≈ σ(V − V_c)` near `V_c`), so from amplitude `A` at `V_nl` it falls
//!    below the threshold `θ` at the `V_d` with `∫_{V_d}^{V_nl} −α dV = ln(A/θ)·rate` (the
//!    *expected decay speed*, [`linear_decay_speed`]; with `α = σ(V − V_c)` it is
//!    `(V_c − V_d)² = (V_c − V_nl)² + 2 ln(A/θ)·rate/σ`). `A` is the fold's amplitude; at a supercritical Hopf point, where the cycle
//!    shrinks to nothing, the motion lags it and follows it only while its relaxation rate
//!    `σ(V − V_c)` exceeds the relative rate of change, so `A` is the cycle's amplitude at
//!    `V_c + √(rate/σ)`. At a fold the cycle does not vanish at `V_nl`: the motion first passes
//!    the fold's bottleneck, and `V_nl` in the formula is replaced by `V_nl − ΔV_f` with the
//!    passage lag of the saddle-node normal form `u̇ = a(V − V_nl) + c u²` (`u` the amplitude less
//!    the fold's, `V = V_nl − rate·t`): `u = (a·rate)^{1/3} c^{−2/3} φ′/φ` with `φ` Airy's function
//!    of the scaled time, which diverges at its first zero, so `ΔV_f = 2.3381·rate^{2/3}/|ac|^{1/3}`.
//!    `c` and `a` come from the branch on both sides of the fold ([`fold_passage_lag`]): a cycle at
//!    `u` has the critical multiplier `μ = exp(2cuT)` and lies at `V − V_nl = −c u²/a`. Agreement:
//!    `V_d` lies within 1.5 times the lag `V_nl − V_d,expected` of its expected value, and below
//!    `V_nl`.

use crate::branch::{Branch, BranchEnd, BranchPoint, BranchSettings, Fold, continue_branch, lowest_stable_speed};
use crate::creep::CreepLaw;
use crate::cycles::{
    EnergyBalance, GAUSS_NODES, GAUSS_WEIGHTS, axle_history, energy_balance, shoot_cycle, shooting_options,
};
use crate::families::{Family, LinearHopf, family_of, fundamental_harmonic, linear_hopf_points};
use crate::file::HuntingVehicle;
use crate::hopf::{HopfPoint, HopfType, hopf_point};
use crate::model::{NonlinearVehicle, linear_critical_speed};
use crate::ramp::{RampDown, RampSettings, ramp_down};
use numeric::{Dopri5Options, SpeedDependentSystem};

/// A report cycle, the branch it was shot from and the point it was shot from, or why there is none.
type ShotCycle = Result<(BranchPoint, usize, bool), String>;

/// The family of a report cycle.
#[derive(Clone, Debug)]
pub struct ReportFamily {
    /// The branch whose nearest point it was shot from.
    pub branch: usize,
    /// Its stability is that point's (else the shooting left the branch for another cycle).
    pub on_branch: bool,
    /// The family: the branch's (by continuity along it) when `on_branch`, else `None` (unknown).
    pub family: Option<Family>,
    /// The family its own shape gives (the MAC of its fundamental harmonic): a check, less
    /// telling at large amplitude, where the cycle is far from any linear mode's shape.
    pub shape: Option<Family>,
}

/// Default ramp rate as a fraction of `V_c` per second.
pub const DEFAULT_RAMP_FRACTION: f64 = 0.01;

/// Speed steps of a branch over the speed range, unless the file says otherwise.
pub const BRANCH_STEPS: usize = 40;

/// Hopf points above `V_c` from which a branch is started (each costs a branch).
pub const MAX_FURTHER_HOPF_BRANCHES: usize = 2;

/// The nonlinear critical speed and how it was found.
#[derive(Clone, Debug)]
pub struct NonlinearCritical {
    /// The speed (a fold of cycles, or `V_c`).
    pub speed: f64,
    /// The fold it is, if it is one.
    pub fold: Option<Fold>,
    /// How it was found, in words.
    pub how: String,
}

/// One ramp-down with what it is compared against.
#[derive(Clone, Debug)]
pub struct RampComparison {
    /// The ramp.
    pub ramp: RampDown,
    /// The expected decay speed from `V_nl` (see the module documentation), if computable.
    pub expected_decay_speed: Option<f64>,
    /// Whether the ramp agrees with the continuation by the criterion above.
    pub agrees: Option<bool>,
    /// The speed lost passing the fold's bottleneck, `ΔV_f` ([`fold_passage_lag`]), when the
    /// nonlinear critical speed is a fold whose normal form the branch gives.
    pub fold_passage_lag: Option<f64>,
}

/// The study.
#[derive(Clone, Debug)]
pub struct HuntingStudy {
    /// The model.
    pub vehicle: NonlinearVehicle,
    /// `V_c`.
    pub linear_critical_speed: f64,
    /// `ω` at `V_c`, rad/s.
    pub linear_frequency: f64,
    /// The Hopf analysis, or why there is none.
    pub hopf: Result<HopfPoint, String>,
    /// The speed range of the diagram.
    pub speed_range: (f64, f64),
    /// Every Hopf point of the equilibrium in the range (the first is `V_c`), by speed.
    pub linear_hopf: Vec<LinearHopf>,
    /// `(Hopf point, branch)`: a further Hopf point from which no branch was started because a
    /// branch of its family was already traced (and reaches it).
    pub joined_hopf: Vec<(usize, usize)>,
    /// The branches.
    pub branches: Vec<Branch>,
    /// The nonlinear critical speed, or why none was found.
    pub nonlinear_critical: Result<NonlinearCritical, String>,
    /// Ramp-downs at the rate and half of it.
    pub ramps: Vec<RampComparison>,
    /// Cycles at the file's report speeds (or why none).
    pub report_cycles: Vec<(f64, Result<BranchPoint, String>)>,
    /// The family of each report cycle (`None` where there is no cycle).
    pub report_families: Vec<Option<ReportFamily>>,
    /// Energy balance of the large-amplitude cycle at the top speed.
    pub energy: EnergyBalance,
    /// `(y + aψ, its rate)` over the large-amplitude cycle at the top speed.
    pub phase_portrait: Vec<(f64, f64)>,
    /// The top cycle.
    pub top_cycle: BranchPoint,
    /// What the reader of the results must know, in words: cycles whose amplitude leaves the
    /// profile pair's geometry table ([`table_warnings`]).
    pub warnings: Vec<String>,
}

fn integrator() -> Dopri5Options {
    Dopri5Options { rtol: 1e-8, atol: 1e-11, max_steps: 20_000_000, ..Dopri5Options::default() }
}

/// Runs the study.
pub fn study(file: &HuntingVehicle) -> Result<HuntingStudy, String> {
    let spec = &file.nonlinear;
    let nonlinearity = spec.nonlinearity.clone();
    if nonlinearity.creep_law == CreepLaw::Linear && nonlinearity.flange.is_none() {
        return Err("with creep_law = \"linear\" and no flange the model is linear: it has no hunting cycles (use \
                    `cargo xtask analyze`, or give a saturating creep law or a flange)"
            .into());
    }
    let vehicle = NonlinearVehicle::with_geometry(&file.vehicle, nonlinearity.clone(), &spec.geometry)
        .map_err(|e| e.to_string())?;
    let upper = 100.0 * file.vehicle.reference_speed();
    let (vc, omega) = linear_critical_speed(&vehicle, upper * 1e-4, upper)
        .map_err(|e| e.to_string())?
        .ok_or_else(|| format!("the vehicle is stable up to {} (100 V₀): it does not hunt", sigfig::sig(upper, 4)))?;
    let hopf = if nonlinearity.creep_law == CreepLaw::Linear {
        Err("the linear creep law has no nonlinear term at the equilibrium: the Hopf bifurcation is degenerate \
             (cycles of every amplitude below the flange clearance at V_c)"
            .to_owned())
    } else {
        let smooth = vehicle.with_nonlinearity(crate::model::Nonlinearity { flange: None, ..nonlinearity.clone() });
        hopf_point(&smooth, vc, omega, 0).map_err(|e| e.to_string())
    };
    let speed_range = spec.speed_range.unwrap_or((0.5 * vc, 1.3 * vc));
    if speed_range.1 <= vc {
        return Err(format!(
            "nonlinear.speed_range: the highest speed {} must lie above the linear critical speed {} (the study \
             starts hunting there)",
            sigfig::sig(speed_range.1, 6),
            sigfig::sig(vc, 6)
        ));
    }
    let options = shooting_options();
    let rate = spec.ramp_rate.unwrap_or(DEFAULT_RAMP_FRACTION * vc);
    let clearance = nonlinearity.flange.map(|f| f.clearance);
    let ramp_settings = |rate: f64| RampSettings {
        start_speed: speed_range.1,
        end_speed: speed_range.0,
        rate,
        initial_amplitude: clearance.map_or(0.01 * file.vehicle.reference_speed() / vc, |c| 0.8 * c).max(1e-4),
        settle_time: 40.0 * 2.0 * std::f64::consts::PI / omega,
        reference_axle: 0,
        integrator: integrator(),
        history_stride: 4,
        stop_when_decayed: true,
    };
    // 3. The large-amplitude cycle at the top speed.
    let first = ramp_down(&vehicle, &ramp_settings(rate))?;
    let period_guess = first.settled_period.unwrap_or(2.0 * std::f64::consts::PI / omega);
    let top = shoot_cycle(&vehicle, &first.settled_state, period_guess, speed_range.1, 0, &options)?;
    let energy =
        energy_balance(&vehicle, top.orbit.initial_state.as_slice(), top.period, top.speed, &options.flow.integrator)?;
    let phase_portrait =
        axle_history(&vehicle, top.orbit.initial_state.as_slice(), top.period, top.speed, 0, &options.flow.integrator)?
            .into_iter()
            .map(|(_, y, v)| (y, v))
            .collect();
    let top_cycle = BranchPoint::of(&top);
    // 4. Branches, by continuation: from the large cycle down in speed, and from a small cycle
    // near the Hopf point away from it.
    let width = speed_range.1 - speed_range.0;
    let step = width / spec.branch_steps.unwrap_or(BRANCH_STEPS) as f64;
    // The arclength weight of the state: its size on the top cycle (a point of it; a weight
    // needs only the order of magnitude).
    let top_state_size = top.orbit.initial_state.amax();
    let settings = BranchSettings {
        speed_range,
        max_speed_step: step,
        min_state_amplitude: 1e-2 * top_state_size,
        state_scale: top_state_size,
        period_scale: top.period,
        max_points: 50 * spec.branch_steps.unwrap_or(BRANCH_STEPS),
        reference_axle: 0,
        shooting: options.clone(),
    };
    let large = continue_branch(&vehicle, &top, false, &settings, "the large-amplitude cycle at the top speed")?;
    let mut branches = vec![large];
    // From a small cycle near a Hopf point (its local analysis), away from it.
    let from_hopf = |h: &HopfPoint, origin: &str| -> Result<Option<Branch>, String> {
        let side = if h.kind == HopfType::Supercritical { 1.0 } else { -1.0 };
        // Start where the predicted amplitude is 2 % of the top cycle's (small, but well above
        // the Hopf point's singular shooting).
        let target = 0.02 * top_cycle.amplitude;
        let excess = h.coefficient.abs() * target.powi(h.degree as i32 - 1) / h.growth_rate_slope;
        let speed = h.critical_speed + side * excess.min(0.5 * step);
        let period = 2.0 * std::f64::consts::PI / h.frequency;
        match h
            .predicted_amplitude(speed)
            .map(|r| shoot_cycle(&vehicle, &h.cycle_state(r, 0.0), period, speed, 0, &options))
        {
            Some(Ok(c)) => continue_branch(&vehicle, &c, side > 0.0, &settings, origin).map(Some),
            _ => Ok(None),
        }
    };
    if let Ok(h) = &hopf
        && let Some(b) = from_hopf(h, "the Hopf point")?
    {
        branches.push(b);
    }
    // Each branch's family, from its cycle of least amplitude.
    let linear_hopf = linear_hopf_points(&vehicle, speed_range)?;
    let integrator_options = &options.flow.integrator;
    let label = |b: &mut Branch| {
        if let Some(p) = b.points.iter().min_by(|x, y| x.amplitude.total_cmp(&y.amplitude)) {
            let from =
                format!("its cycle of least amplitude, {} at {}", sigfig::sig(p.amplitude, 4), sigfig::sig(p.speed, 7));
            b.family = fundamental_harmonic(&vehicle, &p.initial_state, p.period, p.speed, integrator_options)
                .ok()
                .map(|c| family_of(&linear_hopf, &c, from));
        }
    };
    branches.iter_mut().for_each(label);
    // Every further Hopf point of the range (another mode becoming unstable above V_c) starts a
    // branch of its own family (its cycles are unstable: the first mode is unstable there),
    // unless a branch of that family is already traced (the large-amplitude branch may end at it).
    let mut joined_hopf = Vec::new();
    if nonlinearity.creep_law != CreepLaw::Linear {
        let smooth = vehicle.with_nonlinearity(crate::model::Nonlinearity { flange: None, ..nonlinearity.clone() });
        let further = linear_hopf.iter().enumerate().filter(|(_, m)| m.speed > vc * (1.0 + 1e-9));
        for (k, mode) in further.take(MAX_FURTHER_HOPF_BRANCHES) {
            if let Some(j) = branches.iter().position(|b| b.family.as_ref().and_then(|f| f.mode) == Some(k)) {
                joined_hopf.push((k, j));
                continue;
            }
            let origin = format!("the Hopf point at {} ({})", sigfig::sig(mode.speed, 7), mode.name());
            if let Ok(h) = hopf_point(&smooth, mode.speed, mode.eigenvalue.im, 0)
                && let Some(mut b) = from_hopf(&h, &origin)?
            {
                label(&mut b);
                branches.push(b);
            }
        }
    }
    // The nonlinear critical speed from the large-amplitude branch.
    let large = &branches[0];
    let nonlinear_critical = match lowest_stable_speed(large) {
        None => Err("the large-amplitude cycle is not stable at the top speed".to_owned()),
        Some((speed, Some(fold))) => Ok(NonlinearCritical {
            speed,
            fold: Some(fold.clone()),
            how: if fold.refined {
                "the fold of cycles on the large-amplitude branch, located by continuation (Brent on dV/ds)".into()
            } else {
                "the fold of cycles on the large-amplitude branch (not refined: the branch point nearer it)".into()
            },
        }),
        Some(_) if large.end == BranchEnd::HopfPoint => Ok(NonlinearCritical {
            speed: vc,
            fold: None,
            how: "the Hopf point: the stable branch shrinks into the supercritical bifurcation at V_c, no fold below"
                .into(),
        }),
        Some((speed, None)) if large.end == BranchEnd::SpeedRange && speed - speed_range.0 < step => Err(format!(
            "a stable cycle exists down to the bottom of the speed range, {}",
            sigfig::sig(speed_range.0, 6)
        )),
        Some((speed, None)) => Ok(NonlinearCritical {
            speed,
            fold: None,
            how: format!(
                "the lowest stable cycle of the large-amplitude branch, which ended without a fold ({}): an upper \
                 bound",
                large.end
            ),
        }),
    };
    // 5. Ramp-downs.
    let sigma = hopf.as_ref().map(|h| h.growth_rate_slope).ok();
    let compare = |ramp: RampDown| {
        let rate = ramp.settings.rate;
        // The amplitude the motion has where the cycle ceases to exist: the fold's; at a
        // supercritical Hopf point the motion lags the shrinking cycle, and follows it until its
        // relaxation rate σ(V − V_c) falls to the rate of change, at V_c + √(rate/σ).
        let amplitude = |nc: &NonlinearCritical, sigma: f64| match &nc.fold {
            Some(f) => Some(f.point.amplitude),
            None => amplitude_at(&branches[0], vc + (rate / sigma).sqrt()),
        };
        // The fold's bottleneck first (none at a Hopf point, or where the normal form cannot be
        // read off the branch).
        let passage = nonlinear_critical
            .as_ref()
            .ok()
            .and_then(|nc| nc.fold.as_ref())
            .and_then(|f| fold_passage_lag(&branches[0], f, rate));
        // Then the equilibrium's own decay, at its least-damped eigenvalue's rate.
        let abscissa = |speed: f64| {
            numeric::eigenvalues(&vehicle.linear_system().state_matrix(speed))
                .ok()
                .map(|values| numeric::spectral_abscissa(&values))
        };
        let expected = match (&nonlinear_critical, sigma) {
            (Ok(nc), Some(sigma)) => amplitude(nc, sigma).filter(|&a| a > ramp.threshold).and_then(|a| {
                let from = nc.speed - passage.unwrap_or(0.0);
                linear_decay_speed(from, (a / ramp.threshold).ln() * rate, from - speed_range.0, abscissa)
            }),
            _ => None,
        };
        let agrees = match (&nonlinear_critical, expected, ramp.decay_speed) {
            (Ok(nc), Some(e), Some(d)) => {
                let lag = (nc.speed - e).max(0.0);
                Some((d - e).abs() <= 1.5 * lag && d <= nc.speed)
            }
            _ => None,
        };
        RampComparison { ramp, expected_decay_speed: expected, agrees, fold_passage_lag: passage }
    };
    let second = ramp_down(&vehicle, &ramp_settings(rate / 2.0))?;
    let ramps = vec![compare(first), compare(second)];
    // Cycles at the report speeds, shot from the nearest point of any branch.
    let report_cycles: Vec<(f64, ShotCycle)> = spec
        .report_speeds
        .iter()
        .map(|&speed| {
            let nearest = branches
                .iter()
                .enumerate()
                .flat_map(|(k, b)| b.points.iter().map(move |p| (k, p)))
                .min_by(|a, b| (a.1.speed - speed).abs().total_cmp(&(b.1.speed - speed).abs()));
            let result = match nearest {
                None => Err("no branch".to_owned()),
                Some((_, p)) if (p.speed - speed).abs() > 2.0 * step => {
                    Err(format!("no cycle traced within {} of this speed", sigfig::sig(2.0 * step, 3)))
                }
                Some((k, p)) => shoot_cycle(&vehicle, &p.initial_state, p.period, speed, 0, &options)
                    .map(|c| (BranchPoint::of(&c), k, c.stable == p.stable)),
            };
            (speed, result)
        })
        .collect();
    let report_families = report_cycles
        .iter()
        .map(|(_, r)| {
            let (p, k, on_branch) = r.as_ref().ok()?;
            let shape = fundamental_harmonic(&vehicle, &p.initial_state, p.period, p.speed, integrator_options)
                .ok()
                .map(|c| family_of(&linear_hopf, &c, "the cycle's own shape".to_owned()));
            let family = branches[*k]
                .family
                .clone()
                .filter(|_| *on_branch)
                .map(|f| Family { from: format!("branch {} it was shot from, labelled by {}", k + 1, f.from), ..f });
            Some(ReportFamily { branch: *k, on_branch: *on_branch, family, shape })
        })
        .collect();
    let report_cycles: Vec<(f64, Result<BranchPoint, String>)> =
        report_cycles.into_iter().map(|(v, r)| (v, r.map(|(p, _, _)| p))).collect();
    let warnings = table_warnings(&vehicle, &branches, &top_cycle, &report_cycles);
    Ok(HuntingStudy {
        warnings,
        vehicle,
        linear_critical_speed: vc,
        linear_frequency: omega,
        hopf,
        speed_range,
        linear_hopf,
        joined_hopf,
        branches,
        nonlinear_critical,
        ramps,
        report_cycles,
        report_families,
        energy,
        phase_portrait,
        top_cycle,
    })
}

/// One warning per set of cycles (the top cycle, each branch, the report cycles) whose amplitude
/// (the leading wheelset's largest `|y + aψ|`) goes beyond the profile pair's table, where the
/// geometry is held at its end values and only the flange spring acts; none for the linear
/// geometry.
pub fn table_warnings(
    vehicle: &NonlinearVehicle,
    branches: &[Branch],
    top: &BranchPoint,
    report: &[(f64, Result<BranchPoint, String>)],
) -> Vec<String> {
    let crate::geometry::WheelRailGeometry::Profiles(table) = vehicle.geometry() else { return Vec::new() };
    let mm = |x: f64| sigfig::sig(x * table.mm_per_unit, 4);
    let beyond = |what: String, points: Vec<&BranchPoint>| {
        let outside: Vec<&&BranchPoint> = points.iter().filter(|p| p.amplitude > table.range).collect();
        let largest = outside.iter().max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))?;
        Some(format!(
            "{what}: {} of {} cycles leave the ±{} mm geometry table (up to {} mm, at V = {}), where the wheel–rail \
             geometry is held at its end values and only the flange spring acts; a larger geometry_range_mm \
             tabulates more of the profiles",
            outside.len(),
            points.len(),
            sigfig::sig(table.range_mm, 4),
            mm(largest.amplitude),
            sigfig::sig(largest.speed, 5)
        ))
    };
    let reported: Vec<&BranchPoint> = report.iter().filter_map(|(_, c)| c.as_ref().ok()).collect();
    std::iter::once(beyond("the cycle at the top speed".into(), vec![top]))
        .chain(branches.iter().map(|b| beyond(format!("the branch from {}", b.origin), b.points.iter().collect())))
        .chain(std::iter::once(beyond("the cycles at report_speeds".into(), reported)))
        .flatten()
        .collect()
}

/// The first zero of Airy's function Ai(−τ), τ = 2.338107410459767: the scaled time at which the
/// saddle-node normal form's passage diverges (Abramowitz & Stegun, table 10.13).
const AIRY_FIRST_ZERO: f64 = 2.338107410459767;

/// The speed the motion loses passing the fold `fold` of `branch` at the ramp `rate`:
/// `2.3381·rate^{2/3}/|ac|^{1/3}` (module documentation), with `|ac| = c²/κ` read off the branch
/// points next to the fold on either side, each giving `c = ln μ/(2uT)` from its critical
/// multiplier `μ` and `κ = (V − V_fold)/u²` from its place (`u` its amplitude less the fold's); the
/// two sides' values combined geometrically. `None` unless both neighbours give a consistent
/// normal form (cycles above the fold, `c` of one sign, the multipliers on either side of 1).
pub fn fold_passage_lag(branch: &Branch, fold: &Fold, rate: f64) -> Option<f64> {
    let f = &fold.point;
    let side = |p: &BranchPoint| {
        let u = p.amplitude - f.amplitude;
        let dv = p.speed - f.speed;
        let c = p.max_multiplier.ln() / (2.0 * u * p.period);
        (u != 0.0 && dv > 0.0 && c.is_finite()).then(|| (c, c * c * u * u / dv))
    };
    let (c1, ac1) = side(branch.points.get(fold.after)?)?;
    let (c2, ac2) = side(branch.points.get(fold.after + 1)?)?;
    let ac = (ac1 * ac2).sqrt();
    (c1 * c2 > 0.0 && ac.is_finite() && ac > 0.0).then(|| AIRY_FIRST_ZERO * rate.powf(2.0 / 3.0) / ac.cbrt())
}

/// Panels of the decay integral in [`linear_decay_speed`] (5-point Gauss–Legendre each, exact for
/// an abscissa that is a polynomial of degree 9 or less in the speed).
const DECAY_PANELS: usize = 16;

/// The speed `V_d < from` at which a motion decaying at the equilibrium's rate `α(V)` (its
/// spectral abscissa, `abscissa`) under a ramp `V = from − rate·t` has lost the factor
/// `e^{log_decay/rate}`: the root of `∫_{V_d}^{from} −α(V) dV = log_decay` (`log_decay = rate·ln(A/θ)`),
/// searched within `reach` below `from`. With `α = σ(V − V_c)` this is the closed form
/// `(V_c − V_d)² = (V_c − from)² + 2 log_decay/σ`. `None` where the equilibrium does not decay
/// enough within `reach` or an eigenvalue solve fails.
pub fn linear_decay_speed(from: f64, log_decay: f64, reach: f64, abscissa: impl Fn(f64) -> Option<f64>) -> Option<f64> {
    // ∫_{low}^{high} −α by Gauss–Legendre.
    let integral = |low: f64, high: f64| -> Option<f64> {
        let mut sum = 0.0;
        for (node, weight) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
            sum -= weight * abscissa(low + (high - low) * node)?;
        }
        Some(sum * (high - low))
    };
    if !(reach > 0.0 && log_decay > 0.0) {
        return None;
    }
    let width = reach / DECAY_PANELS as f64;
    let mut decayed = 0.0;
    for k in 0..DECAY_PANELS {
        let high = from - k as f64 * width;
        let panel = integral(high - width, high)?;
        if decayed + panel >= log_decay {
            // Inside this panel: bisection on the panel's lower limit (the integral grows
            // monotonically as it moves down while α < 0).
            let (mut above, mut below) = (high, high - width);
            for _ in 0..60 {
                let middle = 0.5 * (above + below);
                if decayed + integral(middle, high)? >= log_decay {
                    below = middle;
                } else {
                    above = middle;
                }
            }
            return Some(0.5 * (above + below));
        }
        decayed += panel;
    }
    None
}

/// The amplitude of `branch`'s stable cycles at `speed`, linearly interpolated between its
/// points, if a stable stretch spans it.
fn amplitude_at(branch: &Branch, speed: f64) -> Option<f64> {
    branch.points.windows(2).find_map(|w| {
        let (a, b) = (&w[0], &w[1]);
        let spans = (a.speed - speed) * (b.speed - speed) <= 0.0 && a.speed != b.speed;
        (spans && a.stable && b.stable)
            .then(|| a.amplitude + (b.amplitude - a.amplitude) * (speed - a.speed) / (b.speed - a.speed))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the closed forms: with `α = σ(V − V_c)` (the linear growth rate near `V_c`),
    /// `(V_c − V_d)² = (V_c − V_s)² + 2L/σ`; with a constant `α`, `V_d = V_s − L/|α|`. The
    /// quadrature is exact for both (degree ≤ 9), so only rounding and the tabulated nodes' 15
    /// digits remain.
    #[test]
    fn linear_decay_speed_matches_the_closed_forms() {
        let (vc, sigma, from, log_decay) = (80.0, 0.5, 76.0, 3.0);
        let linear = linear_decay_speed(from, log_decay, 30.0, |v| Some(sigma * (v - vc))).unwrap();
        let closed = vc - ((vc - from).powi(2) + 2.0 * log_decay / sigma).sqrt();
        assert!((linear - closed).abs() < 1e-12 * vc, "{linear} vs {closed}");
        let constant = linear_decay_speed(from, log_decay, 30.0, |_| Some(-2.0)).unwrap();
        assert!((constant - (from - log_decay / 2.0)).abs() < 1e-12 * vc, "{constant}");
        // Not enough decay within the reach, and a failed eigenvalue solve.
        assert_eq!(linear_decay_speed(from, log_decay, 1.0, |_| Some(-2.0)), None);
        assert_eq!(linear_decay_speed(from, log_decay, 30.0, |_| None), None);
    }
}
