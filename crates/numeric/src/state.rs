//! First-order state matrices of second-order and polynomial systems.
//!
//! A linear system `P(d/dt) q = 0` with `P(s) = Σ_{k=0}^{d} A_k s^k` and an
//! invertible leading coefficient `A_d` has the same characteristic roots
//! (`det P(s) = 0`) as the first-order system `x' = C x` with state
//! `x = [q, q', …, q^(d-1)]` and the block companion matrix
//!
//! ```text
//!     ⎡  0        I        0     …    0          ⎤
//!     ⎢  0        0        I     …    0          ⎥
//! C = ⎢  ⋮                       ⋱    ⋮          ⎥
//!     ⎢  0        0        0     …    I          ⎥
//!     ⎣ -A_d⁻¹A₀  -A_d⁻¹A₁  …         -A_d⁻¹A_{d-1} ⎦
//! ```
//!
//! For `d = 2` with `A₂ = M`, `A₁ = C`, `A₀ = K` this is the familiar
//! `[[0, I], [-M⁻¹K, -M⁻¹C]]`.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::error::{NumericError, Result, ensure_dimension, ensure_finite};

/// `M q'' + C q' + K q = 0` with `n × n` matrices (none need be symmetric
/// or diagonal).
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrderSystem {
    /// Mass matrix `M`; must be invertible.
    pub mass: DMatrix<f64>,
    /// Damping matrix `C`.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix `K` (may include non-symmetric circulatory terms).
    pub stiffness: DMatrix<f64>,
}

impl SecondOrderSystem {
    /// Number of degrees of freedom `n` (the state has `2n` entries).
    pub fn dof(&self) -> usize {
        self.mass.nrows()
    }

    /// The `2n × 2n` state matrix `[[0, I], [-M⁻¹K, -M⁻¹C]]` for state
    /// `x = [q, q']`.
    ///
    /// # Errors
    /// [`NumericError::DimensionMismatch`] if the matrices are not all
    /// `n × n`, [`NumericError::NonFinite`] on NaN/∞ entries,
    /// [`NumericError::SingularMass`] if `M` is singular to working precision.
    pub fn state_matrix(&self) -> Result<DMatrix<f64>> {
        let n = self.mass.nrows();
        check_square("mass matrix", &self.mass, n)?;
        check_square("damping matrix", &self.damping, n)?;
        check_square("stiffness matrix", &self.stiffness, n)?;
        ensure_finite(self.mass.iter(), "mass matrix")?;
        ensure_finite(self.damping.iter(), "damping matrix")?;
        ensure_finite(self.stiffness.iter(), "stiffness matrix")?;
        companion_unchecked(&[&self.stiffness, &self.damping, &self.mass])
    }
}

/// A square matrix polynomial `P(s) = Σ_{k=0}^{d} A_k s^k`, stored as its
/// coefficient matrices `[A₀, A₁, …, A_d]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialMatrix {
    coefficients: Vec<DMatrix<f64>>,
}

impl PolynomialMatrix {
    /// Validates and wraps `[A₀, …, A_d]`: at least two coefficients (degree
    /// `d ≥ 1`), all `n × n` with `n ≥ 1`, all finite.
    ///
    /// Invertibility of `A_d` is checked by [`Self::companion_matrix`].
    pub fn new(coefficients: Vec<DMatrix<f64>>) -> Result<Self> {
        validate_coefficients(&coefficients)?;
        Ok(Self { coefficients })
    }

    /// The coefficient matrices `[A₀, …, A_d]`.
    pub fn coefficients(&self) -> &[DMatrix<f64>] {
        &self.coefficients
    }

    /// Degree `d`.
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// Matrix size `n`.
    pub fn size(&self) -> usize {
        self.coefficients[0].nrows()
    }

    /// `P(s)` at a complex point, by Horner's rule. Useful to check that a
    /// computed root satisfies `det P(λ) = 0` or `P(λ) v = 0`.
    pub fn evaluate(&self, s: Complex64) -> DMatrix<Complex64> {
        let n = self.size();
        let mut value = DMatrix::<Complex64>::zeros(n, n);
        for coefficient in self.coefficients.iter().rev() {
            value = value * s + coefficient.map(|x| Complex64::new(x, 0.0));
        }
        value
    }

    /// The `dn × dn` block companion matrix (see the module docs).
    ///
    /// # Errors
    /// [`NumericError::SingularMass`] if `A_d` is singular to working precision.
    pub fn companion_matrix(&self) -> Result<DMatrix<f64>> {
        let refs: Vec<&DMatrix<f64>> = self.coefficients.iter().collect();
        companion_unchecked(&refs)
    }
}

/// Block companion state matrix of `P(s) = Σ A_k s^k` given `[A₀, …, A_d]`;
/// see the module docs. Equivalent to
/// `PolynomialMatrix::new(coefficients.to_vec())?.companion_matrix()`
/// without the copy.
pub fn companion_matrix(coefficients: &[DMatrix<f64>]) -> Result<DMatrix<f64>> {
    validate_coefficients(coefficients)?;
    let refs: Vec<&DMatrix<f64>> = coefficients.iter().collect();
    companion_unchecked(&refs)
}

fn check_square(what: &'static str, m: &DMatrix<f64>, n: usize) -> Result<()> {
    ensure_dimension(what, n, m.nrows())?;
    ensure_dimension(what, n, m.ncols())
}

fn validate_coefficients(coefficients: &[DMatrix<f64>]) -> Result<()> {
    if coefficients.len() < 2 {
        return Err(NumericError::InvalidArgument {
            what: "polynomial coefficients",
            reason: "need at least [A0, A1] (degree >= 1)",
        });
    }
    let n = coefficients[0].nrows();
    if n == 0 {
        return Err(NumericError::InvalidArgument {
            what: "polynomial coefficients",
            reason: "matrices must be at least 1x1",
        });
    }
    for a in coefficients {
        check_square("polynomial coefficient", a, n)?;
        ensure_finite(a.iter(), "polynomial coefficient")?;
    }
    Ok(())
}

/// Inverse of the leading coefficient, rejecting matrices whose reciprocal
/// 1-norm condition number is below `n·ε` (a numerically singular `A_d`
/// would produce garbage eigenvalues of enormous magnitude rather than an
/// honest failure).
fn inverse_of_leading(lead: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = lead.nrows();
    let Some(inverse) = lead.clone().try_inverse() else {
        return Err(NumericError::SingularMass { reciprocal_condition: 0.0 });
    };
    let reciprocal_condition = 1.0 / (norm_1(lead) * norm_1(&inverse));
    if !reciprocal_condition.is_finite() || reciprocal_condition < n as f64 * f64::EPSILON {
        let reciprocal_condition = if reciprocal_condition.is_finite() { reciprocal_condition } else { 0.0 };
        return Err(NumericError::SingularMass { reciprocal_condition });
    }
    Ok(inverse)
}

/// Maximum absolute column sum.
fn norm_1(m: &DMatrix<f64>) -> f64 {
    m.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// Assumes validated `[A₀, …, A_d]` (all `n × n`, finite, `d ≥ 1`).
fn companion_unchecked(coefficients: &[&DMatrix<f64>]) -> Result<DMatrix<f64>> {
    let d = coefficients.len() - 1;
    let n = coefficients[0].nrows();
    let lead_inverse = inverse_of_leading(coefficients[d])?;
    let mut c = DMatrix::<f64>::zeros(d * n, d * n);
    for block in 0..d - 1 {
        for i in 0..n {
            c[(block * n + i, (block + 1) * n + i)] = 1.0;
        }
    }
    for (k, a_k) in coefficients[..d].iter().enumerate() {
        // Block (d−1, k) ← −A_d⁻¹ A_k, written in place.
        c.view_mut(((d - 1) * n, k * n), (n, n)).gemm(-1.0, &lead_inverse, *a_k, 0.0);
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_order_layout() {
        let system = SecondOrderSystem {
            mass: DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 4.0]),
            damping: DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 8.0]),
            stiffness: DMatrix::from_row_slice(2, 2, &[6.0, -2.0, 4.0, 12.0]),
        };
        let a = system.state_matrix().unwrap();
        let expected = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, //
                0.0, 0.0, 0.0, 1.0, //
                -3.0, 1.0, -1.0, 0.0, //
                -1.0, -3.0, 0.0, -2.0,
            ],
        );
        assert_eq!(a, expected);
    }

    #[test]
    fn cubic_companion_has_identity_superdiagonal() {
        let a0 = DMatrix::from_element(1, 1, 6.0);
        let a1 = DMatrix::from_element(1, 1, 11.0);
        let a2 = DMatrix::from_element(1, 1, 6.0);
        let a3 = DMatrix::from_element(1, 1, 1.0);
        let c = companion_matrix(&[a0, a1, a2, a3]).unwrap();
        let expected = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -6.0, -11.0, -6.0]);
        assert_eq!(c, expected);
    }

    #[test]
    fn nearly_singular_lead_is_rejected() {
        let lead = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-15]);
        let zero = DMatrix::zeros(2, 2);
        assert!(matches!(companion_matrix(&[zero, lead]), Err(NumericError::SingularMass { .. })));
    }
}
