//! A derivation: the record of steps that turn physical assumptions into a model.
//!
//! Each [`Step`] keeps its stable ID, what it starts from, the operation
//! applied and the named expressions it produces, so that a report can print
//! it and a claim can cite it.

use algebra::{AlgebraError, Poly, RatFunc, Var};
use std::fmt;

/// One step of a derivation.
#[derive(Clone, Debug)]
pub struct Step {
    /// Stable ID, e.g. `WS-CREEP`.
    pub id: &'static str,
    /// Short title.
    pub title: &'static str,
    /// The assumption or input, in words.
    pub input: String,
    /// The operation applied, in words.
    pub operation: String,
    /// Named results.
    pub results: Vec<(String, RatFunc)>,
}

/// An ordered list of steps.
#[derive(Clone, Debug, Default)]
pub struct Derivation {
    /// The steps, in order.
    pub steps: Vec<Step>,
}

impl Derivation {
    /// Appends a step.
    pub fn push(&mut self, step: Step) {
        self.steps.push(step);
    }

    /// The step with this ID.
    pub fn step(&self, id: &str) -> Option<&Step> {
        self.steps.iter().find(|s| s.id == id)
    }

    /// A named result of any step.
    pub fn result(&self, name: &str) -> Option<&RatFunc> {
        self.steps.iter().flat_map(|s| &s.results).find(|(n, _)| n == name).map(|(_, r)| r)
    }
}

/// Errors while deriving a model.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// An algebra operation failed (a bug in a derivation step, reported not panicked).
    Algebra(String, AlgebraError),
    /// A coefficient of the derived model is not of the expected form.
    Form(String),
}

impl ModelError {
    /// For `map_err`: an algebra operation failed in the named derivation step.
    pub fn in_step(step: &str) -> impl Fn(AlgebraError) -> ModelError + '_ {
        move |e| ModelError::Algebra(step.to_owned(), e)
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Algebra(step, e) => write!(f, "derivation step {step}: {e}"),
            ModelError::Form(what) => f.write_str(what),
        }
    }
}

impl std::error::Error for ModelError {}

/// The rational function `name`.
pub fn sym(name: &str) -> RatFunc {
    RatFunc::from_poly(Poly::var(Var::new(name)))
}

/// The integer `n` as a rational function.
pub fn int(n: i64) -> RatFunc {
    RatFunc::from_poly(Poly::int(n))
}

/// Keeps the part of `e` that is of first degree in the listed coordinates
/// (linearisation about the central position; `e` must vanish there or the
/// constant is kept separately by the caller). The coordinates must not occur
/// in the denominator.
pub fn first_order(e: &RatFunc, coordinates: &[Var]) -> Result<RatFunc, ModelError> {
    order_part(e, coordinates, 1)
}

/// The part of `e` of exactly `degree` in the listed variables together.
pub fn order_part(e: &RatFunc, vars: &[Var], degree: u32) -> Result<RatFunc, ModelError> {
    if vars.iter().any(|v| e.denom_contains(*v)) {
        return Err(ModelError::Form(format!("coordinates occur in a denominator: {e}")));
    }
    let kept = Poly::from_terms(
        e.numer().terms().iter().filter(|(m, _)| vars.iter().map(|v| m.exponent(*v)).sum::<u32>() == degree).cloned(),
    );
    Ok(RatFunc::over_denominator_of(kept, e))
}

/// Drops every term that contains a product of `small` with any of `coordinates`.
pub fn drop_products(e: &RatFunc, small: Var, coordinates: &[Var]) -> Result<(RatFunc, RatFunc), ModelError> {
    let (kept, dropped): (Vec<_>, Vec<_>) = e
        .numer()
        .terms()
        .iter()
        .cloned()
        .partition(|(m, _)| !(m.exponent(small) > 0 && coordinates.iter().any(|c| m.exponent(*c) > 0)));
    let wrap = |terms: Vec<algebra::Term>| RatFunc::over_denominator_of(Poly::from_terms(terms), e);
    Ok((wrap(kept), wrap(dropped)))
}

/// Coefficient of `var^k` in a rational function whose denominator is free of `var`.
pub fn coefficient(e: &RatFunc, var: Var, k: u32) -> Result<RatFunc, ModelError> {
    if e.denom_contains(var) {
        return Err(ModelError::Form(format!("`{var}` occurs in the denominator of {e}")));
    }
    Ok(RatFunc::over_denominator_of(e.numer().coefficient(var, k), e))
}

/// Wraps an algebra error with the step it happened in.
pub fn in_step<T>(step: &str, r: Result<T, AlgebraError>) -> Result<T, ModelError> {
    r.map_err(|e| ModelError::Algebra(step.to_owned(), e))
}
