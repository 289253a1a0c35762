//! Property tests of the exact algebra: ring laws, substitution, exact
//! division, derivatives, determinants, printing and parsing, and rational
//! functions against pointwise evaluation.
//!
//! Every property runs with a fixed ChaCha seed and no failure persistence, so
//! a run is reproducible: the same cases are generated on every machine.

use algebra::{AlgebraError, Matrix, Monomial, Poly, PolyMatrix, RatFunc, Rational, Var, parse, parse_poly};
use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, RngSeed};
use std::collections::HashMap;
use std::sync::OnceLock;

/// A deterministic configuration with `cases` cases.
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x5241_494C_5354_4142), // "RAILSTAB"
        failure_persistence: None,
        max_shrink_iters: 2048,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------- strategies

const NAMES: [&str; 4] = ["x", "y", "z", "t"];

fn vars() -> [Var; 4] {
    NAMES.map(Var::new)
}

/// A small rational `n/d` with `|n| ≤ 6`, `1 ≤ d ≤ 4`.
fn small_rational() -> impl Strategy<Value = Rational> {
    (-6i64..=6, 1i64..=4).prop_map(|(n, d)| Rational::new(n, d).unwrap())
}

fn nonzero_rational() -> impl Strategy<Value = Rational> {
    (prop_oneof![-6i64..=-1, 1i64..=6], 1i64..=4).prop_map(|(n, d)| Rational::new(n, d).unwrap())
}

/// Exponent vectors of the abstract form `[e_x, e_y, e_z, e_t]`.
type Shape = Vec<([u32; 4], Rational)>;

/// Abstract terms over the first `nvars` variables with exponents `≤ max_exp`.
fn shape(nvars: usize, max_exp: u32, max_terms: usize) -> impl Strategy<Value = Shape> {
    prop::collection::vec(
        (
            prop::collection::vec(0..=max_exp, nvars).prop_map(move |v| {
                let mut e = [0; 4];
                e[..nvars].copy_from_slice(&v);
                e
            }),
            nonzero_rational(),
        ),
        0..=max_terms,
    )
}

fn monomial_of(vars: &[Var; 4], e: &[u32; 4]) -> Monomial {
    let factors: Vec<(Var, u32)> = vars.iter().copied().zip(e.iter().copied()).collect();
    Monomial::from_factors(&factors)
}

fn build(vars: &[Var; 4], s: &Shape) -> Poly {
    Poly::from_terms(s.iter().map(|(e, c)| (monomial_of(vars, e), c.clone())))
}

/// A random polynomial in `x, y, z, t`: up to 5 terms, exponents up to 2.
fn poly() -> impl Strategy<Value = Poly> {
    shape(4, 2, 5).prop_map(|s| build(&vars(), &s))
}

/// A smaller polynomial in `x, y, z` (used where products pile up).
fn small_poly() -> impl Strategy<Value = Poly> {
    shape(3, 2, 3).prop_map(|s| build(&vars(), &s))
}

fn nonzero_poly() -> impl Strategy<Value = Poly> {
    poly().prop_filter("non-zero", |p| !p.is_zero())
}

/// A matrix entry: zero with probability about 2/5, else 1–2 terms in `x, y, z`
/// with exponents at most one.
fn entry() -> impl Strategy<Value = Poly> {
    prop_oneof![
        2 => Just(Poly::zero()),
        3 => shape(3, 1, 2).prop_map(|s| build(&vars(), &s)),
    ]
}

fn square(n: usize) -> impl Strategy<Value = PolyMatrix> {
    prop::collection::vec(prop::collection::vec(entry(), n), n).prop_map(|rows| Matrix::from_rows(rows).unwrap())
}

fn square_pair() -> impl Strategy<Value = (PolyMatrix, PolyMatrix)> {
    (1usize..=4).prop_flat_map(|n| (square(n), square(n)))
}

/// A point: a rational value for each of `x, y, z, t`.
fn point() -> impl Strategy<Value = [Rational; 4]> {
    [small_rational(), small_rational(), small_rational(), small_rational()]
}

fn eval(p: &Poly, at: &[Rational; 4]) -> Rational {
    let vs = vars();
    p.eval(&|v| vs.iter().position(|&u| u == v).map(|i| at[i].clone())).unwrap()
}

fn eval_rf(r: &RatFunc, at: &[Rational; 4]) -> Result<Rational, AlgebraError> {
    let vs = vars();
    r.eval(&|v| vs.iter().position(|&u| u == v).map(|i| at[i].clone()))
}

/// A rational function whose denominator is non-zero at `at`.
fn ratfunc() -> impl Strategy<Value = RatFunc> {
    (small_poly(), small_poly().prop_filter("non-zero", |p| !p.is_zero()))
        .prop_map(|(n, d)| RatFunc::new(n, d).unwrap())
}

/// A rational function whose denominator is a product of one to three
/// factors from a short list, with repeats, so that sums and quotients meet
/// common, repeated and cancelling factors.
fn factored_ratfunc() -> impl Strategy<Value = RatFunc> {
    const FACTORS: [&str; 7] = ["x", "y", "x - y", "y - x", "y + 1", "2*x + 3*z", "x*z - 1"];
    (small_poly(), prop::collection::vec((0usize..FACTORS.len(), 1u32..=2), 1..=3), any::<bool>()).prop_map(
        |(n, fs, share)| {
            let den = fs.iter().fold(Poly::int(1), |acc, &(i, e)| &acc * &parse_poly(FACTORS[i]).unwrap().pow(e));
            // Sometimes let the numerator share the first factor.
            let num = if share { &n * &parse_poly(FACTORS[fs[0].0]).unwrap() } else { n };
            RatFunc::new(num, den).unwrap()
        },
    )
}

fn any_ratfunc() -> impl Strategy<Value = RatFunc> {
    prop_oneof![ratfunc(), factored_ratfunc()]
}

/// A rational `i64 / i64` over the whole range, to exercise the overflow path.
fn wide_rational() -> impl Strategy<Value = Rational> {
    prop_oneof![(any::<i64>(), 1i64..=i64::MAX), (-1000i64..=1000, 1i64..=1000), (any::<i64>(), Just(1i64)),]
        .prop_map(|(n, d)| Rational::new(n, d).unwrap())
}

// ----------------------------------------------------------------- rationals

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn rational_arithmetic_matches_big_rationals(a in wide_rational(), b in wide_rational()) {
        let (x, y) = (a.to_big(), b.to_big());
        prop_assert_eq!((&a + &b).to_big(), &x + &y);
        prop_assert_eq!((&a - &b).to_big(), &x - &y);
        prop_assert_eq!((&a * &b).to_big(), &x * &y);
        prop_assert_eq!((-&a).to_big(), -x.clone());
        if !b.is_zero() {
            prop_assert_eq!(a.checked_div(&b).unwrap().to_big(), &x / &y);
        }
        prop_assert_eq!(a.cmp(&b), x.cmp(&y));
        // Canonical form: the result equals the canonicalised reference.
        prop_assert_eq!(&a * &b, Rational::from_big(&x * &y));
        prop_assert_eq!(&a + &b, Rational::from_big(&x + &y));
        let text = (&a * &b).to_string();
        let back = parse_poly(&text).unwrap().as_constant().unwrap();
        prop_assert_eq!(back, &a * &b);
    }
}

// ----------------------------------------------------------------- ring laws

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn addition_is_a_commutative_group(a in poly(), b in poly(), c in poly()) {
        prop_assert_eq!(&a + &b, &b + &a);
        prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        prop_assert_eq!(&a + &Poly::zero(), a.clone());
        prop_assert_eq!(&a + &(-&a), Poly::zero());
        prop_assert_eq!(&a - &b, &a + &(-&b));
        prop_assert_eq!(&a - &a, Poly::zero());
    }

    #[test]
    fn multiplication_is_commutative_associative_and_distributes(
        a in poly(), b in poly(), c in poly()
    ) {
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
        prop_assert_eq!(&(&a + &b) * &c, &(&a * &c) + &(&b * &c));
        prop_assert_eq!(&a * &Poly::int(1), a.clone());
        prop_assert_eq!(&a * &Poly::zero(), Poly::zero());
        prop_assert_eq!(a.pow(3), &(&a * &a) * &a);
        prop_assert_eq!(a.pow(0), Poly::int(1));
    }

    #[test]
    fn large_products_agree_with_term_by_term_sums(a in shape(3, 3, 40), b in shape(3, 3, 40)) {
        // More than 32 terms on each side takes the hash-map branch of `Mul`.
        let vs = vars();
        let (p, q) = (build(&vs, &a), build(&vs, &b));
        let by_terms = p
            .terms()
            .iter()
            .fold(Poly::zero(), |acc, (m, c)| &acc + &q.mul_term(m, c));
        prop_assert_eq!(&p * &q, by_terms);
    }

    #[test]
    fn evaluation_is_a_ring_homomorphism(a in poly(), b in poly(), at in point()) {
        prop_assert_eq!(eval(&(&a + &b), &at), &eval(&a, &at) + &eval(&b, &at));
        prop_assert_eq!(eval(&(&a * &b), &at), &eval(&a, &at) * &eval(&b, &at));
        prop_assert_eq!(eval(&(-&a), &at), -eval(&a, &at));
    }
}

// -------------------------------------------------------------- substitution

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn substitution_commutes_with_evaluation(
        p in poly(), q in small_poly(), which in 0usize..4, at in point()
    ) {
        let vs = vars();
        let x = vs[which];
        let substituted = p.substitute(x, &q);
        prop_assert!(!substituted.contains(x) || q.contains(x));
        let mut bound = at.clone();
        bound[which] = eval(&q, &at);
        prop_assert_eq!(eval(&substituted, &at), eval(&p, &bound));
    }

    #[test]
    fn simultaneous_substitution_commutes_with_evaluation(
        p in poly(), q in small_poly(), r in small_poly(), at in point()
    ) {
        let vs = vars();
        // x ↦ q, y ↦ r at once (q and r may themselves contain x and y).
        let values: HashMap<Var, Poly> = [(vs[0], q.clone()), (vs[1], r.clone())].into();
        let substituted = p.substitute_all(&values);
        let mut bound = at.clone();
        bound[0] = eval(&q, &at);
        bound[1] = eval(&r, &at);
        prop_assert_eq!(eval(&substituted, &at), eval(&p, &bound));
    }

    #[test]
    fn partial_evaluation_then_evaluation_is_evaluation(p in poly(), at in point()) {
        let vs = vars();
        let (x, z) = (vs[0], vs[2]);
        let partial = p.partial_eval(&|v| {
            if v == x { Some(at[0].clone()) } else if v == z { Some(at[2].clone()) } else { None }
        });
        prop_assert!(!partial.contains(x) && !partial.contains(z));
        prop_assert_eq!(eval(&partial, &at), eval(&p, &at));
    }

    #[test]
    fn ratfunc_substitution_commutes_with_evaluation(
        p in any_ratfunc(), q in any_ratfunc(), which in 0usize..3, at in point()
    ) {
        let x = vars()[which];
        let Ok(qv) = eval_rf(&q, &at) else { return Ok(()) };
        let mut bound = at.clone();
        bound[which] = qv;
        // Skip points where the denominator of `p` vanishes after binding.
        let Ok(expected) = eval_rf(&p, &bound) else { return Ok(()) };
        let substituted = p.substitute(x, &q).unwrap();
        prop_assert_eq!(eval_rf(&substituted, &at).unwrap(), expected);
    }

    #[test]
    fn coefficients_in_a_variable_rebuild_the_polynomial(p in poly(), which in 0usize..4) {
        let x = vars()[which];
        let cs = p.coefficients_in(x);
        prop_assert_eq!(cs.len(), p.degree_in(x).map_or(0, |d| d as usize + 1));
        let mut rebuilt = Poly::zero();
        for (k, c) in cs.iter().enumerate() {
            prop_assert_eq!(c, &p.coefficient(x, k as u32));
            prop_assert!(!c.contains(x));
            rebuilt = &rebuilt + &(c * &Poly::var(x).pow(k as u32));
        }
        prop_assert_eq!(rebuilt, p);
    }
}

// ------------------------------------------------------------ exact division

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn exact_division_undoes_multiplication(p in poly(), q in nonzero_poly()) {
        let product = &p * &q;
        prop_assert_eq!(product.div_exact(&q), Ok(p.clone()));
        if !p.is_zero() {
            prop_assert_eq!(product.div_exact(&p), Ok(q.clone()));
        }
    }

    #[test]
    fn exact_division_by_a_monomial(p in poly(), e in prop::array::uniform4(0u32..=2), c in nonzero_rational()) {
        let m = Poly::term(monomial_of(&vars(), &e), c);
        prop_assert_eq!((&p * &m).div_exact(&m), Ok(p));
    }

    #[test]
    fn division_with_a_remainder_is_not_exact(
        p in poly(), q in nonzero_poly(), c in nonzero_rational()
    ) {
        prop_assume!(q.as_constant().is_none());
        // q ∤ p·q + c, since q would then divide the non-zero constant c.
        let dividend = &(&p * &q) + &Poly::constant(c);
        let is_not_exact = matches!(dividend.div_exact(&q), Err(AlgebraError::NotExact { .. }));
        prop_assert!(is_not_exact);
    }

    #[test]
    fn division_by_zero_is_refused(p in poly()) {
        prop_assert_eq!(p.div_exact(&Poly::zero()), Err(AlgebraError::DivisionByZero));
    }
}

// ---------------------------------------------------------------- derivative

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn derivative_is_linear_and_obeys_the_product_rule(
        p in poly(), q in poly(), which in 0usize..4
    ) {
        let x = vars()[which];
        prop_assert_eq!(
            (&p + &q).derivative(x),
            &p.derivative(x) + &q.derivative(x)
        );
        prop_assert_eq!(
            (&p * &q).derivative(x),
            &(&p.derivative(x) * &q) + &(&p * &q.derivative(x))
        );
        prop_assert_eq!(
            p.pow(2).derivative(x),
            &(&Poly::int(2) * &p) * &p.derivative(x)
        );
    }

    #[test]
    fn derivative_of_a_ratfunc_obeys_the_quotient_rule(p in small_poly(), q in nonzero_poly(), which in 0usize..3) {
        let x = vars()[which];
        let r = RatFunc::new(p.clone(), q.clone()).unwrap();
        // (p/q)' · q² = p'q − pq'
        let lhs = &r.derivative(x) * &RatFunc::from_poly(q.pow(2));
        let rhs = RatFunc::from_poly(&(&p.derivative(x) * &q) - &(&p * &q.derivative(x)));
        prop_assert_eq!(lhs, rhs);
    }
}

// -------------------------------------------------------------- determinants

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn three_determinant_algorithms_agree(m in (1usize..=4).prop_flat_map(square)) {
        let minors = m.det_minors().unwrap();
        prop_assert_eq!(&m.det_berkowitz().unwrap(), &minors);
        prop_assert_eq!(&m.det_bareiss().unwrap(), &minors);
        prop_assert_eq!(&m.det().unwrap(), &minors);
        prop_assert_eq!(&m.transpose().det_minors().unwrap(), &minors);
    }

    #[test]
    fn determinant_is_multiplicative((a, b) in square_pair()) {
        let ab = a.mul(&b).unwrap();
        let (da, db) = (a.det().unwrap(), b.det().unwrap());
        let product = &da * &db;
        prop_assert_eq!(&ab.det_minors().unwrap(), &product);
        prop_assert_eq!(&ab.det_berkowitz().unwrap(), &product);
    }

    #[test]
    fn larger_matrices_take_either_branch_of_det_and_agree(
        m in (5usize..=7).prop_flat_map(|n| {
            let cell = prop_oneof![
                3 => Just(Poly::zero()),
                2 => (-3i64..=3).prop_map(Poly::int),
                2 => (0usize..3).prop_map(|k| Poly::var(vars()[k])),
            ];
            prop::collection::vec(prop::collection::vec(cell, n), n)
                .prop_map(|rows| Matrix::from_rows(rows).unwrap())
        })
    ) {
        // det() uses minors when density ≤ 1/2 and Berkowitz otherwise.
        let d = m.det().unwrap();
        prop_assert_eq!(&m.det_minors().unwrap(), &d);
        prop_assert_eq!(&m.det_berkowitz().unwrap(), &d);
        prop_assert_eq!(&m.det_bareiss().unwrap(), &d);
    }

    #[test]
    fn rational_and_ratfunc_matrices_agree_with_polynomial_ones(
        m in (1usize..=4).prop_flat_map(square), at in point()
    ) {
        let d = m.det().unwrap();
        // Over Q: evaluate the entries first.
        let numeric = m.map(|p| eval(p, &at));
        let dq = eval(&d, &at);
        prop_assert_eq!(&numeric.det_minors().unwrap(), &dq);
        prop_assert_eq!(&numeric.det_berkowitz().unwrap(), &dq);
        prop_assert_eq!(&numeric.det_bareiss().unwrap(), &dq);
        // Over Q(x, y, z): the same determinant.
        let rf = m.map(|p| RatFunc::from_poly(p.clone()));
        let dr = RatFunc::from_poly(d.clone());
        prop_assert_eq!(&rf.det_bareiss().unwrap(), &dr);
        prop_assert_eq!(&rf.det_berkowitz().unwrap(), &dr);
    }
}

// ------------------------------------------------------ printing and parsing

/// Two sets of variables whose names sort alike but whose handles were
/// interned in opposite orders: `fwd_a < fwd_b < …` by handle as by name,
/// `rev_d < rev_c < …` by handle, the reverse of the name order.
fn opposite_sets() -> &'static ([Var; 4], [Var; 4]) {
    static SETS: OnceLock<([Var; 4], [Var; 4])> = OnceLock::new();
    SETS.get_or_init(|| {
        let fwd = ["fwd_a", "fwd_b", "fwd_c", "fwd_d"].map(Var::new);
        let mut rev = [Var::new("rev_d"); 4];
        for (k, name) in ["rev_d", "rev_c", "rev_b", "rev_a"].iter().enumerate() {
            rev[3 - k] = Var::new(name);
        }
        (fwd, rev)
    })
}

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn printed_polynomials_parse_back(p in poly()) {
        let text = p.to_string();
        prop_assert_eq!(parse_poly(&text), Ok(p.clone()), "text {}", text);
        // The rational-function parser reads the same text to the same value.
        let as_ratfunc = parse(&text).unwrap();
        prop_assert_eq!(as_ratfunc.as_poly(), Some(&p));
    }

    #[test]
    fn printed_polynomials_with_wide_coefficients_parse_back(
        s in prop::collection::vec((prop::array::uniform4(0u32..=3), wide_rational()), 0..=6)
    ) {
        let p = build(&vars(), &s);
        let text = p.to_string();
        prop_assert_eq!(parse_poly(&text), Ok(p.clone()), "text {}", text);
    }

    /// Includes denominators that are a bare product of variables, which an
    /// earlier printer wrote without parentheses (`a/(x*y)` as `a/x*y`).
    #[test]
    fn printed_ratfuncs_parse_back(r in any_ratfunc()) {
        let text = r.to_string();
        let back = parse(&text).unwrap();
        prop_assert_eq!(&back, &r, "text {}", text);
    }

    #[test]
    fn printing_does_not_depend_on_construction_or_interning_order(
        s in shape(4, 2, 6),
        d in shape(4, 1, 3).prop_filter("non-zero", |d| !d.is_empty()),
        rotate in 0usize..6,
    ) {
        let (fwd, rev) = opposite_sets();
        let p = build(fwd, &s);
        // Same terms, added one at a time in a rotated, reversed order.
        let mut shuffled = s.clone();
        shuffled.reverse();
        if !shuffled.is_empty() {
            let k = rotate % shuffled.len();
            shuffled.rotate_left(k);
        }
        let q = shuffled.iter().fold(Poly::zero(), |acc, (e, c)| {
            &acc + &Poly::term(monomial_of(fwd, e), c.clone())
        });
        prop_assert_eq!(&p, &q);
        prop_assert_eq!(p.to_string(), q.to_string());
        // The same polynomial over variables interned in the opposite order:
        // the canonical term lists differ, the printed text must not.
        let r = build(rev, &s);
        prop_assert_eq!(r.to_string().replace("rev_", "fwd_"), p.to_string());
        let latex = algebra::SymbolTable::new();
        prop_assert_eq!(latex.poly(&r).replace("rev", "fwd"), latex.poly(&p));
        // Rational functions too: the denominator's normal form (sign, factor
        // order) must not depend on the handle order either.
        let (df, dr) = (build(fwd, &d), build(rev, &d));
        prop_assume!(!df.is_zero());
        let rf = RatFunc::new(p.clone(), df).unwrap();
        let rr = RatFunc::new(r.clone(), dr).unwrap();
        prop_assert_eq!(rr.to_string().replace("rev_", "fwd_"), rf.to_string());
        prop_assert_eq!(latex.ratfunc(&rr).replace("rev", "fwd"), latex.ratfunc(&rf));
    }
}

// --------------------------------------------------------- rational functions

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn ratfunc_arithmetic_agrees_with_evaluation(a in any_ratfunc(), b in any_ratfunc(), at in point()) {
        let (Ok(x), Ok(y)) = (eval_rf(&a, &at), eval_rf(&b, &at)) else {
            return Ok(()); // a denominator vanishes at this point
        };
        prop_assert_eq!(eval_rf(&(&a + &b), &at).unwrap(), &x + &y);
        prop_assert_eq!(eval_rf(&(&a - &b), &at).unwrap(), &x - &y);
        prop_assert_eq!(eval_rf(&(&a * &b), &at).unwrap(), &x * &y);
        prop_assert_eq!(eval_rf(&(-&a), &at).unwrap(), -x.clone());
        prop_assert_eq!(eval_rf(&a.pow(2).unwrap(), &at).unwrap(), &x * &x);
        if !y.is_zero() {
            prop_assert_eq!(eval_rf(&a.checked_div(&b).unwrap(), &at).unwrap(), x.checked_div(&y).unwrap());
            prop_assert_eq!(eval_rf(&b.recip().unwrap(), &at).unwrap(), y.recip().unwrap());
            prop_assert_eq!(eval_rf(&b.pow(-1).unwrap(), &at).unwrap(), y.recip().unwrap());
        }
    }

    #[test]
    fn ratfunc_field_laws(a in any_ratfunc(), b in any_ratfunc(), c in any_ratfunc()) {
        prop_assert_eq!(&a + &b, &b + &a);
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
        prop_assert_eq!(&a - &a, RatFunc::zero());
        if !a.is_zero() {
            prop_assert_eq!(&a * &a.recip().unwrap(), RatFunc::one());
            prop_assert_eq!(&(&b * &a).checked_div(&a).unwrap(), &b);
        }
        prop_assert_eq!(a.checked_div(&RatFunc::zero()).err(), Some(AlgebraError::DivisionByZero));
    }

    #[test]
    fn ratfunc_keeps_its_normal_form(n in small_poly(), d in nonzero_poly()) {
        let r = RatFunc::new(n, d).unwrap();
        let den = r.denom();
        prop_assert!(!den.is_zero());
        prop_assert_eq!(den.content(), Rational::ONE);
        prop_assert!(r.numer().is_zero() || r.numer().monomial_gcd().gcd(&den.monomial_gcd()).is_one());
    }
}

// ------------------------------------------------------------------ stability

proptest! {
    #![proptest_config(config(1000))]

    /// For a numeric polynomial with positive leading coefficient and no
    /// special cases, the Routh first column is `Δ₁, Δ₂/Δ₁, …, Δₙ/Δₙ₋₁`
    /// after `pₙ`: both tests decide stability alike.
    #[test]
    fn routh_first_column_is_the_ratio_of_hurwitz_minors(
        coefficients in (2usize..=6).prop_flat_map(|n| {
            (prop::collection::vec(small_rational(), n), nonzero_rational())
                .prop_map(|(mut c, lead)| { c.push(lead.abs()); c })
        })
    ) {
        let h = algebra::Hurwitz::from_coefficients(
            coefficients.iter().cloned().map(Poly::constant).collect(),
        ).unwrap();
        let routh = h.routh_array().unwrap();
        prop_assume!(routh.events.is_empty());
        let deltas = h.determinants().unwrap();
        let column = routh.first_column();
        prop_assert_eq!(column.len(), h.degree() + 1);
        prop_assert_eq!(&column[0], &RatFunc::from_poly(h.p(h.degree())));
        let mut previous = Poly::int(1);
        for (k, delta) in deltas.iter().enumerate() {
            prop_assert!(!previous.is_zero());
            let ratio = RatFunc::new(delta.clone(), previous.clone()).unwrap();
            prop_assert_eq!(&column[k + 1], &ratio, "row {}", k + 1);
            previous = delta.clone();
        }
        let hurwitz_stable = deltas.iter().all(|d| d.as_constant().unwrap().signum() > 0);
        let routh_stable = column
            .iter()
            .all(|c| c.as_poly().and_then(Poly::as_constant).unwrap().signum() > 0);
        prop_assert_eq!(hurwitz_stable, routh_stable);
    }
}
