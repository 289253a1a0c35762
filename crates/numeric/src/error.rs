//! The crate's single error type.

use std::fmt;

/// Everything that can go wrong in this crate.
///
/// Every public function validates its input and returns one of these
/// instead of panicking or silently propagating NaN.
#[derive(Debug, Clone, PartialEq)]
pub enum NumericError {
    /// An input (or an intermediate value produced by a caller-supplied
    /// closure) contained NaN or ±∞. `what` names the offending input.
    NonFinite {
        /// Which input was not finite, e.g. `"mass matrix"`.
        what: &'static str,
    },
    /// A parameter or time interval `[lower, upper]` was empty or reversed
    /// (`lower >= upper`).
    InvalidInterval {
        /// Lower end as given.
        lower: f64,
        /// Upper end as given.
        upper: f64,
    },
    /// The mass matrix (or, for a polynomial matrix, the leading coefficient
    /// `A_d`) is singular to working precision: its reciprocal 1-norm
    /// condition number `1 / (‖M‖₁ ‖M⁻¹‖₁)` is below `n·ε`.
    SingularMass {
        /// The reciprocal condition number found (0 when exactly singular).
        reciprocal_condition: f64,
    },
    /// Two sizes that must agree do not.
    DimensionMismatch {
        /// What was being compared, e.g. `"damping matrix rows"`.
        what: &'static str,
        /// The size required.
        expected: usize,
        /// The size found.
        found: usize,
    },
    /// The safeguarded root finder did not reach the requested tolerance
    /// within its iteration budget.
    RootFinderFailed {
        /// Bracket lower end when it gave up.
        lower: f64,
        /// Bracket upper end when it gave up.
        upper: f64,
        /// Iterations performed.
        iterations: usize,
    },
    /// The eigenvalue iteration (ours and nalgebra's fallback) did not
    /// converge.
    EigenSolverFailed {
        /// Order of the matrix.
        dimension: usize,
    },
    /// An argument is outside its documented domain (e.g. a zero step
    /// count, a non-monotonic parameter list, a zero reference amplitude).
    InvalidArgument {
        /// The argument concerned.
        what: &'static str,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// A time integrator could not continue (step size underflow or step
    /// budget exhausted).
    IntegrationFailed {
        /// Time reached when it stopped.
        time: f64,
        /// Why it stopped.
        reason: &'static str,
    },
    /// Newton's method (shooting for a periodic orbit, a continuation corrector) did not meet
    /// its convergence criteria within its iteration budget.
    NewtonDidNotConverge {
        /// Which iteration, e.g. `"periodic-orbit shooting"`.
        what: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// The residual's max-norm at the last iterate.
        residual: f64,
    },
    /// A Newton or bordered linear system is singular to working precision.
    SingularJacobian {
        /// Which system, e.g. `"shooting Jacobian"`.
        what: &'static str,
    },
    /// Shooting found no periodic orbit but (the neighbourhood of) an equilibrium: `f(x₀)`
    /// vanished, or the period left `(0, ∞)`.
    DegenerateOrbit {
        /// What degenerated.
        reason: &'static str,
    },
    /// Continuation of a branch could not go on (the step size fell below its minimum).
    ContinuationFailed {
        /// The parameter value reached.
        parameter: f64,
        /// Why it stopped.
        reason: &'static str,
    },
}

impl fmt::Display for NumericError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { what } => write!(f, "{what} contains a non-finite value (NaN or infinity)"),
            Self::InvalidInterval { lower, upper } => {
                write!(f, "invalid interval [{lower}, {upper}]: lower end must be below upper end")
            }
            Self::SingularMass { reciprocal_condition } => write!(
                f,
                "mass matrix (leading coefficient) is singular to working precision \
                 (reciprocal condition number {reciprocal_condition:e})"
            ),
            Self::DimensionMismatch { what, expected, found } => {
                write!(f, "dimension mismatch in {what}: expected {expected}, found {found}")
            }
            Self::RootFinderFailed { lower, upper, iterations } => {
                write!(f, "root finder did not converge after {iterations} iterations (bracket [{lower}, {upper}])")
            }
            Self::EigenSolverFailed { dimension } => {
                write!(f, "eigenvalue iteration did not converge for a {dimension}x{dimension} matrix")
            }
            Self::InvalidArgument { what, reason } => write!(f, "invalid {what}: {reason}"),
            Self::IntegrationFailed { time, reason } => {
                write!(f, "time integration stopped at t = {time}: {reason}")
            }
            Self::NewtonDidNotConverge { what, iterations, residual } => {
                write!(f, "{what} did not converge in {iterations} Newton iterations (residual {residual:e})")
            }
            Self::SingularJacobian { what } => write!(f, "the {what} is singular to working precision"),
            Self::DegenerateOrbit { reason } => write!(f, "no periodic orbit found: {reason}"),
            Self::ContinuationFailed { parameter, reason } => {
                write!(f, "continuation stopped at parameter {parameter}: {reason}")
            }
        }
    }
}

impl std::error::Error for NumericError {}

/// Shorthand used throughout the crate.
pub type Result<T> = std::result::Result<T, NumericError>;

/// Returns [`NumericError::NonFinite`] naming `what` unless every value is finite.
pub(crate) fn ensure_finite<'a>(values: impl IntoIterator<Item = &'a f64>, what: &'static str) -> Result<()> {
    if values.into_iter().all(|v| v.is_finite()) { Ok(()) } else { Err(NumericError::NonFinite { what }) }
}

/// Returns [`NumericError::DimensionMismatch`] unless `found == expected`.
pub(crate) fn ensure_dimension(what: &'static str, expected: usize, found: usize) -> Result<()> {
    if expected == found { Ok(()) } else { Err(NumericError::DimensionMismatch { what, expected, found }) }
}
