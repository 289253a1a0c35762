//! The ramp-down: the second, independent way to the nonlinear critical speed, as it is done on
//! a test track or in a time-domain simulation tool.
//!
//! 1. *Settle*: from the reference wheelset displaced by `initial_amplitude`, integrate at the
//!    constant speed `start_speed` (above the linear critical speed) for `settle_time`, so that the
//!    motion reaches the attracting hunting cycle there.
//! 2. *Ramp*: reduce the speed at a constant `rate`, `V(t) = V_start − rate·t` (numeric's
//!    integration with a time-dependent parameter), recording the peaks of the reference
//!    wheelset's lateral displacement `y + aψ` (local extrema of its samples on the continuous
//!    extension).
//! 3. *Decay*: the motion has decayed at the speed of the last peak above `threshold`
//!    (a fraction [`DECAY_FRACTION`] of the settled amplitude) once [`QUIET_PEAKS`] peaks in a
//!    row stay below it, or the speed reaches `end_speed`.
//!
//! The decay speed lags the speed at which the cycle ceases to exist: the motion needs time to
//! die out, during which the speed falls by `rate × decay time`. Halving the rate roughly halves
//! the lag (a pass through a fold is slowest, lag `∝ rate^{2/3}`); the report gives both rates.

use std::ops::ControlFlow;

use numeric::{Dopri5Options, simulate};

use crate::model::NonlinearVehicle;

/// The decay threshold as a fraction of the settled cycle's amplitude.
pub const DECAY_FRACTION: f64 = 0.01;

/// Peaks in a row below the threshold that mark the motion as decayed.
pub const QUIET_PEAKS: usize = 10;

/// Samples of the continuous extension per step (for peaks and the time history).
const SAMPLES_PER_STEP: usize = 4;

/// Settings of [`ramp_down`].
#[derive(Clone, Debug)]
pub struct RampSettings {
    /// `V_start`.
    pub start_speed: f64,
    /// The lowest speed integrated to.
    pub end_speed: f64,
    /// Deceleration (speed per time).
    pub rate: f64,
    /// Reference wheelset displacement at the start of the settling.
    pub initial_amplitude: f64,
    /// Settling time at `V_start`.
    pub settle_time: f64,
    /// The wheelset whose displacement is watched.
    pub reference_axle: usize,
    /// Integrator tolerances.
    pub integrator: Dopri5Options,
    /// Keep one time-history point in this many samples (for the figure).
    pub history_stride: usize,
    /// Stop once the motion has decayed (otherwise integrate down to `end_speed`).
    pub stop_when_decayed: bool,
}

/// What [`ramp_down`] found.
#[derive(Clone, Debug)]
pub struct RampDown {
    /// The settings used.
    pub settings: RampSettings,
    /// The amplitude (largest peak of `|y + aψ|` over the last tenth of the settling).
    pub settled_amplitude: f64,
    /// The state at the end of the settling.
    pub settled_state: Vec<f64>,
    /// The mean time between upward zero crossings of `y + aψ` over the last tenth of the
    /// settling, if there were two.
    pub settled_period: Option<f64>,
    /// The decay threshold.
    pub threshold: f64,
    /// The speed of the last peak above the threshold, if the motion decayed before `end_speed`.
    pub decay_speed: Option<f64>,
    /// `(speed, |peak|)` of every peak during the ramp.
    pub peaks: Vec<(f64, f64)>,
    /// `(time, speed, y + aψ)` samples of the ramp (every `history_stride`-th).
    pub history: Vec<(f64, f64, f64)>,
    /// Accepted integration steps (settling and ramp).
    pub steps: usize,
}

/// Runs the settling and the ramp-down of `vehicle`.
pub fn ramp_down(vehicle: &NonlinearVehicle, settings: &RampSettings) -> Result<RampDown, String> {
    let ok = |x: f64| x.is_finite() && x > 0.0;
    if !(ok(settings.rate)
        && ok(settings.end_speed)
        && settings.start_speed > settings.end_speed
        && ok(settings.settle_time))
    {
        return Err(format!(
            "the ramp-down needs a positive rate and settling time and V_start > V_end > 0 (rate {}, V {} → {})",
            settings.rate, settings.start_speed, settings.end_speed
        ));
    }
    let n = vehicle.coordinate_count();
    let axle = vehicle.axles()[settings.reference_axle].clone();
    let mut x0 = vec![0.0; 2 * n];
    x0[axle.lateral] = settings.initial_amplitude;
    let displacement = |x: &[f64]| vehicle.axle_displacement(&axle, x);
    let mut x = vec![0.0; 2 * n];
    // 1. Settle.
    let mut settled_amplitude = 0.0f64;
    let late = 0.9 * settings.settle_time;
    let mut steps = 0;
    let mut crossings: Vec<f64> = Vec::new();
    let mut last = displacement(&x0);
    let settled = simulate(
        vehicle,
        &x0,
        (0.0, settings.settle_time),
        |_| settings.start_speed,
        &settings.integrator,
        |step| {
            steps += 1;
            let (t0, t1) = (step.start_time(), step.end_time());
            if t1 >= late {
                for j in 1..=SAMPLES_PER_STEP {
                    let t = t0 + (t1 - t0) * j as f64 / SAMPLES_PER_STEP as f64;
                    step.state_at(t, &mut x);
                    let y = displacement(&x);
                    settled_amplitude = settled_amplitude.max(y.abs());
                    if last < 0.0 && y >= 0.0 {
                        let previous_t = t - (t1 - t0) / SAMPLES_PER_STEP as f64;
                        crossings.push(previous_t + (t - previous_t) * (-last) / (y - last));
                    }
                    last = y;
                }
            }
            ControlFlow::Continue(())
        },
    )
    .map_err(|e| format!("settling at V = {}: {e}", sigfig::sig(settings.start_speed, 6)))?;
    let threshold = DECAY_FRACTION * settled_amplitude;
    let settled_period =
        (crossings.len() >= 2).then(|| (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64);
    if settled_amplitude.is_nan() || settled_amplitude <= 0.0 {
        return Err("the motion died out while settling at the start speed: there is no hunting to ramp down".into());
    }
    // 2. Ramp.
    let duration = (settings.start_speed - settings.end_speed) / settings.rate;
    let speed = |t: f64| settings.start_speed - settings.rate * t;
    let mut peaks = Vec::new();
    let mut history = Vec::new();
    let mut previous = [displacement(settled.state.as_slice()); 2];
    let mut quiet = 0;
    let mut last_loud: Option<f64> = None;
    let mut sample_count = 0usize;
    let stride = settings.history_stride.max(1);
    let ramp = simulate(vehicle, settled.state.as_slice(), (0.0, duration), speed, &settings.integrator, |step| {
        steps += 1;
        let (t0, t1) = (step.start_time(), step.end_time());
        for j in 1..=SAMPLES_PER_STEP {
            let t = t0 + (t1 - t0) * j as f64 / SAMPLES_PER_STEP as f64;
            step.state_at(t, &mut x);
            let y = displacement(&x);
            if sample_count.is_multiple_of(stride) {
                history.push((t, speed(t), y));
            }
            sample_count += 1;
            let [a, b] = previous;
            if (b - a) * (y - b) < 0.0 || (b != a && y == b) {
                peaks.push((speed(t), b.abs()));
                if b.abs() > threshold {
                    quiet = 0;
                    last_loud = Some(speed(t));
                } else {
                    quiet += 1;
                }
            }
            previous = [b, y];
        }
        if settings.stop_when_decayed && quiet >= QUIET_PEAKS {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .map_err(|e| format!("ramping down from V = {}: {e}", sigfig::sig(settings.start_speed, 6)))?;
    let decayed = ramp.stopped_early || quiet >= QUIET_PEAKS;
    let decay_speed = if decayed { last_loud.or(Some(settings.start_speed)) } else { None };
    Ok(RampDown {
        settings: settings.clone(),
        settled_amplitude,
        settled_state: settled.state.as_slice().to_vec(),
        settled_period,
        threshold,
        decay_speed,
        peaks,
        history,
        steps,
    })
}
