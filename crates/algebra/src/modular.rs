//! The last Hurwitz minor of a polynomial whose coefficients are polynomials in a
//! parameter, computed exactly by modular evaluation and interpolation.
//!
//! For `f(s) = Σ a_k(w) s^k` with `a_k ∈ ℤ[w]`, `Δ_{n−1}(w)` is the determinant of
//! the leading `(n−1) × (n−1)` block of the Hurwitz matrix `H[i][j] = a_{n−(2j−i+1)}`
//! (0-based, as in [`crate::Hurwitz::matrix`]), a polynomial in `ℤ[w]`. It is computed
//! modulo primes `p < 2^62` (Montgomery arithmetic): at `D + 1` points `w = 0, 1, …, D`
//! (`D` a bound on its degree, the heaviest assignment of the entries' degrees) as the
//! product of the Routh array's first column (`O(n²)`; Gaussian elimination of the Hurwitz
//! matrix when a pivot vanishes mod `p`), interpolated (Newton), and lifted by the Chinese remainder
//! theorem to the symmetric range. Enough primes are used that their product exceeds
//! twice a rigorous bound on the coefficients (each is at most `max_{|w|=1} |Δ(w)|`,
//! which Hadamard's inequality bounds by `Π_rows ‖(‖a‖₁)_j‖₂`), so the result is exact,
//! not probabilistic.

use crate::roots::IntPoly;
use num_bigint::{BigInt, BigUint};
use num_traits::{One, ToPrimitive, Zero};

/// Multiplication modulo `p` through 128 bits.
pub(crate) fn mul_mod(a: u64, b: u64, p: u64) -> u64 {
    ((a as u128 * b as u128) % p as u128) as u64
}

fn pow_mod(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut r = 1u64;
    while e > 0 {
        if e & 1 == 1 {
            r = mul_mod(r, a, p);
        }
        a = mul_mod(a, a, p);
        e >>= 1;
    }
    r
}

pub(crate) fn inv_mod(a: u64, p: u64) -> u64 {
    pow_mod(a, p - 2, p)
}

/// Arithmetic modulo an odd prime `p < 2^62` in Montgomery form (`x ↦ x·2^64 mod p`), so that a
/// product needs two multiplications and no division.
#[derive(Clone, Copy)]
struct Montgomery {
    p: u64,
    /// `−p⁻¹ mod 2^64`.
    neg_inverse: u64,
    /// `2^128 mod p`.
    r2: u64,
    /// `2^64 mod p`, the form of 1.
    one: u64,
}

impl Montgomery {
    fn new(p: u64) -> Montgomery {
        let mut inverse = p; // correct to 3 bits for odd p; each Newton step doubles the bits
        for _ in 0..6 {
            inverse = inverse.wrapping_mul(2u64.wrapping_sub(p.wrapping_mul(inverse)));
        }
        let one = ((1u128 << 64) % p as u128) as u64;
        let r2 = ((one as u128 * one as u128) % p as u128) as u64;
        Montgomery { p, neg_inverse: inverse.wrapping_neg(), r2, one }
    }

    fn reduce(&self, t: u128) -> u64 {
        let m = (t as u64).wrapping_mul(self.neg_inverse);
        let u = ((t + m as u128 * self.p as u128) >> 64) as u64;
        if u >= self.p { u - self.p } else { u }
    }

    fn mul(&self, a: u64, b: u64) -> u64 {
        self.reduce(a as u128 * b as u128)
    }

    fn add(&self, a: u64, b: u64) -> u64 {
        let s = a + b;
        if s >= self.p { s - self.p } else { s }
    }

    fn sub(&self, a: u64, b: u64) -> u64 {
        if a >= b { a - b } else { a + self.p - b }
    }

    fn enter(&self, a: u64) -> u64 {
        self.mul(a, self.r2)
    }

    fn leave(&self, a: u64) -> u64 {
        self.reduce(a as u128)
    }

    fn inverse(&self, a: u64) -> u64 {
        let (mut base, mut e, mut r) = (a, self.p - 2, self.one);
        while e > 0 {
            if e & 1 == 1 {
                r = self.mul(r, base);
            }
            base = self.mul(base, base);
            e >>= 1;
        }
        r
    }
}

/// Deterministic Miller–Rabin for 64-bit integers (these bases suffice below 2^64).
fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    for q in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        if n.is_multiple_of(q) {
            return n == q;
        }
    }
    let (mut d, mut s) = (n - 1, 0);
    while d.is_multiple_of(2) {
        d /= 2;
        s += 1;
    }
    'witness: for a in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        let mut x = pow_mod(a, d, n);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mul_mod(x, x, n);
            if x == n - 1 {
                continue 'witness;
            }
        }
        return false;
    }
    true
}

/// Primes below `2^62`, descending.
pub(crate) fn primes() -> impl Iterator<Item = u64> {
    let mut candidate = (1u64 << 62) - 1;
    std::iter::from_fn(move || {
        while !is_prime(candidate) {
            candidate -= 2;
        }
        let p = candidate;
        candidate -= 2;
        Some(p)
    })
}

pub(crate) fn residue(c: &BigInt, p: u64) -> u64 {
    let r = (c % BigInt::from(p)).to_i128().expect("a residue fits");
    (if r < 0 { r + p as i128 } else { r }) as u64
}

/// Determinant by Gaussian elimination, entries in Montgomery form (destroys `a`).
fn det_mod(a: &mut [Vec<u64>], f: &Montgomery) -> u64 {
    let n = a.len();
    let mut det = f.one;
    for col in 0..n {
        let Some(pivot) = (col..n).find(|&r| a[r][col] != 0) else {
            return 0;
        };
        if pivot != col {
            a.swap(pivot, col);
            det = f.sub(0, det);
        }
        det = f.mul(det, a[col][col]);
        let inv = f.inverse(a[col][col]);
        for r in col + 1..n {
            if a[r][col] == 0 {
                continue;
            }
            let factor = f.mul(a[r][col], inv);
            let (top, bottom) = a.split_at_mut(r);
            let pivot_row = &top[col];
            let row = &mut bottom[0];
            for c in col..n {
                row[c] = f.sub(row[c], f.mul(factor, pivot_row[c]));
            }
        }
    }
    det
}

/// `Δ_{n−1}` of `Σ a[n−k] s^{n−k}` (`a[k]` = coefficient of `s^{n−k}`, Montgomery form) as the
/// product of the Routh array's first column after the leading coefficient, `O(n²)`; `None` when
/// a pivot vanishes modulo `p` (then the caller eliminates the Hurwitz matrix instead).
fn last_minor_by_routh(a: &[u64], f: &Montgomery) -> Option<u64> {
    let n = a.len() - 1;
    let mut upper: Vec<u64> = a.iter().step_by(2).copied().collect();
    let mut lower: Vec<u64> = a.iter().skip(1).step_by(2).copied().collect();
    let mut product = f.one;
    for k in 1..n {
        let pivot = lower[0];
        if pivot == 0 {
            return None;
        }
        product = f.mul(product, pivot);
        if k == n - 1 {
            break;
        }
        let ratio = f.mul(upper[0], f.inverse(pivot));
        let next: Vec<u64> = (0..upper.len() - 1)
            .map(|j| f.sub(upper[j + 1], f.mul(ratio, lower.get(j + 1).copied().unwrap_or(0))))
            .collect();
        upper = std::mem::replace(&mut lower, next);
        if lower.is_empty() {
            return Some(0);
        }
    }
    Some(product)
}

/// The largest `Σ_i weight[i][π(i)]` over permutations `π`, `None` entries excluded (Hungarian
/// method); `None` when every permutation meets an excluded entry.
fn max_assignment(weight: &[Vec<Option<i64>>]) -> Option<i64> {
    let n = weight.len();
    const EXCLUDED: i64 = i64::MAX / 4;
    let cost = |i: usize, j: usize| weight[i][j].map_or(EXCLUDED, |w| -w);
    // Jonker–Volgenant style potentials (1-based rows/columns, column 0 a sentinel).
    let (mut u, mut v) = (vec![0i64; n + 1], vec![0i64; n + 1]);
    let (mut matched, mut way) = (vec![0usize; n + 1], vec![0usize; n + 1]);
    for i in 1..=n {
        matched[0] = i;
        let mut j0 = 0;
        let mut min = vec![i64::MAX; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = matched[j0];
            let mut delta = i64::MAX;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let current = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if current < min[j] {
                        min[j] = current;
                        way[j] = j0;
                    }
                    if min[j] < delta {
                        delta = min[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[matched[j]] += delta;
                    v[j] -= delta;
                } else {
                    min[j] -= delta;
                }
            }
            j0 = j1;
            if matched[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            matched[j0] = matched[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut total = 0;
    for j in 1..=n {
        total += weight[matched[j] - 1][j - 1]?;
    }
    Some(total)
}

/// Newton interpolation through `(i, values[i])`, `i = 0..`, modulo `p`; coefficients constant first.
fn interpolate_mod(values: &[u64], p: u64) -> Vec<u64> {
    let n = values.len();
    // Divided differences on the nodes 0, 1, …, n−1.
    let mut dd = values.to_vec();
    for level in 1..n {
        let inv = inv_mod(level as u64 % p, p);
        for i in (level..n).rev() {
            let diff = (dd[i] + p - dd[i - 1]) % p;
            dd[i] = mul_mod(diff, inv, p);
        }
    }
    // Expand Σ dd[k] Π_{j<k} (x − j), Horner from the top.
    let mut poly = vec![0u64; n];
    for k in (0..n).rev() {
        // poly = poly · (x − k) + dd[k]
        let mut next = vec![0u64; n];
        for i in 0..n {
            if poly[i] == 0 {
                continue;
            }
            if i + 1 < n {
                next[i + 1] = (next[i + 1] + poly[i]) % p;
            }
            let t = mul_mod(poly[i], k as u64 % p, p);
            next[i] = (next[i] + p - t) % p;
        }
        next[0] = (next[0] + dd[k]) % p;
        poly = next;
    }
    poly
}

/// Lifts `values` (one residue per coefficient, modulo `p`) into `lifted` by Garner's step
/// `x ← x + M · ((r − x) · M⁻¹ mod p)`, `modulus` = M the product of the primes so far.
fn garner(lifted: &mut [BigInt], values: &[u64], modulus: &BigInt, p: u64) {
    let m_inv = inv_mod(residue(modulus, p), p);
    for (x, &r) in lifted.iter_mut().zip(values) {
        let x_mod = residue(x, p);
        let t = mul_mod((r + p - x_mod) % p, m_inv, p);
        if t != 0 {
            *x += modulus * BigInt::from(t);
        }
    }
}

/// Maps lifted residues in `[0, modulus)` to the symmetric range `(−modulus/2, modulus/2]`.
fn symmetric(lifted: &mut [BigInt], modulus: &BigInt) {
    let half = modulus >> 1usize;
    for x in lifted {
        if *x > half {
            *x -= modulus;
        }
    }
}

/// `count` integers of absolute value below `2^(needed_bits − 1)` from their images modulo the
/// primes of [`primes`]: `images(p, f)` gives the `count` residues modulo `p` (`f` its Montgomery
/// arithmetic), and they are lifted by Garner's step until the primes' product exceeds
/// `2^needed_bits`, then mapped to the symmetric range.
fn lift_by_crt(count: usize, needed_bits: f64, mut images: impl FnMut(u64, &Montgomery) -> Vec<u64>) -> Vec<BigInt> {
    let mut lifted: Vec<BigInt> = vec![BigInt::zero(); count];
    let mut modulus = BigInt::one();
    let mut modulus_bits = 0.0;
    for p in primes() {
        if modulus_bits > needed_bits {
            break;
        }
        let f = Montgomery::new(p);
        garner(&mut lifted, &images(p, &f), &modulus, p);
        modulus *= BigInt::from(p);
        modulus_bits += (p as f64).log2();
    }
    symmetric(&mut lifted, &modulus);
    lifted
}

/// log₂ of Hadamard's bound `Π_rows ‖(‖a_ij‖₁)_j‖₂` on `|det|` over the torus, from above, for a
/// matrix whose entries have the coefficient ℓ₁ norms `l1[i][j]` (`None` for a zero entry).
fn hadamard_bits(l1: &[Vec<Option<BigUint>>]) -> f64 {
    l1.iter()
        .map(|row| {
            let bits: Vec<f64> = row.iter().flatten().filter(|x| !x.is_zero()).map(|x| x.bits() as f64).collect();
            let top = bits.iter().copied().fold(0.0, f64::max);
            top + 0.5 * (bits.len().max(1) as f64).log2()
        })
        .sum()
}

/// One term `c · s^a · w^b` of an entry of [`determinant_in_two_variables`]: `(a, b, c)`.
pub type BivariateTerm = (u32, u32, BigInt);

/// `det A` of a square matrix whose entries are integer polynomials in two variables `s` and `w`
/// (`entries[i][k]` lists the terms of `A[i][k]`), exactly: the coefficient of each power of `s`
/// (constant first) as a polynomial in `w`; empty when the determinant vanishes identically.
///
/// As for [`last_hurwitz_minor`]: modulo primes `p < 2^62`, `det A` is evaluated by Gaussian
/// elimination at the grid `s = 0..=D_s`, `w = 0..=D_w` (`D` the heaviest assignment of the entries'
/// degrees in that variable, a bound on the determinant's degree), interpolated in `s` along each
/// `w` and then in `w`, and lifted by the Chinese remainder theorem until the primes' product
/// exceeds twice Hadamard's bound on `max_{|s|=|w|=1} |det A|`, which bounds every coefficient.
pub fn determinant_in_two_variables(entries: &[Vec<Vec<BivariateTerm>>]) -> Vec<IntPoly> {
    let n = entries.len();
    if n == 0 {
        return vec![IntPoly::new(vec![BigInt::one()])];
    }
    let degree_in = |pick: fn(&BivariateTerm) -> u32| -> Option<usize> {
        let weight: Vec<Vec<Option<i64>>> = entries
            .iter()
            .map(|row| row.iter().map(|e| e.iter().filter(|t| !t.2.is_zero()).map(|t| pick(t) as i64).max()).collect())
            .collect();
        max_assignment(&weight).map(|d| d as usize)
    };
    let (Some(ds), Some(dw)) = (degree_in(|t| t.0), degree_in(|t| t.1)) else {
        return Vec::new();
    };
    let l1: Vec<Vec<Option<BigUint>>> = entries
        .iter()
        .map(|row| row.iter().map(|e| Some(e.iter().map(|t| t.2.magnitude().clone()).sum::<BigUint>())).collect())
        .collect();
    let needed_bits = hadamard_bits(&l1) + 2.0;
    let (ps, pw) = (ds + 1, dw + 1);
    let lifted = lift_by_crt(ps * pw, needed_bits, |p, f| {
        let reduced: Vec<Vec<Vec<(usize, usize, u64)>>> = entries
            .iter()
            .map(|row| {
                row.iter()
                    .map(|e| e.iter().map(|t| (t.0 as usize, t.1 as usize, f.enter(residue(&t.2, p)))).collect())
                    .collect()
            })
            .collect();
        let powers = |x: u64, count: usize| -> Vec<u64> {
            let x = f.enter(x);
            let mut out = vec![f.one; count];
            for i in 1..count {
                out[i] = f.mul(out[i - 1], x);
            }
            out
        };
        let max_s = entries.iter().flatten().flatten().map(|t| t.0 as usize).max().unwrap_or(0) + 1;
        let max_w = entries.iter().flatten().flatten().map(|t| t.1 as usize).max().unwrap_or(0) + 1;
        // by_w[j][k]: the coefficient of s^k at w = j.
        let mut by_w: Vec<Vec<u64>> = Vec::with_capacity(pw);
        for j in 0..pw {
            let w_pow = powers(j as u64, max_w);
            let values: Vec<u64> = (0..ps)
                .map(|i| {
                    let s_pow = powers(i as u64, max_s);
                    let mut a: Vec<Vec<u64>> = reduced
                        .iter()
                        .map(|row| {
                            row.iter()
                                .map(|e| {
                                    e.iter().fold(0, |acc, &(a, b, c)| f.add(acc, f.mul(c, f.mul(s_pow[a], w_pow[b]))))
                                })
                                .collect()
                        })
                        .collect();
                    f.leave(det_mod(&mut a, f))
                })
                .collect();
            by_w.push(interpolate_mod(&values, p));
        }
        // residues[k * pw + l]: the coefficient of s^k w^l.
        let mut residues = Vec::with_capacity(ps * pw);
        for k in 0..ps {
            let column: Vec<u64> = by_w.iter().map(|v| v[k]).collect();
            residues.extend(interpolate_mod(&column, p));
        }
        residues
    });
    let mut out: Vec<IntPoly> = lifted.chunks(pw).map(|c| IntPoly::new(c.to_vec())).collect();
    while out.last().is_some_and(IntPoly::is_zero) {
        out.pop();
    }
    out
}

/// `Δ_{n−1}(w)` of `f(s) = Σ_k coefficients[k](w) s^k`, exactly; `n ≥ 2` is the degree in `s`.
///
/// Returns the zero polynomial when `Δ_{n−1}` vanishes identically.
pub fn last_hurwitz_minor(coefficients: &[IntPoly]) -> IntPoly {
    let n = coefficients.len().saturating_sub(1);
    if n < 2 {
        return IntPoly::new(vec![BigInt::one()]);
    }
    let m = n - 1;
    // a_k in the Hurwitz numbering: a_k = coefficient of s^{n−k}.
    let entry = |i: usize, j: usize| -> Option<&IntPoly> {
        let k = 2 * j as i64 - i as i64 + 1;
        (0..=n as i64).contains(&k).then(|| &coefficients[n - k as usize])
    };
    let degree = |e: Option<&IntPoly>| e.and_then(IntPoly::degree);
    // Every term of the determinant is a product along a permutation: its degree is at most the
    // heaviest assignment of the entries' degrees.
    let degrees: Vec<Vec<Option<i64>>> =
        (0..m).map(|i| (0..m).map(|j| degree(entry(i, j)).map(|d| d as i64)).collect()).collect();
    let Some(degree_bound) = max_assignment(&degrees) else {
        return IntPoly::new(Vec::new());
    };
    let degree_bound = degree_bound as usize;
    // log₂ of Hadamard's bound on max_{|w|=1} |Δ(w)|, from above.
    let l1: Vec<Vec<Option<BigUint>>> = (0..m)
        .map(|i| {
            (0..m).map(|j| entry(i, j).map(|p| p.coefficients().iter().map(|c| c.magnitude().clone()).sum())).collect()
        })
        .collect();
    let bound_bits = hadamard_bits(&l1);
    let needed_bits = bound_bits + 2.0;
    let points = degree_bound + 1;
    let lifted = lift_by_crt(points, needed_bits, |p, f| {
        let reduced: Vec<Vec<u64>> =
            coefficients.iter().map(|c| c.coefficients().iter().map(|x| f.enter(residue(x, p))).collect()).collect();
        let mut values = Vec::with_capacity(points);
        for w in 0..points as u64 {
            let wf = f.enter(w % p);
            // a[k] = coefficient of s^{n−k} at w.
            let a: Vec<u64> =
                (0..=n).map(|k| reduced[n - k].iter().rev().fold(0u64, |acc, &c| f.add(f.mul(acc, wf), c))).collect();
            let value = last_minor_by_routh(&a, f).unwrap_or_else(|| {
                let mut h: Vec<Vec<u64>> = (0..m)
                    .map(|i| {
                        (0..m)
                            .map(|j| {
                                let k = 2 * j as i64 - i as i64 + 1;
                                if (0..=n as i64).contains(&k) { a[k as usize] } else { 0 }
                            })
                            .collect()
                    })
                    .collect();
                det_mod(&mut h, f)
            });
            values.push(f.leave(value));
        }
        interpolate_mod(&values, p)
    });
    IntPoly::new(lifted)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Hurwitz, Poly, Var, parse_poly};

    /// A polynomial in `s` and `w` as integer coefficient lists per power of `s`.
    fn split(p: &Poly, s: Var, w: Var) -> Vec<IntPoly> {
        p.coefficients_in(s)
            .iter()
            .map(|c| {
                let d = c.degree_in(w).unwrap_or(0);
                IntPoly::new(
                    (0..=d).map(|k| c.coefficient(w, k).as_constant().map(|r| r.numer()).unwrap_or_default()).collect(),
                )
            })
            .collect()
    }

    #[test]
    fn agrees_with_the_symbolic_hurwitz_minor() {
        let (s, w) = (Var::new("s"), Var::new("w"));
        let cases = [
            "3*s^4 + (2*w + 1)*s^3 + (5 + w^2)*s^2 + 7*w*s + 2",
            "s^6 + (4*w^2 - 3)*s^5 + 12*s^4 + (w^3 + 2*w)*s^3 + (9 - w)*s^2 + 40*w*s + 123456789012345*w^2 + 1",
            "2*s^3 - 5*w*s^2 + (w^4 - 17)*s - 1000000007*w",
        ];
        for text in cases {
            let f = parse_poly(text).unwrap();
            let expected = Hurwitz::new(&f, s).unwrap().determinants().unwrap();
            let n = f.degree_in(s).unwrap() as usize;
            let expected = &expected[n - 2];
            let got = last_hurwitz_minor(&split(&f, s, w));
            let back =
                Poly::from_terms(got.coefficients().iter().enumerate().filter(|(_, c)| !c.is_zero()).map(|(k, c)| {
                    (
                        if k == 0 { crate::Monomial::one() } else { crate::Monomial::power(w, k as u32) },
                        crate::Rational::from_big(num_rational::BigRational::from_integer(c.clone())),
                    )
                }));
            assert_eq!(&back, expected, "{text}");
        }
    }

    /// The determinant of polynomial matrices in `s`, `w` agrees with `Matrix::det` (expansion by
    /// minors over ℚ[s, w]), including large coefficients, a zero entry and a singular matrix.
    #[test]
    fn determinant_in_two_variables_agrees_with_the_symbolic_determinant() {
        let (s, w) = (Var::new("s"), Var::new("w"));
        let cases: [&[&str]; 4] = [
            &["3*s^2 + w", "s - 2*w", "0", "7*w*s + 1"],
            &[
                "2500*s^2 + 40000*s + 123456789*w",
                "-3*w",
                "s^2 - 1",
                "5",
                "1500*s^2 + 20000000*w*s - 7",
                "11*w^2",
                "-4*s",
                "900*s^2 + w",
                "1000000007*w*s + 3",
            ],
            &["s + w", "2*s + 2*w", "s - w", "2*s - 2*w"],
            &["-s^2 - 3", "w", "w", "s^2 + 1"],
        ];
        for texts in cases {
            let n = (texts.len() as f64).sqrt() as usize;
            let polys: Vec<Poly> = texts.iter().map(|t| parse_poly(t).unwrap()).collect();
            let mut matrix: crate::Matrix<Poly> = crate::Matrix::zeros(n, n);
            let mut entries = vec![vec![Vec::new(); n]; n];
            for (index, p) in polys.iter().enumerate() {
                matrix.set(index / n, index % n, p.clone());
                for (k, c) in split(p, s, w).iter().enumerate() {
                    for (j, x) in c.coefficients().iter().enumerate() {
                        if !x.is_zero() {
                            entries[index / n][index % n].push((k as u32, j as u32, x.clone()));
                        }
                    }
                }
            }
            let expected: Vec<IntPoly> = split(&matrix.det().unwrap(), s, w);
            let expected: Vec<IntPoly> = if expected.iter().all(IntPoly::is_zero) { Vec::new() } else { expected };
            assert_eq!(determinant_in_two_variables(&entries), expected, "{texts:?}");
        }
    }

    #[test]
    fn primes_are_prime_and_large() {
        let first: Vec<u64> = primes().take(3).collect();
        assert!(first.iter().all(|&p| is_prime(p) && p > (1 << 61)));
        assert!(!is_prime(561) && !is_prime(1 << 40) && is_prime(1_000_000_007));
    }
}
