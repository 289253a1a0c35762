//! The numbers the analysis reports for the assembled example vehicles (`vehicles/*.toml` of the
//! kinds flexible bogie, two-axle vehicle, bogie vehicle), each recomputed here by another route:
//!
//! * the critical frequency is `|Im λ|/2π` of the least stable eigenvalue of the state matrix at the
//!   exact critical speed (eigenvalues by nalgebra's Schur decomposition, not the analysis' scan);
//! * at the reported `--min-damping` speed the least damping ratio `−Re λ/|λ|` of that matrix equals
//!   the threshold, and it is above the threshold on a fine grid of lower speeds; the reported least
//!   damping ratio is the least on that grid;
//! * the sensitivities (eigenvalue derivatives) equal central differences of the critical speed
//!   exact in speed (flexible bogie, two-axle vehicle) or of an eigenvalue scan (bogie vehicle);
//! * the mode figures draw, point by point, the modal data (pixel positions from the figure's own
//!   tick labels).

use analysis::{Analysis, AssemblyAnalyzer, Options};
use numeric::{DMatrix, SpeedDependentSystem};
use raildyn::system::{VehicleSystem, critical_speed_from_eigenvalues};
use raildyn::{Vehicle, exact_critical_speed};
use std::path::PathBuf;
use std::sync::OnceLock;

fn vehicles_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../vehicles")
}

struct Example {
    file: String,
    vehicle: Vehicle,
    analyzer: AssemblyAnalyzer,
    analysis: Analysis,
}

/// Every assembled example vehicle, analysed once with the default options.
fn examples() -> &'static [Example] {
    static EXAMPLES: OnceLock<Vec<Example>> = OnceLock::new();
    EXAMPLES.get_or_init(|| {
        let mut files: Vec<PathBuf> = std::fs::read_dir(vehicles_dir())
            .expect("vehicles/")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        let examples: Vec<Example> = files
            .into_iter()
            .filter_map(|path| {
                let vehicle = Vehicle::from_file(&path).expect("example file");
                let Vehicle::Assembly(_) = &vehicle else { return None };
                let analyzer = AssemblyAnalyzer::new(vehicle.kind()).expect("derives");
                let analysis = analyzer.analyze(&vehicle, &Options::default()).expect("analysis");
                Some(Example { file: path.display().to_string(), vehicle, analyzer, analysis })
            })
            .collect();
        assert!(examples.len() >= 3, "the three assembled kinds have examples");
        examples
    })
}

fn eigenvalues(system: &VehicleSystem, speed: f64) -> Vec<numeric::Complex64> {
    let a: DMatrix<f64> = system.state_matrix(speed);
    a.complex_eigenvalues().iter().copied().collect()
}

/// The least damping ratio `−Re λ/|λ|` at `speed` over the roots resolved above rounding level.
fn least_damping_ratio(system: &VehicleSystem, speed: f64) -> f64 {
    let a = system.state_matrix(speed);
    let scale = a.norm();
    eigenvalues(system, speed)
        .into_iter()
        .filter(|z| z.norm() > 64.0 * f64::EPSILON * scale)
        .map(|z| -z.re / z.norm())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_critical_frequency_is_the_least_stable_eigenvalue_at_the_exact_critical_speed() {
    for e in examples() {
        let system = VehicleSystem::from_vehicle(&e.vehicle).expect("system");
        let vc = e.analysis.critical_speed.expect("every example hunts");
        let least = eigenvalues(&system, vc).into_iter().max_by(|x, y| x.re.total_cmp(&y.re)).expect("roots");
        assert!(least.re.abs() <= 1e-9 * least.norm(), "{}: Re λ = {} at the critical speed", e.file, least.re);
        let expected = least.im.abs() / std::f64::consts::TAU;
        let reported = e.analysis.critical_frequency_hz.expect("a frequency");
        assert!(
            ((reported - expected) / expected).abs() <= 1e-9,
            "{}: {reported} Hz, eigenvalue {expected} Hz",
            e.file
        );
    }
}

#[test]
fn the_threshold_speed_is_where_the_least_damping_ratio_reaches_the_threshold() {
    for e in examples() {
        let a = &e.analysis;
        let system = VehicleSystem::from_vehicle(&e.vehicle).expect("system");
        let threshold = a.min_damping_threshold;
        let first = a.modal_speeds[0];
        let speed = a.min_damping_speed.expect("every example falls below 5 % before it hunts");
        if a.below_threshold_from_start {
            assert_eq!(speed, first, "{}", e.file);
            assert!(least_damping_ratio(&system, first) < threshold, "{}", e.file);
        } else {
            let at = least_damping_ratio(&system, speed);
            assert!((at - threshold).abs() <= 1e-8, "{}: ζ = {at} at the threshold speed {speed}", e.file);
            // It is the first: above the threshold on a fine grid below it.
            for i in 0..400 {
                let v = first + (speed * (1.0 - 1e-6) - first) * i as f64 / 399.0;
                let z = least_damping_ratio(&system, v);
                assert!(z > threshold, "{}: ζ = {z} < {threshold} already at {v}, below {speed}", e.file);
            }
        }
        // The least damping ratio reported is the least over the modal speeds.
        let (least, at) = (a.minimum_damping_ratio.expect("least"), a.minimum_damping_speed.expect("where"));
        assert!((least_damping_ratio(&system, at) - least).abs() <= 1e-9, "{}: least ζ {least} at {at}", e.file);
        let top = *a.modal_speeds.last().expect("speeds");
        for i in 0..400 {
            let v = first + (top - first) * i as f64 / 399.0;
            assert!(least_damping_ratio(&system, v) >= least - 1e-9, "{}: ζ below the least at {v}", e.file);
        }
    }
}

/// The examples are below 5 % from the lowest speed (their body modes are lightly damped), so the
/// threshold is also set where a crossing must exist: half the least damping ratio at the lowest
/// modal speed (it falls to 0 at the critical speed), and 0 itself, whose speed is the critical speed.
#[test]
fn thresholds_between_the_lowest_speed_and_the_critical_speed() {
    for e in examples() {
        let system = VehicleSystem::from_vehicle(&e.vehicle).expect("system");
        let first = e.analysis.modal_speeds[0];
        let vc = e.analysis.critical_speed.expect("hunts");
        let half = 0.5 * least_damping_ratio(&system, first);
        assert!(half > 0.0, "{}: stable at the lowest modal speed", e.file);
        for threshold in [half, 0.0] {
            let options = Options { sensitivities: false, min_damping: threshold, ..Options::default() };
            let a = e.analyzer.analyze(&e.vehicle, &options).expect("analysis");
            assert!(!a.below_threshold_from_start, "{}", e.file);
            let speed = a.min_damping_speed.expect("a crossing");
            let at = least_damping_ratio(&system, speed);
            assert!(
                (at - threshold).abs() <= 1e-8,
                "{}: ζ = {at} at the speed {speed} of threshold {threshold}",
                e.file
            );
            for i in 0..400 {
                let v = first + (speed * (1.0 - 1e-6) - first) * i as f64 / 399.0;
                let z = least_damping_ratio(&system, v);
                assert!(z > threshold, "{}: ζ = {z} < {threshold} already at {v}, below {speed}", e.file);
            }
            if threshold == 0.0 {
                assert!(((speed - vc) / vc).abs() <= 1e-9, "{}: ζ = 0 at {speed}, critical speed {vc}", e.file);
            }
        }
    }
}

/// `table.key` of a nested vehicle file set to `value`.
fn with_value(vehicle: &Vehicle, key: &str, value: f64) -> Vehicle {
    let Vehicle::Assembly(spec) = vehicle else { panic!("an assembly") };
    let mut t: toml::Table = spec.to_toml_string().parse().expect("toml");
    let (table, name) = key.split_once('.').expect("table.key");
    t.get_mut(table).and_then(|x| x.as_table_mut()).expect("table").insert(name.into(), toml::Value::Float(value));
    Vehicle::from_toml_str(&t.to_string(), key).expect("valid")
}

#[test]
fn sensitivities_match_central_differences_of_the_critical_speed() {
    let h = 1e-5;
    for e in examples() {
        let Vehicle::Assembly(spec) = &e.vehicle else { unreachable!() };
        let a = &e.analysis;
        let vc = a.critical_speed.expect("hunts");
        // Every finite value of the file is listed; the reference speed is not.
        let finite: Vec<String> =
            spec.keyed_values().into_iter().filter(|(_, _, v)| v.is_finite()).map(|(k, _, _)| k).collect();
        assert_eq!(a.sensitivities.keys().cloned().collect::<Vec<_>>(), {
            let mut k = finite.clone();
            k.sort();
            k
        });
        let bogie_vehicle = e.vehicle.kind() == raildyn::VehicleKind::BogieVehicle;
        for (key, s) in &a.sensitivities {
            let value = spec.keyed_values().into_iter().find(|(k, _, _)| k == key).expect("a key").2;
            if value == 0.0 {
                // A value of zero has no relative change: exactly +0, not ±1e-16.
                assert_eq!(s.to_bits(), 0, "{}: {key} = 0 gives S = {s}", e.file);
                continue;
            }
            let speed = |factor: f64| -> f64 {
                let varied = with_value(&e.vehicle, key, value * factor);
                if bogie_vehicle {
                    // The exact route takes seconds per vehicle here; the eigenvalue scan is independent of
                    // the analysis' eigenvalue derivatives too.
                    let system = VehicleSystem::from_vehicle(&varied).expect("system");
                    critical_speed_from_eigenvalues(&system, 0.5 * vc, 2.0 * vc)
                        .expect("scan")
                        .expect("hunts")
                        .parameter
                } else {
                    exact_critical_speed(&varied).expect("exact").expect("hunts").speed
                }
            };
            let fd = (speed(1.0 + h) - speed(1.0 - h)) / (2.0 * h * vc);
            assert!((s - fd).abs() <= 1e-5 * s.abs().max(1e-2), "{}: S({key}) = {s}, differences {fd}", e.file);
            let reported_fd =
                a.sensitivities_fd.get(key).unwrap_or_else(|| panic!("{}: {key} checked by differences", e.file));
            // The reported check is a coarser difference (step 1e-4, crossings found to rounding level).
            assert!((s - reported_fd).abs() <= 1e-4 * s.abs().max(1e-2), "{}: {key}: {s} vs {reported_fd}", e.file);
        }
    }
}

/// `(value, pixel)` of every tick of one axis: a tick label followed by its 5-pixel tick mark,
/// vertical below the x axis (`horizontal = false`) or horizontal left of the y axis.
fn ticks(svg: &str, x_axis: bool) -> Vec<(f64, f64)> {
    let lines: Vec<&str> = svg.lines().collect();
    let mut out = Vec::new();
    for w in lines.windows(4) {
        if !w[0].starts_with("<text") || w[2] != "</text>" || !w[3].starts_with("<polyline") {
            continue;
        }
        let Ok(value) = w[1].trim().parse::<f64>() else { continue };
        let points = vertices(w[3]);
        if points.len() != 2 {
            continue;
        }
        let ((x0, y0), (x1, y1)) = (points[0], points[1]);
        if x_axis && x0 == x1 && y1 - y0 == 5.0 {
            out.push((value, x0));
        } else if !x_axis && y0 == y1 && x1 - x0 == 5.0 {
            out.push((value, y0));
        }
    }
    out
}

fn vertices(line: &str) -> Vec<(f64, f64)> {
    let Some(start) = line.find("points=\"").map(|i| i + 8) else { return Vec::new() };
    let end = start + line[start..].find('"').unwrap_or(0);
    line[start..end]
        .split_whitespace()
        .filter_map(|pair| {
            let (x, y) = pair.split_once(',')?;
            Some((x.parse().ok()?, y.parse().ok()?))
        })
        .collect()
}

/// The affine map value → pixel through the ticks (least squares), checked to fit them to a pixel.
fn axis_map(ticks: &[(f64, f64)]) -> impl Fn(f64) -> f64 + use<> {
    assert!(ticks.len() >= 2, "an axis has at least two ticks: {ticks:?}");
    let n = ticks.len() as f64;
    let (mx, my) = (ticks.iter().map(|t| t.0).sum::<f64>() / n, ticks.iter().map(|t| t.1).sum::<f64>() / n);
    let slope = ticks.iter().map(|t| (t.0 - mx) * (t.1 - my)).sum::<f64>()
        / ticks.iter().map(|t| (t.0 - mx).powi(2)).sum::<f64>();
    for t in ticks {
        assert!((my + slope * (t.0 - mx) - t.1).abs() <= 1.0, "ticks not on a linear axis: {ticks:?}");
    }
    move |v| my + slope * (v - mx)
}

/// Every data line of a chart (series-coloured polylines of more than the legend sample's two
/// points), in document order, i.e. series order.
fn data_lines(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.lines()
        .filter(|l| {
            l.starts_with("<polyline") && !l.contains("stroke=\"#000000\"") && !l.contains("stroke=\"#555555\"")
        })
        .map(vertices)
        .filter(|v| v.len() > 2)
        .collect()
}

/// Checks that `svg` draws `series` (each a list of segments, a segment a list of points): one
/// polyline per segment of more than two points, in order, every vertex where the figure's own tick
/// labels put the data point, within the 2.5 px that pixel snapping allows.
fn draws(name: &str, svg: &str, series: &[Vec<Vec<(f64, f64)>>]) {
    let (x, y) = (axis_map(&ticks(svg, true)), axis_map(&ticks(svg, false)));
    let expected: Vec<&Vec<(f64, f64)>> = series.iter().flatten().filter(|s| s.len() > 2).collect();
    let drawn = data_lines(svg);
    assert_eq!(drawn.len(), expected.len(), "{name}: one polyline per mode (segment)");
    for (k, (line, data)) in drawn.iter().zip(&expected).enumerate() {
        assert_eq!(line.len(), data.len(), "{name}: line {k} has one vertex per speed");
        for ((px, py), (v, f)) in line.iter().zip(data.iter()) {
            assert!(
                (px - x(*v)).abs() <= 2.5 && (py - y(*f)).abs() <= 2.5,
                "{name}: line {k}: ({v}, {f}) drawn at ({px}, {py}), expected ({:.1}, {:.1})",
                x(*v),
                y(*f)
            );
        }
    }
}

#[test]
fn the_mode_figures_draw_every_mode_against_speed() {
    for e in examples() {
        let a = &e.analysis;
        let figures = e.analyzer.figures(&e.vehicle, a).expect("figures");
        let svg = |name: &str| &figures.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name}")).1;
        let frequencies: Vec<Vec<Vec<(f64, f64)>>> = a
            .modes
            .iter()
            .map(|m| vec![a.modal_speeds.iter().copied().zip(m.frequency_hz.iter().copied()).collect()])
            .collect();
        draws(&format!("{}: mode-frequencies.svg", e.file), svg("mode-frequencies.svg"), &frequencies);
        let damping: Vec<Vec<Vec<(f64, f64)>>> = a
            .modes
            .iter()
            .map(|m| {
                let mut segments = vec![Vec::new()];
                for (v, z) in a.modal_speeds.iter().zip(&m.damping_ratio) {
                    match z {
                        Some(z) => segments.last_mut().expect("one").push((*v, *z)),
                        None => segments.push(Vec::new()),
                    }
                }
                segments
            })
            .collect();
        draws(&format!("{}: mode-damping.svg", e.file), svg("mode-damping.svg"), &damping);
        for name in ["real-parts.svg", "root-locus.svg"] {
            assert!(svg(name).trim_end().ends_with("</svg>"));
        }
    }
}

/// The eigenvalue-only analysis (`analyze_eigenvalues`, no exact check) finds the exact critical speed
/// of every example to the agreement tolerance, with the same frequency, critical mode and modes as
/// the full analysis (which it shares its code with beyond the critical speed).
#[test]
fn the_eigenvalue_only_analysis_agrees_with_the_exact_critical_speed() {
    for e in examples() {
        let options = Options { sensitivities: false, ..Options::default() };
        let quick = e.analyzer.analyze_eigenvalues(&e.vehicle, &options).expect("analysis");
        let exact = e.analysis.critical_speed.expect("every example hunts");
        let eigen = quick.critical_speed_eigen.expect("the scan finds it");
        assert!(
            ((eigen - exact) / exact).abs() <= analysis::CRITICAL_SPEED_AGREEMENT,
            "{}: {eigen} vs {exact}",
            e.file
        );
        assert_eq!(quick.critical_speed, None, "{}: the exact value was not computed", e.file);
        assert_eq!(quick.trusted_critical_speed, Some(eigen), "{}", e.file);
        assert_eq!(quick.trusted_method.as_deref(), Some("eigenvalues"), "{}", e.file);
        assert_eq!(quick.critical_frequency_hz, e.analysis.critical_frequency_hz, "{}", e.file);
        assert_eq!(
            quick.critical_mode.as_ref().map(|m| &m.name),
            e.analysis.critical_mode.as_ref().map(|m| &m.name),
            "{}",
            e.file
        );
        // The default upper speed of both is 100 × V0 here (above twice the critical speed).
        assert_eq!(quick.speed_limit, e.analysis.speed_limit, "{}", e.file);
        let relative = (quick.modal_speeds[0] - e.analysis.modal_speeds[0]).abs() / e.analysis.modal_speeds[0];
        assert!(relative <= 1e-9, "{}: the modal speeds follow the critical speed", e.file);
        assert_eq!(quick.modes.len(), e.analysis.modes.len(), "{}", e.file);
        assert!(quick.sensitivities.is_empty());
    }
}
