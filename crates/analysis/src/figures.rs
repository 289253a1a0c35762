//! The analysis figures, the same for every model kind: real parts of the roots and the root locus
//! against speed, and every mode's frequency and damping ratio against speed, as SVG (drawn with
//! `charts`).

use crate::results::Analysis;
use charts::{Chart, Series, VLine, render_svg};
use numeric::SpeedDependentSystem;

/// Number of speeds of the root-locus figures.
const LOCUS_SPEEDS: usize = 200;

/// The figures of analysis `a` of `system` as `(file name, SVG)`: `real-parts.svg`, `root-locus.svg`,
/// and, when the modes were computed, `mode-frequencies.svg` and `mode-damping.svg`.
pub(crate) fn figures(
    system: &impl SpeedDependentSystem,
    a: &Analysis,
    unit: &str,
) -> Result<Vec<(String, String)>, String> {
    // The root-locus figures cover up to three times the critical speed (or the scan limit if lower).
    let top = a.trusted_critical_speed.map_or(a.speed_limit, |vc| a.speed_limit.min(3.0 * vc));
    let speeds: Vec<f64> = (1..=LOCUS_SPEEDS).map(|i| top / LOCUS_SPEEDS as f64 * i as f64).collect();
    if speeds.iter().any(|v| !v.is_finite()) {
        return Err("the speed range of the figures is not finite (is --max-speed too large?)".into());
    }
    let locus = numeric::root_locus(
        |v| {
            let a = system.state_matrix(v);
            if a.iter().all(|x| x.is_finite()) {
                Ok(a)
            } else {
                Err(numeric::NumericError::NonFinite { what: "state matrix" })
            }
        },
        &speeds,
    )
    .map_err(|e| e.to_string())?;
    let mut real = Chart::new("Real parts of the roots against speed", format!("speed ({unit})"), "real part (1/s)")
        .with_zero_lines(true);
    let mut loc =
        Chart::new("Root locus as speed rises", "real part (1/s)", "imaginary part (rad/s)").with_zero_lines(true);
    // Show the two least-damped branches (largest real part at the top speed).
    let mut order: Vec<usize> = (0..locus.branches.len()).collect();
    order.sort_by(|&i, &j| {
        let last = |k: usize| locus.branches[k].last().map_or(f64::NEG_INFINITY, |x| x.1.re);
        last(j).total_cmp(&last(i))
    });
    for &k in order.iter().take(2) {
        let branch = &locus.branches[k];
        real =
            real.with_series(Series::line(format!("root {}", k + 1), branch.iter().map(|(v, z)| (*v, z.re)).collect()));
        loc = loc
            .with_series(Series::line(format!("root {}", k + 1), branch.iter().map(|(_, z)| (z.re, z.im)).collect()));
    }
    if let Some(vc) = a.trusted_critical_speed {
        real = real.with_vline(VLine::new(vc, "critical speed"));
    }
    let svg = |c: &Chart| render_svg(c).map_err(|e| e.to_string());
    let mut out = vec![("real-parts.svg".to_owned(), svg(&real)?), ("root-locus.svg".to_owned(), svg(&loc)?)];
    for (name, chart) in mode_charts(a, unit) {
        out.push((name, svg(&chart)?));
    }
    Ok(out)
}

/// `mode-frequencies.svg` (every mode's `|Im λ|/2π`, Hz) and `mode-damping.svg` (its damping ratio,
/// with the `--min-damping` speed marked) over the modal speeds, one series per mode in mode order;
/// none when the modes were not computed, and no damping figure when no damping ratio is resolved.
fn mode_charts(a: &Analysis, unit: &str) -> Vec<(String, Chart)> {
    if a.modes.is_empty() {
        return Vec::new();
    }
    let mut freq = Chart::new("Mode frequencies against speed", format!("speed ({unit})"), "frequency (Hz)");
    let mut damp = Chart::new("Mode damping ratios against speed", format!("speed ({unit})"), "damping ratio")
        .with_zero_lines(true);
    for m in &a.modes {
        let f: Vec<(f64, f64)> = a.modal_speeds.iter().zip(&m.frequency_hz).map(|(v, f)| (*v, *f)).collect();
        let d: Vec<(f64, f64)> =
            a.modal_speeds.iter().zip(&m.damping_ratio).map(|(v, d)| d.map_or(Series::BREAK, |d| (*v, d))).collect();
        freq = freq.with_series(Series::line(format!("mode {}", m.mode), f));
        damp = damp.with_series(Series::line(format!("mode {}", m.mode), d));
    }
    if let Some(v) = a.min_damping_speed {
        damp = damp.with_vline(VLine::new(v, format!("ζ < {}", sigfig::sig(a.min_damping_threshold, 3))));
    }
    let mut out = vec![("mode-frequencies.svg".to_owned(), freq)];
    // No damping ratio is resolved where every root is at the rounding level of its matrix.
    if has_damping_ratios(a) {
        out.push(("mode-damping.svg".to_owned(), damp));
    }
    out
}

/// True when some mode has a damping ratio at some speed.
pub(crate) fn has_damping_ratios(a: &Analysis) -> bool {
    a.modes.iter().any(|m| m.damping_ratio.iter().any(Option::is_some))
}
