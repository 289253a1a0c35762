//! Sparse multivariate polynomials with exact rational coefficients.
//!
//! A [`Poly`] is a list of terms sorted by a graded-lexicographic order on
//! monomials (variables compared by handle), with no zero coefficients and
//! no repeated monomials. That is the canonical form: two equal polynomials
//! have identical term lists, so `==` is structural.

use crate::rational::Rational;
use crate::var::Var;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// A product of variables with positive exponents, e.g. `mu^2*alpha`.
#[derive(Clone, PartialEq, Eq, Hash, Debug, Default)]
pub struct Monomial {
    /// `(variable, exponent)` pairs, sorted by variable, exponents > 0.
    factors: Vec<(Var, u32)>,
    degree: u32,
}

impl Monomial {
    /// The empty monomial, `1`.
    pub fn one() -> Monomial {
        Monomial::default()
    }

    /// `var^exponent`.
    pub fn power(var: Var, exponent: u32) -> Monomial {
        if exponent == 0 {
            return Monomial::one();
        }
        Monomial { factors: vec![(var, exponent)], degree: exponent }
    }

    /// Builds a monomial from any list of factors (repeats are multiplied).
    pub fn from_factors(factors: &[(Var, u32)]) -> Monomial {
        factors.iter().fold(Monomial::one(), |m, &(v, e)| m.mul(&Monomial::power(v, e)))
    }

    /// `(variable, exponent)` pairs in handle order.
    pub fn factors(&self) -> &[(Var, u32)] {
        &self.factors
    }

    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.degree
    }

    /// Exponent of `var`.
    pub fn exponent(&self, var: Var) -> u32 {
        self.factors.binary_search_by(|(v, _)| v.cmp(&var)).map(|i| self.factors[i].1).unwrap_or(0)
    }

    /// True for the monomial `1`.
    pub fn is_one(&self) -> bool {
        self.factors.is_empty()
    }

    /// Product of two monomials.
    pub fn mul(&self, other: &Monomial) -> Monomial {
        if other.is_one() {
            return self.clone();
        }
        if self.is_one() {
            return other.clone();
        }
        let mut factors = Vec::with_capacity(self.factors.len() + other.factors.len());
        let (mut i, mut j) = (0, 0);
        while i < self.factors.len() && j < other.factors.len() {
            let (a, b) = (self.factors[i], other.factors[j]);
            match a.0.cmp(&b.0) {
                Ordering::Less => {
                    factors.push(a);
                    i += 1;
                }
                Ordering::Greater => {
                    factors.push(b);
                    j += 1;
                }
                Ordering::Equal => {
                    factors.push((a.0, a.1 + b.1));
                    i += 1;
                    j += 1;
                }
            }
        }
        factors.extend_from_slice(&self.factors[i..]);
        factors.extend_from_slice(&other.factors[j..]);
        Monomial { factors, degree: self.degree + other.degree }
    }

    /// `self / other` when `other` divides `self`.
    pub fn div(&self, other: &Monomial) -> Option<Monomial> {
        let mut factors = Vec::with_capacity(self.factors.len());
        let mut j = 0;
        for &(v, e) in &self.factors {
            if j < other.factors.len() && other.factors[j].0 < v {
                return None;
            }
            if j < other.factors.len() && other.factors[j].0 == v {
                let d = other.factors[j].1;
                j += 1;
                match e.cmp(&d) {
                    Ordering::Less => return None,
                    Ordering::Equal => continue,
                    Ordering::Greater => factors.push((v, e - d)),
                }
            } else {
                factors.push((v, e));
            }
        }
        if j < other.factors.len() {
            return None;
        }
        Some(Monomial { factors, degree: self.degree - other.degree })
    }

    /// Greatest common divisor of two monomials.
    pub fn gcd(&self, other: &Monomial) -> Monomial {
        let factors: Vec<(Var, u32)> = self
            .factors
            .iter()
            .filter_map(|&(v, e)| {
                let f = other.exponent(v);
                (f > 0).then(|| (v, e.min(f)))
            })
            .collect();
        let degree = factors.iter().map(|f| f.1).sum();
        Monomial { factors, degree }
    }

    /// The monomial without `var`, and the exponent `var` had.
    pub fn split_off(&self, var: Var) -> (Monomial, u32) {
        let e = self.exponent(var);
        if e == 0 {
            return (self.clone(), 0);
        }
        let factors: Vec<(Var, u32)> = self.factors.iter().copied().filter(|f| f.0 != var).collect();
        (Monomial { factors, degree: self.degree - e }, e)
    }

    /// Factors sorted by variable name: the order used for printing.
    pub fn factors_by_name(&self) -> Vec<(Var, u32)> {
        let mut f = self.factors.clone();
        f.sort_by(|a, b| a.0.name().cmp(b.0.name()));
        f
    }
}

impl PartialOrd for Monomial {
    fn partial_cmp(&self, other: &Monomial) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Monomial {
    /// Graded lexicographic order: total degree first, then the exponent of
    /// the first variable (by handle) where the two differ.
    fn cmp(&self, other: &Monomial) -> Ordering {
        self.degree.cmp(&other.degree).then_with(|| {
            for (a, b) in self.factors.iter().zip(&other.factors) {
                if a.0 != b.0 {
                    // The one holding the smaller variable is the larger monomial.
                    return b.0.cmp(&a.0);
                }
                if a.1 != b.1 {
                    return a.1.cmp(&b.1);
                }
            }
            self.factors.len().cmp(&other.factors.len())
        })
    }
}

/// One term: a monomial and its non-zero coefficient.
pub type Term = (Monomial, Rational);

/// A multivariate polynomial with rational coefficients in canonical form.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct Poly {
    /// Terms in strictly decreasing monomial order, coefficients non-zero.
    terms: Vec<Term>,
}

/// Errors of polynomial and rational-function arithmetic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AlgebraError {
    /// Division by a polynomial that is identically zero.
    DivisionByZero,
    /// An exact division was asked for but the divisor does not divide.
    NotExact {
        /// The dividend, as text.
        dividend: String,
        /// The divisor, as text.
        divisor: String,
    },
    /// Evaluation met a variable with no value.
    Unbound(String),
    /// A negative power of something that is not invertible here.
    NegativePower(String),
    /// The polynomial is not of the required form.
    Shape(String),
}

impl fmt::Display for AlgebraError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AlgebraError::DivisionByZero => {
                write!(f, "division by a polynomial that is identically zero")
            }
            AlgebraError::NotExact { dividend, divisor } => {
                let short = |s: &str| {
                    if s.len() > 80 { format!("{}…", &s[..80]) } else { s.to_owned() }
                };
                write!(f, "`{}` is not divisible by `{}`", short(dividend), short(divisor))
            }
            AlgebraError::Unbound(v) => write!(f, "variable `{v}` has no value"),
            AlgebraError::NegativePower(what) => write!(f, "negative power of {what}"),
            AlgebraError::Shape(what) => f.write_str(what),
        }
    }
}

impl std::error::Error for AlgebraError {}

fn merge(a: Vec<Term>, b: Vec<Term>) -> Vec<Term> {
    if a.is_empty() {
        return b;
    }
    if b.is_empty() {
        return a;
    }
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut rest_a, mut rest_b) = (a.into_iter(), b.into_iter());
    let (mut x, mut y) = (rest_a.next(), rest_b.next());
    loop {
        match (x.take(), y.take()) {
            (Some(p), Some(q)) => match p.0.cmp(&q.0) {
                Ordering::Greater => {
                    out.push(p);
                    x = rest_a.next();
                    y = Some(q);
                }
                Ordering::Less => {
                    out.push(q);
                    x = Some(p);
                    y = rest_b.next();
                }
                Ordering::Equal => {
                    let sum = &p.1 + &q.1;
                    if !sum.is_zero() {
                        out.push((p.0, sum));
                    }
                    x = rest_a.next();
                    y = rest_b.next();
                }
            },
            (Some(p), None) => {
                out.push(p);
                out.extend(rest_a);
                break;
            }
            (None, Some(q)) => {
                out.push(q);
                out.extend(rest_b);
                break;
            }
            (None, None) => break,
        }
    }
    out
}

/// Sums many sorted term lists by a balanced tree of merges.
fn merge_all(mut parts: Vec<Vec<Term>>) -> Vec<Term> {
    while parts.len() > 1 {
        let mut next = Vec::with_capacity(parts.len().div_ceil(2));
        let mut it = parts.into_iter();
        while let Some(a) = it.next() {
            match it.next() {
                Some(b) => next.push(merge(a, b)),
                None => next.push(a),
            }
        }
        parts = next;
    }
    parts.pop().unwrap_or_default()
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { terms: Vec::new() }
    }

    /// The constant `c`.
    pub fn constant(c: Rational) -> Poly {
        if c.is_zero() { Poly::zero() } else { Poly { terms: vec![(Monomial::one(), c)] } }
    }

    /// The integer constant `n`.
    pub fn int(n: i64) -> Poly {
        Poly::constant(Rational::integer(n))
    }

    /// The polynomial `var`.
    pub fn var(var: Var) -> Poly {
        Poly { terms: vec![(Monomial::power(var, 1), Rational::ONE)] }
    }

    /// The polynomial named `name` (see [`Var::new`]).
    pub fn symbol(name: &str) -> Poly {
        Poly::var(Var::new(name))
    }

    /// `c * m`.
    pub fn term(m: Monomial, c: Rational) -> Poly {
        if c.is_zero() { Poly::zero() } else { Poly { terms: vec![(m, c)] } }
    }

    /// Sum of arbitrary terms (merged and put in canonical form).
    pub fn from_terms(terms: impl IntoIterator<Item = Term>) -> Poly {
        let mut map: HashMap<Monomial, Rational> = HashMap::new();
        for (m, c) in terms {
            let e = map.entry(m).or_insert(Rational::ZERO);
            *e = &*e + &c;
        }
        let mut terms: Vec<Term> = map.into_iter().filter(|(_, c)| !c.is_zero()).collect();
        terms.sort_by(|a, b| b.0.cmp(&a.0));
        Poly { terms }
    }

    /// The terms, in decreasing monomial order.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// True for the zero polynomial (no terms).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value if the polynomial is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::ZERO),
            [(m, c)] if m.is_one() => Some(c.clone()),
            _ => None,
        }
    }

    /// The leading term (largest monomial), if any.
    pub fn leading_term(&self) -> Option<&Term> {
        self.terms.first()
    }

    /// Total degree (`None` for zero).
    pub fn total_degree(&self) -> Option<u32> {
        self.terms.iter().map(|t| t.0.degree()).max()
    }

    /// Multiplies every coefficient by `c`.
    pub fn scale(&self, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly { terms: self.terms.iter().map(|(m, d)| (m.clone(), d * c)).collect() }
    }

    /// Multiplies by `c * m` (order is preserved: the monomial order is multiplicative).
    pub fn mul_term(&self, m: &Monomial, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly { terms: self.terms.iter().map(|(n, d)| (n.mul(m), d * c)).collect() }
    }

    /// `self^e`.
    pub fn pow(&self, e: u32) -> Poly {
        let mut result = Poly::int(1);
        let mut square = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                result = &result * &square;
            }
            e >>= 1;
            if e > 0 {
                square = &square * &square;
            }
        }
        result
    }

    /// Exact quotient `self / divisor`, or an error when the division leaves a remainder.
    pub fn div_exact(&self, divisor: &Poly) -> Result<Poly, AlgebraError> {
        let (lm, lc) = divisor.leading_term().ok_or(AlgebraError::DivisionByZero)?;
        if let Some(c) = divisor.as_constant() {
            let inv = c.recip().ok_or(AlgebraError::DivisionByZero)?;
            return Ok(self.scale(&inv));
        }
        let not_exact = || AlgebraError::NotExact { dividend: self.to_string(), divisor: divisor.to_string() };
        if divisor.terms.len() == 1 {
            let inv = lc.recip().ok_or(AlgebraError::DivisionByZero)?;
            let mut terms = Vec::with_capacity(self.terms.len());
            for (m, c) in &self.terms {
                terms.push((m.div(lm).ok_or_else(not_exact)?, c * &inv));
            }
            return Ok(Poly { terms });
        }
        let inv = lc.recip().ok_or(AlgebraError::DivisionByZero)?;
        let mut rest = self.clone();
        let mut quotient = Vec::new();
        while let Some((m, c)) = rest.leading_term() {
            let qm = m.div(lm).ok_or_else(not_exact)?;
            let qc = c * &inv;
            rest = &rest - &divisor.mul_term(&qm, &qc);
            quotient.push((qm, qc));
        }
        // Quotient monomials come out in decreasing order already.
        Ok(Poly { terms: quotient })
    }

    /// Degree in one variable (`None` for zero).
    pub fn degree_in(&self, var: Var) -> Option<u32> {
        self.terms.iter().map(|t| t.0.exponent(var)).max()
    }

    /// Coefficient of `var^k`, as a polynomial in the other variables.
    pub fn coefficient(&self, var: Var, k: u32) -> Poly {
        Poly::from_sorted_filtered(self.terms.iter().filter_map(|(m, c)| {
            let (rest, e) = m.split_off(var);
            (e == k).then(|| (rest, c.clone()))
        }))
    }

    /// Coefficients of `var^0, var^1, …, var^degree`.
    pub fn coefficients_in(&self, var: Var) -> Vec<Poly> {
        let Some(deg) = self.degree_in(var) else {
            return Vec::new();
        };
        let mut buckets: Vec<Vec<Term>> = vec![Vec::new(); deg as usize + 1];
        for (m, c) in &self.terms {
            let (rest, e) = m.split_off(var);
            buckets[e as usize].push((rest, c.clone()));
        }
        buckets.into_iter().map(Poly::from_terms).collect()
    }

    fn from_sorted_filtered(terms: impl Iterator<Item = Term>) -> Poly {
        // Removing one variable from every monomial can reorder them; re-sort.
        Poly::from_terms(terms)
    }

    /// Partial derivative with respect to `var`.
    pub fn derivative(&self, var: Var) -> Poly {
        Poly::from_terms(self.terms.iter().filter_map(|(m, c)| {
            let (rest, e) = m.split_off(var);
            (e > 0).then(|| (rest.mul(&Monomial::power(var, e - 1)), c * &Rational::integer(e as i64)))
        }))
    }

    /// Replaces `var` by the polynomial `value`.
    pub fn substitute(&self, var: Var, value: &Poly) -> Poly {
        let coefficients = self.coefficients_in(var);
        // Horner's scheme in `var`.
        let mut result = Poly::zero();
        for c in coefficients.iter().rev() {
            result = &(&result * value) + c;
        }
        result
    }

    /// Replaces several variables at once (simultaneously, not in sequence).
    pub fn substitute_all(&self, values: &HashMap<Var, Poly>) -> Poly {
        let mut parts = Vec::with_capacity(self.terms.len());
        let mut cache: HashMap<(Var, u32), Poly> = HashMap::new();
        for (m, c) in &self.terms {
            let mut product = Poly::term(Monomial::one(), c.clone());
            let mut kept = Monomial::one();
            for &(v, e) in m.factors() {
                match values.get(&v) {
                    Some(p) => {
                        let power = cache.entry((v, e)).or_insert_with(|| p.pow(e));
                        product = &product * &*power;
                    }
                    None => kept = kept.mul(&Monomial::power(v, e)),
                }
            }
            parts.push(product.mul_term(&kept, &Rational::ONE));
        }
        parts.into_iter().fold(Poly::zero(), |a, b| &a + &b)
    }

    /// Exact value with every variable bound.
    pub fn eval(&self, value: &dyn Fn(Var) -> Option<Rational>) -> Result<Rational, AlgebraError> {
        let mut sum = Rational::ZERO;
        for (m, c) in &self.terms {
            let mut t = c.clone();
            for &(v, e) in m.factors() {
                let x = value(v).ok_or_else(|| AlgebraError::Unbound(v.name().to_owned()))?;
                t = &t * &x.pow(e as i32).ok_or_else(|| AlgebraError::NegativePower(v.name().to_owned()))?;
            }
            sum = &sum + &t;
        }
        Ok(sum)
    }

    /// Floating-point value with every variable bound.
    pub fn eval_f64(&self, value: &dyn Fn(Var) -> Option<f64>) -> Result<f64, AlgebraError> {
        let mut sum = 0.0;
        for (m, c) in &self.terms {
            let mut t = c.to_f64();
            for &(v, e) in m.factors() {
                let x = value(v).ok_or_else(|| AlgebraError::Unbound(v.name().to_owned()))?;
                t *= x.powi(e as i32);
            }
            sum += t;
        }
        Ok(sum)
    }

    /// Binds some variables to exact values and keeps the rest symbolic.
    pub fn partial_eval(&self, value: &dyn Fn(Var) -> Option<Rational>) -> Poly {
        Poly::from_terms(self.terms.iter().map(|(m, c)| {
            let mut coeff = c.clone();
            let mut kept = Monomial::one();
            for &(v, e) in m.factors() {
                match value(v) {
                    Some(x) => coeff = &coeff * &x.pow(e as i32).unwrap_or(Rational::ZERO),
                    None => kept = kept.mul(&Monomial::power(v, e)),
                }
            }
            (kept, coeff)
        }))
    }

    /// Variables that occur, sorted by name.
    pub fn variables(&self) -> Vec<Var> {
        let mut vars: Vec<Var> = self.terms.iter().flat_map(|t| t.0.factors().iter().map(|f| f.0)).collect();
        vars.sort();
        vars.dedup();
        vars.sort_by(|a, b| a.name().cmp(b.name()));
        vars
    }

    /// True when `var` occurs.
    pub fn contains(&self, var: Var) -> bool {
        self.terms.iter().any(|t| t.0.exponent(var) > 0)
    }

    /// Positive gcd of the coefficients (zero for the zero polynomial).
    pub fn content(&self) -> Rational {
        self.terms.iter().fold(Rational::ZERO, |g, (_, c)| g.gcd(c))
    }

    /// Greatest monomial dividing every term (`1` for zero).
    pub fn monomial_gcd(&self) -> Monomial {
        let mut it = self.terms.iter();
        let Some((first, _)) = it.next() else {
            return Monomial::one();
        };
        it.fold(first.clone(), |g, (m, _)| g.gcd(m))
    }

    /// True when every coefficient is positive (so the polynomial is positive
    /// whenever all its variables are).
    pub fn has_positive_coefficients(&self) -> bool {
        !self.is_zero() && self.terms.iter().all(|(_, c)| c.signum() > 0)
    }

    /// Terms sorted for printing: by total degree, then by variable names.
    pub fn terms_for_display(&self) -> Vec<(Vec<(Var, u32)>, &Rational)> {
        type Keyed<'a> = (Vec<(Var, u32)>, u32, &'a Rational);
        let mut terms: Vec<Keyed> = self.terms.iter().map(|(m, c)| (m.factors_by_name(), m.degree(), c)).collect();
        terms.sort_by(|a, b| {
            b.1.cmp(&a.1).then_with(|| {
                for (x, y) in a.0.iter().zip(&b.0) {
                    let by_name = x.0.name().cmp(y.0.name());
                    if by_name != Ordering::Equal {
                        return by_name;
                    }
                    if x.1 != y.1 {
                        return y.1.cmp(&x.1);
                    }
                }
                b.0.len().cmp(&a.0.len())
            })
        });
        terms.into_iter().map(|(f, _, c)| (f, c)).collect()
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, other: &Poly) -> Poly {
        Poly { terms: merge(self.terms.clone(), other.terms.clone()) }
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, other: &Poly) -> Poly {
        Poly { terms: merge(self.terms.clone(), (-other).terms) }
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly { terms: self.terms.iter().map(|(m, c)| (m.clone(), -c)).collect() }
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, other: &Poly) -> Poly {
        if self.is_zero() || other.is_zero() {
            return Poly::zero();
        }
        let (small, large) = if self.len() <= other.len() { (self, other) } else { (other, self) };
        if small.len() <= 32 {
            // Each shifted copy of `large` stays sorted; merging them is linear per copy.
            let parts = small.terms.iter().map(|(m, c)| large.mul_term(m, c).terms).collect();
            Poly { terms: merge_all(parts) }
        } else {
            let mut map: HashMap<Monomial, Rational> = HashMap::with_capacity(small.len() * large.len() / 4);
            for (m, c) in &small.terms {
                for (n, d) in &large.terms {
                    let e = map.entry(m.mul(n)).or_insert(Rational::ZERO);
                    *e = &*e + &(c * d);
                }
            }
            let mut terms: Vec<Term> = map.into_iter().filter(|(_, c)| !c.is_zero()).collect();
            terms.sort_by(|a, b| b.0.cmp(&a.0));
            Poly { terms }
        }
    }
}

macro_rules! owned_poly_ops {
    ($($trait:ident $method:ident),*) => {$(
        impl $trait for Poly {
            type Output = Poly;
            fn $method(self, other: Poly) -> Poly { (&self).$method(&other) }
        }
        impl $trait<&Poly> for Poly {
            type Output = Poly;
            fn $method(self, other: &Poly) -> Poly { (&self).$method(other) }
        }
        impl $trait<Poly> for &Poly {
            type Output = Poly;
            fn $method(self, other: Poly) -> Poly { self.$method(&other) }
        }
    )*};
}
owned_poly_ops!(Add add, Sub sub, Mul mul);

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        -&self
    }
}

impl From<Rational> for Poly {
    fn from(c: Rational) -> Poly {
        Poly::constant(c)
    }
}

impl From<Var> for Poly {
    fn from(v: Var) -> Poly {
        Poly::var(v)
    }
}

impl fmt::Display for Poly {
    /// Plain text that the crate's parser reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::print::poly_to_text(self))
    }
}

impl fmt::Debug for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Poly({self})")
    }
}
