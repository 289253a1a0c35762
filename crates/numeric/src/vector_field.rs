//! Parametrised autonomous vector fields `x' = f(x, p)`, the object that time integration with
//! events, shooting for periodic orbits, Floquet multipliers and continuation in `p` work on.
//!
//! Railway-free: `p` is one real parameter (a vehicle's speed, for instance), `x ∈ ℝⁿ`.
//!
//! Assumptions, which every implementor must meet:
//! * `f` is continuous in `(x, p)` everywhere, and smooth (C¹ at least) away from a finite set of
//!   switching surfaces `{σᵢ(x) = 0}` ([`VectorField::switching`]); across such a surface only
//!   the Jacobian may jump. Because `f` itself is continuous there, the saltation matrix of the
//!   variational equations is the identity, so an integrator need only *stop on* each surface
//!   (event location) to keep its order, and no correction of `∂x(t)/∂x₀` is needed.
//!   A field that jumps across a surface is out of scope.
//! * [`VectorField::jacobian`] and [`VectorField::parameter_derivative`] are the exact
//!   derivatives `∂f/∂x` and `∂f/∂p` (analytic, not finite differences), one-sided limits on a
//!   switching surface being acceptable; the variational equations
//!   `Φ' = (∂f/∂x) Φ`, `ξ' = (∂f/∂x) ξ + ∂f/∂p` are integrated from them.

use nalgebra::DMatrix;

/// `x' = f(x, p)`, with its exact first derivatives and its switching surfaces.
pub trait VectorField: Sync {
    /// The state dimension `n`.
    fn dimension(&self) -> usize;
    /// Writes `f(x, p)` into `out` (length `n`).
    fn evaluate(&self, x: &[f64], parameter: f64, out: &mut [f64]);
    /// Writes `∂f/∂x (x, p)` into `out` (`n × n`).
    fn jacobian(&self, x: &[f64], parameter: f64, out: &mut DMatrix<f64>);
    /// Writes `∂f/∂p (x, p)` into `out` (length `n`).
    fn parameter_derivative(&self, x: &[f64], parameter: f64, out: &mut [f64]);
    /// Writes `f`, `∂f/∂x` and `∂f/∂p` at `(x, p)` together: the variational equations need all
    /// three at every stage. The default calls [`VectorField::evaluate`],
    /// [`VectorField::jacobian`] and [`VectorField::parameter_derivative`]; a field whose three
    /// share most of their work (a vehicle's creep forces, say) overrides it, with the same values.
    fn evaluate_with_derivatives(
        &self,
        x: &[f64],
        parameter: f64,
        value: &mut [f64],
        jacobian: &mut DMatrix<f64>,
        parameter_derivative: &mut [f64],
    ) {
        self.evaluate(x, parameter, value);
        self.jacobian(x, parameter, jacobian);
        self.parameter_derivative(x, parameter, parameter_derivative);
    }
    /// The number of switching functions `σᵢ`; 0 for a smooth field.
    fn switching_count(&self) -> usize {
        0
    }
    /// Writes `σᵢ(x)` for every `i < switching_count()` into `out`; a sign change of `σᵢ` along
    /// a trajectory is a crossing of surface `i`, which an integrator must locate and step onto.
    fn switching(&self, x: &[f64], out: &mut [f64]) {
        debug_assert!(out.is_empty(), "a field with switching surfaces must implement `switching` ({x:?})");
    }
}
