//! Rational functions: a polynomial over a partly factored denominator.
//!
//! A [`RatFunc`] stores its denominator as a product of factors `fᵢ^eᵢ`, each
//! non-constant, primitive (content one) and with a positive first
//! coefficient in display order (so that the choice does not depend on the
//! order in which variables were created). Monomial factors are split into
//! single variables. Sums use the least common multiple of the factor lists
//! and every operation cancels each denominator factor from the numerator
//! while it divides exactly. This keeps the expressions of mechanics (whose
//! denominators are products of a few physical quantities and differences
//! such as `R − R′`) in lowest terms without a multivariate GCD. No full GCD
//! is attempted, so equality is decided by cross-multiplication,
//! `a/b = c/d ⇔ a·d = b·c`.

use crate::poly::{AlgebraError, Monomial, Poly};
use crate::rational::Rational;
use crate::var::Var;
use std::fmt;

/// A quotient `num / Π fᵢ^eᵢ` of polynomials.
#[derive(Clone)]
pub struct RatFunc {
    num: Poly,
    /// Canonical factors with positive exponents, sorted by their text.
    den: Vec<(Poly, u32)>,
}

/// Splits a non-zero polynomial into `constant · Π factors` with canonical factors.
fn factor_denominator(p: &Poly) -> (Rational, Vec<(Poly, u32)>) {
    let mut factors = Vec::new();
    let content = p.content();
    let mut rest = match content.recip() {
        Some(inv) => p.scale(&inv),
        None => return (Rational::ZERO, factors),
    };
    let mono = rest.monomial_gcd();
    if !mono.is_one() {
        rest = rest.div_exact(&Poly::term(mono.clone(), Rational::ONE)).unwrap_or(rest);
        for &(v, e) in mono.factors() {
            factors.push((Poly::var(v), e));
        }
    }
    let mut constant = content;
    if rest.as_constant().is_none() {
        if first_displayed_sign(&rest) < 0 {
            rest = -&rest;
            constant = -&constant;
        }
        factors.push((rest, 1));
    } else if let Some(c) = rest.as_constant() {
        constant = &constant * &c;
    }
    sort_factors(&mut factors);
    (constant, factors)
}

fn first_displayed_sign(p: &Poly) -> i32 {
    p.terms_for_display().first().map_or(0, |t| t.1.signum())
}

fn sort_factors(f: &mut [(Poly, u32)]) {
    f.sort_by_cached_key(|(p, _)| p.to_string());
}

fn merge_factors(a: &[(Poly, u32)], b: &[(Poly, u32)], combine: fn(u32, u32) -> u32) -> Vec<(Poly, u32)> {
    let mut out: Vec<(Poly, u32)> = a.to_vec();
    for (p, e) in b {
        match out.iter_mut().find(|(q, _)| q == p) {
            Some(entry) => entry.1 = combine(entry.1, *e),
            None => out.push((p.clone(), *e)),
        }
    }
    sort_factors(&mut out);
    out
}

fn expand(factors: &[(Poly, u32)]) -> Poly {
    factors.iter().fold(Poly::int(1), |acc, (p, e)| &acc * &p.pow(*e))
}

impl RatFunc {
    /// `num / den`, normalised; an error when `den` is zero.
    pub fn new(num: Poly, den: Poly) -> Result<RatFunc, AlgebraError> {
        if den.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        let (constant, den) = factor_denominator(&den);
        let inv = constant.recip().ok_or(AlgebraError::DivisionByZero)?;
        Ok(RatFunc::cancelled(num.scale(&inv), den))
    }

    /// The polynomial `p` as a rational function.
    pub fn from_poly(p: Poly) -> RatFunc {
        RatFunc { num: p, den: Vec::new() }
    }

    /// The constant `c`.
    pub fn constant(c: Rational) -> RatFunc {
        RatFunc::from_poly(Poly::constant(c))
    }

    /// Zero.
    pub fn zero() -> RatFunc {
        RatFunc::from_poly(Poly::zero())
    }

    /// One.
    pub fn one() -> RatFunc {
        RatFunc::from_poly(Poly::int(1))
    }

    /// Cancels every denominator factor from the numerator while it divides exactly.
    fn cancelled(mut num: Poly, den: Vec<(Poly, u32)>) -> RatFunc {
        if num.is_zero() {
            return RatFunc::zero();
        }
        let mut kept = Vec::with_capacity(den.len());
        for (f, mut e) in den {
            while e > 0 {
                let divides = match f.terms() {
                    [(m, _)] => num.monomial_gcd().div(m).is_some(),
                    _ => true,
                };
                if !divides {
                    break;
                }
                match num.div_exact(&f) {
                    Ok(q) => {
                        num = q;
                        e -= 1;
                    }
                    Err(_) => break,
                }
            }
            if e > 0 {
                kept.push((f, e));
            }
        }
        RatFunc { num, den: kept }
    }

    /// `num` over the denominator of `like` (its factors kept, then cancelled).
    pub fn over_denominator_of(num: Poly, like: &RatFunc) -> RatFunc {
        RatFunc::cancelled(num, like.den.clone())
    }

    /// Numerator.
    pub fn numer(&self) -> &Poly {
        &self.num
    }

    /// Denominator, expanded.
    pub fn denom(&self) -> Poly {
        expand(&self.den)
    }

    /// Denominator factors `(fᵢ, eᵢ)`.
    pub fn denom_factors(&self) -> &[(Poly, u32)] {
        &self.den
    }

    /// The polynomial, when the denominator is one.
    pub fn as_poly(&self) -> Option<&Poly> {
        self.den.is_empty().then_some(&self.num)
    }

    /// True for zero.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// True when `var` occurs in the denominator.
    pub fn denom_contains(&self, var: Var) -> bool {
        self.den.iter().any(|(f, _)| f.contains(var))
    }

    /// `1 / self`.
    pub fn recip(&self) -> Result<RatFunc, AlgebraError> {
        RatFunc::one().checked_div(self)
    }

    /// `self / other`.
    pub fn checked_div(&self, other: &RatFunc) -> Result<RatFunc, AlgebraError> {
        if other.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        let (constant, num_factors) = factor_denominator(&other.num);
        let inv = constant.recip().ok_or(AlgebraError::DivisionByZero)?;
        let num = (&self.num * &expand(&other.den)).scale(&inv);
        Ok(RatFunc::cancelled(num, merge_factors(&self.den, &num_factors, |a, b| a + b)))
    }

    /// Integer power; negative powers invert (an error for zero).
    pub fn pow(&self, e: i32) -> Result<RatFunc, AlgebraError> {
        let base = if e < 0 { self.recip()? } else { self.clone() };
        let k = e.unsigned_abs();
        if k == 0 {
            return Ok(RatFunc::one());
        }
        Ok(RatFunc { num: base.num.pow(k), den: base.den.iter().map(|(f, x)| (f.clone(), x * k)).collect() })
    }

    /// Replaces `var` by a rational function.
    pub fn substitute(&self, var: Var, value: &RatFunc) -> Result<RatFunc, AlgebraError> {
        let mut out = substitute_poly(&self.num, var, value)?;
        for (f, e) in &self.den {
            // Divide e times by the factor (not once by its expanded power) to keep it a factor.
            let factor = if f.contains(var) { substitute_poly(f, var, value)? } else { RatFunc::from_poly(f.clone()) };
            for _ in 0..*e {
                out = out.checked_div(&factor)?;
            }
        }
        Ok(out)
    }

    /// Exact value with every variable bound.
    pub fn eval(&self, value: &dyn Fn(Var) -> Option<Rational>) -> Result<Rational, AlgebraError> {
        let d = expand(&self.den).eval(value)?;
        self.num.eval(value)?.checked_div(&d).ok_or(AlgebraError::DivisionByZero)
    }

    /// Floating-point value (a zero denominator is an error, not an infinity).
    pub fn eval_f64(&self, value: &dyn Fn(Var) -> Option<f64>) -> Result<f64, AlgebraError> {
        let mut d = 1.0;
        for (f, e) in &self.den {
            d *= f.eval_f64(value)?.powi(*e as i32);
        }
        if d == 0.0 {
            return Err(AlgebraError::DivisionByZero);
        }
        Ok(self.num.eval_f64(value)? / d)
    }

    /// Partial derivative (quotient rule, factor by factor).
    pub fn derivative(&self, var: Var) -> RatFunc {
        // d(n/Π fᵢ^eᵢ) = (n′ Π fᵢ − n Σ eᵢ fᵢ′ Π_{j≠i} fⱼ) / Π fᵢ^(eᵢ+1) over the factors containing var.
        let involved: Vec<usize> = (0..self.den.len()).filter(|&i| self.den[i].0.contains(var)).collect();
        let product = |skip: Option<usize>| {
            involved.iter().filter(|&&i| Some(i) != skip).fold(Poly::int(1), |acc, &i| &acc * &self.den[i].0)
        };
        let mut num = &self.num.derivative(var) * &product(None);
        for &i in &involved {
            let (f, e) = &self.den[i];
            let term = (&(&self.num * &f.derivative(var)) * &product(Some(i))).scale(&Rational::integer(*e as i64));
            num = &num - &term;
        }
        let den = self
            .den
            .iter()
            .enumerate()
            .map(|(i, (f, e))| (f.clone(), if involved.contains(&i) { e + 1 } else { *e }))
            .collect();
        RatFunc::cancelled(num, den)
    }

    /// Variables of numerator and denominator, sorted by name.
    pub fn variables(&self) -> Vec<Var> {
        let mut v = self.num.variables();
        for (f, _) in &self.den {
            v.extend(f.variables());
        }
        v.sort_by(|a, b| a.name().cmp(b.name()));
        v.dedup();
        v
    }

    /// Multiplies by the constant `c`.
    pub fn scale(&self, c: &Rational) -> RatFunc {
        if c.is_zero() {
            return RatFunc::zero();
        }
        RatFunc { num: self.num.scale(c), den: self.den.clone() }
    }
}

/// `p(…, var = value, …)` as a rational function, by Horner's scheme.
pub fn substitute_poly(p: &Poly, var: Var, value: &RatFunc) -> Result<RatFunc, AlgebraError> {
    let mut out = RatFunc::zero();
    for c in p.coefficients_in(var).iter().rev() {
        out = &(&out * value) + &RatFunc::from_poly(c.clone());
    }
    Ok(out)
}

impl PartialEq for RatFunc {
    fn eq(&self, other: &RatFunc) -> bool {
        if self.den == other.den {
            return self.num == other.num;
        }
        &self.num * &expand(&other.den) == &expand(&self.den) * &other.num
    }
}

impl std::ops::Add for &RatFunc {
    type Output = RatFunc;
    fn add(self, other: &RatFunc) -> RatFunc {
        if other.is_zero() {
            return self.clone();
        }
        if self.is_zero() {
            return other.clone();
        }
        if self.den == other.den {
            return RatFunc::cancelled(&self.num + &other.num, self.den.clone());
        }
        let lcm = merge_factors(&self.den, &other.den, u32::max);
        let cofactor = |den: &[(Poly, u32)]| {
            let missing: Vec<(Poly, u32)> = lcm
                .iter()
                .filter_map(|(f, e)| {
                    let have = den.iter().find(|(g, _)| g == f).map_or(0, |x| x.1);
                    (*e > have).then(|| (f.clone(), e - have))
                })
                .collect();
            expand(&missing)
        };
        let num = &(&self.num * &cofactor(&self.den)) + &(&other.num * &cofactor(&other.den));
        RatFunc::cancelled(num, lcm)
    }
}

impl std::ops::Sub for &RatFunc {
    type Output = RatFunc;
    fn sub(self, other: &RatFunc) -> RatFunc {
        self + &(-other)
    }
}

impl std::ops::Mul for &RatFunc {
    type Output = RatFunc;
    fn mul(self, other: &RatFunc) -> RatFunc {
        if self.is_zero() || other.is_zero() {
            return RatFunc::zero();
        }
        RatFunc::cancelled(&self.num * &other.num, merge_factors(&self.den, &other.den, |a, b| a + b))
    }
}

impl std::ops::Neg for &RatFunc {
    type Output = RatFunc;
    fn neg(self) -> RatFunc {
        RatFunc { num: -&self.num, den: self.den.clone() }
    }
}

impl From<Poly> for RatFunc {
    fn from(p: Poly) -> RatFunc {
        RatFunc::from_poly(p)
    }
}

impl From<Monomial> for RatFunc {
    fn from(m: Monomial) -> RatFunc {
        RatFunc::from_poly(Poly::term(m, Rational::ONE))
    }
}

impl fmt::Display for RatFunc {
    /// Plain text that the crate's parser reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::print::ratfunc_to_text(self))
    }
}

impl fmt::Debug for RatFunc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "RatFunc({self})")
    }
}
