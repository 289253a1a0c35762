//! Speed targets of the analysis: the paper's wheelset, warm, under 50 ms; a 1,000-point sweep under
//! 1 s (issue 6); one bogie vehicle from its eigenvalues (critical speed, modes, no sensitivities, no
//! exact check) under 5 ms (issue 9).
//!
//! Run briefly: `cargo bench -p analysis --bench analysis -- --warm-up-time 1 --measurement-time 2`.

use analysis::{Analyzer, AssemblyAnalyzer};
use criterion::{Criterion, criterion_main};
use raildyn::Vehicle;
use raildyn::vehicle::VehicleSpec;
use std::path::Path;
fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn bench(c: &mut Criterion) {
    let spec = VehicleSpec::from_file(root().join("vehicles/wickens-wheelset.toml")).expect("paper wheelset");
    let analyzer = Analyzer::new(spec.model()).expect("derives");
    c.bench_function("analysis of the paper's wheelset (warm, with sensitivities)", |b| {
        b.iter(|| analyzer.analyze(&spec, &analysis::Options::default()).expect("analysis"))
    });
    let specs: Vec<VehicleSpec> = (0..1000)
        .map(|i| {
            let mut t: toml::Table = spec.to_toml_string().parse().expect("toml");
            t.insert("k_lateral".into(), toml::Value::Float(2000.0 + 20.0 * i as f64));
            VehicleSpec::from_toml_str(&t.to_string(), "sweep").expect("valid")
        })
        .collect();
    let quick = analysis::Options { sensitivities: false, modes: false, ..analysis::Options::default() };
    c.bench_function("1,000-point sweep of k_lateral (no sensitivities)", |b| {
        b.iter(|| {
            specs.iter().filter_map(|s| analyzer.analyze(s, &quick).expect("analysis").critical_speed).sum::<f64>()
        })
    });
    let coach = Vehicle::from_file(root().join("vehicles/passenger-coach.toml")).expect("example coach");
    let assembly = AssemblyAnalyzer::new(coach.kind()).expect("derives");
    let eigen_only = analysis::Options { sensitivities: false, ..analysis::Options::default() };
    c.bench_function("analysis of one bogie vehicle (eigenvalues, modes, no sensitivities)", |b| {
        b.iter(|| assembly.analyze_eigenvalues(&coach, &eigen_only).expect("analysis").critical_speed_eigen)
    });
    // As `--sweep` runs its points (on all cores), each analysis solving on all cores inside: rayon's
    // work stealing nests them; this shows what the nesting costs against the single analysis.
    let coaches: Vec<Vehicle> = (0..8)
        .map(|i| {
            let text = std::fs::read_to_string(root().join("vehicles/passenger-coach.toml")).expect("coach file");
            let text = text.replace("reference_speed = 30.0", &format!("reference_speed = {}", 30.0 + i as f64));
            Vehicle::from_toml_str(&text, "sweep point").expect("valid")
        })
        .collect();
    c.bench_function("8 bogie vehicles in parallel, as --sweep runs them (eigenvalues, modes)", |b| {
        b.iter(|| {
            use rayon::prelude::*;
            coaches
                .par_iter()
                .map(|v| assembly.analyze_eigenvalues(v, &eigen_only).expect("analysis").critical_speed_eigen)
                .collect::<Vec<_>>()
        })
    });
}

/// Private so that the function `criterion_group!` generates needs no docs.
mod group {
    use std::time::Duration;
    criterion::criterion_group! {
        name = benches;
        config = criterion::Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
        targets = super::bench
    }
}
criterion_main!(group::benches);
