//! Critical-parameter search.

mod common;

use approx::assert_abs_diff_eq;
use numeric::{
    Complex64, CrossingDirection, DMatrix, NumericError, ScanOptions, SecondOrderSystem, StabilityVerdict, mode_shape,
    scan_stability,
};

/// Two masses, `M = I`, `K = [[2, −1], [−1, 2]]`, with modal damping
/// `C(p) = c(p) u uᵀ + ½ w wᵀ`, `u = (1, 1)/√2`, `w = (1, −1)/√2`,
/// `c(p) = 1 − p`.
///
/// Hand derivation: `u` and `w` are the eigenvectors of `K` (`ω² = 1` and
/// `ω² = 3`) and of `C`, so the modal coordinates decouple:
/// * `η₁'' + (1 − p) η₁' + η₁ = 0` has roots `λ = (−(1−p) ± √((1−p)² − 4))/2`,
///   complex for `|1 − p| < 2` with `Re λ = −(1 − p)/2`: it crosses zero at
///   `p = 1`, from negative to positive, with `λ = ±i`, so frequency 1;
/// * `η₂'' + ½ η₂' + 3 η₂ = 0` keeps `Re λ = −¼`.
///
/// The unstable mode at `p = 1` is `q ∝ u`: both masses with equal
/// amplitude and phase, velocities leading by 90°. For `p ∈ (1, 3)`,
/// `Re λ > 0` throughout.
fn modal_two_dof(c: impl Fn(f64) -> f64) -> impl Fn(f64) -> numeric::Result<DMatrix<f64>> {
    move |p| {
        let u = DMatrix::from_row_slice(2, 2, &[0.5, 0.5, 0.5, 0.5]);
        let w = DMatrix::from_row_slice(2, 2, &[0.5, -0.5, -0.5, 0.5]);
        SecondOrderSystem {
            mass: DMatrix::identity(2, 2),
            damping: u * c(p) + w * 0.5,
            stiffness: DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]),
        }
        .state_matrix()
    }
}

#[test]
fn two_dof_negative_damping_crosses_at_p_equals_one() {
    let scan = scan_stability(modal_two_dof(|p| 1.0 - p), 0.0, 2.0, &ScanOptions::default()).unwrap();
    assert_eq!(scan.crossings.len(), 1, "{:?}", scan.crossings);
    let crossing = &scan.crossings[0];
    assert_abs_diff_eq!(crossing.parameter, 1.0, epsilon = 1e-12);
    assert!(crossing.bracket.0 <= 1.0 && 1.0 <= crossing.bracket.1);
    assert!(crossing.bracket.1 - crossing.bracket.0 <= 1.01e-12);
    assert_eq!(crossing.direction, CrossingDirection::Destabilising);
    assert_abs_diff_eq!(crossing.frequency, 1.0, epsilon = 1e-9);
    assert_abs_diff_eq!(crossing.eigenvalue.im, 1.0, epsilon = 1e-9);
    // State eigenvector [q, q'] = [1, 1, i, i].
    let expected = [Complex64::new(1.0, 0.0), Complex64::new(1.0, 0.0), Complex64::i(), Complex64::i()];
    for (got, want) in crossing.eigenvector.iter().zip(expected) {
        assert!((got - want).norm() < 1e-9, "{}", crossing.eigenvector);
    }
    let shape = mode_shape(&crossing.eigenvector.as_slice()[..2], 0).unwrap();
    assert_abs_diff_eq!(shape.amplitude_ratio[1], 1.0, epsilon = 1e-9);
    assert_abs_diff_eq!(shape.phase_degrees[1], 0.0, epsilon = 1e-7);
    match scan.verdict() {
        StabilityVerdict::LosesStabilityAt(p) => assert_abs_diff_eq!(p, 1.0, epsilon = 1e-12),
        other => panic!("unexpected verdict {other:?}"),
    }
    assert!(scan.resolution.unresolved.is_empty());
}

/// Wickens' wheelset: `det P(s) = a₄s⁴ + a₃s³ + a₂s² + a₁s + a₀` with
/// `c = μ/v` and
///
/// ```text
/// a₄ = j,  a₃ = c(1 + j),  a₂ = ε₁ + jε₂ + c²,  a₁ = c(ε₁ + ε₂),  a₀ = ε₁ε₂ + μ²α.
/// ```
///
/// All coefficients are positive, so by Routh–Hurwitz the quartic is stable
/// iff `H₃ = a₃a₂a₁ − a₄a₁² − a₃²a₀ > 0`. Dividing by `c²`,
///
/// ```text
/// H₃/c² = (1+j)(ε₁+ε₂)(ε₁ + jε₂ + c²) − j(ε₁+ε₂)² − (1+j)² a₀,
/// ```
///
/// which is increasing in `c²` and vanishes at
/// `c*² = [j(ε₁+ε₂)² + (1+j)²a₀] / [(1+j)(ε₁+ε₂)] − (ε₁ + jε₂)`:
/// stable for `v < v* = μ/c*`, unstable above. On the boundary the quartic
/// has roots `±iω` with `−a₃ω³ + a₁ω = 0`, i.e. `ω² = a₁/a₃ = (ε₁+ε₂)/(1+j)`.
#[test]
fn wheelset_critical_speed_matches_routh_hurwitz() {
    use common::{ALPHA, E1, E2, J, MU};
    let a0 = E1 * E2 + MU * MU * ALPHA;
    let c_squared = (J * (E1 + E2).powi(2) + (1.0 + J).powi(2) * a0) / ((1.0 + J) * (E1 + E2)) - (E1 + J * E2);
    let v_critical = MU / c_squared.sqrt();
    let omega = ((E1 + E2) / (1.0 + J)).sqrt();

    let scan = scan_stability(common::wheelset, 0.05, 5.0, &ScanOptions::default()).unwrap();
    assert_eq!(scan.crossings.len(), 1, "{:?}", scan.crossings);
    let crossing = &scan.crossings[0];
    assert!((crossing.parameter - v_critical).abs() <= 1e-12 * v_critical, "{} vs {v_critical}", crossing.parameter);
    assert_eq!(crossing.direction, CrossingDirection::Destabilising);
    assert_abs_diff_eq!(crossing.frequency, omega, epsilon = 1e-9);
    assert!(scan.stable_at_lower() && scan.abscissa_at_upper > 0.0);
    assert_eq!(scan.critical().map(|c| c.parameter), Some(crossing.parameter));
    assert!(scan.resolution.unresolved.is_empty());
    assert!(scan.evaluations < 40, "{} evaluations", scan.evaluations);
}

/// A Gaussian bump in a real part: `σ(p) = H (exp(−((p − centre)/width)²) − ratio)`,
/// positive exactly on `|p − centre| < width √(ln(1/ratio))`.
struct Window {
    centre: f64,
    width: f64,
    ratio: f64,
}

impl Window {
    const HEIGHT: f64 = 0.01;

    fn real_part(&self, p: f64) -> f64 {
        Self::HEIGHT * ((-((p - self.centre) / self.width).powi(2)).exp() - self.ratio)
    }

    fn half_width(&self) -> f64 {
        self.width * (1.0 / self.ratio).ln().sqrt()
    }
}

/// Window 1 is centred between the default grid points 0.2 and 0.3; window
/// 2 is off-centre, 0.0005 clear of the grid point 0.6. Both are narrower
/// than the default grid spacing of 0.1.
const WINDOWS: [Window; 2] =
    [Window { centre: 0.25, width: 0.09, ratio: 0.78 }, Window { centre: 0.62, width: 0.06, ratio: 0.9 }];

/// Two complex pairs `σ_k(p) ± iω_k` (ω₁ = 1, ω₂ = 2) with the real parts of
/// [`WINDOWS`], hidden behind a fixed rotation.
fn two_windows() -> impl Fn(f64) -> numeric::Result<DMatrix<f64>> {
    let q = common::mixing_rotation();
    move |p: f64| {
        let b = common::oscillator_blocks(&[(WINDOWS[0].real_part(p), 1.0), (WINDOWS[1].real_part(p), 2.0)]);
        Ok(&q * b * q.transpose())
    }
}

#[test]
fn two_narrow_windows_are_both_found() {
    let family = two_windows();
    let options = ScanOptions::default();
    // The premise: a sign-change scan on the initial grid alone sees nothing.
    for k in 0..=options.initial_intervals {
        let p = k as f64 / options.initial_intervals as f64;
        let g = numeric::spectral_abscissa(&numeric::eigenvalues(&family(p).unwrap()).unwrap());
        assert!(g < 0.0, "grid point {p} is already unstable");
    }

    let scan = scan_stability(&family, 0.0, 1.0, &options).unwrap();
    assert_eq!(scan.crossings.len(), 4, "{:#?}", scan.crossings);
    for (k, window) in WINDOWS.iter().enumerate() {
        let (centre, half_width) = (window.centre, window.half_width());
        let (opening, closing) = (&scan.crossings[2 * k], &scan.crossings[2 * k + 1]);
        assert_abs_diff_eq!(opening.parameter, centre - half_width, epsilon = 1e-12);
        assert_abs_diff_eq!(closing.parameter, centre + half_width, epsilon = 1e-12);
        assert_eq!(opening.direction, CrossingDirection::Destabilising);
        assert_eq!(closing.direction, CrossingDirection::Stabilising);
        let omega = (k + 1) as f64;
        assert_abs_diff_eq!(opening.frequency, omega, epsilon = 1e-9);
        assert_abs_diff_eq!(closing.frequency, omega, epsilon = 1e-9);
    }
    assert!(scan.stable_at_lower());
    assert!(matches!(scan.verdict(), StabilityVerdict::LosesStabilityAt(p) if (p - 0.2).abs() < 0.01));
}

#[test]
fn windows_beyond_the_refinement_cap_are_reported_not_hidden() {
    let family = two_windows();
    let options = ScanOptions { max_refinement_depth: 0, ..ScanOptions::default() };
    let scan = scan_stability(&family, 0.0, 1.0, &options).unwrap();
    assert!(scan.crossings.is_empty());
    // Without refinement the verdict would read "stable", but the suspicious
    // intervals are listed, and each window lies inside one of them.
    for centre in WINDOWS.map(|w| w.centre) {
        assert!(
            scan.resolution.unresolved.iter().any(|&(lo, hi)| lo < centre && centre < hi),
            "window at {centre} not flagged: {:?}",
            scan.resolution.unresolved
        );
    }
}

#[test]
fn stable_on_the_whole_interval_is_a_result() {
    let scan = scan_stability(modal_two_dof(|p| 1.0 - p), 0.0, 0.9, &ScanOptions::default()).unwrap();
    assert_eq!(scan.verdict(), StabilityVerdict::StableOnInterval);
    assert!(scan.crossings.is_empty());
    assert!(scan.abscissa_samples.iter().all(|&(_, g)| g < 0.0));
    // Analytically max Re λ = −(1 − p)/2 here.
    assert_abs_diff_eq!(scan.abscissa_at_upper, -0.05, epsilon = 1e-12);
    assert!(scan.resolution.unresolved.is_empty());
}

#[test]
fn unstable_at_the_lower_end_is_a_result() {
    let scan = scan_stability(modal_two_dof(|p| 1.0 - p), 1.2, 2.5, &ScanOptions::default()).unwrap();
    assert_eq!(scan.verdict(), StabilityVerdict::UnstableAtLowerEnd);
    assert!(!scan.stable_at_lower());
    assert!(scan.crossings.is_empty());
    assert!(scan.critical().is_none());

    // c(p) = p − 2: unstable below p = 2, stable above, so one stabilising
    // crossing at p = 2 with frequency 1.
    let scan = scan_stability(modal_two_dof(|p| p - 2.0), 1.0, 3.0, &ScanOptions::default()).unwrap();
    assert_eq!(scan.verdict(), StabilityVerdict::UnstableAtLowerEnd);
    assert_eq!(scan.crossings.len(), 1);
    assert_abs_diff_eq!(scan.crossings[0].parameter, 2.0, epsilon = 1e-12);
    assert_eq!(scan.crossings[0].direction, CrossingDirection::Stabilising);
    assert_abs_diff_eq!(scan.crossings[0].frequency, 1.0, epsilon = 1e-9);
    assert!(scan.critical().is_none());
}

#[test]
fn real_root_crossing_has_zero_frequency() {
    // A(p) = diag(p − 0.3, −1) rotated: a divergence at p = 0.3.
    let q = common::givens(2, 0, 1, 0.8);
    let family =
        |p: f64| Ok(&q * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![p - 0.3, -1.0])) * q.transpose());
    let scan = scan_stability(family, -1.0, 1.0, &ScanOptions::default()).unwrap();
    assert_eq!(scan.crossings.len(), 1);
    assert_abs_diff_eq!(scan.crossings[0].parameter, 0.3, epsilon = 1e-12);
    assert_eq!(scan.crossings[0].frequency, 0.0);
    // Eigenvector of the unstable direction: q's first column, normalised.
    let v = &scan.crossings[0].eigenvector;
    assert_abs_diff_eq!(v[1].re / v[0].re, q[(1, 0)] / q[(0, 0)], epsilon = 1e-9);
}

#[test]
fn invalid_input_gives_typed_errors() {
    let options = ScanOptions::default();
    let family = modal_two_dof(|p| 1.0 - p);
    assert_eq!(
        scan_stability(&family, 1.0, 1.0, &options),
        Err(NumericError::InvalidInterval { lower: 1.0, upper: 1.0 })
    );
    assert_eq!(
        scan_stability(&family, 2.0, 1.0, &options),
        Err(NumericError::InvalidInterval { lower: 2.0, upper: 1.0 })
    );
    assert_eq!(
        scan_stability(&family, f64::NAN, 1.0, &options),
        Err(NumericError::NonFinite { what: "interval lower bound" })
    );
    assert_eq!(
        scan_stability(&family, 0.0, f64::INFINITY, &options),
        Err(NumericError::NonFinite { what: "interval upper bound" })
    );
    let bad_rtol = ScanOptions { parameter_rtol: 0.0, ..ScanOptions::default() };
    assert!(matches!(scan_stability(&family, 0.0, 1.0, &bad_rtol), Err(NumericError::InvalidArgument { .. })));

    // NaN produced by the family somewhere inside the interval.
    let nan_family = |p: f64| {
        let mut a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, -1.0, -1.0]);
        if p > 0.5 {
            a[(0, 1)] = f64::NAN;
        }
        Ok(a)
    };
    assert_eq!(
        scan_stability(nan_family, 0.0, 1.0, &options),
        Err(NumericError::NonFinite { what: "family matrix A(p)" })
    );

    // The family's own error (a mass that is singular at p = 0) propagates.
    let singular = |p: f64| {
        SecondOrderSystem {
            mass: DMatrix::identity(2, 2) * p,
            damping: DMatrix::identity(2, 2),
            stiffness: DMatrix::identity(2, 2),
        }
        .state_matrix()
    };
    assert!(matches!(scan_stability(singular, -1.0, 1.0, &options), Err(NumericError::SingularMass { .. })));

    let changing_size =
        |p: f64| Ok(if p < 0.5 { DMatrix::identity(2, 2) * -1.0 } else { DMatrix::identity(3, 3) * -1.0 });
    assert!(matches!(scan_stability(changing_size, 0.0, 1.0, &options), Err(NumericError::DimensionMismatch { .. })));
    let not_square = |_: f64| Ok(DMatrix::zeros(2, 3));
    assert!(matches!(scan_stability(not_square, 0.0, 1.0, &options), Err(NumericError::DimensionMismatch { .. })));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Two oscillators (ω = 1, 2) whose real parts are downward parabolas
    /// `σ_k(p) = κ_k (h_k² − (p − m_k)²)`, unstable exactly on
    /// `|p − m_k| < h_k`. Half-widths go down to 0.002, fifty times below the
    /// default grid spacing. The crossings are the end points of the union
    /// of the two windows, and the scan must find exactly those.
    #[test]
    fn every_window_edge_is_found(
        m1 in 0.25f64..0.75, h1 in 0.002f64..0.2, k1 in 0.5f64..5.0,
        m2 in 0.25f64..0.75, h2 in 0.002f64..0.2, k2 in 0.5f64..5.0,
    ) {
        let (lo1, hi1, lo2, hi2) = (m1 - h1, m1 + h1, m2 - h2, m2 + h2);
        // Keep clear of windows that touch (a stable gap, or an overlap,
        // thinner than the finest refinement spacing is out of scope).
        proptest::prop_assume!((lo2 - hi1).abs() > 2e-3 && (lo1 - hi2).abs() > 2e-3);
        let q = common::mixing_rotation();
        let family = |p: f64| {
            let sigma1 = k1 * (h1 * h1 - (p - m1).powi(2));
            let sigma2 = k2 * (h2 * h2 - (p - m2).powi(2));
            Ok(&q * common::oscillator_blocks(&[(sigma1, 1.0), (sigma2, 2.0)]) * q.transpose())
        };
        let mut expected = if hi1 < lo2 || hi2 < lo1 {
            vec![lo1, hi1, lo2, hi2]
        } else {
            vec![lo1.min(lo2), hi1.max(hi2)]
        };
        expected.sort_by(f64::total_cmp);
        let scan = scan_stability(family, 0.0, 1.0, &ScanOptions::default()).unwrap();
        let found: Vec<f64> = scan.crossings.iter().map(|c| c.parameter).collect();
        proptest::prop_assert_eq!(found.len(), expected.len(), "found {:?}, expected {:?}", found, expected);
        for (k, (f, e)) in found.iter().zip(&expected).enumerate() {
            proptest::prop_assert!((f - e).abs() < 1e-10, "crossing {} at {} instead of {}", k, f, e);
            let direction = if k % 2 == 0 { CrossingDirection::Destabilising } else { CrossingDirection::Stabilising };
            proptest::prop_assert_eq!(scan.crossings[k].direction, direction);
        }
        proptest::prop_assert!(scan.resolution.unresolved.is_empty());
    }
}
