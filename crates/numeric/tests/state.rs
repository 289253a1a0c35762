//! State matrices of second-order and polynomial systems.

mod common;

use approx::assert_abs_diff_eq;
use numeric::{
    Complex64, DMatrix, NumericError, PolynomialMatrix, SecondOrderSystem, companion_matrix, eigenpairs, eigenvalues,
};

/// Smallest over largest singular value of a complex matrix.
fn singularity(m: &DMatrix<Complex64>) -> f64 {
    let sv = m.clone().svd(false, false).singular_values;
    sv.min() / sv.max()
}

fn coupled_system() -> SecondOrderSystem {
    SecondOrderSystem {
        // Non-diagonal, non-symmetric mass matrix.
        mass: DMatrix::from_row_slice(3, 3, &[2.0, 0.5, 0.0, 0.3, 1.5, 0.2, 0.0, 0.1, 1.0]),
        damping: DMatrix::from_row_slice(3, 3, &[0.4, -0.1, 0.0, -0.1, 0.3, 0.05, 0.0, 0.05, 0.2]),
        stiffness: DMatrix::from_row_slice(3, 3, &[5.0, -2.0, 0.0, -2.0, 4.0, -1.0, 0.7, -1.0, 3.0]),
    }
}

#[test]
fn state_matrix_roots_are_roots_of_the_matrix_polynomial() {
    let system = coupled_system();
    let a = system.state_matrix().unwrap();
    let polynomial =
        PolynomialMatrix::new(vec![system.stiffness.clone(), system.damping.clone(), system.mass.clone()]).unwrap();
    assert_eq!(polynomial.companion_matrix().unwrap(), a);
    let pairs = eigenpairs(&a).unwrap();
    assert_eq!(pairs.len(), 6);
    for pair in pairs {
        let p = polynomial.evaluate(pair.value);
        assert!(singularity(&p) < 1e-13, "P(λ) not singular at λ = {}", pair.value);
        // The state eigenvector is [q, λ q] and P(λ) q = 0.
        let q = pair.vector.rows(0, 3).into_owned();
        let velocity = pair.vector.rows(3, 3).into_owned();
        assert!((velocity - &q * pair.value).norm() < 1e-12);
        assert!((p * q).norm() < 1e-12);
    }
}

#[test]
fn cubic_matrix_polynomial_companion() {
    // P(s) = A₃s³ + A₂s² + A₁s + A₀ with a non-identity leading coefficient.
    let coefficients = vec![
        DMatrix::from_row_slice(2, 2, &[6.0, 1.0, 0.0, 2.0]),
        DMatrix::from_row_slice(2, 2, &[11.0, 0.0, 1.0, 5.0]),
        DMatrix::from_row_slice(2, 2, &[6.0, -1.0, 0.5, 4.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.0, 1.5]),
    ];
    let polynomial = PolynomialMatrix::new(coefficients.clone()).unwrap();
    assert_eq!(polynomial.degree(), 3);
    assert_eq!(polynomial.size(), 2);
    let c = companion_matrix(&coefficients).unwrap();
    assert_eq!(c.shape(), (6, 6));
    for pair in eigenpairs(&c).unwrap() {
        let q = pair.vector.rows(0, 2).into_owned();
        // Blocks of the state vector are [q, λq, λ²q].
        assert!((pair.vector.rows(2, 2) - &q * pair.value).norm() < 1e-11);
        assert!((pair.vector.rows(4, 2) - &q * pair.value * pair.value).norm() < 1e-11);
        assert!(singularity(&polynomial.evaluate(pair.value)) < 1e-12);
    }
}

#[test]
fn scalar_polynomials_give_their_roots() {
    // s² + 3s + 2 = (s + 1)(s + 2).
    let one = |x: f64| DMatrix::from_element(1, 1, x);
    let values = eigenvalues(&companion_matrix(&[one(2.0), one(3.0), one(1.0)]).unwrap()).unwrap();
    assert_abs_diff_eq!(values[0].re, -1.0, epsilon = 1e-14);
    assert_abs_diff_eq!(values[1].re, -2.0, epsilon = 1e-14);
    // First order: 4s + 2 = 0.
    let values = eigenvalues(&companion_matrix(&[one(2.0), one(4.0)]).unwrap()).unwrap();
    assert_eq!(values, vec![Complex64::new(-0.5, 0.0)]);
}

#[test]
fn singular_mass_is_a_typed_error() {
    let mut system = coupled_system();
    system.mass = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 0.0, 2.0, 4.0, 0.0, 0.0, 0.0, 1.0]);
    assert!(matches!(system.state_matrix(), Err(NumericError::SingularMass { .. })));
    // Singular only to working precision.
    system.mass = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 0.0, 2.0, 4.0 + 1e-15, 0.0, 0.0, 0.0, 1.0]);
    assert!(matches!(system.state_matrix(), Err(NumericError::SingularMass { .. })));
    system.mass = DMatrix::zeros(3, 3);
    assert_eq!(system.state_matrix(), Err(NumericError::SingularMass { reciprocal_condition: 0.0 }));
}

#[test]
fn malformed_systems_are_typed_errors() {
    let mut system = coupled_system();
    system.stiffness[(2, 1)] = f64::NAN;
    assert_eq!(system.state_matrix(), Err(NumericError::NonFinite { what: "stiffness matrix" }));

    let mut system = coupled_system();
    system.damping = DMatrix::zeros(2, 2);
    assert!(matches!(
        system.state_matrix(),
        Err(NumericError::DimensionMismatch { what: "damping matrix", expected: 3, found: 2 })
    ));

    assert!(matches!(PolynomialMatrix::new(vec![DMatrix::identity(2, 2)]), Err(NumericError::InvalidArgument { .. })));
    assert!(matches!(
        PolynomialMatrix::new(vec![DMatrix::zeros(0, 0), DMatrix::zeros(0, 0)]),
        Err(NumericError::InvalidArgument { .. })
    ));
    assert!(matches!(
        companion_matrix(&[DMatrix::identity(2, 2), DMatrix::identity(3, 3)]),
        Err(NumericError::DimensionMismatch { .. })
    ));
}

#[test]
fn wheelset_state_matrix_has_expected_layout() {
    let a = common::wheelset(2.0).unwrap();
    assert_eq!(a.shape(), (4, 4));
    // Lower blocks are −M⁻¹K and −M⁻¹C with M = diag(1, j).
    assert_abs_diff_eq!(a[(2, 0)], -common::E2, epsilon = 1e-15);
    assert_abs_diff_eq!(a[(2, 1)], common::MU, epsilon = 1e-15);
    assert_abs_diff_eq!(a[(3, 0)], -common::MU * common::ALPHA / common::J, epsilon = 1e-13);
    assert_abs_diff_eq!(a[(3, 3)], -common::MU / 2.0 / common::J, epsilon = 1e-13);
    assert_eq!(a[(0, 2)], 1.0);
    assert_eq!(a[(1, 3)], 1.0);
}
