//! Asymptotic forms of derived expressions: the leading order of a rational function as some
//! symbols grow without bound, and the damping factor of the oscillatory root as the speed goes to zero.
//!
//! Both are general operations on the derived model (they know the model's symbol conventions,
//! `s` and `w = 1/v` of [`crate::model::names`], nothing of any paper's printed claims). They are used by
//! the claims ledger (to derive the large-creep closed forms it compares with the paper) and by the
//! analysis of a user's vehicle.

use crate::ModelError;
use crate::model::names;
use algebra::{Poly, RatFunc, Rational, Var};

/// The leading-order part of `e` as the listed symbols grow without bound:
/// substitute `x → x/t` and keep the lowest power of `t` in numerator and denominator.
pub fn leading_order(e: &RatFunc, large: &[Var]) -> Result<(RatFunc, i64), ModelError> {
    let t = Var::new("t_order");
    let inv_t =
        RatFunc::one().checked_div(&RatFunc::from_poly(Poly::var(t))).map_err(ModelError::in_step("leading order"))?;
    let mut x = e.clone();
    for v in large {
        let scaled = &RatFunc::from_poly(Poly::var(*v)) * &inv_t;
        x = x.substitute(*v, &scaled).map_err(ModelError::in_step("leading order"))?;
    }
    let lowest = |p: &Poly| -> (Poly, i64) {
        let k = p.terms().iter().map(|t_| t_.0.exponent(t)).min().unwrap_or(0);
        (p.coefficient(t, k), k as i64)
    };
    let (n, kn) = lowest(x.numer());
    let den = x.denom();
    let (d, kd) = lowest(&den);
    Ok((RatFunc::new(n, d).map_err(ModelError::in_step("leading order"))?, kn - kd))
}

/// The damping factor (ratio `−Re λ/|λ|`) of the oscillatory root as `v → 0`, squared:
/// with `s = x/w`, the leading order in `w` of the characteristic polynomial is a
/// quadratic `a x² + b x + c`, whose damping factor is `b/(2√(ac))`.
pub fn low_speed_damping_sq(characteristic: &Poly) -> Result<RatFunc, ModelError> {
    let (s, w, x) = (Var::new(names::S), Var::new(names::W_INV_SPEED), Var::new("x_slow"));
    // s = x·v: substitute and collect the highest power of w·… by the lowest power of v.
    let v = Var::new("v_slow");
    let substituted = characteristic.substitute(s, &(&Poly::var(x) * &Poly::var(v)));
    // w = 1/v: multiply by v^k with k = max degree in w.
    let k = characteristic.degree_in(w).unwrap_or(0);
    let mut cleared = Poly::zero();
    for (i, c) in substituted.coefficients_in(w).iter().enumerate() {
        cleared = &cleared + &(c * &Poly::var(v).pow(k - i as u32));
    }
    let lowest = cleared.terms().iter().map(|t| t.0.exponent(v)).min().unwrap_or(0);
    let quadratic = cleared.coefficient(v, lowest);
    let coefficients = quadratic.coefficients_in(x);
    if coefficients.len() != 3 {
        return Err(ModelError::Form(format!("low-speed limit is not a quadratic in x: {quadratic}")));
    }
    let (c, b, a) = (&coefficients[0], &coefficients[1], &coefficients[2]);
    let num = b * b;
    let den = &(a * c).scale(&Rational::integer(4));
    RatFunc::new(num, den.clone()).map_err(ModelError::in_step("low-speed damping"))
}
