//! Checks written for mutants that survived `cargo mutants` (see docs/mutation-testing.md).

use algebra::{IntPoly, last_hurwitz_minor};
use num_bigint::BigInt;

fn int_poly(coefficients: &[i128]) -> IntPoly {
    IntPoly::new(coefficients.iter().map(|&c| BigInt::from(c)).collect())
}

/// `(Σ aᵢwⁱ)(Σ bⱼwʲ)` by schoolbook multiplication.
fn product(a: &[i128], b: &[i128]) -> Vec<BigInt> {
    let mut out = vec![BigInt::from(0); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += BigInt::from(*x) * BigInt::from(*y);
        }
    }
    out
}

#[test]
fn last_hurwitz_minor_of_a_cubic_with_huge_coefficients_is_the_closed_form() {
    // f(s) = c₃s³ + c₂s² + c₁s + c₀ has Δ₂ = c₂c₁ − c₃c₀. With coefficients near 2⁴⁵ the minor's
    // coefficients reach about 2⁹⁰, more than one of the modular routine's primes (< 2⁶⁴) holds:
    // the number of primes must cover them, or the result is the residue of the right one.
    let c3 = [3_i128];
    let c2 = [35_184_372_088_891, -35_184_372_088_899];
    let c1 = [-35_184_372_088_833, 35_184_372_088_877];
    let c0 = [7, 1];
    let got = last_hurwitz_minor(&[int_poly(&c0), int_poly(&c1), int_poly(&c2), int_poly(&c3)]);
    let mut expected = product(&c2, &c1);
    for (k, x) in product(&c3, &c0).into_iter().enumerate() {
        expected[k] -= x;
    }
    assert_eq!(got, IntPoly::new(expected.clone()), "Δ₂ = c₂c₁ − c₃c₀");
    assert!(expected.iter().any(|c| c.bits() > 88), "the case needs more than one prime");
}

#[test]
fn last_hurwitz_minor_at_hadamards_bound_is_exact() {
    // The Hurwitz matrix of x s³ + x s² − x s + x is [[x, x], [x, −x]]: its rows are orthogonal and of
    // equal length, so |Δ₂| = 2x² attains Hadamard's bound. With x = 2³¹ − 1, 2x² ≈ 2⁶³ exceeds half of
    // one prime (< 2⁶²): the number of primes must follow the bound with its margin, not less.
    let x: i128 = (1 << 31) - 1;
    let got = last_hurwitz_minor(&[int_poly(&[x]), int_poly(&[-x]), int_poly(&[x]), int_poly(&[x])]);
    assert_eq!(got, int_poly(&[-2 * x * x]), "Δ₂ = a₁a₂ − a₀a₃ = −x² − x²");
}
