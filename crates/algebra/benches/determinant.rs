//! Determinant of the chain-of-wheelsets matrix (`2N × 2N`, `N = 1…4`).
//!
//! [`Matrix::det`] picks expansion by memoised minors for these sparse
//! matrices; Berkowitz's algorithm is timed at `N = 2, 3` for comparison.
//! The fully expanded determinants have 10, 151, 2 236 and 33 058 terms.
//!
//! Run with `cargo bench -p algebra`; measurement times are kept short so the
//! whole run takes a minute or two.

use algebra::{Matrix, PolyMatrix};
use criterion::{BenchmarkId, Criterion, criterion_main};
use std::hint::black_box;
use std::time::Duration;

// The matrix the integration tests use, from the same file (a bench cannot name the test crate).
#[path = "../tests/common/mod.rs"]
mod common;
use common::chain_matrix;

fn determinants(c: &mut Criterion) {
    let matrices: Vec<(usize, PolyMatrix)> = (1..=4).map(|n| (n, chain_matrix(n))).collect();
    for (n, m) in &matrices {
        let terms = m.det().map(|d| d.len()).unwrap_or(0);
        eprintln!("chain N = {n} ({0}×{0}, density {1:.3}): {terms} terms", 2 * n, m.density());
    }
    let mut group = c.benchmark_group("chain_det");
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(3));
    group.sample_size(20);
    for (n, m) in &matrices {
        // The 8×8 case takes tens of milliseconds per determinant.
        group.sample_size(if *n == 4 { 10 } else { 20 });
        let size = format!("{0}x{0}", 2 * n);
        group.bench_with_input(BenchmarkId::new("det", &size), m, |b, m| b.iter(|| Matrix::det(black_box(m)).unwrap()));
        if (2..=3).contains(n) {
            group.bench_with_input(BenchmarkId::new("berkowitz", &size), m, |b, m| {
                b.iter(|| Matrix::det_berkowitz(black_box(m)).unwrap())
            });
        }
    }
    group.finish();
}

/// The Criterion group (kept in a private module: the macro's `pub fn` has no docs).
mod group {
    criterion::criterion_group!(benches, super::determinants);
}

criterion_main!(group::benches);
