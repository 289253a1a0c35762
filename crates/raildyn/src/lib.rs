//! Rail vehicle dynamics, derived: contact geometry, creepages, generalised forces and
//! Lagrange's equations for any assembly of bodies and connections, and the vehicles built from
//! them; units, non-dimensional groups and vehicle files. Physics only: nothing here knows what
//! the paper printed.
//!
//! It owns
//!
//! * [`assembly`]: bodies (lateral `y`, yaw `ψ`; a point at `x` moves by `y + xψ`) and
//!   connections (longitudinal and lateral spring–damper pairs at `±h`) as data, and their
//!   equations by virtual work and Lagrange;
//! * [`model`]: the paper's wheelset and rigid bogie with their groups, and the flexible bogie,
//!   two-axle vehicle and bogie vehicle ([`model::wheelset`], [`model::bogie`],
//!   [`model::flexible_bogie`], …), each step kept in a [`derivation::Derivation`] so that
//!   reports can print it and claims can cite it;
//! * [`vehicle`] (flat files), [`nested`] (nested files, [`Vehicle`]), [`units`], and
//!   [`wheel_rail`] (f, f′ by Hertz and Kalker; λ from a Δr table; λ, ε, δ₀, l from a profile pair);
//! * critical speeds: symbolic ([`stability`]), exact in speed ([`exact`]) and from the
//!   eigenvalues of the numeric system of any vehicle ([`system`]).
//!
//! Assumptions (those of Wickens 1965 and the vehicles built on them): linear lateral and yaw
//! motion on straight, rigid, level track at constant speed `V`; creep forces `−fγ`, `−f′γ′`
//! per wheel (no spin creep, no saturation); two-arc (or coned) contact geometry with the
//! constant conicity `λ = Rδ₀/(R − R′)` and `ε = l/(R − R′)`; no roll, no gyroscopic terms.

pub mod assembly;
pub mod asymptotics;
pub mod derivation;
pub mod evaluate;
pub mod exact;
pub mod modal_system;
pub mod model;
pub mod nested;
pub mod stability;
pub mod system;
pub mod units;
pub mod vehicle;
pub mod wheel_rail;

pub use derivation::{Derivation, ModelError, Step};
pub use exact::{ExactStability, StabilityBoundary, exact_critical_speed, exact_stability};
pub use model::{Group, Model, PhysicalModel, bogie, bogie_vehicle, flexible_bogie, two_axle_vehicle, wheelset};
pub use nested::{AssemblySpec, Vehicle, VehicleKind};
pub use system::{SymbolicSystem, VehicleSystem};
pub use wheel_rail::{ConicitySource, CreepSource, WheelRailSources};
