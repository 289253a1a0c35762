//! Wheel–rail profile geometry: rolling-radius-difference functions `Δr(y)`
//! and the equivalent conicity `tan γₑ(ŷ)` of EN 15302 (UIC 519).
//!
//! This crate knows the kinematic geometry of a wheelset on its track, not the
//! dynamics of a vehicle and nothing of any paper's claims. It owns:
//!
//! * **Δr tables** ([`DeltaR`]): CSV `y_mm,dr_mm`, `Δr = r_right − r_left`
//!   against the wheelset's lateral displacement `y` (positive towards the right
//!   wheel), validated line by line ([`InputError`] names the line), linear
//!   between points, never extrapolated;
//! * **equivalent conicity** ([`EquivalentConicity`]): Method 1, Klingel's
//!   formula applied to the wavelength of the nonlinear kinematic motion
//!   (EN 15302 Annex B), and Method 2, the regression of `Δr` over the motion
//!   (Annex C), at any amplitude up to the largest the table supports;
//! * **contact geometry from point profiles** ([`contact`]): wheel and rail profiles
//!   (CSV `y_mm,z_mm`), the contact point on each side for each lateral displacement
//!   (both wheels kept in contact, the roll angle that needs), `Δr(y)`, contact angles,
//!   rolling radii, and the linearised `λ` and `ε` (checked against raildyn's derivation
//!   for two circular arcs);
//! * **a wheelset on its track** ([`geometry`]): the profiles placed by gauge, rail inclination
//!   and back-to-back distance, contact without roll and with the roll that keeps both wheels in
//!   contact, the gravitational stiffness from the contact angles;
//! * **standard profiles** ([`standard`]): the S1002 wheel and the 60E1 rail head generated from
//!   their published definitions (sources cited there).
//!
//! Assumptions: a wheelset without inertia (pure rolling, small yaw), contact
//! points `2e` apart, nominal rolling radius `r₀`; the result does not depend
//! on `e r₀` (derived in [`conicity`]). Lengths are millimetres throughout.
//!
//! # Example
//!
//! A cone of slope `tan γ = 0.05` (`Δr = 2 tan γ · y`) has `tan γₑ = 0.05` at every amplitude:
//!
//! ```
//! use profile::{DeltaR, EquivalentConicity};
//!
//! let text = "# a pure cone\ny_mm,dr_mm\n-10,-1.0\n0,0\n10,1.0\n";
//! let dr = DeltaR::parse(text, "cone.csv")?;
//! let conicity = EquivalentConicity::new(&dr)?;
//! let curve = conicity.curve(0.1);
//! assert_eq!(curve.points.len(), 100);
//! for p in &curve.points {
//!     assert!((p.klingel.unwrap() - 0.05).abs() < 1e-12);
//!     assert!((p.regression.unwrap() - 0.05).abs() < 1e-12);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod conicity;
pub mod contact;
mod delta_r;
pub mod geometry;
mod quadrature;
pub mod standard;
mod table;

pub use conicity::{ConicityCurve, ConicityError, ConicityPoint, EquivalentConicity, Motion, klingel_wavelength};
pub use delta_r::DeltaR;
pub use table::{InputError, read_bounded};
