//! Floating-point numerics for dynamical systems: the workbench's independent
//! numeric witness.
//!
//! This crate knows dynamical systems, linear and nonlinear, not railways. It
//! assumes real, finite data (checked: NaN and ∞ are refused) and double
//! precision throughout. It owns:
//!
//! * **State matrices** — `M q'' + C q' + K q = 0` ([`SecondOrderSystem`])
//!   and general matrix polynomials `P(s) = Σ A_k s^k` ([`PolynomialMatrix`],
//!   [`companion_matrix`]) turned into first-order form `x' = A x`;
//! * **Eigen-analysis** — sorted eigenvalues ([`eigenvalues`], with a
//!   stack-allocated balanced Hessenberg/Francis QR up to `n = 32`), right eigenvectors by inverse
//!   iteration ([`eigenvector`]) and mode shapes as amplitude ratios and
//!   phase angles ([`mode_shape`]);
//! * **Critical-parameter search** — every zero crossing of
//!   `max Re λ(A(p))` on an interval, with direction, frequency and mode
//!   shape ([`scan_stability`]);
//! * **Root loci** — eigenvalue branches tracked continuously over a
//!   parameter sweep ([`root_locus`], [`damping_factor`]);
//! * **Modal analysis against speed** — every mode's frequency and damping ratio over a speed
//!   range, the least-damped mode, the speed at which damping falls below a threshold, each
//!   mode's share per body, for any [`SpeedDependentSystem`] ([`modal_sweep`], [`body_shares`]);
//! * **Time integration** — fixed-step RK4 ([`rk4`]) and adaptive
//!   Dormand–Prince 5(4) ([`dopri5`]);
//! * **Vector fields** — `x' = f(x, p)` with exact derivatives and switching surfaces
//!   ([`VectorField`]), the interface of the periodic-orbit machinery;
//! * **Flows with sensitivities and events** — `x(T)`, `Φ(T) = ∂x(T)/∂x₀`, `ξ(T) = ∂x(T)/∂p`
//!   by Dormand–Prince with the variational equations, every switching surface located on the
//!   continuous extension and stepped onto ([`flow`]); the plain flow under a time-dependent
//!   parameter with a per-step observer, for ramps and envelopes ([`simulate`], [`StepView`]);
//! * **Periodic orbits** — single shooting on `(x₀, T)` with a phase condition and the exact
//!   Jacobian ([`find_periodic_orbit`]), Floquet multipliers by deflation of the flow direction
//!   ([`floquet_multipliers`]);
//! * **Continuation** — branches of periodic orbits in `p` by pseudo-arclength from a Hopf point
//!   or a given cycle, through folds of cycles, which are located; every point with its period,
//!   amplitude, multipliers and stability ([`continue_periodic_orbits`], [`Branch`]);
//! * **The bridge from exact algebra** — the coefficient matrices of a polynomial
//!   matrix of the `algebra` crate with its symbols bound ([`coefficient_matrices`]).
//!
//! Conventions: eigenvalues are ordered by descending real part, then
//! descending imaginary part ([`eigenvalue_order`]); `max Re λ ≥ 0` counts as
//! unstable; eigenvectors are scaled so their largest-modulus component is
//! exactly 1. Every fallible function returns [`NumericError`] rather than
//! panicking or passing NaN on.
//!
//! Branch tracking (used by [`root_locus`] and [`scan_stability`]) assigns
//! the eigenvalues at each new parameter to branches by a minimum-cost
//! matching (Hungarian algorithm, [`optimal_assignment`]); the cost of
//! continuing branch `b` with `μ` is `min(|μ − secant prediction_b|²,
//! |μ − last_b|²)`, so branches stay continuous where real parts cross,
//! through near-collisions, and across strongly curved stretches.
//!
//! # Example
//!
//! `q'' + (1 − p) q' + q = 0` loses stability at `p = 1`, oscillating at
//! frequency 1:
//!
//! ```
//! use numeric::{DMatrix, ScanOptions, SecondOrderSystem, StabilityVerdict, scan_stability};
//!
//! let family = |p: f64| {
//!     SecondOrderSystem {
//!         mass: DMatrix::from_element(1, 1, 1.0),
//!         damping: DMatrix::from_element(1, 1, 1.0 - p),
//!         stiffness: DMatrix::from_element(1, 1, 1.0),
//!     }
//!     .state_matrix()
//! };
//! let scan = scan_stability(family, 0.0, 2.0, &ScanOptions::default())?;
//! assert!(matches!(scan.verdict(), StabilityVerdict::LosesStabilityAt(p) if (p - 1.0).abs() < 1e-12));
//! assert!((scan.crossings[0].frequency - 1.0).abs() < 1e-9);
//! # Ok::<(), numeric::NumericError>(())
//! ```

mod continuation;
mod critical;
mod eigen;
mod error;
mod floquet;
mod flow;
mod francis;
mod integrate;
mod interpolation;
mod locus;
mod modal;
mod poly_bridge;
mod shooting;
mod state;
mod tracking;
mod vector_field;

pub use continuation::{
    Amplitude, Branch, BranchPoint, BranchStart, ContinuationOptions, ContinuationScales, Fold, Grazing, StopReason,
    continue_periodic_orbits,
};
pub use critical::{
    Crossing, CrossingDirection, ScanOptions, ScanResolution, StabilityScan, StabilityVerdict, scan_stability,
    scan_stability_parallel,
};
pub use eigen::{
    COUNTED_ORDER, EigenPair, ModeShape, eigenpairs, eigenvalue_order, eigenvalue_solves, eigenvalues,
    eigenvalues_fixed, eigenvector, mode_shape, spectral_abscissa,
};
pub use error::{NumericError, Result};
pub use floquet::{FloquetMultipliers, floquet_multipliers};
pub use flow::{
    Extremum, Flow, FlowOptions, IntegrationStatistics, Simulation, StateRange, StepView, SwitchingEvent, flow,
    simulate,
};
pub use integrate::{Dopri5Options, Trajectory, dopri5, linear, rk4};
pub use locus::{RootLocus, damping_factor, root_locus, root_locus_parallel};
pub use modal::{
    MinimumDamping, ModalPoint, ModalSweep, SpeedDependentSystem, ThresholdCrossing, body_shares, damping_ratio,
    modal_sweep,
};
pub use poly_bridge::coefficient_matrices;
pub use shooting::{PeriodicOrbit, ShootingOptions, find_periodic_orbit};
pub use state::{PolynomialMatrix, SecondOrderSystem, companion_matrix};
pub use tracking::optimal_assignment;
pub use vector_field::VectorField;

/// Re-exported so callers need not depend on the exact versions.
pub use nalgebra::{DMatrix, DVector};
/// Re-exported so callers need not depend on the exact versions.
pub use num_complex::Complex64;

/// Seeded uniform samples in `[0, 1)` for the unit tests (xorshift64, 53-bit mantissas): the same
/// sequence on every run and platform.
#[cfg(test)]
pub(crate) fn seeded_uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}
