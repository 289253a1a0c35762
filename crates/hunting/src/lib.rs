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
//!   belongs to;
//! * [`file`] (the `[nonlinear]` table), [`hopf`] (the Hopf type by averaging and Kuznetsov's
//!   l₁), [`cycles`] (shooting, amplitude, energy balance), [`branch`] (continuation through folds
//!   and grazings), [`ramp`] (ramp-downs), [`study`] (the whole study) and [`figures`].
//!
//! Assumptions (raildyn's, see [`model`], except the linearity of the creep law, the absence of
//! the flange and, with profiles, the linearity of the geometry): small displacements and yaw, no
//! spin creep, no roll degree of freedom; the contact points stay at `±l` on the rails; the creep
//! forces are horizontal, and each wheel carries half the axle load (`N = W/2`) for the friction
//! limit `μN`; flange contact is a lateral spring `k_f` beyond the flangeway clearance `δ`; the
//! track is straight, rigid and level. The equations are those of a constant speed; a ramp-down
//! varies `V` in them slowly with time.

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
