//! The work of the bogie vehicle's eigenvalue analysis (the criterion bench "analysis of one bogie
//! vehicle" in `analysis.rs`), for counting rather than timing on a shared machine: runs
//! `AssemblyAnalyzer::analyze_eigenvalues` on `vehicles/passenger-coach.toml` once to warm up, then
//! `RUNS` times (default 10), and prints the eigenvalue solves per analysis. Instructions per analysis
//! are the difference of two callgrind runs divided by the difference of their `RUNS`:
//!
//! ```sh
//! cargo bench -p analysis --bench work --no-run
//! RAYON_NUM_THREADS=1 RUNS=0 valgrind --tool=callgrind target/release/deps/work-<hash>
//! RAYON_NUM_THREADS=1 RUNS=10 valgrind --tool=callgrind target/release/deps/work-<hash>
//! ```
//!
//! `VEHICLE=vehicles/freight-wagon.toml` analyses another vehicle file (relative to the workspace);
//! `ANALYSIS_DEBUG=out.txt` writes the first analysis there as `{:?}` (every float's shortest
//! round-trip digits), to compare two builds bit for bit.

use analysis::{AssemblyAnalyzer, Options};
use raildyn::Vehicle;
use std::hint::black_box;
use std::path::Path;

fn main() {
    let runs: usize = std::env::var("RUNS").ok().and_then(|r| r.parse().ok()).unwrap_or(10);
    let vehicle = std::env::var("VEHICLE").unwrap_or_else(|_| "vehicles/passenger-coach.toml".to_owned());
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(vehicle);
    let coach = Vehicle::from_file(&file).expect("example coach");
    let analyzer = AssemblyAnalyzer::new(coach.kind()).expect("derives");
    let options = Options { sensitivities: false, ..Options::default() };
    let first = analyzer.analyze_eigenvalues(&coach, &options).expect("analysis");
    if let Ok(out) = std::env::var("ANALYSIS_DEBUG") {
        std::fs::write(&out, format!("{first:#?}\n")).expect("writes the analysis");
    }
    let before = numeric::eigenvalue_solves();
    for _ in 0..runs {
        black_box(analyzer.analyze_eigenvalues(black_box(&coach), &options).expect("analysis"));
    }
    let solves = numeric::eigenvalue_solves() - before;
    println!(
        "{runs} analyses, {} eigenvalue solves each; critical speed from eigenvalues {:?}",
        solves.checked_div(runs).unwrap_or(0),
        first.critical_speed_eigen
    );
}
