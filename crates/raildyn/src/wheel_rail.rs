//! Wheel–rail inputs of a vehicle file resolved from contact mechanics and profile geometry,
//! instead of being given as bare numbers, and the record of where each came from.
//!
//! A vehicle file (the flat files' top level, or `[wheel_rail]` of a nested file) may give
//!
//! * `creep = "kalker"` with `youngs_modulus` and `poisson_ratio` (and optionally
//!   `rail_youngs_modulus`, `rail_poisson_ratio` together) **instead of** `creep_longitudinal` and
//!   `creep_lateral`: f = f₁₁ and f′ = f₂₂ of Kalker's linear theory on Hertz's ellipse of one wheel
//!   (crate `contact`), from `rolling_radius` r₀, `tread_radius` R (or `"inf"`), `rail_head_radius` R′
//!   and the normal load N = W/2 (`axle_load` W shared by two wheels, the wheelset central);
//! * `delta_r_file` (a Δr table, CSV `y_mm,dr_mm`, relative to the vehicle file) with
//!   `conicity_amplitude_mm` **instead of** `contact_angle`: the equivalent conicity λₑ = tan γₑ at that
//!   amplitude by EN 15302 Method 1 (crate `profile`), and δ₀ set to the equivalent contact angle
//!   δ₀ = λₑ (R − R′)/R (λₑ for a coned tread), so that the model's λ = Rδ₀/(R − R′) is λₑ. A Δr table
//!   holds no contact angles, so ε = l/(R − R′), the gravitational stiffness, still comes from
//!   `tread_radius` and `rail_head_radius` as given.
//!
//! Giving a computed key as well as its inputs is an error that names both. The resolution runs on
//! the TOML table before the ordinary reader: it checks its own keys, computes, removes them and puts
//! the computed `creep_longitudinal`, `creep_lateral`, `contact_angle` in their place, so that the
//! rest of the reader, and every model, sees an ordinary vehicle. [`WheelRailSources`] keeps where the
//! numbers came from, for reports. Contact mechanics is dimensionally homogeneous, so everything is
//! computed in the file's own units (the modulus in force per length²).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::units::{Dimension, UnitSystem};
use crate::vehicle::{MAX_CONTACT_ANGLE, Problem, ProblemKind, VehicleKey, describe_value, read_number};

/// The creep method named by `creep`.
pub const KALKER: &str = "kalker";

/// The keys this module reads (and removes before the ordinary reader sees the table).
pub const SOURCE_KEYS: [&str; 13] = [
    "creep",
    "youngs_modulus",
    "poisson_ratio",
    "rail_youngs_modulus",
    "rail_poisson_ratio",
    "delta_r_file",
    "conicity_amplitude_mm",
    "wheel_profile_file",
    "rail_profile_file",
    "track_gauge_mm",
    "rail_inclination",
    "back_to_back_mm",
    "contact_mode",
];

/// The numeric keys of this module that `analyze --sweep` may vary (in the file as written).
pub const SWEEPABLE_KEYS: [&str; 7] = [
    "youngs_modulus",
    "poisson_ratio",
    "rail_youngs_modulus",
    "rail_poisson_ratio",
    "conicity_amplitude_mm",
    "track_gauge_mm",
    "back_to_back_mm",
];

/// The keys of a profile pair besides the two files, used only with them.
const TRACK_KEYS: [&str; 4] = ["track_gauge_mm", "rail_inclination", "back_to_back_mm", "contact_mode"];

/// The keys a profile pair computes (giving one of them as well is an error).
const PROFILE_COMPUTED: [VehicleKey; 4] =
    [VehicleKey::TreadRadius, VehicleKey::RailHeadRadius, VehicleKey::ContactAngle, VehicleKey::ContactHalfDistance];

/// Where the wheel–rail inputs of a vehicle came from.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct WheelRailSources {
    /// f and f′.
    pub creep: CreepSource,
    /// The conicity λ (through δ₀).
    pub conicity: ConicitySource,
    /// Sensitivities (elasticities ∂ln V_c/∂ln x) of the critical speed to the contact's own inputs,
    /// derived from those to the keys computed in their place ([`WheelRailSources::contact_sensitivities`]);
    /// empty until an analysis attaches them ([`WheelRailSources::with_sensitivities`]).
    pub sensitivities: std::collections::BTreeMap<String, f64>,
}

/// How nested vehicle files name a `[wheel_rail]` key in their sensitivities (`wheel_rail.axle_load`).
const NESTED_PREFIX: &str = "wheel_rail.";

/// The `[wheel_rail]` key a sensitivity belongs to: flat files name it bare, nested files with
/// [`NESTED_PREFIX`].
fn wheel_rail_key(key: &str) -> &str {
    key.strip_prefix(NESTED_PREFIX).unwrap_or(key)
}

/// Where f and f′ came from.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum CreepSource {
    /// `creep_longitudinal`, `creep_lateral` as given in the file.
    #[default]
    Given,
    /// Hertz + Kalker.
    Kalker(KalkerCreep),
}

/// f, f′ computed by Hertz + Kalker, with the inputs and intermediate results (file units).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KalkerCreep {
    /// The file's unit system.
    pub units: UnitSystem,
    /// r₀.
    pub rolling_radius: f64,
    /// R, `None` for a coned tread.
    pub tread_radius: Option<f64>,
    /// R′.
    pub rail_head_radius: f64,
    /// N = W/2.
    pub normal_load: f64,
    /// E and ν of the wheel.
    pub wheel_youngs_modulus: f64,
    /// ν of the wheel.
    pub wheel_poisson_ratio: f64,
    /// E of the rail (the wheel's unless given).
    pub rail_youngs_modulus: f64,
    /// ν of the rail.
    pub rail_poisson_ratio: f64,
    /// Kalker's combined shear modulus G.
    pub shear_modulus: f64,
    /// Kalker's combined ν.
    pub combined_poisson_ratio: f64,
    /// Hertz's semi-axis a (rolling direction).
    pub semi_axis_a: f64,
    /// Hertz's semi-axis b (across).
    pub semi_axis_b: f64,
    /// Hertz's maximum pressure p₀.
    pub maximum_pressure: f64,
    /// Kalker's C₁₁ at this a/b, ν.
    pub c11: f64,
    /// Kalker's C₂₂.
    pub c22: f64,
    /// f = f₁₁ = G ab C₁₁.
    pub f: f64,
    /// f′ = f₂₂ = G ab C₂₂.
    pub f_p: f64,
    /// f₂₃ = G (ab)^{3/2} C₂₃ (computed, not used by the models, which neglect spin).
    pub f23: f64,
    /// Where the table comes from and how it is interpolated.
    pub table: &'static str,
}

/// Where the conicity came from.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum ConicitySource {
    /// λ = Rδ₀/(R − R′) from `tread_radius`, `rail_head_radius`, `contact_angle` as given.
    #[default]
    Given,
    /// The equivalent conicity of a Δr table.
    DeltaR(DeltaRConicity),
    /// The contact geometry of a wheel and a rail profile on a track.
    Profiles(Box<ProfileGeometry>),
}

/// λ, ε, l and δ₀ from a wheel and a rail profile (`profile::geometry`, the computation of
/// `cargo xtask contact-geometry`), and the two-arc inputs of the model that reproduce them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProfileGeometry {
    /// The file's unit system (of the equivalent radii and `contact_half_distance`).
    pub units: UnitSystem,
    /// `wheel_profile_file` as written in the vehicle file.
    pub wheel_file: String,
    /// `rail_profile_file` as written.
    pub rail_file: String,
    /// The paths they were read from.
    pub wheel_path: String,
    /// See `wheel_path`.
    pub rail_path: String,
    /// Track gauge (mm).
    pub track_gauge_mm: f64,
    /// Rail inclination as written (`1:40`, `0`).
    pub rail_inclination: String,
    /// The same in radians.
    pub rail_inclination_rad: f64,
    /// Back-to-back distance (mm).
    pub back_to_back_mm: f64,
    /// r₀ (mm), from `rolling_radius`.
    pub rolling_radius_mm: f64,
    /// `roll` or `no_roll`.
    pub contact_mode: &'static str,
    /// The sweep: ±`range_mm` in steps of `step_mm`; the fit of the linear quantities over ±`fit_mm`.
    pub range_mm: f64,
    /// See `range_mm`.
    pub step_mm: f64,
    /// See `range_mm`.
    pub fit_mm: f64,
    /// The amplitude ŷ (mm).
    pub amplitude_mm: f64,
    /// The turning points of the motion (mm).
    pub turning_points_mm: [f64; 2],
    /// tan γₑ at ŷ by Method 1 (the λ used).
    pub equivalent_conicity: f64,
    /// tan γₑ at ŷ by Method 2, for comparison.
    pub regression_conicity: Option<f64>,
    /// λ = ½ dΔr/dq at the centre (least squares over ±fit), for comparison.
    pub linear_conicity: f64,
    /// ε = (l/2) d(δ_R − δ_L)/dq at the centre (the ε used).
    pub epsilon: f64,
    /// k_g/W = −d(F/W)/dq from the profiles (1/mm), to compare with the model's ε/l.
    pub gravitational_stiffness_per_load_per_mm: f64,
    /// l, half the distance between the central contact points (mm).
    pub half_contact_distance_mm: f64,
    /// δ₀, the mean central contact angle (rad), the `contact_angle` used.
    pub central_contact_angle: f64,
    /// The largest move of a contact point on its rail between neighbouring samples within ±fit
    /// (mm): a jump of the contact makes λ and ε fits across a discontinuity.
    pub largest_contact_jump_mm: f64,
    /// The method of λ, in words.
    pub method: &'static str,
    /// The model's inputs put in place of `tread_radius`, `rail_head_radius`, `contact_half_distance`
    /// (file units): R = λₑ l/(ε δ₀), R′ = R − l/ε, so that Rδ₀/(R − R′) = λₑ and l/(R − R′) = ε.
    pub tread_radius: f64,
    /// See `tread_radius`.
    pub rail_head_radius: f64,
    /// See `tread_radius`.
    pub contact_half_distance: f64,
}

/// λ from a Δr table by EN 15302 Method 1.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DeltaRConicity {
    /// `delta_r_file` as written in the vehicle file.
    pub file: String,
    /// The path it was read from (relative to the vehicle file's folder).
    pub path: String,
    /// Number of table points.
    pub points: usize,
    /// The amplitude ŷ (mm).
    pub amplitude_mm: f64,
    /// The turning points of the motion (mm).
    pub turning_points_mm: [f64; 2],
    /// tan γₑ by Method 1 (Klingel on the nonlinear kinematic motion), the value used.
    pub equivalent_conicity: f64,
    /// tan γₑ by Method 2 (regression), for comparison.
    pub regression_conicity: Option<f64>,
    /// The method, in words.
    pub method: &'static str,
    /// The equivalent contact angle δ₀ = λₑ (R − R′)/R put in place of `contact_angle` (rad).
    pub contact_angle: f64,
}

const KALKER_TABLE: &str = "Kalker (1990), Three-dimensional elastic bodies in rolling contact, Table E.3, as \
     transcribed in CONTACT (Vollebregt & Kalker, m_hertz::linrol); linear in a/b (or b/a), linear in 1/C between \
     nu = 0, 0.25, 0.5";

const METHOD_1: &str = "EN 15302 Method 1 (Annex B): Klingel's formula on the wavelength of the nonlinear kinematic \
     motion between turning points of equal potential";

/// Reads, checks and computes the contact-derived inputs of `table` (the file's top level, or its
/// `[wheel_rail]` table), keys in messages prefixed by `prefix` (`""` or `"wheel_rail."`); relative
/// file names are taken from `base`. On success the computed keys replace the source keys in `table`.
pub(crate) fn resolve(
    table: &mut toml::Table,
    prefix: &str,
    units: Option<UnitSystem>,
    base: &Path,
    problems: &mut Vec<Problem>,
) -> WheelRailSources {
    let mut local = Vec::new();
    let profiles_named = table.contains_key("wheel_profile_file") || table.contains_key("rail_profile_file");
    let creep_named = table.get("creep").is_some_and(|v| v.as_str() == Some(KALKER));
    if profiles_named && creep_named {
        local.push(Problem::new(
            "creep",
            ProblemKind::ConflictsWith {
                other: "wheel_profile_file and rail_profile_file".into(),
                why: "Hertz + Kalker need the transverse radii of tread and rail head at the contact, which railstab \
                      does not yet take from measured profiles; give creep_longitudinal and creep_lateral with the \
                      profiles, or tread_radius, rail_head_radius and contact_angle with creep = \"kalker\""
                    .into(),
            },
        ));
    }
    let conicity = if profiles_named {
        resolve_profiles(table, units, base, &mut local)
    } else {
        resolve_conicity(table, base, &mut local)
    };
    let creep =
        if profiles_named && creep_named { CreepSource::Given } else { resolve_creep(table, units, &mut local) };
    let sources = WheelRailSources { creep, conicity, ..WheelRailSources::default() };
    let conicity_named = table.contains_key("delta_r_file");
    for key in SOURCE_KEYS {
        table.remove(key);
    }
    // The computed values take the place of the source keys; where they could not be computed (the
    // problem is recorded, so the file is refused) a placeholder keeps the reader from also calling
    // them missing.
    let placeholder = |table: &mut toml::Table, key: VehicleKey| {
        if !table.contains_key(key.name()) {
            // Admissible for every key it stands in for (positive, a small angle).
            table.insert(key.name().into(), toml::Value::Float(MAX_CONTACT_ANGLE));
        }
    };
    match &sources.creep {
        CreepSource::Kalker(k) => {
            table.insert(VehicleKey::CreepLongitudinal.name().into(), toml::Value::Float(k.f));
            table.insert(VehicleKey::CreepLateral.name().into(), toml::Value::Float(k.f_p));
        }
        CreepSource::Given if creep_named => {
            placeholder(table, VehicleKey::CreepLongitudinal);
            placeholder(table, VehicleKey::CreepLateral);
        }
        CreepSource::Given => {}
    }
    match &sources.conicity {
        ConicitySource::DeltaR(d) => {
            table.insert(VehicleKey::ContactAngle.name().into(), toml::Value::Float(d.contact_angle));
        }
        ConicitySource::Profiles(p) => {
            for (key, value) in [
                (VehicleKey::TreadRadius, p.tread_radius),
                (VehicleKey::RailHeadRadius, p.rail_head_radius),
                (VehicleKey::ContactAngle, p.central_contact_angle),
                (VehicleKey::ContactHalfDistance, p.contact_half_distance),
            ] {
                table.insert(key.name().into(), toml::Value::Float(value));
            }
        }
        ConicitySource::Given if profiles_named => {
            // A coned tread ("inf") is admissible with any rail head radius.
            if !table.contains_key(VehicleKey::TreadRadius.name()) {
                table.insert(VehicleKey::TreadRadius.name().into(), toml::Value::String("inf".into()));
            }
            for key in [VehicleKey::RailHeadRadius, VehicleKey::ContactAngle, VehicleKey::ContactHalfDistance] {
                placeholder(table, key);
            }
        }
        ConicitySource::Given if conicity_named => placeholder(table, VehicleKey::ContactAngle),
        ConicitySource::Given => {}
    }
    problems.extend(local.into_iter().map(|p| Problem { key: format!("{prefix}{}", p.key), kind: p.kind }));
    sources
}

/// A number of the table checked by `key`'s rule; `None` (silently) when absent or invalid, as the
/// ordinary reader reports those keys itself.
fn existing(table: &toml::Table, key: VehicleKey) -> Option<f64> {
    read_number(key, table.get(key.name())?).ok()
}

/// A number `key` of this module: present, a number, checked by `check`.
fn own_number(
    table: &toml::Table,
    key: &str,
    expected: &str,
    check: impl Fn(f64) -> Result<f64, ProblemKind>,
    problems: &mut Vec<Problem>,
) -> Option<f64> {
    let outcome = match table.get(key) {
        None => Err(ProblemKind::MissingKey { expected: expected.to_owned() }),
        Some(toml::Value::Float(x)) => check(*x),
        Some(toml::Value::Integer(i)) => check(*i as f64),
        Some(other) => Err(ProblemKind::WrongType { expected: "a number".into(), found: describe_value(other) }),
    };
    outcome.map_err(|kind| problems.push(Problem::new(key, kind))).ok()
}

fn positive(x: f64) -> Result<f64, ProblemKind> {
    if x.is_nan() || x.is_infinite() {
        Err(ProblemKind::NonFinite { value: x })
    } else if x <= 0.0 {
        Err(ProblemKind::NotPositive { value: x })
    } else {
        Ok(x)
    }
}

fn poisson(x: f64) -> Result<f64, ProblemKind> {
    if x.is_finite() && (0.0..0.5).contains(&x) {
        Ok(x + 0.0)
    } else {
        Err(ProblemKind::Inadmissible { value: x, why: "Poisson's ratio must lie in [0, 0.5) (0.3 for steel)".into() })
    }
}

fn resolve_creep(table: &toml::Table, units: Option<UnitSystem>, problems: &mut Vec<Problem>) -> CreepSource {
    let material_keys = ["youngs_modulus", "poisson_ratio", "rail_youngs_modulus", "rail_poisson_ratio"];
    let method = match table.get("creep") {
        None => {
            for key in material_keys.iter().filter(|k| table.contains_key(**k)) {
                problems.push(Problem::new(key, ProblemKind::OnlyWith { needs: "creep = \"kalker\"".into() }));
            }
            return CreepSource::Given;
        }
        Some(toml::Value::String(s)) if s == KALKER => KALKER,
        Some(toml::Value::String(s)) => {
            problems.push(Problem::new("creep", ProblemKind::UnknownCreepMethod { found: s.clone() }));
            return CreepSource::Given;
        }
        Some(other) => {
            problems.push(Problem::new(
                "creep",
                ProblemKind::WrongType { expected: "the string \"kalker\"".into(), found: describe_value(other) },
            ));
            return CreepSource::Given;
        }
    };
    let mut conflict = false;
    for key in [VehicleKey::CreepLongitudinal, VehicleKey::CreepLateral] {
        if table.contains_key(key.name()) {
            conflict = true;
            problems.push(Problem::new(
                key.name(),
                ProblemKind::ConflictsWith {
                    other: format!("creep = \"{method}\""),
                    why: "that computes f and f' from Hertz + Kalker; give either the creep coefficients or creep = \
                          \"kalker\" with the materials, not both"
                        .into(),
                },
            ));
        }
    }
    let modulus = units.map_or(String::new(), |u| format!(", in {}", u.unit_symbol(Dimension::Pressure)));
    let e = own_number(
        table,
        "youngs_modulus",
        &format!("Young's modulus E of the wheel (and rail){modulus}; required with creep = \"kalker\""),
        positive,
        problems,
    );
    let nu = own_number(
        table,
        "poisson_ratio",
        "Poisson's ratio of the wheel (and rail); required with creep = \"kalker\"",
        poisson,
        problems,
    );
    let rail = match (table.contains_key("rail_youngs_modulus"), table.contains_key("rail_poisson_ratio")) {
        (false, false) => Some(None),
        (true, true) => {
            let e = own_number(table, "rail_youngs_modulus", "", positive, problems);
            let nu = own_number(table, "rail_poisson_ratio", "", poisson, problems);
            e.zip(nu).map(Some)
        }
        (given, _) => {
            let (key, other) = if given {
                ("rail_youngs_modulus", "rail_poisson_ratio")
            } else {
                ("rail_poisson_ratio", "rail_youngs_modulus")
            };
            problems.push(Problem::new(
                key,
                ProblemKind::MissingKey { expected: format!("`{other}` as well: a rail material needs both") },
            ));
            None
        }
    };
    let r0 = existing(table, VehicleKey::RollingRadius);
    let tread = existing(table, VehicleKey::TreadRadius);
    let rail_head = existing(table, VehicleKey::RailHeadRadius);
    let load = existing(table, VehicleKey::AxleLoad);
    let (Some(e), Some(nu), Some(rail), Some(r0), Some(tread), Some(rail_head), Some(w)) =
        (e, nu, rail, r0, tread, rail_head, load)
    else {
        return CreepSource::Given;
    };
    if conflict {
        return CreepSource::Given;
    }
    let wheel = contact::Material { youngs_modulus: e, poisson_ratio: nu };
    let rail =
        rail.map_or(wheel, |(youngs_modulus, poisson_ratio)| contact::Material { youngs_modulus, poisson_ratio });
    let tread_shape =
        if tread == f64::INFINITY { contact::Tread::Coned } else { contact::Tread::Concave { radius: tread } };
    let geometry = contact::WheelRailGeometry { rolling_radius: r0, tread: tread_shape, rail_head_radius: rail_head };
    let normal_load = 0.5 * w;
    let solved = contact::WheelRailContact { geometry, normal_load, wheel, rail }.solve();
    let s = match solved {
        Ok(s) if s.creep.f11.is_finite() && s.creep.f22.is_finite() && s.creep.f11 > 0.0 && s.creep.f22 > 0.0 => s,
        Ok(s) => {
            problems.push(Problem::new(
                "creep",
                ProblemKind::Resolution {
                    message: format!(
                        "Hertz + Kalker give f = {:e}, f' = {:e}, not positive finite numbers; check the radii, \
                         axle_load and the materials",
                        s.creep.f11, s.creep.f22
                    ),
                },
            ));
            return CreepSource::Given;
        }
        Err(error) => {
            problems.push(Problem::new(
                "creep",
                ProblemKind::Resolution {
                    message: format!("Hertz + Kalker cannot be computed for this wheel: {error}"),
                },
            ));
            return CreepSource::Given;
        }
    };
    let Some(units) = units else {
        return CreepSource::Given;
    };
    CreepSource::Kalker(KalkerCreep {
        units,
        rolling_radius: r0,
        tread_radius: (tread != f64::INFINITY).then_some(tread),
        rail_head_radius: rail_head,
        normal_load,
        wheel_youngs_modulus: wheel.youngs_modulus,
        wheel_poisson_ratio: wheel.poisson_ratio,
        rail_youngs_modulus: rail.youngs_modulus,
        rail_poisson_ratio: rail.poisson_ratio,
        shear_modulus: s.shear_modulus,
        combined_poisson_ratio: s.poisson_ratio,
        semi_axis_a: s.ellipse.semi_axis_a,
        semi_axis_b: s.ellipse.semi_axis_b,
        maximum_pressure: s.ellipse.maximum_pressure,
        c11: s.creep.coefficients.c11,
        c22: s.creep.coefficients.c22,
        f: s.creep.f11,
        f_p: s.creep.f22,
        f23: s.creep.f23,
        table: KALKER_TABLE,
    })
}

fn resolve_conicity(table: &toml::Table, base: &Path, problems: &mut Vec<Problem>) -> ConicitySource {
    for key in TRACK_KEYS.iter().filter(|k| table.contains_key(**k)) {
        problems.push(Problem::new(
            key,
            ProblemKind::OnlyWith { needs: "wheel_profile_file and rail_profile_file (a profile pair)".into() },
        ));
    }
    let file = match table.get("delta_r_file") {
        None => {
            if table.contains_key("conicity_amplitude_mm") {
                problems.push(Problem::new(
                    "conicity_amplitude_mm",
                    ProblemKind::OnlyWith {
                        needs: "delta_r_file (a Δr table) or wheel_profile_file and rail_profile_file".into(),
                    },
                ));
            }
            return ConicitySource::Given;
        }
        Some(toml::Value::String(s)) => s.clone(),
        Some(other) => {
            problems.push(Problem::new(
                "delta_r_file",
                ProblemKind::WrongType {
                    expected: "a file name (a Δr table, CSV y_mm,dr_mm, relative to the vehicle file)".into(),
                    found: describe_value(other),
                },
            ));
            return ConicitySource::Given;
        }
    };
    let conflict = table.contains_key(VehicleKey::ContactAngle.name());
    if conflict {
        problems.push(Problem::new(
            VehicleKey::ContactAngle.name(),
            ProblemKind::ConflictsWith {
                other: "delta_r_file".into(),
                why: "the conicity, and with it the equivalent contact angle, is computed from the Δr table; give \
                      either contact_angle or delta_r_file with conicity_amplitude_mm, not both"
                    .into(),
            },
        ));
    }
    let amplitude = own_number(
        table,
        "conicity_amplitude_mm",
        "the amplitude ŷ (mm) at which the equivalent conicity is taken (EN 15302; e.g. 3); required with \
         delta_r_file",
        positive,
        problems,
    );
    let path: PathBuf = base.join(&file);
    let dr = match profile::DeltaR::from_file(&path) {
        Ok(dr) => dr,
        Err(error) => {
            problems.push(Problem::new("delta_r_file", ProblemKind::Resolution { message: error.to_string() }));
            return ConicitySource::Given;
        }
    };
    let tread = existing(table, VehicleKey::TreadRadius);
    let rail_head = existing(table, VehicleKey::RailHeadRadius);
    let (Some(amplitude), Some(tread), Some(rail_head), false) = (amplitude, tread, rail_head, conflict) else {
        return ConicitySource::Given;
    };
    let path_shown = path.display().to_string();
    let conicity = match profile::EquivalentConicity::new(&dr) {
        Ok(c) => c,
        Err(error) => {
            problems.push(Problem::new(
                "delta_r_file",
                ProblemKind::Resolution { message: format!("{path_shown}: {error}") },
            ));
            return ConicitySource::Given;
        }
    };
    let point = conicity.at(amplitude);
    let (Some(lambda), Some(motion)) = (point.klingel, point.motion) else {
        let why = point.note.unwrap_or_else(|| "no periodic motion of this amplitude".into());
        problems.push(Problem::new(
            "conicity_amplitude_mm",
            ProblemKind::Resolution {
                message: format!(
                    "no equivalent conicity at {amplitude} mm in {path_shown} (the table supports up to {} mm): {why}",
                    conicity.max_amplitude()
                ),
            },
        ));
        return ConicitySource::Given;
    };
    // λ = Rδ₀/(R − R′) = δ₀/(1 − R′/R), so δ₀ = λ (1 − R′/R); R′/R = 0 for a coned tread.
    let delta0 = lambda * (1.0 - rail_head / tread);
    if !(delta0.is_finite() && delta0 > 0.0 && delta0 <= MAX_CONTACT_ANGLE) {
        problems.push(Problem::new(
            "conicity_amplitude_mm",
            ProblemKind::Resolution {
                message: format!(
                    "the equivalent conicity at {amplitude} mm of {path_shown} is tan γe = {lambda}, which needs a \
                     contact angle δ0 = λ(R − R')/R = {delta0} rad; the linear model needs 0 < δ0 ≤ {MAX_CONTACT_ANGLE} \
                     rad (a conicity of zero means no kinematic oscillation, nothing this model covers)"
                ),
            },
        ));
        return ConicitySource::Given;
    }
    ConicitySource::DeltaR(DeltaRConicity {
        file,
        path: path_shown,
        points: dr.y().len(),
        amplitude_mm: amplitude,
        turning_points_mm: [motion.left_mm, motion.right_mm],
        equivalent_conicity: lambda,
        regression_conicity: point.regression,
        method: METHOD_1,
        contact_angle: delta0,
    })
}

/// A file name of this module: present and a string; `None` (the problem recorded) otherwise.
fn file_name(table: &toml::Table, key: &str, what: &str, problems: &mut Vec<Problem>) -> Option<String> {
    match table.get(key) {
        Some(toml::Value::String(s)) => Some(s.clone()),
        None => {
            problems.push(Problem::new(key, ProblemKind::MissingKey { expected: what.to_owned() }));
            None
        }
        Some(other) => {
            problems.push(Problem::new(
                key,
                ProblemKind::WrongType { expected: what.to_owned(), found: describe_value(other) },
            ));
            None
        }
    }
}

const PROFILE_METHOD: &str = "EN 15302 Method 1 (Annex B) on the Δr of the profile pair (profile::geometry, as \
     `cargo xtask contact-geometry` computes it)";

fn resolve_profiles(
    table: &toml::Table,
    units: Option<UnitSystem>,
    base: &Path,
    problems: &mut Vec<Problem>,
) -> ConicitySource {
    use profile::geometry::{self, Mode, Track};
    let profile_csv = "a profile file (CSV y_mm,z_mm, relative to the vehicle file); a profile pair needs both \
                       wheel_profile_file and rail_profile_file";
    let wheel_file = file_name(table, "wheel_profile_file", profile_csv, problems);
    let rail_file = file_name(table, "rail_profile_file", profile_csv, problems);
    let mut conflict = false;
    for key in PROFILE_COMPUTED.iter().map(|k| k.name()).chain(["delta_r_file"]) {
        if table.contains_key(key) {
            conflict = true;
            problems.push(Problem::new(
                key,
                ProblemKind::ConflictsWith {
                    other: "wheel_profile_file and rail_profile_file".into(),
                    why: "a profile pair gives the conicity, the contact angle, ε and the contact points' half \
                          distance; give either the profiles or tread_radius, rail_head_radius, contact_angle and \
                          contact_half_distance (or delta_r_file), not both"
                        .into(),
                },
            ));
        }
    }
    // The profile pair's positive numbers, each with what a missing key should have said.
    let [gauge, back_to_back, amplitude] = [
        (
            "track_gauge_mm",
            "the track gauge (mm, between the gauge points 14 mm below the rail tops; e.g. 1435); required with a \
             profile pair",
        ),
        (
            "back_to_back_mm",
            "the back-to-back distance between the wheels' inner faces (mm; e.g. 1360); required with a profile pair",
        ),
        (
            "conicity_amplitude_mm",
            "the amplitude ŷ (mm) at which the equivalent conicity is taken (EN 15302; e.g. 3); required with a \
             profile pair",
        ),
    ]
    .map(|(key, expected)| own_number(table, key, expected, positive, problems));
    let inclination_text = match table.get("rail_inclination") {
        None => {
            problems.push(Problem::new(
                "rail_inclination",
                ProblemKind::MissingKey {
                    expected: "the rail inclination, \"1:40\", \"1:20\" or 0 for upright rails; required with a \
                               profile pair"
                        .into(),
                },
            ));
            None
        }
        Some(toml::Value::String(s)) => Some(s.clone()),
        Some(toml::Value::Integer(0)) => Some("0".to_owned()),
        Some(toml::Value::Float(x)) if *x == 0.0 => Some("0".to_owned()),
        Some(other) => {
            problems.push(Problem::new(
                "rail_inclination",
                ProblemKind::WrongType {
                    expected: "a string \"1:N\" (e.g. \"1:40\") or 0".into(),
                    found: describe_value(other),
                },
            ));
            None
        }
    };
    let inclination = inclination_text.as_deref().and_then(|t| {
        geometry::parse_inclination(t)
            .map_err(|message| problems.push(Problem::new("rail_inclination", ProblemKind::Resolution { message })))
            .ok()
    });
    let mode = match table.get("contact_mode") {
        None => Some(Mode::Roll),
        Some(toml::Value::String(s)) if Mode::from_name(s).is_some() => Mode::from_name(s),
        Some(other) => {
            problems.push(Problem::new(
                "contact_mode",
                ProblemKind::WrongType {
                    expected: "\"roll\" (the wheelset rolled so that both wheels touch, the default) or \"no_roll\" \
                               (each wheel lowered onto its rail, the rigid approximation of two-arc models)"
                        .into(),
                    found: describe_value(other),
                },
            ));
            None
        }
    };
    if let (Some(g), Some(b)) = (gauge, back_to_back)
        && b >= g
    {
        problems.push(Problem::new(
            "back_to_back_mm",
            ProblemKind::Inadmissible {
                value: b,
                why: format!("must be smaller than track_gauge_mm = {g} (the flanges run inside the rails)"),
            },
        ));
    }
    let read = |file: &Option<String>, key: &str, problems: &mut Vec<Problem>| {
        let path = base.join(file.as_ref()?);
        profile::contact::Profile::from_file(&path)
            .map_err(|e| problems.push(Problem::new(key, ProblemKind::Resolution { message: e.to_string() })))
            .ok()
            .map(|p| (p, path.display().to_string()))
    };
    let wheel = read(&wheel_file, "wheel_profile_file", problems);
    let rail = read(&rail_file, "rail_profile_file", problems);
    let r0 = existing(table, VehicleKey::RollingRadius);
    let (
        Some(units),
        Some((wheel, wheel_path)),
        Some((rail, rail_path)),
        Some(gauge),
        Some(back_to_back),
        Some(inclination),
        Some(mode),
        Some(amplitude),
        Some(r0),
        false,
    ) = (units, wheel, rail, gauge, back_to_back, inclination, mode, amplitude, r0, conflict)
    else {
        return ConicitySource::Given;
    };
    if back_to_back >= gauge {
        return ConicitySource::Given;
    }
    // Profiles are in millimetres; the model in the file's length unit.
    let mm_per_unit = 1000.0 * units.si_factor(Dimension::Length);
    let track = Track {
        gauge_mm: gauge,
        rail_inclination: inclination,
        back_to_back_mm: back_to_back,
        rolling_radius_mm: r0 * mm_per_unit,
        gauge_depth_mm: geometry::GAUGE_DEPTH_MM,
    };
    let fail = |key: &str, message: String, problems: &mut Vec<Problem>| {
        problems.push(Problem::new(key, ProblemKind::Resolution { message }));
        ConicitySource::Given
    };
    let placed = match geometry::place(&wheel, &rail, track) {
        Ok(p) => p,
        Err(e) => return fail("rail_profile_file", e.to_string(), problems),
    };
    let (range, step, fit) = (geometry::DEFAULT_RANGE_MM, geometry::DEFAULT_STEP_MM, geometry::DEFAULT_FIT_MM);
    let pair = format!("{wheel_path} on {rail_path}");
    let computed = match geometry::analyse(&placed, mode, range, step, fit) {
        Ok(g) => g,
        Err(e) => return fail("wheel_profile_file", format!("{pair}: {}", e.message), problems),
    };
    let conicity = match profile::EquivalentConicity::new(&computed.delta_r) {
        Ok(c) => c,
        Err(e) => return fail("wheel_profile_file", format!("the Δr of {pair}: {e}"), problems),
    };
    let point = conicity.at(amplitude);
    let (Some(lambda), Some(motion)) = (point.klingel, point.motion) else {
        let why = point.note.unwrap_or_else(|| "no periodic motion of this amplitude".into());
        let message = format!(
            "no equivalent conicity at {amplitude} mm for {pair} (its Δr over ±{range} mm supports up to {} mm): {why}",
            conicity.max_amplitude()
        );
        return fail("conicity_amplitude_mm", message, problems);
    };
    let linear = computed.linear;
    let near: Vec<&profile::geometry::Sample> =
        computed.samples.iter().filter(|s| s.shift_mm.abs() <= fit + 1e-9 * fit).collect();
    let largest_contact_jump_mm = near
        .windows(2)
        .flat_map(|w| {
            [(w[1].right.rail_y_mm - w[0].right.rail_y_mm).abs(), (w[1].left.rail_y_mm - w[0].left.rail_y_mm).abs()]
        })
        .fold(0.0, f64::max);
    let (eps, l_mm, delta0) = (linear.epsilon, linear.half_contact_distance_mm, linear.central_contact_angle);
    // The model is two circular arcs: λ = Rδ₀/(R − R′), ε = l/(R − R′). With δ₀ and l from the
    // profiles, R − R′ = l/ε and R = λₑ l/(ε δ₀) reproduce λₑ and ε; R′ > 0 needs λₑ > δ₀.
    let gap_mm = l_mm / eps;
    let tread_mm = lambda * gap_mm / delta0;
    let rail_head_mm = tread_mm - gap_mm;
    let facts = format!(
        "{pair} ({}) gives tan γe = {lambda} at {amplitude} mm, ε = {eps}, δ0 = {delta0} rad, l = {l_mm} mm",
        mode.words()
    );
    if !(delta0.is_finite() && delta0 > 0.0 && delta0 <= MAX_CONTACT_ANGLE) {
        let message = format!(
            "{facts}; the linear model needs a central contact angle 0 < δ0 ≤ {MAX_CONTACT_ANGLE} rad (check the \
             rail inclination and that the wheel's z = 0 is its nominal rolling circle)"
        );
        return fail("wheel_profile_file", message, problems);
    }
    if !(eps.is_finite() && eps > 0.0 && rail_head_mm.is_finite() && rail_head_mm > 0.0) {
        let message = format!(
            "{facts}; the model's two circular arcs need ε > 0 and tan γe > δ0 (a tread that encloses the rail \
             head: R = tan γe l/(ε δ0) = {tread_mm} mm, R' = R − l/ε = {rail_head_mm} mm), which this pair does \
             not have"
        );
        return fail("wheel_profile_file", message, problems);
    }
    let (Some(wheel_file), Some(rail_file)) = (wheel_file, rail_file) else {
        return ConicitySource::Given;
    };
    ConicitySource::Profiles(Box::new(ProfileGeometry {
        units,
        wheel_file,
        rail_file,
        wheel_path,
        rail_path,
        track_gauge_mm: gauge,
        rail_inclination: inclination_text.unwrap_or_default(),
        rail_inclination_rad: inclination,
        back_to_back_mm: back_to_back,
        rolling_radius_mm: track.rolling_radius_mm,
        contact_mode: mode.name(),
        range_mm: range,
        step_mm: step,
        fit_mm: fit,
        amplitude_mm: amplitude,
        turning_points_mm: [motion.left_mm, motion.right_mm],
        equivalent_conicity: lambda,
        regression_conicity: point.regression,
        linear_conicity: linear.conicity,
        epsilon: eps,
        gravitational_stiffness_per_load_per_mm: linear.gravitational_stiffness_per_load,
        half_contact_distance_mm: l_mm,
        central_contact_angle: delta0,
        largest_contact_jump_mm,
        method: PROFILE_METHOD,
        tread_radius: tread_mm / mm_per_unit,
        rail_head_radius: rail_head_mm / mm_per_unit,
        contact_half_distance: l_mm / mm_per_unit,
    }))
}

impl WheelRailSources {
    /// The critical speed's sensitivities to the contact's own inputs, from `s`, its sensitivities to
    /// the file keys (dimensionless elasticities), for the inputs that were computed:
    /// * `creep = "kalker"`: `youngs_modulus` (wheel and rail together) S_E = (S_f + S_f′)/3 and
    ///   `axle_load` with its effect through f and f′, S_W + (2/3)(S_f + S_f′) — Hertz gives
    ///   a, b ∝ (N/E*)^{1/3} at a fixed a/b and G ∝ E at a fixed ν, so f, f′ ∝ E^{1/3} N^{2/3};
    /// * a Δr table: `conicity` S_λ = S_δ₀ (λ ∝ δ₀ at fixed R, R′);
    /// * a profile pair: `conicity` S_λ = S_δ₀ and `epsilon` S_ε = S_R′ (R − R′)/R′ − S_λ (R′ raises λ
    ///   and ε with elasticity R′/(R − R′) each).
    pub fn contact_sensitivities(
        &self,
        s: &std::collections::BTreeMap<String, f64>,
    ) -> std::collections::BTreeMap<String, f64> {
        let get = |key: VehicleKey| s.iter().find(|(k, _)| wheel_rail_key(k) == key.name()).map(|(_, v)| *v);
        let mut out = std::collections::BTreeMap::new();
        if let (CreepSource::Kalker(_), Some(s_f), Some(s_fp), Some(s_w)) =
            (&self.creep, get(VehicleKey::CreepLongitudinal), get(VehicleKey::CreepLateral), get(VehicleKey::AxleLoad))
        {
            out.insert("youngs_modulus".to_owned(), (s_f + s_fp) / 3.0);
            out.insert("axle_load".to_owned(), s_w + 2.0 * (s_f + s_fp) / 3.0);
        }
        match (&self.conicity, get(VehicleKey::ContactAngle)) {
            (ConicitySource::DeltaR(_), Some(s_delta)) => {
                out.insert("conicity".to_owned(), s_delta);
            }
            (ConicitySource::Profiles(p), Some(s_delta)) => {
                out.insert("conicity".to_owned(), s_delta);
                if let Some(s_rail) = get(VehicleKey::RailHeadRadius) {
                    let gap = p.tread_radius - p.rail_head_radius;
                    out.insert("epsilon".to_owned(), s_rail * gap / p.rail_head_radius - s_delta);
                }
            }
            _ => {}
        }
        out
    }

    /// The model's file keys whose values were computed from the contact instead of read from the
    /// file: f and f′ for `creep = "kalker"`; δ₀ for a Δr table; R, R′, δ₀ and l for a profile pair.
    /// A sensitivity to one of these is to the computed number, not to anything the user wrote.
    pub fn computed_keys(&self) -> Vec<&'static str> {
        let mut keys = Vec::new();
        if let CreepSource::Kalker(_) = self.creep {
            keys.extend([VehicleKey::CreepLongitudinal.name(), VehicleKey::CreepLateral.name()]);
        }
        match self.conicity {
            ConicitySource::Given => {}
            ConicitySource::DeltaR(_) => keys.push(VehicleKey::ContactAngle.name()),
            ConicitySource::Profiles(_) => keys.extend(PROFILE_COMPUTED.iter().map(|k| k.name())),
        }
        keys
    }

    /// The sensitivities to what the user can change in the file: `s` (to the model's file keys)
    /// without the [`computed_keys`](WheelRailSources::computed_keys), with the attached
    /// [`contact_sensitivities`](WheelRailSources::contact_sensitivities) in their place.
    pub fn file_sensitivities(
        &self,
        s: &std::collections::BTreeMap<String, f64>,
    ) -> std::collections::BTreeMap<String, f64> {
        let computed = self.computed_keys();
        let mut out: std::collections::BTreeMap<String, f64> =
            s.iter().filter(|(k, _)| !computed.contains(&wheel_rail_key(k))).map(|(k, v)| (k.clone(), *v)).collect();
        // Named as `s` names its keys: `axle_load`'s total sensitivity replaces its direct one.
        let prefix = if s.keys().any(|k| k.starts_with(NESTED_PREFIX)) { NESTED_PREFIX } else { "" };
        out.extend(self.sensitivities.iter().map(|(k, v)| (format!("{prefix}{k}"), *v)));
        out
    }

    /// These sources with [`WheelRailSources::contact_sensitivities`] of `s` attached (for the JSON).
    pub fn with_sensitivities(mut self, s: &std::collections::BTreeMap<String, f64>) -> WheelRailSources {
        self.sensitivities = self.contact_sensitivities(s);
        self
    }

    /// True when every input was given as a number in the file.
    pub fn all_given(&self) -> bool {
        self.creep == CreepSource::Given && self.conicity == ConicitySource::Given
    }

    /// One line per computed input, for a terminal (nothing for inputs given as numbers).
    pub fn summary(&self, sig: impl Fn(f64, usize) -> String) -> Vec<String> {
        let mut lines = Vec::new();
        if let CreepSource::Kalker(k) = &self.creep {
            let force = k.units.unit_symbol(Dimension::Force);
            lines.push(format!(
                "f, f' from Hertz + Kalker     {}, {} {force} (a/b = {}, N = {} {force})",
                sig(k.f, 6),
                sig(k.f_p, 6),
                sig(k.semi_axis_a / k.semi_axis_b, 4),
                sig(k.normal_load, 6)
            ));
        }
        if let ConicitySource::DeltaR(d) = &self.conicity {
            lines.push(format!(
                "lambda from the Δr table      {} = tan γe at {} mm of {} (EN 15302 Method 1)",
                sig(d.equivalent_conicity, 6),
                sig(d.amplitude_mm, 4),
                d.path
            ));
        }
        if let ConicitySource::Profiles(p) = &self.conicity {
            lines.push(format!(
                "lambda from the profiles      {} = tan γe at {} mm of {} on {} (EN 15302 Method 1, {}); ε = {}, \
                 δ0 = {} rad, l = {} mm",
                sig(p.equivalent_conicity, 6),
                sig(p.amplitude_mm, 4),
                p.wheel_path,
                p.rail_path,
                p.contact_mode,
                sig(p.epsilon, 6),
                sig(p.central_contact_angle, 6),
                sig(p.half_contact_distance_mm, 6)
            ));
        }
        lines
    }

    /// A Markdown section saying where f, f′ and λ came from (file units, `sig` formats to significant
    /// digits). With the critical speed's sensitivities `S` to the file keys (`creep_longitudinal`,
    /// `creep_lateral`, `axle_load`), it adds those to the inputs of the computation: Hertz gives
    /// a, b ∝ (N/E*)^{1/3} at a fixed a/b and G ∝ E at a fixed ν, so f, f′ ∝ E^{1/3} N^{2/3} and
    /// S_E = (S_f + S_f′)/3, S_W(through f, f′ too) = S_W + (2/3)(S_f + S_f′).
    pub fn markdown(
        &self,
        sig: impl Fn(f64, usize) -> String,
        sensitivities: &std::collections::BTreeMap<String, f64>,
    ) -> String {
        let mut out = String::from("## Where the wheel–rail inputs came from\n\n");
        match &self.creep {
            CreepSource::Given => {
                out.push_str("- f and f′: `creep_longitudinal`, `creep_lateral` as given in the file.\n")
            }
            CreepSource::Kalker(k) => {
                let length = k.units.unit_symbol(Dimension::Length);
                let force = k.units.unit_symbol(Dimension::Force);
                let pressure = k.units.unit_symbol(Dimension::Pressure);
                let tread =
                    k.tread_radius.map_or("∞ (coned tread)".to_owned(), |r| format!("{} {length}", sig(r, 6)));
                let _ = writeln!(
                    out,
                    "- f and f′: computed by Hertz + Kalker (`creep = \"kalker\"`) for one wheel: r₀ = {} {length}, \
                     R = {tread}, R′ = {} {length}, N = W/2 = {} {force}; wheel E = {} {pressure}, ν = {}; rail E = {} \
                     {pressure}, ν = {}. Hertz's ellipse a = {} {length} (rolling), b = {} {length}, a/b = {}, \
                     p₀ = {} {pressure}; Kalker (G = {} {pressure}, ν = {}) C₁₁ = {}, C₂₂ = {}: \
                     **f = f₁₁ = G ab C₁₁ = {} {force}, f′ = f₂₂ = G ab C₂₂ = {} {force}** (f₂₃ = {} {force} {length}, \
                     spin neglected by the model). Table: {}.",
                    sig(k.rolling_radius, 6),
                    sig(k.rail_head_radius, 6),
                    sig(k.normal_load, 6),
                    sig(k.wheel_youngs_modulus, 4),
                    sig(k.wheel_poisson_ratio, 4),
                    sig(k.rail_youngs_modulus, 4),
                    sig(k.rail_poisson_ratio, 4),
                    sig(k.semi_axis_a, 5),
                    sig(k.semi_axis_b, 5),
                    sig(k.semi_axis_a / k.semi_axis_b, 5),
                    sig(k.maximum_pressure, 4),
                    sig(k.shear_modulus, 4),
                    sig(k.combined_poisson_ratio, 4),
                    sig(k.c11, 4),
                    sig(k.c22, 4),
                    sig(k.f, 6),
                    sig(k.f_p, 6),
                    sig(k.f23, 4),
                    k.table
                );
                let derived = self.contact_sensitivities(sensitivities);
                if let (Some(s_e), Some(s_total), Some(s_w)) = (
                    derived.get("youngs_modulus"),
                    derived.get("axle_load"),
                    sensitivities.get(VehicleKey::AxleLoad.name()),
                ) {
                    let _ = writeln!(
                        out,
                        "- Sensitivity of the critical speed to the contact's inputs (dimensionless, from those to f \
                         and f′, as f, f′ ∝ E^(1/3) N^(2/3) at a fixed a/b): to Young's modulus of wheel and rail \
                         together S_E = (S_f + S_f′)/3 = {}; to the axle load with its effect through f and f′ \
                         S_W + (2/3)(S_f + S_f′) = {} (S_W = {} alone, through the gravitational stiffness).",
                        sig(*s_e, 4),
                        sig(*s_total, 4),
                        sig(*s_w, 4)
                    );
                }
            }
        }
        match &self.conicity {
            ConicitySource::Given => out.push_str(
                "- λ: from `tread_radius`, `rail_head_radius` and `contact_angle` as given (λ = Rδ₀/(R − R′), \
                 two circular arcs).\n",
            ),
            ConicitySource::DeltaR(d) => {
                let _ = writeln!(
                    out,
                    "- λ: the equivalent conicity **tan γₑ = {}** at amplitude ŷ = {} mm (turning points {} and {} mm) \
                     of the Δr table `{}` ({} points, read from `{}`), by {}; Method 2 (regression) gives {}. \
                     `contact_angle` is the equivalent δ₀ = λ(R − R′)/R = {} rad, so that the model's \
                     λ = Rδ₀/(R − R′) equals tan γₑ; ε = l/(R − R′) (gravitational stiffness) comes from \
                     `tread_radius` and `rail_head_radius` as given, as a Δr table has no contact angles.",
                    sig(d.equivalent_conicity, 6),
                    sig(d.amplitude_mm, 4),
                    sig(d.turning_points_mm[0], 5),
                    sig(d.turning_points_mm[1], 5),
                    d.file,
                    d.points,
                    d.path,
                    d.method,
                    d.regression_conicity.map_or("—".to_owned(), |r| sig(r, 6)),
                    sig(d.contact_angle, 6)
                );
                if sensitivities.contains_key(VehicleKey::ContactAngle.name()) {
                    out.push_str(
                        "- Sensitivities: the one to `contact_angle` is the sensitivity to λ = tan γₑ (λ ∝ δ₀ at \
                         fixed R, R′); those to `tread_radius` and `rail_head_radius` hold δ₀, not λ, fixed.\n",
                    );
                }
            }
            ConicitySource::Profiles(p) => {
                let length = p.units.unit_symbol(Dimension::Length);
                let _ = writeln!(
                    out,
                    "- λ, ε, δ₀ and l: from the wheel profile `{}` on the rail profile `{}` (read from `{}` and `{}`), \
                     track gauge {} mm, rail inclination {} ({} rad), back-to-back distance {} mm, r₀ = {} mm, {} \
                     (`contact_mode = \"{}\"`): Δr over ±{} mm in steps of {} mm, linear quantities fitted over ±{} mm.\n\n\
                     | quantity | from the profiles | the model's two-arc form |\n|---|---|---|\n\
                     | λ (used): tan γₑ at ŷ = {} mm, {} (turning points {}, {} mm) | **{}** | Rδ₀/(R − R′) = {} |\n\
                     | tan γₑ by Method 2 (regression), for comparison | {} | |\n\
                     | λ = ½ dΔr/dq at the centre, for comparison | {} | |\n\
                     | ε = (l/2) d(δ_R − δ_L)/dq (used) | **{}** | l/(R − R′) = {} |\n\
                     | gravitational stiffness per axle load k_g/W (1/mm) | {} | ε/l = {} |\n\
                     | central contact angle δ₀ (rad) (used) | **{}** | `contact_angle` |\n\
                     | l, half the distance between the central contact points (mm) (used) | **{}** | \
                     `contact_half_distance` = {} {length} |\n\n\
                     The model takes two circular arcs; `tread_radius` R = λ l/(ε δ₀) = {} {length} and \
                     `rail_head_radius` R′ = R − l/ε = {} {length} are the equivalent radii that give it the \
                     profiles' λ and ε (not the profiles' local radii). The model's gravitational stiffness is ε/l; \
                     the profiles' own k_g/W differs from it by what the linear model neglects. Within ±{} mm the \
                     contact points move by at most {} mm on the rails between neighbouring samples {} mm apart; a \
                     move much larger than the step is a jump of the contact, and λ, ε are then slopes fitted \
                     across it.",
                    p.wheel_file,
                    p.rail_file,
                    p.wheel_path,
                    p.rail_path,
                    sig(p.track_gauge_mm, 6),
                    p.rail_inclination,
                    sig(p.rail_inclination_rad, 5),
                    sig(p.back_to_back_mm, 6),
                    sig(p.rolling_radius_mm, 6),
                    profile::geometry::Mode::from_name(p.contact_mode).map_or("", |m| m.words()),
                    p.contact_mode,
                    sig(p.range_mm, 3),
                    sig(p.step_mm, 3),
                    sig(p.fit_mm, 3),
                    sig(p.amplitude_mm, 4),
                    p.method,
                    sig(p.turning_points_mm[0], 5),
                    sig(p.turning_points_mm[1], 5),
                    sig(p.equivalent_conicity, 6),
                    sig(p.tread_radius * p.central_contact_angle / (p.tread_radius - p.rail_head_radius), 6),
                    p.regression_conicity.map_or("—".to_owned(), |r| sig(r, 6)),
                    sig(p.linear_conicity, 6),
                    sig(p.epsilon, 6),
                    sig(p.contact_half_distance / (p.tread_radius - p.rail_head_radius), 6),
                    sig(p.gravitational_stiffness_per_load_per_mm, 6),
                    sig(p.epsilon / p.half_contact_distance_mm, 6),
                    sig(p.central_contact_angle, 6),
                    sig(p.half_contact_distance_mm, 6),
                    sig(p.contact_half_distance, 6),
                    sig(p.tread_radius, 6),
                    sig(p.rail_head_radius, 6),
                    sig(p.fit_mm, 3),
                    sig(p.largest_contact_jump_mm, 4),
                    sig(p.step_mm, 3),
                );
                let derived = self.contact_sensitivities(sensitivities);
                if let (Some(s_lambda), Some(s_eps)) = (derived.get("conicity"), derived.get("epsilon")) {
                    let _ = writeln!(
                        out,
                        "- Sensitivities: of the critical speed to λ (at fixed ε) S_λ = S_δ₀ = {}; to ε (at fixed λ) \
                         S_ε = S_R′ (R − R′)/R′ − S_λ = {}. Those listed for `tread_radius`, `rail_head_radius` and \
                         `contact_angle` belong to the equivalent two-arc inputs, not to a property of the profiles.",
                        sig(*s_lambda, 4),
                        sig(*s_eps, 4)
                    );
                }
            }
        }
        out.push('\n');
        out
    }
}
