//! The start of the wheelset bifurcation diagram that `benches/hunting.rs` times and
//! `examples/diagram_work.rs` counts, written once so that both do the same work: the example
//! vehicle `vehicles/hunting-wheelset.toml` settled by a ramp from 1.3 V_c, its cycle shot there,
//! and branch settings of 200 points from 1.3 V_c down towards V_c, at most 1/200 of the way per
//! step.

use hunting::branch::BranchSettings;
use hunting::cycles::{Cycle, shoot_cycle, shooting_options};
use hunting::{HuntingVehicle, NonlinearVehicle, RampSettings, linear_critical_speed, ramp_down};
use std::path::Path;

/// The vehicle, the cycle at the top speed and the settings of the diagram's branch.
pub struct DiagramStart {
    /// The example wheelset.
    pub model: NonlinearVehicle,
    /// Its cycle at 1.3 V_c.
    pub top: Cycle,
    /// The branch's settings.
    pub settings: BranchSettings,
}

/// Points of the diagram's branch.
pub const DIAGRAM_POINTS: usize = 200;

/// The diagram's start (see the module documentation).
pub fn wheelset_diagram_start() -> Result<DiagramStart, String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/hunting-wheelset.toml");
    let file = HuntingVehicle::from_file(&path).map_err(|e| e.to_string())?;
    let model = NonlinearVehicle::new(&file.vehicle, file.nonlinear.nonlinearity).map_err(|e| e.to_string())?;
    let (vc, omega) =
        linear_critical_speed(&model, 1.0, 1000.0).map_err(|e| e.to_string())?.ok_or("no linear critical speed")?;
    let (low, high) = (0.5 * vc, 1.3 * vc);
    let settle = RampSettings {
        start_speed: high,
        end_speed: low,
        rate: 1.0,
        initial_amplitude: 0.006,
        settle_time: 40.0 * 2.0 * std::f64::consts::PI / omega,
        reference_axle: 0,
        integrator: numeric::Dopri5Options { rtol: 1e-8, atol: 1e-11, ..Default::default() },
        history_stride: 1000,
        stop_when_decayed: true,
    };
    let settled = ramp_down(&model, &settle)?;
    let shooting = shooting_options();
    let period = settled.settled_period.ok_or("the settled motion has no period")?;
    let top = shoot_cycle(&model, &settled.settled_state, period, high, 0, &shooting)?;
    let settings = BranchSettings {
        speed_range: (vc, high),
        max_speed_step: (high - vc) / DIAGRAM_POINTS as f64,
        min_state_amplitude: 0.0,
        state_scale: top.orbit.initial_state.amax(),
        period_scale: top.period,
        max_points: DIAGRAM_POINTS,
        reference_axle: 0,
        shooting,
    };
    Ok(DiagramStart { model, top, settings })
}
