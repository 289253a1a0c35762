//! Every number `analyze` reports, against a computation it is not built from, for the wheelset and
//! the bogie, undamped and damped.
//!
//! The reference is a *dimensional* model: the derived physical matrix `P(p)` (before any
//! non-dimensionalisation, grouping, choice of V₀ or symbolic Hurwitz step) evaluated at the file's
//! values and a speed in ft/s, turned into a state matrix whose eigenvalues are in 1/s. On it the
//! tests search the critical speed by their own scan and bisection, read frequencies with their own
//! `2π`, mode shapes from their own eigenvectors, the large-creep limits by scaling the creep
//! coefficients, and the low-speed damping by evaluating at a tiny speed. Where a published formula
//! exists it is used too: Klingel's kinematic wavelength `2π√(r₀l/λ)` (Klingel 1883) and its rigid-bogie
//! form `2π√(r₀l(1 + b²/l²)/λ)` (e.g. Wickens, *Fundamentals of Rail Vehicle Dynamics*, 2003, §2).

use analysis::{Analysis, Analyzer, Options};
use numeric::{Complex64, DMatrix};
use raildyn::Model;
use raildyn::evaluate::{evaluate, physical_bindings};
use raildyn::model::names;
use raildyn::vehicle::VehicleSpec;
use std::f64::consts::TAU;
use std::path::Path;

fn vehicle(file: &str, changes: &[(&str, toml::Value)]) -> VehicleSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    let spec = VehicleSpec::from_file(&path).expect("vehicle file");
    let mut t: toml::Table = spec.to_toml_string().parse().expect("toml");
    for (k, v) in changes {
        t.insert((*k).into(), v.clone());
    }
    VehicleSpec::from_toml_str(&t.to_string(), file).expect("valid vehicle")
}

fn float(x: f64) -> toml::Value {
    toml::Value::Float(x)
}

/// The four vehicles: the paper's wheelset and bogie, each as printed (undamped) and with
/// suspension damping d₁ = d₂ = 20,000 lb s/ft (issue #13's example).
fn vehicles() -> Vec<(&'static str, VehicleSpec)> {
    let damped = [("c_longitudinal", float(20_000.0)), ("c_lateral", float(20_000.0))];
    vec![
        ("wheelset", vehicle("wickens-wheelset.toml", &[])),
        ("damped wheelset", vehicle("wickens-wheelset.toml", &damped)),
        ("bogie", vehicle("wickens-bogie.toml", &[])),
        ("damped bogie", vehicle("wickens-bogie.toml", &damped)),
    ]
}

/// The dimensional state matrix from the physical matrix `P(p)` at `speed` (file units; 1/s).
struct Dimensional {
    /// The coefficient of `pᵏ` of every entry of `P(p)`, `[k][i·n + j]`.
    coefficients: Vec<Vec<algebra::RatFunc>>,
    n: usize,
}

impl Dimensional {
    fn new(spec: &VehicleSpec) -> Dimensional {
        let model: Model = match spec.model() {
            raildyn::vehicle::ModelKind::Wheelset => raildyn::wheelset(),
            raildyn::vehicle::ModelKind::Bogie => raildyn::bogie(),
        }
        .expect("derives");
        let p = algebra::Var::new(names::P);
        let n = model.physical.rows();
        let coefficients = (0..3u32)
            .map(|k| {
                (0..n * n)
                    .map(|ij| {
                        raildyn::derivation::coefficient(model.physical.get(ij / n, ij % n), p, k).expect("coefficient")
                    })
                    .collect()
            })
            .collect();
        Dimensional { coefficients, n }
    }

    fn state_matrix(&self, spec: &VehicleSpec, speed: f64) -> DMatrix<f64> {
        let mut b = physical_bindings(spec);
        b.insert("V".into(), speed);
        let n = self.n;
        let matrices: Vec<DMatrix<f64>> = self
            .coefficients
            .iter()
            .map(|c| DMatrix::from_fn(n, n, |i, j| evaluate(&c[i * n + j], &b).expect("evaluates")))
            .collect();
        numeric::companion_matrix(&matrices).expect("state matrix")
    }

    fn eigenvalues(&self, spec: &VehicleSpec, speed: f64) -> Vec<Complex64> {
        numeric::eigenvalues(&self.state_matrix(spec, speed)).expect("eigenvalues")
    }

    fn abscissa(&self, spec: &VehicleSpec, speed: f64) -> f64 {
        self.eigenvalues(spec, speed).iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
    }

    /// The first speed at which the vehicle loses stability: geometric scan from 1 (file unit/s) by 0.5 %
    /// steps up to `upper`, then bisection to 1e-13.
    fn critical_speed(&self, spec: &VehicleSpec, upper: f64) -> Option<f64> {
        self.critical_speed_from(spec, 1.0, upper)
    }

    /// The same, scanning from `lower` (where the vehicle must be stable).
    fn critical_speed_from(&self, spec: &VehicleSpec, lower: f64, upper: f64) -> Option<f64> {
        let mut lo = lower;
        assert!(self.abscissa(spec, lo) < 0.0, "stable at low speed");
        while lo < upper {
            let hi = lo * 1.005;
            if self.abscissa(spec, hi) >= 0.0 {
                let (mut a, mut b) = (lo, hi);
                while b - a > 1e-13 * b {
                    let m = 0.5 * (a + b);
                    if self.abscissa(spec, m) < 0.0 { a = m } else { b = m }
                }
                return Some(0.5 * (a + b));
            }
            lo = hi;
        }
        None
    }

    /// The least stable eigenvalue at `speed` with its eigenvector.
    fn least_stable(&self, spec: &VehicleSpec, speed: f64) -> (Complex64, Vec<Complex64>) {
        let a = self.state_matrix(spec, speed);
        let z = numeric::eigenvalues(&a)
            .expect("eigenvalues")
            .into_iter()
            .filter(|z| z.im > 0.0)
            .max_by(|x, y| x.re.total_cmp(&y.re))
            .expect("an oscillatory root");
        let v = numeric::eigenvector(&a, z).expect("eigenvector");
        (z, v.iter().copied().collect())
    }
}

fn analyse(spec: &VehicleSpec) -> Analysis {
    Analyzer::new(spec.model()).expect("analyzer").analyze(spec, &Options::default()).expect("analysis")
}

fn close(what: &str, got: f64, want: f64, rtol: f64) {
    assert!(((got - want) / want).abs() <= rtol, "{what}: analyze {got}, independent {want} (rtol {rtol})");
}

#[test]
fn critical_speed_frequency_and_mode_against_the_dimensional_model() {
    for (name, spec) in vehicles() {
        let a = analyse(&spec);
        let d = Dimensional::new(&spec);
        let vc = d.critical_speed(&spec, 5000.0).expect("a critical speed");
        close(&format!("{name}: critical speed (Hurwitz)"), a.critical_speed.expect("speed"), vc, 1e-9);
        close(&format!("{name}: critical speed (eigenvalues)"), a.critical_speed_eigen.expect("speed"), vc, 1e-9);
        assert!(a.methods_agree && a.disagreement.is_none(), "{name}");
        let (z, phi) = d.least_stable(&spec, vc);
        assert!(z.re.abs() < 1e-6 * z.im, "{name}: on the axis at the critical speed");
        close(&format!("{name}: critical frequency"), a.critical_frequency_hz.expect("f"), z.im / TAU, 1e-7);
        // Physical state vector (y, ψ, ẏ, ψ̇): y in the file's length unit, ψ in rad.
        close(
            &format!("{name}: yaw per lateral"),
            a.yaw_per_lateral.expect("ratio"),
            phi[1].norm() / phi[0].norm(),
            1e-6,
        );
        let theta = (phi[0] / phi[1]).arg().to_degrees();
        assert!((a.phase_deg.expect("phase") - theta).abs() < 1e-5, "{name}: phase {:?} vs {theta}", a.phase_deg);
        assert!(
            theta.abs() > 1.0 && (theta.abs() - 180.0).abs() > 1.0,
            "{name}: the phase test can tell φ₁/φ₂ from φ₂/φ₁"
        );
    }
}

#[test]
fn damped_wheelset_closed_form_is_compared_with_the_vehicle_as_given() {
    // Issue #13: with d₁ = d₂ = 20,000 lb s/ft the exact critical speed rises to about 755 ft/s, so the
    // closed form (which ignores damping, ≈ 94.7 ft/s) is off by about −87 % for this vehicle.
    let spec = vehicles().remove(1).1;
    let a = analyse(&spec);
    let vc = Dimensional::new(&spec).critical_speed(&spec, 5000.0).expect("critical speed");
    assert!(vc > 700.0, "{vc}");
    let approx = a.approx_critical_speed.expect("closed form");
    let error = a.approx_relative_error.expect("error");
    assert!(((error - (approx - vc) / vc) / error).abs() < 1e-8, "error {error} vs {}", (approx - vc) / vc);
    assert!(error < -0.8, "{error}");
    assert!(a.damped);
}

#[test]
fn closed_form_and_its_errors_against_the_large_creep_limit() {
    for (name, spec) in vehicles() {
        let a = analyse(&spec);
        let approx = a.approx_critical_speed.expect("closed form");
        // The closed form is the large-creep limit of the undamped vehicle: f, f′ × 10⁵ (μ, μ′, μ̄ grow alike).
        let undamped = |extra: &[(&str, toml::Value)]| {
            let mut t: toml::Table = spec.to_toml_string().parse().expect("toml");
            t.insert("c_longitudinal".into(), float(0.0));
            t.insert("c_lateral".into(), float(0.0));
            for (k, v) in extra {
                t.insert((*k).into(), v.clone());
            }
            VehicleSpec::from_toml_str(&t.to_string(), "undamped").expect("valid")
        };
        let big = undamped(&[
            ("creep_longitudinal", float(spec.creep_longitudinal() * 1e5)),
            ("creep_lateral", float(spec.creep_lateral() * 1e5)),
        ]);
        let d = Dimensional::new(&spec);
        let limit = d.critical_speed(&big, 5000.0).expect("critical speed at large creep");
        close(&format!("{name}: closed form"), approx, limit, 1e-6);
        // Errors: (approx − exact)/exact with the exact value of this vehicle, and of it without damping.
        let exact = d.critical_speed(&spec, 5000.0).expect("exact");
        let exact_undamped = d.critical_speed(&undamped(&[]), 5000.0).expect("exact undamped");
        let (e, eu) = (a.approx_relative_error.expect("e"), a.approx_relative_error_undamped.expect("eu"));
        assert!((e - (approx - exact) / exact).abs() < 1e-9, "{name}: error {e} vs {}", (approx - exact) / exact);
        assert!(
            (eu - (approx - exact_undamped) / exact_undamped).abs() < 1e-9,
            "{name}: undamped error {eu} vs {}",
            (approx - exact_undamped) / exact_undamped
        );
    }
}

#[test]
fn kinematic_wavelength_against_klingel_and_the_large_creep_limit() {
    for (name, spec) in vehicles() {
        let a = analyse(&spec);
        let (r0, l) = (spec.rolling_radius(), spec.contact_half_distance());
        let conicity = match spec.tread_radius().finite() {
            Some(r) => r * spec.contact_angle() / (r - spec.rail_head_radius()),
            None => spec.contact_angle(),
        };
        let bogie = spec.bogie().map_or(0.0, |b| (b.semi_wheelbase() / l).powi(2));
        let klingel = TAU * (r0 * l * (1.0 + bogie) / conicity).sqrt();
        close(
            &format!("{name}: kinematic wavelength (Klingel)"),
            a.kinematic_wavelength.expect("wavelength"),
            klingel,
            1e-12,
        );
        close(
            &format!("{name}: kinematic frequency per speed"),
            a.kinematic_frequency_per_speed.expect("frequency"),
            1.0 / klingel,
            1e-12,
        );
        // Large creep, dimensional model: the oscillatory root is ω = 2πV/Λ.
        let mut t: toml::Table = spec.to_toml_string().parse().expect("toml");
        t.insert("creep_longitudinal".into(), float(spec.creep_longitudinal() * 1e6));
        t.insert("creep_lateral".into(), float(spec.creep_lateral() * 1e6));
        let big = VehicleSpec::from_toml_str(&t.to_string(), "big creep").expect("valid");
        let speed = 50.0;
        let z = Dimensional::new(&spec)
            .eigenvalues(&big, speed)
            .into_iter()
            .filter(|z| z.im > 0.0)
            .min_by(|x, y| x.norm().total_cmp(&y.norm()))
            .expect("oscillatory root");
        close(
            &format!("{name}: kinematic wavelength (large creep)"),
            a.kinematic_wavelength.expect("wavelength"),
            TAU * speed / z.im,
            1e-5,
        );
    }
}

#[test]
fn coned_wheels_kinematic_wavelength_is_klingels() {
    for file in ["wickens-wheelset.toml", "wickens-bogie.toml"] {
        let spec = vehicle(file, &[("tread_radius", toml::Value::String("inf".into()))]);
        let a = analyse(&spec);
        let (r0, l, lambda) = (spec.rolling_radius(), spec.contact_half_distance(), spec.contact_angle());
        let bogie = spec.bogie().map_or(0.0, |b| (b.semi_wheelbase() / l).powi(2));
        close(file, a.kinematic_wavelength.expect("wavelength"), TAU * (r0 * l * (1.0 + bogie) / lambda).sqrt(), 1e-12);
    }
}

#[test]
fn low_speed_damping_against_the_dimensional_model_at_a_tiny_speed() {
    for (name, spec) in vehicles() {
        let a = analyse(&spec);
        let d = Dimensional::new(&spec);
        // As V → 0 the kinematic pair's damping ratio tends to the reported limit, linearly in V.
        let ratio_at = |v: f64| {
            let z = d
                .eigenvalues(&spec, v)
                .into_iter()
                .filter(|z| z.im > 0.0)
                .min_by(|x, y| x.norm().total_cmp(&y.norm()))
                .expect("oscillatory root");
            -z.re / z.norm()
        };
        let (z1, z2) = (ratio_at(0.1), ratio_at(0.2));
        let limit = 2.0 * z1 - z2; // Richardson extrapolation to V = 0
        close(&format!("{name}: maximum damping ratio"), a.max_damping_factor.expect("damping factor"), limit, 1e-5);
    }
}

#[test]
fn modes_minimum_damping_and_threshold_against_the_dimensional_model() {
    for (name, spec) in vehicles() {
        let a = analyse(&spec);
        let d = Dimensional::new(&spec);
        let ratios = |v: f64| -> Vec<(f64, f64)> {
            d.eigenvalues(&spec, v)
                .into_iter()
                .filter(|z| z.norm() > 0.0)
                .map(|z| (-z.re / z.norm(), z.im.abs() / TAU))
                .collect()
        };
        for k in [0, a.modal_speeds.len() / 2, a.modal_speeds.len() - 1] {
            let v = a.modal_speeds[k];
            let reference = ratios(v);
            for m in &a.modes {
                let (f, z) = (m.frequency_hz[k], m.damping_ratio[k].expect("ratio"));
                assert!(
                    reference.iter().any(|(zr, fr)| (zr - z).abs() < 1e-8 && (fr - f).abs() < 1e-8 * (1.0 + f)),
                    "{name}: mode {} at {v}: ({z}, {f} Hz) not among {reference:?}",
                    m.mode
                );
            }
        }
        let zmin = |v: f64| ratios(v).iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
        let (z, v) = (a.minimum_damping_ratio.expect("least"), a.minimum_damping_speed.expect("where"));
        assert!((zmin(v) - z).abs() < 1e-9, "{name}: least damping {z} at {v} vs {}", zmin(v));
        for s in &a.modal_speeds {
            assert!(zmin(*s) >= z - 1e-9, "{name}: a lower damping ratio {} at {s}", zmin(*s));
        }
        let threshold = a.min_damping_threshold;
        if let Some(v) = a.min_damping_speed.filter(|v| *v > a.modal_speeds[0]) {
            assert!(zmin(v * (1.0 - 1e-9)) >= threshold - 1e-9 && zmin(v * (1.0 + 1e-6)) < threshold, "{name}: {v}");
        }
    }
}

#[test]
fn sensitivities_against_finite_differences_of_the_dimensional_model() {
    for (name, spec) in vehicles() {
        let a = analyse(&spec);
        let d = Dimensional::new(&spec);
        let vc = a.critical_speed.expect("speed");
        let base = d.critical_speed(&spec, 5000.0).expect("speed");
        assert!(!a.sensitivities.contains_key("reference_speed"), "{name}: V₀ only scales the groups");
        for (key, s) in &a.sensitivities {
            let value: f64 =
                spec.to_toml_string().parse::<toml::Table>().expect("toml")[key.as_str()].as_float().expect("number");
            let h = 1e-5;
            let at = |factor: f64| {
                let mut t: toml::Table = spec.to_toml_string().parse().expect("toml");
                t.insert(key.clone(), float(value * factor));
                let varied = VehicleSpec::from_toml_str(&t.to_string(), "varied").expect("valid");
                d.critical_speed_from(&varied, 0.9 * base, 5000.0).expect("speed")
            };
            let fd = (at(1.0 + h) - at(1.0 - h)) / (2.0 * h * vc);
            assert!(
                (s - fd).abs() < 1e-5 * (1.0 + s.abs()),
                "{name}: S({key}) = {s}, dimensional finite difference {fd}"
            );
        }
    }
}
