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
