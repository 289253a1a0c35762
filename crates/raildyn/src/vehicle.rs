//! Vehicle files: a wheelset or bogie described in TOML, in SI or the paper's
//! imperial units.
//!
//! A file names its `model` (`"wheelset"` or `"bogie"`), its `units`
//! (`"imperial"`: ft, slug, lbf, s; or `"si"`: m, kg, N, s) and the physical
//! parameters of Wickens (1965), one key per parameter (see [`VehicleKey`]):
//!
//! ```toml
//! model = "wheelset"
//! units = "imperial"
//! reference_speed = 100.0       # V0
//! rolling_radius = 1.75         # r0
//! contact_half_distance = 2.5   # l
//! suspension_half_span = 3.25   # d
//! wheelset_mass = 90.0          # m
//! wheelset_yaw_inertia = 360.0  # C
//! axle_load = 9300.0            # W
//! k_longitudinal = 5000.0       # k1, per side
//! k_lateral = 5000.0            # k2, per side
//! c_longitudinal = 0.0          # d1, per side, optional (default 0)
//! c_lateral = 0.0               # d2, per side, optional (default 0)
//! creep_longitudinal = 3.0e6    # f
//! creep_lateral = 3.0e6         # f'
//! tread_radius = 0.787          # R, or "inf" for a coned wheel
//! rail_head_radius = 0.690      # R'
//! contact_angle = 0.05          # delta0, rad
//! ```
//!
//! A bogie file adds `bogie_mass` (γm, the frame with both wheelsets),
//! `bogie_yaw_inertia` (j̄ml²) and `semi_wheelbase` (βl).
//!
//! `creep = "kalker"` (with `youngs_modulus`, `poisson_ratio`) may replace the two
//! creep coefficients, and `delta_r_file` (with `conicity_amplitude_mm`) the contact
//! angle: see [`crate::wheel_rail`], which computes them before the keys are read.
//!
//! Reading a file checks everything it can and reports every problem at once
//! in a [`VehicleFileError`]; a [`VehicleSpec`] therefore always holds a
//! complete, physically admissible vehicle whose values stay admissible when
//! converted to the other unit system. A TOML syntax error stops parsing, so
//! it is reported alone.

use std::fmt;
use std::path::Path;

use crate::units::{Dimension, UnitSystem, convert};
use crate::wheel_rail::WheelRailSources;

/// Largest contact angle δ0 accepted, in radians. The theory linearises in δ0
/// (products of δ0 with the displacements are dropped), so δ0 must be small.
pub const MAX_CONTACT_ANGLE: f64 = 0.5;

/// Relative slack in the bogie mass and inertia checks, so that values which are equal
/// on paper are not rejected after a unit conversion rounds them apart.
const BOGIE_CHECK_SLACK: f64 = 1e-9;

/// Longest excerpt of a user string quoted in a message.
const QUOTE_LIMIT: usize = 40;

/// Which of the paper's two systems a vehicle file describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// A single elastically restrained wheelset, equations (1)–(9).
    Wheelset,
    /// Two wheelsets in a rigid frame, equations (41)–(44).
    Bogie,
}

impl ModelKind {
    /// Every model kind, in the order they are listed in messages.
    pub const ALL: [ModelKind; 2] = [ModelKind::Wheelset, ModelKind::Bogie];

    /// The name used for this model in a vehicle file's `model` key.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Wheelset => "wheelset",
            ModelKind::Bogie => "bogie",
        }
    }

    /// The model kind whose [`name`](Self::name) is exactly `name`, if any.
    pub fn from_name(name: &str) -> Option<ModelKind> {
        ModelKind::ALL.into_iter().find(|model| model.name() == name)
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Radius of curvature R of the wheel tread in the transverse plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TreadRadius {
    /// A profiled (worn, concave) tread of this radius, in the file's length unit.
    Finite(f64),
    /// A coned tread: R is infinite, so the effective conicity λ is δ0 and
    /// there is no gravitational stiffness (`"inf"` in a file).
    Coned,
}

impl TreadRadius {
    /// The radius, with [`f64::INFINITY`] for a coned tread; formulas such as
    /// λ = Rδ0/(R − R') are best evaluated as δ0/(1 − R'/R) so that this works.
    pub fn to_f64(self) -> f64 {
        match self {
            TreadRadius::Finite(radius) => radius,
            TreadRadius::Coned => f64::INFINITY,
        }
    }

    /// The radius of a profiled tread, or `None` for a coned one.
    pub fn finite(self) -> Option<f64> {
        match self {
            TreadRadius::Finite(radius) => Some(radius),
            TreadRadius::Coned => None,
        }
    }

    fn from_f64(radius: f64) -> TreadRadius {
        if radius == f64::INFINITY { TreadRadius::Coned } else { TreadRadius::Finite(radius) }
    }
}

/// The numeric keys of a vehicle file (everything except `model` and `units`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VehicleKey {
    /// `reference_speed`, V0: the speed scale of the non-dimensional groups.
    ReferenceSpeed,
    /// `rolling_radius`, r0: tread circle radius, wheelset central.
    RollingRadius,
    /// `contact_half_distance`, l: half the distance between the contact points.
    ContactHalfDistance,
    /// `suspension_half_span`, d: half the lateral spacing of the longitudinal springs.
    SuspensionHalfSpan,
    /// `wheelset_mass`, m: mass of one wheelset, the mass scale of the groups.
    WheelsetMass,
    /// `wheelset_yaw_inertia`, C: yaw moment of inertia of one wheelset.
    WheelsetYawInertia,
    /// `axle_load`, W.
    AxleLoad,
    /// `k_longitudinal`, k1: longitudinal suspension stiffness, per side.
    KLongitudinal,
    /// `k_lateral`, k2: lateral suspension stiffness, per side.
    KLateral,
    /// `c_longitudinal`, d1: longitudinal viscous suspension damping, per side; default 0.
    CLongitudinal,
    /// `c_lateral`, d2: lateral viscous suspension damping, per side; default 0.
    CLateral,
    /// `creep_longitudinal`, f: longitudinal creep coefficient.
    CreepLongitudinal,
    /// `creep_lateral`, f': lateral creep coefficient.
    CreepLateral,
    /// `tread_radius`, R: transverse radius of curvature of the wheel tread, or `"inf"`.
    TreadRadius,
    /// `rail_head_radius`, R': transverse radius of curvature of the rail head.
    RailHeadRadius,
    /// `contact_angle`, δ0: slope of the contact plane, wheelset central, in radians.
    ContactAngle,
    /// `bogie_mass`, γm: bogie frame together with both wheelsets (bogie only).
    BogieMass,
    /// `bogie_yaw_inertia`, j̄ml²: yaw inertia of frame and both wheelsets (bogie only).
    BogieYawInertia,
    /// `semi_wheelbase`, βl: half the bogie wheelbase (bogie only).
    SemiWheelbase,
}

/// How a key's value is checked.
#[derive(Clone, Copy)]
pub(crate) enum ValueRule {
    /// Finite and > 0.
    Positive,
    /// Finite and >= 0 (the suspension dampings, which may be absent).
    NonNegative,
    /// Finite and > 0, or +infinity for a coned wheel.
    TreadRadius,
    /// Finite, > 0 and at most [`MAX_CONTACT_ANGLE`].
    SmallAngle,
}

/// When a key must appear.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Presence {
    Required,
    /// Optional; absent means zero.
    DefaultZero,
    /// Required in a bogie file, forbidden in a wheelset file.
    BogieOnly,
}

/// Everything the reader knows about one key.
pub(crate) struct KeyInfo {
    name: &'static str,
    pub(crate) symbol: &'static str,
    pub(crate) meaning: &'static str,
    pub(crate) dimension: Dimension,
    pub(crate) rule: ValueRule,
    presence: Presence,
}

impl VehicleKey {
    /// Number of numeric keys.
    pub const COUNT: usize = 19;

    /// Every numeric key, in the order a vehicle file lists them.
    pub const ALL: [VehicleKey; VehicleKey::COUNT] = [
        VehicleKey::ReferenceSpeed,
        VehicleKey::RollingRadius,
        VehicleKey::ContactHalfDistance,
        VehicleKey::SuspensionHalfSpan,
        VehicleKey::WheelsetMass,
        VehicleKey::WheelsetYawInertia,
        VehicleKey::AxleLoad,
        VehicleKey::KLongitudinal,
        VehicleKey::KLateral,
        VehicleKey::CLongitudinal,
        VehicleKey::CLateral,
        VehicleKey::CreepLongitudinal,
        VehicleKey::CreepLateral,
        VehicleKey::TreadRadius,
        VehicleKey::RailHeadRadius,
        VehicleKey::ContactAngle,
        VehicleKey::BogieMass,
        VehicleKey::BogieYawInertia,
        VehicleKey::SemiWheelbase,
    ];

    pub(crate) fn info(self) -> KeyInfo {
        use Dimension::*;
        use Presence::*;
        use ValueRule::*;
        let (name, symbol, meaning, dimension, rule, presence) = match self {
            VehicleKey::ReferenceSpeed => ("reference_speed", "V0", "reference speed", Speed, Positive, Required),
            VehicleKey::RollingRadius => {
                ("rolling_radius", "r0", "tread circle radius, wheelset central", Length, Positive, Required)
            }
            VehicleKey::ContactHalfDistance => {
                ("contact_half_distance", "l", "half distance between the contact points", Length, Positive, Required)
            }
            VehicleKey::SuspensionHalfSpan => {
                ("suspension_half_span", "d", "half span of the longitudinal springs", Length, Positive, Required)
            }
            VehicleKey::WheelsetMass => ("wheelset_mass", "m", "mass of one wheelset", Mass, Positive, Required),
            VehicleKey::WheelsetYawInertia => (
                "wheelset_yaw_inertia",
                "C",
                "yaw moment of inertia of one wheelset",
                MomentOfInertia,
                Positive,
                Required,
            ),
            VehicleKey::AxleLoad => ("axle_load", "W", "axle load", Force, Positive, Required),
            VehicleKey::KLongitudinal => {
                ("k_longitudinal", "k1", "longitudinal suspension stiffness per side", Stiffness, Positive, Required)
            }
            VehicleKey::KLateral => {
                ("k_lateral", "k2", "lateral suspension stiffness per side", Stiffness, Positive, Required)
            }
            VehicleKey::CLongitudinal => (
                "c_longitudinal",
                "d1",
                "longitudinal viscous suspension damping per side",
                Damping,
                NonNegative,
                DefaultZero,
            ),
            VehicleKey::CLateral => {
                ("c_lateral", "d2", "lateral viscous suspension damping per side", Damping, NonNegative, DefaultZero)
            }
            VehicleKey::CreepLongitudinal => {
                ("creep_longitudinal", "f", "longitudinal creep coefficient", CreepCoefficient, Positive, Required)
            }
            VehicleKey::CreepLateral => {
                ("creep_lateral", "f'", "lateral creep coefficient", CreepCoefficient, Positive, Required)
            }
            VehicleKey::TreadRadius => (
                "tread_radius",
                "R",
                "radius of curvature of the wheel tread, \"inf\" if coned",
                Length,
                ValueRule::TreadRadius,
                Required,
            ),
            VehicleKey::RailHeadRadius => {
                ("rail_head_radius", "R'", "radius of curvature of the rail head", Length, Positive, Required)
            }
            VehicleKey::ContactAngle => {
                ("contact_angle", "delta0", "contact plane angle, wheelset central", Angle, SmallAngle, Required)
            }
            VehicleKey::BogieMass => {
                ("bogie_mass", "gamma*m", "mass of the bogie frame with both wheelsets", Mass, Positive, BogieOnly)
            }
            VehicleKey::BogieYawInertia => (
                "bogie_yaw_inertia",
                "jbar*m*l^2",
                "yaw inertia of the bogie frame with both wheelsets",
                MomentOfInertia,
                Positive,
                BogieOnly,
            ),
            VehicleKey::SemiWheelbase => {
                ("semi_wheelbase", "beta*l", "half the bogie wheelbase", Length, Positive, BogieOnly)
            }
        };
        KeyInfo { name, symbol, meaning, dimension, rule, presence }
    }

    /// The key as written in a vehicle file, e.g. `k_lateral`.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The paper's symbol for the quantity, in ASCII, e.g. `k2` or `R'`.
    pub fn symbol(self) -> &'static str {
        self.info().symbol
    }

    /// A short description of the quantity.
    pub fn meaning(self) -> &'static str {
        self.info().meaning
    }

    /// The quantity's physical dimension, which fixes its unit conversion.
    pub fn dimension(self) -> Dimension {
        self.info().dimension
    }

    /// True for the keys that only a bogie file has.
    pub fn is_bogie_key(self) -> bool {
        self.info().presence == Presence::BogieOnly
    }

    /// True for the keys that may be left out (they default to zero).
    pub fn is_optional(self) -> bool {
        self.info().presence == Presence::DefaultZero
    }

    /// The key written as `name` in a file, if any.
    pub fn from_name(name: &str) -> Option<VehicleKey> {
        VehicleKey::ALL.into_iter().find(|key| key.name() == name)
    }
}

/// The string-valued keys.
const MODEL_KEY: &str = "model";
const UNITS_KEY: &str = "units";

/// Every key a vehicle file may contain, for suggestions and messages.
/// Tables a vehicle file may hold for readers other than this module's, which it leaves to them:
/// `[nonlinear]`, the hunting crate's creep-saturation and flange data. Only a table is left;
/// `nonlinear = 3` is still an unknown key here.
pub const EXTENSION_TABLES: &[&str] = &["nonlinear"];

/// True for a table named in [`EXTENSION_TABLES`].
pub(crate) fn is_extension_table(key: &str, value: &toml::Value) -> bool {
    value.is_table() && EXTENSION_TABLES.contains(&key)
}

fn accepted_key_names() -> impl Iterator<Item = &'static str> {
    [MODEL_KEY, UNITS_KEY]
        .into_iter()
        .chain(VehicleKey::ALL.into_iter().map(VehicleKey::name))
        .chain(crate::wheel_rail::SOURCE_KEYS)
}

/// The text of a vehicle file and its name for messages; an oversized file is refused before it is
/// read (it may be a device or a huge log).
/// (Public so that readers of the extension tables, e.g. hunting's `[nonlinear]`, read alike.)
pub fn read_vehicle_file(path: &Path) -> Result<(String, String), VehicleFileError> {
    let file_name = path.display().to_string();
    let refuse = |kind| Err(VehicleFileError { file: file_name.clone(), problems: vec![Problem::new("", kind)] });
    if let Ok(meta) = std::fs::metadata(path)
        && meta.is_file()
        && meta.len() > MAX_FILE_BYTES as u64
    {
        return refuse(ProblemKind::TooLarge { bytes: meta.len() });
    }
    match profile::read_bounded(path, MAX_FILE_BYTES as u64) {
        Ok(Some(text)) => Ok((text, file_name)),
        // A device or a file that grew: more than the limit was there to read.
        Ok(None) => refuse(ProblemKind::TooLarge { bytes: MAX_FILE_BYTES as u64 + 1 }),
        Err(io_error) => refuse(ProblemKind::Unreadable { message: io_error.to_string() }),
    }
}

/// The folder that file names inside the vehicle file `file_name` are relative to.
pub(crate) fn base_folder(file_name: &str) -> std::path::PathBuf {
    Path::new(file_name).parent().map_or_else(std::path::PathBuf::new, Path::to_path_buf)
}

/// The bogie-only quantities of a bogie file, in the file's units.
#[derive(Clone, Debug, PartialEq)]
pub struct BogieSpec {
    bogie_mass: f64,
    bogie_yaw_inertia: f64,
    semi_wheelbase: f64,
}

impl BogieSpec {
    /// γm: mass of the bogie frame together with both wheelsets.
    pub fn bogie_mass(&self) -> f64 {
        self.bogie_mass
    }

    /// j̄ml²: yaw moment of inertia of the frame together with both wheelsets.
    pub fn bogie_yaw_inertia(&self) -> f64 {
        self.bogie_yaw_inertia
    }

    /// βl: half the bogie wheelbase.
    pub fn semi_wheelbase(&self) -> f64 {
        self.semi_wheelbase
    }
}

/// A validated wheelset or bogie, every quantity in the units of [`units`](Self::units).
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleSpec {
    units: UnitSystem,
    reference_speed: f64,
    rolling_radius: f64,
    contact_half_distance: f64,
    suspension_half_span: f64,
    wheelset_mass: f64,
    wheelset_yaw_inertia: f64,
    axle_load: f64,
    k_longitudinal: f64,
    k_lateral: f64,
    c_longitudinal: f64,
    c_lateral: f64,
    creep_longitudinal: f64,
    creep_lateral: f64,
    tread_radius: TreadRadius,
    rail_head_radius: f64,
    contact_angle: f64,
    /// Present exactly for a bogie, so the model kind cannot disagree with the data.
    bogie: Option<BogieSpec>,
    /// Where f, f′ and λ came from.
    sources: WheelRailSources,
}

/// One optional value per [`VehicleKey`], indexed by `key as usize`; a coned
/// tread radius is `f64::INFINITY`.
type KeyValues = [Option<f64>; VehicleKey::COUNT];

impl VehicleSpec {
    /// Reads a vehicle from TOML text; `file_name` only labels the messages.
    pub fn from_toml_str(text: &str, file_name: &str) -> Result<VehicleSpec, VehicleFileError> {
        let error = |problems| VehicleFileError { file: file_name.to_string(), problems };
        let mut table = parse_table(text, file_name)?;
        let mut problems = Vec::new();
        let model_names = ModelKind::ALL.map(ModelKind::name);
        let model = read_name(&table, MODEL_KEY, &model_names, &mut problems, |found| {
            ModelKind::from_name(found).ok_or_else(|| ProblemKind::UnknownModel { found: found.to_string() })
        });
        let unit_names = UnitSystem::ALL.map(UnitSystem::name);
        let units = read_name(&table, UNITS_KEY, &unit_names, &mut problems, |found| {
            UnitSystem::from_name(found).ok_or_else(|| ProblemKind::UnknownUnits { found: found.to_string() })
        });
        // Creep coefficients and conicity computed from the contact replace their source keys first.
        let sources = crate::wheel_rail::resolve(&mut table, "", units, &base_folder(file_name), &mut problems);
        let values = read_values(&table, model, units, &mut problems);
        // Unknown keys: the first few named (with a suggestion where one is close), the rest
        // counted, and the accepted keys listed once, so that the message stays readable
        // (and quick to make) whatever the file holds.
        let unknown: Vec<&String> = table
            .iter()
            .filter(|(key, value)| !accepted_key_names().any(|name| name == *key) && !is_extension_table(key, value))
            .map(|(key, _)| key)
            .collect();
        let mut unsuggested = false;
        for key in unknown.iter().take(MAX_UNKNOWN_KEYS_NAMED) {
            let suggestion = suggest_key(key).map(str::to_string);
            unsuggested |= suggestion.is_none();
            problems.push(Problem::new(key, ProblemKind::UnknownKey { suggestion }));
        }
        if unknown.len() > MAX_UNKNOWN_KEYS_NAMED {
            problems
                .push(Problem::new("", ProblemKind::MoreUnknownKeys { count: unknown.len() - MAX_UNKNOWN_KEYS_NAMED }));
        }
        if unsuggested || unknown.len() > MAX_UNKNOWN_KEYS_NAMED {
            problems.push(Problem::new("", ProblemKind::AcceptedKeys));
        }
        problems.extend(check_relations(&values, units));
        let (Some(model), Some(units)) = (model, units) else {
            // A missing or unknown model or units has been reported above.
            return Err(error(problems));
        };
        if problems.is_empty() {
            // Accept only vehicles that stay admissible in every unit system,
            // so that `to_units` always yields a valid spec (no overflow to
            // infinity, underflow to zero, or R and R' rounding together).
            for other in UnitSystem::ALL.into_iter().filter(|&other| other != units) {
                problems.extend(representability_problems(&values, units, other));
            }
        }
        match VehicleSpec::from_values(units, model, &values) {
            Some(spec) if problems.is_empty() => Ok(spec.with_sources(sources)),
            _ => Err(error(problems)),
        }
    }

    /// The same vehicle, recording where its wheel–rail inputs came from.
    pub(crate) fn with_sources(mut self, sources: WheelRailSources) -> VehicleSpec {
        self.sources = sources;
        self
    }

    /// Where f, f′ and the conicity came from: given, or computed from the contact
    /// ([`crate::wheel_rail`]). [`to_toml_string`](Self::to_toml_string) writes the numbers only.
    pub fn wheel_rail_sources(&self) -> &WheelRailSources {
        &self.sources
    }

    /// Reads a vehicle file; messages are labelled with the path as given.
    pub fn from_file(path: impl AsRef<Path>) -> Result<VehicleSpec, VehicleFileError> {
        let (text, file_name) = read_vehicle_file(path.as_ref())?;
        VehicleSpec::from_toml_str(&text, &file_name)
    }

    /// Writes the vehicle as a vehicle file that [`from_toml_str`](Self::from_toml_str)
    /// reads back to an equal spec. Numbers use the shortest representation
    /// that round-trips, and every key carries a comment with its symbol and unit.
    pub fn to_toml_string(&self) -> String {
        let mut text = format!("model = \"{}\"\nunits = \"{}\"\n\n", self.model(), self.units);
        for key in VehicleKey::ALL {
            let Some(value) = self.value(key) else {
                continue;
            };
            if key == VehicleKey::BogieMass {
                text.push_str("\n# bogie\n");
            }
            let assignment = if value == f64::INFINITY {
                format!("{} = \"inf\"", key.name())
            } else {
                format!("{} = {value:?}", key.name())
            };
            text.push_str(&format!(
                "{assignment:<44}# {}: {} [{}]\n",
                key.symbol(),
                key.meaning(),
                self.units.unit_symbol(key.dimension())
            ));
        }
        text
    }

    /// The same vehicle with every quantity converted to `units`.
    pub fn to_units(&self, units: UnitSystem) -> VehicleSpec {
        let mut converted: KeyValues = [None; VehicleKey::COUNT];
        for key in VehicleKey::ALL {
            converted[key as usize] = self.value(key).map(|value| convert(value, key.dimension(), self.units, units));
        }
        VehicleSpec::from_values(units, self.model(), &converted)
            .expect("converting a complete spec keeps every key")
            .with_sources(self.sources.clone())
    }

    /// The value of `key` in this spec's units: `None` for a bogie key of a
    /// wheelset, [`f64::INFINITY`] for the tread radius of a coned wheel.
    pub fn value(&self, key: VehicleKey) -> Option<f64> {
        let bogie = self.bogie.as_ref();
        Some(match key {
            VehicleKey::ReferenceSpeed => self.reference_speed,
            VehicleKey::RollingRadius => self.rolling_radius,
            VehicleKey::ContactHalfDistance => self.contact_half_distance,
            VehicleKey::SuspensionHalfSpan => self.suspension_half_span,
            VehicleKey::WheelsetMass => self.wheelset_mass,
            VehicleKey::WheelsetYawInertia => self.wheelset_yaw_inertia,
            VehicleKey::AxleLoad => self.axle_load,
            VehicleKey::KLongitudinal => self.k_longitudinal,
            VehicleKey::KLateral => self.k_lateral,
            VehicleKey::CLongitudinal => self.c_longitudinal,
            VehicleKey::CLateral => self.c_lateral,
            VehicleKey::CreepLongitudinal => self.creep_longitudinal,
            VehicleKey::CreepLateral => self.creep_lateral,
            VehicleKey::TreadRadius => self.tread_radius.to_f64(),
            VehicleKey::RailHeadRadius => self.rail_head_radius,
            VehicleKey::ContactAngle => self.contact_angle,
            VehicleKey::BogieMass => bogie?.bogie_mass,
            VehicleKey::BogieYawInertia => bogie?.bogie_yaw_inertia,
            VehicleKey::SemiWheelbase => bogie?.semi_wheelbase,
        })
    }

    /// Builds a spec from values that have all been checked; `None` if a key
    /// the model needs is absent.
    fn from_values(units: UnitSystem, model: ModelKind, values: &KeyValues) -> Option<VehicleSpec> {
        let get = |key: VehicleKey| values[key as usize];
        let bogie = match model {
            ModelKind::Wheelset => None,
            ModelKind::Bogie => Some(BogieSpec {
                bogie_mass: get(VehicleKey::BogieMass)?,
                bogie_yaw_inertia: get(VehicleKey::BogieYawInertia)?,
                semi_wheelbase: get(VehicleKey::SemiWheelbase)?,
            }),
        };
        Some(VehicleSpec {
            units,
            reference_speed: get(VehicleKey::ReferenceSpeed)?,
            rolling_radius: get(VehicleKey::RollingRadius)?,
            contact_half_distance: get(VehicleKey::ContactHalfDistance)?,
            suspension_half_span: get(VehicleKey::SuspensionHalfSpan)?,
            wheelset_mass: get(VehicleKey::WheelsetMass)?,
            wheelset_yaw_inertia: get(VehicleKey::WheelsetYawInertia)?,
            axle_load: get(VehicleKey::AxleLoad)?,
            k_longitudinal: get(VehicleKey::KLongitudinal)?,
            k_lateral: get(VehicleKey::KLateral)?,
            c_longitudinal: get(VehicleKey::CLongitudinal)?,
            c_lateral: get(VehicleKey::CLateral)?,
            creep_longitudinal: get(VehicleKey::CreepLongitudinal)?,
            creep_lateral: get(VehicleKey::CreepLateral)?,
            tread_radius: TreadRadius::from_f64(get(VehicleKey::TreadRadius)?),
            rail_head_radius: get(VehicleKey::RailHeadRadius)?,
            contact_angle: get(VehicleKey::ContactAngle)?,
            bogie,
            sources: WheelRailSources::default(),
        })
    }

    /// Wheelset or bogie.
    pub fn model(&self) -> ModelKind {
        match self.bogie {
            None => ModelKind::Wheelset,
            Some(_) => ModelKind::Bogie,
        }
    }

    /// The unit system every quantity of this spec is stated in.
    pub fn units(&self) -> UnitSystem {
        self.units
    }

    /// V0: reference speed of the non-dimensional groups.
    pub fn reference_speed(&self) -> f64 {
        self.reference_speed
    }

    /// r0: tread circle radius with the wheelset central.
    pub fn rolling_radius(&self) -> f64 {
        self.rolling_radius
    }

    /// l: half the distance between the two contact points.
    pub fn contact_half_distance(&self) -> f64 {
        self.contact_half_distance
    }

    /// d: half the lateral span of the longitudinal suspension springs.
    pub fn suspension_half_span(&self) -> f64 {
        self.suspension_half_span
    }

    /// m: mass of one wheelset.
    pub fn wheelset_mass(&self) -> f64 {
        self.wheelset_mass
    }

    /// C: yaw moment of inertia of one wheelset.
    pub fn wheelset_yaw_inertia(&self) -> f64 {
        self.wheelset_yaw_inertia
    }

    /// W: axle load.
    pub fn axle_load(&self) -> f64 {
        self.axle_load
    }

    /// k1: longitudinal suspension stiffness, per side.
    pub fn k_longitudinal(&self) -> f64 {
        self.k_longitudinal
    }

    /// k2: lateral suspension stiffness, per side.
    pub fn k_lateral(&self) -> f64 {
        self.k_lateral
    }

    /// d1: longitudinal viscous suspension damping, per side (zero if not given).
    pub fn c_longitudinal(&self) -> f64 {
        self.c_longitudinal
    }

    /// d2: lateral viscous suspension damping, per side (zero if not given).
    pub fn c_lateral(&self) -> f64 {
        self.c_lateral
    }

    /// f: longitudinal creep coefficient.
    pub fn creep_longitudinal(&self) -> f64 {
        self.creep_longitudinal
    }

    /// f': lateral creep coefficient.
    pub fn creep_lateral(&self) -> f64 {
        self.creep_lateral
    }

    /// R: radius of curvature of the wheel tread; always greater than R' when finite.
    pub fn tread_radius(&self) -> TreadRadius {
        self.tread_radius
    }

    /// R': radius of curvature of the rail head.
    pub fn rail_head_radius(&self) -> f64 {
        self.rail_head_radius
    }

    /// δ0: contact plane angle with the wheelset central, in radians.
    pub fn contact_angle(&self) -> f64 {
        self.contact_angle
    }

    /// The bogie-only quantities, present exactly when the model is a bogie.
    pub fn bogie(&self) -> Option<&BogieSpec> {
        self.bogie.as_ref()
    }
}

/// Reads the string key `key` (model or units), whose accepted values are
/// `accepted`, and parses it with `parse`.
pub(crate) fn read_name<T>(
    table: &toml::Table,
    key: &str,
    accepted: &[&str],
    problems: &mut Vec<Problem>,
    parse: impl FnOnce(&str) -> Result<T, ProblemKind>,
) -> Option<T> {
    let outcome = match table.get(key) {
        None => Err(ProblemKind::MissingKey { expected: format!("one of {}", quoted_list(accepted)) }),
        Some(toml::Value::String(found)) => parse(found),
        Some(other) => Err(ProblemKind::WrongType { expected: "a string".to_string(), found: describe_value(other) }),
    };
    outcome.map_err(|kind| problems.push(Problem::new(key, kind))).ok()
}

/// Reads and checks every numeric key. Bogie keys are required only when the
/// model is known to be a bogie, and rejected when it is known to be a wheelset;
/// `units`, when known, names the unit of a missing key.
fn read_values(
    table: &toml::Table,
    model: Option<ModelKind>,
    units: Option<UnitSystem>,
    problems: &mut Vec<Problem>,
) -> KeyValues {
    let mut values: KeyValues = [None; VehicleKey::COUNT];
    for key in VehicleKey::ALL {
        let info = key.info();
        let outcome = match (table.get(info.name), info.presence, model) {
            (Some(_), Presence::BogieOnly, Some(ModelKind::Wheelset)) => Err(ProblemKind::BogieKeyInWheelsetFile),
            (Some(value), _, _) => read_number(key, value),
            (None, Presence::DefaultZero, _) => Ok(0.0),
            (None, Presence::Required, _) | (None, Presence::BogieOnly, Some(ModelKind::Bogie)) => {
                let mut expected = format!("{}, {}", info.symbol, info.meaning);
                if let Some(units) = units {
                    expected.push_str(&format!(", in {}", units.unit_symbol(info.dimension)));
                }
                if info.presence == Presence::BogieOnly {
                    expected.push_str("; required when model = \"bogie\"");
                }
                Err(ProblemKind::MissingKey { expected })
            }
            (None, Presence::BogieOnly, _) => continue,
        };
        match outcome {
            Ok(value) => values[key as usize] = Some(value),
            Err(kind) => problems.push(Problem::new(info.name, kind)),
        }
    }
    values
}

/// Converts a TOML value to a number and checks it against the key's rule.
pub(crate) fn read_number(key: VehicleKey, value: &toml::Value) -> Result<f64, ProblemKind> {
    let rule = key.info().rule;
    let number = match value {
        toml::Value::Float(number) => *number,
        // Integers are accepted as numbers (`axle_load = 9300`).
        toml::Value::Integer(integer) => *integer as f64,
        toml::Value::String(text) if matches!(rule, ValueRule::TreadRadius) && text == "inf" => f64::INFINITY,
        other => {
            let expected = match rule {
                ValueRule::TreadRadius => "a number or the string \"inf\" (coned wheel)",
                _ => "a number",
            };
            return Err(ProblemKind::WrongType { expected: expected.to_string(), found: describe_value(other) });
        }
    };
    check_value(rule, number)
}

/// Checks one number against a rule, returning it with -0 normalised to 0.
pub(crate) fn check_value(rule: ValueRule, value: f64) -> Result<f64, ProblemKind> {
    let coned_tread = matches!(rule, ValueRule::TreadRadius) && value == f64::INFINITY;
    if value.is_nan() || (value.is_infinite() && !coned_tread) {
        return Err(ProblemKind::NonFinite { value });
    }
    match rule {
        ValueRule::NonNegative if value < 0.0 => Err(ProblemKind::Negative { value }),
        ValueRule::NonNegative => Ok(value + 0.0), // -0.0 + 0.0 == +0.0
        _ if value <= 0.0 => Err(ProblemKind::NotPositive { value }),
        ValueRule::SmallAngle if value > MAX_CONTACT_ANGLE => Err(ProblemKind::ContactAngleNotSmall { value }),
        _ => Ok(value),
    }
}

/// Checks that involve several keys, on whichever of them are valid; `units`
/// only labels the values in messages.
fn check_relations(values: &KeyValues, units: Option<UnitSystem>) -> Vec<Problem> {
    let get = |key: VehicleKey| values[key as usize];
    let unit = |dimension| units.map_or("", |units| units.unit_symbol(dimension));
    let mut problems = Vec::new();

    // Eq. (3) ε = l/(R − R') and eq. (5) λ = Rδ0/(R − R') need R > R'.
    if let (Some(tread), Some(rail_head)) = (get(VehicleKey::TreadRadius), get(VehicleKey::RailHeadRadius)) {
        let unit = unit(Dimension::Length);
        let kind = if tread == rail_head {
            Some(ProblemKind::TreadRadiusEqualsRailHead { radius: tread, unit })
        } else if tread < rail_head {
            Some(ProblemKind::TreadRadiusBelowRailHead { tread_radius: tread, rail_head_radius: rail_head, unit })
        } else {
            None
        };
        problems.extend(kind.map(|kind| Problem::new(VehicleKey::TreadRadius.name(), kind)));
    }

    // γm and j̄ml² include both wheelsets, so they cannot be less than what
    // the wheelsets alone contribute (parallel axes for the yaw inertia).
    let wheelset_mass = get(VehicleKey::WheelsetMass);
    if let (Some(bogie_mass), Some(wheelset_mass)) = (get(VehicleKey::BogieMass), wheelset_mass) {
        let wheelsets_mass = 2.0 * wheelset_mass;
        if bogie_mass < wheelsets_mass * (1.0 - BOGIE_CHECK_SLACK) {
            problems.push(Problem::new(
                VehicleKey::BogieMass.name(),
                ProblemKind::BogieLighterThanWheelsets { bogie_mass, wheelsets_mass, unit: unit(Dimension::Mass) },
            ));
        }
    }
    if let (Some(bogie_yaw_inertia), Some(wheelset_mass), Some(wheelset_yaw_inertia), Some(semi_wheelbase)) = (
        get(VehicleKey::BogieYawInertia),
        wheelset_mass,
        get(VehicleKey::WheelsetYawInertia),
        get(VehicleKey::SemiWheelbase),
    ) {
        let wheelsets_yaw_inertia = 2.0 * (wheelset_yaw_inertia + wheelset_mass * semi_wheelbase * semi_wheelbase);
        if bogie_yaw_inertia < wheelsets_yaw_inertia * (1.0 - BOGIE_CHECK_SLACK) {
            problems.push(Problem::new(
                VehicleKey::BogieYawInertia.name(),
                ProblemKind::BogieYawInertiaTooSmall {
                    bogie_yaw_inertia,
                    wheelsets_yaw_inertia,
                    unit: unit(Dimension::MomentOfInertia),
                },
            ));
        }
    }
    problems
}

/// Problems that appear only once valid `values` in `units` are converted to `other`.
fn representability_problems(values: &KeyValues, units: UnitSystem, other: UnitSystem) -> Vec<Problem> {
    let not_representable = |problem: Problem| Problem {
        key: problem.key,
        kind: ProblemKind::NotRepresentable { units: other, problem: Box::new(problem.kind) },
    };
    let mut converted: KeyValues = [None; VehicleKey::COUNT];
    let mut problems = Vec::new();
    for key in VehicleKey::ALL {
        let Some(value) = values[key as usize] else {
            continue;
        };
        let value = convert(value, key.dimension(), units, other);
        match check_value(key.info().rule, value) {
            Ok(value) => converted[key as usize] = Some(value),
            Err(kind) => problems.push(not_representable(Problem::new(key.name(), kind))),
        }
    }
    problems.extend(check_relations(&converted, Some(other)).into_iter().map(not_representable));
    problems
}

/// The TOML table of a vehicle file of either format, refused whole when the text exceeds
/// [`MAX_FILE_BYTES`] or is not TOML (the syntax error located by line and column).
pub fn parse_table(text: &str, file_name: &str) -> Result<toml::Table, VehicleFileError> {
    let error = |problem| VehicleFileError { file: file_name.to_string(), problems: vec![problem] };
    if text.len() > MAX_FILE_BYTES {
        return Err(error(Problem::new("", ProblemKind::TooLarge { bytes: text.len() as u64 })));
    }
    text.parse::<toml::Table>().map_err(|syntax| error(syntax_problem(text, &syntax)))
}

/// Turns a TOML parse error into a problem with 1-based line and column.
fn syntax_problem(text: &str, error: &toml::de::Error) -> Problem {
    let (line, column) = match error.span() {
        Some(span) => {
            let (line, column) = line_and_column(text, span.start);
            (Some(line), Some(column))
        }
        None => (None, None),
    };
    Problem::new(
        "",
        ProblemKind::Syntax {
            // Keep the message on one line; the location is reported separately.
            message: error.message().trim().replace('\n', " "),
            line,
            column,
        },
    )
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
fn line_and_column(text: &str, offset: usize) -> (usize, usize) {
    let mut line = 1;
    let mut column = 1;
    for (index, character) in text.char_indices() {
        if index >= offset {
            break;
        }
        if character == '\n' {
            line += 1;
            column = 1;
        } else {
            column += 1;
        }
    }
    (line, column)
}

/// The paper's symbols that people may write as keys, with the key they mean.
const SYMBOL_ALIASES: [(&str, &str); 19] = [
    ("V0", "reference_speed"),
    ("r0", "rolling_radius"),
    ("l", "contact_half_distance"),
    ("d", "suspension_half_span"),
    ("m", "wheelset_mass"),
    ("C", "wheelset_yaw_inertia"),
    ("W", "axle_load"),
    ("k1", "k_longitudinal"),
    ("k2", "k_lateral"),
    ("d1", "c_longitudinal"),
    ("d2", "c_lateral"),
    ("f", "creep_longitudinal"),
    ("f'", "creep_lateral"),
    ("f_prime", "creep_lateral"),
    ("R", "tread_radius"),
    ("R'", "rail_head_radius"),
    ("R_prime", "rail_head_radius"),
    ("delta0", "contact_angle"),
    ("delta_0", "contact_angle"),
];

/// The accepted key most likely meant by `unknown`: a paper symbol, or the
/// nearest key by edit distance (ignoring case) if it is close enough.
fn suggest_key(unknown: &str) -> Option<&'static str> {
    if let Some((_, key)) = SYMBOL_ALIASES.iter().find(|(symbol, _)| *symbol == unknown) {
        return Some(key);
    }
    let unknown = unknown.to_lowercase();
    accepted_key_names()
        .map(|name| (edit_distance(&unknown, name), name))
        .filter(|&(distance, name)| distance <= (name.len() / 3).max(2))
        .min_by_key(|&(distance, _)| distance)
        .map(|(_, name)| name)
}

/// Levenshtein distance between `a` and `b`, counted in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, a_char) in a.chars().enumerate() {
        let mut current = vec![i + 1; b.len() + 1];
        for (j, &b_char) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(a_char != b_char);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        previous = current;
    }
    previous[b.len()]
}

/// A TOML value's type, quoting (a prefix of) strings, for wrong-type messages.
pub fn describe_value(value: &toml::Value) -> String {
    match value {
        toml::Value::String(text) => format!("the string {}", quote(text)),
        toml::Value::Integer(_) => "an integer".to_string(),
        toml::Value::Float(_) => "a float".to_string(),
        toml::Value::Boolean(_) => "a boolean".to_string(),
        toml::Value::Datetime(_) => "a date-time".to_string(),
        toml::Value::Array(_) => "an array".to_string(),
        toml::Value::Table(_) => "a table".to_string(),
    }
}

/// `text` in double quotes with control characters escaped, shortened if long.
pub(crate) fn quote(text: &str) -> String {
    let mut excerpt: String = text.chars().take(QUOTE_LIMIT).collect();
    if excerpt.len() < text.len() {
        excerpt.push_str("...");
    }
    format!("{excerpt:?}")
}

/// `value` followed by its unit symbol, if there is one.
pub(crate) fn quantity(value: f64, unit: &str) -> String {
    if unit.is_empty() { format!("{value:?}") } else { format!("{value:?} {unit}") }
}

/// `"a", "b"` from a list of names.
pub(crate) fn quoted_list(names: &[&str]) -> String {
    names.iter().map(|name| format!("\"{name}\"")).collect::<Vec<_>>().join(", ")
}

/// Every problem found in one vehicle file.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleFileError {
    /// The file name given when reading, used to label each line of the message.
    pub file: String,
    /// The problems, never empty: `model` and `units` first, then the numeric
    /// keys in [`VehicleKey::ALL`] order, unknown keys, and checks across keys.
    pub problems: Vec<Problem>,
}

impl VehicleFileError {
    /// The problems reported for `key`.
    pub fn problems_for<'a>(&'a self, key: &'a str) -> impl Iterator<Item = &'a Problem> + 'a {
        self.problems.iter().filter(move |problem| problem.key == key)
    }
}

impl fmt::Display for VehicleFileError {
    /// One line per problem: `file: key: message` (`file: message` when the
    /// problem concerns the whole file, such as a syntax error).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (index, problem) in self.problems.iter().enumerate() {
            if index > 0 {
                writeln!(f)?;
            }
            write!(f, "{}: {problem}", self.file)?;
        }
        Ok(())
    }
}

impl std::error::Error for VehicleFileError {}

/// One problem with one key of a vehicle file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The key concerned as written in the file; empty for whole-file problems.
    pub key: String,
    /// What is wrong.
    pub kind: ProblemKind,
}

impl Problem {
    /// The problem `kind` with `key` (empty for the whole file).
    pub fn new(key: &str, kind: ProblemKind) -> Problem {
        Problem { key: key.to_string(), kind }
    }
}

impl fmt::Display for Problem {
    /// `key: message`, or `message` alone for a whole-file problem.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}", self.kind)
        } else if self.key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.') {
            write!(f, "{}: {}", self.key, self.kind)
        } else {
            // Quoted TOML keys may hold anything, including newlines.
            write!(f, "{}: {}", quote(&self.key), self.kind)
        }
    }
}

/// Largest vehicle file read, in bytes: a vehicle needs a few kilobytes.
pub const MAX_FILE_BYTES: usize = 1 << 20;

/// Unknown keys named one by one; beyond these they are counted.
pub const MAX_UNKNOWN_KEYS_NAMED: usize = 20;

/// What is wrong with a key; [`Display`](fmt::Display) gives the message.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemKind {
    /// The file is larger than [`MAX_FILE_BYTES`].
    TooLarge {
        /// Its size.
        bytes: u64,
    },
    /// Unknown keys beyond the first [`MAX_UNKNOWN_KEYS_NAMED`].
    MoreUnknownKeys {
        /// How many more.
        count: usize,
    },
    /// The list of accepted keys (reported once, after unknown keys).
    AcceptedKeys,
    /// The text is not valid TOML; parsing stopped here.
    Syntax {
        /// The TOML parser's message.
        message: String,
        /// 1-based line of the error, if known.
        line: Option<usize>,
        /// 1-based column (in characters) of the error, if known.
        column: Option<usize>,
    },
    /// The file could not be read.
    Unreadable {
        /// The operating system's message.
        message: String,
    },
    /// A key that is not part of the vehicle-file format.
    UnknownKey {
        /// The accepted key that was probably meant.
        suggestion: Option<String>,
    },
    /// A required key is absent.
    MissingKey {
        /// What the key holds, or its accepted values.
        expected: String,
    },
    /// The value has the wrong TOML type.
    WrongType {
        /// The accepted type.
        expected: String,
        /// The type found.
        found: String,
    },
    /// NaN or an infinity where a finite number is needed.
    NonFinite {
        /// The value found.
        value: f64,
    },
    /// Zero or negative where a positive number is needed.
    NotPositive {
        /// The value found.
        value: f64,
    },
    /// A negative damping.
    Negative {
        /// The value found.
        value: f64,
    },
    /// A contact angle above [`MAX_CONTACT_ANGLE`].
    ContactAngleNotSmall {
        /// The value found, in radians.
        value: f64,
    },
    /// `units` is not an accepted unit-system name.
    UnknownUnits {
        /// The name found.
        found: String,
    },
    /// `model` is not an accepted model name.
    UnknownModel {
        /// The name found.
        found: String,
    },
    /// A bogie-only key in a file whose model is `"wheelset"`.
    BogieKeyInWheelsetFile,
    /// A key of a nested file that is not part of the format, with nothing close to suggest.
    UnknownNestedKey {
        /// What the table (or the file's top level) accepts.
        accepted: String,
    },
    /// A table or key that the named model kind does not have.
    NotInModel {
        /// The model kind named in the file.
        model: &'static str,
        /// What that kind has instead, e.g. its tables.
        accepted: String,
    },
    /// Bogie vehicle: the bogies (semi-spacing a) would overlap their wheelsets (semi-wheelbase b).
    BogiesOverlap {
        /// a.
        semi_spacing: f64,
        /// b.
        semi_wheelbase: f64,
        /// Their unit symbol; empty when the file's units are unknown.
        unit: &'static str,
    },
    /// R = R': infinite gravitational stiffness and conicity.
    TreadRadiusEqualsRailHead {
        /// The common radius.
        radius: f64,
        /// Its unit symbol; empty when the file's units are unknown.
        unit: &'static str,
    },
    /// R < R': not the single-point concave-tread contact of the theory.
    TreadRadiusBelowRailHead {
        /// R.
        tread_radius: f64,
        /// R'.
        rail_head_radius: f64,
        /// Their unit symbol; empty when the file's units are unknown.
        unit: &'static str,
    },
    /// γm below the 2m of the two wheelsets it includes.
    BogieLighterThanWheelsets {
        /// γm.
        bogie_mass: f64,
        /// 2m.
        wheelsets_mass: f64,
        /// Their unit symbol; empty when the file's units are unknown.
        unit: &'static str,
    },
    /// j̄ml² below the 2(C + m(βl)²) of the two wheelsets it includes.
    BogieYawInertiaTooSmall {
        /// j̄ml².
        bogie_yaw_inertia: f64,
        /// 2(C + m(βl)²).
        wheelsets_yaw_inertia: f64,
        /// Their unit symbol; empty when the file's units are unknown.
        unit: &'static str,
    },
    /// A key given together with another that computes it.
    ConflictsWith {
        /// The other key (and its value).
        other: String,
        /// Why they cannot both be given.
        why: String,
    },
    /// A key that is used only together with another.
    OnlyWith {
        /// What it needs.
        needs: String,
    },
    /// `creep` names no known method.
    UnknownCreepMethod {
        /// The name found.
        found: String,
    },
    /// A number outside its admissible range.
    Inadmissible {
        /// The value found.
        value: f64,
        /// The range, in words.
        why: String,
    },
    /// A value computed from the contact (Hertz + Kalker, a Δr table) could not be computed.
    Resolution {
        /// Why, naming the file or value concerned.
        message: String,
    },
    /// A valid value that becomes invalid when converted to another unit
    /// system (overflow, underflow, or two values rounding together).
    NotRepresentable {
        /// The unit system the value was converted to.
        units: UnitSystem,
        /// The problem after conversion.
        problem: Box<ProblemKind>,
    },
}

impl fmt::Display for ProblemKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProblemKind::Syntax { message, line: Some(line), column: Some(column) } => {
                write!(f, "TOML syntax error at line {line}, column {column}: {message}")
            }
            ProblemKind::Syntax { message, .. } => write!(f, "TOML syntax error: {message}"),
            ProblemKind::Unreadable { message } => write!(f, "cannot read the file: {message}"),
            ProblemKind::UnknownKey { suggestion: Some(suggestion) } => {
                write!(f, "unknown key; did you mean `{suggestion}`?")
            }
            ProblemKind::UnknownKey { suggestion: None } => write!(f, "unknown key"),
            ProblemKind::MoreUnknownKeys { count } => {
                write!(f, "and {count} more unknown key{}", if *count == 1 { "" } else { "s" })
            }
            ProblemKind::AcceptedKeys => {
                write!(f, "the accepted keys are {}", accepted_key_names().collect::<Vec<_>>().join(", "))
            }
            ProblemKind::TooLarge { bytes } => write!(
                f,
                "the file is {}{bytes} bytes; a vehicle file is at most {MAX_FILE_BYTES} bytes (a vehicle needs a few \
                 kilobytes)",
                if *bytes > MAX_FILE_BYTES as u64 + 1 { "" } else { "at least " }
            ),
            ProblemKind::MissingKey { expected } => {
                write!(f, "missing required key ({expected})")
            }
            ProblemKind::WrongType { expected, found } => {
                write!(f, "wrong type: expected {expected}, found {found}")
            }
            ProblemKind::NonFinite { value } => {
                write!(f, "value must be a finite number, found {value:?}")
            }
            ProblemKind::NotPositive { value } => {
                write!(f, "value must be positive, found {value:?}")
            }
            ProblemKind::Negative { value } => {
                write!(f, "value must not be negative (zero means no damping), found {value:?}")
            }
            ProblemKind::ContactAngleNotSmall { value } => write!(
                f,
                "contact angle must be a small angle (theory assumes δ0 small): \
                 found {value:?} rad, the limit is {MAX_CONTACT_ANGLE:?} rad \
                 (the value is in radians, not degrees)"
            ),
            ProblemKind::UnknownUnits { found } => write!(
                f,
                "unknown units {}; accepted: \"imperial\" (ft, slug, lbf, s), \"si\" (m, kg, N, s)",
                quote(found)
            ),
            ProblemKind::UnknownModel { found } => write!(
                f,
                "unknown model {}; accepted: {}",
                quote(found),
                quoted_list(&crate::nested::VehicleKind::ALL.map(crate::nested::VehicleKind::name))
            ),
            ProblemKind::UnknownNestedKey { accepted } => write!(f, "unknown key; the accepted keys are {accepted}"),
            ProblemKind::NotInModel { model, accepted } => {
                write!(f, "does not belong to a {model} file; it has {accepted}")
            }
            ProblemKind::BogiesOverlap { semi_spacing, semi_wheelbase, unit } => write!(
                f,
                "semi-spacing of the bogie centres a = {} is not more than the semi-wheelbase b = {}: the two \
                 bogies' wheelsets would overlap (the bogie centres are 2a apart, each bogie's axles 2b)",
                quantity(*semi_spacing, unit),
                quantity(*semi_wheelbase, unit)
            ),
            ProblemKind::BogieKeyInWheelsetFile => {
                write!(f, "bogie key in a wheelset file (set model = \"bogie\" or remove the key)")
            }
            ProblemKind::TreadRadiusEqualsRailHead { radius, unit } => write!(
                f,
                "tread radius R equals rail head radius R' ({}): the \
                 gravitational stiffness ε = l/(R - R') of eq. (3) and the effective \
                 conicity λ = Rδ0/(R - R') of eq. (5) become infinite and lateral \
                 displacement is prevented; the theory needs R > R' (or \"inf\" for a coned wheel)",
                quantity(*radius, unit)
            ),
            ProblemKind::TreadRadiusBelowRailHead { tread_radius, rail_head_radius, unit } => write!(
                f,
                "tread radius R = {} is smaller than rail head radius R' = {}: the theory needs R > R', a concave worn tread \
                 enclosing the convex rail head at one contact point; with R < R' eq. (3) and \
                 eq. (5) give a negative gravitational stiffness and a negative effective \
                 conicity, a different contact that this theory does not cover",
                quantity(*tread_radius, unit),
                quantity(*rail_head_radius, unit)
            ),
            ProblemKind::BogieLighterThanWheelsets { bogie_mass, wheelsets_mass, unit } => write!(
                f,
                "bogie mass γm = {} is less than the mass of its two wheelsets, 2m = {}; \
                 bogie_mass is the frame together with both wheelsets",
                quantity(*bogie_mass, unit),
                quantity(*wheelsets_mass, unit)
            ),
            ProblemKind::BogieYawInertiaTooSmall { bogie_yaw_inertia, wheelsets_yaw_inertia, unit } => write!(
                f,
                "bogie yaw inertia j̄ml² = {} is less than its two wheelsets alone give \
                 about the bogie centre, 2(C + m(βl)²) = {}; bogie_yaw_inertia is the \
                 frame together with both wheelsets",
                quantity(*bogie_yaw_inertia, unit),
                quantity(*wheelsets_yaw_inertia, unit)
            ),
            ProblemKind::ConflictsWith { other, why } => write!(f, "given together with {other}: {why}"),
            ProblemKind::OnlyWith { needs } => write!(f, "is used only with {needs}; add it or remove this key"),
            ProblemKind::UnknownCreepMethod { found } => write!(
                f,
                "unknown creep method {}; accepted: \"kalker\" (Hertz + Kalker from the materials), or leave `creep` \
                 out and give creep_longitudinal and creep_lateral",
                quote(found)
            ),
            ProblemKind::Inadmissible { value, why } => write!(f, "found {value:?}: {why}"),
            ProblemKind::Resolution { message } => f.write_str(message),
            ProblemKind::NotRepresentable { units, problem } => {
                write!(f, "value cannot be converted to {units} units: after conversion, {problem}")
            }
        }
    }
}
