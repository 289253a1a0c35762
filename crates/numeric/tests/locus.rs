//! Root-locus sweeps and damping factors.

mod common;

use approx::assert_abs_diff_eq;
use numeric::{Complex64, DMatrix, NumericError, damping_factor, eigenvalues, root_locus};

/// Pairs `(p − ½) ± 1.001i` and `(½ − p) ± 1.000i`, hidden by a rotation.
/// Their real parts cross at `p = ½`, where the two upper eigenvalues pass
/// within 0.001 of each other while each moves 0.01 per step of the sweep
/// below: matching to the nearest previous point, or sorting, swaps them.
fn near_crossing(p: f64) -> numeric::Result<DMatrix<f64>> {
    let q = common::mixing_rotation();
    Ok(&q * common::oscillator_blocks(&[(p - 0.5, 1.001), (0.5 - p, 1.0)]) * q.transpose())
}

fn sweep(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64).collect()
}

#[test]
fn branches_stay_continuous_through_a_near_crossing() {
    let params = sweep(0.0, 1.0, 101);
    let locus = root_locus(near_crossing, &params).unwrap();
    assert_eq!(locus.branches.len(), 4);
    assert_eq!(locus.parameters(), params);
    for branch in &locus.branches {
        assert_eq!(branch.len(), params.len());
        // Each branch keeps its frequency and moves along a straight line.
        let (p0, z0) = branch[0];
        let slope = (branch[1].1.re - z0.re) / (branch[1].0 - p0);
        assert_abs_diff_eq!(slope.abs(), 1.0, epsilon = 1e-9);
        for &(p, z) in branch {
            assert_abs_diff_eq!(z.im, z0.im, epsilon = 1e-9);
            assert_abs_diff_eq!(z.re, z0.re + slope * (p - p0), epsilon = 1e-9);
        }
    }
    // The test is not vacuous: the least stable eigenvalue changes identity
    // at p = ½, so "branch 0 = first in sorted order" would jump.
    let first = |p: f64| eigenvalues(&near_crossing(p).unwrap()).unwrap()[0];
    assert_abs_diff_eq!(first(0.2).im, 1.0, epsilon = 1e-9);
    assert_abs_diff_eq!(first(0.8).im, 1.001, epsilon = 1e-9);
}

#[test]
fn decreasing_sweeps_are_tracked_too() {
    let params: Vec<f64> = sweep(0.0, 1.0, 51).into_iter().rev().collect();
    let locus = root_locus(near_crossing, &params).unwrap();
    for branch in &locus.branches {
        let frequency = branch[0].1.im;
        assert!(branch.iter().all(|(_, z)| (z.im - frequency).abs() < 1e-9));
    }
}

#[test]
fn avoided_crossing_does_not_swap_branches() {
    // [[p, δ], [δ, −p]] has eigenvalues ±√(p² + δ²): they approach within
    // 2δ at p = 0 but never meet. The gap is resolved by the sweep (2δ is
    // four steps); an unresolved gap is indistinguishable from a crossing.
    let delta = 0.02;
    let family = |p: f64| Ok(DMatrix::from_row_slice(2, 2, &[p, delta, delta, -p]));
    let locus = root_locus(family, &sweep(-1.0, 1.0, 201)).unwrap();
    assert!(locus.branches[0].iter().all(|(_, z)| z.re > 0.0));
    assert!(locus.branches[1].iter().all(|(_, z)| z.re < 0.0));
}

#[test]
fn wheelset_locus_is_conjugate_symmetric_and_hits_the_critical_speed() {
    let params = sweep(0.05, 5.0, 500);
    let locus = root_locus(common::wheelset, &params).unwrap();
    assert_eq!(locus.branches.len(), 4);
    for k in 0..params.len() {
        let mut at: Vec<Complex64> = locus.branches.iter().map(|b| b[k].1).collect();
        let mut conjugates: Vec<Complex64> = at.iter().map(|z| z.conj()).collect();
        let order = |a: &Complex64, b: &Complex64| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im));
        at.sort_by(order);
        conjugates.sort_by(order);
        assert_eq!(at, conjugates);
    }
    // Branch 0 starts as the lightly damped kinematic mode; its damping
    // factor changes sign between the samples bracketing v* ≈ 0.949.
    let hunting = &locus.branches[0];
    let factors: Vec<f64> = hunting.iter().map(|&(_, z)| damping_factor(z).unwrap()).collect();
    let sign_changes: Vec<f64> = factors
        .windows(2)
        .zip(hunting.windows(2))
        .filter(|(f, _)| f[0] > 0.0 && f[1] <= 0.0)
        .map(|(_, h)| h[1].0)
        .collect();
    assert_eq!(sign_changes.len(), 1);
    assert!((sign_changes[0] - 0.949).abs() < 0.011, "{sign_changes:?}");
}

#[test]
fn damping_factor_definition() {
    assert_eq!(damping_factor(Complex64::new(-1.0, 2.0)), Some(0.5));
    assert_eq!(damping_factor(Complex64::new(-1.0, -2.0)), Some(0.5));
    assert_eq!(damping_factor(Complex64::new(0.3, -4.0)), Some(-0.075));
    assert_eq!(damping_factor(Complex64::new(-3.0, 0.0)), None);
    assert_eq!(damping_factor(Complex64::new(f64::NAN, 1.0)), None);
}

#[test]
fn invalid_sweeps_give_typed_errors() {
    assert!(root_locus(near_crossing, &[]).unwrap().branches.is_empty());
    assert!(root_locus(|_| Ok(DMatrix::zeros(0, 0)), &[0.0, 1.0]).unwrap().branches.is_empty());
    assert!(matches!(root_locus(near_crossing, &[0.0, 0.5, 0.4]), Err(NumericError::InvalidArgument { .. })));
    assert!(matches!(root_locus(near_crossing, &[0.0, 0.0]), Err(NumericError::InvalidArgument { .. })));
    assert!(matches!(root_locus(near_crossing, &[0.0, f64::NAN]), Err(NumericError::NonFinite { .. })));
    let nan = |p: f64| Ok(DMatrix::from_element(2, 2, if p > 0.5 { f64::NAN } else { 1.0 }));
    assert_eq!(root_locus(nan, &[0.0, 1.0]), Err(NumericError::NonFinite { what: "matrix" }));
    let growing = |p: f64| Ok(DMatrix::identity(if p > 0.5 { 3 } else { 2 }, if p > 0.5 { 3 } else { 2 }));
    assert!(matches!(root_locus(growing, &[0.0, 1.0]), Err(NumericError::DimensionMismatch { .. })));
}
