//! Pseudo-arclength continuation of periodic orbits against the Hopf normal forms' closed forms.

mod fields;

use std::f64::consts::PI;

use fields::{SUBCRITICAL, SUPERCRITICAL};
use numeric::{
    Amplitude, BranchStart, Complex64, ContinuationOptions, ContinuationScales, DVector, NumericError, StopReason,
    continue_periodic_orbits,
};

/// The normal forms' Hopf point: at p = 0, A = [[0, −1], [1, 0]], A v = i v with v = (1, −i).
fn hopf() -> BranchStart {
    BranchStart::Hopf {
        equilibrium: DVector::zeros(2),
        parameter: 0.0,
        frequency: 1.0,
        eigenvector: DVector::from_vec(vec![Complex64::new(1.0, 0.0), Complex64::new(0.0, -1.0)]),
    }
}

#[test]
fn supercritical_branch_from_the_hopf_point_follows_root_p() {
    let options =
        ContinuationOptions { parameter_range: (-1.0, 1.0), max_step: 0.05, ..ContinuationOptions::default() };
    let branch = continue_periodic_orbits(&SUPERCRITICAL, &hopf(), &options).unwrap();
    assert_eq!(branch.stop, StopReason::ParameterRange);
    assert!(branch.folds.is_empty());
    assert!(branch.points.len() >= 20, "{} points", branch.points.len());
    assert!(branch.points.last().unwrap().parameter > 0.9);
    for point in &branch.points {
        let p = point.parameter;
        // The circle's max-norm amplitude is its radius √p (stated tolerance 1e-8, the
        // continuous extension's accuracy at rtol 1e-10).
        assert!((point.amplitude - p.sqrt()).abs() < 1e-8, "p = {p}: amplitude {} vs √p", point.amplitude);
        assert!((point.period - 2.0 * PI).abs() < 1e-8, "p = {p}: period {}", point.period);
        let expected = (-4.0 * PI * p).exp();
        assert!((point.multipliers.nontrivial[0].re - expected).abs() < 1e-7, "p = {p}");
        assert!(point.stable && point.parameter_slope > 0.0);
        assert!(point.periodicity_residual < 1e-9 && point.multipliers.trivial_defect() < 1e-7);
    }
}

/// Checks a point of the subcritical branch against `r² = (1 ± √(1 + 4p))/2` and its stability.
fn check_subcritical_point(p: f64, amplitude: f64, stable: bool) {
    let r2 = amplitude * amplitude;
    let root = (1.0 + 4.0 * p).max(0.0).sqrt();
    let on_branch = if r2 > 0.5 { (1.0 + root) / 2.0 } else { (1.0 - root) / 2.0 };
    // Near the fold r² depends on p like a square root, so compare p(r²) = r⁴ − r² instead.
    assert!((p - (r2 * r2 - r2)).abs() < 1e-8, "p = {p}: r² = {r2}, branch value {on_branch}");
    if (r2 - 0.5).abs() > 1e-3 {
        // The outer branch is stable, the inner one unstable.
        assert_eq!(stable, r2 > 0.5, "p = {p}, r² = {r2}");
    }
}

#[test]
fn subcritical_branch_passes_through_the_fold_and_locates_it() {
    let options =
        ContinuationOptions { parameter_range: (-1.0, 0.5), max_step: 0.05, ..ContinuationOptions::default() };
    let branch = continue_periodic_orbits(&SUBCRITICAL, &hopf(), &options).unwrap();
    assert_eq!(branch.stop, StopReason::ParameterRange, "{:?}", branch.stop);
    for point in &branch.points {
        check_subcritical_point(point.parameter, point.amplitude, point.stable);
    }
    // Both branches were visited: the unstable one first (p decreasing), then the stable one.
    assert!(branch.points.iter().any(|q| !q.stable && q.amplitude < 0.6));
    assert!(branch.points.iter().any(|q| q.stable && q.amplitude > 1.1));
    assert!(branch.folds.iter().all(|f| f.refined));
    assert_eq!(branch.folds.len(), 1, "{:?}", branch.folds.iter().map(|f| f.point.parameter).collect::<Vec<_>>());
    let fold = &branch.folds[0].point;
    // The fold of cycles: p = −1/4, r² = 1/2, to 1e-9 (it comes out to ~1e-11); its
    // nontrivial multiplier is 1 there.
    assert!((fold.parameter + 0.25).abs() < 1e-9, "fold at p = {}", fold.parameter);
    assert!((fold.amplitude * fold.amplitude - 0.5).abs() < 1e-9, "fold at r² = {}", fold.amplitude.powi(2));
    assert!(fold.parameter_slope.abs() < 1e-8);
    assert!((fold.multipliers.nontrivial[0].re - 1.0).abs() < 1e-8, "{:?}", fold.multipliers.nontrivial);
    // Points on either side of the fold have opposite slopes dp/ds.
    let after = branch.folds[0].after;
    assert!(branch.points[after].parameter_slope * branch.points[after + 1].parameter_slope < 0.0);
}

#[test]
fn a_branch_started_from_a_large_cycle_finds_the_same_fold_under_other_weights() {
    let start = BranchStart::Cycle {
        state: DVector::from_vec(vec![1.1, 0.1]),
        period: 6.0,
        parameter: 0.2,
        increasing_parameter: false,
    };
    let options = ContinuationOptions {
        parameter_range: (-1.0, 0.5),
        amplitude_range: (0.05, 10.0),
        scales: ContinuationScales { state: 0.5, period: 10.0, parameter: 0.2 },
        amplitude: Amplitude::ComponentMax(0),
        ..ContinuationOptions::default()
    };
    let branch = continue_periodic_orbits(&SUBCRITICAL, &start, &options).unwrap();
    // It goes down the stable branch, round the fold and back up the unstable one towards the
    // Hopf point, until the amplitude falls below 0.05.
    assert_eq!(branch.stop, StopReason::AmplitudeRange, "{:?}", branch.stop);
    let first = &branch.points[0];
    assert!(first.stable && (first.parameter - 0.2).abs() < 1e-12);
    for point in &branch.points {
        check_subcritical_point(point.parameter, point.amplitude, point.stable);
    }
    assert_eq!(branch.folds.len(), 1);
    let fold = &branch.folds[0].point;
    assert!((fold.parameter + 0.25).abs() < 1e-9 && (fold.amplitude.powi(2) - 0.5).abs() < 1e-9);
}

#[test]
fn bad_continuation_requests_are_typed_errors() {
    let bad_steps = ContinuationOptions { initial_step: 1.0, max_step: 0.1, ..ContinuationOptions::default() };
    assert!(matches!(
        continue_periodic_orbits(&SUPERCRITICAL, &hopf(), &bad_steps),
        Err(NumericError::InvalidArgument { .. })
    ));
    let bad_component = ContinuationOptions { amplitude: Amplitude::ComponentMax(2), ..ContinuationOptions::default() };
    assert!(matches!(
        continue_periodic_orbits(&SUPERCRITICAL, &hopf(), &bad_component),
        Err(NumericError::InvalidArgument { .. })
    ));
    let no_frequency = BranchStart::Hopf {
        equilibrium: DVector::zeros(2),
        parameter: 0.0,
        frequency: 0.0,
        eigenvector: DVector::from_vec(vec![Complex64::new(1.0, 0.0), Complex64::new(0.0, -1.0)]),
    };
    assert!(matches!(
        continue_periodic_orbits(&SUPERCRITICAL, &no_frequency, &ContinuationOptions::default()),
        Err(NumericError::InvalidArgument { .. })
    ));
}

/// The supercritical normal form with a switching surface `x₁ = c` across which nothing changes:
/// its cycles, circles of radius √p, touch the surface at `p = c²`.
struct Marked {
    clearance: f64,
}

impl numeric::VectorField for Marked {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], p: f64, out: &mut [f64]) {
        SUPERCRITICAL.evaluate(x, p, out);
    }
    fn jacobian(&self, x: &[f64], p: f64, out: &mut numeric::DMatrix<f64>) {
        SUPERCRITICAL.jacobian(x, p, out);
    }
    fn parameter_derivative(&self, x: &[f64], p: f64, out: &mut [f64]) {
        SUPERCRITICAL.parameter_derivative(x, p, out);
    }
    fn switching_count(&self) -> usize {
        1
    }
    fn switching(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[0] - self.clearance;
    }
}

#[test]
fn a_grazing_is_located_at_the_closed_form_and_the_branch_steps_over_it() {
    let c = 0.5;
    let options =
        ContinuationOptions { parameter_range: (-1.0, 1.0), max_step: 0.05, ..ContinuationOptions::default() };
    let branch = continue_periodic_orbits(&Marked { clearance: c }, &hopf(), &options).unwrap();
    assert_eq!(branch.stop, StopReason::ParameterRange);
    assert_eq!(branch.grazings.len(), 1, "{:?}", branch.grazings);
    let g = &branch.grazings[0];
    assert!(g.refined && g.maximum && g.surface == 0);
    // The circle of radius c: p = c² (stated tolerance 1e-8, as the amplitudes above).
    assert!((g.point.parameter - c * c).abs() < 1e-8, "grazing at p = {}", g.point.parameter);
    assert!(g.point.switching_range.max[0].abs() < 1e-9);
    assert!((g.point.amplitude - c).abs() < 1e-8);
    let (before, after) = (&branch.points[g.after], &branch.points[g.after + 1]);
    assert!(before.parameter < c * c && c * c < after.parameter);
    // Every point's largest σ has the sign of √p − c, and is √p − c near the grazing (where the
    // flow locates interior extrema; further off, the step ends bound it).
    for point in &branch.points {
        let (expected, max) = (point.parameter.sqrt() - c, point.switching_range.max[0]);
        assert!(max * expected > 0.0, "p = {}", point.parameter);
        if expected.abs() < 0.05 {
            assert!((max - expected).abs() < 1e-8, "p = {}: {max} vs {expected}", point.parameter);
        }
    }
    assert!(branch.points.last().unwrap().parameter > 0.9);
}
