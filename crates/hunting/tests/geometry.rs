//! The nonlinear wheel–rail geometry of a profile pair (`[nonlinear] wheel_rail_geometry =
//! "profiles"`) against things it was not built from:
//!
//! * its first-order Taylor expansion at the centre is raildyn's linear model (Jacobian at `x = 0`
//!   equal to raildyn's symbolically derived state matrix with `λ = ½ Δr′(0)`, `k_g = −W (F_g/W)′(0)`),
//!   and the remainder after the leading (second-order) term falls as `|x|³`;
//! * two circular arcs as point profiles: the model's Hopf point (the critical speed of its
//!   linearisation) equals the linear critical speed `analyze` computes exactly (Hurwitz) from the
//!   vehicle file's λ, ε of the same profiles, and the Taylor λ, k_g/W equal the two-arc closed
//!   forms λ = Rδ₀/(R − R′), k_g/W = 1/(R − R′) (Wickens' eqs. 3–5) to their O(δ₀²);
//! * the exact Jacobian against central differences, on the tread, across a contact jump and in
//!   flange contact;
//! * bad input named by key.

mod common;

use common::{finite_difference_check, max_abs};
use hunting::{HuntingVehicle, NonlinearVehicle, WheelRailGeometry};
use numeric::{DMatrix, DVector, SpeedDependentSystem, VectorField};
use profile::standard::{circular_arcs, to_csv};
use std::path::{Path, PathBuf};

fn vehicles() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles")
}

/// The shipped S1002/60E1 hunting wheelset, read whole.
fn s1002() -> HuntingVehicle {
    HuntingVehicle::from_file(vehicles().join("hunting-s1002-wheelset.toml")).unwrap_or_else(|e| panic!("{e}"))
}

fn model(file: &HuntingVehicle) -> NonlinearVehicle {
    NonlinearVehicle::with_geometry(&file.vehicle, file.nonlinear.nonlinearity.clone(), &file.nonlinear.geometry)
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_linear_model_is_the_taylor_expansion_at_the_centre() {
    let file = s1002();
    let WheelRailGeometry::Profiles(tables) = &file.nonlinear.geometry else { panic!("profiles expected") };
    let vehicle = model(&file);
    let dim = vehicle.dimension();
    for speed in [20.0, 60.0, 150.0] {
        let mut jacobian = DMatrix::zeros(dim, dim);
        vehicle.jacobian(&vec![0.0; dim], speed, &mut jacobian);
        let derived = vehicle.linear_system().state_matrix(speed);
        let error = max_abs(&(&jacobian - &derived)) / max_abs(&derived);
        assert!(error < 1e-12, "V = {speed}: Jacobian at 0 against raildyn's state matrix, {error:e}");
    }
    // The remainder after the linear and the leading (degree-2) terms is O(|x|³): within the first
    // table interval the field is the interpolant's cubic pieces.
    let speed = 60.0;
    let a = vehicle.linear_system().state_matrix(speed);
    let direction = [1.0, 0.4, -3.0, 2.0]; // y, ψ (per m), ẏ, ψ̇ (per s)
    let remainder = |scale: f64| {
        let x: Vec<f64> = direction.iter().map(|d| d * scale).collect();
        let mut f = vec![0.0; dim];
        vehicle.evaluate(&x, speed, &mut f);
        let linear = &a * DVector::from_column_slice(&x);
        let leading = vehicle.leading_creep_correction(&x, speed);
        let acceleration = vehicle.mass_inverse() * DVector::from_column_slice(&leading);
        let n = dim / 2;
        (0..dim)
            .map(|i| f[i] - linear[i] - if i >= n { acceleration[i - n] } else { 0.0 })
            .fold(0.0f64, |m, r| m.max(r.abs()))
    };
    // Within the first table interval (y = 0 … step).
    let h = 0.2 * tables.step_mm / tables.mm_per_unit;
    let (r1, r2) = (remainder(h), remainder(h / 2.0));
    let ratio = r1 / r2;
    assert!((ratio / 8.0 - 1.0).abs() < 0.1, "remainder {r1:e} then {r2:e}: ratio {ratio} for |x| halved (8 expected)");
}

const R: f64 = 300.0; // tread (mm)
const R_RAIL: f64 = 150.0; // rail head (mm)
const GAUGE: f64 = 1435.0;
const B2B: f64 = 1360.0;
const DEPTH: f64 = 14.0;

/// The two circular arcs (tread R touching the rail head R′ at `delta0`) as point profiles every
/// `spacing` mm, in `dir`.
fn write_arcs(dir: &Path, delta0: f64, spacing: f64) {
    let arcs = circular_arcs(R, R_RAIL, delta0, GAUGE, B2B, DEPTH, spacing).expect("arcs");
    std::fs::write(dir.join("wheel.csv"), to_csv(&arcs.wheel, "tread arc")).expect("write");
    std::fs::write(dir.join("rail.csv"), to_csv(&arcs.rail, "rail head arc")).expect("write");
}

fn arcs_file(dir: &Path) -> String {
    let text = "model = \"wheelset\"\nunits = \"si\"\nreference_speed = 30.0\n\n[wheel_rail]\nrolling_radius = 0.46\n\
                axle_load = 1.5e5\ncreep_longitudinal = 1.0e7\ncreep_lateral = 1.0e7\n\
                wheel_profile_file = \"wheel.csv\"\nrail_profile_file = \"rail.csv\"\ntrack_gauge_mm = 1435\n\
                rail_inclination = 0\nback_to_back_mm = 1360\nconicity_amplitude_mm = 0.5\ncontact_mode = \"no_roll\"\n\n\
                [wheelset]\nmass = 1500.0\nyaw_inertia = 800.0\n\n[primary]\nhalf_span = 1.0\nk_longitudinal = 5.0e6\n\
                k_lateral = 2.0e6\nc_lateral = 1.0e4\n\n[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\n\
                friction_coefficient = 0.3\nflange_clearance = 0.006\nflange_stiffness = 1.0e7\n\
                wheel_rail_geometry = \"profiles\"\n";
    let path = dir.join("arcs.toml");
    std::fs::write(&path, text).expect("write");
    path.display().to_string()
}

#[test]
fn two_circular_arcs_give_the_linear_critical_speed_at_the_hopf_point() {
    let dir = std::env::temp_dir().join(format!("railstab-hunting-arcs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let delta0 = 0.02;
    write_arcs(&dir, delta0, 0.05);
    let file = HuntingVehicle::from_file(arcs_file(&dir)).unwrap_or_else(|e| panic!("{e}"));
    let vehicle = model(&file);
    let WheelRailGeometry::Profiles(tables) = vehicle.geometry() else { panic!() };
    // The Taylor model's λ and k_g/W against Wickens' two-arc closed forms (mm → m).
    let centre = tables.at(0.0).unwrap();
    let (lambda, stiffness) = (0.5 * centre.delta_r_slope, -centre.gravity_slope);
    let (lambda_arcs, stiffness_arcs) = (R * delta0 / (R - R_RAIL), 1000.0 / (R - R_RAIL));
    // The closed forms drop O(δ₀²) = 4e-4 (and sin δ₀ for δ₀): allow 3δ₀².
    for (what, got, want) in [("λ", lambda, lambda_arcs), ("k_g/W", stiffness, stiffness_arcs)] {
        assert!((got / want - 1.0).abs() < 3.0 * delta0 * delta0, "{what}: {got} against the closed form {want}");
    }
    // Hopf point: the critical speed of the nonlinear model's linearisation (eigenvalues of its
    // Jacobian at the centre) against analyze's exact one (Hurwitz, in raildyn) from the vehicle
    // file's λ = tan γe(0.5 mm), ε fitted over ±1 mm.
    let (hopf, _) = hunting::linear_critical_speed(&vehicle, 1.0, 1e4).unwrap().expect("the arcs hunt");
    let analyze = raildyn::exact_critical_speed(&file.vehicle).unwrap().expect("hunts").speed;
    // λ differs by the curvature of Δr over the amplitude, ε by that over the fit: for two arcs
    // O(y²/(R − R′)²) = (1 mm / 150 mm)² = 4.4e-5 at most; the critical speed's elasticities to
    // λ and ε are below 1.
    let relative = (hopf / analyze - 1.0).abs();
    assert!(relative < 1e-4, "Hopf point {hopf} against analyze's {analyze}: {relative:e}");
    eprintln!(
        "arcs: Hopf point {hopf}, analyze {analyze}, relative difference {relative:e}; λ {lambda} (closed form {lambda_arcs}), k_g/W {stiffness} ({stiffness_arcs})"
    );
    // The profiles are symmetric, so the degree-2 terms of the geometry are odd: y|y| pieces with
    // opposite signs on the two sides of the centre.
    let (plus, minus) = (tables.second_order_at_centre(true), tables.second_order_at_centre(false));
    assert!((plus.0 + minus.0).abs() <= 1e-9 * plus.0.abs().max(1e-300), "{plus:?} {minus:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn jacobian_matches_central_differences_on_the_tread_across_a_jump_and_at_the_flange() {
    let file = s1002();
    let vehicle = model(&file);
    let WheelRailGeometry::Profiles(tables) = vehicle.geometry() else { panic!() };
    let mm = 1.0 / tables.mm_per_unit;
    // y from the centre to the flange contact and beyond the table's end (held values).
    for y_mm in [0.013, 0.231, 0.37, 1.1, 2.6, -3.3, 4.77, 6.33, 6.41, -7.42, 7.93, 8.5] {
        let x = [y_mm * mm, 2e-4 * y_mm.signum(), 0.03, -0.002];
        finite_difference_check(&vehicle, &x, 70.0, 1e-8, &format!("y = {y_mm} mm"));
    }
}

#[test]
fn outside_the_table_the_geometry_is_not_extrapolated() {
    let file = s1002();
    let WheelRailGeometry::Profiles(tables) = &file.nonlinear.geometry else { panic!() };
    assert!(tables.at(1.001 * tables.range).is_none() && tables.at(-1.001 * tables.range).is_none());
    let end = tables.at(tables.range).unwrap();
    let held = tables.held(2.0 * tables.range);
    assert_eq!(
        (held.delta_r, held.gravity, held.delta_r_slope, held.gravity_slope),
        (end.delta_r, end.gravity, 0.0, 0.0)
    );
    // The flange touches inside the table (the reader demands it).
    let flange = file.nonlinear.nonlinearity.flange.unwrap();
    assert!(flange.clearance < 0.9 * tables.range);
    // Two switching surfaces per wheelset for the flange, two for the table's ends.
    assert_eq!(model(&file).switching_count(), 4);
}

fn problems(text: &str, file: &Path) -> Vec<String> {
    match HuntingVehicle::from_toml_str(text, &file.display().to_string()) {
        Ok(_) => Vec::new(),
        Err(e) => e.to_string().lines().map(str::to_owned).collect(),
    }
}

#[test]
fn bad_geometry_input_is_named_by_key() {
    let s1002_path = vehicles().join("hunting-s1002-wheelset.toml");
    let s1002_text = std::fs::read_to_string(&s1002_path).unwrap();
    let start = s1002_text.find("\n[nonlinear]").unwrap() + 1;
    let with = |table: &str| format!("{}{table}", &s1002_text[..start]);
    let plain_path = vehicles().join("hunting-wheelset.toml");
    let plain_text = std::fs::read_to_string(&plain_path).unwrap();
    let table = "[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\nfriction_coefficient = 0.3\n\
                 flange_clearance = 0.0075\nflange_stiffness = 1.0e7\n";
    let cases: Vec<(String, &Path, &str)> = vec![
        (
            plain_text
                .replace("flange_stiffness = 1.0e7", "flange_stiffness = 1.0e7\nwheel_rail_geometry = \"profiles\""),
            &plain_path,
            "nonlinear.wheel_rail_geometry: \"profiles\": the vehicle has no profile pair",
        ),
        (
            with(
                "[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\nfriction_coefficient = 0.3\nwheel_rail_geometry = \"profiles\"\n",
            ),
            &s1002_path,
            "nonlinear.wheel_rail_geometry: \"profiles\" needs the flange model",
        ),
        (
            with(&format!("{table}wheel_rail_geometry = \"profiles\"\ngeometry_range_mm = 6\n")),
            &s1002_path,
            "nonlinear.geometry_range_mm: the profile table of ±6 mm (±0.006000 m) is too short for flange_clearance = 0.0075 m",
        ),
        (
            with(&format!("{table}wheel_rail_geometry = \"profiles\"\ngeometry_range_mm = 45\n")),
            &s1002_path,
            "nonlinear.geometry_range_mm: found 45.0: must lie from 0.5 to 40 mm",
        ),
        (
            with(&format!("{table}wheel_rail_geometry = \"profile\"\n")),
            &s1002_path,
            "nonlinear.wheel_rail_geometry: unknown wheel–rail geometry \"profile\" (did you mean \"profiles\"?)",
        ),
        (
            with(&format!("{table}wheel_rail_geometry = true\n")),
            &s1002_path,
            "nonlinear.wheel_rail_geometry: wrong type: expected a string, found a boolean (true)",
        ),
        (
            with(&format!("{table}geometry_step_mm = 0.1\n")),
            &s1002_path,
            "nonlinear.geometry_step_mm: is used only with wheel_rail_geometry = \"profiles\"",
        ),
        (
            with(&format!("{table}wheel_rail_geometry = \"profiles\"\ngeometry_step_mm = 0.0001\n")),
            &s1002_path,
            "nonlinear.geometry_step_mm: found 0.0001: must lie from 0.005 to 0.5 mm",
        ),
        (
            with(
                "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nflange_clearance = 0.0075\n\
                 flange_stiffness = 1.0e7\nwheel_rail_geometry = \"profiles\"\n",
            ),
            &s1002_path,
            "nonlinear.wheel_rail_geometry: \"profiles\" is taken with creep_law = \"shen_hedrick_elkins\" only, not \"cubic\"",
        ),
    ];
    for (text, path, expected) in &cases {
        let messages = problems(text, path);
        assert!(messages.iter().any(|m| m.contains(expected)), "expected {expected:?} in {messages:?}");
    }
    // The default is the linear geometry, and "linear" may be said.
    let text = with(&format!("{table}wheel_rail_geometry = \"linear\"\n"));
    let read =
        HuntingVehicle::from_toml_str(&text, &s1002_path.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(read.nonlinear.geometry, WheelRailGeometry::Linear);
}
