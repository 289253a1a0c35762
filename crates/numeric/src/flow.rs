//! The flow of a [`VectorField`] `x' = f(x, p)`, with its sensitivities and with event location
//! on the switching surfaces.
//!
//! Owns two integrations, both stepped by the crate's one Dormand–Prince 5(4) step (shared with
//! [`dopri5`](crate::dopri5)) with its fourth-order continuous extension:
//!
//! * [`flow`]: `x(T)` from `x(0) = x₀` at a fixed `p`, with the variational equations alongside,
//!   `Φ' = f_x Φ`, `Φ(0) = I` and `ξ' = f_x ξ + f_p`, `ξ(0) = 0`, so that `Φ(T) = ∂x(T)/∂x₀` and
//!   `ξ(T) = ∂x(T)/∂p` (both exact up to the integration error, no finite differences);
//!   error control takes the state and the sensitivities as two groups and bounds each.
//! * [`simulate`]: the plain flow of `x' = f(x, p(t))` under a time-dependent parameter (a slow
//!   ramp, say), handing every accepted step to an observer ([`StepView`]: the step's ends, the
//!   continuous extension in between, the extrema of a component inside it), which may stop it.
//!
//! Event location. After every accepted step the switching functions `σᵢ` are evaluated at its
//! end; a sign change against the side the trajectory is on is a crossing. Its time is the root
//! of `σᵢ(x̃(t))` on the continuous extension `x̃` (Brent's method, to 10⁻¹⁴ of the step), and the
//! step is then *redone* from its start with the shortened length, so that it ends on the surface
//! and no step ever integrates across a kink of `f_x`; the next step starts there. Since `f` is
//! continuous across the surfaces (the contract of [`VectorField`]) the saltation matrix is the
//! identity and `Φ`, `ξ` carry on unchanged. Of several crossings in one step the earliest is
//! taken. A trajectory that enters and leaves a surface inside one step (no sign change at its
//! ends: a near-grazing excursion) is caught too: where the rate `dσᵢ/dθ` along the continuous
//! extension changes sign between the step's ends, its zero `θ*` (Brent) is the interior
//! extremum of `σᵢ`, and if `σᵢ(x̃(θ*))` lies on the far side the crossing is located on
//! `[0, θ*]`. Without this the flow would jump (by the excursion's whole effect) as a step end
//! happens to fall inside it or not, and a Newton iteration on it could not converge near a
//! grazing orbit. The rate is the central difference of `σ` along the extension's tangent
//! (exact for a linear `σ`), computed once per step at its end: the rate at a step's start is
//! the previous step's end rate rescaled (first same as last), and `σ` at both ends is the value
//! event location has computed anyway. The same extrema give every surface's range `[min σᵢ, max σᵢ]`
//! over the trajectory ([`Flow::switching_range`]), from which a grazing (`max σᵢ` or `min σᵢ`
//! crossing zero along a family of orbits) is detected. Assumed: at most one interior extremum
//! of each `σᵢ` per step (as for the components' extrema).

use std::ops::{ControlFlow, Range};

use nalgebra::{DMatrix, DVector};

use crate::critical::brent;
use crate::error::{NumericError, Result, ensure_dimension, ensure_finite};
use crate::integrate::{
    Dopri5Core, Dopri5Options, MAX_FACTOR, MIN_FACTOR, RightHandSide, SAFETY, Trajectory, validate_options,
};
use crate::vector_field::VectorField;

/// Settings of [`flow`]: the integrator's (tolerances, step limits, step budget) and whether to
/// keep the trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowOptions {
    /// Tolerances and step limits (default `rtol = 1e-10`, `atol = 1e-12`, 10⁶ steps).
    pub integrator: Dopri5Options,
    /// Keep the state at the start, at every accepted step and on every switching surface.
    pub record_trajectory: bool,
}

impl Default for FlowOptions {
    fn default() -> Self {
        Self {
            integrator: Dopri5Options { rtol: 1e-10, atol: 1e-12, max_steps: 1_000_000, ..Dopri5Options::default() },
            record_trajectory: false,
        }
    }
}

/// A crossing of switching surface `surface` at `time`, on which a step ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchingEvent {
    /// The time of the crossing.
    pub time: f64,
    /// The index `i` of the surface `σᵢ = 0`.
    pub surface: usize,
}

/// Work done by an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegrationStatistics {
    /// Accepted steps (a step shortened onto a surface counts once).
    pub steps: usize,
    /// Steps rejected by error control.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations (of the augmented system, for [`flow`]).
    pub evaluations: usize,
}

/// The componentwise range of a trajectory, interior extrema included (located on the
/// continuous extension where a component's derivative changes sign inside a step).
#[derive(Debug, Clone, PartialEq)]
pub struct StateRange {
    /// `minₜ xᵢ(t)` for every component.
    pub min: DVector<f64>,
    /// `maxₜ xᵢ(t)` for every component.
    pub max: DVector<f64>,
}

impl StateRange {
    fn new(x: &[f64]) -> Self {
        Self { min: DVector::from_column_slice(x), max: DVector::from_column_slice(x) }
    }

    fn include(&mut self, i: usize, value: f64) {
        self.min[i] = self.min[i].min(value);
        self.max[i] = self.max[i].max(value);
    }

    /// `maxₜ ‖x(t) − centre‖∞`, the max-norm amplitude about `centre`.
    pub fn max_norm_about(&self, centre: &[f64]) -> f64 {
        (0..self.min.len())
            .map(|i| (self.max[i] - centre[i]).abs().max((self.min[i] - centre[i]).abs()))
            .fold(0.0, f64::max)
    }
}

/// The result of [`flow`] over `[0, T]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Flow {
    /// `x(T)`.
    pub state: DVector<f64>,
    /// `Φ(T) = ∂x(T)/∂x₀` (the monodromy matrix when `x₀` lies on a periodic orbit of period `T`).
    pub state_transition: DMatrix<f64>,
    /// `ξ(T) = ∂x(T)/∂p`.
    pub parameter_sensitivity: DVector<f64>,
    /// `f(x(T), p)`.
    pub derivative: DVector<f64>,
    /// The range of `x(t)` over `[0, T]`.
    pub range: StateRange,
    /// The range of every switching function `σᵢ(x(t))` over `[0, T]` (component `i` is surface
    /// `i`; empty for a smooth field): interior extrema included wherever one could reach the
    /// surface (so an extreme value near zero is exact to the integration); an extremum far
    /// from it is bounded by the step ends, whose sign it has.
    pub switching_range: StateRange,
    /// Every crossing of a switching surface, in time order.
    pub events: Vec<SwitchingEvent>,
    /// The trajectory, if [`FlowOptions::record_trajectory`] was set.
    pub trajectory: Option<Trajectory>,
    /// Steps and evaluations.
    pub statistics: IntegrationStatistics,
}

/// A local extremum of one component inside a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    /// When it occurs.
    pub time: f64,
    /// The component's value there.
    pub value: f64,
    /// A maximum (`true`) or a minimum.
    pub maximum: bool,
}

/// One accepted step `[t₀, t₁]` as an observer of [`simulate`] sees it.
pub struct StepView<'a> {
    core: &'a Dopri5Core,
    start: &'a [f64],
    t0: f64,
    t1: f64,
    h: f64,
    event: Option<usize>,
}

impl StepView<'_> {
    /// The step's start time `t₀`.
    pub fn start_time(&self) -> f64 {
        self.t0
    }

    /// The step's end time `t₁`.
    pub fn end_time(&self) -> f64 {
        self.t1
    }

    /// `x(t₀)`.
    pub fn start_state(&self) -> &[f64] {
        self.start
    }

    /// `x(t₁)`.
    pub fn end_state(&self) -> &[f64] {
        &self.core.y_new[..self.start.len()]
    }

    /// The surface the step ended on, if it was shortened onto one.
    pub fn event(&self) -> Option<usize> {
        self.event
    }

    /// The continuous extension `x̃(t)`, `t ∈ [t₀, t₁]` (clamped), written into `out`.
    pub fn state_at(&self, t: f64, out: &mut [f64]) {
        let theta = ((t - self.t0) / self.h).clamp(0.0, 1.0);
        let n = self.start.len().min(out.len());
        self.core.dense(self.start, self.h, theta, 0..n, &mut out[..n]);
    }

    /// The interior extremum of component `i` in this step: where the derivative of the
    /// continuous extension changes sign between the ends (at most one per step is seen).
    pub fn extremum(&self, i: usize) -> Option<Extremum> {
        if i >= self.start.len() {
            return None;
        }
        let (d0, d1) = (self.core.stages[0][i], self.core.stages[6][i]);
        if (d0 * d1).is_nan() || d0 * d1 >= 0.0 {
            return None;
        }
        let derivative = |theta: f64| Ok(self.core.dense_derivative(self.start, self.h, theta, i));
        let (theta, _) = brent(derivative, (0.0, d0 * self.h), (1.0, d1 * self.h), None, |_| 1e-14, 200).ok()?;
        let mut value = [0.0];
        self.core.dense(self.start, self.h, theta, i..i + 1, &mut value);
        Some(Extremum { time: self.t0 + theta * self.h, value: value[0], maximum: d0 > 0.0 })
    }
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Where it ended: the final time, or the end of the step at which the observer stopped it.
    pub time: f64,
    /// `x` there.
    pub state: DVector<f64>,
    /// Whether the observer stopped it before the final time.
    pub stopped_early: bool,
    /// Every crossing of a switching surface.
    pub events: Vec<SwitchingEvent>,
    /// The range of every switching function over the run (as [`Flow::switching_range`]).
    pub switching_range: StateRange,
    /// Steps and evaluations.
    pub statistics: IntegrationStatistics,
}

/// `x(T)`, `Φ(T)`, `ξ(T)` and `f(x(T), p)` of `x' = f(x, p)` from `x(0) = x0`, locating every
/// crossing of a switching surface (see the module documentation).
///
/// # Errors
/// [`NumericError::DimensionMismatch`] if `x0` does not have the field's dimension;
/// [`NumericError::NonFinite`] for a non-finite `x0`, `p`, `duration` or a non-finite value of
/// `f`, `f_x` or `f_p` along the way; [`NumericError::InvalidInterval`] unless `duration > 0`;
/// [`NumericError::InvalidArgument`] for bad tolerances; [`NumericError::IntegrationFailed`]
/// on step-size underflow or an exhausted step budget.
pub fn flow<F: VectorField + ?Sized>(
    field: &F,
    x0: &[f64],
    parameter: f64,
    duration: f64,
    options: &FlowOptions,
) -> Result<Flow> {
    let n = field.dimension();
    ensure_dimension("initial state length", n, x0.len())?;
    ensure_finite(x0, "initial state")?;
    ensure_finite([parameter].iter(), "parameter")?;
    validate_duration(0.0, duration)?;
    let max_step = validate_options(&options.integrator, duration)?;

    let total = n + n * n + n;
    let mut y = vec![0.0; total];
    y[..n].copy_from_slice(x0);
    for i in 0..n {
        y[n + i * n + i] = 1.0;
    }
    let mut jacobian = DMatrix::zeros(n, n);
    let mut sparse = SparseColumns::default();
    let mut rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> Result<()> {
        let (x, rest) = y.split_at(n);
        let (phi, xi) = rest.split_at(n * n);
        let (dx, dr) = out.split_at_mut(n);
        let (dphi, dxi) = dr.split_at_mut(n * n);
        field.evaluate_with_derivatives(x, parameter, dx, &mut jacobian, dxi);
        ensure_finite(dx.iter(), "vector field f(x, p)")?;
        ensure_finite(jacobian.iter(), "Jacobian ∂f/∂x")?;
        ensure_finite(dxi.iter(), "parameter derivative ∂f/∂p")?;
        dphi.fill(0.0);
        if sparse.load(&jacobian) {
            sparse.multiply_add(phi, dphi);
            sparse.multiply_add(xi, dxi);
        } else {
            multiply_add(&jacobian, phi, dphi);
            multiply_add(&jacobian, xi, dxi);
        }
        Ok(())
    };

    let mut range = StateRange::new(x0);
    let mut trajectory = options.record_trajectory.then(|| Trajectory {
        times: vec![0.0],
        states: vec![DVector::from_column_slice(x0)],
        evaluations: 0,
        rejected_steps: 0,
    });
    let mut observer = |step: &StepView<'_>| {
        for i in 0..n {
            range.include(i, step.end_state()[i]);
            if let Some(extremum) = step.extremum(i) {
                range.include(i, extremum.value);
            }
        }
        if let Some(trajectory) = &mut trajectory {
            trajectory.times.push(step.end_time());
            trajectory.states.push(DVector::from_column_slice(step.end_state()));
        }
        ControlFlow::Continue(())
    };
    let groups = [0..n, n..total];
    let problem = Problem { n, groups: &groups, options: &options.integrator, max_step };
    let outcome = problem.drive(&mut rhs, field, 0.0, duration, &mut y, &mut observer)?;

    let mut derivative = DVector::zeros(n);
    field.evaluate(&y[..n], parameter, derivative.as_mut_slice());
    ensure_finite(derivative.iter(), "vector field f(x, p)")?;
    if let Some(trajectory) = &mut trajectory {
        trajectory.evaluations = outcome.statistics.evaluations;
        trajectory.rejected_steps = outcome.statistics.rejected_steps;
    }
    Ok(Flow {
        state: DVector::from_column_slice(&y[..n]),
        state_transition: DMatrix::from_column_slice(n, n, &y[n..n + n * n]),
        parameter_sensitivity: DVector::from_column_slice(&y[n + n * n..]),
        derivative,
        range,
        switching_range: outcome.switching_range,
        events: outcome.events,
        trajectory,
        statistics: outcome.statistics,
    })
}

/// Integrates `x' = f(x, p(t))` from `x(t₀) = x0` to `t_end`, locating every crossing of a
/// switching surface, and calls `observer` with every accepted step; it stops early when the
/// observer returns [`ControlFlow::Break`].
///
/// No sensitivities and no allocation per step: the cost is six evaluations of `f` and `O(n)`
/// arithmetic per step.
///
/// # Errors
/// As [`flow`]; a non-finite `p(t)` is reported as [`NumericError::NonFinite`].
pub fn simulate<F, P, O>(
    field: &F,
    x0: &[f64],
    (t0, t_end): (f64, f64),
    parameter: P,
    options: &Dopri5Options,
    mut observer: O,
) -> Result<Simulation>
where
    F: VectorField + ?Sized,
    P: Fn(f64) -> f64,
    O: FnMut(&StepView<'_>) -> ControlFlow<()>,
{
    let n = field.dimension();
    ensure_dimension("initial state length", n, x0.len())?;
    ensure_finite(x0, "initial state")?;
    validate_duration(t0, t_end)?;
    let max_step = validate_options(options, t_end - t0)?;
    let mut rhs = |t: f64, x: &[f64], out: &mut [f64]| -> Result<()> {
        let p = parameter(t);
        ensure_finite([p].iter(), "parameter p(t)")?;
        field.evaluate(x, p, out);
        ensure_finite(out.iter(), "vector field f(x, p)")
    };
    let mut y = x0.to_vec();
    let whole = 0..n;
    let problem = Problem { n, groups: std::slice::from_ref(&whole), options, max_step };
    let outcome = problem.drive(&mut rhs, field, t0, t_end, &mut y, &mut observer)?;
    Ok(Simulation {
        time: outcome.time,
        state: DVector::from_vec(y),
        stopped_early: outcome.stopped_early,
        events: outcome.events,
        switching_range: outcome.switching_range,
        statistics: outcome.statistics,
    })
}

fn validate_duration(t0: f64, t_end: f64) -> Result<()> {
    ensure_finite([t0, t_end].iter(), "integration interval")?;
    if t0 >= t_end {
        return Err(NumericError::InvalidInterval { lower: t0, upper: t_end });
    }
    Ok(())
}

/// What an integration of an (augmented) system whose first `n` components are the state needs.
struct Problem<'a> {
    n: usize,
    groups: &'a [Range<usize>],
    options: &'a Dopri5Options,
    max_step: f64,
}

struct Outcome {
    time: f64,
    stopped_early: bool,
    events: Vec<SwitchingEvent>,
    switching_range: StateRange,
    statistics: IntegrationStatistics,
}

/// An excursion across a surface inside a step is located when it goes deeper than this
/// fraction of `|σᵢ|` at the step's ends; a shallower one (a tangency to rounding) is not, its
/// effect on the flow being of that order times the field's jump in slope.
const EXCURSION_DEPTH: f64 = 1e-9;

/// Brent's tolerance on the fraction θ of a step at which a switching function is extremal.
const EXTREMUM_TOLERANCE: f64 = 1e-12;

/// How far past the nearer end of a step, in units of the largest end rate `|dσ/dθ|`, an interior
/// extremum of `σ` is searched for (a step's extension is a quartic close to its Taylor
/// polynomial, whose excursion past an end is at most about half the end rate).
const EXTREMUM_REACH: f64 = 2.0;

/// The fraction of θ by which the rate `dσ/dθ` is differenced along the extension's tangent.
const RATE_INCREMENT: f64 = 1e-6;

/// Scratch space of [`switching_extrema`] (allocated once per integration).
struct SwitchingScratch {
    point: Vec<f64>,
    tangent: Vec<f64>,
    probe: Vec<f64>,
    plus: Vec<f64>,
    minus: Vec<f64>,
    start: Vec<f64>,
    end: Vec<f64>,
    rates: Vec<f64>,
    /// `σ` at an extremum found.
    values: Vec<f64>,
    /// `dσ/dt` at the end of the last step given to [`switching_extrema`].
    end_rate: Vec<f64>,
}

impl SwitchingScratch {
    fn new(n: usize, surfaces: usize) -> Self {
        Self {
            point: vec![0.0; n],
            tangent: vec![0.0; n],
            probe: vec![0.0; n],
            plus: vec![0.0; surfaces],
            minus: vec![0.0; surfaces],
            start: vec![0.0; surfaces],
            end: vec![0.0; surfaces],
            rates: vec![0.0; surfaces],
            values: vec![0.0; surfaces],
            end_rate: vec![0.0; surfaces],
        }
    }

    /// `dσᵢ/dθ` of every surface at `θ` of the step `(y, h)` into `rates`, and `x̃(θ)` into `point`.
    fn rates<F: VectorField + ?Sized>(
        &mut self,
        field: &F,
        core: &Dopri5Core,
        y: &[f64],
        h: f64,
        theta: f64,
        rates: &mut [f64],
    ) {
        let n = self.point.len();
        if theta == 0.0 || theta == 1.0 {
            // The continuous extension is Hermite at the step's ends: x̃(0) = y₀, x̃′(0) = h k₁,
            // x̃(1) = y₁, x̃′(1) = h k₇. Every step asks for its end, so no dense evaluation there.
            let (x, k) = if theta == 0.0 { (y, &core.stages[0]) } else { (&core.y_new[..], &core.stages[6]) };
            self.point.copy_from_slice(&x[..n]);
            for (t, k) in self.tangent.iter_mut().zip(&k[..n]) {
                *t = h * k;
            }
        } else {
            core.dense(y, h, theta, 0..n, &mut self.point);
            for i in 0..n {
                self.tangent[i] = core.dense_derivative(y, h, theta, i);
            }
        }
        for (sign, out) in [(1.0, &mut self.plus), (-1.0, &mut self.minus)] {
            for i in 0..n {
                self.probe[i] = self.point[i] + sign * RATE_INCREMENT * self.tangent[i];
            }
            field.switching(&self.probe, out);
        }
        for (k, rate) in rates.iter_mut().enumerate() {
            *rate = (self.plus[k] - self.minus[k]) / (2.0 * RATE_INCREMENT);
        }
    }
}

/// The interior extremum `(θ*, σᵢ(x̃(θ*)))` of every switching function on the step `(y, h)`
/// whose rate changes sign between the step's ends, else `None`, into `extrema` (see the module
/// documentation).
///
/// `at_start`, `at_end` are `σ(y₀)`, `σ(y₁)`, which the caller has. The rate `dσ/dθ` at the end
/// is computed (into [`SwitchingScratch::end_rate`], per unit time); the one at the start is
/// `h` times `start_rate`, the rate per unit time at `y₀`, which is the previous step's end rate:
/// `y₀` and `k₁` are the previous step's `y₁` and `k₇` (first same as last), so the tangent
/// `h k₁` is the previous one scaled by `h/h₋`, and for an affine `σ` (the central difference is
/// exact for it) the scaled rate is the one a fresh difference gives, up to rounding.
#[allow(clippy::too_many_arguments)]
fn switching_extrema<F: VectorField + ?Sized>(
    field: &F,
    core: &Dopri5Core,
    y: &[f64],
    h: f64,
    scratch: &mut SwitchingScratch,
    extrema: &mut [Option<(f64, f64)>],
    (at_start, at_end): (&[f64], &[f64]),
    start_rate: &[f64],
) -> Result<()> {
    let mut start = std::mem::take(&mut scratch.start);
    let mut end = std::mem::take(&mut scratch.end);
    let mut rates = std::mem::take(&mut scratch.rates);
    for (s, r) in start.iter_mut().zip(start_rate) {
        *s = h * r;
    }
    scratch.rates(field, core, y, h, 1.0, &mut end);
    for (e, r) in scratch.end_rate.iter_mut().zip(&end) {
        *e = r / h;
    }
    let mut outcome = Ok(());
    for (i, extremum) in extrema.iter_mut().enumerate() {
        *extremum = None;
        // (A NaN product is no sign change either.)
        if start[i] * end[i] >= 0.0 || (start[i] * end[i]).is_nan() {
            continue;
        }
        // An extremum cannot go further past the nearer end's value than the rate allows over the
        // step (dσ/dθ for θ ∈ [0, 1]): one that cannot reach the surface is not searched (its
        // range is then bounded by the step ends, whose sign it has).
        let nearer = at_start[i].abs().min(at_end[i].abs());
        if nearer > EXTREMUM_REACH * start[i].abs().max(end[i].abs()) {
            continue;
        }
        let rate = |theta: f64| -> Result<f64> {
            scratch.rates(field, core, y, h, theta, &mut rates);
            Ok(rates[i])
        };
        let theta = match brent(rate, (0.0, start[i]), (1.0, end[i]), None, |_| EXTREMUM_TOLERANCE, 100) {
            Ok((theta, _)) => theta,
            Err(e) => {
                outcome = Err(e);
                break;
            }
        };
        core.dense(y, h, theta, 0..scratch.point.len(), &mut scratch.point);
        field.switching(&scratch.point, &mut scratch.values);
        if let Err(e) = ensure_finite(scratch.values.iter(), "switching function σ(x)") {
            outcome = Err(e);
            break;
        }
        *extremum = Some((theta, scratch.values[i]));
    }
    (scratch.start, scratch.end, scratch.rates) = (start, end, rates);
    outcome
}

/// Brent's tolerance on the fraction θ of a step at which a surface is crossed.
const EVENT_TOLERANCE: f64 = 1e-14;

impl Problem<'_> {
    /// The adaptive loop with event location; `y` holds the start and, on return, the end.
    fn drive<R, F, O>(
        &self,
        rhs: &mut R,
        field: &F,
        t0: f64,
        t_end: f64,
        y: &mut [f64],
        observer: &mut O,
    ) -> Result<Outcome>
    where
        R: RightHandSide,
        F: VectorField + ?Sized,
        O: FnMut(&StepView<'_>) -> ControlFlow<()>,
    {
        let (n, options) = (self.n, self.options);
        let surfaces = field.switching_count();
        let mut core = Dopri5Core::new(y.len());
        let mut t = t0;
        core.start(rhs, t, y)?;
        let mut h = match options.initial_step {
            Some(h) => h,
            None => core.initial_step(rhs, t, y, options.rtol, options.atol, self.groups)?,
        }
        .min(self.max_step)
        .min(t_end - t0);

        // σ at the current point, and the side (±1; 0 while on a surface) the trajectory is on.
        let mut sigma = vec![0.0; surfaces];
        let mut sigma_end = vec![0.0; surfaces];
        let mut dense = vec![0.0; n];
        let mut probe = vec![0.0; surfaces];
        field.switching(&y[..n], &mut sigma);
        ensure_finite(sigma.iter(), "switching function σ(x)")?;
        let mut side: Vec<f64> = sigma.iter().map(|&s| side_of(s)).collect();

        let mut switching_range = StateRange::new(&sigma);
        let mut scratch = SwitchingScratch::new(n, surfaces);
        // dσ/dt at the current point: from here on each accepted step's end rate (first same as last).
        let mut start_rate = vec![0.0; surfaces];
        if surfaces > 0 {
            scratch.rates(field, &core, y, h, 0.0, &mut start_rate);
            start_rate.iter_mut().for_each(|r| *r /= h);
        }
        let mut extrema = vec![None; surfaces];
        let mut events = Vec::new();
        let mut statistics = IntegrationStatistics::default();
        let mut last_rejected = false;
        for _ in 0..options.max_steps {
            if t >= t_end {
                statistics.evaluations = core.evaluations;
                return Ok(Outcome { time: t, stopped_early: false, events, switching_range, statistics });
            }
            let final_step = t + 1.01 * h >= t_end;
            if final_step {
                h = t_end - t;
            }
            if h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(NumericError::IntegrationFailed { time: t, reason: "step size underflow" });
            }
            let mut t_new = if final_step { t_end } else { t + h };
            core.attempt(rhs, t, y, h, t_new)?;
            let error_norm = core.error_norm(y, h, options.rtol, options.atol, self.groups);
            let mut factor = if error_norm == 0.0 { MAX_FACTOR } else { SAFETY * error_norm.powf(-0.2) };
            factor = factor.clamp(MIN_FACTOR, if last_rejected { 1.0 } else { MAX_FACTOR });
            if error_norm.is_nan() || error_norm > 1.0 {
                statistics.rejected_steps += 1;
                last_rejected = true;
                h = (h * factor).min(self.max_step);
                continue;
            }
            last_rejected = false;

            let mut event = None;
            let mut step = h;
            if surfaces > 0 {
                field.switching(&core.y_new[..n], &mut sigma_end);
                ensure_finite(sigma_end.iter(), "switching function σ(x)")?;
                switching_extrema(field, &core, y, h, &mut scratch, &mut extrema, (&sigma, &sigma_end), &start_rate)?;
                let mut earliest: Option<(f64, usize)> = None;
                for i in 0..surfaces {
                    if side[i] == 0.0 {
                        side[i] = side_of(sigma_end[i]);
                        continue;
                    }
                    // Crossed at the end, or across and back inside the step (an excursion).
                    let far = if sigma_end[i] * side[i] < 0.0 {
                        (1.0, sigma_end[i])
                    } else {
                        // Only from a start strictly on this side, and deeper than the noise of
                        // the step's values (else a grazing tangency would be re-entered forever).
                        let depth = EXCURSION_DEPTH * (sigma[i].abs() + sigma_end[i].abs());
                        match extrema[i] {
                            Some((theta, value)) if sigma[i] * side[i] > 0.0 && -value * side[i] > depth => {
                                (theta, value)
                            }
                            _ => continue,
                        }
                    };
                    // At the start the trajectory is on `side[i]`, if only by rounding just after
                    // landing on this surface.
                    let start = if sigma[i] * side[i] > 0.0 { sigma[i] } else { side[i] * f64::MIN_POSITIVE };
                    let crossing = |theta: f64| -> Result<f64> {
                        core.dense(y, h, theta, 0..n, &mut dense);
                        field.switching(&dense, &mut probe);
                        Ok(probe[i])
                    };
                    let (theta, _) = brent(crossing, (0.0, start), far, None, |_| EVENT_TOLERANCE, 200)?;
                    if earliest.is_none_or(|(first, _)| theta < first) {
                        earliest = Some((theta, i));
                    }
                }
                if let Some((theta, i)) = earliest {
                    side[i] = -side[i];
                    step = theta * h;
                    if step <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                        // Crossed at the step's start (a re-crossing by rounding): only the side
                        // changes; the step is tried again from the same point.
                        events.push(SwitchingEvent { time: t, surface: i });
                        continue;
                    }
                    t_new = t + step;
                    core.attempt(rhs, t, y, step, t_new)?;
                    events.push(SwitchingEvent { time: t_new, surface: i });
                    event = Some(i);
                    field.switching(&core.y_new[..n], &mut sigma_end);
                    ensure_finite(sigma_end.iter(), "switching function σ(x)")?;
                    let ends = (&sigma[..], &sigma_end[..]);
                    switching_extrema(field, &core, y, step, &mut scratch, &mut extrema, ends, &start_rate)?;
                }
                // σ at the step's end, where the next starts.
                sigma.copy_from_slice(&sigma_end);
                start_rate.copy_from_slice(&scratch.end_rate);
                for i in 0..surfaces {
                    switching_range.include(i, sigma[i]);
                    if let Some((_, value)) = extrema[i] {
                        switching_range.include(i, value);
                    }
                }
            }
            statistics.steps += 1;
            let flow = {
                let view = StepView { core: &core, start: &y[..n], t0: t, t1: t_new, h: step, event };
                observer(&view)
            };
            core.accept(y);
            t = t_new;
            if flow.is_break() {
                statistics.evaluations = core.evaluations;
                return Ok(Outcome { time: t, stopped_early: t < t_end, events, switching_range, statistics });
            }
            h = (h * factor).min(self.max_step);
        }
        if t >= t_end {
            statistics.evaluations = core.evaluations;
            return Ok(Outcome { time: t, stopped_early: false, events, switching_range, statistics });
        }
        Err(NumericError::IntegrationFailed { time: t, reason: "step budget (max_steps) exhausted" })
    }
}

/// `out += a b` for `b`, `out` column-major with `a.nrows()` rows: column by column, a sum of
/// `a`'s columns scaled by `b`'s entries (zero entries skipped, as in `Φ(0) = I`). At the sizes of
/// the variational equations (tens of states) this is several times faster than nalgebra's `gemm`,
/// whose kernel first packs both operands.
fn multiply_add(a: &DMatrix<f64>, b: &[f64], out: &mut [f64]) {
    let n = a.nrows();
    let a = a.as_slice();
    for (b_column, out_column) in b.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
        for (k, &factor) in b_column.iter().enumerate() {
            if factor != 0.0 {
                for (o, &entry) in out_column.iter_mut().zip(&a[k * n..(k + 1) * n]) {
                    *o += entry * factor;
                }
            }
        }
    }
}

/// The non-zero entries of a matrix by columns (compressed sparse columns), for the variational
/// products when `f_x` is sparse: a mechanical system's `f_x = [0 I; −M⁻¹K −M⁻¹C]` has half its
/// entries zero structurally, more where the bodies are coupled only through a few springs.
#[derive(Default)]
struct SparseColumns {
    n: usize,
    /// `(row, value)` of every non-zero entry, column after column.
    entries: Vec<(usize, f64)>,
    /// Column `k`'s entries are `entries[starts[k]..starts[k + 1]]`.
    starts: Vec<usize>,
}

impl SparseColumns {
    /// Takes `a`'s non-zero pattern; `false` (and the dense product should be used) when more
    /// than a third of its entries are non-zero, where the contiguous column updates win.
    fn load(&mut self, a: &DMatrix<f64>) -> bool {
        let n = a.nrows();
        self.n = n;
        self.entries.clear();
        self.starts.clear();
        for column in a.as_slice().chunks_exact(n) {
            self.starts.push(self.entries.len());
            self.entries.extend(column.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, v)| (i, *v)));
            if self.entries.len() * 3 > n * n {
                return false;
            }
        }
        self.starts.push(self.entries.len());
        true
    }

    /// `out += a b` as [`multiply_add`], over `a`'s non-zero entries only.
    fn multiply_add(&self, b: &[f64], out: &mut [f64]) {
        let n = self.n;
        for (b_column, out_column) in b.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
            for (k, &factor) in b_column.iter().enumerate() {
                if factor != 0.0 {
                    for &(i, entry) in &self.entries[self.starts[k]..self.starts[k + 1]] {
                        out_column[i] += entry * factor;
                    }
                }
            }
        }
    }
}

fn side_of(sigma: f64) -> f64 {
    if sigma > 0.0 {
        1.0
    } else if sigma < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sparse product against the dense one, on a matrix with a mechanical system's pattern
    /// (`[0 I; A B]` with scattered zeros in `A`, `B`) and a dense right factor.
    #[test]
    fn sparse_product_equals_the_dense_one() {
        let (n, half) = (8, 4);
        let a = DMatrix::from_fn(n, n, |i, j| {
            if i < half {
                f64::from(u8::from(j == i + half))
            } else if (i * 7 + j * 3) % 4 == 0 {
                0.5 + (i * n + j) as f64 / 10.0
            } else {
                0.0
            }
        });
        let b: Vec<f64> = (0..n * n).map(|k| ((k * 37 % 11) as f64 - 5.0) / 3.0).collect();
        let mut sparse = SparseColumns::default();
        assert!(sparse.load(&a), "{} non-zeros of {}", a.iter().filter(|v| **v != 0.0).count(), n * n);
        let (mut by_sparse, mut by_dense) = (vec![1.0; n * n], vec![1.0; n * n]);
        sparse.multiply_add(&b, &mut by_sparse);
        multiply_add(&a, &b, &mut by_dense);
        let expected = &a * DMatrix::from_column_slice(n, n, &b) + DMatrix::from_element(n, n, 1.0);
        for k in 0..n * n {
            assert!((by_sparse[k] - expected.as_slice()[k]).abs() <= 1e-13 * (1.0 + expected.as_slice()[k].abs()));
            assert!((by_dense[k] - expected.as_slice()[k]).abs() <= 1e-13 * (1.0 + expected.as_slice()[k].abs()));
        }
        // A dense matrix is refused (the dense product is used for it).
        assert!(!sparse.load(&DMatrix::from_element(n, n, 1.0)));
    }

    /// `x' = v`, `v' = −x` with a switching surface `x = c` across which nothing changes.
    struct MarkedOscillator {
        clearance: f64,
    }

    impl VectorField for MarkedOscillator {
        fn dimension(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64], _p: f64, out: &mut [f64]) {
            out[0] = x[1];
            out[1] = -x[0];
        }
        fn jacobian(&self, _x: &[f64], _p: f64, out: &mut DMatrix<f64>) {
            out.fill(0.0);
            out[(0, 1)] = 1.0;
            out[(1, 0)] = -1.0;
        }
        fn parameter_derivative(&self, _x: &[f64], _p: f64, out: &mut [f64]) {
            out.fill(0.0);
        }
        fn switching_count(&self) -> usize {
            1
        }
        fn switching(&self, x: &[f64], out: &mut [f64]) {
            out[0] = x[0] - self.clearance;
        }
    }

    /// `x = A sin t` with `A = c(1 + 10⁻⁶)`: beyond `c` for only `2√(2·10⁻⁶) ≈ 2.8·10⁻³` of a
    /// radian, far less than a step at these tolerances, so both ends of the step see `x < c`.
    /// The excursion is still located, at the closed-form times `asin(c/A)` and `π − asin(c/A)`,
    /// and the surface's range over the orbit holds its depth `A − c`.
    #[test]
    fn an_excursion_inside_one_step_is_located_at_the_closed_form_crossings() {
        let c = 0.5;
        let a = c * (1.0 + 1e-6);
        let field = MarkedOscillator { clearance: c };
        let options = FlowOptions { record_trajectory: true, ..FlowOptions::default() };
        let run = flow(&field, &[0.0, a], 0.0, std::f64::consts::PI, &options).expect("integrates");
        let steps =
            run.trajectory.as_ref().expect("recorded").times.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        let inside = 2.0 * (c / a).acos();
        assert!(steps > 4.0 * inside, "the test needs steps ({steps}) much longer than the excursion ({inside})");
        let times: Vec<f64> = run.events.iter().map(|e| e.time).collect();
        let entry = (c / a).asin();
        assert_eq!(times.len(), 2, "{times:?}");
        // The state is good to rtol·A = 5·10⁻¹¹, the crossing times to that over the crossing
        // speed |x'| = A cos(entry) ≈ 7·10⁻⁴: 7·10⁻⁸.
        let (state_error, crossing_speed) = (1e-10 * a, a * entry.cos());
        let time_error = state_error / crossing_speed;
        assert!((times[0] - entry).abs() < time_error, "{times:?}");
        assert!((times[1] - (std::f64::consts::PI - entry)).abs() < time_error, "{times:?}");
        assert!((run.switching_range.max[0] - (a - c)).abs() < state_error, "{}", run.switching_range.max[0]);
        assert!((run.switching_range.min[0] + c).abs() < 1e-9);
        // A tangency shallower than the noise of the step's values is not an excursion.
        let touching = flow(&field, &[0.0, c * (1.0 + 1e-13)], 0.0, std::f64::consts::PI, &FlowOptions::default())
            .expect("integrates");
        assert!(touching.events.is_empty(), "{:?}", touching.events);
    }
}
