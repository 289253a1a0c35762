//! Rail vehicle dynamics: contact geometry, creep, and wheelset and bogie
//! models derived step by step from the physical assumptions of Wickens (1965);
//! units, non-dimensional groups and vehicle files.
//!
//! The models are derived symbolically with the `algebra` crate
//! ([`model::wheelset`], [`model::bogie`]); every step is kept in a
//! [`derivation::Derivation`] so that reports can print it and claims can cite it.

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
