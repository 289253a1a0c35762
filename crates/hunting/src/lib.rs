//! Nonlinear hunting of rail vehicles: creep saturation, flange contact, the Hopf bifurcation
//! at the linear critical speed, limit cycles and the nonlinear critical speed.
//!
//! Physics below the ledger: it builds on raildyn's derived equations of motion and knows
//! nothing of the paper's claims. It owns
//!
//! * [`creep`]: the creep laws (linear, Shen–Hedrick–Elkins, a smooth cubic one);
//! * [`model`]: [`NonlinearVehicle`], every kind raildyn derives as a [`numeric::VectorField`]
//!   `x' = f(x, V)` with exact Jacobian, `∂f/∂V` and the flange's switching surfaces.

pub mod creep;
pub mod file;
pub mod hopf;
pub mod model;

pub use creep::CreepLaw;
pub use file::{HuntingFileError, HuntingVehicle, NonlinearSpec};
pub use hopf::{HopfPoint, HopfType, hopf_point};
pub use model::{Flange, NonlinearVehicle, Nonlinearity, linear_critical_speed};
