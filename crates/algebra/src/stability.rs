//! Routh–Hurwitz stability conditions for `p(s) = pₙsⁿ + … + p₁s + p₀`.
//!
//! **Precondition.** The Hurwitz criterion as stated here assumes `pₙ > 0`:
//! then all roots have negative real parts iff the leading Hurwitz minors
//! `Δ₁ … Δₙ` are all positive. [`Hurwitz::new`] refuses a zero leading
//! coefficient, negates the whole polynomial when `pₙ` is a negative
//! constant (roots unchanged) and, when `pₙ` is symbolic, records the
//! condition `pₙ > 0` in [`Hurwitz::preconditions`] unless it is obviously
//! positive (all coefficients positive, all variables positive).
//!
//! The minors are computed as determinants of the Hurwitz matrix (by
//! [`Matrix::det`], so sparse expansion), not by a division-free Routh
//! recursion: for a quartic `Δ₃ = p₁p₂p₃ − p₀p₃² − p₄p₁²` comes out of the
//! general code with three terms in the `pᵢ`, where the recursion's
//! cross-multiplied entries swell.

use crate::matrix::Matrix;
use crate::poly::{AlgebraError, Monomial, Poly};
use crate::ratfunc::RatFunc;
use crate::rational::Rational;
use crate::var::Var;

/// A polynomial in one variable with symbolic coefficients, prepared for stability analysis.
#[derive(Clone, Debug)]
pub struct Hurwitz {
    /// `p[k]` is the coefficient of `sᵏ`, `k = 0..=n`.
    coefficients: Vec<Poly>,
    /// True when the input was multiplied by −1 to make the leading coefficient positive.
    pub negated: bool,
    /// Conditions assumed, beyond "all variables are positive".
    pub preconditions: Vec<Poly>,
}

/// A polynomial split as `constant · monomial · Π positive_factors · core`.
#[derive(Clone, Debug, PartialEq)]
pub struct Factored {
    /// Positive rational content.
    pub constant: Rational,
    /// Monomial factor (positive when every variable is).
    pub monomial: Monomial,
    /// Factors with only positive coefficients (positive when every variable is).
    pub positive_factors: Vec<Poly>,
    /// What is left; its sign decides the sign of the whole.
    pub core: Poly,
}

impl Factored {
    /// Splits `p`, trying each candidate as a factor with positive coefficients.
    pub fn split(p: &Poly, candidates: &[Poly]) -> Factored {
        let constant = p.content();
        let monomial = p.monomial_gcd();
        let mut core = match constant.recip() {
            Some(inv) => p.mul_term(&Monomial::one(), &inv),
            None => {
                return Factored { constant, monomial, positive_factors: vec![], core: Poly::zero() };
            }
        };
        if !monomial.is_one() {
            core = core.div_exact(&Poly::term(monomial.clone(), Rational::ONE)).unwrap_or(core);
        }
        let mut positive_factors = Vec::new();
        for c in candidates {
            // Normalise the candidate the same way so that the quotient stays primitive.
            let c_mono = c.monomial_gcd();
            let Some(inv) = c.content().recip() else {
                continue;
            };
            let mut f = c.scale(&inv);
            if !c_mono.is_one() {
                f = f.div_exact(&Poly::term(c_mono, Rational::ONE)).unwrap_or(f);
            }
            if f.as_constant().is_some() || !f.has_positive_coefficients() {
                continue;
            }
            while core.len() >= f.len() {
                match core.div_exact(&f) {
                    Ok(q) => {
                        core = q;
                        positive_factors.push(f.clone());
                    }
                    Err(_) => break,
                }
            }
        }
        Factored { constant, monomial, positive_factors, core }
    }

    /// Multiplies the parts back together.
    pub fn expand(&self) -> Poly {
        let mut p = self.core.mul_term(&self.monomial, &self.constant);
        for f in &self.positive_factors {
            p = &p * f;
        }
        p
    }
}

impl Hurwitz {
    /// Collects the coefficients of `p` in `s`; checks the leading-coefficient precondition.
    pub fn new(p: &Poly, s: Var) -> Result<Hurwitz, AlgebraError> {
        Hurwitz::from_coefficients(p.coefficients_in(s))
    }

    /// From `[p₀, p₁, …, pₙ]` directly.
    pub fn from_coefficients(mut coefficients: Vec<Poly>) -> Result<Hurwitz, AlgebraError> {
        while coefficients.last().is_some_and(Poly::is_zero) {
            coefficients.pop();
        }
        let Some(lead) = coefficients.last() else {
            return Err(AlgebraError::Shape("the zero polynomial has no stability conditions".into()));
        };
        if coefficients.len() < 2 {
            return Err(AlgebraError::Shape("a constant has no roots to test".into()));
        }
        let mut negated = false;
        let mut preconditions = Vec::new();
        if let Some(c) = lead.as_constant() {
            if c.signum() < 0 {
                coefficients = coefficients.iter().map(|p| -p).collect();
                negated = true;
            }
        } else if !lead.has_positive_coefficients() {
            preconditions.push(lead.clone());
        }
        Ok(Hurwitz { coefficients, negated, preconditions })
    }

    /// Degree `n`.
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// `pₖ` (zero beyond the degree).
    pub fn p(&self, k: usize) -> Poly {
        self.coefficients.get(k).cloned().unwrap_or_else(Poly::zero)
    }

    /// The coefficients `[p₀ … pₙ]`.
    pub fn coefficients(&self) -> &[Poly] {
        &self.coefficients
    }

    /// The `n × n` Hurwitz matrix: `H[i][j] = a_{2j − i + 1}` (0-based) with `a_k = p_{n−k}`.
    pub fn matrix(&self) -> Matrix<Poly> {
        let n = self.degree();
        let a = |k: i64| -> Poly { if k < 0 || k > n as i64 { Poly::zero() } else { self.p(n - k as usize) } };
        let mut h = Matrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                h.set(i, j, a(2 * j as i64 - i as i64 + 1));
            }
        }
        h
    }

    /// The leading principal minors `[Δ₁, …, Δₙ]` of the Hurwitz matrix.
    pub fn determinants(&self) -> Result<Vec<Poly>, AlgebraError> {
        let h = self.matrix();
        (1..=self.degree()).map(|k| h.leading_block(k).det()).collect()
    }

    /// The minors with content, monomial and positive-coefficient factors split off.
    /// Candidates for the factors are the coefficients `pᵢ` and the earlier minors.
    pub fn factored_determinants(&self) -> Result<Vec<Factored>, AlgebraError> {
        let dets = self.determinants()?;
        let mut out: Vec<Factored> = Vec::with_capacity(dets.len());
        for (k, d) in dets.iter().enumerate() {
            let mut candidates: Vec<Poly> = self.coefficients.clone();
            candidates.extend(dets[..k].iter().cloned());
            out.push(Factored::split(d, &candidates));
        }
        Ok(out)
    }

    /// The Liénard–Chipart conditions: `p₀, p₂, p₄, … > 0` … in the form
    /// `pᵢ > 0` for every `i` and `Δ_{n−1} > 0, Δ_{n−3} > 0, …` (given `pₙ > 0`).
    pub fn lienard_chipart(&self) -> Result<Vec<Condition>, AlgebraError> {
        let dets = self.determinants()?;
        let n = self.degree();
        let mut conditions: Vec<Condition> =
            (0..=n).rev().map(|k| Condition { name: format!("p{k}"), expression: self.p(k) }).collect();
        let mut k = n as i64 - 1;
        while k >= 1 {
            conditions.push(Condition { name: format!("Delta{k}"), expression: dets[k as usize - 1].clone() });
            k -= 2;
        }
        Ok(conditions)
    }

    /// The stability boundary `p₀ · Δ_{n−1} = 0`, as the pair `(p₀, Δ_{n−1})`.
    /// A root crosses the imaginary axis through zero when `p₀` vanishes and
    /// as a pair `±iω` when `Δ_{n−1}` does.
    pub fn boundary(&self) -> Result<(Poly, Poly), AlgebraError> {
        let n = self.degree();
        let h = self.matrix();
        let delta = if n >= 2 { h.leading_block(n - 1).det()? } else { Poly::int(1) };
        Ok((self.p(0), delta))
    }

    /// The Routh array with rational-function entries.
    pub fn routh_array(&self) -> Result<RouthArray, AlgebraError> {
        routh_array(&self.coefficients)
    }
}

/// A named inequality `expression > 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// Name such as `p3` or `Delta3`.
    pub name: String,
    /// Must be positive.
    pub expression: Poly,
}

/// What happened while building a Routh array.
#[derive(Clone, Debug, PartialEq)]
pub enum RouthEvent {
    /// Row `row` had a zero first entry but was not all zero: the entry was
    /// replaced by the small positive symbol `routh_eps` (the extended table; signs are
    /// then read as `eps → 0⁺`).
    ZeroPivot {
        /// Row index (0 = the `sⁿ` row).
        row: usize,
    },
    /// Row `row` was entirely zero: it was replaced by the coefficients of the
    /// derivative of the auxiliary polynomial formed from the row above (its
    /// roots, which are also roots of `p`, lie symmetrically about the origin).
    ZeroRow {
        /// Row index.
        row: usize,
        /// The auxiliary polynomial in `s`, coefficients from the lowest power.
        auxiliary: Vec<RatFunc>,
    },
}

/// The Routh array: `rows[0]` is the `sⁿ` row, each row lists its entries.
#[derive(Clone, Debug)]
pub struct RouthArray {
    /// The rows.
    pub rows: Vec<Vec<RatFunc>>,
    /// Special cases met, in order.
    pub events: Vec<RouthEvent>,
}

impl RouthArray {
    /// The first column.
    pub fn first_column(&self) -> Vec<RatFunc> {
        self.rows.iter().map(|r| r.first().cloned().unwrap_or_else(RatFunc::zero)).collect()
    }
}

/// The symbol used for a zero pivot in the extended Routh table.
pub fn routh_epsilon() -> Var {
    Var::new("routh_eps")
}

fn routh_array(p: &[Poly]) -> Result<RouthArray, AlgebraError> {
    let n = p.len() - 1;
    let a = |k: usize| -> RatFunc { RatFunc::from_poly(p[n - k].clone()) };
    let width = n / 2 + 1;
    let mut rows: Vec<Vec<RatFunc>> = Vec::with_capacity(n + 1);
    let row0: Vec<RatFunc> = (0..width).map(|i| if 2 * i <= n { a(2 * i) } else { RatFunc::zero() }).collect();
    let row1: Vec<RatFunc> = (0..width).map(|i| if 2 * i < n { a(2 * i + 1) } else { RatFunc::zero() }).collect();
    rows.push(row0);
    rows.push(row1);
    let mut events = Vec::new();
    let eps = RatFunc::from_poly(Poly::var(routh_epsilon()));
    let mut r = 1;
    loop {
        // Repair row r before using it as a pivot row.
        if rows[r].iter().all(RatFunc::is_zero) {
            // Auxiliary polynomial from row r−1, of degree n − (r − 1) in s, even or odd.
            let degree = n + 1 - r;
            let above = &rows[r - 1];
            let mut auxiliary = vec![RatFunc::zero(); degree + 1];
            for (i, c) in above.iter().enumerate() {
                if 2 * i <= degree {
                    auxiliary[degree - 2 * i] = c.clone();
                }
            }
            let derived: Vec<RatFunc> = (0..rows[r].len())
                .map(|i| {
                    let power = degree as i64 - 2 * i as i64;
                    if power >= 1 { &above[i] * &RatFunc::constant(Rational::integer(power)) } else { RatFunc::zero() }
                })
                .collect();
            events.push(RouthEvent::ZeroRow { row: r, auxiliary });
            rows[r] = derived;
        }
        if rows[r][0].is_zero() {
            events.push(RouthEvent::ZeroPivot { row: r });
            rows[r][0] = eps.clone();
        }
        if r == n {
            break;
        }
        let (upper, pivot_row) = (&rows[r - 1], &rows[r]);
        let pivot = pivot_row[0].clone();
        let next: Vec<RatFunc> = (0..width)
            .map(|i| {
                let u = upper.get(i + 1).cloned().unwrap_or_else(RatFunc::zero);
                let l = pivot_row.get(i + 1).cloned().unwrap_or_else(RatFunc::zero);
                (&(&pivot * &u) - &(&upper[0] * &l)).checked_div(&pivot)
            })
            .collect::<Result<_, _>>()?;
        rows.push(next);
        r += 1;
    }
    Ok(RouthArray { rows, events })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_poly;

    fn quartic() -> Hurwitz {
        let s = Var::new("s");
        Hurwitz::new(&parse_poly("p4*s^4 + p3*s^3 + p2*s^2 + p1*s + p0").unwrap(), s).unwrap()
    }

    #[test]
    fn quartic_delta3_comes_out_of_the_general_code() {
        let d = quartic().determinants().unwrap();
        assert_eq!(d[0], parse_poly("p3").unwrap());
        assert_eq!(d[1], parse_poly("p3*p2 - p4*p1").unwrap());
        assert_eq!(d[2], parse_poly("p1*p2*p3 - p0*p3^2 - p4*p1^2").unwrap());
        assert_eq!(d[3], &d[2] * &parse_poly("p0").unwrap());
    }

    #[test]
    fn last_minor_splits_off_p0() {
        let f = quartic().factored_determinants().unwrap();
        // p0 is a single variable here, so it is split off as the monomial factor.
        assert_eq!(Poly::term(f[3].monomial.clone(), Rational::ONE), parse_poly("p0").unwrap());
        assert_eq!(f[3].core, parse_poly("p1*p2*p3 - p0*p3^2 - p4*p1^2").unwrap());
        // A compound p0 with positive coefficients is split off as a positive factor.
        let s = Var::new("s");
        let h = Hurwitz::new(&parse_poly("s^3 + 2*s^2 + 3*s + (4*a + 6*b)").unwrap(), s).unwrap();
        let f = h.factored_determinants().unwrap();
        let d = h.determinants().unwrap();
        assert_eq!(f[2].constant, Rational::integer(4));
        assert_eq!(f[2].core, parse_poly("3 - 2*a - 3*b").unwrap());
        assert_eq!(f[2].positive_factors, vec![parse_poly("2*a + 3*b").unwrap()]);
        assert_eq!(f[2].expand(), d[2]);
    }

    #[test]
    fn negative_constant_leading_coefficient_is_normalised() {
        let s = Var::new("s");
        let h = Hurwitz::new(&parse_poly("-s^2 - 3*s - 2").unwrap(), s).unwrap();
        assert!(h.negated);
        assert_eq!(h.p(2), Poly::int(1));
        let h = Hurwitz::new(&parse_poly("(a - b)*s^2 + s + 1").unwrap(), s).unwrap();
        assert_eq!(h.preconditions, vec![parse_poly("a - b").unwrap()]);
        assert!(Hurwitz::new(&Poly::int(3), s).is_err());
    }

    #[test]
    fn routh_zero_row_and_zero_pivot_are_reported() {
        let s = Var::new("s");
        // s^4 + s^3 + 2 s^2 + 2 s + 1 has a zero pivot in the s^2 row.
        let h = Hurwitz::new(&parse_poly("s^4 + s^3 + 2*s^2 + 2*s + 1").unwrap(), s).unwrap();
        let r = h.routh_array().unwrap();
        assert_eq!(r.events, vec![RouthEvent::ZeroPivot { row: 2 }]);
        // s^3 + s^2 + s + 1 = (s + 1)(s^2 + 1): the s^1 row vanishes.
        let h = Hurwitz::new(&parse_poly("s^3 + s^2 + s + 1").unwrap(), s).unwrap();
        let r = h.routh_array().unwrap();
        assert!(matches!(r.events.as_slice(), [RouthEvent::ZeroRow { row: 2, .. }]));
        assert_eq!(r.rows[2][0], RatFunc::constant(Rational::integer(2)));
    }
}
