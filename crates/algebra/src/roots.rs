//! Exact real-root isolation for univariate polynomials with integer coefficients.
//!
//! [`IntPoly`] is `c₀ + c₁x + … + c_d x^d` with `cᵢ ∈ ℤ`. [`IntPoly::positive_roots`]
//! isolates its positive real roots by the Vincent–Collins–Akritas method: all
//! positive roots lie below a power of two `2^e` (Fujiwara's bound); the
//! polynomial is mapped to `(0, 1)` and intervals `(c/2^k, (c+1)/2^k)` are halved
//! until Descartes' rule of signs, applied to the image of the interval under
//! `x ↦ 1/(x+1)`, counts 0 or 1 sign variations (0: no root; 1: exactly one,
//! simple, root). Only integer additions and shifts are used (Taylor shifts by 1
//! and scalings by 2), so every interval is exact.
//!
//! Descartes' count stalls at a multiple root, so the roots isolated are those of the
//! square-free part `p / gcd(p, p′)` ([`IntPoly::square_free_part`]): the same roots, each
//! simple. Most polynomials met are square-free already; that is proved cheaply first
//! (`gcd(p mod q, p′ mod q) = 1` for a prime `q ∤ lc(p)` implies `gcd(p, p′) = 1` over ℤ),
//! and only otherwise is the gcd computed exactly (primitive pseudo-remainder sequence).
//! A depth limit still stops roots closer than `2^-4096` instead of looping.
//!
//! Intervals are [`Rational`] endpoints; [`IntPoly::refine`] bisects an isolating
//! interval exactly until it is narrower than a requested width.

use crate::modular::{inv_mod, mul_mod, primes, residue};
use crate::rational::Rational;
use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

/// A univariate polynomial with integer coefficients, `coefficients[i]` multiplying `xⁱ`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IntPoly {
    coefficients: Vec<BigInt>,
}

/// An open interval `(lower, upper)` holding exactly one simple root, or a root itself.
#[derive(Clone, Debug, PartialEq)]
pub enum RootInterval {
    /// The root is exactly this rational.
    Exact(Rational),
    /// Exactly one root, simple, lies strictly between the endpoints.
    Open(Rational, Rational),
}

impl RootInterval {
    /// Lower and upper end (equal for an exact root).
    pub fn bounds(&self) -> (Rational, Rational) {
        match self {
            RootInterval::Exact(r) => (r.clone(), r.clone()),
            RootInterval::Open(a, b) => (a.clone(), b.clone()),
        }
    }
}

/// Isolation failed: the depth limit was reached (a multiple root, or roots closer than `2^-limit`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IsolationError {
    /// The bisection depth reached.
    pub depth: u32,
}

impl std::fmt::Display for IsolationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "root isolation did not separate the roots after {} bisections (multiple root?)", self.depth)
    }
}

impl std::error::Error for IsolationError {}

/// Deepest bisection tried before giving up on an interval.
const MAX_DEPTH: u32 = 4096;

impl IntPoly {
    /// The polynomial with these coefficients (constant first); trailing zeros are dropped.
    pub fn new(mut coefficients: Vec<BigInt>) -> IntPoly {
        while coefficients.last().is_some_and(Zero::is_zero) {
            coefficients.pop();
        }
        IntPoly { coefficients }
    }

    /// Coefficients, constant first, without trailing zeros.
    pub fn coefficients(&self) -> &[BigInt] {
        &self.coefficients
    }

    /// Degree; `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.coefficients.len().checked_sub(1)
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coefficients.is_empty()
    }

    /// The polynomial divided by the largest power of `x` dividing it, and that power.
    pub fn without_zero_roots(&self) -> (IntPoly, usize) {
        let k = self.coefficients.iter().take_while(|c| c.is_zero()).count();
        (IntPoly::new(self.coefficients[k.min(self.coefficients.len())..].to_vec()), k)
    }

    /// Sign of the value at the rational `x` (−1, 0, 1), computed exactly.
    pub fn sign_at(&self, x: &Rational) -> i32 {
        let (n, d) = (x.numer(), x.denom());
        // d^deg · p(n/d) = Σ cᵢ nⁱ d^{deg−i} has the sign of p(n/d), as d > 0.
        let mut value = BigInt::zero();
        let deg = self.coefficients.len();
        let mut n_power = BigInt::one();
        let mut d_powers = vec![BigInt::one(); deg];
        for i in 1..deg {
            d_powers[i] = &d_powers[i - 1] * &d;
        }
        for (i, c) in self.coefficients.iter().enumerate() {
            value += c * &n_power * &d_powers[deg - 1 - i];
            n_power *= &n;
        }
        match value.sign() {
            Sign::Minus => -1,
            Sign::NoSign => 0,
            Sign::Plus => 1,
        }
    }

    /// `p′`.
    pub fn derivative(&self) -> IntPoly {
        IntPoly::new(self.coefficients.iter().enumerate().skip(1).map(|(i, c)| c * BigInt::from(i)).collect())
    }

    /// The square-free part `p / gcd(p, p′)`: the same roots, each simple, and the sign of `p`'s leading
    /// coefficient. `p` itself, unchanged, when it is square-free already (the usual case).
    pub fn square_free_part(&self) -> IntPoly {
        if self.degree().is_none_or(|d| d == 0) {
            return self.clone();
        }
        let derivative = self.derivative();
        if coprime_modulo_a_prime(self, &derivative) {
            return self.clone();
        }
        let g = gcd(self, &derivative);
        if g.degree() == Some(0) { self.clone() } else { exact_quotient(self, &g) }
    }

    /// The positive real roots (each once, whatever its multiplicity), isolated, in decreasing order.
    pub fn positive_roots(&self) -> Result<Vec<RootInterval>, IsolationError> {
        let mut out = Vec::new();
        self.positive_roots_while(|_| true, &mut out)?;
        Ok(out)
    }

    /// Isolates positive roots from the largest down, pushing each to `out`, and
    /// stops as soon as `keep_going` returns false for the last one pushed.
    pub fn positive_roots_while(
        &self,
        mut keep_going: impl FnMut(&RootInterval) -> bool,
        out: &mut Vec<RootInterval>,
    ) -> Result<(), IsolationError> {
        let (p, _) = self.without_zero_roots();
        let p = p.square_free_part();
        let Some(degree) = p.degree() else {
            return Ok(());
        };
        if degree == 0 {
            return Ok(());
        }
        let e = positive_root_bound_exponent(&p);
        // q(x) = p(2^e x): roots of p in (0, 2^e) ↦ roots of q in (0, 1).
        let q: Vec<BigInt> = p.coefficients.iter().enumerate().map(|(i, c)| c << (e as usize * i)).collect();
        let scale = |c: &BigInt, k: u32| -> Rational {
            // (c / 2^k) · 2^e
            let numer = Rational::from_big(num_rational::BigRational::from_integer(c.clone()));
            let two_power = if e >= k as i64 {
                Rational::from_big(num_rational::BigRational::from_integer(BigInt::one() << (e - k as i64) as usize))
            } else {
                Rational::from_big(num_rational::BigRational::new(
                    BigInt::one(),
                    BigInt::one() << (k as i64 - e) as usize,
                ))
            };
            &numer * &two_power
        };
        // Depth-first, right half first, so that roots come out in decreasing order.
        let mut stack: Vec<(Vec<BigInt>, BigInt, u32)> = vec![(q, BigInt::zero(), 0)];
        while let Some((poly, c, k)) = stack.pop() {
            if k > MAX_DEPTH {
                return Err(IsolationError { depth: k });
            }
            // Exact roots at an interval's end are found by the parent's midpoint check.
            let variations = descartes_on_unit_interval(&poly);
            let mut found = Vec::new();
            match variations {
                0 => {}
                1 => found.push(RootInterval::Open(scale(&c, k), scale(&(c.clone() + 1u32), k))),
                _ => {
                    // Halve: left q(x/2)·2^d on (0,1), right q((x+1)/2)·2^d.
                    let left: Vec<BigInt> = {
                        let d = poly.len() - 1;
                        poly.iter().enumerate().map(|(i, a)| a << (d - i)).collect()
                    };
                    let right = taylor_shift_one(&left);
                    let two_c = &c * 2u32;
                    // The midpoint is a root exactly when the right half has a zero constant term.
                    let (right, mid_root) = if right[0].is_zero() {
                        let mut r = right;
                        r.remove(0);
                        (r, true)
                    } else {
                        (right, false)
                    };
                    // Push left first so that the right half is explored first.
                    stack.push((left, two_c.clone(), k + 1));
                    if mid_root {
                        // An empty polynomial marks the exact root c/2^k between the two halves.
                        stack.push((Vec::new(), two_c.clone() + 1u32, k + 1));
                    }
                    stack.push((right, two_c + 1u32, k + 1));
                    continue;
                }
            }
            if poly.is_empty() {
                // Marker for an exact root at c/2^k.
                found.push(RootInterval::Exact(scale(&c, k)));
            }
            for r in found {
                out.push(r);
                if !keep_going(out.last().expect("just pushed")) {
                    return Ok(());
                }
            }
        }
        Ok(())
    }

    /// Bisects an isolating interval of a root of `self` exactly until it is at most `width` wide
    /// (on the square-free part when the root has even multiplicity, where `self` keeps its sign).
    pub fn refine(&self, interval: &RootInterval, width: &Rational) -> RootInterval {
        let (mut a, mut b) = match interval {
            RootInterval::Exact(_) => return interval.clone(),
            RootInterval::Open(a, b) => (a.clone(), b.clone()),
        };
        let square_free;
        let p = if self.sign_at(&a) * self.sign_at(&b) < 0 {
            self
        } else {
            square_free = self.square_free_part();
            &square_free
        };
        let sign_a = p.sign_at(&a);
        let half = Rational::HALF;
        while &(&b - &a) > width {
            let mid = &(&a + &b) * &half;
            match p.sign_at(&mid) {
                0 => return RootInterval::Exact(mid),
                s if s == sign_a => a = mid,
                _ => b = mid,
            }
        }
        RootInterval::Open(a, b)
    }
}

/// Coefficients modulo `q`, constant first, without trailing zeros.
fn modulo(p: &IntPoly, q: u64) -> Vec<u64> {
    let mut c: Vec<u64> = p.coefficients.iter().map(|x| residue(x, q)).collect();
    while c.last() == Some(&0) {
        c.pop();
    }
    c
}

/// True when `gcd(a mod q, b mod q)` is a constant for a prime `q` that divides neither leading
/// coefficient; then `gcd(a, b) = 1` over ℤ (a common factor of degree k ≥ 1 would reduce to one
/// of degree k mod q, its leading coefficient dividing theirs). False proves nothing.
fn coprime_modulo_a_prime(a: &IntPoly, b: &IntPoly) -> bool {
    let Some(q) = primes().take(8).find(|&q| {
        let lead = |p: &IntPoly| p.coefficients.last().is_some_and(|c| residue(c, q) != 0);
        lead(a) && lead(b)
    }) else {
        return false;
    };
    let (mut x, mut y) = (modulo(a, q), modulo(b, q));
    while !y.is_empty() {
        let inverse = inv_mod(*y.last().expect("non-empty"), q);
        while x.len() >= y.len() {
            let factor = mul_mod(*x.last().expect("non-empty"), inverse, q);
            let shift = x.len() - y.len();
            for (i, c) in y.iter().enumerate() {
                x[shift + i] = (x[shift + i] + q - mul_mod(factor, *c, q)) % q;
            }
            while x.last() == Some(&0) {
                x.pop();
            }
        }
        std::mem::swap(&mut x, &mut y);
    }
    x.len() == 1
}

/// `p` divided by the gcd of its coefficients, with a positive leading coefficient.
fn primitive_part(p: &IntPoly) -> IntPoly {
    let content = p.coefficients.iter().fold(BigInt::zero(), |g, c| g.gcd(c));
    let negative = p.coefficients.last().is_some_and(|c| c.is_negative());
    let content = if negative { -content } else { content };
    if content.is_zero() || content.is_one() {
        return p.clone();
    }
    IntPoly::new(p.coefficients.iter().map(|c| c / &content).collect())
}

/// `gcd(a, b)` over ℤ, primitive with a positive leading coefficient, by the primitive
/// pseudo-remainder sequence (exact; the contents removed at every step keep the numbers small).
fn gcd(a: &IntPoly, b: &IntPoly) -> IntPoly {
    let (mut x, mut y) = (primitive_part(a), primitive_part(b));
    if x.coefficients.len() < y.coefficients.len() {
        std::mem::swap(&mut x, &mut y);
    }
    while !y.is_zero() {
        // lead(y)^k · x = quotient · y + r, the quotient's terms taken one at a time.
        let lead = y.coefficients.last().expect("non-zero").clone();
        let mut r = x.coefficients.clone();
        while r.len() >= y.coefficients.len() {
            let top = r.last().expect("non-empty").clone();
            let shift = r.len() - y.coefficients.len();
            for c in r.iter_mut() {
                *c *= &lead;
            }
            for (i, c) in y.coefficients.iter().enumerate() {
                r[shift + i] -= &top * c;
            }
            while r.last().is_some_and(Zero::is_zero) {
                r.pop();
            }
        }
        let r = IntPoly::new(r);
        x = y;
        y = if r.is_zero() { r } else { primitive_part(&r) };
    }
    x
}

/// `p / g` for a primitive `g` that divides `p` (by Gauss's lemma the quotient has integer
/// coefficients, so every division below is exact).
fn exact_quotient(p: &IntPoly, g: &IntPoly) -> IntPoly {
    let dg = g.coefficients.len() - 1;
    let lead = &g.coefficients[dg];
    let mut r = p.coefficients.clone();
    let mut q = vec![BigInt::zero(); r.len() - dg];
    for k in (0..q.len()).rev() {
        let c = &r[k + dg] / lead;
        for (i, x) in g.coefficients.iter().enumerate() {
            r[k + i] -= &c * x;
        }
        q[k] = c;
    }
    debug_assert!(r.iter().all(Zero::is_zero), "g divides p");
    IntPoly::new(q)
}

/// Descartes' count for roots of `q` in `(0, 1)`: sign variations of `(x+1)^d q(1/(x+1))`.
/// A zero polynomial (the exact-root marker) has none.
fn descartes_on_unit_interval(q: &[BigInt]) -> usize {
    if q.is_empty() {
        return 0;
    }
    let reversed: Vec<BigInt> = q.iter().rev().cloned().collect();
    sign_variations(&taylor_shift_one(&reversed))
}

fn sign_variations(c: &[BigInt]) -> usize {
    let mut last = Sign::NoSign;
    let mut count = 0;
    for x in c {
        let s = x.sign();
        if s == Sign::NoSign {
            continue;
        }
        if last != Sign::NoSign && s != last {
            count += 1;
        }
        last = s;
    }
    count
}

/// `q(x + 1)` by the classical O(d²) additions.
fn taylor_shift_one(q: &[BigInt]) -> Vec<BigInt> {
    let mut a = q.to_vec();
    let n = a.len();
    for i in 0..n {
        for j in (i..n.saturating_sub(1)).rev() {
            let next = a[j + 1].clone();
            a[j] += next;
        }
    }
    a
}

/// An `e` with every positive root of `p` below `2^e` (Fujiwara:
/// `2 · max_i |c_{d−i}/c_d|^{1/i}` over the negative-sign coefficients), at least 0.
fn positive_root_bound_exponent(p: &IntPoly) -> i64 {
    let d = p.coefficients.len() - 1;
    let lead = &p.coefficients[d];
    let lead_bits = lead.abs().bits() as i64;
    let mut e = 0i64;
    for i in 1..=d {
        let c = &p.coefficients[d - i];
        if c.is_zero() {
            continue;
        }
        // |c/lead|^{1/i} ≤ 2^{ceil((bits(c) − bits(lead) + 1)/i)}
        let ratio_bits = c.abs().bits() as i64 - lead_bits + 1;
        let bound = ratio_bits.max(0).div_euclid(i as i64) + 2;
        e = e.max(bound);
    }
    e.max(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(c: &[i64]) -> IntPoly {
        IntPoly::new(c.iter().map(|&x| BigInt::from(x)).collect())
    }

    fn product_of_roots(roots: &[(i64, i64)]) -> IntPoly {
        // Π (den·x − num)
        let mut c = vec![BigInt::one()];
        for &(num, den) in roots {
            let mut next = vec![BigInt::zero(); c.len() + 1];
            for (i, a) in c.iter().enumerate() {
                next[i] -= a * num;
                next[i + 1] += a * den;
            }
            c = next;
        }
        IntPoly::new(c)
    }

    #[test]
    fn isolates_known_rational_roots_in_decreasing_order() {
        let roots = [(1, 3), (7, 2), (-5, 1), (100, 7), (1, 1000), (3, 1)];
        let p = product_of_roots(&roots);
        let found = p.positive_roots().unwrap();
        let mut expected: Vec<f64> = roots.iter().map(|&(n, d)| n as f64 / d as f64).filter(|x| *x > 0.0).collect();
        expected.sort_by(|a, b| b.partial_cmp(a).unwrap());
        assert_eq!(found.len(), expected.len());
        for (interval, root) in found.iter().zip(&expected) {
            let (a, b) = interval.bounds();
            assert!(a.to_f64() <= *root && *root <= b.to_f64(), "{root} not in [{a}, {b}]");
        }
    }

    #[test]
    fn irrational_roots_are_bracketed_to_the_width_asked() {
        // x² − 2: one positive root √2.
        let p = poly(&[-2, 0, 1]);
        let roots = p.positive_roots().unwrap();
        assert_eq!(roots.len(), 1);
        let width = Rational::new(1, 1_000_000_000_000).unwrap();
        let (a, b) = p.refine(&roots[0], &width).bounds();
        assert!(&b - &a <= width);
        assert!(a.to_f64() <= 2f64.sqrt() && 2f64.sqrt() <= b.to_f64());
        assert_eq!(p.sign_at(&a) * p.sign_at(&b), -1);
    }

    #[test]
    fn no_positive_roots() {
        assert!(poly(&[1, 2, 1]).positive_roots().unwrap().is_empty());
        assert!(poly(&[5]).positive_roots().unwrap().is_empty());
        assert!(poly(&[0, 0, 3]).positive_roots().unwrap().is_empty());
    }

    #[test]
    fn close_roots_are_separated() {
        let p = product_of_roots(&[(1_000_000, 1_000_001), (1, 1)]);
        assert_eq!(p.positive_roots().unwrap().len(), 2);
    }

    #[test]
    fn repeated_roots_are_isolated_once_each() {
        // (x − 3)² (2x − 1) (x + 2)³ (x² + 1): 3 twice, 1/2 once, −2 three times, no other real root.
        let base = product_of_roots(&[(3, 1), (3, 1), (1, 2), (-2, 1), (-2, 1), (-2, 1)]);
        let p = IntPoly::new({
            let mut c = vec![BigInt::zero(); base.coefficients().len() + 2];
            for (i, a) in base.coefficients().iter().enumerate() {
                c[i] += a;
                c[i + 2] += a;
            }
            c
        });
        let s = p.square_free_part();
        // The square-free part is (x − 3)(2x − 1)(x + 2)(x² + 1) up to a positive factor.
        let expected = {
            let b = product_of_roots(&[(3, 1), (1, 2), (-2, 1)]);
            let mut c = vec![BigInt::zero(); b.coefficients().len() + 2];
            for (i, a) in b.coefficients().iter().enumerate() {
                c[i] += a;
                c[i + 2] += a;
            }
            IntPoly::new(c)
        };
        assert_eq!(s, expected);
        let roots = p.positive_roots().unwrap();
        assert_eq!(roots.len(), 2, "{roots:?}");
        let width = Rational::new(1, 1_000_000_000_000).unwrap();
        for (interval, root) in roots.iter().zip([3.0, 0.5]) {
            // Refined on p itself, which keeps its sign through the double root at 3.
            let (a, b) = p.refine(interval, &width).bounds();
            assert!(a.to_f64() <= root && root <= b.to_f64() && &b - &a <= width, "{root} not in [{a}, {b}]");
        }
        // Square-free polynomials come back unchanged (no content removed, no sign change).
        let q = poly(&[-4, 0, 2]);
        assert_eq!(q.square_free_part(), q);
    }

    #[test]
    fn an_irrational_double_root_is_found_once() {
        // (x² − 2)² (x − 5) = x⁵ − 5x⁴ − 4x³ + 20x² + 4x − 20.
        let p = poly(&[-20, 4, 20, -4, -5, 1]);
        assert_eq!(p.square_free_part(), poly(&[10, -2, -5, 1]));
        let roots = p.positive_roots().unwrap();
        assert_eq!(roots.len(), 2);
        let width = Rational::new(1, 1_000_000_000_000).unwrap();
        let (a, b) = p.refine(&roots[1], &width).bounds();
        assert!(a.to_f64() <= 2f64.sqrt() && 2f64.sqrt() <= b.to_f64(), "[{a}, {b}]");
    }

    #[test]
    fn exact_sign() {
        let p = poly(&[-2, 0, 1]);
        assert_eq!(p.sign_at(&Rational::new(3, 2).unwrap()), 1);
        assert_eq!(p.sign_at(&Rational::new(7, 5).unwrap()), -1);
        assert_eq!(poly(&[-4, 0, 1]).sign_at(&Rational::integer(2)), 0);
    }
}
