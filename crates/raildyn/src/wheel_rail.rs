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
pub const SOURCE_KEYS: [&str; 7] = [
    "creep",
    "youngs_modulus",
    "poisson_ratio",
    "rail_youngs_modulus",
    "rail_poisson_ratio",
    "delta_r_file",
    "conicity_amplitude_mm",
];

/// Where the wheel–rail inputs of a vehicle came from.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct WheelRailSources {
    /// f and f′.
    pub creep: CreepSource,
    /// The conicity λ (through δ₀).
    pub conicity: ConicitySource,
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
    let sources = WheelRailSources {
        creep: resolve_creep(table, units, &mut local),
        conicity: resolve_conicity(table, base, &mut local),
    };
    let creep_named = table.get("creep").is_some_and(|v| v.as_str() == Some(KALKER));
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
    let file = match table.get("delta_r_file") {
        None => {
            if table.contains_key("conicity_amplitude_mm") {
                problems.push(Problem::new(
                    "conicity_amplitude_mm",
                    ProblemKind::OnlyWith { needs: "delta_r_file (a Δr table)".into() },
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

impl WheelRailSources {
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
                let get = |key: VehicleKey| sensitivities.get(key.name()).copied();
                if let (Some(s_f), Some(s_fp), Some(s_w)) =
                    (get(VehicleKey::CreepLongitudinal), get(VehicleKey::CreepLateral), get(VehicleKey::AxleLoad))
                {
                    let _ = writeln!(
                        out,
                        "- Sensitivity of the critical speed to the contact's inputs (dimensionless, from those to f \
                         and f′, as f, f′ ∝ E^(1/3) N^(2/3) at a fixed a/b): to Young's modulus of wheel and rail \
                         together S_E = (S_f + S_f′)/3 = {}; to the axle load with its effect through f and f′ \
                         S_W + (2/3)(S_f + S_f′) = {} (S_W = {} alone, through the gravitational stiffness).",
                        sig((s_f + s_fp) / 3.0, 4),
                        sig(s_w + 2.0 * (s_f + s_fp) / 3.0, 4),
                        sig(s_w, 4)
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
        }
        out.push('\n');
        out
    }
}
