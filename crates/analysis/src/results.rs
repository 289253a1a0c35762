//! What an analysis computes ([`Options`]) and what it finds ([`Analysis`]), the same for every model
//! kind: the paper's wheelset and rigid bogie ([`crate::Analyzer`]) and the assembled vehicles
//! ([`crate::AssemblyAnalyzer`]). A number that does not apply to a kind is `None` (`null` in JSON),
//! so that one set of keys serves every vehicle file.

use crate::modes::ModalResults;
use serde::Serialize;
use std::collections::BTreeMap;

/// The default damping-ratio threshold of `--min-damping` (5 %).
pub const DEFAULT_MIN_DAMPING: f64 = 0.05;

/// Largest relative difference `|V_H − V_E|/V_H` at which the Hurwitz critical speed `V_H` and the
/// eigenvalue-scan critical speed `V_E` are said to agree, for every model kind.
///
/// Why 1e-9: both are far more accurate than that when they find the same crossing. The Hurwitz value
/// is bracketed in exact arithmetic to 1e-12 (assembled vehicles), or is a Newton-polished root of
/// `Δ₃(w)` in floating point, good to ~1e-14 (the paper's models); the eigenvalue scan brackets the
/// sign change of the spectral abscissa to 1e-15 in `ln V`, so its error is the eigenvalues' own
/// rounding, `ε‖A‖κ(λ)` in `Re λ`, divided by the crossing slope `|∂Re λ/∂V|·V` — about 1e-13 for the
/// example vehicles. Measured on the random sample (`cargo test -p raildyn --release --test
/// assemblies -- --ignored --nocapture`, 15 Dec 2026): with nalgebra's Schur decomposition (no balancing)
/// for the 12 × 12 state matrices, 1,000 flexible bogies agreed to 1.2e-11 and 1,000 two-axle vehicles
/// only to 7.0e-10, a margin of 1.4; since the eigenvalues of matrices up to 32 × 32 come from the
/// balanced Hessenberg/Francis QR (`numeric::eigenvalues`: the state matrix's entries span many orders
/// of magnitude, `M⁻¹K` against the identity, and balancing by powers of 2 shrinks the `ε‖A‖` rounding
/// of the real parts), the same samples agree to 4.4e-13 (flexible bogies, vehicle #592) and 2.7e-13
/// (two-axle vehicles, #798; test profile, 111 s), a margin of more than 2,000. The 50 bogie vehicles agreed to 8.2e-12 with
/// nalgebra's solver (on 5 of them the QR iteration stalled until it was allowed to deflate at 4ᵏε);
/// they were not re-run with the stack solver. A different crossing, a missed
/// one or a wrong branch differs by many orders more. It is also the tolerance of the ledger's
/// Hurwitz-vs-eigenvalue cross-check.
pub const CRITICAL_SPEED_AGREEMENT: f64 = 1e-9;

/// What an analysis computes.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Highest speed searched (file units); default three times the critical speed for the paper's
    /// models, 100 × the reference speed (or twice the critical speed) for the assembled vehicles.
    pub speed_limit: Option<f64>,
    /// Compute the sensitivities (the slow part).
    pub sensitivities: bool,
    /// Compute the modes against speed.
    pub modes: bool,
    /// Damping-ratio threshold whose crossing speed is reported.
    pub min_damping: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options { speed_limit: None, sensitivities: true, modes: true, min_damping: DEFAULT_MIN_DAMPING }
    }
}

impl Options {
    /// The threshold, checked: a damping ratio strictly between −1 and 1.
    pub(crate) fn checked(&self) -> Result<(), String> {
        if !(self.min_damping.is_finite() && self.min_damping > -1.0 && self.min_damping < 1.0) {
            return Err(format!(
                "the damping-ratio threshold must lie between -1 and 1, found {}",
                sigfig::sig(self.min_damping, 4)
            ));
        }
        Ok(())
    }
}

/// One mode's frequency and damping ratio against speed.
#[derive(Clone, Debug, Serialize)]
pub struct ModeTrack {
    /// Mode number (1-based) in the report and JSON.
    pub mode: usize,
    /// Frequency (Hz) at each speed of [`Analysis::modal_speeds`].
    pub frequency_hz: Vec<f64>,
    /// Damping ratio `−Re λ/|λ|` at each speed (`null` for a zero root).
    pub damping_ratio: Vec<Option<f64>>,
}

/// The critical mode at the critical speed.
#[derive(Clone, Debug, Serialize)]
pub struct CriticalMode {
    /// A name: the body (or bogie) with the largest share and the kind of motion.
    pub name: String,
    /// Share of each body (sum 1) in the mode's kinetic energy, `φ_βᴴ M_ββ φ_β / Σ_γ φ_γᴴ M_γγ φ_γ` over the
    /// displacement part φ of the eigenvector ([`numeric::body_shares`]): the same in any units.
    pub shares: BTreeMap<String, f64>,
}

/// The results of an analysis, in the vehicle file's units; `None` (`null`) where a number does not
/// exist for this vehicle or does not apply to its kind.
#[derive(Clone, Debug, Serialize)]
pub struct Analysis {
    /// The model kind (`wheelset`, `bogie`, `flexible_bogie`, `two_axle_vehicle`, `bogie_vehicle`).
    pub model: String,
    /// `imperial` or `si`.
    pub units: String,
    /// Critical speed from the Hurwitz conditions (the paper's models: root of `Δ₃(w)`; the assembled
    /// vehicles: exact in speed, the midpoint of an exact bracket at most 1e-12 wide), or `None` if
    /// stable at all speeds (or above the speed limit).
    pub critical_speed: Option<f64>,
    /// The exact bracket of the critical speed, as decimals (assembled vehicles).
    pub critical_speed_bracket: Option<(f64, f64)>,
    /// The same from the eigenvalues, or `None` if no crossing below the speed limit.
    pub critical_speed_eigen: Option<f64>,
    /// True when the two critical speeds agree (relative difference ≤ [`CRITICAL_SPEED_AGREEMENT`],
    /// or both absent).
    pub methods_agree: bool,
    /// Which critical speed is trusted: `"both"`, `"hurwitz"`, `"eigenvalues"` or `None` (neither).
    pub trusted_method: Option<String>,
    /// The trusted critical speed.
    pub trusted_critical_speed: Option<f64>,
    /// Why, when the methods disagree.
    pub disagreement: Option<String>,
    /// Critical frequency `|Im λ|/2π` of the crossing eigenvalue, Hz.
    pub critical_frequency_hz: Option<f64>,
    /// |yaw| / |lateral displacement| in the critical mode (rad per length unit; the paper's models).
    pub yaw_per_lateral: Option<f64>,
    /// Phase of yaw behind lateral displacement, θ of eq. (18), degrees (the paper's models).
    pub phase_deg: Option<f64>,
    /// Kinematic (Klingel) wavelength, length unit (the paper's models).
    pub kinematic_wavelength: Option<f64>,
    /// Kinematic frequency per unit speed, Hz per (length unit/s) (the paper's models).
    pub kinematic_frequency_per_speed: Option<f64>,
    /// The paper's approximate critical speed (eq. 14 or 42: large creep, no suspension damping).
    pub approx_critical_speed: Option<f64>,
    /// Relative error `(approx − exact)/exact` of the approximation against this vehicle's exact critical speed.
    pub approx_relative_error: Option<f64>,
    /// The same against the exact critical speed of this vehicle without suspension damping (the model
    /// the closed form approximates); equal to `approx_relative_error` for an undamped vehicle.
    pub approx_relative_error_undamped: Option<f64>,
    /// Why the closed forms are not given, where they do not apply (assembled vehicles).
    pub closed_form: Option<String>,
    /// True when the vehicle has suspension damping.
    pub damped: bool,
    /// Damping ratio of the kinematic mode as V → 0, of this vehicle (the paper's models).
    pub max_damping_factor: Option<f64>,
    /// True when no speed makes the linear system unstable.
    pub stable_at_all_speeds: bool,
    /// Why, when stable at all speeds; or why a number is missing.
    pub explanation: Option<String>,
    /// `S = (p/V_c) ∂V_c/∂p` per file key the critical speed depends on (the paper's models: implicit
    /// differentiation of `Δ₃ = 0`; the assembled vehicles: the derivative of the crossing eigenvalue),
    /// exactly 0 where the terms cancel to rounding level.
    pub sensitivities: BTreeMap<String, f64>,
    /// The same by central finite differences of the critical speed.
    pub sensitivities_fd: BTreeMap<String, f64>,
    /// The highest speed searched, length unit/s.
    pub speed_limit: f64,
    /// Speeds of the modal sweep (length unit/s).
    pub modal_speeds: Vec<f64>,
    /// Every mode (conjugate pairs once) against speed.
    pub modes: Vec<ModeTrack>,
    /// Least damping ratio over the modal speeds.
    pub minimum_damping_ratio: Option<f64>,
    /// Where it is found (length unit/s).
    pub minimum_damping_speed: Option<f64>,
    /// Which mode holds it.
    pub minimum_damping_mode: Option<usize>,
    /// The damping-ratio threshold (`--min-damping`).
    pub min_damping_threshold: f64,
    /// Lowest speed at which some mode's damping ratio falls below the threshold (`None`: not in the
    /// modal speed range).
    pub min_damping_speed: Option<f64>,
    /// The mode that falls below it.
    pub min_damping_mode: Option<usize>,
    /// True when it is below the threshold already at the lowest modal speed.
    pub below_threshold_from_start: bool,
    /// The critical mode's name and shares per body.
    pub critical_mode: Option<CriticalMode>,
    /// Where f, f′ and λ came from (given, or computed from the contact; see `raildyn::wheel_rail`).
    pub wheel_rail_inputs: raildyn::WheelRailSources,
}

impl Analysis {
    /// An analysis with the fields that every kind fills the same way — model, units, the modes against
    /// speed, the least damping ratio, the `--min-damping` threshold and its speed, the critical mode and
    /// where the wheel–rail inputs came from — and every other number absent. Each analyzer completes it
    /// by struct update (`Analysis { critical_speed, …, ..Analysis::with_modal(…) }`), naming every
    /// other field, so that none of these absent values reaches a report.
    pub(crate) fn with_modal(
        model: &str,
        units: &str,
        modal: ModalResults,
        options: &Options,
        critical_mode: Option<CriticalMode>,
        wheel_rail_inputs: raildyn::WheelRailSources,
    ) -> Analysis {
        Analysis {
            model: model.to_owned(),
            units: units.to_owned(),
            critical_speed: None,
            critical_speed_bracket: None,
            critical_speed_eigen: None,
            methods_agree: false,
            trusted_method: None,
            trusted_critical_speed: None,
            disagreement: None,
            critical_frequency_hz: None,
            yaw_per_lateral: None,
            phase_deg: None,
            kinematic_wavelength: None,
            kinematic_frequency_per_speed: None,
            approx_critical_speed: None,
            approx_relative_error: None,
            approx_relative_error_undamped: None,
            closed_form: None,
            damped: false,
            max_damping_factor: None,
            stable_at_all_speeds: false,
            explanation: None,
            sensitivities: BTreeMap::new(),
            sensitivities_fd: BTreeMap::new(),
            speed_limit: f64::NAN,
            modal_speeds: modal.speeds,
            modes: modal.modes,
            minimum_damping_ratio: modal.minimum.map(|m| m.0),
            minimum_damping_speed: modal.minimum.map(|m| m.1),
            minimum_damping_mode: modal.minimum.map(|m| m.2),
            min_damping_threshold: options.min_damping,
            min_damping_speed: modal.threshold.map(|t| t.0),
            min_damping_mode: modal.threshold.map(|t| t.1),
            below_threshold_from_start: modal.threshold.is_some_and(|t| t.2),
            critical_mode,
            wheel_rail_inputs,
        }
    }

    /// The first number that is not finite, by name (none may reach a report).
    pub(crate) fn non_finite(&self) -> Option<String> {
        let opt = [
            ("critical_speed", self.critical_speed),
            ("critical_speed_eigen", self.critical_speed_eigen),
            ("critical_frequency_hz", self.critical_frequency_hz),
            ("yaw_per_lateral", self.yaw_per_lateral),
            ("phase_deg", self.phase_deg),
            ("approx_critical_speed", self.approx_critical_speed),
            ("approx_relative_error", self.approx_relative_error),
            ("approx_relative_error_undamped", self.approx_relative_error_undamped),
            ("minimum_damping_ratio", self.minimum_damping_ratio),
            ("min_damping_speed", self.min_damping_speed),
            ("kinematic_wavelength", self.kinematic_wavelength),
            ("max_damping_factor", self.max_damping_factor),
        ];
        if let Some((name, _)) = opt.iter().find(|(_, x)| x.is_some_and(|x| !x.is_finite())) {
            return Some((*name).to_owned());
        }
        for (k, x) in self.sensitivities.iter().chain(&self.sensitivities_fd) {
            if !x.is_finite() {
                return Some(format!("sensitivity to {k}"));
            }
        }
        for m in &self.modes {
            if m.frequency_hz.iter().any(|x| !x.is_finite()) || m.damping_ratio.iter().flatten().any(|x| !x.is_finite())
            {
                return Some(format!("mode {}", m.mode));
            }
        }
        None
    }
}

/// True when two critical speeds agree to [`CRITICAL_SPEED_AGREEMENT`].
pub(crate) fn agree(hurwitz: f64, eigen: f64) -> bool {
    ((hurwitz - eigen) / hurwitz).abs() <= CRITICAL_SPEED_AGREEMENT
}
