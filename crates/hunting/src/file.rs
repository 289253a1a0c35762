//! The `[nonlinear]` table of a vehicle file, read with the same rules as raildyn's vehicle
//! files: every problem reported at once, each naming the key, the value and what is wrong,
//! misspelt keys with a suggestion.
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

use std::fmt;
use std::path::Path;

use raildyn::Vehicle;
use raildyn::units::{Dimension, UnitSystem};
use raildyn::vehicle::{MAX_FILE_BYTES, edit_distance};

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

/// Every problem found in one file: `key: message` each (the key empty for the whole file).
#[derive(Clone, Debug, PartialEq)]
pub struct HuntingFileError {
    /// The file name, labelling every line.
    pub file: String,
    /// `(key, message)`, never empty.
    pub problems: Vec<(String, String)>,
}

impl fmt::Display for HuntingFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (key, message)) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            if key.is_empty() {
                write!(f, "{}: {message}", self.file)?
            } else {
                write!(f, "{}: {key}: {message}", self.file)?
            }
        }
        Ok(())
    }
}

impl std::error::Error for HuntingFileError {}

impl HuntingVehicle {
    /// Reads a vehicle file with a `[nonlinear]` table; `file_name` labels the messages.
    pub fn from_toml_str(text: &str, file_name: &str) -> Result<HuntingVehicle, HuntingFileError> {
        let error = |problems| HuntingFileError { file: file_name.to_owned(), problems };
        let vehicle = Vehicle::from_toml_str(text, file_name);
        let mut problems: Vec<(String, String)> = match &vehicle {
            Ok(_) => Vec::new(),
            Err(e) => e.problems.iter().map(|p| (p.key.clone(), p.kind.to_string())).collect(),
        };
        // A syntax error or an oversized file has been reported; there is no table to read.
        let Ok(table) = text.parse::<toml::Table>() else { return Err(error(problems)) };
        if text.len() > MAX_FILE_BYTES {
            return Err(error(problems));
        }
        let units = table.get("units").and_then(toml::Value::as_str).and_then(UnitSystem::from_name);
        let nonlinear = match table.get(TABLE) {
            None => {
                problems.push((
                    TABLE.to_owned(),
                    format!(
                        "missing table [{TABLE}]: hunting needs at least creep_law and, for a saturating law, \
                         friction_coefficient (see README, \"Nonlinear hunting\")"
                    ),
                ));
                None
            }
            Some(toml::Value::Table(entries)) => read_table(entries, units, vehicle.as_ref().ok(), &mut problems),
            Some(other) => {
                problems.push((TABLE.to_owned(), format!("wrong type: expected a table, found {}", describe(other))));
                None
            }
        };
        match (vehicle, nonlinear) {
            (Ok(vehicle), Some(nonlinear)) if problems.is_empty() => Ok(HuntingVehicle { vehicle, nonlinear }),
            _ => Err(error(problems)),
        }
    }

    /// Reads a vehicle file with a `[nonlinear]` table.
    pub fn from_file(path: impl AsRef<Path>) -> Result<HuntingVehicle, HuntingFileError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        if let Ok(meta) = std::fs::metadata(path)
            && meta.is_file()
            && meta.len() > MAX_FILE_BYTES as u64
        {
            // raildyn's message for an oversized file.
            return Vehicle::from_file(path)
                .map_err(|e| HuntingFileError {
                    file: e.file.clone(),
                    problems: e.problems.iter().map(|p| (p.key.clone(), p.kind.to_string())).collect(),
                })
                .and_then(|_| {
                    Err(HuntingFileError { file, problems: vec![(String::new(), "file too large".into())] })
                });
        }
        match std::fs::read_to_string(path) {
            Ok(text) => HuntingVehicle::from_toml_str(&text, &file),
            Err(e) => {
                Err(HuntingFileError { file, problems: vec![(String::new(), format!("cannot read the file: {e}"))] })
            }
        }
    }
}

fn describe(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => format!("the string {s:?}"),
        toml::Value::Integer(i) => format!("the integer {i}"),
        toml::Value::Float(x) => format!("the number {x:?}"),
        toml::Value::Boolean(b) => format!("the boolean {b}"),
        toml::Value::Datetime(d) => format!("the date {d}"),
        toml::Value::Array(_) => "an array".into(),
        toml::Value::Table(_) => "a table".into(),
    }
}

fn unit(units: Option<UnitSystem>, dimension: Option<Dimension>) -> String {
    match (units, dimension) {
        (Some(u), Some(d)) => format!(" {}", u.unit_symbol(d)),
        _ => String::new(),
    }
}

/// A finite number (integer or float), or the problem.
fn number(value: &toml::Value) -> Result<f64, String> {
    let x = match value {
        toml::Value::Float(x) => *x,
        toml::Value::Integer(i) => *i as f64,
        other => return Err(format!("wrong type: expected a number, found {}", describe(other))),
    };
    if x.is_finite() { Ok(x) } else { Err(format!("value must be a finite number, found {x:?}")) }
}

fn positive(value: &toml::Value, what: &str) -> Result<f64, String> {
    let x = number(value)?;
    if x > 0.0 { Ok(x) } else { Err(format!("{what} must be positive, found {x:?}")) }
}

fn speeds(value: &toml::Value) -> Result<Vec<f64>, String> {
    let toml::Value::Array(items) = value else {
        return Err(format!("wrong type: expected an array of speeds, found {}", describe(value)));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, v)| positive(v, "a speed").map_err(|e| format!("element {}: {e}", i + 1)))
        .collect()
}

fn read_table(
    entries: &toml::Table,
    units: Option<UnitSystem>,
    vehicle: Option<&Vehicle>,
    problems: &mut Vec<(String, String)>,
) -> Option<NonlinearSpec> {
    let start = problems.len();
    let key = |k: &str| format!("{TABLE}.{k}");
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
        let message = match suggestion {
            Some((_, k)) => format!("unknown key; did you mean `{k}`?"),
            None => format!(
                "unknown key; the accepted keys are {} in [{TABLE}]",
                KEYS.iter().map(|(k, _, _)| *k).collect::<Vec<_>>().join(", ")
            ),
        };
        problems.push((key(name), message));
    }
    let law = match entries.get("creep_law") {
        None => {
            problems.push((key("creep_law"), format!("missing required key ({})", KEYS[0].1)));
            None
        }
        Some(toml::Value::String(s)) => match CreepLaw::from_name(s) {
            Some(law) => Some(law),
            None => {
                let names: Vec<String> = CreepLaw::ALL.iter().map(|l| format!("\"{l}\"")).collect();
                let close = CreepLaw::ALL.iter().find(|l| edit_distance(&s.to_lowercase(), l.name()) <= 3);
                let hint = close.map_or(String::new(), |l| format!(" (did you mean \"{l}\"?)"));
                problems
                    .push((key("creep_law"), format!("unknown creep law {s:?}{hint}; accepted: {}", names.join(", "))));
                None
            }
        },
        Some(other) => {
            problems.push((key("creep_law"), format!("wrong type: expected a string, found {}", describe(other))));
            None
        }
    };
    let friction = entries.get("friction_coefficient").map(|v| positive(v, "the friction coefficient μ"));
    let friction = match (law, friction) {
        (Some(CreepLaw::Linear), Some(_)) => {
            problems.push((
                key("friction_coefficient"),
                "the linear creep law does not saturate, so a friction coefficient would have no effect; remove it \
                 or choose creep_law = \"shen_hedrick_elkins\" or \"cubic\""
                    .into(),
            ));
            None
        }
        (Some(CreepLaw::Linear), None) => Some(f64::INFINITY),
        (Some(law), None) => {
            problems.push((
                key("friction_coefficient"),
                format!("missing required key (μ, required by creep_law = \"{law}\")"),
            ));
            None
        }
        (_, Some(Err(e))) => {
            problems.push((key("friction_coefficient"), e));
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
                Err(format!(
                    "a flange clearance of 0{length} keeps the flange always in contact, a linear spring the linear \
                     analysis does not include; it must be positive"
                ))
            } else {
                Err(format!("a negative flange clearance ({x:?}{length}) is an overlap; it must be positive"))
            }
        })
    });
    let stiffness = entries.get("flange_stiffness").map(|v| positive(v, "the flange stiffness"));
    let flange = match (clearance, stiffness) {
        (None, None) => Some(None),
        (Some(Ok(clearance)), Some(Ok(stiffness))) => Some(Some(Flange { clearance, stiffness })),
        (c, s) => {
            for (name, given, other) in [("flange_clearance", &c, &s), ("flange_stiffness", &s, &c)] {
                match (given, other) {
                    (Some(Err(e)), _) => problems.push((key(name), e.clone())),
                    (None, Some(_)) => problems.push((
                        key(name),
                        "missing: flange_clearance and flange_stiffness go together (both or neither)".into(),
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
            problems.push((
                key("speed_range"),
                format!(
                    "expected two increasing speeds [lowest, highest]{}, found {v:?}",
                    unit(units, Some(Dimension::Speed))
                ),
            ));
            None
        }
        Some(Err(e)) => {
            problems.push((key("speed_range"), e));
            None
        }
    };
    let ramp_rate = match entries.get("ramp_rate").map(|v| positive(v, "the ramp rate (a deceleration)")) {
        None => Some(None),
        Some(Ok(r)) => Some(Some(r)),
        Some(Err(e)) => {
            problems.push((key("ramp_rate"), e));
            None
        }
    };
    let report_speeds = match entries.get("report_speeds").map(speeds) {
        None => Some(Vec::new()),
        Some(Ok(v)) if v.len() <= MAX_REPORT_SPEEDS => Some(v),
        Some(Ok(v)) => {
            problems.push((key("report_speeds"), format!("{} speeds; at most {MAX_REPORT_SPEEDS}", v.len())));
            None
        }
        Some(Err(e)) => {
            problems.push((key("report_speeds"), e));
            None
        }
    };
    let (fewest, most) = BRANCH_STEPS_RANGE;
    let branch_steps = match entries.get("branch_steps") {
        None => Some(None),
        Some(toml::Value::Integer(k)) if (fewest as i64..=most as i64).contains(k) => Some(Some(*k as usize)),
        Some(other) => {
            problems.push((
                key("branch_steps"),
                format!("expected a whole number from {fewest} to {most}, found {}", describe(other)),
            ));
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
    problems: &mut Vec<(String, String)>,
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
            problems.push((
                key("wheel_rail_geometry"),
                format!("unknown wheel–rail geometry {s:?}{hint}; accepted: \"linear\", \"profiles\""),
            ));
            false
        }
        Some(other) => {
            problems.push((
                key("wheel_rail_geometry"),
                format!("wrong type: expected a string, found {}", describe(other)),
            ));
            false
        }
    };
    let mut millimetres = |name: &str, default: f64, bounds: (f64, f64)| -> f64 {
        match entries.get(name) {
            None => default,
            Some(_) if !profiles => {
                problems.push((key(name), "used only with wheel_rail_geometry = \"profiles\"".into()));
                default
            }
            Some(v) => match number(v) {
                Ok(x) if (bounds.0..=bounds.1).contains(&x) => x,
                Ok(x) => {
                    problems.push((key(name), format!("{x:?} mm is outside {} to {} mm", bounds.0, bounds.1)));
                    default
                }
                Err(e) => {
                    problems.push((key(name), e));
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
        problems.push((
            key("wheel_rail_geometry"),
            format!(
                "\"profiles\" is taken with creep_law = \"shen_hedrick_elkins\" only, not \"{law}\": the Hopf analysis \
                 adds the interpolated geometry's second-order terms (degree 2) to that law's leading term, also of \
                 degree 2; with the linear or cubic law they would lead instead, which it does not yet analyse"
            ),
        ));
    }
    let Some(flange) = flange else {
        problems.push((
            key("wheel_rail_geometry"),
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
            problems.push((key("wheel_rail_geometry"), format!("\"profiles\": {e}")));
            return None;
        }
    };
    // The flange must touch well inside the table: a cycle reaching the table's end has pressed
    // the flange by the remainder.
    if flange.clearance >= 0.9 * tables.range {
        let unit = unit(Some(vehicle.units()), Some(Dimension::Length));
        problems.push((
            key("geometry_range_mm"),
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
