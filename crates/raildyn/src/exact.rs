//! Critical speeds exact in speed, for every model kind.
//!
//! Every parameter is an exact rational (the decimal written in the file) and
//! `w = 1/v = V₀/V` is the only symbol. The characteristic polynomial
//! `det P(p) = Σ a_k(w) p^k` is computed exactly (rows scaled to integers; modular evaluation
//! and interpolation in `p` and `w`, [`algebra::determinant_in_two_variables`]), its last
//! Hurwitz minor `Δ_{n−1}(w) ∈ ℤ[w]` by [`algebra::last_hurwitz_minor`] (modular,
//! exact), and the positive roots of `Δ_{n−1}` are isolated by Descartes' rule
//! ([`algebra::IntPoly::positive_roots`]). Since `a_n = det M` and `a_0 = det K`
//! do not depend on the speed, eigenvalues can cross the imaginary axis only
//! where `Δ_{n−1} = 0`; between consecutive roots stability is decided by Hurwitz's
//! criterion in exact integers at a rational point (every leading minor positive). A boundary where the
//! vehicle goes from stable to unstable as the speed rises is bracketed in exact
//! arithmetic, then stated to `1e-12` relative.

use crate::derivation::ModelError;
use crate::nested::Vehicle;
use crate::system::{ExactMatrices, SymbolicSystem};
use algebra::{BivariateTerm, IntPoly, Rational, RootInterval};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

/// One speed at which stability changes.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityBoundary {
    /// Exact bracket `[V_lo, V_hi]` of the speed (file units), at most `1e-12` relative wide.
    pub bracket: (Rational, Rational),
    /// Its midpoint.
    pub speed: f64,
    /// True when the vehicle is stable just below this speed and unstable just above.
    pub destabilising: bool,
}

/// The exact stability picture over all speeds `V > 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactStability {
    /// `Δ_{n−1}(w)` with integer coefficients, divided by its content and by the largest power of
    /// `w` dividing it (a factor positive for every speed).
    pub hurwitz_minor: IntPoly,
    /// Whether the vehicle is stable at the lowest speeds (above the largest root in `w`).
    pub stable_at_low_speed: bool,
    /// The speeds where stability changes, increasing, up to and including the first
    /// loss of stability (the search stops there).
    pub boundaries: Vec<StabilityBoundary>,
}

impl ExactStability {
    /// The first loss of stability above `lower` (file units), if the vehicle is stable at `lower`.
    /// `None` too when `lower` lies above the first loss of stability: the picture ends there (the search
    /// stops at it), so whether the vehicle regains stability higher up is not known here.
    pub fn critical_above(&self, lower: f64) -> Option<&StabilityBoundary> {
        let mut stable = self.stable_at_low_speed;
        for b in self.boundaries.iter().take_while(|b| b.speed <= lower) {
            stable = !b.destabilising;
        }
        if !stable {
            return None;
        }
        self.boundaries.iter().find(|b| b.speed > lower && b.destabilising)
    }

    /// The classical critical speed: the first loss of stability, if stable at low speed.
    pub fn critical(&self) -> Option<&StabilityBoundary> {
        if !self.stable_at_low_speed {
            return None;
        }
        self.boundaries.iter().find(|b| b.destabilising)
    }
}

/// The exact stability of `vehicle` (deriving its model).
pub fn exact_stability(vehicle: &Vehicle) -> Result<ExactStability, ModelError> {
    exact_stability_with(&SymbolicSystem::derive(vehicle.kind())?, vehicle)
}

/// The exact critical speed of `vehicle`: `None` when it is stable at every speed or
/// unstable already at the lowest speeds.
pub fn exact_critical_speed(vehicle: &Vehicle) -> Result<Option<StabilityBoundary>, ModelError> {
    Ok(exact_stability(vehicle)?.critical().cloned())
}

/// As [`exact_stability`], with the kind's model derived once by the caller.
pub fn exact_stability_with(system: &SymbolicSystem, vehicle: &Vehicle) -> Result<ExactStability, ModelError> {
    let exact = system.exact(vehicle)?;
    let coefficients = characteristic_coefficients(&exact)?;
    // A factor w^k is positive for every speed: dropping it keeps the signs for w > 0 and
    // keeps w = 0 (infinite speed) out of the brackets.
    let (minor, _) = primitive(&algebra::last_hurwitz_minor(&coefficients)).without_zero_roots();
    if minor.is_zero() {
        return Err(ModelError::Form("the last Hurwitz minor vanishes at every speed".into()));
    }
    let v0 = exact.reference_speed.clone();
    // Roots in w come largest first, i.e. in increasing speed; stability is decided
    // just below each root in w (just above it in speed) until the first loss of stability.
    let mut roots: Vec<RootInterval> = Vec::new();
    let mut stable_at_low_speed = None;
    let mut stable_above = true;
    let mut boundaries = Vec::new();
    let mut failure = None;
    let isolation = minor.positive_roots_while(
        |root| {
            let i = roots.len();
            roots.push(root.clone());
            if stable_at_low_speed.is_none() {
                let above = match root {
                    RootInterval::Open(_, b) => b.clone(),
                    RootInterval::Exact(r) => r + &Rational::one(),
                };
                stable_above = stable_at(&coefficients, &above);
                stable_at_low_speed = Some(stable_above);
            }
            let below = match root {
                RootInterval::Open(a, _) => a.clone(),
                // An exact dyadic root (not met with decimal data): the next root is not known
                // yet, so the point 1e-12 relative below is taken as root-free without proof.
                RootInterval::Exact(r) => r * &Rational::new(999_999_999_999, 1_000_000_000_000).expect("non-zero"),
            };
            let stable_below = stable_at(&coefficients, &below);
            if stable_below != stable_above {
                match boundary(&minor, &roots[i], &v0, stable_above) {
                    Ok(b) => boundaries.push(b),
                    Err(e) => failure = Some(e),
                }
            }
            let lost = stable_above && !stable_below;
            let keep_going = !lost && failure.is_none();
            stable_above = stable_below;
            keep_going
        },
        &mut Vec::new(),
    );
    isolation.map_err(|e| ModelError::Form(format!("Hurwitz minor in speed: {e}")))?;
    if let Some(e) = failure {
        return Err(e);
    }
    let stable_at_low_speed = match stable_at_low_speed {
        Some(s) => s,
        None => stable_at(&coefficients, &Rational::one()),
    };
    Ok(ExactStability { hurwitz_minor: minor, stable_at_low_speed, boundaries })
}

/// The boundary at `root` (in w), bracketed to 1e-13 relative in exact arithmetic.
fn boundary(
    minor: &IntPoly,
    root: &RootInterval,
    v0: &Rational,
    destabilising: bool,
) -> Result<StabilityBoundary, ModelError> {
    let (lo, _) = root.bounds();
    let tenth_of_picometre = Rational::new(1, 10_000_000_000_000).expect("non-zero");
    let width = if lo.is_zero() { tenth_of_picometre } else { &lo * &tenth_of_picometre };
    let (w_lo, w_hi) = minor.refine(root, &width).bounds();
    let speed_lo = v0.checked_div(&w_hi).ok_or_else(|| ModelError::Form("zero bracket".into()))?;
    let speed_hi = v0.checked_div(&w_lo).ok_or_else(|| ModelError::Form("zero bracket".into()))?;
    let speed = (&(&speed_lo + &speed_hi) * &Rational::HALF).to_f64();
    Ok(StabilityBoundary { bracket: (speed_lo, speed_hi), speed, destabilising })
}

/// `p` divided by the gcd of its coefficients (a positive factor: same roots and signs).
fn primitive(p: &IntPoly) -> IntPoly {
    let g = p.coefficients().iter().fold(BigInt::zero(), |g, c| g.gcd(c));
    if g.is_zero() || g.is_one() {
        return p.clone();
    }
    IntPoly::new(p.coefficients().iter().map(|c| c / &g).collect())
}

/// `det(M p² + C(w) p + K(w))` with `1/V = w/V₀`, as integer polynomials in `w` per power of `p`,
/// up to one positive factor: every row scaled to integers by the lcm of its denominators, the
/// determinant computed by [`algebra::determinant_in_two_variables`] (modular, exact).
fn characteristic_coefficients(exact: &ExactMatrices) -> Result<Vec<IntPoly>, ModelError> {
    let n = exact.mass.rows();
    let inverse_v0 = exact.reference_speed.recip().ok_or_else(|| ModelError::Form("V0 = 0".into()))?;
    let mut entries: Vec<Vec<Vec<BivariateTerm>>> = Vec::with_capacity(n);
    for i in 0..n {
        // (power of p, power of w, coefficient) of every entry of the row.
        let mut row: Vec<Vec<(u32, u32, Rational)>> = Vec::new();
        for k in 0..n {
            let mut entry = vec![(2, 0, exact.mass.get(i, k).clone())];
            let mut factor = Rational::one();
            for (j, (c, s)) in exact.damping.iter().zip(&exact.stiffness).enumerate() {
                entry.push((1, j as u32, c.get(i, k) * &factor));
                entry.push((0, j as u32, s.get(i, k) * &factor));
                factor = &factor * &inverse_v0;
            }
            row.push(entry);
        }
        // Scaling the row by the lcm of its denominators (a positive factor of det) keeps the
        // arithmetic in integers.
        let lcm = row.iter().flatten().fold(BigInt::one(), |l, (_, _, c)| l.lcm(&c.denom()));
        let scale = Rational::from_big(num_rational::BigRational::from_integer(lcm));
        entries.push(
            row.into_iter()
                .map(|entry| {
                    entry
                        .into_iter()
                        .filter(|(_, _, c)| !c.is_zero())
                        .map(|(power_p, power_w, c)| (power_p, power_w, (&c * &scale).numer()))
                        .collect()
                })
                .collect(),
        );
    }
    let mut by_p = algebra::determinant_in_two_variables(&entries);
    if by_p.is_empty() {
        return Ok(vec![IntPoly::new(Vec::new())]);
    }
    // The leading coefficient is det M times the row scales, positive for a valid vehicle; the
    // sign is normalised all the same so that `a_n > 0` whatever the input.
    if by_p.last().and_then(|c| c.coefficients().last()).is_some_and(|c| c.is_negative()) {
        by_p = by_p.iter().map(|c| IntPoly::new(c.coefficients().iter().map(|x| -x).collect())).collect();
    }
    Ok(by_p)
}

/// Whether every root of `Σ a_k(w) p^k` has a negative real part, by Hurwitz's criterion in exact
/// integers: at `w = u/d` the values `d^D a_k(u/d)` (`D` the largest degree in `w`) are integers, a
/// common positive factor that multiplies the Hurwitz minor `Δ_k` by `d^{Dk}` and keeps its sign;
/// the leading principal minors `Δ_1 … Δ_n` are the pivots of fraction-free (Bareiss) elimination
/// of the Hurwitz matrix, and the roots are all in the open left half-plane exactly when `a_n > 0`
/// and every pivot is positive (elimination stops at the first that is not).
fn stable_at(coefficients: &[IntPoly], w: &Rational) -> bool {
    let (u, d) = (w.numer(), w.denom());
    let top = coefficients.iter().map(|c| c.coefficients().len()).max().unwrap_or(0);
    // d^D · a(u/d) = Σ c_j u^j d^{D−j}.
    let mut d_powers = vec![BigInt::one(); top.max(1)];
    for j in 1..d_powers.len() {
        d_powers[j] = &d_powers[j - 1] * &d;
    }
    let value = |c: &IntPoly| -> BigInt {
        let mut sum = BigInt::zero();
        let mut u_power = BigInt::one();
        for (j, x) in c.coefficients().iter().enumerate() {
            if !x.is_zero() {
                sum += x * &u_power * &d_powers[top - 1 - j];
            }
            u_power *= &u;
        }
        sum
    };
    let a: Vec<BigInt> = coefficients.iter().map(value).collect();
    let n = a.len() - 1;
    if !a[n].is_positive() {
        return false;
    }
    // H[i][j] = a_{n − (2j − i + 1)} in this numbering (a[k] multiplies p^k).
    let mut h: Vec<Vec<BigInt>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let k = 2 * j as i64 - i as i64 + 1;
                    if (0..=n as i64).contains(&k) { a[n - k as usize].clone() } else { BigInt::zero() }
                })
                .collect()
        })
        .collect();
    let mut previous = BigInt::one();
    for k in 0..n {
        // h[k][k] is now Δ_{k+1}.
        if !h[k][k].is_positive() {
            return false;
        }
        let pivot = h[k][k].clone();
        for i in k + 1..n {
            for j in k + 1..n {
                let t = &pivot * &h[i][j] - &h[i][k] * &h[k][j];
                h[i][j] = t / &previous;
            }
        }
        previous = pivot;
    }
    true
}

/// Checks written for mutants that survived `cargo mutants` (see docs/mutation-testing.md).
#[cfg(test)]
mod mutation_kills {
    use super::*;

    fn poly(coefficients: &[i64]) -> IntPoly {
        IntPoly::new(coefficients.iter().map(|&c| BigInt::from(c)).collect())
    }

    fn at(w: (i64, i64)) -> Rational {
        Rational::new(w.0, w.1).expect("non-zero denominator")
    }

    #[test]
    fn exact_hurwitz_test_against_roots_known_by_hand() {
        // p² + p − 1 has the root (√5 − 1)/2 > 0; p² + p + 1 has roots (−1 ± i√3)/2; p³ + p² + p + 1 =
        // (p + 1)(p² + 1) has ±i on the axis; (p + 1)(p + 2)(p + 3) = p³ + 6p² + 11p + 6; p³ + p² + 2p + 8 =
        // (p + 2)(p² − p + 4) has roots (1 ± i√15)/2. Coefficients constant in w, lowest power first.
        let constant = |c: &[i64]| c.iter().map(|&x| poly(&[x])).collect::<Vec<_>>();
        let w = at((1, 3));
        assert!(!stable_at(&constant(&[-1, 1, 1]), &w), "p² + p − 1: a root at +0.618");
        assert!(stable_at(&constant(&[1, 1, 1]), &w), "p² + p + 1");
        assert!(!stable_at(&constant(&[1, 1, 1, 1]), &w), "(p + 1)(p² + 1): roots on the axis");
        assert!(stable_at(&constant(&[6, 11, 6, 1]), &w), "(p + 1)(p + 2)(p + 3)");
        assert!(!stable_at(&constant(&[8, 2, 1, 1]), &w), "(p + 2)(p² − p + 4)");
        assert!(!stable_at(&constant(&[-6, 11, 6, 1]), &w), "p³ + 6p² + 11p − 6: a constant term below 0");
        // The damping p-coefficient 1 − 2w changes sign at w = ½: p² + (1 − 2w)p + 1 is stable for w < ½.
        let damped = [poly(&[1]), poly(&[1, -2]), poly(&[1])];
        assert!(stable_at(&damped, &at((1, 3))));
        assert!(stable_at(&damped, &at((49, 100))));
        assert!(!stable_at(&damped, &at((1, 2))), "on the axis at w = ½");
        assert!(!stable_at(&damped, &at((51, 100))));
    }
}
