//! Checks written for mutants that survived `cargo mutants` (see docs/mutation-testing.md).

use algebra::{
    Factored, Hurwitz, IntPoly, Matrix, Poly, RatFunc, Rational, RouthEvent, Var, last_hurwitz_minor, parse_poly,
};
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

fn p(text: &str) -> Poly {
    parse_poly(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn hurwitz(text: &str) -> Hurwitz {
    Hurwitz::new(&p(text), Var::new("s")).unwrap()
}

fn names_of_lienard_chipart(h: &Hurwitz) -> Vec<String> {
    h.lienard_chipart().unwrap().into_iter().map(|c| c.name).collect()
}

#[test]
fn lienard_chipart_takes_every_other_minor_below_the_last_for_odd_and_even_degrees() {
    // Liénard–Chipart: with every pᵢ > 0, the minors Δ_{n−1}, Δ_{n−3}, … down to Δ₁ or Δ₂. For the
    // quartic that is Δ₃, Δ₁ (tested in known_results.rs); here degree 5 (Δ₄, Δ₂) and 6 (Δ₅, Δ₃, Δ₁),
    // where stepping down by anything but 2 lists other minors.
    let quintic = hurwitz("a5*s^5 + a4*s^4 + a3*s^3 + a2*s^2 + a1*s + a0");
    assert_eq!(names_of_lienard_chipart(&quintic), ["p5", "p4", "p3", "p2", "p1", "p0", "Delta4", "Delta2"]);
    let conditions = quintic.lienard_chipart().unwrap();
    // Δ₂ of the quintic by hand: the Hurwitz matrix starts [[a4, a2, …], [a5, a3, …]].
    assert_eq!(conditions[7].expression, p("a4*a3 - a5*a2"));
    let sextic = hurwitz("a6*s^6 + a5*s^5 + a4*s^4 + a3*s^3 + a2*s^2 + a1*s + a0");
    assert_eq!(
        names_of_lienard_chipart(&sextic),
        ["p6", "p5", "p4", "p3", "p2", "p1", "p0", "Delta5", "Delta3", "Delta1"]
    );
    assert_eq!(sextic.lienard_chipart().unwrap()[9].expression, p("a5"));
}

#[test]
fn the_boundary_of_a_quadratic_is_p0_and_p1() {
    // s² + p₁s + p₀ has roots ±i√p₀ exactly when p₁ = 0 (and a root 0 when p₀ = 0): Δ₁ = p₁.
    assert_eq!(hurwitz("s^2 + b*s + c").boundary().unwrap(), (p("c"), p("b")));
    // A linear polynomial crosses only through zero; its "Δ₀" is the empty minor, 1.
    assert_eq!(hurwitz("s + c").boundary().unwrap(), (p("c"), p("1")));
}

#[test]
fn a_linear_polynomial_has_one_hurwitz_minor() {
    // s + c: one root −c, stable iff c > 0; Δ₁ = c.
    let h = hurwitz("2*s + c");
    assert_eq!(h.degree(), 1);
    assert_eq!(h.determinants().unwrap(), vec![p("c")]);
}

#[test]
fn a_factor_equal_to_what_is_left_is_split_off() {
    // 4a + 6b = 2 · (2a + 3b): with the candidate 2a + 3b the whole polynomial is the positive factor,
    // and what is left is 1.
    let f = Factored::split(&p("4*a + 6*b"), &[p("2*a + 3*b")]);
    assert_eq!(f.constant, Rational::integer(2));
    assert_eq!(f.positive_factors, vec![p("2*a + 3*b")]);
    assert_eq!(f.core, p("1"));
    // (2a + 3b)² b: the factor twice, the monomial b apart.
    let f = Factored::split(&p("(2*a + 3*b)^2*b"), &[p("2*a + 3*b")]);
    assert_eq!(f.positive_factors, vec![p("2*a + 3*b"), p("2*a + 3*b")]);
    assert_eq!(f.core, p("1"));
    assert_eq!(f.expand(), p("(2*a + 3*b)^2*b"));
}

#[test]
fn routh_zero_row_of_an_odd_auxiliary_polynomial() {
    // s³ + 4s: the s² row is zero; the auxiliary polynomial is the s³ row, s³ + 4s, and its derivative
    // 3s² + 4 replaces the row. By hand: the s¹ entry (3·4 − 1·4)/3 = 8/3, the s⁰ entry (8/3·4 − 3·0)/(8/3) = 4.
    let routh = hurwitz("s^3 + 4*s").routh_array().unwrap();
    let c = |n: i64| RatFunc::constant(Rational::integer(n));
    assert_eq!(routh.events, vec![RouthEvent::ZeroRow { row: 1, auxiliary: vec![c(0), c(4), c(0), c(1)] }]);
    assert_eq!(routh.rows[1], vec![c(3), c(4)]);
    assert_eq!(routh.first_column(), vec![c(1), c(3), RatFunc::constant(Rational::new(8, 3).unwrap()), c(4)]);
}

/// The n × n diagonal matrix diag(1, 2, …, n), whose determinant is n!.
fn factorial_diagonal(n: usize) -> Matrix<Rational> {
    let mut m = Matrix::zeros(n, n);
    for i in 0..n {
        m.set(i, i, Rational::integer(i as i64 + 1));
    }
    m
}

fn factorial(n: i64) -> Rational {
    (1..=n).fold(Rational::ONE, |acc, k| &acc * &Rational::integer(k))
}

#[test]
fn expansion_by_minors_works_up_to_16_by_16_and_refuses_more() {
    // The documented limit (module doc: at most n·2^(n−1) products, used up to n = 16).
    assert_eq!(factorial_diagonal(16).det_minors().unwrap(), factorial(16));
    assert!(factorial_diagonal(17).det_minors().is_err());
}

#[test]
fn a_sparse_matrix_beyond_16_by_16_has_its_determinant() {
    // det picks Berkowitz for n > 16 whatever the density: diag(1, …, 17), density 1/17, has det 17!.
    assert_eq!(factorial_diagonal(17).det().unwrap(), factorial(17));
    assert_eq!(factorial_diagonal(20).det().unwrap(), factorial(20));
}

#[test]
fn a_candidate_with_a_monomial_factor_splits_off_its_positive_part() {
    // (2a + 3b)(a − b) with the candidate a(2a + 3b), as a Hurwitz minor's candidates carry w: the
    // candidate's monomial a is no factor of the polynomial, its positive part 2a + 3b is.
    let f = Factored::split(&p("(2*a + 3*b)*(a - b)"), &[p("a*(2*a + 3*b)")]);
    assert_eq!(f.positive_factors, vec![p("2*a + 3*b")]);
    assert_eq!(f.core, p("a - b"));
    assert_eq!(f.expand(), p("(2*a + 3*b)*(a - b)"));
}

#[test]
fn the_coefficients_are_those_of_the_normalised_polynomial_from_the_lowest_power() {
    // −s² − 3s − 2 is normalised to s² + 3s + 2 (roots −1, −2 unchanged): [p₀, p₁, p₂] = [2, 3, 1].
    let h = hurwitz("-s^2 - 3*s - 2");
    assert_eq!(h.coefficients(), [p("2"), p("3"), p("1")]);
    assert_eq!(hurwitz("a*s^3 + b").coefficients(), [p("b"), p("0"), p("0"), p("a")]);
}

#[test]
fn routh_arrays_of_a_linear_and_a_quadratic_polynomial() {
    // Routh's table by hand. s² + 3s + 2: rows [1, 2], [3, 0], then (3·2 − 1·0)/3 = 2. 2s + 5: [2], [5].
    let c = |n: i64| RatFunc::constant(Rational::integer(n));
    let routh = hurwitz("s^2 + 3*s + 2").routh_array().unwrap();
    assert_eq!(routh.rows, vec![vec![c(1), c(2)], vec![c(3), c(0)], vec![c(2), c(0)]]);
    assert!(routh.events.is_empty());
    let routh = hurwitz("2*s + 5").routh_array().unwrap();
    assert_eq!(routh.rows, vec![vec![c(2)], vec![c(5)]]);
}

#[test]
fn density_is_the_fraction_of_nonzero_entries() {
    // Public, and what Matrix::det chooses its method by: [[1, 0], [2, 3]] has 3 of 4 entries non-zero.
    let m = Matrix::from_rows(vec![
        vec![Rational::integer(1), Rational::ZERO],
        vec![Rational::integer(2), Rational::integer(3)],
    ])
    .unwrap();
    assert_eq!(m.density(), 0.75);
    assert_eq!(factorial_diagonal(4).density(), 0.25);
    assert_eq!(Matrix::<Rational>::zeros(0, 0).density(), 0.0);
}

#[test]
fn last_hurwitz_minor_of_a_quadratic_is_its_middle_coefficient() {
    // For c₂s² + c₁s + c₀ the Hurwitz matrix is [[c₁, 0], [c₂, c₀]] and its last minor below the
    // full one is Δ₁ = c₁ (by hand), whatever c₀ and c₂ are.
    let c1 = [3_i128, -2, 1];
    let got = last_hurwitz_minor(&[int_poly(&[5]), int_poly(&c1), int_poly(&[7])]);
    assert_eq!(got, int_poly(&c1), "Δ₁ = c₁");
}

#[test]
fn last_hurwitz_minor_where_the_routh_pivot_vanishes_is_the_closed_form() {
    // f(s) = (1 + w)s³ + w s² + (3 + 5w)s + (2 + w). At w = 0 the coefficient of s² (the first
    // Routh pivot) is 0, so the modular routine evaluates that point by the determinant of the
    // Hurwitz matrix [[a₁, a₃], [a₀, a₂]] instead of the Routh recursion: Δ₂ = c₂c₁ − c₃c₀
    // (by hand) at every w, that point included.
    let (c3, c2, c1, c0) = ([1_i128, 1], [0_i128, 1], [3_i128, 5], [2_i128, 1]);
    let got = last_hurwitz_minor(&[int_poly(&c0), int_poly(&c1), int_poly(&c2), int_poly(&c3)]);
    let mut expected = product(&c2, &c1);
    for (k, x) in product(&c3, &c0).into_iter().enumerate() {
        expected[k] -= x;
    }
    assert_eq!(expected, [-2, 0, 4].map(BigInt::from), "w(3 + 5w) − (1 + w)(2 + w) = −2 + 4w²");
    assert_eq!(got, IntPoly::new(expected), "Δ₂ = c₂c₁ − c₃c₀");
}
