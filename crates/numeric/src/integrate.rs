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
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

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
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(positive(options.rtol) && options.atol.is_finite() && options.atol >= 0.0) {
        return Err(NumericError::InvalidArgument {
            what: "DOPRI5 tolerances",
            reason: "rtol must be positive and atol non-negative, both finite",
        });
    }
    let max_step = options.max_step.unwrap_or(t_end - t0);
    if !positive(max_step) || options.initial_step.is_some_and(|h| !positive(h)) {
        return Err(NumericError::InvalidArgument {
            what: "DOPRI5 step limits",
            reason: "initial_step and max_step must be positive and finite",
        });
    }

    let n = x0.len();
    let mut evaluations = 0;
    let mut rejected_steps = 0;
    let scaled_rms = |v: &DVector<f64>, x: &DVector<f64>, y: &DVector<f64>| -> f64 {
        if n == 0 {
            return 0.0;
        }
        let sum: f64 = (0..n)
            .map(|i| {
                let scale = options.atol + options.rtol * x[i].abs().max(y[i].abs());
                (v[i] / scale).powi(2)
            })
            .sum();
        (sum / n as f64).sqrt()
    };

    let mut t = t0;
    let mut x = x0.clone();
    let mut k1 = evaluate(&f, t, &x, n, &mut evaluations)?;
    let mut h = match options.initial_step {
        Some(h) => h,
        None => initial_step(&f, t, &x, &k1, &scaled_rms, n, &mut evaluations)?,
    }
    .min(max_step)
    .min(t_end - t0);

    let mut times = vec![t0];
    let mut states = vec![x0.clone()];
    let mut last_rejected = false;
    for _ in 0..options.max_steps {
        if t >= t_end {
            return Ok(Trajectory { times, states, evaluations, rejected_steps });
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

        let k2 = evaluate(&f, t + C2 * h, &(&x + &k1 * (h * A21)), n, &mut evaluations)?;
        let k3 = evaluate(&f, t + C3 * h, &(&x + (&k1 * A31 + &k2 * A32) * h), n, &mut evaluations)?;
        let k4 = evaluate(&f, t + C4 * h, &(&x + (&k1 * A41 + &k2 * A42 + &k3 * A43) * h), n, &mut evaluations)?;
        let k5 =
            evaluate(&f, t + C5 * h, &(&x + (&k1 * A51 + &k2 * A52 + &k3 * A53 + &k4 * A54) * h), n, &mut evaluations)?;
        let k6 = evaluate(
            &f,
            t + h,
            &(&x + (&k1 * A61 + &k2 * A62 + &k3 * A63 + &k4 * A64 + &k5 * A65) * h),
            n,
            &mut evaluations,
        )?;
        let x_new = &x + (&k1 * B1 + &k3 * B3 + &k4 * B4 + &k5 * B5 + &k6 * B6) * h;
        let t_new = if final_step { t_end } else { t + h };
        let k7 = evaluate(&f, t_new, &x_new, n, &mut evaluations)?;
        let error = (&k1 * E1 + &k3 * E3 + &k4 * E4 + &k5 * E5 + &k6 * E6 + &k7 * E7) * h;
        let error_norm = scaled_rms(&error, &x, &x_new);

        // Elementary controller h ← h · (1/err)^{1/5}, never growing right
        // after a rejection.
        let mut factor = if error_norm == 0.0 { MAX_FACTOR } else { SAFETY * error_norm.powf(-0.2) };
        factor = factor.clamp(MIN_FACTOR, if last_rejected { 1.0 } else { MAX_FACTOR });
        if error_norm <= 1.0 {
            t = t_new;
            x = x_new;
            k1 = k7; // first same as last
            times.push(t);
            states.push(x.clone());
            last_rejected = false;
        } else {
            rejected_steps += 1;
            last_rejected = true;
        }
        h = (h * factor).min(max_step);
    }
    if t >= t_end {
        return Ok(Trajectory { times, states, evaluations, rejected_steps });
    }
    Err(NumericError::IntegrationFailed { time: t, reason: "step budget (max_steps) exhausted" })
}

/// Hairer's starting-step heuristic (Solving ODEs I, §II.4): balance an
/// explicit-Euler estimate against the size of the second derivative.
fn initial_step<F, N>(
    f: &F,
    t: f64,
    x: &DVector<f64>,
    dx: &DVector<f64>,
    scaled_rms: &N,
    n: usize,
    evaluations: &mut usize,
) -> Result<f64>
where
    F: Fn(f64, &DVector<f64>) -> DVector<f64>,
    N: Fn(&DVector<f64>, &DVector<f64>, &DVector<f64>) -> f64,
{
    let d0 = scaled_rms(x, x, x);
    let d1 = scaled_rms(dx, x, x);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    let x1 = x + dx * h0;
    let dx1 = evaluate(f, t + h0, &x1, n, evaluations)?;
    let d2 = scaled_rms(&(dx1 - dx), x, x) / h0;
    let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
    Ok((100.0 * h0).min(h1))
}
