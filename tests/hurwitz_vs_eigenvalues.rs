//! The exact Routh–Hurwitz test of the `algebra` crate against the floating-point
//! eigenvalues of the `numeric` crate.
//!
//! * On 10 000 seeded random real polynomials of degree 2…8 (positive leading
//!   coefficient; built from random roots, stable or with one root moved into the
//!   right half-plane, perturbed, or with random coefficients, so that about half
//!   are stable), the sign pattern of the Hurwitz determinants `Δ₁ … Δₙ`, computed
//!   exactly from the `f64` coefficients converted to rationals, says "stable"
//!   (all `Δₖ > 0`) exactly when every eigenvalue of the companion matrix has a
//!   negative real part. Cases whose spectral abscissa `α` lies within
//!   `|α| < 10⁻⁶ · (1 + max |λ|)` of zero are too close to the boundary for the
//!   floating-point side to decide; they are skipped, counted, and must stay below
//!   1 % of the cases.
//! * `numeric::eigenpairs` reconstructs `A V = V Λ` on random matrices (including
//!   sizes above 8, which take the Schur path, and badly scaled ones) within a
//!   tolerance proportional to `n ε ‖A‖₁`.

use algebra::{Hurwitz, Poly, Rational};
use approx::abs_diff_eq;
use numeric::{Complex64, DMatrix};
use std::time::{Duration, Instant};

use railstab_tests::Rng;

/// How a random polynomial was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// From roots with negative real parts.
    StableRoots,
    /// From stable roots, then every coefficient perturbed by up to ±30 %.
    PerturbedStable,
    /// From roots with negative real parts except one real root or pair.
    OneUnstable,
    /// Random positive coefficients.
    PositiveCoefficients,
    /// Random coefficients of either sign (leading one positive).
    AnySign,
    /// From stable roots except one real root or pair with `|Re| / |root|` in
    /// `[10⁻⁵, 10⁻³]`, on either side of the imaginary axis.
    NearAxis,
}

/// Which root of [`from_roots`] is moved, and where.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Moved {
    Nothing,
    IntoRightHalfPlane,
    NextToImaginaryAxis,
}

/// `[p₀, …, pₙ]` of `lead · Π (s − rᵢ)` for random roots with negative real parts,
/// one of which (a real root or a conjugate pair) may be moved.
fn from_roots(rng: &mut Rng, degree: usize, moved: Moved) -> Vec<f64> {
    // Coefficients from the lowest power.
    let mut p = vec![rng.uniform(0.2, 5.0)];
    let multiply = |p: &[f64], factor: &[f64]| {
        let mut out = vec![0.0; p.len() + factor.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in factor.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        out
    };
    let mut remaining = degree;
    let mut pending = moved;
    while remaining > 0 {
        let scale = rng.log_uniform(0.3, 3.0);
        let mut re = -rng.uniform(0.02, 1.5) * scale;
        if pending != Moved::Nothing && (remaining <= 2 || rng.below(3) == 0) {
            re = match pending {
                Moved::NextToImaginaryAxis => {
                    let sign = if rng.below(2) == 0 { -1.0 } else { 1.0 };
                    sign * rng.log_uniform(1e-5, 1e-3) * scale
                }
                _ => -re,
            };
            pending = Moved::Nothing;
        }
        if remaining >= 2 && rng.below(2) == 0 {
            let im = rng.uniform(0.05, 1.5) * scale;
            // (s − re)² + im²
            p = multiply(&p, &[re * re + im * im, -2.0 * re, 1.0]);
            remaining -= 2;
        } else {
            p = multiply(&p, &[-re, 1.0]);
            remaining -= 1;
        }
    }
    p
}

fn random_polynomial(rng: &mut Rng, degree: usize) -> (Vec<f64>, Kind) {
    let kind = match rng.below(20) {
        0..=5 => Kind::StableRoots,
        6..=9 => Kind::PerturbedStable,
        10..=13 => Kind::OneUnstable,
        14..=16 => Kind::PositiveCoefficients,
        17 => Kind::AnySign,
        _ => Kind::NearAxis,
    };
    let p = match kind {
        Kind::StableRoots => from_roots(rng, degree, Moved::Nothing),
        Kind::OneUnstable => from_roots(rng, degree, Moved::IntoRightHalfPlane),
        Kind::NearAxis => from_roots(rng, degree, Moved::NextToImaginaryAxis),
        Kind::PerturbedStable => {
            from_roots(rng, degree, Moved::Nothing).into_iter().map(|c| c * (1.0 + rng.uniform(-0.3, 0.3))).collect()
        }
        Kind::PositiveCoefficients => (0..=degree).map(|_| rng.log_uniform(0.1, 10.0)).collect(),
        Kind::AnySign => (0..=degree)
            .map(|k| {
                let magnitude = rng.log_uniform(0.1, 10.0);
                if k < degree && rng.below(4) == 0 { -magnitude } else { magnitude }
            })
            .collect(),
    };
    (p, kind)
}

/// All Hurwitz determinants positive, decided exactly on the rationals equal to the `f64`s.
fn hurwitz_stable(p: &[f64]) -> bool {
    let coefficients: Vec<Poly> =
        p.iter().map(|&c| Poly::constant(Rational::from_f64(c).expect("finite coefficient"))).collect();
    let h = Hurwitz::from_coefficients(coefficients).expect("a polynomial of degree ≥ 2");
    assert!(!h.negated, "the leading coefficient is positive by construction");
    assert_eq!(h.degree(), p.len() - 1);
    let determinants = h.determinants().expect("determinants of a constant matrix");
    assert_eq!(determinants.len(), p.len() - 1);
    determinants.iter().all(|d| d.as_constant().expect("constant minor").signum() > 0)
}

/// Eigenvalues of the companion matrix of `p` (1 × 1 coefficient "matrices").
fn companion_eigenvalues(p: &[f64]) -> Vec<Complex64> {
    let blocks: Vec<DMatrix<f64>> = p.iter().map(|&c| DMatrix::from_element(1, 1, c)).collect();
    let a = numeric::companion_matrix(&blocks).expect("companion matrix");
    numeric::eigenvalues(&a).expect("eigenvalues converge")
}

/// Relative distance from the stability boundary below which a case is skipped.
const BOUNDARY_TOLERANCE: f64 = 1e-6;
const CASES: usize = 10_000;
/// Cases per degree. The exact minors are computed by expansion with memoised minors
/// (`Matrix::det`), separately for each leading block, on rationals with 53-bit
/// mantissas and binary exponents: measured per polynomial in the test profile, about
/// 0.01 ms at degree 2, 0.5 ms at 5, 2 ms at 6, 6 ms at 7 and 13 ms at 8. The high
/// degrees therefore get fewer cases, to keep the test near 10 s.
const SCHEDULE: [(usize, usize); 7] = [(2, 2600), (3, 2300), (4, 1900), (5, 1500), (6, 900), (7, 500), (8, 300)];

#[test]
fn hurwitz_sign_pattern_matches_companion_eigenvalues() {
    assert_eq!(SCHEDULE.iter().map(|(_, count)| count).sum::<usize>(), CASES);
    let started = Instant::now();
    let mut rng = Rng(0x5EED_2026_0001);
    // Per degree: [stable, unstable, skipped].
    let mut tally = [[0usize; 3]; SCHEDULE.len()];
    let mut hurwitz_time = [Duration::ZERO; SCHEDULE.len()];
    let mut disagreements = Vec::new();
    let mut case = 0;
    for (slot, &(degree, count)) in SCHEDULE.iter().enumerate() {
        for _ in 0..count {
            case += 1;
            let (p, kind) = random_polynomial(&mut rng, degree);
            let values = companion_eigenvalues(&p);
            assert_eq!(values.len(), degree, "case {case}: companion matrix of {p:?}");
            let abscissa = numeric::spectral_abscissa(&values);
            let radius = values.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let t = Instant::now();
            let exact = hurwitz_stable(&p);
            hurwitz_time[slot] += t.elapsed();
            if abscissa.abs() < BOUNDARY_TOLERANCE * (1.0 + radius) {
                tally[slot][2] += 1;
                continue;
            }
            let numeric_stable = abscissa < 0.0;
            tally[slot][if numeric_stable { 0 } else { 1 }] += 1;
            if exact != numeric_stable {
                disagreements.push(format!(
                    "case {case} ({kind:?}, degree {degree}): Hurwitz says {}, max Re λ = {abscissa:e}; p = {p:?}; \
                     λ = {values:?}",
                    if exact { "stable" } else { "unstable" }
                ));
            }
        }
    }
    let elapsed = started.elapsed();
    let skipped: usize = tally.iter().map(|t| t[2]).sum();
    let stable: usize = tally.iter().map(|t| t[0]).sum();
    let skipped_fraction = skipped as f64 / CASES as f64;
    println!(
        "{CASES} polynomials: {stable} stable, {} unstable, {skipped} skipped as within \
         {BOUNDARY_TOLERANCE:e}·(1 + max|λ|) of the boundary (fraction {skipped_fraction:.4}); {} disagreements; \
         {:.2} s ({:.2} s in exact Hurwitz determinants)",
        CASES - stable - skipped,
        disagreements.len(),
        elapsed.as_secs_f64(),
        hurwitz_time.iter().sum::<Duration>().as_secs_f64()
    );
    for ((&(degree, count), t), time) in SCHEDULE.iter().zip(&tally).zip(&hurwitz_time) {
        println!(
            "  degree {degree}: {count} cases, {} stable, {} unstable, {} skipped; Hurwitz {:.3} ms per polynomial",
            t[0],
            t[1],
            t[2],
            1e3 * time.as_secs_f64() / count as f64
        );
    }
    assert!(disagreements.is_empty(), "{} disagreements:\n{}", disagreements.len(), disagreements.join("\n"));
    assert!(skipped_fraction < 0.01, "too many near-boundary cases skipped: {skipped} of {CASES}");
    // Both answers must be well represented, at every degree, or the comparison proves little.
    let stable_fraction = stable as f64 / (CASES - skipped) as f64;
    assert!((0.3..=0.7).contains(&stable_fraction), "stable fraction {stable_fraction}");
    for (&(degree, count), t) in SCHEDULE.iter().zip(&tally) {
        assert!(
            t[0] * 100 >= 15 * count && t[1] * 100 >= 15 * count,
            "degree {degree}: only {} stable and {} unstable of {count}",
            t[0],
            t[1]
        );
    }
}

/// The Hurwitz side on a few polynomials with known answers, including ones on
/// or next to the boundary (which the random test skips).
#[test]
fn hurwitz_on_known_polynomials() {
    // (s + 1)(s + 2)(s + 3)
    assert!(hurwitz_stable(&[6.0, 11.0, 6.0, 1.0]));
    // (s + 1)(s² + 1): roots on the imaginary axis are not stable; Δ₂ = 0.
    assert!(!hurwitz_stable(&[1.0, 1.0, 1.0, 1.0]));
    // s³ + s² + s + (1 − 2⁻⁵⁰): just stable; s³ + s² + s + (1 + 2⁻⁵²): just unstable.
    assert!(hurwitz_stable(&[1.0 - 2f64.powi(-50), 1.0, 1.0, 1.0]));
    assert!(!hurwitz_stable(&[1.0 + 2f64.powi(-52), 1.0, 1.0, 1.0]));
    // All coefficients positive, yet unstable: s⁴ + s³ + s² + s + 1 has roots on Re > 0.
    assert!(!hurwitz_stable(&[1.0, 1.0, 1.0, 1.0, 1.0]));
    assert!(numeric::spectral_abscissa(&companion_eigenvalues(&[1.0, 1.0, 1.0, 1.0, 1.0])) > 0.0);
}

/// A random `n × n` matrix: entries uniform in [−1, 1], rows and columns scaled by
/// `D A D⁻¹` with `D` spanning `grading` decades (a similarity, so the eigenvalues
/// keep their size while the entries do not).
fn random_matrix(rng: &mut Rng, n: usize, grading: f64) -> DMatrix<f64> {
    let d: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.uniform(0.0, grading))).collect();
    let scale = rng.log_uniform(0.01, 100.0);
    DMatrix::from_fn(n, n, |i, j| scale * rng.uniform(-1.0, 1.0) * d[i] / d[j])
}

#[test]
fn eigenpairs_reconstruct_the_matrix() {
    let mut rng = Rng(0x5EED_2026_0002);
    let mut checked = 0;
    for (n, grading) in
        [(1, 0.0), (2, 0.0), (3, 0.0), (4, 2.0), (5, 0.0), (6, 3.0), (8, 0.0), (8, 2.0), (12, 0.0), (20, 1.0)]
    {
        for _ in 0..3 {
            let a = random_matrix(&mut rng, n, grading);
            let pairs = numeric::eigenpairs(&a).expect("eigenpairs");
            assert_eq!(pairs.len(), n);
            let norm_1 = a.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
            let a_complex = a.map(|x| Complex64::new(x, 0.0));
            let v = DMatrix::from_fn(n, n, |i, k| pairs[k].vector[i]);
            let lambda = DMatrix::from_diagonal(&numeric::DVector::from_iterator(n, pairs.iter().map(|p| p.value)));
            let residual = &a_complex * &v - &v * &lambda;
            for (k, pair) in pairs.iter().enumerate() {
                let largest = pair.vector.iter().map(|z| z.norm()).fold(0.0, f64::max);
                assert_eq!(largest, 1.0, "n = {n}: eigenvector {k} is not scaled to a largest component of 1");
                let tolerance = 64.0 * n as f64 * f64::EPSILON * norm_1.max(pair.value.norm());
                for i in 0..n {
                    let r = residual[(i, k)].norm();
                    assert!(
                        abs_diff_eq!(r, 0.0, epsilon = tolerance),
                        "n = {n}, grading {grading}: |(AV − VΛ)[{i},{k}]| = {r:e} > {tolerance:e}, λ = {}",
                        pair.value
                    );
                }
            }
            // The eigenvalues are those of `numeric::eigenvalues`, and their sum is the trace.
            let values = numeric::eigenvalues(&a).expect("eigenvalues");
            assert_eq!(values, pairs.iter().map(|p| p.value).collect::<Vec<_>>());
            let trace: Complex64 = values.iter().sum();
            assert!(
                abs_diff_eq!(trace.re, a.trace(), epsilon = 64.0 * n as f64 * f64::EPSILON * norm_1),
                "n = {n}: Σλ = {trace}, trace = {}",
                a.trace()
            );
            checked += 1;
        }
    }
    println!("A V = V Λ checked on {checked} random matrices");
}
