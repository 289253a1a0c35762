//! From the algebra crate's polynomial matrices to numbers.
//!
//! A square matrix `P(s)` of polynomials in `s` and other symbols becomes, once
//! the other symbols are bound, the coefficient matrices `[A₀, A₁, …, A_d]`
//! of `P(s) = Σ A_k s^k`, ready for [`crate::companion_matrix`]. One symbolic
//! expression thus serves both the exact and the numeric side.

use crate::error::{NumericError, Result};
use algebra::{Matrix, Poly, Var};
use nalgebra::DMatrix;

/// Coefficient matrices of `p(s)` with every other symbol given by `value`.
/// An unbound symbol or a non-finite coefficient is an error.
pub fn coefficient_matrices(p: &Matrix<Poly>, s: Var, value: &dyn Fn(Var) -> Option<f64>) -> Result<Vec<DMatrix<f64>>> {
    let (rows, cols) = (p.rows(), p.cols());
    if rows != cols {
        return Err(NumericError::DimensionMismatch { what: "polynomial matrix", expected: rows, found: cols });
    }
    let degree = (0..rows)
        .flat_map(|i| (0..cols).map(move |k| (i, k)))
        .filter_map(|(i, k)| p.get(i, k).degree_in(s))
        .max()
        .unwrap_or(0);
    let mut out = Vec::with_capacity(degree as usize + 1);
    for d in 0..=degree {
        let mut a = DMatrix::zeros(rows, cols);
        for i in 0..rows {
            for k in 0..cols {
                let c = p.get(i, k).coefficient(s, d).eval_f64(value).map_err(|_| NumericError::InvalidArgument {
                    what: "polynomial matrix",
                    reason: "a symbol other than the Laplace variable has no value",
                })?;
                if !c.is_finite() {
                    return Err(NumericError::NonFinite { what: "polynomial matrix coefficient" });
                }
                a[(i, k)] = c;
            }
        }
        out.push(a);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use algebra::parse_poly;

    #[test]
    fn coefficients_of_a_mass_spring_damper() {
        let s = Var::new("s");
        let m = Matrix::from_rows(vec![vec![parse_poly("m*s^2 + c*s + k").unwrap()]]).unwrap();
        let bind = |v: Var| match v.name() {
            "m" => Some(2.0),
            "c" => Some(0.5),
            "k" => Some(8.0),
            _ => None,
        };
        let a = coefficient_matrices(&m, s, &bind).unwrap();
        assert_eq!((a[0][(0, 0)], a[1][(0, 0)], a[2][(0, 0)]), (8.0, 0.5, 2.0));
        let eig = crate::eigenvalues(&crate::companion_matrix(&a).unwrap()).unwrap();
        // Roots of 2s² + 0.5s + 8: real part −1/8.
        assert!(eig.iter().all(|z| (z.re + 0.125).abs() < 1e-12));
        assert!(coefficient_matrices(&m, s, &|_| None).is_err());
    }
}
