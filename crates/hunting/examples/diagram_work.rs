//! The work of the benchmark's wheelset bifurcation diagram (`benches/hunting.rs`: 200 speeds
//! from 1.3 V_c down), counted rather than timed, since timings on a shared machine move with its
//! load: the field's evaluations (`f`, `f_x`, `f_V`, the switching functions), the corrector
//! iterations, the points, folds and grazings, and the CPU time of the continuation; then the CPU
//! time of `hunting::branch::continue_branch` on the same cycle, which the benchmark times.
//!
//! ```sh
//! cargo run --release -p hunting --example diagram_work
//! ```

use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use hunting::NonlinearVehicle;
use hunting::branch::continue_branch;
use numeric::{DMatrix, VectorField, continue_periodic_orbits};

#[path = "../benches/setup/wheelset_diagram.rs"]
mod wheelset_diagram;
use wheelset_diagram::{DiagramStart, wheelset_diagram_start};

/// The vehicle, counting the calls made of it.
struct Counted<'a> {
    vehicle: &'a NonlinearVehicle,
    /// Evaluations of `f` alone.
    values: AtomicUsize,
    /// Evaluations of `f`, `f_x` and `f_V` together (or of `f_x` or `f_V` alone).
    linearisations: AtomicUsize,
    /// Evaluations of the switching functions.
    switching: AtomicUsize,
}

impl VectorField for Counted<'_> {
    fn dimension(&self) -> usize {
        self.vehicle.dimension()
    }
    fn evaluate(&self, x: &[f64], speed: f64, out: &mut [f64]) {
        self.values.fetch_add(1, Relaxed);
        self.vehicle.evaluate(x, speed, out);
    }
    fn jacobian(&self, x: &[f64], speed: f64, out: &mut DMatrix<f64>) {
        self.linearisations.fetch_add(1, Relaxed);
        self.vehicle.jacobian(x, speed, out);
    }
    fn parameter_derivative(&self, x: &[f64], speed: f64, out: &mut [f64]) {
        self.linearisations.fetch_add(1, Relaxed);
        self.vehicle.parameter_derivative(x, speed, out);
    }
    fn evaluate_with_derivatives(
        &self,
        x: &[f64],
        speed: f64,
        value: &mut [f64],
        jacobian: &mut DMatrix<f64>,
        parameter_derivative: &mut [f64],
    ) {
        self.linearisations.fetch_add(1, Relaxed);
        self.vehicle.evaluate_with_derivatives(x, speed, value, jacobian, parameter_derivative);
    }
    fn switching_count(&self) -> usize {
        self.vehicle.switching_count()
    }
    fn switching(&self, x: &[f64], out: &mut [f64]) {
        self.switching.fetch_add(1, Relaxed);
        self.vehicle.switching(x, out);
    }
}

/// CPU time of this thread so far (Linux; `None` elsewhere).
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let nanoseconds: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(nanoseconds * 1e-9)
}

fn main() -> Result<(), String> {
    let DiagramStart { model, top, settings } = wheelset_diagram_start()?;
    let (start, options) = settings.continuation(&top, false);
    // With the argument `branch`, only what the benchmark times (for a profiler).
    if std::env::args().nth(1).as_deref() == Some("branch") {
        let branch = continue_branch(&model, &top, false, &settings, "top")?;
        println!("continue_branch: {} points", branch.points.len());
        return Ok(());
    }
    let counted = Counted { vehicle: &model, values: 0.into(), linearisations: 0.into(), switching: 0.into() };
    let before = cpu_seconds();
    let branch = continue_periodic_orbits(&counted, &start, &options).map_err(|e| e.to_string())?;
    let cpu = before.zip(cpu_seconds()).map(|(a, b)| format!("{:.3} s", b - a));
    let iterations: usize = branch.points.iter().map(|p| p.iterations).sum();
    println!(
        "points {}, folds {}, grazings {}, stop {:?}",
        branch.points.len(),
        branch.folds.len(),
        branch.grazings.len(),
        branch.stop
    );
    println!("corrector iterations {iterations}");
    println!("f alone {}", counted.values.load(Relaxed));
    println!("f with f_x and f_V {}", counted.linearisations.load(Relaxed));
    println!("switching functions {}", counted.switching.load(Relaxed));
    println!("continuation CPU {} (counting included)", cpu.as_deref().unwrap_or("unknown"));
    // What the benchmark times: the same continuation through the hunting crate, which adds the
    // wheelset amplitude of every point.
    let before = cpu_seconds();
    let branch = continue_branch(&model, &top, false, &settings, "top")?;
    let cpu = before.zip(cpu_seconds()).map(|(a, b)| format!("{:.3} s", b - a));
    println!("continue_branch: {} points, CPU {}", branch.points.len(), cpu.as_deref().unwrap_or("unknown"));
    Ok(())
}
