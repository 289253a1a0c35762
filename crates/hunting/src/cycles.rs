//! Hunting cycles: periodic orbits of the nonlinear vehicle by numeric's shooting (Newton on the
//! initial state and period with the variational equations), their amplitude, stability
//! (Floquet multipliers) and energy balance.
//!
//! * The amplitude of a cycle is the largest lateral displacement `|y + aψ|` of the reference
//!   wheelset over one period, sampled on the integrator's continuous extension
//!   ([`SAMPLES_PER_STEP`] points per step).
//! * The energy balance (the paper's energy method on a finite cycle): over one period the
//!   kinetic and potential energies (suspension, gravitational stiffness, flange) return to their
//!   values, so the work of the creep forces `∮ Σ Bᵀ F · q̇ dt` equals the dampers' dissipation
//!   `∮ q̇ᵀ C q̇ dt`. Both integrals are Gauss–Legendre sums (5 points) over every step.

use std::ops::ControlFlow;

use numeric::{Dopri5Options, PeriodicOrbit, ShootingOptions, StepView, VectorField, find_periodic_orbit, simulate};

use crate::model::NonlinearVehicle;

/// Points of the continuous extension sampled per step for the amplitude.
pub const SAMPLES_PER_STEP: usize = 8;

/// Gauss–Legendre nodes, 5 points on [0, 1] (for integrals over a cycle, step by step).
pub const GAUSS_NODES: [f64; 5] = [0.046910077030668, 0.230765344947158, 0.5, 0.769234655052842, 0.953089922969332];
/// Their weights.
pub const GAUSS_WEIGHTS: [f64; 5] =
    [0.118463442528095, 0.239314335249683, 0.284444444444444, 0.239314335249683, 0.118463442528095];

/// A hunting cycle at one speed.
#[derive(Clone, Debug)]
pub struct Cycle {
    /// The speed `V`.
    pub speed: f64,
    /// The period `T`.
    pub period: f64,
    /// The largest `|y + aψ|` of the reference wheelset over the cycle.
    pub amplitude: f64,
    /// Every nontrivial Floquet multiplier inside the unit circle.
    pub stable: bool,
    /// The largest modulus of a nontrivial multiplier.
    pub max_multiplier: f64,
    /// The orbit as numeric's shooting returned it.
    pub orbit: PeriodicOrbit,
}

/// The integration settings of cycles and of their integrals (rtol `1e-10`, atol `1e-13`).
pub fn shooting_options() -> ShootingOptions {
    let mut options = ShootingOptions::default();
    options.flow.integrator.rtol = 1e-10;
    options.flow.integrator.atol = 1e-13;
    // Near the Hopf point, where a multiplier approaches 1, Newton converges slowly.
    options.max_iterations = 60;
    options
}

/// The cycle of `vehicle` at `speed` near the guess `(state, period)`.
pub fn shoot_cycle(
    vehicle: &NonlinearVehicle,
    guess: &[f64],
    period: f64,
    speed: f64,
    reference_axle: usize,
    options: &ShootingOptions,
) -> Result<Cycle, String> {
    let orbit = find_periodic_orbit(vehicle, guess, period, speed, options)
        .map_err(|e| format!("no hunting cycle found at V = {}: {e}", sigfig::sig(speed, 6)))?;
    cycle_from_orbit(vehicle, orbit, reference_axle, &options.flow.integrator)
}

/// A [`Cycle`] from a periodic orbit (amplitude sampled along it).
pub fn cycle_from_orbit(
    vehicle: &NonlinearVehicle,
    orbit: PeriodicOrbit,
    reference_axle: usize,
    integrator: &Dopri5Options,
) -> Result<Cycle, String> {
    let amplitude = amplitude_over(
        vehicle,
        orbit.initial_state.as_slice(),
        orbit.period,
        orbit.parameter,
        reference_axle,
        integrator,
    )?;
    let max_multiplier = orbit.multipliers.max_nontrivial_modulus();
    Ok(Cycle {
        speed: orbit.parameter,
        period: orbit.period,
        amplitude,
        stable: orbit.multipliers.is_stable(),
        max_multiplier,
        orbit,
    })
}

/// Integrates `vehicle` at the constant `speed` from `x0` over `[0, duration]`, showing every
/// step to `observe` (on the continuous extension of which it samples what it needs).
fn observe_over(
    vehicle: &NonlinearVehicle,
    x0: &[f64],
    duration: f64,
    speed: f64,
    integrator: &Dopri5Options,
    mut observe: impl FnMut(&StepView<'_>),
) -> Result<(), numeric::NumericError> {
    simulate(
        vehicle,
        x0,
        (0.0, duration),
        |_| speed,
        integrator,
        |step| {
            observe(step);
            ControlFlow::Continue(())
        },
    )
    .map(|_| ())
}

/// The largest `|y + aψ|` of `reference_axle` over `[0, duration]` from `x0` at `speed`.
pub fn amplitude_over(
    vehicle: &NonlinearVehicle,
    x0: &[f64],
    duration: f64,
    speed: f64,
    reference_axle: usize,
    integrator: &Dopri5Options,
) -> Result<f64, String> {
    let axle = vehicle.axles()[reference_axle].clone();
    let start = vehicle.axle_displacement(&axle, x0);
    let (mut highest, mut lowest) = (start, start);
    let mut x = vec![0.0; vehicle.dimension()];
    let mut samples = [0.0; SAMPLES_PER_STEP + 1];
    observe_over(vehicle, x0, duration, speed, integrator, |step| {
        let (t0, t1) = (step.start_time(), step.end_time());
        for (j, sample) in samples.iter_mut().enumerate() {
            step.state_at(t0 + (t1 - t0) * j as f64 / SAMPLES_PER_STEP as f64, &mut x);
            *sample = vehicle.axle_displacement(&axle, &x);
        }
        // An interior extremum of the samples is refined by the parabola through its neighbours.
        for j in 1..SAMPLES_PER_STEP {
            let (a, b, c) = (samples[j - 1], samples[j], samples[j + 1]);
            let curvature = a - 2.0 * b + c;
            let vertex = if curvature != 0.0 { b - (c - a) * (c - a) / (8.0 * curvature) } else { b };
            if b >= a && b >= c {
                highest = highest.max(vertex.max(b));
            }
            if b <= a && b <= c {
                lowest = lowest.min(vertex.min(b));
            }
        }
        highest = highest.max(samples[SAMPLES_PER_STEP]);
        lowest = lowest.min(samples[SAMPLES_PER_STEP]);
    })
    .map_err(|e| format!("integrating the cycle at V = {}: {e}", sigfig::sig(speed, 6)))?;
    let largest = highest.max(-lowest);
    Ok(largest)
}

/// Work of the creep forces and dissipation of the dampers over one cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyBalance {
    /// `∮ Σ Bᵀ F · q̇ dt`.
    pub creep_work: f64,
    /// `∮ q̇ᵀ C q̇ dt`.
    pub dissipation: f64,
    /// `∮ |Σ Bᵀ F · q̇| dt`, the scale the imbalance is measured against.
    pub creep_work_magnitude: f64,
}

impl EnergyBalance {
    /// `|creep work − dissipation| / ∮|creep power|`.
    pub fn relative_imbalance(&self) -> f64 {
        (self.creep_work - self.dissipation).abs() / self.creep_work_magnitude
    }
}

/// The energy balance of `vehicle` over `[0, period]` from `x0` at `speed`.
pub fn energy_balance(
    vehicle: &NonlinearVehicle,
    x0: &[f64],
    period: f64,
    speed: f64,
    integrator: &Dopri5Options,
) -> Result<EnergyBalance, String> {
    let mut balance = EnergyBalance { creep_work: 0.0, dissipation: 0.0, creep_work_magnitude: 0.0 };
    let mut x = vec![0.0; vehicle.dimension()];
    observe_over(vehicle, x0, period, speed, integrator, |step| {
        let (t0, t1) = (step.start_time(), step.end_time());
        for (node, weight) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
            step.state_at(t0 + (t1 - t0) * node, &mut x);
            let (creep, dissipation) = vehicle.powers(&x, speed);
            balance.creep_work += weight * (t1 - t0) * creep;
            balance.creep_work_magnitude += weight * (t1 - t0) * creep.abs();
            balance.dissipation += weight * (t1 - t0) * dissipation;
        }
    })
    .map_err(|e| format!("integrating the energy over the cycle: {e}"))?;
    Ok(balance)
}

/// `(t, y + aψ, d/dt (y + aψ))` of `reference_axle` over `[0, duration]` from `x0` at `speed`,
/// [`SAMPLES_PER_STEP`] samples per step (for a phase portrait).
pub fn axle_history(
    vehicle: &NonlinearVehicle,
    x0: &[f64],
    duration: f64,
    speed: f64,
    reference_axle: usize,
    integrator: &Dopri5Options,
) -> Result<Vec<(f64, f64, f64)>, String> {
    let axle = vehicle.axles()[reference_axle].clone();
    let n = vehicle.coordinate_count();
    let rate = |x: &[f64]| x[n + axle.lateral] + axle.offset * x[n + axle.yaw];
    let mut out = vec![(0.0, vehicle.axle_displacement(&axle, x0), rate(x0))];
    let mut x = vec![0.0; vehicle.dimension()];
    observe_over(vehicle, x0, duration, speed, integrator, |step| {
        let (t0, t1) = (step.start_time(), step.end_time());
        for j in 1..=SAMPLES_PER_STEP {
            let t = t0 + (t1 - t0) * j as f64 / SAMPLES_PER_STEP as f64;
            step.state_at(t, &mut x);
            out.push((t, vehicle.axle_displacement(&axle, &x), rate(&x)));
        }
    })
    .map_err(|e| format!("integrating the cycle at V = {}: {e}", sigfig::sig(speed, 6)))?;
    Ok(out)
}
