//! The Hopf analysis: two routes to the cubic coefficient, the scaling with μ.
//! (The check against shooting is in tests/cycles.rs.)

use hunting::{CreepLaw, NonlinearVehicle, Nonlinearity, hopf_point, linear_critical_speed};
use std::path::Path;

const FILES: [&str; 6] = [
    "wickens-wheelset.toml",
    "wickens-bogie.toml",
    "flexible-bogie.toml",
    "freight-wagon.toml",
    "passenger-coach.toml",
    "hunting-wheelset.toml",
];

fn model(file: &str, law: CreepLaw, mu: f64) -> NonlinearVehicle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    let v = raildyn::Vehicle::from_file(&path).unwrap();
    NonlinearVehicle::new(&v, Nonlinearity { creep_law: law, friction_coefficient: mu, flange: None }).unwrap()
}

fn critical(m: &NonlinearVehicle) -> (f64, f64) {
    let v0 = 30.0;
    linear_critical_speed(m, 0.01 * v0, 1000.0 * v0).unwrap().expect("a critical speed")
}

#[test]
fn cubic_law_averaging_agrees_with_the_first_lyapunov_coefficient() {
    // Averaging integrates the nonlinear term numerically over the cycle; Kuznetsov's l₁ uses the
    // closed-form trilinear form C(p, p, p̄): two routes to the same coefficient.
    for file in FILES {
        let m = model(file, CreepLaw::Cubic, 0.3);
        let (vc, w) = critical(&m);
        let hopf = hopf_point(&m, vc, w, 0).unwrap();
        assert_eq!(hopf.degree, 3);
        let (_, from_lyapunov) = hopf.lyapunov.unwrap();
        let error = (hopf.coefficient - from_lyapunov).abs() / from_lyapunov.abs();
        assert!(error < 1e-10, "{file}: averaged {} vs ω l₁/4 {from_lyapunov}: {error:e}", hopf.coefficient);
    }
}

#[test]
fn coefficients_scale_with_friction_as_the_degree_says() {
    // N_k ∝ μ^{−(k−1)}: a μ (SHE) and a μ² (cubic) do not depend on μ; neither does the type.
    for file in FILES {
        for (law, power) in [(CreepLaw::ShenHedrickElkins, 1), (CreepLaw::Cubic, 2)] {
            let a = |mu: f64| {
                let m = model(file, law, mu);
                let (vc, w) = critical(&m);
                let h = hopf_point(&m, vc, w, 0).unwrap();
                assert!(h.lyapunov.is_none() == (law == CreepLaw::ShenHedrickElkins));
                h.coefficient * mu.powi(power)
            };
            let (low, high) = (a(0.15), a(0.6));
            assert!((low - high).abs() <= 1e-9 * low.abs(), "{file} {law}: {low} vs {high}");
        }
    }
}

#[test]
fn predicted_amplitude_follows_the_degree() {
    let m = model("hunting-wheelset.toml", CreepLaw::ShenHedrickElkins, 0.3);
    let (vc, w) = critical(&m);
    let h = hopf_point(&m, vc, w, 0).unwrap();
    assert_eq!(h.kind, hunting::HopfType::Supercritical);
    let r1 = h.predicted_amplitude(vc + 0.01).unwrap();
    let r2 = h.predicted_amplitude(vc + 0.02).unwrap();
    assert!((r2 / r1 - 2.0).abs() < 1e-12);
    assert!(h.predicted_amplitude(vc - 0.01).is_none());
    let m = model("hunting-wheelset.toml", CreepLaw::Cubic, 0.3);
    let h = hopf_point(&m, vc, w, 0).unwrap();
    let r1 = h.predicted_amplitude(vc + 0.01).unwrap();
    let r4 = h.predicted_amplitude(vc + 0.04).unwrap();
    assert!((r4 / r1 - 2.0).abs() < 1e-12);
}

/// The coach of vehicles/hunting-coach.toml has two hunting modes of nearly one frequency: every
/// Hopf point of the equilibrium is found, not only the first, and each is a mode of its own.
#[test]
fn every_hopf_point_is_found_and_the_coachs_two_modes_are_distinct_families() {
    use hunting::families::{FAMILY_ASSURANCE, linear_hopf_points, modal_assurance};
    use numeric::SpeedDependentSystem as _;
    let m = model("hunting-coach.toml", CreepLaw::ShenHedrickElkins, 0.3);
    let (vc, _) = critical(&m);
    let modes = linear_hopf_points(&m, (55.0, 100.0)).unwrap();
    assert!(modes.len() >= 2, "{modes:?}");
    // The first is the linear critical speed of raildyn's scan (a different search: the spectral
    // abscissa, refined by its own root finder).
    assert!((modes[0].speed / vc - 1.0).abs() < 1e-9, "{} vs {vc}", modes[0].speed);
    let system = m.linear_system();
    let unstable = |v: f64| {
        numeric::eigenvalues(&system.state_matrix(v)).unwrap().iter().filter(|l| l.im > 0.0 && l.re > 0.0).count()
    };
    for (k, mode) in modes.iter().enumerate() {
        // At each, one more mode is unstable just above than just below, and the crossing
        // eigenvalue has no real part to the bisection's accuracy.
        let dv = 1e-6 * mode.speed;
        assert_eq!(unstable(mode.speed + dv), unstable(mode.speed - dv) + 1, "Hopf point {k} at {}", mode.speed);
        assert!(mode.eigenvalue.re.abs() < 1e-9 * mode.eigenvalue.norm(), "{:?}", mode.eigenvalue);
        let total: f64 = mode.shares.iter().map(|(_, x)| x).sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
    let (first, second) = (&modes[0], &modes[1]);
    assert_eq!(unstable(0.5 * (first.speed + second.speed)), 1);
    assert!(second.speed > first.speed && (second.frequency_hz() / first.frequency_hz() - 1.0).abs() < 0.01);
    // Nearly one frequency, but two shapes: each bogie's own hunting.
    // Nearly one frequency and alike shares, but two shapes: the bogies hunt in antiphase in
    // one and in phase in the other (the car body yaws in the first, moves laterally in the second).
    let phase = |m: &hunting::families::LinearHopf, body: &str| m.phases.iter().find(|(b, _)| b == body).unwrap().1;
    let relative = |m| (phase(m, "front bogie frame") - phase(m, "rear bogie frame")).to_radians().cos();
    assert!(relative(first) < -0.9 && relative(second) > 0.9, "{:?} {:?}", first.phases, second.phases);
    let mac = modal_assurance(&first.shape, &second.shape);
    assert!(mac < 0.5 * FAMILY_ASSURANCE, "MAC between the two modes {mac}");
    assert!((modal_assurance(&first.shape, &first.shape) - 1.0).abs() < 1e-12);
}
