//! Stability of a derived model: characteristic polynomial, Hurwitz conditions,
//! exact critical speed and frequency (symbolic), and the same found from the
//! eigenvalues of the state matrix (numeric).
//!
//! The symbolic critical point uses the boundary `Δ₃ = 0` of a quartic
//! `p₄s⁴ + … + p₀` whose odd coefficients carry one factor `w = 1/v` and whose
//! even ones are polynomials in `w²` (the undamped models of the paper). Then
//! `Δ₃ = w²·(c₁ w² + c₀)` and `v_c² = −c₁/c₀`, while the crossing frequency is
//! `ν_c² = p₁/p₃` (free of `w`).

use crate::derivation::{ModelError, in_step};
use crate::evaluate::Bindings;
use crate::model::{Model, names};
use algebra::{Hurwitz, Matrix, Poly, RatFunc, Var};
use nalgebra::DMatrix;

/// The model with the suspension dampings set to zero (eqs. 11, 41).
pub fn undamped(grouped: &Matrix<Poly>) -> Matrix<Poly> {
    let zero = |v: Var| if v.name() == "zeta1" || v.name() == "zeta2" { Some(algebra::Rational::ZERO) } else { None };
    grouped.map(|p| p.partial_eval(&zero))
}

/// Symbolic stability results of an undamped model.
#[derive(Clone, Debug)]
pub struct CriticalPoint {
    /// `[p₀, …, p₄]` in `w` and the groups.
    pub coefficients: Vec<Poly>,
    /// `[Δ₁, Δ₂, Δ₃, Δ₄]`.
    pub hurwitz: Vec<Poly>,
    /// Exact critical speed squared, `v_c²`.
    pub speed_sq: RatFunc,
    /// Crossing frequency squared, `ν_c²`.
    pub frequency_sq: RatFunc,
}

/// Characteristic polynomial, Hurwitz minors and the exact critical point of `grouped`.
pub fn critical_point(grouped: &Matrix<Poly>) -> Result<CriticalPoint, ModelError> {
    let s = Var::new(names::S);
    let w = Var::new(names::W_INV_SPEED);
    let det = in_step("characteristic polynomial", grouped.det())?;
    let h = in_step("Hurwitz", Hurwitz::new(&det, s))?;
    let hurwitz = in_step("Hurwitz", h.determinants())?;
    if h.degree() != 4 {
        return Err(ModelError::Form(format!("expected a quartic, found degree {}", h.degree())));
    }
    let delta3 = &hurwitz[2];
    // Δ₃ = w^k · q(w²); here q must be linear in w².
    let k = delta3.monomial_gcd().exponent(w);
    let reduced = in_step("Δ₃", delta3.div_exact(&Poly::var(w).pow(k)))?;
    let by_power = reduced.coefficients_in(w);
    let (c0, c2) = match by_power.as_slice() {
        [c0, c1, c2] if c1.is_zero() => (c0.clone(), c2.clone()),
        _ => return Err(ModelError::Form("Δ₃/w^k is not linear in w²".into())),
    };
    let speed_sq = in_step("v_c²", (-&RatFunc::from_poly(c2)).checked_div(&RatFunc::from_poly(c0)))?;
    let frequency_sq = in_step("ν_c²", RatFunc::from_poly(h.p(1)).checked_div(&RatFunc::from_poly(h.p(3))))?;
    if frequency_sq.variables().contains(&w) {
        return Err(ModelError::Form("ν_c² = p₁/p₃ depends on the speed".into()));
    }
    Ok(CriticalPoint { coefficients: h.coefficients().to_vec(), hurwitz, speed_sq, frequency_sq })
}

/// The first-order state matrix of `grouped` at the bindings (groups) and `w = 1/v`.
pub fn state_matrix(grouped: &Matrix<Poly>, bindings: &Bindings, w: f64) -> Result<DMatrix<f64>, ModelError> {
    let s = Var::new(names::S);
    let lookup = |v: Var| if v.name() == names::W_INV_SPEED { Some(w) } else { bindings.get(v.name()).copied() };
    let coefficients = numeric::coefficient_matrices(grouped, s, &lookup)
        .map_err(|e| ModelError::Form(format!("state matrix: {e}")))?;
    numeric::companion_matrix(&coefficients).map_err(|e| ModelError::Form(format!("state matrix: {e}")))
}

/// Critical speed `v_c` (non-dimensional) from the eigenvalues, on `v ∈ [lower, upper]`.
///
/// The scan runs in `ln v`, so that a wide speed range is sampled evenly in ratio and the
/// root finder's relative accuracy in the parameter is a relative accuracy in speed.
pub fn critical_speed_from_eigenvalues(
    grouped: &Matrix<Poly>,
    bindings: &Bindings,
    lower: f64,
    upper: f64,
) -> Result<Option<numeric::Crossing>, ModelError> {
    if !(lower > 0.0 && upper > lower && upper.is_finite()) {
        return Err(ModelError::Form(format!("speed interval [{lower}, {upper}] must be positive and increasing")));
    }
    let family = |u: f64| {
        state_matrix(grouped, bindings, (-u).exp()).map_err(|_| numeric::NumericError::InvalidArgument {
            what: "model",
            reason: "the state matrix could not be evaluated (unbound or non-finite group)",
        })
    };
    let options = numeric::ScanOptions { parameter_rtol: 1e-15, ..numeric::ScanOptions::default() };
    let scan = numeric::scan_stability(family, lower.ln(), upper.ln(), &options)
        .map_err(|e| ModelError::Form(format!("eigenvalue scan: {e}")))?;
    Ok(scan.critical().cloned().map(|mut c| {
        c.parameter = c.parameter.exp();
        c.bracket = (c.bracket.0.exp(), c.bracket.1.exp());
        c
    }))
}

/// The model's group symbols replaced by numbers, for speed-dependent checks.
pub fn evaluate_in_groups(e: &RatFunc, bindings: &Bindings) -> Result<f64, ModelError> {
    e.eval_f64(&|v: Var| bindings.get(v.name()).copied()).map_err(ModelError::in_step("evaluate"))
}

/// Convenience: the exact critical point of a model with its dampings removed.
pub fn undamped_critical_point(model: &Model) -> Result<CriticalPoint, ModelError> {
    critical_point(&undamped(&model.grouped))
}
