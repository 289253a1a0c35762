//! Modes against speed for any model kind: the modal sweep of a [`SpeedDependentSystem`], mode
//! numbers (a complex pair once), the least damping ratio and the speed at which it falls below the
//! `--min-damping` threshold, and the critical mode's body shares.

use crate::results::{CriticalMode, ModeTrack};
use numeric::{Complex64, SpeedDependentSystem};

/// What the modal part of an analysis finds.
#[derive(Default)]
pub(crate) struct ModalResults {
    pub speeds: Vec<f64>,
    pub modes: Vec<ModeTrack>,
    /// Least damping ratio, its speed and its mode.
    pub minimum: Option<(f64, f64, usize)>,
    /// Speed at which a damping ratio first falls below the threshold, the mode, and whether it is
    /// below it already at the first speed.
    pub threshold: Option<(f64, usize, bool)>,
}

/// Mode numbers for the branches of a modal sweep: a branch that mirrors another (complex conjugate at
/// every speed) shares its number; `false` in the result marks the mirror that is not listed.
fn mode_numbers(branches: &[Vec<numeric::ModalPoint>]) -> Vec<(usize, bool)> {
    let mut out: Vec<(usize, bool)> = Vec::with_capacity(branches.len());
    let mut next = 1;
    for (b, branch) in branches.iter().enumerate() {
        let mirror_of = (0..b).find(|&c| {
            branches[c].iter().zip(branch).all(|(x, y)| {
                (x.eigenvalue - y.eigenvalue.conj()).norm() <= 1e-9 * (1.0 + x.eigenvalue.norm())
                    && x.eigenvalue.im.abs() > 0.0
            })
        });
        match mirror_of {
            Some(c) => out.push((out[c].0, false)),
            None => {
                out.push((next, true));
                next += 1;
            }
        }
    }
    out
}

/// The modal sweep of `system` at `count` equal steps up to `top`, with the least damping and the
/// threshold speed.
pub(crate) fn modal_results(
    system: &(impl SpeedDependentSystem + Sync),
    top: f64,
    count: usize,
    threshold: f64,
) -> Result<ModalResults, String> {
    let speeds: Vec<f64> = (1..=count).map(|i| top * i as f64 / count as f64).collect();
    if speeds.iter().any(|v| !v.is_finite()) || top.is_nan() || top <= 0.0 {
        return Err("the speed range of the modal analysis is not finite (is --max-speed too large?)".into());
    }
    let sweep = numeric::modal_sweep(system, &speeds).map_err(|e| format!("modal analysis: {e}"))?;
    let numbers = mode_numbers(&sweep.branches);
    let modes: Vec<ModeTrack> = sweep
        .branches
        .iter()
        .zip(&numbers)
        .filter(|(_, (_, listed))| *listed)
        .map(|(branch, (mode, _))| ModeTrack {
            mode: *mode,
            frequency_hz: branch.iter().map(|p| p.frequency).collect(),
            damping_ratio: branch.iter().map(|p| p.damping_ratio).collect(),
        })
        .collect();
    let minimum = sweep
        .minimum_damping(system)
        .map_err(|e| format!("modal analysis: {e}"))?
        .map(|m| (m.damping_ratio, m.speed, numbers[m.branch].0));
    let threshold = sweep
        .threshold_speed(system, threshold)
        .map_err(|e| format!("modal analysis: {e}"))?
        .map(|t| (t.speed, numbers[t.branch].0, t.below_from_start));
    Ok(ModalResults { speeds, modes, minimum, threshold })
}

/// The shares of every body in the mode of `eigenvalue` at `speed`, named by `name(main body)`.
pub(crate) fn critical_mode(
    system: &(impl SpeedDependentSystem + Sync),
    speed: f64,
    eigenvalue: Complex64,
    name: impl Fn(&str) -> String,
) -> Result<CriticalMode, String> {
    let shares = numeric::body_shares(system, speed, eigenvalue).map_err(|e| format!("critical mode shape: {e}"))?;
    let main = shares.iter().max_by(|x, y| x.1.total_cmp(&y.1)).map(|x| x.0.clone()).unwrap_or_default();
    Ok(CriticalMode { name: name(&main), shares: shares.into_iter().collect() })
}
