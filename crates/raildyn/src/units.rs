//! Unit systems for vehicle files and exact conversion factors to SI.
//!
//! Wickens (1965) states its data in British engineering units (ft, slug, lbf,
//! s); vehicle files may use those or SI (m, kg, N, s). Every quantity in a
//! vehicle file has a [`Dimension`], and [`convert`] moves a value of that
//! dimension between unit systems.
//!
//! The factors are the nearest `f64` to the exact defined values: the foot is
//! exactly 0.3048 m and the pound-force exactly 0.45359237 kg × 9.80665 m/s²
//! = 4.4482216152605 N. Derived factors (slug = lbf·s²/ft, slug·ft² =
//! lbf·s²·ft) are written as literals rather than computed, because computing
//! them from the already-rounded base factors would add a second rounding
//! (`4.4482216152605 / 0.3048` evaluates to 14.593902937206362 in `f64`, one
//! unit in the last place below the nearest value 14.593902937206364). The
//! unit tests below prove each literal is the nearest `f64` to its exact value.

use std::fmt;

use serde::{Deserialize, Serialize};

/// Metres in one foot (exact by the 1959 international yard agreement).
pub const METRES_PER_FOOT: f64 = 0.3048;

/// Newtons in one pound-force: 0.45359237 kg × 9.80665 m/s² (exact).
pub const NEWTONS_PER_POUND_FORCE: f64 = 4.4482216152605;

/// Kilograms in one slug (1 lbf·s²/ft = 4.4482216152605 / 0.3048 kg), nearest `f64`.
pub const KILOGRAMS_PER_SLUG: f64 = 14.593902937206364;

/// kg·m² in one slug·ft² (1 lbf·s²·ft = 4.4482216152605 × 0.3048 kg·m², exactly
/// 1.35581794833140040), nearest `f64`.
pub const KILOGRAM_METRES_SQUARED_PER_SLUG_FOOT_SQUARED: f64 = 1.3558179483314004;

/// Pascals in one lbf/ft² (4.4482216152605 / 0.3048² Pa, exactly 47.880258980335840…), nearest `f64`.
pub const PASCALS_PER_POUND_FORCE_PER_SQUARE_FOOT: f64 = 47.880258980335846;

/// A system of units in which a vehicle file states its quantities.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UnitSystem {
    /// British engineering units used by the paper: ft, slug, lbf, s.
    Imperial,
    /// SI: m, kg, N, s.
    Si,
}

impl UnitSystem {
    /// Every unit system, in the order they are listed in messages.
    pub const ALL: [UnitSystem; 2] = [UnitSystem::Imperial, UnitSystem::Si];

    /// The name used for this system in a vehicle file's `units` key.
    pub fn name(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "imperial",
            UnitSystem::Si => "si",
        }
    }

    /// The unit system whose [`name`](Self::name) is exactly `name`, if any.
    pub fn from_name(name: &str) -> Option<UnitSystem> {
        UnitSystem::ALL.into_iter().find(|system| system.name() == name)
    }

    /// How many SI units one unit of `dimension` in this system is.
    pub fn si_factor(self, dimension: Dimension) -> f64 {
        match self {
            UnitSystem::Si => 1.0,
            UnitSystem::Imperial => dimension.imperial_si_factor(),
        }
    }

    /// The symbol of this system's unit for `dimension`, e.g. `lbf/ft`.
    pub fn unit_symbol(self, dimension: Dimension) -> &'static str {
        use Dimension::*;
        match (self, dimension) {
            (_, Time) => "s",
            (_, Angle) => "rad",
            (UnitSystem::Imperial, Length) => "ft",
            (UnitSystem::Imperial, Mass) => "slug",
            (UnitSystem::Imperial, Force | CreepCoefficient) => "lbf",
            (UnitSystem::Imperial, Speed) => "ft/s",
            (UnitSystem::Imperial, Stiffness) => "lbf/ft",
            (UnitSystem::Imperial, Damping) => "lbf s/ft",
            (UnitSystem::Imperial, MomentOfInertia) => "slug ft^2",
            (UnitSystem::Si, Length) => "m",
            (UnitSystem::Si, Mass) => "kg",
            (UnitSystem::Si, Force | CreepCoefficient) => "N",
            (UnitSystem::Si, Speed) => "m/s",
            (UnitSystem::Si, Stiffness) => "N/m",
            (UnitSystem::Si, Damping) => "N s/m",
            (UnitSystem::Si, MomentOfInertia) => "kg m^2",
            (UnitSystem::Imperial, Pressure) => "lbf/ft^2",
            (UnitSystem::Si, Pressure) => "Pa",
        }
    }
}

impl fmt::Display for UnitSystem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The physical dimension of a vehicle-file quantity, which fixes its
/// conversion factor between unit systems.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dimension {
    /// Length: ft or m.
    Length,
    /// Mass: slug or kg.
    Mass,
    /// Force: lbf or N.
    Force,
    /// Time: s in both systems.
    Time,
    /// Speed, length/time: ft/s or m/s.
    Speed,
    /// Stiffness, force/length: lbf/ft or N/m.
    Stiffness,
    /// Viscous damping, force·time/length: lbf·s/ft or N·s/m.
    Damping,
    /// Moment of inertia, mass·length²: slug·ft² or kg·m².
    MomentOfInertia,
    /// Creep coefficient, force per unit creepage (creepage is a ratio): lbf or N.
    CreepCoefficient,
    /// Plane angle in radians; the same in every system.
    Angle,
    /// Pressure or elastic modulus, force/length²: lbf/ft² or Pa.
    Pressure,
}

impl Dimension {
    /// SI units per imperial unit of this dimension.
    fn imperial_si_factor(self) -> f64 {
        match self {
            Dimension::Length | Dimension::Speed => METRES_PER_FOOT,
            Dimension::Mass => KILOGRAMS_PER_SLUG,
            Dimension::Force | Dimension::CreepCoefficient => NEWTONS_PER_POUND_FORCE,
            Dimension::Time | Dimension::Angle => 1.0,
            // lbf/ft and lbf·s/ft are numerically the slug factor (lbf·s²/ft) with s = 1.
            Dimension::Stiffness | Dimension::Damping => KILOGRAMS_PER_SLUG,
            Dimension::MomentOfInertia => KILOGRAM_METRES_SQUARED_PER_SLUG_FOOT_SQUARED,
            Dimension::Pressure => PASCALS_PER_POUND_FORCE_PER_SQUARE_FOOT,
        }
    }
}

/// Converts `value`, a quantity of `dimension` stated in `from` units, to `to` units.
///
/// Converting within one system returns `value` unchanged; otherwise the
/// result is `value` multiplied (to SI) or divided (from SI) by one factor,
/// so it carries a single rounding.
pub fn convert(value: f64, dimension: Dimension, from: UnitSystem, to: UnitSystem) -> f64 {
    if from == to { value } else { value * from.si_factor(dimension) / to.si_factor(dimension) }
}

/// Converts `value`, a quantity of `dimension` stated in `from` units, to SI.
pub fn to_si(value: f64, dimension: Dimension, from: UnitSystem) -> f64 {
    convert(value, dimension, from, UnitSystem::Si)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(mantissa, exponent)` with `x = mantissa * 2^exponent` for a positive normal `x`.
    fn decompose(x: f64) -> (i128, i32) {
        let bits = x.to_bits();
        let biased_exponent = ((bits >> 52) & 0x7ff) as i32;
        let mantissa = (bits & ((1 << 52) - 1)) | (1 << 52);
        (mantissa as i128, biased_exponent - 1075)
    }

    /// True when `x` is the `f64` nearest to `numerator / denominator`:
    /// the error is under half a unit in the last place.
    fn is_nearest(x: f64, numerator: i128, denominator: i128) -> bool {
        let (mantissa, exponent) = decompose(x);
        assert!(exponent < 0, "test helper handles factors below 2^52 only");
        let scale = 1i128 << -exponent; // x = mantissa / scale, ulp = 1 / scale
        // |mantissa/scale - n/d| < 1/(2 scale)  <=>  2 |mantissa d - n scale| < d
        2 * (mantissa * denominator - numerator * scale).abs() < denominator
    }

    #[test]
    fn factors_are_nearest_to_the_exact_definitions() {
        assert!(is_nearest(METRES_PER_FOOT, 3048, 10_000));
        assert!(is_nearest(NEWTONS_PER_POUND_FORCE, 44_482_216_152_605, 10i128.pow(13)));
        // slug = lbf / ft = (44482216152605e-13) / (3048e-4)
        assert!(is_nearest(KILOGRAMS_PER_SLUG, 44_482_216_152_605, 3048 * 10i128.pow(9)));
        // slug ft^2 = lbf ft = 44482216152605e-13 * 3048e-4
        assert!(is_nearest(KILOGRAM_METRES_SQUARED_PER_SLUG_FOOT_SQUARED, 44_482_216_152_605 * 3048, 10i128.pow(17)));
        // lbf/ft^2 = 44482216152605e-13 / (3048e-4)^2
        assert!(is_nearest(PASCALS_PER_POUND_FORCE_PER_SQUARE_FOOT, 44_482_216_152_605, 9_290_304 * 10i128.pow(5)));
        // The computed quotient is one ulp off, which is why the literal is used.
        assert!(!is_nearest(NEWTONS_PER_POUND_FORCE / METRES_PER_FOOT, 44_482_216_152_605, 3048 * 10i128.pow(9)));
    }

    #[test]
    fn same_system_conversion_is_identity() {
        for system in UnitSystem::ALL {
            assert_eq!(convert(0.1, Dimension::Mass, system, system), 0.1);
        }
    }

    #[test]
    fn names_round_trip() {
        for system in UnitSystem::ALL {
            assert_eq!(UnitSystem::from_name(system.name()), Some(system));
        }
        assert_eq!(UnitSystem::from_name("SI"), None);
    }
}
