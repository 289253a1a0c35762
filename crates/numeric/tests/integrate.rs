//! Time integration against the matrix exponential.

mod common;

use numeric::{
    Complex64, DMatrix, DVector, Dopri5Options, NumericError, SecondOrderSystem, Trajectory, dopri5, eigenpairs,
    linear, rk4,
};

/// A damped, coupled two-mass system (eigenvalues roughly −0.1 ± 1.0i and
/// −0.15 ± 1.7i).
fn test_system() -> DMatrix<f64> {
    SecondOrderSystem {
        mass: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.2]),
        damping: DMatrix::from_row_slice(2, 2, &[0.3, -0.1, -0.1, 0.2]),
        stiffness: DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]),
    }
    .state_matrix()
    .unwrap()
}

fn x0() -> DVector<f64> {
    DVector::from_vec(vec![1.0, 0.0, 0.0, 0.5])
}

/// Largest deviation of a trajectory from `e^{A t} x₀` over all samples.
fn worst_error(a: &DMatrix<f64>, trajectory: &Trajectory) -> f64 {
    trajectory
        .times
        .iter()
        .zip(&trajectory.states)
        .map(|(&t, x)| (x - common::expm(a, t) * x0()).amax())
        .fold(0.0, f64::max)
}

#[test]
fn reference_exponential_agrees_with_eigen_decomposition() {
    // x(t) = Σ c_k e^{λ_k t} v_k with V c = x₀: checks the Taylor reference
    // (and the eigenvectors) independently of each other.
    let a = test_system();
    let pairs = eigenpairs(&a).unwrap();
    let v = DMatrix::from_columns(&pairs.iter().map(|p| p.vector.clone()).collect::<Vec<_>>());
    let c = v.clone().lu().solve(&x0().map(|x| Complex64::new(x, 0.0))).unwrap();
    for t in [0.0, 0.7, 3.0, 10.0] {
        let modal: DVector<Complex64> =
            pairs.iter().zip(c.iter()).map(|(p, ck)| &p.vector * (ck * (p.value * t).exp())).sum();
        let reference = common::expm(&a, t) * x0();
        for (m, r) in modal.iter().zip(reference.iter()) {
            assert!((m.re - r).abs() < 1e-12 && m.im.abs() < 1e-12, "t = {t}: {m} vs {r}");
        }
    }
}

#[test]
fn rk4_matches_matrix_exponential_with_fourth_order_convergence() {
    let a = test_system();
    let coarse = rk4(linear(&a), 0.0, &x0(), 10.0, 500).unwrap();
    let fine = rk4(linear(&a), 0.0, &x0(), 10.0, 1000).unwrap();
    assert_eq!(fine.times.len(), 1001);
    assert_eq!(fine.last().unwrap().0, 10.0);
    assert_eq!(fine.evaluations, 4000);
    let (e_coarse, e_fine) = (worst_error(&a, &coarse), worst_error(&a, &fine));
    // Stated tolerance: h = 0.01 over ten time units stays below 1e-8.
    assert!(e_fine < 1e-8, "RK4 error {e_fine:e}");
    // Halving h divides the global error by about 2⁴ = 16.
    let ratio = e_coarse / e_fine;
    assert!((14.0..18.0).contains(&ratio), "error ratio {ratio}");
}

#[test]
fn dopri5_meets_its_tolerance_against_matrix_exponential() {
    let a = test_system();
    let tight = Dopri5Options { rtol: 1e-10, atol: 1e-12, ..Dopri5Options::default() };
    let loose = Dopri5Options { rtol: 1e-6, atol: 1e-8, ..Dopri5Options::default() };
    let precise = dopri5(linear(&a), 0.0, &x0(), 10.0, &tight).unwrap();
    let rough = dopri5(linear(&a), 0.0, &x0(), 10.0, &loose).unwrap();
    assert_eq!(precise.last().unwrap().0, 10.0);
    let (e_precise, e_rough) = (worst_error(&a, &precise), worst_error(&a, &rough));
    // Stated tolerances: global error within 10 × rtol for this mildly
    // damped system (local control does not bound global error exactly).
    assert!(e_precise < 1e-9, "tight error {e_precise:e}");
    assert!(e_rough < 1e-5, "loose error {e_rough:e}");
    assert!(e_precise < e_rough / 100.0);
    assert!(precise.times.len() > rough.times.len());
    // Steps are adaptive: far fewer than fixed-step RK4 needs for 1e-8.
    assert!(precise.evaluations < 4000, "{} evaluations", precise.evaluations);
}

#[test]
fn general_right_hand_sides() {
    // x' = −x², x(0) = 1  ⇒  x(t) = 1/(1 + t).
    let decay = |_: f64, x: &DVector<f64>| DVector::from_element(1, -x[0] * x[0]);
    let one = DVector::from_element(1, 1.0);
    let solution = rk4(decay, 0.0, &one, 3.0, 300).unwrap();
    assert!((solution.last().unwrap().1[0] - 0.25).abs() < 1e-8);
    let solution = dopri5(decay, 0.0, &one, 3.0, &Dopri5Options::default()).unwrap();
    assert!((solution.last().unwrap().1[0] - 0.25).abs() < 1e-7);
    // Time-dependent: x' = cos t, x(0) = 0  ⇒  x = sin t.
    let forced = |t: f64, _: &DVector<f64>| DVector::from_element(1, t.cos());
    let zero = DVector::from_element(1, 0.0);
    let solution = dopri5(forced, 0.0, &zero, 6.0, &Dopri5Options::default()).unwrap();
    for (t, x) in solution.times.iter().zip(&solution.states) {
        assert!((x[0] - t.sin()).abs() < 1e-7, "t = {t}");
    }
}

#[test]
fn stiff_wheelset_is_integrated_with_rejections_but_accurately() {
    // At v = 0.2 the wheelset has a root near −133: explicit steps must
    // stay below about 3.3/133, and the controller finds that by itself.
    let a = common::wheelset(0.2).unwrap();
    let start = DVector::from_vec(vec![0.01, 0.0, 0.0, 0.0]);
    let options = Dopri5Options { rtol: 1e-9, atol: 1e-12, ..Dopri5Options::default() };
    let solution = dopri5(linear(&a), 0.0, &start, 5.0, &options).unwrap();
    let reference = common::expm(&a, 5.0) * &start;
    assert!((solution.last().unwrap().1 - reference).amax() < 1e-9);
    assert!(solution.rejected_steps > 0);
}

#[test]
fn invalid_integration_requests_are_typed_errors() {
    let a = test_system();
    let mut bad = x0();
    bad[2] = f64::NAN;
    assert_eq!(rk4(linear(&a), 0.0, &bad, 1.0, 10), Err(NumericError::NonFinite { what: "initial state" }));
    assert_eq!(rk4(linear(&a), 1.0, &x0(), 1.0, 10), Err(NumericError::InvalidInterval { lower: 1.0, upper: 1.0 }));
    assert!(matches!(rk4(linear(&a), 0.0, &x0(), 1.0, 0), Err(NumericError::InvalidArgument { .. })));
    let options = Dopri5Options { rtol: -1.0, ..Dopri5Options::default() };
    assert!(matches!(dopri5(linear(&a), 0.0, &x0(), 1.0, &options), Err(NumericError::InvalidArgument { .. })));
    let options = Dopri5Options { max_steps: 3, ..Dopri5Options::default() };
    assert!(matches!(dopri5(linear(&a), 0.0, &x0(), 100.0, &options), Err(NumericError::IntegrationFailed { .. })));
    let wrong_length = |_: f64, _: &DVector<f64>| DVector::zeros(3);
    assert!(matches!(rk4(wrong_length, 0.0, &x0(), 1.0, 10), Err(NumericError::DimensionMismatch { .. })));
    // x' = x² from x(0) = 1 blows up at t = 1: NaN/∞ is reported, not returned.
    let blow_up = |_: f64, x: &DVector<f64>| DVector::from_element(1, x[0] * x[0]);
    let result = dopri5(blow_up, 0.0, &DVector::from_element(1, 1.0), 2.0, &Dopri5Options::default());
    assert!(
        matches!(result, Err(NumericError::IntegrationFailed { .. } | NumericError::NonFinite { .. })),
        "{result:?}"
    );
    let result = rk4(blow_up, 0.0, &DVector::from_element(1, 1.0), 2.0, 10);
    assert_eq!(result, Err(NumericError::NonFinite { what: "derivative f(t, x)" }));
}

#[test]
fn mismatched_linear_system_is_an_error_not_a_panic() {
    let a = DMatrix::<f64>::identity(3, 3);
    assert!(matches!(rk4(linear(&a), 0.0, &x0(), 1.0, 10), Err(NumericError::DimensionMismatch { .. })));
    assert!(matches!(
        dopri5(linear(&a), 0.0, &x0(), 1.0, &Dopri5Options::default()),
        Err(NumericError::DimensionMismatch { .. })
    ));
}
