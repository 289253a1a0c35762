//! The size of the energy balance on a cycle, not only its balance. tests/cycles.rs checks that the
//! creep forces' work equals the dampers' dissipation over a period; a factor common to both (the
//! quadrature weights, the step, the period) would pass it. Here the dissipation of a small,
//! nearly sinusoidal cycle is compared with its value for the cycle's fundamental harmonic
//! `q ≈ Re(Q e^{iωt})`: `∮ q̇ᵀ C q̇ dt = (T/2) ω² Re(Qᴴ C Q) = π ω Re(Qᴴ C Q)`, with `C` the suspension
//! damping of raildyn's linear system (its speed-independent part: `C(V) = C₀ + C₁/V`, so
//! `C₀ = 2C(2V) − C(V)`), not the hunting model's own damper matrix.

use hunting::cycles::{self, shooting_options};
use hunting::families::fundamental_harmonic;
use hunting::{CreepLaw, NonlinearVehicle, Nonlinearity, hopf_point, linear_critical_speed, shoot_cycle};
use numeric::Complex64;
use std::f64::consts::{PI, TAU};
use std::path::Path;

#[test]
fn a_small_cycles_dissipation_is_that_of_its_fundamental_harmonic() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/hunting-wheelset.toml");
    let v = raildyn::Vehicle::from_file(&path).unwrap();
    let m = NonlinearVehicle::new(
        &v,
        Nonlinearity { creep_law: CreepLaw::ShenHedrickElkins, friction_coefficient: 0.3, flange: None },
    )
    .unwrap();
    let (vc, w) = linear_critical_speed(&m, 1.0, 1000.0).unwrap().unwrap();
    let hopf = hopf_point(&m, vc, w, 0).unwrap();
    let speed = vc + 0.01;
    let options = shooting_options();
    let guess = hopf.cycle_state(hopf.predicted_amplitude(speed).unwrap(), 0.0);
    let cycle = shoot_cycle(&m, &guess, TAU / w, speed, 0, &options).unwrap();
    let x0 = cycle.orbit.initial_state.as_slice();
    let integrator = &options.flow.integrator;
    let energy = cycles::energy_balance(&m, x0, cycle.period, speed, integrator).unwrap();
    let q = fundamental_harmonic(&m, x0, cycle.period, speed, integrator).unwrap();
    let system = m.linear_system();
    let c = system.damping(2.0 * speed) * 2.0 - system.damping(speed);
    let n = q.len();
    let mut form = Complex64::new(0.0, 0.0);
    for i in 0..n {
        for k in 0..n {
            form += q[i].conj() * c[(i, k)] * q[k];
        }
    }
    let omega = TAU / cycle.period;
    let expected = PI * omega * form.re;
    assert!(expected > 0.0, "the example's lateral damper dissipates: {expected}");
    // The higher harmonics of a cycle this small (0.37 mm) change the dissipation by a few 1e-9 (measured);
    // 1e-5 leaves room for the integrator and still fails any factor in the quadrature.
    let error = energy.dissipation / expected - 1.0;
    assert!(error.abs() < 1e-5, "dissipation {} against π ω Re(QᴴCQ) = {expected} ({error:e})", energy.dissipation);
}
