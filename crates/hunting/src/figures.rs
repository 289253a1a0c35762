//! The study's figures, described as [`charts::Chart`]s: the bifurcation diagram (stable and
//! unstable branches, the ramp-down's peaks), the ramp-down's time history and the phase
//! portrait of the large-amplitude cycle. Lengths and speeds in the file's units.

use charts::{Chart, Marker, Series, SeriesStyle, VLine};

use crate::study::HuntingStudy;

/// Splits `(speed, amplitude, stable)` points into runs of one stability.
fn runs(points: &[(f64, f64, bool)], stable: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for &(v, a, s) in points {
        if s == stable {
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
        let mut points: Vec<(f64, f64, bool)> =
            branch.points.iter().map(|p| (p.speed, p.amplitude, p.stable)).collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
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
    if let Ok(nc) = &study.nonlinear_critical {
        let amplitude = study.branches[0]
            .points
            .iter()
            .min_by(|a, b| (a.speed - nc.speed).abs().total_cmp(&(b.speed - nc.speed).abs()))
            .map_or(0.0, |p| if p.speed == nc.speed { p.amplitude } else { 0.0 });
        chart = chart.with_marker(Marker::new("nonlinear critical speed", nc.speed, amplitude));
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
