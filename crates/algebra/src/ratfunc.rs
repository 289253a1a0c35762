//! Rational functions: quotients of polynomials.
//!
//! A [`RatFunc`] is kept with a non-zero denominator whose leading
//! coefficient is positive and whose content is one, and with any monomial
//! factor common to numerator and denominator removed; when the denominator
//! divides the numerator exactly the quotient is taken. No multivariate GCD
//! is attempted, so two equal functions need not be stored identically:
//! equality is decided by cross-multiplication, `a/b = c/d ⇔ a·d = b·c`.

use crate::poly::{AlgebraError, Poly};
use crate::rational::Rational;
use crate::var::Var;
use std::fmt;

/// A quotient `num / den` of polynomials.
#[derive(Clone)]
pub struct RatFunc {
    num: Poly,
    den: Poly,
}

impl RatFunc {
    /// `num / den`, normalised; an error when `den` is zero.
    pub fn new(num: Poly, den: Poly) -> Result<RatFunc, AlgebraError> {
        if den.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        Ok(RatFunc::normalised(num, den))
    }

    /// The polynomial `p` as a rational function.
    pub fn from_poly(p: Poly) -> RatFunc {
        RatFunc {
            num: p,
            den: Poly::int(1),
        }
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

    fn normalised(num: Poly, den: Poly) -> RatFunc {
        if num.is_zero() {
            return RatFunc::zero();
        }
        // Common monomial factor.
        let g = num.monomial_gcd().gcd(&den.monomial_gcd());
        let (mut num, mut den) = if g.is_one() {
            (num, den)
        } else {
            let single = Poly::term(g, Rational::ONE);
            (
                num.div_exact(&single).unwrap_or_default(),
                den.div_exact(&single).unwrap_or_default(),
            )
        };
        // Denominator primitive with a positive leading coefficient.
        let mut scale = den.content();
        if den.leading_term().is_some_and(|t| t.1.signum() < 0) {
            scale = -&scale;
        }
        if let Some(inv) = scale.recip()
            && !inv.is_one()
        {
            num = num.scale(&inv);
            den = den.scale(&inv);
        }
        if den.as_constant().is_some() {
            // den is 1 now.
            return RatFunc { num, den };
        }
        if den.len() <= num.len()
            && let Ok(q) = num.div_exact(&den)
        {
            return RatFunc::from_poly(q);
        }
        RatFunc { num, den }
    }

    /// Numerator.
    pub fn numer(&self) -> &Poly {
        &self.num
    }

    /// Denominator.
    pub fn denom(&self) -> &Poly {
        &self.den
    }

    /// The polynomial, when the denominator is one.
    pub fn as_poly(&self) -> Option<&Poly> {
        self.den
            .as_constant()
            .filter(|c| c.is_one())
            .map(|_| &self.num)
    }

    /// True for zero.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// `1 / self`.
    pub fn recip(&self) -> Result<RatFunc, AlgebraError> {
        RatFunc::new(self.den.clone(), self.num.clone())
    }

    /// `self / other`.
    pub fn checked_div(&self, other: &RatFunc) -> Result<RatFunc, AlgebraError> {
        if other.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        Ok(RatFunc::normalised(
            &self.num * &other.den,
            &self.den * &other.num,
        ))
    }

    /// Integer power; negative powers invert (an error for zero).
    pub fn pow(&self, e: i32) -> Result<RatFunc, AlgebraError> {
        let base = if e < 0 { self.recip()? } else { self.clone() };
        let k = e.unsigned_abs();
        Ok(RatFunc {
            num: base.num.pow(k),
            den: base.den.pow(k),
        })
    }

    /// Replaces `var` by a rational function.
    pub fn substitute(&self, var: Var, value: &RatFunc) -> Result<RatFunc, AlgebraError> {
        let n = substitute_poly(&self.num, var, value)?;
        let d = substitute_poly(&self.den, var, value)?;
        n.checked_div(&d)
    }

    /// Exact value with every variable bound.
    pub fn eval(&self, value: &dyn Fn(Var) -> Option<Rational>) -> Result<Rational, AlgebraError> {
        let d = self.den.eval(value)?;
        self.num
            .eval(value)?
            .checked_div(&d)
            .ok_or(AlgebraError::DivisionByZero)
    }

    /// Floating-point value (a zero denominator is an error, not an infinity).
    pub fn eval_f64(&self, value: &dyn Fn(Var) -> Option<f64>) -> Result<f64, AlgebraError> {
        let d = self.den.eval_f64(value)?;
        if d == 0.0 {
            return Err(AlgebraError::DivisionByZero);
        }
        Ok(self.num.eval_f64(value)? / d)
    }

    /// Partial derivative (quotient rule).
    pub fn derivative(&self, var: Var) -> RatFunc {
        let n = &(&self.num.derivative(var) * &self.den) - &(&self.num * &self.den.derivative(var));
        RatFunc::normalised(n, self.den.pow(2))
    }

    /// Variables of numerator and denominator, sorted by name.
    pub fn variables(&self) -> Vec<Var> {
        let mut v = self.num.variables();
        v.extend(self.den.variables());
        v.sort_by(|a, b| a.name().cmp(b.name()));
        v.dedup();
        v
    }
}

/// `p(…, var = n/d, …)` as a rational function, by homogenising in `d`.
pub fn substitute_poly(p: &Poly, var: Var, value: &RatFunc) -> Result<RatFunc, AlgebraError> {
    let coefficients = p.coefficients_in(var);
    if coefficients.is_empty() {
        return Ok(RatFunc::zero());
    }
    let k = coefficients.len() - 1;
    let (n, d) = (value.numer(), value.denom());
    // Σ c_i n^i d^(k-i) / d^k
    let mut num = Poly::zero();
    let mut n_pow = Poly::int(1);
    let d_pows: Vec<Poly> = (0..=k)
        .scan(Poly::int(1), |acc, i| {
            let cur = acc.clone();
            if i < k {
                *acc = &*acc * d;
            }
            Some(cur)
        })
        .collect();
    for (i, c) in coefficients.iter().enumerate() {
        if !c.is_zero() {
            num = &num + &(&(c * &n_pow) * &d_pows[k - i]);
        }
        n_pow = &n_pow * n;
    }
    RatFunc::new(num, d_pows[k].clone())
}

impl PartialEq for RatFunc {
    fn eq(&self, other: &RatFunc) -> bool {
        &self.num * &other.den == &self.den * &other.num
    }
}

impl std::ops::Add for &RatFunc {
    type Output = RatFunc;
    fn add(self, other: &RatFunc) -> RatFunc {
        if self.den == other.den {
            return RatFunc::normalised(&self.num + &other.num, self.den.clone());
        }
        RatFunc::normalised(
            &(&self.num * &other.den) + &(&other.num * &self.den),
            &self.den * &other.den,
        )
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
        RatFunc::normalised(&self.num * &other.num, &self.den * &other.den)
    }
}

impl std::ops::Neg for &RatFunc {
    type Output = RatFunc;
    fn neg(self) -> RatFunc {
        RatFunc {
            num: -&self.num,
            den: self.den.clone(),
        }
    }
}

impl From<Poly> for RatFunc {
    fn from(p: Poly) -> RatFunc {
        RatFunc::from_poly(p)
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
