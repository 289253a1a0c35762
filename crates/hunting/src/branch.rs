//! Branches of hunting cycles against speed by numeric's pseudo-arclength continuation
//! ([`numeric::continue_periodic_orbits`]), through folds of cycles, and the folds themselves.
//!
//! * Unknowns `(x₀, T, V)`, weighted in the arclength norm by the start cycle's size: the state
//!   by its largest component over the cycle, the period by its period, the speed by the width of
//!   the speed range ([`BranchSettings`]), so that one unit of arclength is about a full change
//!   of amplitude or a full sweep of the range.
//! * Each point's stability is numeric's: every nontrivial Floquet multiplier inside the unit
//!   circle. A fold (`dV/ds` changes sign) is located by Brent's method on `dV/ds` and carries
//!   its own cycle (one multiplier is there 1, double).
//! * The amplitude reported is the hunting crate's: the largest `|y + aψ|` of the reference
//!   wheelset over the cycle ([`crate::cycles::amplitude_over`], one plain integration per point;
//!   for a wheelset with `a = 0`, the range of `y` the continuation's own flow located);
//!   continuation's own measure (the state's max-norm) only ends a branch at the Hopf point,
//!   where it falls below [`BranchSettings::min_state_amplitude`].
//! * Grazings: where the cycle of a wheelset starts (or stops) touching its flange — the largest
//!   `y_w = y + aψ` over the cycle crosses `δ` (or the least crosses `−δ`) — numeric's
//!   continuation locates the cycle whose extreme `y_w` is exactly `±δ` (Brent's method on the
//!   arclength, on the flange's switching functions' ranges over the orbit) and steps across it
//!   (see [`numeric::continue_periodic_orbits`]); each is kept as a [`Grazing`] with its wheelset.
//!   The ends of a profile pair's geometry table are switching surfaces too, and a cycle that
//!   reaches one is recorded the same way ([`GrazedLimit::GeometryTable`]).
//! * A branch ends where the speed leaves the range, at the Hopf point, after
//!   [`BranchSettings::max_points`] points, or where the step falls below its smallest (the
//!   reason is kept in words).

use numeric::{
    Amplitude, BranchStart, ContinuationOptions, ContinuationScales, DVector, Dopri5Options, ShootingOptions,
    StopReason, continue_periodic_orbits,
};

use crate::cycles::{Cycle, amplitude_over};
use crate::model::NonlinearVehicle;

/// One point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// Speed.
    pub speed: f64,
    /// Amplitude of the reference wheelset's lateral displacement.
    pub amplitude: f64,
    /// Period.
    pub period: f64,
    /// Floquet-stable.
    pub stable: bool,
    /// Largest nontrivial multiplier modulus.
    pub max_multiplier: f64,
    /// Periodicity residual `‖x(T) − x₀‖∞`.
    pub residual: f64,
    /// `|μ_trivial − 1|`.
    pub trivial_defect: f64,
    /// A point `x₀` of the cycle.
    pub initial_state: Vec<f64>,
}

impl BranchPoint {
    /// The point of a cycle.
    pub fn of(cycle: &Cycle) -> BranchPoint {
        BranchPoint {
            speed: cycle.speed,
            amplitude: cycle.amplitude,
            period: cycle.period,
            stable: cycle.stable,
            max_multiplier: cycle.max_multiplier,
            residual: cycle.orbit.periodicity_residual,
            trivial_defect: cycle.orbit.multipliers.trivial_defect(),
            initial_state: cycle.orbit.initial_state.as_slice().to_vec(),
        }
    }

    /// The point of a continued orbit, with the hunting amplitude measured along it.
    fn of_continued(
        vehicle: &NonlinearVehicle,
        p: &numeric::BranchPoint,
        reference_axle: usize,
        integrator: &Dopri5Options,
    ) -> Result<BranchPoint, String> {
        let axle = &vehicle.axles()[reference_axle];
        // A wheelset that is a body of its own (offset 0) has y_w = y, whose range over the orbit
        // the continuation's flow has (interior extrema located on the continuous extension);
        // otherwise y + aψ is sampled along one more integration.
        let amplitude = if axle.offset == 0.0 {
            p.range.max[axle.lateral].max(-p.range.min[axle.lateral])
        } else {
            amplitude_over(vehicle, p.initial_state.as_slice(), p.period, p.parameter, reference_axle, integrator)?
        };
        Ok(BranchPoint {
            speed: p.parameter,
            amplitude,
            period: p.period,
            stable: p.stable,
            max_multiplier: p.multipliers.max_nontrivial_modulus(),
            residual: p.periodicity_residual,
            trivial_defect: p.multipliers.trivial_defect(),
            initial_state: p.initial_state.as_slice().to_vec(),
        })
    }
}

/// A fold (saddle-node) of cycles on a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Fold {
    /// The cycle at the fold.
    pub point: BranchPoint,
    /// The index of the branch point before it.
    pub after: usize,
    /// Located by Brent's method on `dV/ds`; `false`: the root finder failed and `point` is the
    /// bracketing branch point nearer the fold.
    pub refined: bool,
}

/// What a grazing cycle touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GrazedLimit {
    /// The flange: `y_w = ±δ`.
    Flange,
    /// The end of the profile pair's geometry table, `y_w = ±range`, beyond which only the flange acts.
    GeometryTable,
}

impl GrazedLimit {
    /// `"flange"` or `"geometry_table_end"`.
    pub fn name(self) -> &'static str {
        match self {
            GrazedLimit::Flange => "flange",
            GrazedLimit::GeometryTable => "geometry_table_end",
        }
    }
}

/// A grazing on a branch: the cycle at which a wheelset's extreme lateral displacement `y_w`
/// over the cycle equals a limit `±δ` (or `±range` of a geometry table), between two branch
/// points.
#[derive(Clone, Debug, PartialEq)]
pub struct Grazing {
    /// The cycle there (amplitude of the reference wheelset, as every branch point).
    pub point: BranchPoint,
    /// The index of the branch point before it.
    pub after: usize,
    /// The wheelset (index into [`NonlinearVehicle::axles`]).
    pub axle: usize,
    /// Its name.
    pub wheelset: String,
    /// What it touches.
    pub limit: GrazedLimit,
    /// The value of `y_w` touched (`+δ` or `−δ`, file length unit).
    pub touches: f64,
    /// The cycle's largest `y_w` is the one at the limit (`false`: its least).
    pub maximum: bool,
    /// Located by the root finder; `false`: it failed and `point` is the branch point past it.
    pub refined: bool,
}

impl Grazing {
    /// In words: which wheelset touches what at which speed.
    pub fn describe(&self) -> String {
        let what = match self.limit {
            GrazedLimit::Flange => "the flange",
            GrazedLimit::GeometryTable => "the end of the geometry table",
        };
        let extreme = if self.maximum { "largest" } else { "least" };
        format!(
            "{} ({}): the cycle's {extreme} y + aψ reaches {what} at y + aψ = {}",
            self.wheelset,
            if self.axle == 0 { "the leading wheelset".to_owned() } else { format!("wheelset {}", self.axle + 1) },
            sigfig::sig(self.touches, 4)
        )
    }
}

/// Why a branch ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BranchEnd {
    /// The speed left the range.
    SpeedRange,
    /// The cycle shrank into the Hopf point.
    HopfPoint,
    /// [`BranchSettings::max_points`] points were computed.
    MaxPoints,
    /// The continuation step fell below its smallest; the last failure in words.
    StepTooSmall(String),
}

impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BranchEnd::SpeedRange => write!(f, "end of the speed range"),
            BranchEnd::HopfPoint => write!(f, "the amplitude fell to the Hopf point's"),
            BranchEnd::MaxPoints => write!(f, "the largest number of points"),
            BranchEnd::StepTooSmall(e) => write!(f, "the continuation step fell below its smallest ({e})"),
        }
    }
}

/// A continued branch.
#[derive(Clone, Debug)]
pub struct Branch {
    /// Where it started, in words.
    pub origin: String,
    /// Its points in the order followed (arclength order, through folds).
    pub points: Vec<BranchPoint>,
    /// The folds located between them.
    pub folds: Vec<Fold>,
    /// The grazings located between them, in the order followed.
    pub grazings: Vec<Grazing>,
    /// Why it ended.
    pub end: BranchEnd,
    /// The family of cycles it belongs to, once labelled ([`crate::families`]).
    pub family: Option<crate::families::Family>,
}

/// The wheelset, the limit and the value of `y_w` of switching surface `surface` of `vehicle`
/// (the order of model.rs: two flange surfaces `y_w − δ`, `y_w + δ` per wheelset, then with a
/// profile pair two per wheelset at the table's ends).
fn surface_meaning(vehicle: &NonlinearVehicle, surface: usize) -> Option<(usize, GrazedLimit, f64)> {
    let axles = vehicle.axles().len();
    let mut limits = Vec::new();
    if let Some(f) = vehicle.nonlinearity().flange {
        limits.push((GrazedLimit::Flange, f.clearance));
    }
    if let crate::WheelRailGeometry::Profiles(p) = vehicle.geometry() {
        limits.push((GrazedLimit::GeometryTable, p.range));
    }
    let (limit, value) = *limits.get(surface / (2 * axles))?;
    let within = surface % (2 * axles);
    let sign = if within.is_multiple_of(2) { 1.0 } else { -1.0 };
    Some((within / 2, limit, sign * value))
}

/// Settings of [`continue_branch`].
#[derive(Clone, Debug)]
pub struct BranchSettings {
    /// The speeds `(low, high)` the branch stays within.
    pub speed_range: (f64, f64),
    /// The largest step in speed units along a branch flat in amplitude (the arclength step is
    /// this over the range's width).
    pub max_speed_step: f64,
    /// The state's max-norm below which the branch has reached the Hopf point.
    pub min_state_amplitude: f64,
    /// Arclength weights of the state and the period (the speed's is the range's width).
    pub state_scale: f64,
    /// See `state_scale`.
    pub period_scale: f64,
    /// Largest number of points of a branch.
    pub max_points: usize,
    /// The wheelset whose amplitude is reported.
    pub reference_axle: usize,
    /// Shooting and integration criteria of the corrector.
    pub shooting: ShootingOptions,
}

impl BranchSettings {
    /// The start and the options of numeric's continuation that [`continue_branch`] runs from the
    /// cycle `start` towards increasing (`increasing_speed`) or decreasing speed: the largest
    /// arclength step is [`max_speed_step`](Self::max_speed_step) over the range's width, the
    /// first a quarter of it and the smallest 10⁻⁴ of it, four corrector iterations are aimed at,
    /// and the amplitude that ends a branch is the state's max-norm about zero.
    pub fn continuation(&self, start: &Cycle, increasing_speed: bool) -> (BranchStart, ContinuationOptions) {
        let width = self.speed_range.1 - self.speed_range.0;
        let max_step = self.max_speed_step / width;
        let options = ContinuationOptions {
            shooting: self.shooting.clone(),
            initial_step: 0.25 * max_step,
            min_step: 1e-4 * max_step,
            max_step,
            target_iterations: 4,
            parameter_range: self.speed_range,
            amplitude_range: (self.min_state_amplitude, f64::INFINITY),
            max_points: self.max_points,
            scales: ContinuationScales { state: self.state_scale, period: self.period_scale, parameter: width },
            amplitude: Amplitude::MaxNormAbout(Some(DVector::zeros(start.orbit.initial_state.len()))),
        };
        let begin = BranchStart::Cycle {
            state: start.orbit.initial_state.clone(),
            period: start.period,
            parameter: start.speed,
            increasing_parameter: increasing_speed,
        };
        (begin, options)
    }
}

/// Continues the branch through the cycle `start` towards increasing (`increasing_speed`) or
/// decreasing speed, through any fold, until it ends (see the module documentation).
///
/// # Errors
/// When the start cycle cannot be corrected or an amplitude cannot be integrated.
pub fn continue_branch(
    vehicle: &NonlinearVehicle,
    start: &Cycle,
    increasing_speed: bool,
    settings: &BranchSettings,
    origin: &str,
) -> Result<Branch, String> {
    let (begin, options) = settings.continuation(start, increasing_speed);
    let continued = continue_periodic_orbits(vehicle, &begin, &options)
        .map_err(|e| format!("continuing the cycle at V = {}: {e}", sigfig::sig(start.speed, 6)))?;
    let integrator = &settings.shooting.flow.integrator;
    let point = |p: &numeric::BranchPoint| BranchPoint::of_continued(vehicle, p, settings.reference_axle, integrator);
    let points = continued.points.iter().map(point).collect::<Result<Vec<_>, _>>()?;
    let folds = continued
        .folds
        .iter()
        .map(|f| Ok(Fold { point: point(&f.point)?, after: f.after, refined: f.refined }))
        .collect::<Result<Vec<_>, String>>()?;
    let mut grazings = Vec::new();
    for g in &continued.grazings {
        let Some((axle, limit, touches)) = surface_meaning(vehicle, g.surface) else { continue };
        grazings.push(Grazing {
            point: point(&g.point)?,
            after: g.after,
            axle,
            wheelset: vehicle.axles()[axle].name.clone(),
            limit,
            touches,
            maximum: g.maximum,
            refined: g.refined,
        });
    }
    let end = match continued.stop {
        StopReason::ParameterRange => BranchEnd::SpeedRange,
        StopReason::AmplitudeRange => BranchEnd::HopfPoint,
        StopReason::MaxPoints => BranchEnd::MaxPoints,
        StopReason::StepTooSmall(e) => BranchEnd::StepTooSmall(e.to_string()),
    };
    Ok(Branch { origin: origin.into(), points, folds, grazings, end, family: None })
}

/// The lowest speed at which a stable cycle of `branch` exists, and how it was found: the
/// lowest of its stable points and of the folds next to a stable point; `None` when the branch
/// has no stable point.
pub fn lowest_stable_speed(branch: &Branch) -> Option<(f64, Option<&Fold>)> {
    let stable_point = branch.points.iter().filter(|p| p.stable).map(|p| p.speed).fold(f64::INFINITY, f64::min);
    let stable_fold = branch
        .folds
        .iter()
        .filter(|f| branch.points[f.after].stable || branch.points.get(f.after + 1).is_some_and(|p| p.stable))
        .min_by(|a, b| a.point.speed.total_cmp(&b.point.speed));
    match stable_fold {
        Some(f) if f.point.speed <= stable_point => Some((f.point.speed, Some(f))),
        _ if stable_point.is_finite() => Some((stable_point, None)),
        _ => None,
    }
}
