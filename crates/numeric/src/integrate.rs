//! Explicit time integration of `x' = f(t, x)`, in particular `x' = A x`.
//!
//! * [`rk4`]: classical fixed-step fourth-order Runge–Kutta; global error
//!   `O(h⁴)`.
//! * [`dopri5`]: Dormand–Prince 5(4) embedded pair with FSAL and local
//!   error control (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–5);
//!   the fifth-order solution is propagated (local extrapolation).
//!
//! Both return a [`Trajectory`] sampled at every step taken.

use nalgebra::{DMatrix, DVector};

use crate::error::{NumericError, Result, ensure_dimension, ensure_finite};

/// Samples `(times[k], states[k])` of a solution, in time order, starting
/// with the initial condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Sample times.
    pub times: Vec<f64>,
    /// State at each sample time.
    pub states: Vec<DVector<f64>>,
    /// Number of right-hand-side evaluations used.
    pub evaluations: usize,
    /// Steps rejected by error control (always 0 for [`rk4`]).
    pub rejected_steps: usize,
}

impl Trajectory {
    /// The last sample `(t, x)`.
    pub fn last(&self) -> Option<(f64, &DVector<f64>)> {
        Some((*self.times.last()?, self.states.last()?))
    }
}

/// Right-hand side `x ↦ A x` of a linear time-invariant system, for use
/// with [`rk4`] and [`dopri5`]. If `A` does not fit the state (`A` not
/// `n × n` for a state of length `n`) the integrators report
/// [`NumericError::DimensionMismatch`] instead of panicking.
pub fn linear(a: &DMatrix<f64>) -> impl Fn(f64, &DVector<f64>) -> DVector<f64> + '_ {
    move |_, x| {
        if a.ncols() == x.len() {
            a * x
        } else {
            // An empty derivative fails the integrator's length check.
            DVector::zeros(0)
        }
    }
}

/// Evaluates `f`, checking the result's length and finiteness.
fn evaluate<F>(f: &F, t: f64, x: &DVector<f64>, n: usize, counter: &mut usize) -> Result<DVector<f64>>
where
    F: Fn(f64, &DVector<f64>) -> DVector<f64>,
{
    *counter += 1;
    let dx = f(t, x);
    ensure_dimension("derivative length", n, dx.len())?;
    ensure_finite(dx.iter(), "derivative f(t, x)")?;
    Ok(dx)
}

fn validate_span(t0: f64, t_end: f64, x0: &DVector<f64>) -> Result<()> {
    ensure_finite([t0].iter(), "initial time")?;
    ensure_finite([t_end].iter(), "final time")?;
    ensure_finite(x0.iter(), "initial state")?;
    if t0 >= t_end {
        return Err(NumericError::InvalidInterval { lower: t0, upper: t_end });
    }
    Ok(())
}

/// Classical RK4 with `steps` equal steps `h = (t_end − t₀)/steps` from
/// `x(t₀) = x0`. Returns all `steps + 1` samples; the last time is exactly
/// `t_end`.
///
/// # Errors
/// [`NumericError::InvalidInterval`] unless `t₀ < t_end`;
/// [`NumericError::InvalidArgument`] for `steps == 0`; non-finite input or
/// derivative, or a derivative of the wrong length.
pub fn rk4<F>(f: F, t0: f64, x0: &DVector<f64>, t_end: f64, steps: usize) -> Result<Trajectory>
where
    F: Fn(f64, &DVector<f64>) -> DVector<f64>,
{
    validate_span(t0, t_end, x0)?;
    if steps == 0 {
        return Err(NumericError::InvalidArgument { what: "RK4 step count", reason: "must be positive" });
    }
    let n = x0.len();
    let h = (t_end - t0) / steps as f64;
    let mut evaluations = 0;
    // Bounded pre-allocation: an absurd step count must not abort up front.
    let capacity = steps.min(1 << 16) + 1;
    let mut times = Vec::with_capacity(capacity);
    let mut states = Vec::with_capacity(capacity);
    times.push(t0);
    states.push(x0.clone());
    let mut x = x0.clone();
    for k in 0..steps {
        // t from the step index, not by accumulation, so the end is exact.
        let t = t0 + k as f64 * h;
        let k1 = evaluate(&f, t, &x, n, &mut evaluations)?;
        let k2 = evaluate(&f, t + 0.5 * h, &(&x + &k1 * (0.5 * h)), n, &mut evaluations)?;
        let k3 = evaluate(&f, t + 0.5 * h, &(&x + &k2 * (0.5 * h)), n, &mut evaluations)?;
        let k4 = evaluate(&f, t + h, &(&x + &k3 * h), n, &mut evaluations)?;
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        times.push(if k + 1 == steps { t_end } else { t0 + (k + 1) as f64 * h });
        states.push(x.clone());
    }
    Ok(Trajectory { times, states, evaluations, rejected_steps: 0 })
}

/// Error-control settings for [`dopri5`].
///
/// A step is accepted when the scaled RMS norm of the embedded error
/// estimate is at most 1, with per-component scale
/// `atol + rtol · max(|x_i|, |x̃_i|)` (old and new state).
#[derive(Debug, Clone, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance (default `1e-8`).
    pub rtol: f64,
    /// Absolute tolerance (default `1e-10`).
    pub atol: f64,
    /// First step; `None` picks one automatically (Hairer's heuristic).
    pub initial_step: Option<f64>,
    /// Largest step allowed (default: the whole interval).
    pub max_step: Option<f64>,
    /// Budget of attempted steps before giving up (default 100 000).
    pub max_steps: usize,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self { rtol: 1e-8, atol: 1e-10, initial_step: None, max_step: None, max_steps: 100_000 }
    }
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also row 7 of the tableau: FSAL).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Fifth- minus fourth-order weights: the local error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Step-size controller constants: safety factor and growth limits.
pub(crate) const SAFETY: f64 = 0.9;
pub(crate) const MIN_FACTOR: f64 = 0.2;
pub(crate) const MAX_FACTOR: f64 = 10.0;

// Dense-output weights of the fourth-order continuous extension (Hairer, Nørsett & Wanner,
// *Solving ODEs I*, §II.6, and their code DOPRI5's CONTD5):
// x(t + θh) ≈ x + θ(Δ + (1 − θ)(hk₁ − Δ + θ(Δ − hk₇ − (hk₁ − Δ) + (1 − θ) h Σ dᵢkᵢ))), Δ = x₊ − x.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The right-hand side `y' = g(t, y)` as the Dormand–Prince core calls it: writes `g` into its
/// third argument, or reports why it cannot (a non-finite or mis-sized derivative).
pub(crate) trait RightHandSide {
    fn call(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<()>;
}

impl<G: FnMut(f64, &[f64], &mut [f64]) -> Result<()>> RightHandSide for G {
    fn call(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<()> {
        self(t, y, out)
    }
}

/// The one Dormand–Prince 5(4) step of the crate, on flat slices without allocation:
/// [`dopri5`] and the event-located flows of `flow.rs` both step with it.
///
/// Protocol: `stages[0]` holds `g(t, y)` before [`Dopri5Core::attempt`]; an attempt fills the other
/// stages and `y_new` (`stages[6] = g(t + h, y_new)`, first same as last); [`Dopri5Core::accept`]
/// makes that the next step's first stage.
pub(crate) struct Dopri5Core {
    pub(crate) stages: [Vec<f64>; 7],
    pub(crate) y_new: Vec<f64>,
    scratch: Vec<f64>,
    pub(crate) evaluations: usize,
}

impl Dopri5Core {
    pub(crate) fn new(dimension: usize) -> Self {
        Self {
            stages: std::array::from_fn(|_| vec![0.0; dimension]),
            y_new: vec![0.0; dimension],
            scratch: vec![0.0; dimension],
            evaluations: 0,
        }
    }

    /// Evaluates the first stage `g(t, y)`.
    pub(crate) fn start<R: RightHandSide>(&mut self, rhs: &mut R, t: f64, y: &[f64]) -> Result<()> {
        self.evaluations += 1;
        rhs.call(t, y, &mut self.stages[0])
    }

    /// One step of size `h` from `(t, y)` ending at `t_new` (`t + h` up to rounding).
    pub(crate) fn attempt<R: RightHandSide>(
        &mut self,
        rhs: &mut R,
        t: f64,
        y: &[f64],
        h: f64,
        t_new: f64,
    ) -> Result<()> {
        let n = y.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.stages;
        let s = &mut self.scratch;
        // The grouping of every sum below is that of the original vector formulation, so that
        // `dopri5` gives bit-identical results.
        for i in 0..n {
            s[i] = y[i] + k1[i] * (h * A21);
        }
        rhs.call(t + C2 * h, s, k2)?;
        for i in 0..n {
            s[i] = y[i] + (k1[i] * A31 + k2[i] * A32) * h;
        }
        rhs.call(t + C3 * h, s, k3)?;
        for i in 0..n {
            s[i] = y[i] + (k1[i] * A41 + k2[i] * A42 + k3[i] * A43) * h;
        }
        rhs.call(t + C4 * h, s, k4)?;
        for i in 0..n {
            s[i] = y[i] + (k1[i] * A51 + k2[i] * A52 + k3[i] * A53 + k4[i] * A54) * h;
        }
        rhs.call(t + C5 * h, s, k5)?;
        for i in 0..n {
            s[i] = y[i] + (k1[i] * A61 + k2[i] * A62 + k3[i] * A63 + k4[i] * A64 + k5[i] * A65) * h;
        }
        rhs.call(t + h, s, k6)?;
        for i in 0..n {
            self.y_new[i] = y[i] + (k1[i] * B1 + k3[i] * B3 + k4[i] * B4 + k5[i] * B5 + k6[i] * B6) * h;
        }
        rhs.call(t_new, &self.y_new, k7)?;
        self.evaluations += 6;
        Ok(())
    }

    /// The embedded error estimate of the last attempt in the scaled RMS norm, per component
    /// scale `atol + rtol · max(|yᵢ|, |y_newᵢ|)`, taken over each range of `groups` separately
    /// and maximised (so that a small group, the state, is not drowned by a large one, its
    /// sensitivities).
    pub(crate) fn error_norm(&self, y: &[f64], h: f64, rtol: f64, atol: f64, groups: &[std::ops::Range<usize>]) -> f64 {
        let [k1, _, k3, k4, k5, k6, k7] = &self.stages;
        groups
            .iter()
            .filter(|range| !range.is_empty())
            .map(|range| {
                let sum: f64 = range
                    .clone()
                    .map(|i| {
                        let error = (k1[i] * E1 + k3[i] * E3 + k4[i] * E4 + k5[i] * E5 + k6[i] * E6 + k7[i] * E7) * h;
                        let scale = atol + rtol * y[i].abs().max(self.y_new[i].abs());
                        (error / scale).powi(2)
                    })
                    .sum();
                (sum / range.len() as f64).sqrt()
            })
            .fold(0.0, f64::max)
    }

    /// Makes the last attempt's end the start of the next step (first same as last).
    pub(crate) fn accept(&mut self, y: &mut [f64]) {
        y.copy_from_slice(&self.y_new);
        self.stages.swap(0, 6);
    }

    /// The continuous extension of the last attempt at `t + θh` (θ ∈ [0, 1]) for the
    /// components `range`, written into `out` (length `range.len()`). Exact at θ = 0 and 1,
    /// fourth order in between, and its θ-derivative is `h g` at both ends.
    pub(crate) fn dense(&self, y: &[f64], h: f64, theta: f64, range: std::ops::Range<usize>, out: &mut [f64]) {
        let [k1, _, k3, k4, k5, k6, k7] = &self.stages;
        let eta = 1.0 - theta;
        for (o, i) in out.iter_mut().zip(range) {
            let (r2, r3, r4, r5) = self.dense_coefficients(y, h, i, k1, k3, k4, k5, k6, k7);
            *o = y[i] + theta * (r2 + eta * (r3 + theta * (r4 + eta * r5)));
        }
    }

    /// `d/dθ` of the continuous extension of component `i` at θ.
    pub(crate) fn dense_derivative(&self, y: &[f64], h: f64, theta: f64, i: usize) -> f64 {
        let [k1, _, k3, k4, k5, k6, k7] = &self.stages;
        let (r2, r3, r4, r5) = self.dense_coefficients(y, h, i, k1, k3, k4, k5, k6, k7);
        // y = r1 + θ r2 + θη r3 + θ²η r4 + θ²η² r5, η = 1 − θ.
        let eta = 1.0 - theta;
        r2 + (eta - theta) * r3 + (2.0 * theta * eta - theta * theta) * r4 + 2.0 * theta * eta * (eta - theta) * r5
    }

    #[allow(clippy::too_many_arguments)]
    fn dense_coefficients(
        &self,
        y: &[f64],
        h: f64,
        i: usize,
        k1: &[f64],
        k3: &[f64],
        k4: &[f64],
        k5: &[f64],
        k6: &[f64],
        k7: &[f64],
    ) -> (f64, f64, f64, f64) {
        let r2 = self.y_new[i] - y[i];
        let r3 = h * k1[i] - r2;
        let r4 = r2 - h * k7[i] - r3;
        let r5 = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        (r2, r3, r4, r5)
    }

    /// Hairer's starting-step heuristic (Solving ODEs I, §II.4): balance an explicit-Euler
    /// estimate against the size of the second derivative. Needs `stages[0] = g(t, y)`.
    pub(crate) fn initial_step<R: RightHandSide>(
        &mut self,
        rhs: &mut R,
        t: f64,
        y: &[f64],
        rtol: f64,
        atol: f64,
        groups: &[std::ops::Range<usize>],
    ) -> Result<f64> {
        let rms = |v: &[f64]| -> f64 {
            groups
                .iter()
                .filter(|range| !range.is_empty())
                .map(|range| {
                    let sum: f64 = range.clone().map(|i| (v[i] / (atol + rtol * y[i].abs())).powi(2)).sum();
                    (sum / range.len() as f64).sqrt()
                })
                .fold(0.0, f64::max)
        };
        let d0 = rms(y);
        let d1 = rms(&self.stages[0]);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let [k1, k2, ..] = &mut self.stages;
        for (s, (yi, ki)) in self.scratch.iter_mut().zip(y.iter().zip(k1.iter())) {
            *s = yi + ki * h0;
        }
        self.evaluations += 1;
        rhs.call(t + h0, &self.scratch, k2)?;
        for (s, (a, b)) in self.scratch.iter_mut().zip(k2.iter().zip(k1.iter())) {
            *s = a - b;
        }
        let d2 = rms(&self.scratch) / h0;
        let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
        Ok((100.0 * h0).min(h1))
    }
}

/// Validates Dormand–Prince settings; returns the largest step for an interval of `span`.
pub(crate) fn validate_options(options: &Dopri5Options, span: f64) -> Result<f64> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(positive(options.rtol) && options.atol.is_finite() && options.atol >= 0.0) {
        return Err(NumericError::InvalidArgument {
            what: "DOPRI5 tolerances",
            reason: "rtol must be positive and atol non-negative, both finite",
        });
    }
    let max_step = options.max_step.unwrap_or(span);
    if !positive(max_step) || options.initial_step.is_some_and(|h| !positive(h)) {
        return Err(NumericError::InvalidArgument {
            what: "DOPRI5 step limits",
            reason: "initial_step and max_step must be positive and finite",
        });
    }
    Ok(max_step)
}

/// Adaptive Dormand–Prince 5(4) from `x(t₀) = x0` to `t_end`, sampled at
/// every accepted step (the last sample is exactly at `t_end`).
///
/// # Errors
/// As [`rk4`], plus [`NumericError::InvalidArgument`] for non-positive
/// tolerances and [`NumericError::IntegrationFailed`] if the step size
/// underflows or `max_steps` is exhausted.
pub fn dopri5<F>(f: F, t0: f64, x0: &DVector<f64>, t_end: f64, options: &Dopri5Options) -> Result<Trajectory>
where
    F: Fn(f64, &DVector<f64>) -> DVector<f64>,
{
    validate_span(t0, t_end, x0)?;
    let max_step = validate_options(options, t_end - t0)?;
    let n = x0.len();
    let whole = 0..n;
    let groups = std::slice::from_ref(&whole);
    let mut rhs = |t: f64, y: &[f64], out: &mut [f64]| -> Result<()> {
        let mut unused = 0;
        let dx = evaluate(&f, t, &DVector::from_column_slice(y), n, &mut unused)?;
        out.copy_from_slice(dx.as_slice());
        Ok(())
    };
    let mut core = Dopri5Core::new(n);
    let mut t = t0;
    let mut x = x0.as_slice().to_vec();
    core.start(&mut rhs, t, &x)?;
    let mut h = match options.initial_step {
        Some(h) => h,
        None => core.initial_step(&mut rhs, t, &x, options.rtol, options.atol, groups)?,
    }
    .min(max_step)
    .min(t_end - t0);

    let mut times = vec![t0];
    let mut states = vec![x0.clone()];
    let mut rejected_steps = 0;
    let mut last_rejected = false;
    let done = |times: Vec<f64>, states: Vec<DVector<f64>>, core: &Dopri5Core, rejected_steps| {
        Ok(Trajectory { times, states, evaluations: core.evaluations, rejected_steps })
    };
    for _ in 0..options.max_steps {
        if t >= t_end {
            return done(times, states, &core, rejected_steps);
        }
        // Land exactly on t_end rather than overshooting it; stretch the
        // step by up to 1 % rather than leave a sliver for a final step.
        let final_step = t + 1.01 * h >= t_end;
        if final_step {
            h = t_end - t;
        }
        if h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
            return Err(NumericError::IntegrationFailed { time: t, reason: "step size underflow" });
        }
        let t_new = if final_step { t_end } else { t + h };
        core.attempt(&mut rhs, t, &x, h, t_new)?;
        let error_norm = core.error_norm(&x, h, options.rtol, options.atol, groups);

        // Elementary controller h ← h · (1/err)^{1/5}, never growing right
        // after a rejection.
        let mut factor = if error_norm == 0.0 { MAX_FACTOR } else { SAFETY * error_norm.powf(-0.2) };
        factor = factor.clamp(MIN_FACTOR, if last_rejected { 1.0 } else { MAX_FACTOR });
        if error_norm <= 1.0 {
            t = t_new;
            core.accept(&mut x);
            times.push(t);
            states.push(DVector::from_column_slice(&x));
            last_rejected = false;
        } else {
            rejected_steps += 1;
            last_rejected = true;
        }
        h = (h * factor).min(max_step);
    }
    if t >= t_end {
        return done(times, states, &core, rejected_steps);
    }
    Err(NumericError::IntegrationFailed { time: t, reason: "step budget (max_steps) exhausted" })
}

#[cfg(test)]
mod tests {
    use super::Dopri5Core;

    /// The excursion search in `flow.rs` takes the step's ends from `y₀, h k₁` and `y₁, h k₇` instead
    /// of the continuous extension: that is exact only because the extension is Hermite there.
    #[test]
    fn the_continuous_extension_is_hermite_at_the_step_ends() {
        let mut rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> crate::Result<()> {
            out[0] = y[1];
            out[1] = -y[0] + 0.3 * y[1] * y[1];
            Ok(())
        };
        let (y, h) = ([1.0, 0.5], 0.1);
        let mut core = Dopri5Core::new(2);
        core.start(&mut rhs, 0.0, &y).expect("first stage");
        core.attempt(&mut rhs, 0.0, &y, h, h).expect("one step");
        let ends = [(0.0, y.to_vec(), core.stages[0].clone()), (1.0, core.y_new.clone(), core.stages[6].clone())];
        let mut x = [0.0; 2];
        for (theta, at, slope) in ends {
            core.dense(&y, h, theta, 0..2, &mut x);
            for i in 0..2 {
                assert!((x[i] - at[i]).abs() <= 1e-15, "θ = {theta}: x̃ = {} against {}", x[i], at[i]);
                let d = core.dense_derivative(&y, h, theta, i);
                assert!((d - h * slope[i]).abs() <= 1e-15, "θ = {theta}: x̃′ = {d} against h k = {}", h * slope[i]);
            }
        }
        // Inside the step it is not the chord: the test above is not trivially satisfied.
        core.dense(&y, h, 0.5, 0..2, &mut x);
        assert!((x[0] - 0.5 * (y[0] + core.y_new[0])).abs() > 1e-6);
    }
}
