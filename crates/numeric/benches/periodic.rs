//! Criterion benchmarks of the periodic-orbit machinery.
//!
//! * a continuation run: the subcritical Hopf normal form `r' = p r + r³ − r⁵` from its Hopf
//!   point at `p = 0` through the fold of cycles at `p = −1/4` up to `p = 0.5` (about 60 orbits,
//!   each with its monodromy matrix and multipliers, and the fold located);
//! * a ramp-down of a 28-state field (14 coupled van der Pol oscillators at about 5 Hz, one with a
//!   one-sided spring, so with event location) over 100 s, `p(t) = 0.2 − 0.0015 t` (the cycles persist for p > 0; it is the cost that is measured), recording the peaks
//!   of one component — the target is under 1 s.

use std::f64::consts::PI;
use std::hint::black_box;
use std::ops::ControlFlow;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use numeric::{
    BranchStart, Complex64, ContinuationOptions, DMatrix, DVector, Dopri5Options, VectorField,
    continue_periodic_orbits, simulate,
};

/// `r' = r (p + r² − r⁴)`, `θ' = 1`.
struct Subcritical;

impl VectorField for Subcritical {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], p: f64, out: &mut [f64]) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let g = p + r2 - r2 * r2;
        out[0] = g * x[0] - x[1];
        out[1] = g * x[1] + x[0];
    }
    fn jacobian(&self, x: &[f64], p: f64, out: &mut DMatrix<f64>) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let (g, s) = (p + r2 - r2 * r2, 1.0 - 2.0 * r2);
        out[(0, 0)] = g + 2.0 * s * x[0] * x[0];
        out[(0, 1)] = 2.0 * s * x[0] * x[1] - 1.0;
        out[(1, 0)] = 2.0 * s * x[0] * x[1] + 1.0;
        out[(1, 1)] = g + 2.0 * s * x[1] * x[1];
    }
    fn parameter_derivative(&self, x: &[f64], _p: f64, out: &mut [f64]) {
        out.copy_from_slice(x);
    }
}

/// 14 van der Pol oscillators `qᵢ'' − p(1 − qᵢ²)qᵢ' + ω²(qᵢ + κ(2qᵢ − qᵢ₋₁ − qᵢ₊₁)) = 0`, ω = 2π·5,
/// the first with an extra one-sided spring beyond `q = 1.5`.
struct Chain;

const OSCILLATORS: usize = 14;
const OMEGA: f64 = 2.0 * PI * 5.0;

impl VectorField for Chain {
    fn dimension(&self) -> usize {
        2 * OSCILLATORS
    }
    fn evaluate(&self, x: &[f64], p: f64, out: &mut [f64]) {
        let (q, v) = x.split_at(OSCILLATORS);
        for i in 0..OSCILLATORS {
            let left = if i > 0 { q[i - 1] } else { 0.0 };
            let right = if i + 1 < OSCILLATORS { q[i + 1] } else { 0.0 };
            let coupling = 0.1 * (2.0 * q[i] - left - right);
            let stop = if i == 0 { 3.0 * (q[0] - 1.5).max(0.0) } else { 0.0 };
            out[i] = v[i];
            out[OSCILLATORS + i] = OMEGA * p * (1.0 - q[i] * q[i]) * v[i] - OMEGA * OMEGA * (q[i] + coupling + stop);
        }
    }
    fn jacobian(&self, _x: &[f64], _p: f64, _out: &mut DMatrix<f64>) {
        unreachable!("the ramp needs no Jacobian")
    }
    fn parameter_derivative(&self, _x: &[f64], _p: f64, _out: &mut [f64]) {
        unreachable!("the ramp needs no parameter derivative")
    }
    fn switching_count(&self) -> usize {
        1
    }
    fn switching(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[0] - 1.5;
    }
}

fn continuation(c: &mut Criterion) {
    let start = BranchStart::Hopf {
        equilibrium: DVector::zeros(2),
        parameter: 0.0,
        frequency: 1.0,
        eigenvector: DVector::from_vec(vec![Complex64::new(1.0, 0.0), Complex64::new(0.0, -1.0)]),
    };
    let options =
        ContinuationOptions { parameter_range: (-1.0, 0.5), max_step: 0.05, ..ContinuationOptions::default() };
    let branch = continue_periodic_orbits(&Subcritical, &start, &options).expect("continues");
    eprintln!("continuation: {} points, {} folds, stop {:?}", branch.points.len(), branch.folds.len(), branch.stop);
    let mut group = c.benchmark_group("continuation");
    group.sample_size(10);
    group.bench_function("subcritical Hopf normal form, Hopf → fold → p = 0.5", |b| {
        b.iter(|| continue_periodic_orbits(black_box(&Subcritical), &start, &options).unwrap().points.len())
    });
    group.finish();
}

fn ramp(c: &mut Criterion) {
    let mut x0 = vec![0.0; 2 * OSCILLATORS];
    x0[0] = 2.0;
    let options = Dopri5Options { rtol: 1e-6, atol: 1e-9, max_steps: 10_000_000, ..Dopri5Options::default() };
    let run = || {
        let mut peaks = 0usize;
        let result = simulate(
            &Chain,
            &x0,
            (0.0, 100.0),
            |t| 0.2 - 0.0015 * t,
            &options,
            |step| {
                if step.extremum(0).is_some_and(|e| e.maximum) {
                    peaks += 1;
                }
                ControlFlow::Continue(())
            },
        )
        .unwrap();
        (peaks, result)
    };
    let (peaks, result) = run();
    eprintln!(
        "ramp: {} steps, {} rejected, {} events, {} peaks",
        result.statistics.steps,
        result.statistics.rejected_steps,
        result.events.len(),
        peaks
    );
    let mut group = c.benchmark_group("ramp");
    group.sample_size(10);
    group.bench_function("28 states, 100 s, p(t) = 0.2 − 0.0015 t", |b| b.iter(|| black_box(run()).0));
    group.finish();
}

/// Private so that the function `criterion_group!` generates needs no docs.
mod group {
    use super::*;

    criterion_group! {
        name = benches;
        config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
        targets = continuation, ramp
    }
}
criterion_main!(group::benches);
