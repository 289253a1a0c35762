//! Eigenvalues, eigenvectors and mode shapes.

mod common;

use approx::assert_abs_diff_eq;
use common::Rng;
use nalgebra::{Matrix4, SMatrix, Schur};
use numeric::{
    Complex64, DMatrix, NumericError, eigenpairs, eigenvalue_order, eigenvalues, eigenvalues_fixed, eigenvector,
    mode_shape, optimal_assignment,
};
use proptest::prelude::*;

fn norm_1(a: &DMatrix<f64>) -> f64 {
    a.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// Largest distance between two eigenvalue sets after optimal matching.
fn set_distance(x: &[Complex64], y: &[Complex64]) -> f64 {
    assert_eq!(x.len(), y.len());
    let cost = DMatrix::from_fn(x.len(), y.len(), |i, j| (x[i] - y[j]).norm());
    let assignment = optimal_assignment(&cost).unwrap();
    assignment.iter().enumerate().map(|(i, &j)| cost[(i, j)]).fold(0.0, f64::max)
}

/// Checks `A V = V Λ` column by column, entrywise, with a tolerance scaled
/// by the matrix order and norm (`‖v‖∞ = 1` by construction), and the
/// normalisation of every eigenvector.
fn assert_reconstructs(a: &DMatrix<f64>) {
    let n = a.nrows();
    let tolerance = 64.0 * n as f64 * f64::EPSILON * norm_1(a);
    let pairs = eigenpairs(a).unwrap();
    assert_eq!(pairs.len(), n);
    let ac = a.map(|x| Complex64::new(x, 0.0));
    for pair in &pairs {
        let residual = &ac * &pair.vector - &pair.vector * pair.value;
        for z in residual.iter() {
            assert_abs_diff_eq!(z.re, 0.0, epsilon = tolerance);
            assert_abs_diff_eq!(z.im, 0.0, epsilon = tolerance);
        }
        let largest = pair.vector.iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert!(pair.vector.iter().any(|z| *z == Complex64::new(1.0, 0.0)), "no unit component");
        assert!(largest <= 1.0 + 1e-9, "largest component {largest} exceeds 1");
    }
    // Matrix form: ‖AV − VΛ‖_F small relative to ‖A‖ ‖V‖_F.
    let v = DMatrix::from_columns(&pairs.iter().map(|p| p.vector.clone()).collect::<Vec<_>>());
    let lambda = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(n, pairs.iter().map(|p| p.value)));
    let defect = common::frobenius(&(&ac * &v - &v * lambda));
    assert!(defect <= tolerance * common::frobenius(&v), "‖AV − VΛ‖ = {defect:e}");
}

#[test]
fn eigenpairs_reconstruct_seeded_random_matrices() {
    let mut rng = Rng::new(0x5eed_0001);
    for n in 2..=8 {
        for _ in 0..40 {
            assert_reconstructs(&rng.matrix(n));
        }
    }
}

#[test]
fn eigenpairs_reconstruct_graded_and_large_matrices() {
    let mut rng = Rng::new(0x5eed_0002);
    for n in 2..=12 {
        for grading in [1.0f64, 10.0, 1e3] {
            // D A D⁻¹ with D = diag(gᵏ): same eigenvalues, entries spanning
            // many orders of magnitude (what balancing is for).
            let a = rng.matrix(n);
            let graded = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * grading.powi(i as i32 - j as i32));
            assert_reconstructs(&graded);
        }
    }
}

#[test]
fn small_solver_agrees_with_nalgebra_schur() {
    let mut rng = Rng::new(0x5eed_0003);
    // Every unrolled order, and the shared 32 × 32 array at the assembled vehicles' 12 and 28 and its ends.
    for n in (1..=8).chain([9, 12, 28, 32]) {
        for _ in 0..if n <= 8 { 60 } else { 15 } {
            let a = &rng.matrix(n) * rng.range(0.1, 100.0);
            let ours = eigenvalues(&a).unwrap();
            let reference: Vec<Complex64> = Schur::new(a.clone()).complex_eigenvalues().iter().copied().collect();
            let distance = set_distance(&ours, &reference);
            assert!(distance <= 1e-10 * norm_1(&a), "n = {n}: distance {distance:e}\n{a}");
        }
    }
}

#[test]
fn static_fast_path_matches_dynamic() {
    let mut rng = Rng::new(0x5eed_0004);
    for _ in 0..50 {
        let a4 = Matrix4::from_fn(|_, _| rng.range(-3.0, 3.0));
        let dynamic = eigenvalues(&DMatrix::from_fn(4, 4, |i, j| a4[(i, j)])).unwrap();
        assert_eq!(eigenvalues_fixed(&a4).unwrap().to_vec(), dynamic);
        let a6 = SMatrix::<f64, 6, 6>::from_fn(|_, _| rng.range(-3.0, 3.0));
        let dynamic = eigenvalues(&DMatrix::from_fn(6, 6, |i, j| a6[(i, j)])).unwrap();
        assert_eq!(eigenvalues_fixed(&a6).unwrap().to_vec(), dynamic);
    }
}

#[test]
fn eigenvalues_are_sorted_by_real_then_imaginary_part() {
    let mut rng = Rng::new(0x5eed_0005);
    for _ in 0..50 {
        let values = eigenvalues(&rng.matrix(7)).unwrap();
        for w in values.windows(2) {
            assert_ne!(eigenvalue_order(&w[0], &w[1]), std::cmp::Ordering::Greater, "{values:?}");
        }
    }
    let rotation = DMatrix::from_row_slice(2, 2, &[-1.0, 3.0, -3.0, -1.0]);
    let values = eigenvalues(&rotation).unwrap();
    assert_eq!(values[0].im, 3.0);
    assert_eq!(values[1].im, -3.0);
}

#[test]
fn companion_of_known_quartic() {
    // (s−1)(s−2)(s−3)(s−4) = s⁴ − 10s³ + 35s² − 50s + 24.
    let c = DMatrix::from_row_slice(
        4,
        4,
        &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -24.0, 50.0, -35.0, 10.0],
    );
    let values = eigenvalues(&c).unwrap();
    for (value, expected) in values.iter().zip([4.0, 3.0, 2.0, 1.0]) {
        assert_abs_diff_eq!(value.re, expected, epsilon = 1e-11);
        assert_eq!(value.im, 0.0);
    }
}

#[test]
fn cyclic_permutations_need_exceptional_shifts_and_still_converge() {
    // Plain Francis shifts stagnate on cyclic permutation matrices; the
    // eigenvalues are the roots of unity.
    for n in [3usize, 4, 5, 8] {
        let p = DMatrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
        let values = eigenvalues(&p).unwrap();
        let roots: Vec<Complex64> =
            (0..n).map(|k| Complex64::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64)).collect();
        assert!(set_distance(&values, &roots) < 1e-12, "n = {n}: {values:?}");
    }
}

#[test]
fn degenerate_matrices() {
    assert!(eigenvalues(&DMatrix::zeros(0, 0)).unwrap().is_empty());
    assert!(eigenvalues(&DMatrix::zeros(5, 5)).unwrap().iter().all(|z| *z == Complex64::new(0.0, 0.0)));
    let identity = eigenvalues(&DMatrix::identity(6, 6)).unwrap();
    assert!(identity.iter().all(|z| (z - 1.0).norm() < 1e-15));
    // A 3 × 3 Jordan block: eigenvalue 2 is defective, so perturbations of
    // size ε move it by about ε^{1/3}.
    let jordan = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 2.0]);
    assert!(eigenvalues(&jordan).unwrap().iter().all(|z| (z - 2.0).norm() < 1e-5));
    // Triangular with a wide dynamic range: small eigenvalue keeps its
    // relative accuracy.
    let graded = DMatrix::from_row_slice(3, 3, &[1e8, 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1e-8]);
    let values = eigenvalues(&graded).unwrap();
    assert_abs_diff_eq!(values[2].re, 1e-8, epsilon = 1e-20);
}

#[test]
fn non_finite_and_non_square_inputs_are_typed_errors() {
    let mut a = DMatrix::<f64>::identity(3, 3);
    a[(1, 2)] = f64::NAN;
    assert_eq!(eigenvalues(&a), Err(NumericError::NonFinite { what: "matrix" }));
    a[(1, 2)] = f64::INFINITY;
    assert_eq!(eigenvalues(&a), Err(NumericError::NonFinite { what: "matrix" }));
    assert!(matches!(eigenvalues(&DMatrix::zeros(2, 3)), Err(NumericError::DimensionMismatch { .. })));
    assert!(matches!(
        eigenvector(&DMatrix::identity(2, 2), Complex64::new(f64::NAN, 0.0)),
        Err(NumericError::NonFinite { what: "eigenvalue" })
    ));
    assert!(matches!(
        eigenvector(&DMatrix::identity(2, 2), Complex64::new(3.0, 0.0)),
        Err(NumericError::InvalidArgument { what: "eigenvalue", .. })
    ));
}

/// Undamped 2-DOF chain `q'' + K q = 0`, `K = [[2, −1], [−1, 2]]`: in-phase
/// mode `(1, 1)` at `ω = 1` and anti-phase mode `(1, −1)` at `ω = √3`. In the
/// state vector `[q, q']` the velocities lead the displacements by 90°.
#[test]
fn mode_shapes_of_two_mass_chain() {
    let a = numeric::SecondOrderSystem {
        mass: DMatrix::identity(2, 2),
        damping: DMatrix::zeros(2, 2),
        stiffness: DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]),
    }
    .state_matrix()
    .unwrap();
    let values = eigenvalues(&a).unwrap();
    let slow = values.iter().find(|z| (z.im - 1.0).abs() < 1e-12).copied().unwrap();
    let fast = values.iter().find(|z| (z.im - 3f64.sqrt()).abs() < 1e-12).copied().unwrap();

    let in_phase = mode_shape(eigenvector(&a, slow).unwrap().as_slice(), 0).unwrap();
    for ratio in &in_phase.amplitude_ratio {
        assert_abs_diff_eq!(*ratio, 1.0, epsilon = 1e-12);
    }
    assert_abs_diff_eq!(in_phase.phase_degrees[1], 0.0, epsilon = 1e-9);
    assert_abs_diff_eq!(in_phase.phase_degrees[2], 90.0, epsilon = 1e-9);
    assert_abs_diff_eq!(in_phase.phase_degrees[3], 90.0, epsilon = 1e-9);

    let vector = eigenvector(&a, fast).unwrap();
    let anti_phase = mode_shape(&vector.as_slice()[..2], 0).unwrap();
    assert_abs_diff_eq!(anti_phase.amplitude_ratio[1], 1.0, epsilon = 1e-12);
    assert_abs_diff_eq!(anti_phase.phase_degrees[1].abs(), 180.0, epsilon = 1e-9);
    // Velocity amplitude is ω times displacement amplitude.
    let velocity = mode_shape(vector.as_slice(), 0).unwrap();
    assert_abs_diff_eq!(velocity.amplitude_ratio[2], 3f64.sqrt(), epsilon = 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Σλ = tr A, Πλ = det A, and non-real eigenvalues come in exact
    /// conjugate pairs.
    #[test]
    fn trace_determinant_and_conjugate_pairs(entries in proptest::collection::vec(-10.0f64..10.0, 16)) {
        let a = DMatrix::from_row_slice(4, 4, &entries);
        let values = eigenvalues(&a).unwrap();
        let scale = 1.0 + norm_1(&a);
        let sum: Complex64 = values.iter().sum();
        prop_assert!((sum.re - a.trace()).abs() <= 1e-12 * scale * 4.0);
        prop_assert!(sum.im.abs() <= 1e-12 * scale * 4.0);
        let product: Complex64 = values.iter().product();
        prop_assert!((product - a.determinant()).norm() <= 1e-11 * scale.powi(4));
        for z in values.iter().filter(|z| z.im != 0.0) {
            prop_assert!(values.contains(&z.conj()));
        }
    }
}
