//! The non-dimensionalisation of the derived models is tested, not assumed.
//!
//! For the paper's wheelset and bogie and for twenty seeded random physical
//! vehicles (every quantity varied around the paper's values, some with suspension
//! damping, some coned, some in SI units, some bogies), two critical speeds are
//! found by scanning eigenvalues:
//!
//! * **non-dimensional**: `critical_speed_from_eigenvalues` on the grouped matrix
//!   `G(s; w, groups)` with the groups evaluated for the vehicle, `v_c · V₀`;
//! * **physical**: the matrix `P(p)` of the derivation, in the physical symbols and
//!   the speed `V`, is split into its coefficients of `p⁰, p¹, p²`, evaluated at the
//!   vehicle's values and `V` (in the file's units, no groups involved) to give
//!   `M`, `C(V)`, `K(V)`; `numeric::scan_stability` over `V` of the state matrix of
//!   `M q̈ + C q̇ + K q = 0` finds the first destabilising crossing.
//!
//! They must agree to 1e-9 relative, and so must the crossing frequencies
//! (`ω = ν V₀ / l`). The mass matrix must be the vehicle's `diag(m, C)` or
//! `diag(γm, j̄ml²)`. A random vehicle without a crossing on the scanned interval is
//! skipped and counted; at least 15 of the 20 must have one. Finally the SI and
//! imperial files of the paper's wheelset must give the same critical speed after
//! converting ft to m (× 0.3048), to 1e-9.

use algebra::{Matrix, RatFunc, Var};
use numeric::{DMatrix, NumericError, ScanOptions, SecondOrderSystem};
use raildyn::Model;
use raildyn::evaluate::{Bindings, evaluate, group_bindings, physical_bindings};
use raildyn::stability::{critical_speed_from_eigenvalues, evaluate_in_groups, undamped_critical_point};
use raildyn::units::{METRES_PER_FOOT, UnitSystem, to_si};
use raildyn::vehicle::{ModelKind, VehicleKey, VehicleSpec};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Agreement required between the two routes to the critical speed.
const RELATIVE_TOLERANCE: f64 = 1e-9;

fn vehicle_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../vehicles").join(name)
}

/// The wheelset and bogie models, derived once.
struct Models {
    wheelset: Model,
    bogie: Model,
}

impl Models {
    fn derive() -> Models {
        Models {
            wheelset: raildyn::wheelset().expect("wheelset derivation"),
            bogie: raildyn::bogie().expect("bogie derivation"),
        }
    }

    fn for_spec(&self, spec: &VehicleSpec) -> &Model {
        match spec.model() {
            ModelKind::Wheelset => &self.wheelset,
            ModelKind::Bogie => &self.bogie,
        }
    }
}

/// `P(p) = A₀ + A₁ p + A₂ p²`: the coefficient matrices as rational functions of the
/// physical symbols and `V`.
fn coefficients_in_p(physical: &Matrix<RatFunc>) -> [Matrix<RatFunc>; 3] {
    let p = Var::new("p");
    let mut out = [Matrix::zeros(2, 2), Matrix::zeros(2, 2), Matrix::zeros(2, 2)];
    assert_eq!((physical.rows(), physical.cols()), (2, 2));
    for i in 0..2 {
        for k in 0..2 {
            let e = physical.get(i, k);
            assert!(!e.denom_contains(p), "P[{i},{k}] = {e} has p in its denominator");
            let degree = e.numer().degree_in(p).unwrap_or(0);
            assert!(degree <= 2, "P[{i},{k}] = {e} is of degree {degree} in p");
            for (power, a) in out.iter_mut().enumerate() {
                a.set(i, k, RatFunc::over_denominator_of(e.numer().coefficient(p, power as u32), e));
            }
        }
    }
    out
}

/// The physical matrices `[K, C, M]` (coefficients of `p⁰, p¹, p²`) at speed `V`.
fn physical_matrices(coefficients: &[Matrix<RatFunc>; 3], physical: &Bindings, speed: f64) -> [DMatrix<f64>; 3] {
    let mut bindings = physical.clone();
    bindings.insert("V".to_owned(), speed);
    coefficients.each_ref().map(|a| {
        DMatrix::from_fn(2, 2, |i, k| {
            evaluate(a.get(i, k), &bindings).unwrap_or_else(|e| panic!("P coefficient [{i},{k}] at V = {speed}: {e}"))
        })
    })
}

/// A crossing by either route, in the file's units (speed) and rad/s (frequency).
#[derive(Debug, Clone, Copy)]
struct Critical {
    speed: f64,
    frequency: f64,
}

/// Both routes on `v ∈ [lower, upper]` (non-dimensional; `V = V₀ v`).
struct Comparison {
    nondimensional: Option<Critical>,
    physical: Option<Critical>,
    /// `V₀ √(v_c²)` from the exact Hurwitz boundary of the model with its dampings
    /// removed, when `v_c² > 0`.
    undamped_exact: Option<f64>,
    lower: f64,
    upper: f64,
}

/// The exact critical speed `v_c` of the undamped model (Hurwitz boundary `Δ₃ = 0`).
fn undamped_exact(model: &Model, groups: &Bindings) -> Option<f64> {
    let point = undamped_critical_point(model).expect("undamped critical point");
    let vc_sq = evaluate_in_groups(&point.speed_sq, groups).expect("v_c² evaluates");
    (vc_sq > 0.0).then(|| vc_sq.sqrt())
}

fn compare(models: &Models, spec: &VehicleSpec) -> Comparison {
    let model = models.for_spec(spec);
    let physical = physical_bindings(spec);
    let groups = group_bindings(model, spec).expect("groups evaluate");
    let (v0, l) = (spec.reference_speed(), spec.contact_half_distance());
    let exact = undamped_exact(model, &groups);
    // Scan around the undamped critical speed (damping moves the crossing, usually up).
    let (lower, upper) = exact.map_or((0.05, 20.0), |vc| (0.05 * vc, 8.0 * vc));

    let nondimensional = critical_speed_from_eigenvalues(&model.grouped, &groups, lower, upper)
        .expect("non-dimensional eigenvalue scan")
        .map(|c| Critical { speed: c.parameter * v0, frequency: c.frequency * v0 / l });

    let coefficients = coefficients_in_p(&model.physical);
    // The p² coefficient is the mass matrix of the vehicle, independent of V.
    let (mass, inertia) = match spec.bogie() {
        Some(b) => (b.bogie_mass(), b.bogie_yaw_inertia()),
        None => (spec.wheelset_mass(), spec.wheelset_yaw_inertia()),
    };
    for speed in [v0 * lower, v0 * upper] {
        let [_, _, m] = physical_matrices(&coefficients, &physical, speed);
        assert_eq!(m, DMatrix::from_row_slice(2, 2, &[mass, 0.0, 0.0, inertia]), "mass matrix at V = {speed}");
    }
    let family = |speed: f64| {
        let [stiffness, damping, mass] = physical_matrices(&coefficients, &physical, speed);
        SecondOrderSystem { mass, damping, stiffness }.state_matrix()
    };
    let scan: Result<_, NumericError> =
        numeric::scan_stability(family, v0 * lower, v0 * upper, &ScanOptions::default());
    let scan = scan.expect("physical eigenvalue scan");
    let physical = scan.critical().map(|c| Critical { speed: c.parameter, frequency: c.frequency });
    Comparison { nondimensional, physical, undamped_exact: exact.map(|vc| vc * v0), lower, upper }
}

fn relative_difference(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// Checks agreement; returns the critical speed, `None` when neither route finds a crossing.
fn check(name: &str, spec: &VehicleSpec, c: &Comparison, findings: &mut Vec<String>) -> Option<f64> {
    let units = spec.units().name();
    match (c.nondimensional, c.physical) {
        (Some(n), Some(p)) => {
            let speed = relative_difference(n.speed, p.speed);
            let frequency = relative_difference(n.frequency, p.frequency);
            println!(
                "{name} ({}, {units}): V_c = {:.12} non-dimensional, {:.12} physical (rel. diff. {speed:.1e}); \
                 ω_c = {:.10} / {:.10} rad/s (rel. diff. {frequency:.1e})",
                spec.model(),
                n.speed,
                p.speed,
                n.frequency,
                p.frequency
            );
            if speed >= RELATIVE_TOLERANCE || frequency >= RELATIVE_TOLERANCE {
                findings.push(format!(
                    "{name}: non-dimensional V_c = {:.15e}, ω_c = {:.15e}; physical V_c = {:.15e}, ω_c = {:.15e} \
                     (relative differences {speed:e}, {frequency:e})",
                    n.speed, n.frequency, p.speed, p.frequency
                ));
            }
            // A third route for undamped vehicles: the exact Hurwitz critical speed. For damped
            // ones the crossing must move away from it, or the damping would be lost on the way.
            let damped = spec.c_longitudinal() > 0.0 || spec.c_lateral() > 0.0;
            match (c.undamped_exact, damped) {
                (Some(exact), false) if relative_difference(exact, p.speed) >= RELATIVE_TOLERANCE => findings.push(
                    format!("{name}: undamped, physical V_c = {:.15e} but exact Hurwitz V_c = {exact:.15e}", p.speed),
                ),
                (Some(exact), true) => {
                    let shift = (p.speed - exact) / exact;
                    println!("    damping moves V_c by {:+.3} % from the undamped {exact:.6}", 100.0 * shift);
                    if shift.abs() < 1e-6 {
                        findings.push(format!("{name}: damped, yet V_c = {} equals the undamped {exact}", p.speed));
                    }
                }
                _ => {}
            }
            Some(p.speed)
        }
        (None, None) => {
            println!(
                "{name} ({}, {units}): no destabilising crossing for V/V0 in [{:.4}, {:.4}] by either route",
                spec.model(),
                c.lower,
                c.upper
            );
            None
        }
        (n, p) => {
            findings.push(format!(
                "{name}: only one route finds a crossing on V/V0 in [{}, {}]: non-dimensional {n:?}, physical {p:?}",
                c.lower, c.upper
            ));
            None
        }
    }
}

#[test]
fn paper_vehicles_physical_and_nondimensional_agree() {
    let started = Instant::now();
    let models = Models::derive();
    let mut findings = Vec::new();
    for file in ["wickens-wheelset.toml", "wickens-bogie.toml", "wickens-wheelset-si.toml"] {
        let spec = VehicleSpec::from_file(vehicle_file(file)).expect("paper vehicle file");
        let c = compare(&models, &spec);
        let found = check(file, &spec, &c, &mut findings);
        assert!(found.is_some() || !findings.is_empty(), "{file}: the paper's vehicle must have a critical speed");
    }
    println!("paper vehicles: {:.2} s", started.elapsed().as_secs_f64());
    assert!(findings.is_empty(), "disagreements:\n{}", findings.join("\n"));
}

#[test]
fn si_and_imperial_paper_wheelset_agree() {
    let models = Models::derive();
    let imperial = VehicleSpec::from_file(vehicle_file("wickens-wheelset.toml")).expect("imperial file");
    let si = VehicleSpec::from_file(vehicle_file("wickens-wheelset-si.toml")).expect("SI file");
    assert_eq!((imperial.units(), si.units()), (UnitSystem::Imperial, UnitSystem::Si));
    let (a, b) = (compare(&models, &imperial), compare(&models, &si));
    for (route, ft, m) in
        [("non-dimensional", a.nondimensional, b.nondimensional), ("physical", a.physical, b.physical)]
    {
        let ft = ft.expect("imperial wheelset has a crossing").speed;
        let m = m.expect("SI wheelset has a crossing").speed;
        let converted = ft * METRES_PER_FOOT;
        let difference = relative_difference(converted, m);
        println!(
            "{route}: imperial V_c = {ft:.12} ft/s = {converted:.12} m/s; SI V_c = {m:.12} m/s (rel. diff. {difference:.1e})"
        );
        assert!(difference < RELATIVE_TOLERANCE, "{route}: {converted} m/s from the imperial file, {m} m/s from SI");
    }
}

use railstab_tests::Rng;

/// Vehicle `index` of the random set, as the text of a vehicle file. Values are drawn in
/// the paper's imperial units and converted for the SI vehicles.
fn random_vehicle(rng: &mut Rng, index: usize) -> String {
    let bogie = index % 5 >= 3; // 8 of 20
    let si = index % 3 == 1; // 7 of 20
    let coned = index % 7 == 6; // 2 of 20
    let damped = index % 4 < 2; // 10 of 20
    let units = if si { UnitSystem::Si } else { UnitSystem::Imperial };
    let stiffness = if bogie { 20000.0 } else { 5000.0 };
    let m = rng.around(90.0);
    let c = rng.around(360.0);
    let rail_head = rng.around(0.690);
    let tread = rail_head + rng.around(0.097);
    let mut values: Vec<(VehicleKey, f64)> = vec![
        (VehicleKey::ReferenceSpeed, rng.around(100.0)),
        (VehicleKey::RollingRadius, rng.around(1.75)),
        (VehicleKey::ContactHalfDistance, rng.around(2.5)),
        (VehicleKey::SuspensionHalfSpan, rng.around(3.25)),
        (VehicleKey::WheelsetMass, m),
        (VehicleKey::WheelsetYawInertia, c),
        (VehicleKey::AxleLoad, rng.around(9300.0)),
        (VehicleKey::KLongitudinal, rng.around(stiffness)),
        (VehicleKey::KLateral, rng.around(stiffness)),
        (VehicleKey::CLongitudinal, if damped { rng.uniform(50.0, 1000.0) } else { 0.0 }),
        (VehicleKey::CLateral, if damped { rng.uniform(50.0, 2000.0) } else { 0.0 }),
        (VehicleKey::CreepLongitudinal, rng.around(3.0e6)),
        (VehicleKey::CreepLateral, rng.around(3.0e6)),
        (VehicleKey::TreadRadius, if coned { f64::INFINITY } else { tread }),
        (VehicleKey::RailHeadRadius, rail_head),
        (VehicleKey::ContactAngle, rng.around(0.05)),
    ];
    if bogie {
        let b = rng.around(4.25);
        // γm and j̄ml² include both wheelsets (the file reader checks it).
        let mass = rng.around(400.0).max(2.2 * m);
        let inertia = rng.around(6000.0).max(2.2 * (c + m * b * b));
        values.extend([
            (VehicleKey::BogieMass, mass),
            (VehicleKey::BogieYawInertia, inertia),
            (VehicleKey::SemiWheelbase, b),
        ]);
    }
    let mut text = format!(
        "# random vehicle {index}\nmodel = \"{}\"\nunits = \"{}\"\n",
        if bogie { "bogie" } else { "wheelset" },
        units.name()
    );
    for (key, imperial) in values {
        if imperial.is_infinite() {
            text.push_str(&format!("{} = \"inf\"\n", key.name()));
        } else {
            let value = if si { to_si(imperial, key.dimension(), UnitSystem::Imperial) } else { imperial };
            // `{:?}` is the shortest text that reads back to the same f64.
            text.push_str(&format!("{} = {value:?}\n", key.name()));
        }
    }
    text
}

#[test]
fn random_vehicles_physical_and_nondimensional_agree() {
    let started = Instant::now();
    let models = Models::derive();
    let mut rng = Rng(0x5EED_2026_0003);
    let mut findings = Vec::new();
    let (mut with_crossing, mut skipped) = (0, Vec::new());
    let mut kinds = [0usize; 4]; // bogies, SI, coned, damped
    for index in 0..20 {
        let text = random_vehicle(&mut rng, index);
        let name = format!("random vehicle {index}");
        let spec = VehicleSpec::from_toml_str(&text, &name).unwrap_or_else(|e| panic!("{e}\n{text}"));
        kinds[0] += usize::from(spec.model() == ModelKind::Bogie);
        kinds[1] += usize::from(spec.units() == UnitSystem::Si);
        kinds[2] += usize::from(spec.tread_radius().finite().is_none());
        kinds[3] += usize::from(spec.c_longitudinal() > 0.0 || spec.c_lateral() > 0.0);
        let c = compare(&models, &spec);
        match check(&name, &spec, &c, &mut findings) {
            Some(_) => with_crossing += 1,
            None => skipped.push(index),
        }
    }
    println!(
        "20 random vehicles ({} bogies, {} SI, {} coned, {} damped): {with_crossing} with a crossing, skipped (stable \
         on the scanned interval) {skipped:?}; {} disagreements; {:.2} s",
        kinds[0],
        kinds[1],
        kinds[2],
        kinds[3],
        findings.len(),
        started.elapsed().as_secs_f64()
    );
    assert!(findings.is_empty(), "disagreements:\n{}", findings.join("\n"));
    assert!(with_crossing >= 15, "only {with_crossing} of 20 random vehicles have a crossing; skipped {skipped:?}");
    assert!(kinds.iter().all(|&k| k >= 2), "the random set lacks variety: {kinds:?}");
}
