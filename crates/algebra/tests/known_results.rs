//! Known results: the Wickens (1965) wheelset determinant against the
//! paper's printed eq. (12), Hurwitz minors of a quartic, term counts of the
//! chain-of-wheelsets determinant against an independent SymPy computation,
//! the error values, the Routh special cases and LaTeX naming.

mod common;

use algebra::stability::routh_epsilon;
use algebra::{
    AlgebraError, Hurwitz, Matrix, Poly, PolyMatrix, RatFunc, Rational, RouthEvent, SymbolTable, Var, parse, parse_poly,
};
use common::chain_matrix;

fn p(text: &str) -> Poly {
    parse_poly(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn r(text: &str) -> RatFunc {
    parse(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn q(n: i64, d: i64) -> Rational {
    Rational::new(n, d).unwrap()
}

// ------------------------------------------------------------ Wickens eq. (12)

/// Eq. (11) of the paper with `w = 1/v`.
fn wickens_matrix() -> PolyMatrix {
    Matrix::from_rows(vec![
        vec![p("s^2 + mu_p*w*s + eps2bb"), p("-mu_p")],
        vec![p("mu*alpha"), p("j*s^2 + mu*w*s + eps1")],
    ])
    .unwrap()
}

/// The coefficients of `s^4 … s^0` as printed in eq. (12) (claims, not derived).
const PRINTED_EQ12: [&str; 5] = [
    "j",
    "w*(mu_p*j + mu)",
    "j*eps2bb + eps1 + mu*mu_p*w^2",
    "w*(mu_p*eps1 + mu*eps2bb)",
    "eps1*eps2bb + mu*mu_p*alpha",
];

#[test]
fn wickens_determinant_matches_printed_eq_12() {
    let s = Var::new("s");
    let m = wickens_matrix();
    let det = m.det().unwrap();
    assert_eq!(m.det_minors().unwrap(), det);
    assert_eq!(m.det_berkowitz().unwrap(), det);
    assert_eq!(m.det_bareiss().unwrap(), det);
    let coefficients = det.coefficients_in(s); // s^0 … s^4
    assert_eq!(coefficients.len(), 5, "{det}");
    for (k, printed) in PRINTED_EQ12.iter().enumerate() {
        let power = 4 - k;
        assert_eq!(coefficients[power], p(printed), "p{power}: derived {}", coefficients[power]);
    }
    // And the whole determinant is Σ p_k s^k.
    let rebuilt = PRINTED_EQ12
        .iter()
        .enumerate()
        .fold(Poly::zero(), |acc, (k, t)| &acc + &(&p(t) * &Poly::var(s).pow(4 - k as u32)));
    assert_eq!(det, rebuilt);
    assert_eq!(det.len(), 10);
}

#[test]
fn wickens_determinant_in_terms_of_speed() {
    // The same matrix written with 1/v, as a matrix of rational functions.
    let m = Matrix::from_rows(vec![
        vec![r("s^2 + mu_p*s/v + eps2bb"), r("-mu_p")],
        vec![r("mu*alpha"), r("j*s^2 + mu*s/v + eps1")],
    ])
    .unwrap();
    let expected =
        wickens_matrix().det().map(RatFunc::from_poly).unwrap().substitute(Var::new("w"), &r("1/v")).unwrap();
    assert_eq!(m.det_bareiss().unwrap(), expected);
    assert_eq!(m.det_berkowitz().unwrap(), expected);
    assert_eq!(m.det_minors().unwrap(), expected);
    // p3 = (mu_p*j + mu)/v.
    let p3 = r("(mu_p*j + mu)/v");
    let coefficient = expected
        .derivative(Var::new("s"))
        .derivative(Var::new("s"))
        .derivative(Var::new("s"))
        .substitute(Var::new("s"), &RatFunc::zero())
        .unwrap();
    assert_eq!(coefficient, &p3 * &RatFunc::constant(Rational::integer(6)));
}

#[test]
fn wickens_hurwitz_conditions() {
    let s = Var::new("s");
    let h = Hurwitz::new(&wickens_matrix().det().unwrap(), s).unwrap();
    assert!(!h.negated);
    assert!(h.preconditions.is_empty(), "p4 = j is positive");
    let [p4, p3, p2, p1, p0] = PRINTED_EQ12.map(p);
    let d = h.determinants().unwrap();
    assert_eq!(d[0], p3);
    assert_eq!(d[1], &(&p3 * &p2) - &(&p4 * &p1));
    let delta3 = &(&(&p1 * &p2) * &p3) - &(&(&p0 * &p3.pow(2)) + &(&p4 * &p1.pow(2)));
    assert_eq!(d[2], delta3);
    assert_eq!(d[3], &p0 * &delta3);
    // p1 and p3 both carry w, so Δ3 has the factor w²; and Δ3 vanishes when
    // either creep coefficient does (for mu = 0 the three products cancel), so
    // the monomial factor is mu·mu_p·w².
    let zero = |name: &'static str| move |v: Var| (v.name() == name).then_some(Rational::ZERO);
    assert!(d[2].partial_eval(&zero("mu")).is_zero());
    assert!(d[2].partial_eval(&zero("mu_p")).is_zero());
    let f = h.factored_determinants().unwrap();
    assert_eq!(Poly::term(f[2].monomial.clone(), Rational::ONE), p("mu*mu_p*w^2"));
    assert_eq!(f[2].expand(), d[2]);
    assert_eq!(h.boundary().unwrap(), (p0, delta3));
}

// ------------------------------------------------------------ Hurwitz, quartic

fn general_quartic() -> Hurwitz {
    Hurwitz::new(&p("a4*s^4 + a3*s^3 + a2*s^2 + a1*s + a0"), Var::new("s")).unwrap()
}

#[test]
fn hurwitz_minors_of_a_general_quartic() {
    let h = general_quartic();
    assert_eq!(h.degree(), 4);
    assert_eq!(
        h.matrix(),
        Matrix::from_rows(vec![
            vec![p("a3"), p("a1"), p("0"), p("0")],
            vec![p("a4"), p("a2"), p("a0"), p("0")],
            vec![p("0"), p("a3"), p("a1"), p("0")],
            vec![p("0"), p("a4"), p("a2"), p("a0")],
        ])
        .unwrap()
    );
    let d = h.determinants().unwrap();
    assert_eq!(d[0], p("a3"));
    assert_eq!(d[1], p("a2*a3 - a1*a4"));
    assert_eq!(d[2], p("a1*a2*a3 - a0*a3^2 - a4*a1^2"));
    assert_eq!(d[2].len(), 3);
    assert_eq!(d[3], p("a0*(a1*a2*a3 - a0*a3^2 - a4*a1^2)"));
}

#[test]
fn lienard_chipart_conditions_of_a_quartic() {
    let conditions = general_quartic().lienard_chipart().unwrap();
    let listed: Vec<(&str, Poly)> = conditions.iter().map(|c| (c.name.as_str(), c.expression.clone())).collect();
    assert_eq!(
        listed,
        vec![
            ("p4", p("a4")),
            ("p3", p("a3")),
            ("p2", p("a2")),
            ("p1", p("a1")),
            ("p0", p("a0")),
            ("Delta3", p("a1*a2*a3 - a0*a3^2 - a4*a1^2")),
            ("Delta1", p("a3")),
        ]
    );
}

#[test]
fn routh_first_column_of_a_general_quartic_is_the_ratio_of_minors() {
    let h = general_quartic();
    let routh = h.routh_array().unwrap();
    assert!(routh.events.is_empty());
    let d = h.determinants().unwrap();
    let column = routh.first_column();
    assert_eq!(column[0], r("a4"));
    assert_eq!(column[1], r("a3"));
    let ratio = |a: &Poly, b: &Poly| RatFunc::new(a.clone(), b.clone()).unwrap();
    assert_eq!(column[2], ratio(&d[1], &d[0]));
    assert_eq!(column[3], ratio(&d[2], &d[1]));
    assert_eq!(column[4], ratio(&d[3], &d[2]));
    assert_eq!(column[4], r("a0"));
}

// ---------------------------------------------------------- chain of wheelsets

/// Number of terms of the fully expanded determinant, from SymPy.
const SYMPY_TERM_COUNTS: [(usize, usize); 4] = [(1, 10), (2, 151), (3, 2_236), (4, 33_058)];

#[test]
fn chain_determinant_term_counts_match_sympy() {
    for (n, expected) in SYMPY_TERM_COUNTS {
        let m = chain_matrix(n);
        assert_eq!((m.rows(), m.cols()), (2 * n, 2 * n));
        let det = m.det().unwrap();
        assert_eq!(det.len(), expected, "N = {n}");
        // Degree 4N in s, leading coefficient Π j_i.
        let s = Var::new("s");
        assert_eq!(det.degree_in(s), Some(4 * n as u32));
        let lead = (0..n).fold(Poly::int(1), |acc, i| &acc * &Poly::symbol(&format!("j_{i}")));
        assert_eq!(det.coefficient(s, 4 * n as u32), lead, "N = {n}");
    }
}

#[test]
fn chain_determinant_by_three_algorithms() {
    let m2 = chain_matrix(2);
    let d2 = m2.det_minors().unwrap();
    assert_eq!(m2.det_berkowitz().unwrap(), d2);
    assert_eq!(m2.det_bareiss().unwrap(), d2);
    let m3 = chain_matrix(3);
    let d3 = m3.det_minors().unwrap();
    assert_eq!(m3.det_berkowitz().unwrap(), d3);
    assert_eq!(m3.det().unwrap(), d3);
}

#[test]
fn uncoupled_chain_determinant_is_the_product_of_single_wheelsets() {
    let n = 4;
    let det = chain_matrix(n).det().unwrap();
    let kc: Vec<Var> = (0..n - 1).map(|i| Var::new(&format!("kc_{i}"))).collect();
    let uncoupled = det.partial_eval(&|v| kc.contains(&v).then_some(Rational::ZERO));
    let single = chain_matrix(1).det().unwrap();
    let product = (0..n).fold(Poly::int(1), |acc, i| {
        let renamed = ["mup", "e2", "mu", "alpha", "j", "e1"]
            .iter()
            .map(|b| (Var::new(&format!("{b}_0")), Poly::symbol(&format!("{b}_{i}"))))
            .collect();
        &acc * &single.substitute_all(&renamed)
    });
    assert_eq!(uncoupled, product);
}

// ---------------------------------------------------------------------- errors

#[test]
fn malformed_expressions_report_column_and_reason() {
    let cases: &[(&str, usize, &str)] = &[
        ("mu*alpha +", 11, "end of input"),
        ("mu alpha", 4, "write products with `*`"),
        ("2*(s + 1", 9, "expected `)`"),
        ("a $ b", 3, "unexpected character `$`"),
        ("s^x", 3, "integer exponent"),
        ("s^1.5", 3, "integer exponent"),
        ("x/(y - y)", 2, "division by zero"),
        ("0^-1", 2, "negative power of zero"),
        ("x^1001", 3, "exponent too large"),
        ("1.2.3", 1, "malformed number `1.2.3`"),
        ("()", 2, "empty parentheses"),
        ("a)", 2, "unmatched `)`"),
        ("", 1, "empty expression"),
        ("   ", 4, "empty expression"),
        ("*x", 1, "expected a number, a name or `(`"),
    ];
    for &(text, column, reason) in cases {
        let e = parse(text).expect_err(text);
        assert_eq!(e.column, column, "{text:?}: {e}");
        assert!(e.reason.contains(reason), "{text:?}: {e}");
        assert_eq!(e.to_string(), format!("column {}: {}", e.column, e.reason));
    }
    let e = parse_poly("1/x").unwrap_err();
    assert_eq!(e.column, 1);
    assert!(e.reason.contains("not a polynomial"), "{e}");
}

#[test]
fn division_by_zero_is_an_error() {
    let x = p("x + 1");
    assert_eq!(RatFunc::new(x.clone(), Poly::zero()).err(), Some(AlgebraError::DivisionByZero));
    assert_eq!(r("x").checked_div(&RatFunc::zero()).err(), Some(AlgebraError::DivisionByZero));
    assert_eq!(r("x").checked_div(&(&r("x") - &r("x"))).err(), Some(AlgebraError::DivisionByZero));
    assert_eq!(x.div_exact(&Poly::zero()), Err(AlgebraError::DivisionByZero));
    assert_eq!(Poly::zero().div_exact(&Poly::zero()), Err(AlgebraError::DivisionByZero));
    assert_eq!(RatFunc::zero().recip().err(), Some(AlgebraError::DivisionByZero));
    assert_eq!(RatFunc::zero().pow(-2).err(), Some(AlgebraError::DivisionByZero));
    // Evaluation at a pole.
    let pole = r("1/(x - 2)");
    let at_two = pole.eval(&|_| Some(Rational::integer(2)));
    assert_eq!(at_two, Err(AlgebraError::DivisionByZero));
    assert_eq!(pole.eval_f64(&|_| Some(2.0)), Err(AlgebraError::DivisionByZero));
}

#[test]
fn inexact_division_is_an_error() {
    let e = p("x^2 + 1").div_exact(&p("x + 1")).unwrap_err();
    assert_eq!(e, AlgebraError::NotExact { dividend: "x^2 + 1".into(), divisor: "x + 1".into() });
    assert_eq!(e.to_string(), "`x^2 + 1` is not divisible by `x + 1`");
    // By a monomial, and by a polynomial whose leading term divides but which does not.
    assert!(matches!(p("x*y + x").div_exact(&p("y")), Err(AlgebraError::NotExact { .. })));
    assert!(matches!(p("x^2 + y").div_exact(&p("x + y")), Err(AlgebraError::NotExact { .. })));
    assert_eq!(p("x^2 - y^2").div_exact(&p("x + y")), Ok(p("x - y")));
    assert_eq!(p("3*x*y").div_exact(&p("3/2*x")), Ok(p("2*y")));
}

#[test]
fn shape_errors() {
    let ragged = PolyMatrix::from_rows(vec![vec![p("1"), p("2")], vec![p("3")]]);
    assert!(matches!(ragged, Err(AlgebraError::Shape(_))));
    let wide = PolyMatrix::zeros(2, 3);
    assert!(matches!(wide.det(), Err(AlgebraError::Shape(_))));
    assert!(matches!(wide.mul(&wide), Err(AlgebraError::Shape(_))));
    assert!(Hurwitz::new(&p("7"), Var::new("s")).is_err());
    assert!(Hurwitz::new(&Poly::zero(), Var::new("s")).is_err());
    assert_eq!(PolyMatrix::zeros(0, 0).det(), Ok(Poly::int(1)));
}

// ----------------------------------------------------------------- Routh array

fn numeric_routh(text: &str) -> algebra::RouthArray {
    Hurwitz::new(&p(text), Var::new("s")).unwrap().routh_array().unwrap()
}

#[test]
fn routh_zero_pivot_uses_the_extended_table() {
    // s^4 + s^3 + 2s^2 + 2s + 1: the s^2 row starts with zero but is not all zero.
    let routh = numeric_routh("s^4 + s^3 + 2*s^2 + 2*s + 1");
    assert_eq!(routh.events, vec![RouthEvent::ZeroPivot { row: 2 }]);
    let eps = RatFunc::from_poly(Poly::var(routh_epsilon()));
    let one = RatFunc::one();
    let two = RatFunc::constant(Rational::integer(2));
    let column = routh.first_column();
    assert_eq!(column.len(), 5);
    assert_eq!(column[0], one);
    assert_eq!(column[1], one);
    assert_eq!(column[2], eps);
    assert_eq!(column[3], &two - &eps.recip().unwrap());
    assert_eq!(column[4], one);
    // As eps → 0⁺ the signs are + + + − +: two sign changes, two roots in Re s > 0.
    let small = q(1, 1000);
    let signs: Vec<i32> = column.iter().map(|c| c.eval(&|_| Some(small.clone())).unwrap().signum()).collect();
    assert_eq!(signs, vec![1, 1, 1, -1, 1]);
}

#[test]
fn routh_zero_row_uses_the_auxiliary_polynomial() {
    // s^3 + s^2 + s + 1 = (s + 1)(s^2 + 1): the s^1 row vanishes; auxiliary s^2 + 1.
    let routh = numeric_routh("s^3 + s^2 + s + 1");
    let c = |n: i64| RatFunc::constant(Rational::integer(n));
    assert_eq!(routh.events, vec![RouthEvent::ZeroRow { row: 2, auxiliary: vec![c(1), c(0), c(1)] }]);
    assert_eq!(routh.first_column(), vec![c(1), c(1), c(2), c(1)]);

    // s^4 + 5s^2 + 4 = (s^2 + 1)(s^2 + 4): already the s^3 row vanishes.
    let routh = numeric_routh("s^4 + 5*s^2 + 4");
    assert_eq!(routh.events, vec![RouthEvent::ZeroRow { row: 1, auxiliary: vec![c(4), c(0), c(5), c(0), c(1)] }]);
    assert_eq!(routh.rows[1][..2], [c(4), c(10)]);
    let frac = |n, d| RatFunc::constant(q(n, d));
    assert_eq!(routh.first_column(), vec![c(1), c(4), frac(5, 2), frac(18, 5), c(4)]);
}

#[test]
fn stable_wickens_quartic_has_a_positive_routh_column() {
    let h = Hurwitz::new(&wickens_matrix().det().unwrap(), Var::new("s")).unwrap();
    let routh = h.routh_array().unwrap();
    assert!(routh.events.is_empty());
    let at = |alpha: Rational| {
        move |v: Var| {
            Some(match v.name() {
                "alpha" => alpha.clone(),
                _ => Rational::ONE,
            })
        }
    };
    // All parameters 1, alpha = 1/2: p = s^4 + 2s^3 + 3s^2 + 2s + 3/2, Δ3 = 2 > 0.
    let column: Vec<Rational> = routh.first_column().iter().map(|c| c.eval(&at(q(1, 2))).unwrap()).collect();
    assert_eq!(column, vec![q(1, 1), q(2, 1), q(2, 1), q(1, 2), q(3, 2)]);
    assert!(column.iter().all(|c| c.signum() > 0));
    let d = h.determinants().unwrap();
    assert!(d.iter().all(|d| d.eval(&at(q(1, 2))).unwrap().signum() > 0));
    // alpha = 2: Δ3 = 4 − 4·alpha < 0, two sign changes in the first column.
    let signs: Vec<i32> = routh.first_column().iter().map(|c| c.eval(&at(q(2, 1))).unwrap().signum()).collect();
    assert_eq!(signs, vec![1, 1, 1, -1, 1]);
}

// --------------------------------------------------------------------- printing

#[test]
fn latex_names_and_fractions() {
    let t = SymbolTable::new();
    assert_eq!(t.latex("mu_p"), "\\mu'");
    assert_eq!(t.latex("eps2bb"), "\\bar{\\bar{\\varepsilon}}_{2}");
    assert_eq!(t.latex("eps1"), "\\varepsilon_{1}");
    assert_eq!(t.poly(&p("mu_p*w")), "\\mu' w");
    assert_eq!(t.poly(&p("1/2*alpha - eps2bb^2")), "-{\\bar{\\bar{\\varepsilon}}_{2}}^{2} + \\frac{1}{2} \\alpha");
    assert_eq!(t.ratfunc(&r("mu_p/(j*v)")), "\\frac{\\mu'}{j v}");
    assert_eq!(t.ratfunc(&r("-1/2*eps1/v")), "\\frac{-\\frac{1}{2} \\varepsilon_{1}}{v}");
    // A compound denominator (bracketed or not, depending on the printer's style).
    let compound = t.ratfunc(&r("mu_p/(j + 1)"));
    assert!(compound.starts_with("\\frac{\\mu'}{"), "{compound}");
    assert!(compound.contains("j + 1"), "{compound}");
    let mut custom = SymbolTable::new();
    custom.insert("w", "v^{-1}");
    assert_eq!(custom.poly(&p("mu*w")), "\\mu v^{-1}");
}

#[test]
fn plain_text_printing_is_parseable() {
    for text in PRINTED_EQ12 {
        let poly = p(text);
        assert_eq!(p(&poly.to_string()), poly);
    }
    assert_eq!(p("w*(mu_p*j + mu)").to_string(), "j*mu_p*w + mu*w");
    assert_eq!(r("(mu*eps1 + mu_p)/(j + 1)").to_string(), "(eps1*mu + mu_p)/(j + 1)");
}

/// Regression: a denominator that is a single monomial with several factors
/// was once printed without parentheses (`a/(x*y)` as `a/x*y`, which the
/// parser reads as `(a/x)*y`).
#[test]
fn printed_ratfunc_with_monomial_denominator_parses_back() {
    for text in ["a/(x*y)", "(a + b)/(x^2*y)", "2*z/(x*y*t)"] {
        let value = r(text);
        let printed = value.to_string();
        assert_eq!(r(&printed), value, "{text} printed as {printed}");
    }
}

// ------------------------------------------------------ rational-function forms

/// Fails at the time of writing: `RatFunc::pow(0)` multiplies every
/// denominator exponent by zero and keeps the factors, so `(1/(x + 1))^0` is
/// stored as `1/(x + 1)^0`: equal to one by cross-multiplication, but not
/// recognised by `as_poly`, printed as `1/((x + 1)^0)` and refused by
/// `parse_poly`.
#[test]
fn ratfunc_to_the_power_zero_is_the_polynomial_one() {
    let one = r("1/(x + 1)").pow(0).unwrap();
    assert_eq!(one, RatFunc::one());
    assert_eq!(one.as_poly(), Some(&Poly::int(1)));
    assert_eq!(one.to_string(), "1");
    assert_eq!(parse_poly("(a/(x + 1))^0"), Ok(Poly::int(1)));
}

/// Fails at the time of writing: `RatFunc::scale(&0)` keeps the denominator,
/// so the result is a zero that `as_poly` does not recognise and that prints
/// as `0/(x + 1)`.
#[test]
fn ratfunc_scaled_by_zero_is_the_polynomial_zero() {
    let zero = r("1/(x + 1)").scale(&Rational::ZERO);
    assert!(zero.is_zero());
    assert_eq!(zero.as_poly(), Some(&Poly::zero()));
    assert_eq!(zero.to_string(), "0");
}

#[test]
fn ratfunc_cancels_known_factors() {
    assert_eq!(r("(x^2 - y^2)/(x - y)").as_poly(), Some(&p("x + y")));
    assert_eq!(r("x/(x*y)").to_string(), "1/y");
    let sum = &r("1/(x - y)") + &r("1/(y - x)");
    assert_eq!(sum.as_poly(), Some(&Poly::zero()));
    let product = &r("(x + 1)/(y - 1)") * &r("(y - 1)/(x + 1)");
    assert_eq!(product.as_poly(), Some(&Poly::int(1)));
}

/// Fails at the time of writing: `RatFunc::new` keeps the denominator factors
/// in the order `factor_denominator` produces them (monomial variables in
/// handle order, i.e. order of first use, then the rest) and never sorts them
/// (only `merge_factors` does), so the printed text depends on the order in
/// which variables were first used, and differs from the same value built by
/// the parser (which goes through `checked_div`, hence `merge_factors`).
#[test]
fn ratfunc_denominator_prints_independently_of_interning_order() {
    // Names used nowhere else, interned in reverse alphabetical order.
    let late = Var::new("order_zz");
    let early = Var::new("order_aa");
    let den = &Poly::var(early) * &Poly::var(late);
    let built = RatFunc::new(Poly::int(1), den).unwrap();
    let parsed = r("1/(order_aa*order_zz)");
    assert_eq!(built, parsed);
    assert_eq!(parsed.to_string(), "1/(order_aa*order_zz)");
    assert_eq!(built.to_string(), parsed.to_string());
    let t = SymbolTable::new();
    assert_eq!(t.ratfunc(&built), t.ratfunc(&parsed));
}
