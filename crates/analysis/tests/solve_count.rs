//! The work of the eigenvalue-only analysis of a bogie vehicle (`AssemblyAnalyzer::analyze_eigenvalues`
//! on `vehicles/passenger-coach.toml`, the criterion bench of issue #9), counted in eigenvalue solves
//! of its 28 × 28 state matrix ([`numeric::eigenvalue_solves`]) rather than timed, and the same result,
//! bit for bit, on one thread and on several.
//!
//! A file of its own: the solve counter is per process, and this is its only test.

use analysis::{AssemblyAnalyzer, Options};
use raildyn::Vehicle;
use raildyn::system::VehicleSystem;
use std::path::PathBuf;

/// The scan's samples, the 60 speeds of the modal table, and one probe of the least damping ratio at
/// the end of the range, counted separately: `numeric::scan_stability` (serial) with the options of
/// `raildyn::system::critical_speed_from_eigenvalues` reports its own evaluations, the modal table is
/// one solve per listed speed, and what is left is the least damping ratio's probe.
#[test]
fn the_bogie_vehicle_analysis_solves_each_speed_once_and_the_same_on_any_number_of_threads() {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/passenger-coach.toml");
    let coach = Vehicle::from_file(&file).expect("example coach");
    let analyzer = AssemblyAnalyzer::new(coach.kind()).expect("derives");
    let options = Options { sensitivities: false, ..Options::default() };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| {
            let before = numeric::eigenvalue_solves();
            let a = analyzer.analyze_eigenvalues(&coach, &options).expect("analysis");
            (a, numeric::eigenvalue_solves() - before)
        })
    };
    let (one, solves_one) = run(1);
    let (two, solves_two) = run(2);
    let (three, _) = run(3);
    let show = |a: &analysis::Analysis| format!("{a:?}");
    assert_eq!(show(&one), show(&two), "one thread and two");
    assert_eq!(show(&one), show(&three), "one thread and three");

    // The scan alone, serially, as raildyn sets it up (10 % steps in ln V from 1e-4 × the top speed).
    let system = VehicleSystem::from_vehicle(&coach).expect("system");
    let upper = 100.0 * coach.reference_speed();
    let lower = 1e-4 * upper;
    let intervals = ((upper / lower).ln() / 0.1).ceil() as usize;
    let scan_options = numeric::ScanOptions {
        parameter_rtol: 1e-15,
        initial_intervals: intervals,
        stop_at_first_loss: true,
        ..numeric::ScanOptions::default()
    };
    let family = |u: f64| Ok(numeric::SpeedDependentSystem::state_matrix(&system, u.exp()));
    let scan = numeric::scan_stability(family, lower.ln(), upper.ln(), &scan_options).expect("scan");
    let serial_critical = scan.critical().expect("the coach hunts").parameter.exp();
    assert_eq!(one.critical_speed_eigen.map(f64::to_bits), Some(serial_critical.to_bits()), "the serial scan's");
    assert_eq!(one.modal_speeds.len(), 60);
    let modal = one.modal_speeds.len();
    eprintln!(
        "solves: {solves_one} on one thread ({} scan, {modal} modal table, {} other), {solves_two} on two",
        scan.evaluations,
        solves_one - scan.evaluations - modal
    );
    // The least damping ratio at the end of the range costs one probe (numeric::modal), the
    // `--min-damping` speed nothing more here; the parallel scan solves fewer than 4 × threads grid
    // samples past its stop that it does not use.
    assert_eq!(solves_one, scan.evaluations + modal + 1, "one thread");
    assert!(solves_two >= solves_one && solves_two < solves_one + 8, "two threads: {solves_two}");
}
