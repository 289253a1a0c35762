//! The nonlinear model against raildyn's symbolic derivation and against itself.
//!
//! * With the linear creep law and no flange the field is linear, and its Jacobian (forces
//!   assembled wheel by wheel, numerically, in this crate) must equal raildyn's state matrix
//!   (derived symbolically by Lagrange's equations) for every kind and speed.
//! * The analytic Jacobian and `∂f/∂V` against central finite differences, with saturation
//!   and flange contact active.
//! * As `μ → ∞` the saturating laws tend to the linear one, at the rate `1/μ` (SHE) and `1/μ²`
//!   (cubic).

mod common;

use common::{finite_difference_check, max_abs};
use hunting::{CreepLaw, Flange, NonlinearVehicle, Nonlinearity};
use numeric::{DMatrix, SpeedDependentSystem, VectorField};
use raildyn::Vehicle;
use std::path::Path;

const FILES: [&str; 5] = [
    "wickens-wheelset.toml",
    "wickens-bogie.toml",
    "flexible-bogie.toml",
    "freight-wagon.toml",
    "passenger-coach.toml",
];

fn vehicle(file: &str) -> Vehicle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    Vehicle::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn linear() -> Nonlinearity {
    Nonlinearity { creep_law: CreepLaw::Linear, friction_coefficient: 1.0, flange: None }
}

/// A state with every component of the order of `scale` (lengths) and a rate 1/s.
fn state(n: usize, scale: f64, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..2 * n)
        .map(|i| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let r = ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
            // Yaw angles of the order of displacement / 2 m.
            let yaw = if (i % n) % 2 == 1 { 0.5 } else { 1.0 };
            r * scale * yaw * if i >= n { 5.0 } else { 1.0 }
        })
        .collect()
}

#[test]
fn linear_law_without_flange_reproduces_the_derived_state_matrix() {
    for file in FILES {
        let v = vehicle(file);
        let model = NonlinearVehicle::new(&v, linear()).unwrap();
        let dim = model.dimension();
        for factor in [0.3, 1.0, 3.0, 10.0] {
            let speed = factor * v.reference_speed();
            let mut jacobian = DMatrix::zeros(dim, dim);
            model.jacobian(&vec![0.0; dim], speed, &mut jacobian);
            let derived = model.linear_system().state_matrix(speed);
            let error = max_abs(&(&jacobian - &derived)) / max_abs(&derived);
            assert!(error < 1e-12, "{file} at V = {speed}: relative difference {error:e}");
            // The field is linear: f(x) = A x at any state.
            let x = state(model.coordinate_count(), 0.01, 7);
            let mut f = vec![0.0; dim];
            model.evaluate(&x, speed, &mut f);
            let ax = &derived * numeric::DVector::from_column_slice(&x);
            let scale = ax.amax();
            for i in 0..dim {
                assert!((f[i] - ax[i]).abs() <= 1e-12 * scale, "{file}: f({i}) {} vs A x {}", f[i], ax[i]);
            }
        }
    }
}

#[test]
fn jacobian_and_speed_derivative_match_finite_differences() {
    for file in FILES {
        let v = vehicle(file);
        let base = NonlinearVehicle::new(&v, linear()).unwrap();
        let n = base.coordinate_count();
        let clearance = if v.units() == raildyn::units::UnitSystem::Imperial { 0.03 } else { 0.009 };
        for law in CreepLaw::ALL {
            let nonlinearity = Nonlinearity {
                creep_law: law,
                friction_coefficient: 0.3,
                flange: Some(Flange { clearance, stiffness: 1e7 }),
            };
            let model = base.with_nonlinearity(nonlinearity);
            // Small states (unsaturated), large ones (saturated wheels, flanges in contact).
            for (scale, seed) in [(1e-4, 1), (3e-3, 2), (2e-2, 3)] {
                let x = state(n, scale, seed);
                finite_difference_check(&model, &x, 1.3 * v.reference_speed(), 1e-7, &format!("{file} {law} {scale}"));
            }
        }
    }
}

#[test]
fn saturating_laws_tend_to_the_linear_one_as_friction_grows() {
    let v = vehicle("passenger-coach.toml");
    let base = NonlinearVehicle::new(&v, linear()).unwrap();
    let dim = base.dimension();
    let x = state(base.coordinate_count(), 3e-3, 11);
    let speed = 40.0;
    let mut reference = vec![0.0; dim];
    base.evaluate(&x, speed, &mut reference);
    let norm = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| (p - q).powi(2)).sum::<f64>().sqrt();
    let size = norm(&reference, &vec![0.0; dim]);
    for (law, order) in [(CreepLaw::ShenHedrickElkins, 1), (CreepLaw::Cubic, 2)] {
        let mut previous = f64::INFINITY;
        for mu in [1e2, 1e3, 1e4] {
            let model = base.with_nonlinearity(Nonlinearity { creep_law: law, friction_coefficient: mu, flange: None });
            let mut f = vec![0.0; dim];
            model.evaluate(&x, speed, &mut f);
            let difference = norm(&f, &reference) / size;
            assert!(difference > 0.0 && difference < 1e-2, "{law} μ = {mu}: {difference:e}");
            if previous.is_finite() {
                // Ten times the friction: the difference falls by 10^order.
                let ratio = previous / difference;
                let expected = 10f64.powi(order);
                assert!((ratio / expected - 1.0).abs() < 0.05, "{law}: ratio {ratio} for μ × 10");
            }
            previous = difference;
        }
    }
}

#[test]
fn suspension_matrices_are_symmetric() {
    // Suspension and gravitational stiffness derive from potentials and the dampers from a
    // dissipation function, so with the creep removed both must be symmetric (raildyn's
    // Lagrange step); the energy balance on a cycle relies on it.
    for file in FILES {
        let model = NonlinearVehicle::new(&vehicle(file), linear()).unwrap();
        let c = model.suspension_damping();
        assert!(max_abs(&(c - c.transpose())) <= 1e-12 * max_abs(c).max(1e-300), "{file}");
    }
}
