//! Floquet multipliers of a periodic orbit from its monodromy matrix.
//!
//! For a periodic orbit `x(t + T) = x(t)` of an autonomous field the monodromy matrix
//! `Φ = ∂x(T)/∂x₀` maps the flow direction `f(x₀)` to `f(x(T)) = f(x₀)`: `μ = 1` is always a
//! multiplier (the trivial one, a shift along the orbit). The orbit is (orbitally, linearly)
//! stable when the other `n − 1` multipliers lie inside the unit circle.
//!
//! The nontrivial multipliers are computed by deflation, not by picking the eigenvalue of `Φ`
//! nearest 1: with `Q = [q₁ Q₂]` orthogonal and `q₁ = f(x₀)/‖f(x₀)‖`, `QᵀΦQ` is block upper
//! triangular up to the orbit's residual (`Q₂ᵀΦq₁ ≈ 0`), so the nontrivial multipliers are the
//! eigenvalues of `Q₂ᵀΦQ₂`. This resolves a nontrivial multiplier near 1 (at a fold of cycles
//! `Φ` has a 2 × 2 Jordan block at 1, whose eigenvalues a perturbation ε splits by `√ε`, while the
//! deflated eigenvalue moves by `O(ε)`). The trivial multiplier reported is the eigenvalue of the
//! full `Φ` left over when the deflated ones are matched to them (minimum-cost assignment), so its
//! distance from 1 is an independent check of the orbit and the integration.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::eigen::eigenvalues;
use crate::error::{NumericError, Result, ensure_dimension, ensure_finite};
use crate::tracking::optimal_assignment;

/// The multipliers of a periodic orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct FloquetMultipliers {
    /// The `n − 1` nontrivial multipliers (deflated), by descending modulus.
    pub nontrivial: Vec<Complex64>,
    /// The eigenvalue of `Φ` that belongs to the flow direction (ideally exactly 1).
    pub trivial: Complex64,
    /// `‖Φ q₁ − q₁‖₂` for the unit flow direction `q₁`: how well `Φ` fixes `f(x₀)`.
    pub flow_invariance_defect: f64,
}

impl FloquetMultipliers {
    /// `|μ_trivial − 1|`.
    pub fn trivial_defect(&self) -> f64 {
        (self.trivial - 1.0).norm()
    }

    /// The largest modulus of a nontrivial multiplier (0 for a one-dimensional system).
    pub fn max_nontrivial_modulus(&self) -> f64 {
        self.nontrivial.first().map_or(0.0, |mu| mu.norm())
    }

    /// Linearly stable: every nontrivial multiplier strictly inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.max_nontrivial_modulus() < 1.0
    }
}

/// The Floquet multipliers of an orbit with monodromy matrix `monodromy` and flow direction
/// `flow_direction = f(x₀)` (see the module documentation).
///
/// # Errors
/// [`NumericError::DimensionMismatch`] for a non-square `Φ` or a direction of the wrong length;
/// [`NumericError::NonFinite`]; [`NumericError::DegenerateOrbit`] for `f(x₀) = 0` (an
/// equilibrium has no trivial multiplier); eigenvalue failures as [`eigenvalues`].
pub fn floquet_multipliers(monodromy: &DMatrix<f64>, flow_direction: &[f64]) -> Result<FloquetMultipliers> {
    let n = monodromy.nrows();
    ensure_dimension("monodromy matrix columns (must be square)", n, monodromy.ncols())?;
    ensure_dimension("flow direction length", n, flow_direction.len())?;
    ensure_finite(monodromy.iter(), "monodromy matrix")?;
    ensure_finite(flow_direction, "flow direction")?;
    let norm = flow_direction.iter().map(|v| v * v).sum::<f64>().sqrt();
    if n == 0 || norm == 0.0 {
        return Err(NumericError::DegenerateOrbit { reason: "the flow direction f(x₀) is zero (an equilibrium)" });
    }
    let q1: Vec<f64> = flow_direction.iter().map(|v| v / norm).collect();
    // Householder reflection H = I − 2wwᵀ/wᵀw with w = q₁ + sign(q₁₀) e₀: H e₀ = ∓q₁, so the other
    // columns of H are an orthonormal basis of q₁⊥.
    let sign = if q1[0] >= 0.0 { 1.0 } else { -1.0 };
    let mut w = q1.clone();
    w[0] += sign;
    let ww: f64 = w.iter().map(|v| v * v).sum();
    let householder = DMatrix::from_fn(n, n, |i, j| f64::from(u8::from(i == j)) - 2.0 * w[i] * w[j] / ww);
    let complement = householder.columns(1, n - 1);
    let deflated = complement.transpose() * monodromy * complement;
    let mut nontrivial = eigenvalues(&deflated)?;
    nontrivial.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));

    let phi_q1 = monodromy * nalgebra::DVector::from_column_slice(&q1);
    let flow_invariance_defect = phi_q1.iter().zip(&q1).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();

    // Match the deflated multipliers (rows 0..n−1) and the trivial one, expected at 1 (row n−1),
    // to the eigenvalues of Φ; the eigenvalue matched to the last row is the trivial multiplier.
    let full = eigenvalues(monodromy)?;
    let cost = DMatrix::from_fn(n, n, |r, c| {
        let target = if r + 1 < n { nontrivial[r] } else { Complex64::new(1.0, 0.0) };
        (full[c] - target).norm_sqr()
    });
    let assignment = optimal_assignment(&cost)?;
    let trivial = full[assignment[n - 1]];
    Ok(FloquetMultipliers { nontrivial, trivial, flow_invariance_defect })
}
