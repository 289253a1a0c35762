//! The analysis of an assembled vehicle — a flexible bogie, a two-axle vehicle or a bogie
//! vehicle — as a commercial modal analysis reports it.
//!
//! The critical speed is found twice, independently: exactly in speed (the last Hurwitz minor
//! `Δ_{n−1}(w)`, `w = 1/V`, with exact rational coefficients and its roots isolated exactly,
//! [`raildyn::exact`]) and from the eigenvalues of the state matrix `A(V)` scanned in `ln V`
//! ([`raildyn::system::critical_speed_from_eigenvalues`]). The two must agree to
//! `AGREEMENT` (1e-9); where they do not, the exact value is trusted (it involves no rounding) and
//! the disagreement is reported. The critical mode is named by the body that holds the largest
//! share of its displacements. The paper's closed forms (eqs. 14, 42) and the kinematic
//! wavelength are for a single wheelset or a rigid bogie only, and are not given here.

use crate::analyzer::{CriticalMode, ModeTrack, mode_numbers};
use numeric::{body_shares, modal_sweep};
use raildyn::nested::Vehicle;
use raildyn::system::{VehicleSystem, critical_speed_from_eigenvalues};
use serde::Serialize;
use sigfig::sig;
use std::collections::BTreeMap;

/// Largest relative difference accepted between the exact and the eigenvalue critical speeds: the
/// exact bracket is 1e-12 wide and the eigenvalue scan resolves the crossing to 1e-15.
const AGREEMENT: f64 = 1e-9;

/// Speeds of the modal table.
const MODAL_SPEEDS: usize = 60;

/// The analysis of an assembled vehicle (file units; `null` where there is none).
#[derive(Clone, Debug, Serialize)]
pub struct AssemblyAnalysis {
    /// Model kind.
    pub model: String,
    /// Unit system of the file.
    pub units: String,
    /// Critical speed exact in speed (the midpoint of an exact bracket at most 1e-12 wide).
    pub critical_speed: Option<f64>,
    /// The exact bracket of the critical speed, as decimals.
    pub critical_speed_bracket: Option<(f64, f64)>,
    /// Critical speed from the eigenvalue scan.
    pub critical_speed_eigen: Option<f64>,
    /// Whether the two agree to 1e-9 relative (or both find none).
    pub methods_agree: bool,
    /// The method trusted: `both` when they agree, `hurwitz` (exact in speed) when they do not.
    pub trusted_method: Option<String>,
    /// The trusted critical speed.
    pub trusted_critical_speed: Option<f64>,
    /// What disagrees, when the methods do.
    pub disagreement: Option<String>,
    /// Frequency of the critical mode, Hz.
    pub critical_frequency_hz: Option<f64>,
    /// The critical mode: its name (the bogie or body that holds the largest share, "… hunting") and
    /// each body's share `Σ|φᵢ|² / Σ|φ|²` of its displacements.
    pub critical_mode: Option<CriticalMode>,
    /// Stable at every speed.
    pub stable_at_all_speeds: bool,
    /// Why there is no critical speed, when there is none.
    pub explanation: Option<String>,
    /// The speeds of the modal table.
    pub modal_speeds: Vec<f64>,
    /// Every mode's frequency (Hz) and damping ratio over `modal_speeds`.
    pub modes: Vec<ModeTrack>,
    /// Least damping ratio over the modal speeds, and where.
    pub minimum_damping_ratio: Option<f64>,
    /// Speed of the least damping ratio.
    pub minimum_damping_speed: Option<f64>,
    /// The mode that holds it.
    pub minimum_damping_mode: Option<usize>,
    /// The damping-ratio threshold.
    pub min_damping_threshold: f64,
    /// First speed at which a damping ratio falls below the threshold.
    pub min_damping_speed: Option<f64>,
    /// The mode that falls below it.
    pub min_damping_mode: Option<usize>,
    /// True when it is below the threshold already at the lowest modal speed.
    pub below_threshold_from_start: bool,
    /// Why the paper's closed forms are not reported.
    pub closed_form: String,
    /// Where f, f′ and λ came from (given, or computed from the contact; see `raildyn::wheel_rail`).
    pub wheel_rail_inputs: raildyn::WheelRailSources,
}

/// The name of a mode held mostly by `body`: its bogie or the car body, hunting.
fn mode_name(body: &str) -> String {
    let group = body.split(',').next().unwrap_or(body).trim().trim_end_matches(" frame");
    format!("{group} hunting")
}

/// Analyses `vehicle` (an assembly) up to `speed_limit` (file units; default 100 × the reference
/// speed, or twice the exact critical speed if that is higher).
pub fn analyze_assembly(
    vehicle: &Vehicle,
    speed_limit: Option<f64>,
    min_damping: f64,
) -> Result<AssemblyAnalysis, String> {
    let system = VehicleSystem::from_vehicle(vehicle).map_err(|e| e.to_string())?;
    let exact = raildyn::exact::exact_stability(vehicle).map_err(|e| e.to_string())?;
    let exact_critical = exact.critical().cloned();
    let reference = vehicle.reference_speed();
    let upper =
        speed_limit.unwrap_or_else(|| (100.0 * reference).max(exact_critical.as_ref().map_or(0.0, |c| 2.0 * c.speed)));
    let lower = upper * 1e-4;
    let eigen = critical_speed_from_eigenvalues(&system, lower, upper).map_err(|e| e.to_string())?;
    let exact_in_range = exact_critical.as_ref().filter(|c| c.speed <= upper);
    let critical_speed = exact_in_range.map(|c| c.speed);
    let critical_speed_eigen = eigen.as_ref().map(|c| c.parameter);
    let methods_agree = match (critical_speed, critical_speed_eigen) {
        (Some(a), Some(b)) => ((a - b) / a).abs() <= AGREEMENT,
        (None, None) => true,
        _ => false,
    };
    let disagreement = (!methods_agree).then(|| {
        let show = |x: Option<f64>| x.map_or("none".to_owned(), |v| sig(v, 10));
        format!(
            "the exact critical speed ({}) and the eigenvalue scan's ({}) differ by more than {AGREEMENT:e}; the \
             exact value is trusted: it is decided in exact rational arithmetic",
            show(critical_speed),
            show(critical_speed_eigen)
        )
    });
    let (critical_frequency_hz, critical_mode) = match &eigen {
        Some(c) if methods_agree => {
            let shares = body_shares(&system, c.parameter, c.eigenvalue).map_err(|e| e.to_string())?;
            let main = shares.iter().max_by(|x, y| x.1.total_cmp(&y.1)).map(|x| x.0.clone()).unwrap_or_default();
            let shares: BTreeMap<String, f64> = shares.into_iter().collect();
            (Some(c.frequency / std::f64::consts::TAU), Some(CriticalMode { name: mode_name(&main), shares }))
        }
        _ => (None, None),
    };
    let stable_at_all_speeds = exact.stable_at_low_speed && exact.critical().is_none();
    let explanation = match (critical_speed, stable_at_all_speeds) {
        (Some(_), _) => None,
        (None, true) => Some("the last Hurwitz minor keeps its sign at every speed: stable at all speeds".to_owned()),
        (None, false) if !exact.stable_at_low_speed => Some("unstable already at the lowest speeds".to_owned()),
        (None, false) => Some(format!("no critical speed up to {}", sig(upper, 4))),
    };
    // Modal table as for the paper's models: equal steps up to 1.5 × the critical speed (or the
    // upper speed when there is none).
    let modal_top = critical_speed.map_or(upper, |v| (1.5 * v).min(upper));
    let speeds: Vec<f64> = (1..=MODAL_SPEEDS).map(|i| modal_top * i as f64 / MODAL_SPEEDS as f64).collect();
    let sweep = modal_sweep(&system, &speeds).map_err(|e| e.to_string())?;
    let minimum = sweep.minimum_damping(&system).map_err(|e| e.to_string())?;
    let threshold = sweep.threshold_speed(&system, min_damping).map_err(|e| e.to_string())?;
    let numbers = mode_numbers(&sweep.branches);
    let modes: Vec<ModeTrack> = sweep
        .branches
        .iter()
        .zip(&numbers)
        .filter(|(_, (_, listed))| *listed)
        .map(|(branch, (mode, _))| ModeTrack {
            mode: *mode,
            frequency_hz: branch.iter().map(|p| p.frequency).collect(),
            damping_ratio: branch.iter().map(|p| p.damping_ratio).collect(),
        })
        .collect();
    Ok(AssemblyAnalysis {
        model: vehicle.kind().name().to_owned(),
        units: vehicle.units().name().to_owned(),
        critical_speed,
        critical_speed_bracket: exact_in_range.map(|c| (c.bracket.0.to_f64(), c.bracket.1.to_f64())),
        critical_speed_eigen,
        methods_agree,
        trusted_method: Some(if methods_agree { "both" } else { "hurwitz" }.to_owned()),
        trusted_critical_speed: critical_speed,
        disagreement,
        critical_frequency_hz,
        critical_mode,
        stable_at_all_speeds,
        explanation,
        modal_speeds: speeds,
        modes,
        minimum_damping_ratio: minimum.map(|m| m.damping_ratio),
        minimum_damping_speed: minimum.map(|m| m.speed),
        minimum_damping_mode: minimum.map(|m| numbers[m.branch].0),
        min_damping_threshold: min_damping,
        min_damping_speed: threshold.map(|t| t.speed),
        min_damping_mode: threshold.map(|t| numbers[t.branch].0),
        below_threshold_from_start: threshold.is_some_and(|t| t.below_from_start),
        wheel_rail_inputs: vehicle.wheel_rail_sources().clone(),
        closed_form: "the paper's closed forms (eqs. 14, 42) and the kinematic wavelength are for a single \
                      wheelset or a rigid bogie; they do not apply to this vehicle"
            .to_owned(),
    })
}

/// The Markdown report of an assembly analysis.
pub fn assembly_report(file: &str, a: &AssemblyAnalysis, speed_unit: &str) -> String {
    let show = |x: Option<f64>, d: usize| x.map_or("none".to_owned(), |v| sig(v, d));
    let mut r = format!("# Stability analysis of `{file}`\n\nModel `{}`, {} units.\n\n", a.model, a.units);
    r.push_str("| quantity | value |\n|---|---|\n");
    r.push_str(&format!(
        "| critical speed, exact in speed (W65-ROUTH) | {} {speed_unit} |\n",
        show(a.critical_speed, 10)
    ));
    if let Some((lo, hi)) = a.critical_speed_bracket {
        r.push_str(&format!("| its exact bracket | [{}, {}] {speed_unit} |\n", sig(lo, 14), sig(hi, 14)));
    }
    r.push_str(&format!("| critical speed, eigenvalues | {} {speed_unit} |\n", show(a.critical_speed_eigen, 10)));
    r.push_str(&format!("| critical frequency | {} Hz |\n", show(a.critical_frequency_hz, 5)));
    r.push_str(&format!("| critical mode | {} |\n", a.critical_mode.as_ref().map_or("none", |m| m.name.as_str())));
    r.push_str(&format!(
        "| least damping ratio | {} at {} {speed_unit} |\n",
        show(a.minimum_damping_ratio, 4),
        show(a.minimum_damping_speed, 6)
    ));
    r.push_str(&format!(
        "| damping ratio below {} | {} {} {speed_unit} |\n",
        sig(a.min_damping_threshold, 3),
        if a.below_threshold_from_start { "already at the lowest speed analysed," } else { "from" },
        show(a.min_damping_speed, 6)
    ));
    r.push_str(&format!("| closed form (eq. 14/42), kinematic wavelength | not applicable: {} |\n", a.closed_form));
    r.push('\n');
    r.push_str(&a.wheel_rail_inputs.markdown(sig, &Default::default()));
    if let Some(d) = &a.disagreement {
        r.push_str(&format!("\n**The methods disagree:** {d}.\n"));
    }
    if let Some(e) = &a.explanation {
        r.push_str(&format!("\n{e}.\n"));
    }
    if let Some(m) = &a.critical_mode {
        r.push_str("\n## The critical mode, body by body\n\n| body | share of the displacements |\n|---|---|\n");
        for (body, share) in &m.shares {
            r.push_str(&format!("| {body} | {} |\n", sig(*share, 3)));
        }
    }
    r.push_str(&format!(
        "\n## Modes against speed\n\nEvery mode's frequency (Hz) / damping ratio at every third speed of the sweep.\n\n| speed ({speed_unit}) |"
    ));
    for m in &a.modes {
        r.push_str(&format!(" mode {} |", m.mode));
    }
    r.push_str(&format!("\n|---|{}\n", "---|".repeat(a.modes.len())));
    for (k, v) in a.modal_speeds.iter().enumerate().step_by(3) {
        r.push_str(&format!("| {} |", sig(*v, 4)));
        for m in &a.modes {
            r.push_str(&format!(" {} / {} |", sig(m.frequency_hz[k], 4), show(m.damping_ratio[k], 3)));
        }
        r.push('\n');
    }
    r
}
