//! The `[nonlinear]` table of a vehicle file, read with raildyn's vehicle-file machinery
//! (`raildyn::vehicle`: the same size limit, syntax and unreadable-file messages, the same
//! [`Problem`]s and [`VehicleFileError`]), so that it reads and reports like the rest of the file:
//! every problem at once, each naming the key, the value and what is wrong, misspelt keys with a
//! suggestion.
//!
//! ```toml
//! [nonlinear]
//! creep_law = "shen_hedrick_elkins"  # "linear" | "shen_hedrick_elkins" | "cubic"
//! friction_coefficient = 0.3         # μ; required by a saturating law, refused by "linear"
//! flange_clearance = 0.009           # δ [m or ft]; optional, together with flange_stiffness
//! flange_stiffness = 1.5e7           # k_f [N/m or lbf/ft]
//! speed_range = [20.0, 80.0]         # speeds of the bifurcation diagram [m/s or ft/s]; optional
//! ramp_rate = 0.2                    # deceleration of the ramp-down [m/s² or ft/s²]; optional
//! report_speeds = [50.0, 60.0]       # speeds at which the cycle is reported; optional
//! branch_steps = 40                  # speed steps of a branch over the range; optional (4–400)
//! wheel_rail_geometry = "linear"     # or "profiles": Δr(y), contact angles from the profile pair
//! geometry_range_mm = 8.0            # with "profiles": the table's half-width (mm); optional
//! geometry_step_mm = 0.05            # with "profiles": the table's step (mm); optional
//! ```
//!
//! `wheel_rail_geometry = "profiles"` takes the profile pair the vehicle's wheel–rail data name
//! (`wheel_profile_file`, `rail_profile_file` and the track) and tabulates it
//! ([`crate::geometry`]); it needs the flange model (`flange_clearance` inside the table, which
//! takes over before the table ends) and `creep_law = "shen_hedrick_elkins"` (the Hopf analysis
//! adds the interpolated geometry's second-order terms to that law's, both of degree 2).
//!
//! Values are in the file's units. The rest of the file is read by [`raildyn::Vehicle`], which
//! leaves this table alone.

use std::path::Path;

use raildyn::Vehicle;
use raildyn::nested::unknown_keys_capped;
use raildyn::units::{Dimension, UnitSystem};
use raildyn::vehicle::{Problem, ProblemKind, VehicleFileError, describe_value, edit_distance};

use crate::creep::CreepLaw;
use crate::geometry::{self, ProfileGeometry, WheelRailGeometry};
use crate::model::{Flange, Nonlinearity};

/// The table's name.
pub const TABLE: &str = "nonlinear";

/// Every key of the table with its meaning and dimension (`None`: a name or plain number).
const KEYS: &[(&str, &str, Option<Dimension>)] = &[
    ("creep_law", "the creep law: \"linear\", \"shen_hedrick_elkins\" or \"cubic\"", None),
    ("friction_coefficient", "μ, the wheel–rail friction coefficient", None),
    ("flange_clearance", "δ, the lateral play of a wheelset before its flange touches", Some(Dimension::Length)),
    ("flange_stiffness", "k_f, the lateral stiffness of the flange contact", Some(Dimension::Stiffness)),
    ("speed_range", "[lowest, highest] speed of the bifurcation diagram", Some(Dimension::Speed)),
    ("ramp_rate", "the deceleration of the ramp-down", None),
    ("report_speeds", "speeds at which the cycle's amplitude and frequency are reported", Some(Dimension::Speed)),
    ("branch_steps", "speed steps of a branch over the speed range", None),
    ("wheel_rail_geometry", "the wheel–rail geometry: \"linear\" or \"profiles\"", None),
    ("geometry_range_mm", "the half-width of the profile pair's table (mm)", None),
    ("geometry_step_mm", "the step of the profile pair's table (mm)", None),
];

/// The admissible `branch_steps`.
pub const BRANCH_STEPS_RANGE: (usize, usize) = (4, 400);

/// Largest number of `report_speeds`.
pub const MAX_REPORT_SPEEDS: usize = 50;

/// What the `[nonlinear]` table holds, validated, in the file's units.
#[derive(Clone, Debug, PartialEq)]
pub struct NonlinearSpec {
    /// Creep law, friction and flange.
    pub nonlinearity: Nonlinearity,
    /// Speeds of the bifurcation diagram, if given.
    pub speed_range: Option<(f64, f64)>,
    /// Deceleration of the ramp-down, if given.
    pub ramp_rate: Option<f64>,
    /// Speeds at which the cycle is reported.
    pub report_speeds: Vec<f64>,
    /// Speed steps of a branch over the speed range, if given.
    pub branch_steps: Option<usize>,
    /// The wheel–rail geometry (tabulated from the profile pair for `"profiles"`).
    pub geometry: WheelRailGeometry,
}

/// A vehicle file with its `[nonlinear]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct HuntingVehicle {
    /// The vehicle, as raildyn reads it.
    pub vehicle: Vehicle,
    /// The table.
    pub nonlinear: NonlinearSpec,
}

/// Every problem found in one file, the vehicle's and the table's together: raildyn's error, one
/// line per problem, `file: key: message`.
pub type HuntingFileError = VehicleFileError;

/// A problem with `key` whose message is a sentence of this reader (no raildyn kind says it).
fn sentence(key: &str, message: impl Into<String>) -> Problem {
    Problem::new(key, ProblemKind::Resolution { message: message.into() })
}

/// raildyn's wrong-type kind, naming a scalar's value too (`found an integer (2)`): a key of this
/// table holds a name or a few numbers, so the value says what was meant.
fn wrong_type(expected: &str, found: &toml::Value) -> ProblemKind {
    let described = describe_value(found);
    let found = match found {
        toml::Value::Integer(_) | toml::Value::Float(_) | toml::Value::Boolean(_) | toml::Value::Datetime(_) => {
            format!("{described} ({found})")
        }
        _ => described,
    };
    ProblemKind::WrongType { expected: expected.into(), found }
}

impl HuntingVehicle {
    /// Reads a vehicle file with a `[nonlinear]` table; `file_name` labels the messages.
    pub fn from_toml_str(text: &str, file_name: &str) -> Result<HuntingVehicle, HuntingFileError> {
        // The vehicle's unknown keys and the table's named together up to raildyn's limit, the rest
        // counted once.
        let error = |problems| HuntingFileError { file: file_name.to_owned(), problems: unknown_keys_capped(problems) };
        // An oversized file or a syntax error is refused whole, as raildyn refuses it.
        let table = raildyn::vehicle::parse_table(text, file_name)?;
        let vehicle = Vehicle::from_toml_str(text, file_name);
        let mut problems: Vec<Problem> = match &vehicle {
            Ok(_) => Vec::new(),
            Err(e) => e.problems.clone(),
        };
        let units = table.get("units").and_then(toml::Value::as_str).and_then(UnitSystem::from_name);
        let nonlinear = match table.get(TABLE) {
            None => {
                problems.push(sentence(
                    TABLE,
                    format!(
                        "missing table [{TABLE}]: hunting needs at least creep_law and, for a saturating law, \
                         friction_coefficient (see README, \"Nonlinear hunting\")"
                    ),
                ));
                None
            }
            Some(toml::Value::Table(entries)) => read_table(entries, units, vehicle.as_ref().ok(), &mut problems),
            Some(other) => {
                problems.push(Problem::new(TABLE, wrong_type("a table", other)));
                None
            }
        };
        match (vehicle, nonlinear) {
            (Ok(vehicle), Some(nonlinear)) if problems.is_empty() => Ok(HuntingVehicle { vehicle, nonlinear }),
            _ => Err(error(problems)),
        }
    }

    /// Reads a vehicle file with a `[nonlinear]` table (an oversized or unreadable file refused as
    /// raildyn refuses it).
    pub fn from_file(path: impl AsRef<Path>) -> Result<HuntingVehicle, HuntingFileError> {
        let (text, file) = raildyn::vehicle::read_vehicle_file(path.as_ref())?;
        HuntingVehicle::from_toml_str(&text, &file)
    }
}

fn unit(units: Option<UnitSystem>, dimension: Option<Dimension>) -> String {
    match (units, dimension) {
        (Some(u), Some(d)) => format!(" {}", u.unit_symbol(d)),
        _ => String::new(),
    }
}

/// A finite number (integer or float), or the problem.
fn number(value: &toml::Value) -> Result<f64, ProblemKind> {
    let x = match value {
        toml::Value::Float(x) => *x,
        toml::Value::Integer(i) => *i as f64,
        other => return Err(wrong_type("a number", other)),
    };
    if x.is_finite() { Ok(x) } else { Err(ProblemKind::NonFinite { value: x }) }
}

fn positive(value: &toml::Value) -> Result<f64, ProblemKind> {
    let x = number(value)?;
    if x > 0.0 { Ok(x) } else { Err(ProblemKind::NotPositive { value: x }) }
}

fn speeds(value: &toml::Value) -> Result<Vec<f64>, ProblemKind> {
    let toml::Value::Array(items) = value else {
        return Err(wrong_type("an array of speeds", value));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, v)| positive(v).map_err(|e| ProblemKind::Resolution { message: format!("element {}: {e}", i + 1) }))
        .collect()
}

fn read_table(
    entries: &toml::Table,
    units: Option<UnitSystem>,
    vehicle: Option<&Vehicle>,
    problems: &mut Vec<Problem>,
) -> Option<NonlinearSpec> {
    let start = problems.len();
    let key = |k: &str| format!("{TABLE}.{k}");
    // Listed once per file by raildyn's cap, so made once here.
    let accepted = format!("{} in [{TABLE}]", KEYS.iter().map(|(k, _, _)| *k).collect::<Vec<_>>().join(", "));
    for name in entries.keys() {
        if KEYS.iter().any(|(k, _, _)| k == name) {
            continue;
        }
        let lower = name.to_lowercase();
        let suggestion = KEYS
            .iter()
            .map(|(k, _, _)| (edit_distance(&lower, k), *k))
            .filter(|(d, k)| *d <= (k.len() / 3).max(2))
            .min_by_key(|(d, _)| *d);
        let kind = match suggestion {
            Some((_, k)) => ProblemKind::UnknownKey { suggestion: Some(k.to_owned()) },
            None => ProblemKind::UnknownNestedKey { accepted: accepted.clone() },
        };
        problems.push(Problem::new(&key(name), kind));
    }
    let law = match entries.get("creep_law") {
        None => {
            problems.push(Problem::new(&key("creep_law"), ProblemKind::MissingKey { expected: KEYS[0].1.into() }));
            None
        }
        Some(toml::Value::String(s)) => match CreepLaw::from_name(s) {
            Some(law) => Some(law),
            None => {
                let names: Vec<String> = CreepLaw::ALL.iter().map(|l| format!("\"{l}\"")).collect();
                let close = CreepLaw::ALL.iter().find(|l| edit_distance(&s.to_lowercase(), l.name()) <= 3);
                let hint = close.map_or(String::new(), |l| format!(" (did you mean \"{l}\"?)"));
                problems.push(sentence(
                    &key("creep_law"),
                    format!("unknown creep law {s:?}{hint}; accepted: {}", names.join(", ")),
                ));
                None
            }
        },
        Some(other) => {
            problems.push(Problem::new(&key("creep_law"), wrong_type("a string", other)));
            None
        }
    };
    let friction = entries.get("friction_coefficient").map(positive);
    let friction = match (law, friction) {
        (Some(CreepLaw::Linear), Some(_)) => {
            problems.push(sentence(
                &key("friction_coefficient"),
                "the linear creep law does not saturate, so a friction coefficient would have no effect; remove it \
                 or choose creep_law = \"shen_hedrick_elkins\" or \"cubic\"",
            ));
            None
        }
        (Some(CreepLaw::Linear), None) => Some(f64::INFINITY),
        (Some(law), None) => {
            problems.push(Problem::new(
                &key("friction_coefficient"),
                ProblemKind::MissingKey { expected: format!("μ, required by creep_law = \"{law}\"") },
            ));
            None
        }
        (_, Some(Err(e))) => {
            problems.push(Problem::new(&key("friction_coefficient"), e));
            None
        }
        (_, Some(Ok(mu))) => Some(mu),
        (None, None) => None,
    };
    let length = unit(units, Some(Dimension::Length));
    let clearance = entries.get("flange_clearance").map(|v| {
        number(v).and_then(|x| {
            if x > 0.0 {
                Ok(x)
            } else if x == 0.0 {
                Err(ProblemKind::Resolution { message: format!(
                    "a flange clearance of 0{length} keeps the flange always in contact, a linear spring the linear \
                     analysis does not include; it must be positive"
                ) })
            } else {
                Err(ProblemKind::Resolution { message: format!("a negative flange clearance ({x:?}{length}) is an overlap; it must be positive") })
            }
        })
    });
    let stiffness = entries.get("flange_stiffness").map(positive);
    let flange = match (clearance, stiffness) {
        (None, None) => Some(None),
        (Some(Ok(clearance)), Some(Ok(stiffness))) => Some(Some(Flange { clearance, stiffness })),
        (c, s) => {
            for (name, given, other) in [("flange_clearance", &c, &s), ("flange_stiffness", &s, &c)] {
                match (given, other) {
                    (Some(Err(e)), _) => problems.push(Problem::new(&key(name), e.clone())),
                    (None, Some(_)) => problems.push(Problem::new(
                        &key(name),
                        ProblemKind::MissingKey {
                            expected: "flange_clearance and flange_stiffness go together, both or neither".into(),
                        },
                    )),
                    _ => {}
                }
            }
            None
        }
    };
    let speed_range = match entries.get("speed_range").map(speeds) {
        None => Some(None),
        Some(Ok(v)) if v.len() == 2 && v[0] < v[1] => Some(Some((v[0], v[1]))),
        Some(Ok(v)) => {
            problems.push(sentence(
                &key("speed_range"),
                format!(
                    "expected two increasing speeds [lowest, highest]{}, found {v:?}",
                    unit(units, Some(Dimension::Speed))
                ),
            ));
            None
        }
        Some(Err(e)) => {
            problems.push(Problem::new(&key("speed_range"), e));
            None
        }
    };
    let ramp_rate = match entries.get("ramp_rate").map(positive) {
        None => Some(None),
        Some(Ok(r)) => Some(Some(r)),
        Some(Err(e)) => {
            problems.push(Problem::new(&key("ramp_rate"), e));
            None
        }
    };
    let report_speeds = match entries.get("report_speeds").map(speeds) {
        None => Some(Vec::new()),
        Some(Ok(v)) if v.len() <= MAX_REPORT_SPEEDS => Some(v),
        Some(Ok(v)) => {
            problems.push(sentence(&key("report_speeds"), format!("{} speeds; at most {MAX_REPORT_SPEEDS}", v.len())));
            None
        }
        Some(Err(e)) => {
            problems.push(Problem::new(&key("report_speeds"), e));
            None
        }
    };
    let (fewest, most) = BRANCH_STEPS_RANGE;
    let branch_steps = match entries.get("branch_steps") {
        None => Some(None),
        Some(toml::Value::Integer(k)) if (fewest as i64..=most as i64).contains(k) => Some(Some(*k as usize)),
        Some(other) => {
            let whole = format!("a whole number from {fewest} to {most}");
            // Inadmissible's layout, with the number as written (`found 500`, not `500.0`).
            let kind = match other {
                toml::Value::Integer(_) | toml::Value::Float(_) => {
                    ProblemKind::Resolution { message: format!("found {other}: must be {whole}") }
                }
                _ => wrong_type(&whole, other),
            };
            problems.push(Problem::new(&key("branch_steps"), kind));
            None
        }
    };
    let geometry = read_geometry(entries, law, flange.flatten(), vehicle, problems);
    if problems.len() > start {
        return None;
    }
    Some(NonlinearSpec {
        nonlinearity: Nonlinearity { creep_law: law?, friction_coefficient: friction?, flange: flange? },
        speed_range: speed_range?,
        ramp_rate: ramp_rate?,
        report_speeds: report_speeds?,
        branch_steps: branch_steps?,
        geometry: geometry?,
    })
}

/// `wheel_rail_geometry` with `geometry_range_mm` and `geometry_step_mm`; for `"profiles"` the
/// vehicle's profile pair tabulated (only once the vehicle itself has been read without problems).
fn read_geometry(
    entries: &toml::Table,
    law: Option<CreepLaw>,
    flange: Option<Flange>,
    vehicle: Option<&Vehicle>,
    problems: &mut Vec<Problem>,
) -> Option<WheelRailGeometry> {
    let key = |k: &str| format!("{TABLE}.{k}");
    let start = problems.len();
    let profiles = match entries.get("wheel_rail_geometry") {
        None => false,
        Some(toml::Value::String(s)) if s == "linear" => false,
        Some(toml::Value::String(s)) if s == "profiles" => true,
        Some(toml::Value::String(s)) => {
            let close = WheelRailGeometry::NAMES.iter().find(|n| edit_distance(&s.to_lowercase(), n) <= 3);
            let hint = close.map_or(String::new(), |n| format!(" (did you mean \"{n}\"?)"));
            problems.push(sentence(
                &key("wheel_rail_geometry"),
                format!("unknown wheel–rail geometry {s:?}{hint}; accepted: \"linear\", \"profiles\""),
            ));
            false
        }
        Some(other) => {
            problems.push(Problem::new(&key("wheel_rail_geometry"), wrong_type("a string", other)));
            false
        }
    };
    let mut millimetres = |name: &str, default: f64, bounds: (f64, f64)| -> f64 {
        match entries.get(name) {
            None => default,
            Some(_) if !profiles => {
                problems.push(Problem::new(
                    &key(name),
                    ProblemKind::OnlyWith { needs: "wheel_rail_geometry = \"profiles\"".into() },
                ));
                default
            }
            Some(v) => match number(v) {
                Ok(x) if (bounds.0..=bounds.1).contains(&x) => x,
                Ok(x) => {
                    problems.push(Problem::new(
                        &key(name),
                        ProblemKind::Inadmissible {
                            value: x,
                            why: format!("must lie from {} to {} mm", bounds.0, bounds.1),
                        },
                    ));
                    default
                }
                Err(e) => {
                    problems.push(Problem::new(&key(name), e));
                    default
                }
            },
        }
    };
    let range = millimetres("geometry_range_mm", geometry::DEFAULT_RANGE_MM, (0.5, 40.0));
    let step =
        millimetres("geometry_step_mm", geometry::DEFAULT_STEP_MM, (geometry::MIN_STEP_MM, geometry::MAX_STEP_MM));
    if !profiles {
        return (problems.len() == start).then_some(WheelRailGeometry::Linear);
    }
    if let Some(law) = law
        && law != CreepLaw::ShenHedrickElkins
    {
        problems.push(sentence(
            &key("wheel_rail_geometry"),
            format!(
                "\"profiles\" is taken with creep_law = \"shen_hedrick_elkins\" only, not \"{law}\": the Hopf analysis \
                 adds the interpolated geometry's second-order terms (degree 2) to that law's leading term, also of \
                 degree 2; with the linear or cubic law they would lead instead, which it does not yet analyse"
            ),
        ));
    }
    let Some(flange) = flange else {
        problems.push(sentence(&key("wheel_rail_geometry"),
            format!(
                "\"profiles\" needs the flange model (flange_clearance and flange_stiffness): the profile table ends at \
                 ±{range} mm, the geometry is not extrapolated beyond it, and the flange must take over before"
            ),
        ));
        return None;
    };
    let vehicle = vehicle?;
    let tables = match ProfileGeometry::from_vehicle(vehicle, range, step) {
        Ok(t) => t,
        Err(e) => {
            problems.push(sentence(&key("wheel_rail_geometry"), format!("\"profiles\": {e}")));
            return None;
        }
    };
    // The flange must touch well inside the table: a cycle reaching the table's end has pressed
    // the flange by the remainder.
    if flange.clearance >= 0.9 * tables.range {
        let unit = unit(Some(vehicle.units()), Some(Dimension::Length));
        problems.push(sentence(
            &key("geometry_range_mm"),
            format!(
                "the profile table of ±{range} mm (±{}{unit}) is too short for flange_clearance = {}{unit}: the \
                 flange must touch within 90 % of the table, so that it takes over before the table ends; give a \
                 larger geometry_range_mm or a smaller flange_clearance",
                sigfig::sig(tables.range, 4),
                flange.clearance
            ),
        ));
    }
    (problems.len() == start).then(|| WheelRailGeometry::Profiles(Box::new(tables)))
}
