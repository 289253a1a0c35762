//! Periodic orbits of `x' = f(x, p)` at a fixed `p` by single shooting.
//!
//! Unknowns `z = (x₀, T) ∈ ℝⁿ⁺¹`; equations
//!
//! ```text
//! G(x₀, T) = [ x(T; x₀) − x₀          ]  = 0      (periodicity)
//!            [ ⟨f(x̂₀), x₀ − x̂₀⟩       ]           (phase: x₀ on the hyperplane through x̂₀ ⊥ f(x̂₀))
//! ```
//!
//! with `x̂₀` the initial guess. Newton's method with the exact Jacobian from the variational
//! equations ([`flow`]), no finite differences:
//!
//! ```text
//! ∂G/∂z = [ Φ(T) − I   f(x(T)) ]
//!         [ f(x̂₀)ᵀ     0       ]
//! ```
//!
//! Convergence (both must hold at the returned point, whose data come from a flow *at* that
//! point, not from before the last update): `‖G‖∞ ≤ residual_tolerance · (1 + ‖x₀‖∞)` and the last
//! Newton step `‖Δz‖∞ ≤ step_tolerance · (1 + ‖z‖∞)`. A step that would make `T ≤ 0` is halved
//! until it does not. Assumed: the orbit is hyperbolic in the sense that `1` is a simple
//! multiplier (otherwise the Jacobian is singular, as at a fold of cycles in `p` — continue in
//! `p` there, see `continuation.rs`).

use nalgebra::{DMatrix, DVector};

use crate::error::{NumericError, Result, ensure_dimension, ensure_finite};
use crate::floquet::{FloquetMultipliers, floquet_multipliers};
use crate::flow::{Flow, FlowOptions, StateRange, flow};
use crate::vector_field::VectorField;

/// Settings of [`find_periodic_orbit`].
#[derive(Debug, Clone, PartialEq)]
pub struct ShootingOptions {
    /// The integration of the orbit and its variational equations (default `rtol = 1e-10`).
    pub flow: FlowOptions,
    /// Newton iterations allowed (default 25).
    pub max_iterations: usize,
    /// Residual criterion, relative to `1 + ‖x₀‖∞` (default `1e-9`).
    pub residual_tolerance: f64,
    /// Step criterion, relative to `1 + ‖z‖∞` (default `1e-9`).
    pub step_tolerance: f64,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        Self { flow: FlowOptions::default(), max_iterations: 25, residual_tolerance: 1e-9, step_tolerance: 1e-9 }
    }
}

impl ShootingOptions {
    fn validate(&self) -> Result<()> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(positive(self.residual_tolerance) && positive(self.step_tolerance)) || self.max_iterations == 0 {
            return Err(NumericError::InvalidArgument {
                what: "shooting options",
                reason: "tolerances must be positive and finite, and at least one iteration allowed",
            });
        }
        Ok(())
    }
}

/// A periodic orbit with its monodromy matrix and multipliers.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// A point `x₀` of the orbit.
    pub initial_state: DVector<f64>,
    /// The period `T`.
    pub period: f64,
    /// The parameter `p`.
    pub parameter: f64,
    /// `Φ(T) = ∂x(T)/∂x₀`, the monodromy matrix.
    pub monodromy: DMatrix<f64>,
    /// `ξ(T) = ∂x(T)/∂p`.
    pub parameter_sensitivity: DVector<f64>,
    /// `f(x(T), p)` (equal to `f(x₀, p)` up to the residual).
    pub flow_direction: DVector<f64>,
    /// The Floquet multipliers and the stability they imply.
    pub multipliers: FloquetMultipliers,
    /// The componentwise range of `x(t)` over one period.
    pub range: StateRange,
    /// `‖x(T) − x₀‖∞`.
    pub periodicity_residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

impl PeriodicOrbit {
    /// Assembles an orbit from a flow over one period from `x₀`.
    pub(crate) fn from_flow(x0: &[f64], period: f64, parameter: f64, flow: Flow, iterations: usize) -> Result<Self> {
        let multipliers = floquet_multipliers(&flow.state_transition, flow.derivative.as_slice())?;
        let periodicity_residual = flow.state.iter().zip(x0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        Ok(Self {
            initial_state: DVector::from_column_slice(x0),
            period,
            parameter,
            monodromy: flow.state_transition,
            parameter_sensitivity: flow.parameter_sensitivity,
            flow_direction: flow.derivative,
            multipliers,
            range: flow.range,
            periodicity_residual,
            iterations,
        })
    }
}

/// The periodic orbit near `(guess, period)` at parameter `p`, by Newton's method on
/// `(x₀, T)` (see the module documentation).
///
/// # Errors
/// [`NumericError::NewtonDidNotConverge`] when the criteria are not met within
/// `max_iterations`; [`NumericError::SingularJacobian`] when the Newton matrix is singular (the
/// multiplier 1 is not simple, or the iterate is at an equilibrium);
/// [`NumericError::DegenerateOrbit`] when the guess is an equilibrium (`f(x̂₀) = 0`) or Newton
/// converges to one (the orbit's extent is below `10³ · residual_tolerance · (1 + ‖x₀‖∞)`);
/// input and integration errors as [`flow`].
pub fn find_periodic_orbit<F: VectorField + ?Sized>(
    field: &F,
    guess: &[f64],
    period: f64,
    parameter: f64,
    options: &ShootingOptions,
) -> Result<PeriodicOrbit> {
    options.validate()?;
    let n = field.dimension();
    ensure_dimension("initial guess length", n, guess.len())?;
    ensure_finite(guess.iter().chain([period, parameter].iter()), "shooting guess (state, period, parameter)")?;
    if period <= 0.0 {
        return Err(NumericError::InvalidArgument { what: "period guess", reason: "must be positive" });
    }
    let mut phase_normal = vec![0.0; n];
    field.evaluate(guess, parameter, &mut phase_normal);
    ensure_finite(phase_normal.iter(), "vector field f(x, p)")?;
    if phase_normal.iter().all(|&v| v == 0.0) {
        return Err(NumericError::DegenerateOrbit { reason: "the guess is an equilibrium (f(x̂₀) = 0)" });
    }

    let mut x0 = guess.to_vec();
    let mut t = period;
    let mut last_step = f64::INFINITY;
    let mut residual = f64::INFINITY;
    for iteration in 0..=options.max_iterations {
        let flow = flow(field, &x0, parameter, t, &options.flow)?;
        let mut g = DVector::zeros(n + 1);
        for i in 0..n {
            g[i] = flow.state[i] - x0[i];
        }
        g[n] = (0..n).map(|i| phase_normal[i] * (x0[i] - guess[i])).sum();
        residual = g.amax();
        let scale = 1.0 + x0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let z_scale = scale.max(1.0 + t);
        if residual <= options.residual_tolerance * scale && last_step <= options.step_tolerance * z_scale {
            // An equilibrium on the phase hyperplane also solves G = 0 (for any T).
            let extent = (&flow.range.max - &flow.range.min).amax();
            if extent <= 1e3 * options.residual_tolerance * scale {
                return Err(NumericError::DegenerateOrbit { reason: "Newton converged to an equilibrium" });
            }
            return PeriodicOrbit::from_flow(&x0, t, parameter, flow, iteration);
        }
        if iteration == options.max_iterations {
            break;
        }
        let mut jacobian = DMatrix::zeros(n + 1, n + 1);
        jacobian.view_mut((0, 0), (n, n)).copy_from(&flow.state_transition);
        for i in 0..n {
            jacobian[(i, i)] -= 1.0;
            jacobian[(i, n)] = flow.derivative[i];
            jacobian[(n, i)] = phase_normal[i];
        }
        let delta = solve(jacobian, -g, "shooting Jacobian")?;
        let mut step = 1.0;
        while t + step * delta[n] <= 0.0 {
            step *= 0.5;
            if step < 1e-6 {
                return Err(NumericError::DegenerateOrbit { reason: "Newton drives the period to zero" });
            }
        }
        for i in 0..n {
            x0[i] += step * delta[i];
        }
        t += step * delta[n];
        last_step = step * delta.amax();
    }
    Err(NumericError::NewtonDidNotConverge {
        what: "periodic-orbit shooting",
        iterations: options.max_iterations,
        residual,
    })
}

/// Solves `A x = b` by LU with partial pivoting, refusing a singular or ill-conditioned `A`.
pub(crate) fn solve(a: DMatrix<f64>, b: DVector<f64>, what: &'static str) -> Result<DVector<f64>> {
    Factored::new(a, what)?.solve(&b)
}

/// An LU factorisation with partial pivoting of a matrix found not to be singular or
/// ill-conditioned (smallest pivot above `10³ ε` times the largest), for several solves.
pub(crate) struct Factored {
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    what: &'static str,
}

impl Factored {
    pub(crate) fn new(a: DMatrix<f64>, what: &'static str) -> Result<Self> {
        let lu = a.lu();
        let u = lu.u();
        let (max_pivot, min_pivot) =
            u.diagonal().iter().fold((0.0_f64, f64::INFINITY), |(hi, lo), d| (hi.max(d.abs()), lo.min(d.abs())));
        if min_pivot.is_nan() || min_pivot <= max_pivot * 1e3 * f64::EPSILON {
            return Err(NumericError::SingularJacobian { what });
        }
        Ok(Self { lu, what })
    }

    pub(crate) fn solve(&self, b: &DVector<f64>) -> Result<DVector<f64>> {
        let x = self.lu.solve(b).ok_or(NumericError::SingularJacobian { what: self.what })?;
        ensure_finite(x.iter(), self.what)?;
        Ok(x)
    }
}
