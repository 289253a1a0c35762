//! Determinant of the chain-of-wheelsets matrix (`2N × 2N`, `N = 1…4`).
//!
//! [`Matrix::det`] picks expansion by memoised minors for these sparse
//! matrices; Berkowitz's algorithm is timed at `N = 2, 3` for comparison.
//! The fully expanded determinants have 10, 151, 2 236 and 33 058 terms.
//!
//! Run with `cargo bench -p algebra`; measurement times are kept short so the
//! whole run takes a minute or two.

use algebra::{Matrix, Poly, PolyMatrix, Rational};
use criterion::{BenchmarkId, Criterion, criterion_main};
use std::hint::black_box;
use std::time::Duration;

/// The `2N × 2N` matrix of a chain of `n` Wickens wheelsets.
///
/// Identical in shape to `chain_matrix` in `tests/common/mod.rs` (a bench
/// cannot import test modules): block `i` is
/// `[[s^2 + mup_i*w*s + e2_i, -mup_i], [mu_i*alpha_i, j_i*s^2 + mu_i*w*s + e1_i]]`
/// with `s` and `w` shared, and wheelsets `i`, `i + 1` coupled by `kc_i` at
/// `(2i, 2i)`, `(2i + 2, 2i + 2)` (plus) and `(2i, 2i + 2)`, `(2i + 2, 2i)` (minus).
fn chain_matrix(n: usize) -> PolyMatrix {
    let s = Poly::symbol("s");
    let w = Poly::symbol("w");
    let s2 = s.pow(2);
    let mut m = PolyMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        let sym = |base: &str| Poly::symbol(&format!("{base}_{i}"));
        let (mup, e2, mu, alpha, j, e1) = (sym("mup"), sym("e2"), sym("mu"), sym("alpha"), sym("j"), sym("e1"));
        let (r, c) = (2 * i, 2 * i + 1);
        m.set(r, r, &(&s2 + &(&(&mup * &w) * &s)) + &e2);
        m.set(r, c, -&mup);
        m.set(c, r, &mu * &alpha);
        m.set(c, c, &(&(&j * &s2) + &(&(&mu * &w) * &s)) + &e1);
    }
    for i in 0..n.saturating_sub(1) {
        let kc = Poly::symbol(&format!("kc_{i}"));
        let (a, b) = (2 * i, 2 * i + 2);
        for (r, c, sign) in [(a, a, 1), (b, b, 1), (a, b, -1), (b, a, -1)] {
            let entry = m.get(r, c) + &kc.scale(&Rational::integer(sign));
            m.set(r, c, entry);
        }
    }
    m
}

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
