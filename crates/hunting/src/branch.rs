//! Branches of hunting cycles against speed, traced by shooting at successive speeds (each shot
//! starting from the secant extrapolation of the two before), and the nonlinear critical speed.
//!
//! This is a natural-parameter sweep, not pseudo-arclength continuation: it cannot turn round a
//! fold of cycles, so a branch ends where shooting stops converging (the step is halved
//! [`HALVINGS`] times first). Approached from the stable large-amplitude side, that end brackets
//! the fold: the nonlinear critical speed lies between the last converged stable cycle and the
//! first speed without one, a bracket as narrow as the smallest step. Approached from the Hopf
//! point, the unstable branch of a subcritical bifurcation is traced likewise towards the fold.

use numeric::ShootingOptions;

use crate::cycles::{Cycle, shoot_cycle};
use crate::model::NonlinearVehicle;

/// Times the speed step is halved before a branch is declared ended.
pub const HALVINGS: usize = 5;

/// One point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// Speed.
    pub speed: f64,
    /// Amplitude of the reference wheelset's lateral displacement.
    pub amplitude: f64,
    /// Period.
    pub period: f64,
    /// Floquet-stable.
    pub stable: bool,
    /// Largest nontrivial multiplier modulus.
    pub max_multiplier: f64,
    /// Periodicity residual `‖x(T) − x₀‖∞`.
    pub residual: f64,
    /// `|μ_trivial − 1|`.
    pub trivial_defect: f64,
    /// A point `x₀` of the cycle.
    pub initial_state: Vec<f64>,
}

impl BranchPoint {
    /// The point of a cycle.
    pub fn of(cycle: &Cycle) -> BranchPoint {
        BranchPoint {
            speed: cycle.speed,
            amplitude: cycle.amplitude,
            period: cycle.period,
            stable: cycle.stable,
            max_multiplier: cycle.max_multiplier,
            residual: cycle.orbit.periodicity_residual,
            trivial_defect: cycle.orbit.multipliers.trivial_defect(),
            initial_state: cycle.orbit.initial_state.as_slice().to_vec(),
        }
    }
}

/// A traced branch.
#[derive(Clone, Debug)]
pub struct Branch {
    /// Where it started, in words.
    pub origin: String,
    /// Its points in the order traced.
    pub points: Vec<BranchPoint>,
    /// The last cycle converged.
    pub last: Option<Cycle>,
    /// Why it ended, in words.
    pub end: String,
    /// The first speed (beyond the last point) at which no cycle converged, if it ended so.
    pub failed_at: Option<f64>,
}

/// Traces the branch through `start` in the direction of `step` (the largest signed speed step;
/// the first is `first_step`, and a step doubles after an easy shot) until `limit`
/// or until shooting fails at `step / 2^HALVINGS`; the amplitude must stay above `min_amplitude`
/// (below it the branch has reached the Hopf point, where shooting becomes singular).
#[allow(clippy::too_many_arguments)]
pub fn trace_branch(
    vehicle: &NonlinearVehicle,
    start: Cycle,
    first_step: f64,
    step: f64,
    limit: f64,
    min_amplitude: f64,
    reference_axle: usize,
    options: &ShootingOptions,
    origin: &str,
) -> Branch {
    let mut points = vec![BranchPoint::of(&start)];
    let mut previous: Option<Cycle> = None;
    let mut current = start;
    let mut h = first_step;
    let mut halvings: usize = 0;
    let beyond = |v: f64| if step > 0.0 { v > limit } else { v < limit };
    loop {
        let speed = current.speed + h;
        if beyond(speed) {
            return Branch {
                origin: origin.into(),
                points,
                last: Some(current),
                end: "end of the speed range".into(),
                failed_at: None,
            };
        }
        // Secant prediction of the initial state and period from the last two cycles.
        let (mut guess, mut period) = (current.orbit.initial_state.clone(), current.period);
        if let Some(p) = &previous {
            let ratio = h / (current.speed - p.speed);
            guess += (&current.orbit.initial_state - &p.orbit.initial_state) * ratio;
            period += (current.period - p.period) * ratio;
        }
        match shoot_cycle(vehicle, guess.as_slice(), period, speed, reference_axle, options) {
            Ok(cycle) if cycle.amplitude >= min_amplitude && (cycle.period / current.period - 1.0).abs() < 0.2 => {
                points.push(BranchPoint::of(&cycle));
                // An easy shot lets the step grow back towards the full step.
                if cycle.orbit.iterations <= 4 && h.abs() < step.abs() {
                    h = (2.0 * h).clamp(-step.abs(), step.abs());
                    halvings = halvings.saturating_sub(1);
                }
                previous = Some(std::mem::replace(&mut current, cycle));
            }
            outcome => {
                if halvings == HALVINGS {
                    let end = match outcome {
                        Ok(c) if c.amplitude < min_amplitude => "the amplitude fell to the Hopf point's".to_owned(),
                        Ok(_) => "shooting jumped to another cycle (period changed by more than 20 %)".to_owned(),
                        Err(e) => format!("shooting stopped converging ({e})"),
                    };
                    return Branch { origin: origin.into(), points, last: Some(current), end, failed_at: Some(speed) };
                }
                h /= 2.0;
                halvings += 1;
            }
        }
    }
}
