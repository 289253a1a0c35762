//! Vector fields with closed-form periodic orbits, shared by the periodic-orbit tests.
#![allow(dead_code)] // each test crate uses a different subset

use numeric::{DMatrix, VectorField};

/// `r' = r (p + a r² + b r⁴)`, `θ' = 1` in Cartesian form: the Hopf normal form with a cubic
/// (`a`) and a quintic (`b`) term. Cycles where `p + a r² + b r⁴ = 0`, period 2π, nontrivial
/// multiplier `exp(2π r dg/dr)` with `g = p + a r² + b r⁴`.
pub struct HopfNormalForm {
    pub cubic: f64,
    pub quintic: f64,
}

/// Supercritical: `r' = p r − r³`.
pub const SUPERCRITICAL: HopfNormalForm = HopfNormalForm { cubic: -1.0, quintic: 0.0 };
/// Subcritical with a quintic saturation: `r' = p r + r³ − r⁵`.
pub const SUBCRITICAL: HopfNormalForm = HopfNormalForm { cubic: 1.0, quintic: -1.0 };

impl HopfNormalForm {
    fn growth(&self, r2: f64, p: f64) -> f64 {
        p + self.cubic * r2 + self.quintic * r2 * r2
    }
    /// d g / d(r²).
    fn growth_slope(&self, r2: f64) -> f64 {
        self.cubic + 2.0 * self.quintic * r2
    }
}

impl VectorField for HopfNormalForm {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], p: f64, out: &mut [f64]) {
        let g = self.growth(x[0] * x[0] + x[1] * x[1], p);
        out[0] = g * x[0] - x[1];
        out[1] = g * x[1] + x[0];
    }
    fn jacobian(&self, x: &[f64], p: f64, out: &mut DMatrix<f64>) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let (g, s) = (self.growth(r2, p), self.growth_slope(r2));
        // ∂g/∂xᵢ = 2 s xᵢ.
        out[(0, 0)] = g + 2.0 * s * x[0] * x[0];
        out[(0, 1)] = 2.0 * s * x[0] * x[1] - 1.0;
        out[(1, 0)] = 2.0 * s * x[0] * x[1] + 1.0;
        out[(1, 1)] = g + 2.0 * s * x[1] * x[1];
    }
    fn parameter_derivative(&self, x: &[f64], _p: f64, out: &mut [f64]) {
        out[0] = x[0];
        out[1] = x[1];
    }
}

/// `x'' + x + k max(0, x − δ) = 0` with parameter `k`: conservative, continuous, its Jacobian
/// jumps on `x = δ`.
pub struct OneSidedSpring {
    pub clearance: f64,
}

impl OneSidedSpring {
    /// The period of the orbit through the left turning point `x = −b`, in closed form: harmonic
    /// (ω = 1) left of `δ`, harmonic about `x_c = kδ/(1 + k)` with `ω₁ = √(1 + k)` right of it.
    /// Returns `(time of the first crossing of δ, time spent right of δ, period)`.
    pub fn closed_form(&self, b: f64, k: f64) -> (f64, f64, f64) {
        let d = self.clearance;
        let t1 = (-d / b).acos();
        let speed = (b * b - d * d).sqrt();
        let omega = (1.0 + k).sqrt();
        let entry = d / (1.0 + k); // δ − x_c
        let amplitude = (entry * entry + speed * speed / (omega * omega)).sqrt();
        let right = 2.0 * (entry / amplitude).acos() / omega;
        (t1, right, 2.0 * t1 + right)
    }
}

impl VectorField for OneSidedSpring {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], k: f64, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -x[0] - k * (x[0] - self.clearance).max(0.0);
    }
    fn jacobian(&self, x: &[f64], k: f64, out: &mut DMatrix<f64>) {
        let engaged = if x[0] > self.clearance { 1.0 } else { 0.0 };
        out[(0, 0)] = 0.0;
        out[(0, 1)] = 1.0;
        out[(1, 0)] = -1.0 - k * engaged;
        out[(1, 1)] = 0.0;
    }
    fn parameter_derivative(&self, x: &[f64], _k: f64, out: &mut [f64]) {
        out[0] = 0.0;
        out[1] = -(x[0] - self.clearance).max(0.0);
    }
    fn switching_count(&self) -> usize {
        1
    }
    fn switching(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[0] - self.clearance;
    }
}

/// Van der Pol's oscillator `x'' − μ(1 − x²)x' + x = 0` with parameter `μ`.
pub struct VanDerPol;

impl VectorField for VanDerPol {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], mu: f64, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
    fn jacobian(&self, x: &[f64], mu: f64, out: &mut DMatrix<f64>) {
        out[(0, 0)] = 0.0;
        out[(0, 1)] = 1.0;
        out[(1, 0)] = -2.0 * mu * x[0] * x[1] - 1.0;
        out[(1, 1)] = mu * (1.0 - x[0] * x[0]);
    }
    fn parameter_derivative(&self, x: &[f64], _mu: f64, out: &mut [f64]) {
        out[0] = 0.0;
        out[1] = (1.0 - x[0] * x[0]) * x[1];
    }
}

/// Van der Pol's oscillator with a one-sided spring: `x'' − μ(1 − x²)x' + x + k max(0, x − δ) = 0`,
/// parameter `μ`; a stable cycle that crosses the switching surface `x = δ` twice per period.
pub struct StoppedVanDerPol {
    pub clearance: f64,
    pub stiffness: f64,
}

impl VectorField for StoppedVanDerPol {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], mu: f64, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0] - self.stiffness * (x[0] - self.clearance).max(0.0);
    }
    fn jacobian(&self, x: &[f64], mu: f64, out: &mut DMatrix<f64>) {
        let engaged = if x[0] > self.clearance { 1.0 } else { 0.0 };
        out[(0, 0)] = 0.0;
        out[(0, 1)] = 1.0;
        out[(1, 0)] = -2.0 * mu * x[0] * x[1] - 1.0 - self.stiffness * engaged;
        out[(1, 1)] = mu * (1.0 - x[0] * x[0]);
    }
    fn parameter_derivative(&self, x: &[f64], _mu: f64, out: &mut [f64]) {
        out[0] = 0.0;
        out[1] = (1.0 - x[0] * x[0]) * x[1];
    }
    fn switching_count(&self) -> usize {
        1
    }
    fn switching(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[0] - self.clearance;
    }
}
