//! Nonlinear hunting of rail vehicles: creep saturation, flange contact, the Hopf bifurcation
//! at the linear critical speed, limit cycles and the nonlinear critical speed.
//!
//! Physics below the ledger: it builds on raildyn's derived equations of motion and knows
//! nothing of the paper's claims. It owns
//!
//! * [`creep`]: the creep laws (linear, Shen–Hedrick–Elkins, a smooth cubic one);
//! * [`model`]: [`NonlinearVehicle`], every kind raildyn derives as a [`numeric::VectorField`]
//!   `x' = f(x, V)` with exact Jacobian, `∂f/∂V` and the flange's switching surfaces;
//! * [`geometry`]: the optional nonlinear wheel–rail geometry, `Δr(y)` and the gravitational
//!   force from the contact angles of a profile pair (crate `profile`), interpolated monotonically;
//! * [`families`]: every Hopf point of the equilibrium and which linear mode's family a cycle
//!   belongs to.

pub mod branch;
pub mod creep;
pub mod cycles;
pub mod families;
pub mod figures;
pub mod file;
pub mod geometry;
pub mod hopf;
pub mod model;
pub mod ramp;
pub mod study;

pub use creep::CreepLaw;
pub use cycles::{Cycle, EnergyBalance, energy_balance, shoot_cycle};
pub use file::{HuntingFileError, HuntingVehicle, NonlinearSpec};
pub use geometry::{MonotoneCubic, ProfileGeometry, WheelRailGeometry};
pub use hopf::{HopfPoint, HopfType, hopf_point};
pub use model::{Flange, NonlinearVehicle, Nonlinearity, linear_critical_speed};
pub use ramp::{RampDown, RampSettings, ramp_down};
pub use study::{HuntingStudy, study};
