//! Hunting cycles by shooting against the local (Hopf) analysis, which was derived without any
//! integration: near `V_c` the amplitude follows `r = (−σ(V − V_c)/a)^{1/(k−1)}`, linear in
//! `V − V_c` for the Shen–Hedrick–Elkins law, `√(V − V_c)` for the cubic one. The next term of
//! the expansion makes the relative error grow like `V − V_c`; Richardson extrapolation of two
//! shots removes it, and the extrapolated coefficient must match the predicted one to 5e-3.
//! On every cycle: periodicity residual, the trivial multiplier 1, and the energy balance.

use hunting::cycles::{self, shooting_options};
use hunting::{CreepLaw, HopfType, NonlinearVehicle, Nonlinearity, hopf_point, linear_critical_speed, shoot_cycle};
use std::path::Path;

fn model(file: &str, law: CreepLaw) -> NonlinearVehicle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    let v = raildyn::Vehicle::from_file(&path).unwrap();
    NonlinearVehicle::new(&v, Nonlinearity { creep_law: law, friction_coefficient: 0.3, flange: None }).unwrap()
}

/// Shoots at `V_c ± δ` and `V_c ± 2δ` (on the side the cycles lie) and checks the amplitude law.
fn check_near_hopf(file: &str, law: CreepLaw, delta: f64, expected: HopfType) {
    let m = model(file, law);
    let (vc, w) = linear_critical_speed(&m, 1.0, 1000.0).unwrap().unwrap();
    let hopf = hopf_point(&m, vc, w, 0).unwrap();
    assert_eq!(hopf.kind, expected, "{file} {law}");
    let side = if expected == HopfType::Supercritical { 1.0 } else { -1.0 };
    let k = hopf.degree as f64;
    let options = shooting_options();
    let mut scaled = Vec::new();
    for d in [delta, 2.0 * delta] {
        let speed = vc + side * d;
        let predicted = hopf.predicted_amplitude(speed).unwrap();
        let cycle =
            shoot_cycle(&m, &hopf.cycle_state(predicted, 0.0), 2.0 * std::f64::consts::PI / w, speed, 0, &options)
                .unwrap();
        let relative = cycle.amplitude / predicted - 1.0;
        assert!(relative.abs() < 0.05, "{file} {law} δ = {d}: amplitude {} vs predicted {predicted}", cycle.amplitude);
        assert_eq!(cycle.stable, expected == HopfType::Supercritical, "{file} {law}: stability");
        assert!(cycle.orbit.periodicity_residual <= 1e-10 * cycle.amplitude.max(1e-3), "{file}: residual");
        assert!(cycle.orbit.multipliers.trivial_defect() < 1e-8, "{file}: trivial multiplier");
        // Period near 2π/ω.
        assert!((cycle.period * w / (2.0 * std::f64::consts::PI) - 1.0).abs() < 1e-2, "{file}: period");
        let energy = cycles::energy_balance(
            &m,
            cycle.orbit.initial_state.as_slice(),
            cycle.period,
            speed,
            &options.flow.integrator,
        )
        .unwrap();
        assert!(energy.relative_imbalance() < 1e-7, "{file}: energy imbalance {:e}", energy.relative_imbalance());
        scaled.push(cycle.amplitude / d.powf(1.0 / (k - 1.0)));
    }
    // The relative error is O(δ): A(δ)/δ^{1/(k−1)} = c (1 + κδ + …); Richardson: 2 s(δ) − s(2δ) = c + O(δ²).
    let extrapolated = 2.0 * scaled[0] - scaled[1];
    let coefficient = (hopf.growth_rate_slope / hopf.coefficient.abs()).powf(1.0 / (k - 1.0));
    let error = extrapolated / coefficient - 1.0;
    assert!(error.abs() < 5e-3, "{file} {law}: extrapolated {extrapolated} vs predicted {coefficient} ({error:e})");
}

#[test]
fn supercritical_cycle_amplitude_is_linear_in_the_speed_excess_for_the_saturation_law() {
    check_near_hopf("hunting-wheelset.toml", CreepLaw::ShenHedrickElkins, 0.01, HopfType::Supercritical);
}

#[test]
fn supercritical_cycle_amplitude_grows_as_the_square_root_for_the_cubic_law() {
    check_near_hopf("hunting-wheelset.toml", CreepLaw::Cubic, 0.01, HopfType::Supercritical);
}

#[test]
fn subcritical_unstable_cycle_follows_the_local_analysis_below_the_critical_speed() {
    check_near_hopf("flexible-bogie.toml", CreepLaw::ShenHedrickElkins, 0.0025, HopfType::Subcritical);
}

#[test]
fn shooting_result_does_not_depend_on_the_integrator_tolerance() {
    let m = model("hunting-wheelset.toml", CreepLaw::ShenHedrickElkins);
    let (vc, w) = linear_critical_speed(&m, 1.0, 1000.0).unwrap().unwrap();
    let hopf = hopf_point(&m, vc, w, 0).unwrap();
    let speed = vc + 0.05;
    let guess = hopf.cycle_state(hopf.predicted_amplitude(speed).unwrap(), 0.0);
    let shoot = |rtol: f64| {
        let mut options = shooting_options();
        options.flow.integrator.rtol = rtol;
        shoot_cycle(&m, &guess, 2.0 * std::f64::consts::PI / w, speed, 0, &options).unwrap()
    };
    let (fine, coarse) = (shoot(1e-11), shoot(1e-8));
    // Near the Hopf point the amplitude is ill-conditioned: an error ε per period in the orbit
    // moves it by about ε/(1 − μ), μ the nontrivial multiplier nearest 1 (here 1 − μ ≈ 3e-3).
    let condition = 1.0 / (1.0 - fine.max_multiplier);
    let allowed = 10.0 * 1e-8 * condition;
    let difference = (fine.amplitude / coarse.amplitude - 1.0).abs();
    assert!(difference < allowed, "{} vs {}: {difference:e} > {allowed:e}", fine.amplitude, coarse.amplitude);
    assert!((fine.period / coarse.period - 1.0).abs() < 1e-8, "{} vs {}", fine.period, coarse.period);
    assert!((fine.max_multiplier - coarse.max_multiplier).abs() < 1e-6);
}
