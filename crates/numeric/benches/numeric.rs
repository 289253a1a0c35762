//! Criterion benchmarks for the numeric witness, on Wickens' (1965)
//! wheelset: `P(s) = [[s² + (μ/v)s + ε₂, −μ], [μα, j s² + (μ/v)s + ε₁]]`
//! with μ = 16.7, α = 0.571, j = 0.640, ε₁ = 0.1176, ε₂ = 0.0694 + 0.6562.
//!
//! Targets: a 4 × 4 eigenvalue solve under 0.5 µs, a critical-speed search
//! to 1e-12 under 20 µs, a 10 000-point root locus under 10 ms.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix4, Schur};
use numeric::{DMatrix, ScanOptions, SecondOrderSystem, eigenvalues, eigenvalues_fixed, root_locus, scan_stability};

const MU: f64 = 16.7;
const ALPHA: f64 = 0.571;
const J: f64 = 0.640;
const E1: f64 = 0.1176;
const E2: f64 = 0.0694 + 0.6562;

/// The wheelset state matrix at dimensionless speed `v`, built the way a
/// caller would: through [`SecondOrderSystem`].
fn wheelset(v: f64) -> numeric::Result<DMatrix<f64>> {
    SecondOrderSystem {
        mass: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, J]),
        damping: DMatrix::from_row_slice(2, 2, &[MU / v, 0.0, 0.0, MU / v]),
        stiffness: DMatrix::from_row_slice(2, 2, &[E2, -MU, MU * ALPHA, E1]),
    }
    .state_matrix()
}

fn speeds(count: usize) -> Vec<f64> {
    (0..count).map(|k| 0.05 + 4.95 * k as f64 / (count - 1) as f64).collect()
}

fn eigen_solves(c: &mut Criterion) {
    let near_critical = wheelset(1.0).unwrap();
    let static_near_critical = Matrix4::from_fn(|i, j| near_critical[(i, j)]);
    let mut group = c.benchmark_group("eigen 4x4 wheelset v=1");
    group.bench_function("numeric::eigenvalues (DMatrix)", |b| b.iter(|| eigenvalues(black_box(&near_critical))));
    group.bench_function("numeric::eigenvalues_fixed (Matrix4)", |b| {
        b.iter(|| eigenvalues_fixed(black_box(&static_near_critical)))
    });
    group.bench_function("nalgebra Schur (Matrix4)", |b| {
        b.iter(|| Schur::new(black_box(static_near_critical)).complex_eigenvalues())
    });
    group.bench_function("nalgebra Schur (DMatrix)", |b| {
        b.iter(|| Schur::new(black_box(&near_critical).clone()).complex_eigenvalues())
    });
    group.finish();

    // The QR iteration count depends on the matrix; average over the speed range.
    let matrices: Vec<DMatrix<f64>> = speeds(16).into_iter().map(|v| wheelset(v).unwrap()).collect();
    let statics: Vec<Matrix4<f64>> = matrices.iter().map(|m| Matrix4::from_fn(|i, j| m[(i, j)])).collect();
    let mut group = c.benchmark_group("eigen 4x4 wheelset, 16 speeds in [0.05, 5]");
    group.throughput(Throughput::Elements(matrices.len() as u64));
    group.bench_function("numeric::eigenvalues (DMatrix)", |b| {
        b.iter(|| matrices.iter().map(|m| eigenvalues(black_box(m)).map(|v| v[0].re).unwrap_or(0.0)).sum::<f64>())
    });
    group.bench_function("nalgebra Schur (Matrix4)", |b| {
        b.iter(|| statics.iter().map(|m| Schur::new(black_box(*m)).complex_eigenvalues()[0].re).sum::<f64>())
    });
    group.finish();
}

fn critical_speed(c: &mut Criterion) {
    let options = ScanOptions::default();
    c.bench_function("critical speed search to 1e-12, v in [0.05, 5]", |b| {
        b.iter(|| scan_stability(wheelset, black_box(0.05), black_box(5.0), &options))
    });
}

fn speed_sweep(c: &mut Criterion) {
    let params = speeds(10_000);
    c.bench_function("root locus, 10 000 speeds", |b| b.iter(|| root_locus(wheelset, black_box(&params))));
}

/// Private so that the function `criterion_group!` generates needs no docs.
mod group {
    use super::*;

    criterion_group! {
        name = benches;
        config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(2));
        targets = eigen_solves, critical_speed, speed_sweep
    }
}
criterion_main!(group::benches);
