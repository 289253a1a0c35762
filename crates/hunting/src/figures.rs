//! The study's figures, described as [`charts::Chart`]s: the bifurcation diagram (stable and
//! unstable branches, their folds and grazings, the Hopf points beyond the first, the ramp-down's
//! peaks), the ramp-down's time history and the phase
//! portrait of the large-amplitude cycle. Lengths and speeds in the file's units.

use charts::{Chart, Marker, Series, SeriesStyle, VLine};

use crate::study::HuntingStudy;

/// Splits `(speed, amplitude, stable)` points into runs of one stability; a point of no
/// stability (`None`, a fold) ends one run and begins the next.
fn runs(points: &[(f64, f64, Option<bool>)], stable: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for &(v, a, s) in points {
        if s.is_none_or(|s| s == stable) {
            if !open {
                out.push(Vec::new());
                open = true;
            }
            out.last_mut().expect("a run is open").push((v, a));
        } else {
            open = false;
        }
    }
    out
}

/// The bifurcation diagram.
pub fn bifurcation_diagram(study: &HuntingStudy, length: &str, speed: &str) -> Chart {
    let mut stable = Vec::new();
    let mut unstable = Vec::new();
    for branch in &study.branches {
        // In the order followed (arclength), so that a branch turns round its folds, which
        // join the stable and the unstable runs.
        let mut points = Vec::new();
        for (i, p) in branch.points.iter().enumerate() {
            points.push((p.speed, p.amplitude, Some(p.stable)));
            for fold in branch.folds.iter().filter(|f| f.after == i) {
                points.push((fold.point.speed, fold.point.amplitude, None));
            }
        }
        stable.extend(runs(&points, true));
        unstable.extend(runs(&points, false));
    }
    let mut chart = Chart::new(
        "Hunting cycles against speed",
        format!("speed V ({speed})"),
        format!("amplitude of the leading wheelset's lateral displacement ({length})"),
    )
    .with_series(Series::from_segments("stable cycles", SeriesStyle::LineWithPoints, stable))
    .with_series(Series::from_segments("unstable cycles", SeriesStyle::LineWithPoints, unstable));
    if let Some(ramp) = study.ramps.first() {
        chart = chart.with_series(Series::points(
            format!("ramp-down peaks ({} {speed} per s)", sigfig::sig(ramp.ramp.settings.rate, 3)),
            ramp.ramp.peaks.iter().map(|&(v, a)| (v, a)).collect(),
        ));
    }
    chart =
        chart.with_series(Series::line("equilibrium", vec![(study.speed_range.0, 0.0), (study.speed_range.1, 0.0)]));
    chart = chart.with_vline(VLine::new(study.linear_critical_speed, "linear critical speed"));
    for fold in study.branches.iter().flat_map(|b| &b.folds) {
        let label = format!("fold of cycles at {} {speed}", sigfig::sig(fold.point.speed, 5));
        chart = chart.with_marker(Marker::new(label, fold.point.speed, fold.point.amplitude));
    }
    // A symmetric cycle touches both flanges at once: one marker per grazing cycle.
    let mut grazed: Vec<(f64, f64, &str)> = Vec::new();
    for g in study.branches.iter().flat_map(|b| &b.grazings) {
        if !grazed.iter().any(|&(v, _, w)| v == g.point.speed && w == g.wheelset) {
            grazed.push((g.point.speed, g.point.amplitude, &g.wheelset));
        }
    }
    for (v, a, wheelset) in grazed {
        let label = format!("grazing ({wheelset}) at {} {speed}", sigfig::sig(v, 5));
        chart = chart.with_marker(Marker::new(label, v, a));
    }
    for mode in study.linear_hopf.iter().skip(1) {
        let label = format!("Hopf point of the {} Hz mode", sigfig::sig(mode.frequency_hz(), 4));
        chart = chart.with_marker(Marker::new(label, mode.speed, 0.0));
    }
    if let Ok(nc) = &study.nonlinear_critical
        && nc.fold.is_none()
    {
        chart = chart.with_marker(Marker::new("nonlinear critical speed", nc.speed, 0.0));
    }
    chart.with_x_range(study.speed_range.0, study.speed_range.1)
}

/// The time history of the first ramp-down.
pub fn ramp_history(study: &HuntingStudy, length: &str, speed: &str) -> Option<Chart> {
    let ramp = &study.ramps.first()?.ramp;
    let points: Vec<(f64, f64)> = ramp.history.iter().map(|&(t, _, y)| (t, y)).collect();
    let mut chart = Chart::new(
        format!(
            "Ramp-down at {} {speed} per s from {} {speed}",
            sigfig::sig(ramp.settings.rate, 3),
            sigfig::sig(ramp.settings.start_speed, 4)
        ),
        "time t (s)",
        format!("leading wheelset lateral displacement ({length})"),
    )
    .with_series(Series::line("y + aψ", points))
    .with_zero_lines(true);
    let time_at = |v: f64| (ramp.settings.start_speed - v) / ramp.settings.rate;
    chart = chart.with_vline(VLine::new(time_at(study.linear_critical_speed), "V = linear critical speed"));
    if let Some(d) = ramp.decay_speed {
        chart = chart.with_vline(VLine::new(time_at(d), format!("decayed at {} {speed}", sigfig::sig(d, 4))));
    }
    Some(chart)
}

/// The phase portrait of the large-amplitude cycle at the top speed.
pub fn phase_portrait(study: &HuntingStudy, length: &str, speed: &str) -> Chart {
    Chart::new(
        format!("Hunting cycle at {} {speed}", sigfig::sig(study.top_cycle.speed, 4)),
        format!("lateral displacement y + aψ ({length})"),
        format!("lateral velocity ({length}/s)"),
    )
    .with_series(Series::line("leading wheelset", study.phase_portrait.clone()))
    .with_zero_lines(true)
}
