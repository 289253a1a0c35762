//! Eigenvalues of small real matrices (`n ≤ 32`) on the stack.
//!
//! The classical EISPACK pipeline (`balanc`, `elmhes`, `hqr`; see Wilkinson
//! & Reinsch, *Handbook for Automatic Computation II*, and Numerical
//! Recipes §11.6–11.7):
//!
//! 1. balance by exact powers of two (a diagonal similarity, so no rounding)
//!    to equalise row and column norms, which tightens the error bound for
//!    matrices with widely different entry scales;
//! 2. reduce to upper Hessenberg form by stabilised elementary similarity
//!    transformations (Gaussian elimination with partial pivoting);
//! 3. Francis implicit double-shift QR, deflating `1 × 1` and `2 × 2` blocks,
//!    with two refinements from LAPACK's `dlahqr`: when the trailing `2 × 2`
//!    block has real eigenvalues, the double shift uses the one nearer
//!    `h(n, n)` twice (with EISPACK's pair of real shifts the iteration
//!    wandered for ten sweeps on wheelset state matrices, until the
//!    exceptional shift), and the conservative Ahues–Kressner deflation test.
//!
//! It exists because nalgebra's general Schur decomposition allocates and
//! accumulates the orthogonal factor, which makes it about three times
//! slower than this for the 4 × 4 matrices solved thousands of times per
//! sweep, and for the 12 × 12 and 28 × 28 state matrices of the assembled
//! vehicles, whose eigenvalue scans and modal sweeps solve hundreds. Orders
//! up to 8 get one monomorphised copy each (loops of constant length); orders
//! 9 to 32 share one 32 × 32 array with the order at run time. Results are
//! checked against nalgebra in the tests.

use num_complex::Complex64;

/// Largest order with a monomorphised copy of its own.
const UNROLLED_ORDER: usize = 8;
/// Largest order handled on the stack.
pub(crate) const MAX_ORDER: usize = 32;
/// Iterations allowed per eigenvalue before giving up (EISPACK uses 30).
const MAX_ITERATIONS_PER_ROOT: usize = 30;

/// Eigenvalues of the `n × n` matrix with entries `entry(i, j)` into
/// `out[..n]` (unordered; complex pairs are exact conjugates). Returns
/// `false` for `n > MAX_ORDER`, or if the QR iteration failed to converge
/// or produced a non-finite value.
pub(crate) fn small_eigenvalues(n: usize, entry: impl Fn(usize, usize) -> f64, out: &mut [Complex64]) -> bool {
    // Monomorphise per order so that loop bounds and strides are constants.
    match n {
        0 => true,
        1 => SmallMatrix::<1>::from_fn(1, entry).eigenvalues_into(out),
        2 => SmallMatrix::<2>::from_fn(2, entry).eigenvalues_into(out),
        3 => SmallMatrix::<3>::from_fn(3, entry).eigenvalues_into(out),
        4 => SmallMatrix::<4>::from_fn(4, entry).eigenvalues_into(out),
        5 => SmallMatrix::<5>::from_fn(5, entry).eigenvalues_into(out),
        6 => SmallMatrix::<6>::from_fn(6, entry).eigenvalues_into(out),
        7 => SmallMatrix::<7>::from_fn(7, entry).eigenvalues_into(out),
        8 => SmallMatrix::<8>::from_fn(8, entry).eigenvalues_into(out),
        9..=MAX_ORDER => SmallMatrix::<MAX_ORDER>::from_fn(n, entry).eigenvalues_into(out),
        _ => false,
    }
}

/// A dense `n × n` matrix in the leading block of an `N × N` array on the stack.
struct SmallMatrix<const N: usize> {
    a: [[f64; N]; N],
    n: usize,
}

impl<const N: usize> SmallMatrix<N> {
    fn from_fn(n: usize, entry: impl Fn(usize, usize) -> f64) -> Self {
        debug_assert!(n <= N && (N > UNROLLED_ORDER || n == N));
        let mut a = [[0.0; N]; N];
        for (i, row) in a.iter_mut().enumerate().take(n) {
            for (j, value) in row.iter_mut().enumerate().take(n) {
                *value = entry(i, j);
            }
        }
        Self { a, n }
    }

    /// The order: the constant `N` for the unrolled copies, so that their loop bounds fold.
    #[inline(always)]
    fn order(&self) -> usize {
        if N <= UNROLLED_ORDER { N } else { self.n }
    }

    #[inline(always)]
    fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i][j]
    }

    #[inline(always)]
    fn at_mut(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.a[i][j]
    }

    fn eigenvalues_into(mut self, out: &mut [Complex64]) -> bool {
        self.balance();
        self.reduce_to_hessenberg();
        let n = self.order();
        self.hessenberg_qr(out) && out[..n].iter().all(|z| z.re.is_finite() && z.im.is_finite())
    }

    /// Diagonal similarity by powers of two (EISPACK `balanc` without the
    /// permutation step).
    fn balance(&mut self) {
        const RADIX: f64 = 2.0;
        const RADIX_SQ: f64 = RADIX * RADIX;
        let n = self.order();
        // The loop terminates in practice after a few sweeps; the cap only
        // guards against pathological oscillation.
        for _sweep in 0..64 {
            let mut converged = true;
            for i in 0..n {
                let mut column = 0.0;
                let mut row = 0.0;
                for j in 0..n {
                    if j != i {
                        column += self.at(j, i).abs();
                        row += self.at(i, j).abs();
                    }
                }
                if column == 0.0 || row == 0.0 {
                    continue;
                }
                let total = column + row;
                let mut f = 1.0;
                let mut g = row / RADIX;
                while column < g {
                    f *= RADIX;
                    column *= RADIX_SQ;
                }
                g = row * RADIX;
                while column > g {
                    f /= RADIX;
                    column /= RADIX_SQ;
                }
                if (column + row) / f < 0.95 * total {
                    converged = false;
                    let inverse = 1.0 / f;
                    for j in 0..n {
                        *self.at_mut(i, j) *= inverse;
                        *self.at_mut(j, i) *= f;
                    }
                }
            }
            if converged {
                break;
            }
        }
    }

    /// Upper Hessenberg form by elimination with partial pivoting
    /// (EISPACK `elmhes`); entries below the subdiagonal are zeroed.
    fn reduce_to_hessenberg(&mut self) {
        let n = self.order();
        for m in 1..n.saturating_sub(1) {
            let mut pivot: f64 = 0.0;
            let mut pivot_row = m;
            for j in m..n {
                if self.at(j, m - 1).abs() > pivot.abs() {
                    pivot = self.at(j, m - 1);
                    pivot_row = j;
                }
            }
            if pivot_row != m {
                self.a.swap(pivot_row, m);
                for row in self.a.iter_mut() {
                    row.swap(pivot_row, m);
                }
            }
            if pivot != 0.0 {
                let inverse_pivot = 1.0 / pivot;
                for i in m + 1..n {
                    let mut y = self.at(i, m - 1);
                    if y != 0.0 {
                        y *= inverse_pivot;
                        *self.at_mut(i, m - 1) = 0.0;
                        // Row i −= y · row m (over columns m..n), then column m += y · column i
                        // (over rows 0..n), entry by entry in EISPACK's order, on slices.
                        let (upper, lower) = self.a.split_at_mut(i);
                        for (x, &amj) in lower[0][m..n].iter_mut().zip(&upper[m][m..n]) {
                            *x -= y * amj;
                        }
                        for row in &mut self.a[..n] {
                            row[m] += y * row[i];
                        }
                    }
                }
            }
        }
    }

    /// Francis double-shift QR on an upper Hessenberg matrix (EISPACK `hqr`).
    fn hessenberg_qr(&mut self, out: &mut [Complex64]) -> bool {
        let n = self.order();
        if n == 0 {
            return true;
        }
        let eps = f64::EPSILON;
        let mut norm = 0.0;
        for i in 0..n {
            for j in i.saturating_sub(1)..n {
                norm += self.at(i, j).abs();
            }
        }
        // `last` is the index of the bottom row of the active block; signed
        // because it steps below zero when the final root is deflated.
        let mut last: isize = n as isize - 1;
        let mut shift_total = 0.0;
        while last >= 0 {
            let nn = last as usize;
            let mut iterations = 0;
            loop {
                // Find the lowest negligible subdiagonal entry: the active
                // unreduced block is rows l..=nn.
                let mut l = nn;
                while l > 0 {
                    let mut s = self.at(l - 1, l - 1).abs() + self.at(l, l).abs();
                    if s == 0.0 {
                        s = norm;
                    }
                    let sub = self.at(l, l - 1).abs();
                    if sub <= eps * s && self.negligible_by_ahues_kressner(l, sub) {
                        *self.at_mut(l, l - 1) = 0.0;
                        break;
                    }
                    l -= 1;
                }
                let mut x = self.at(nn, nn);
                if l == nn {
                    out[nn] = Complex64::new(x + shift_total, 0.0);
                    last -= 1;
                    break;
                }
                let mut y = self.at(nn - 1, nn - 1);
                let mut w = self.at(nn, nn - 1) * self.at(nn - 1, nn);
                if l == nn - 1 {
                    // 2 × 2 block: roots of λ² − (x+y)λ + (xy − w).
                    let p = 0.5 * (y - x);
                    let q = p * p + w;
                    let z = q.abs().sqrt();
                    x += shift_total;
                    if q >= 0.0 {
                        let z = p + sign(z, p);
                        out[nn - 1] = Complex64::new(x + z, 0.0);
                        out[nn] = if z != 0.0 { Complex64::new(x - w / z, 0.0) } else { Complex64::new(x + z, 0.0) };
                    } else {
                        out[nn - 1] = Complex64::new(x + p, z);
                        out[nn] = Complex64::new(x + p, -z);
                    }
                    last -= 2;
                    break;
                }
                if iterations == MAX_ITERATIONS_PER_ROOT {
                    return false;
                }
                if iterations == 10 || iterations == 20 {
                    // Exceptional shift to break cycles.
                    shift_total += x;
                    for i in 0..nn + 1 {
                        *self.at_mut(i, i) -= x;
                    }
                    let s = self.at(nn, nn - 1).abs() + self.at(nn - 1, nn - 2).abs();
                    x = 0.75 * s;
                    y = x;
                    w = -0.4375 * s * s;
                } else {
                    // LAPACK dlahqr: if the trailing 2 × 2 block has real
                    // eigenvalues, use the one nearer h(nn, nn) twice.
                    let half_gap = 0.5 * (y - x);
                    let discriminant = half_gap * half_gap + w;
                    if discriminant >= 0.0 {
                        let root = discriminant.sqrt();
                        let (r1, r2) = (x + half_gap + root, x + half_gap - root);
                        let nearer = if (r1 - x).abs() <= (r2 - x).abs() { r1 } else { r2 };
                        x = nearer;
                        y = nearer;
                        w = 0.0;
                    }
                }
                iterations += 1;
                self.double_shift_sweep(l, nn, x, y, w);
            }
        }
        true
    }

    /// LAPACK's conservative second deflation test (`dlahqr`, after Ahues &
    /// Kressner): a subdiagonal that is small relative to its diagonal
    /// neighbours is only set to zero when also
    /// `|h(l,l−1) h(l−1,l)|` is negligible relative to
    /// `|h(l,l) (h(l−1,l−1) − h(l,l))|`, which protects the accuracy of small
    /// eigenvalues of graded matrices.
    fn negligible_by_ahues_kressner(&self, l: usize, sub: f64) -> bool {
        let sup = self.at(l - 1, l).abs();
        let (ab, ba) = (sub.max(sup), sub.min(sup));
        let d = self.at(l, l).abs();
        let diff = (self.at(l - 1, l - 1) - self.at(l, l)).abs();
        let (aa, bb) = (d.max(diff), d.min(diff));
        let s = aa + ab;
        s == 0.0 || ba * (ab / s) <= (f64::MIN_POSITIVE * 1e16).max(f64::EPSILON * (bb * (aa / s)))
    }

    /// One implicit double-shift QR sweep on rows/columns `l..=nn`, with
    /// shifts given by the trailing 2 × 2 block (`x`, `y` diagonal, `w`
    /// off-diagonal product).
    fn double_shift_sweep(&mut self, l: usize, nn: usize, x: f64, y: f64, w: f64) {
        let eps = f64::EPSILON;
        let mut p: f64;
        let mut q: f64;
        let mut r: f64;
        // Look for two consecutive small subdiagonal elements so the sweep
        // can start at row m instead of l.
        let mut m = nn - 2;
        loop {
            let z = self.at(m, m);
            let rr = x - z;
            let ss = y - z;
            // (p, q, r) is the first column of (H − σ₁)(H − σ₂), needed only
            // up to scale. EISPACK divides it by h(m+1,m); multiplying the
            // other terms instead avoids a division on the critical path.
            // Fall back to the scaled form if the squares could overflow.
            let sub = self.at(m + 1, m);
            p = rr * ss - w + self.at(m, m + 1) * sub;
            q = (self.at(m + 1, m + 1) - z - rr - ss) * sub;
            r = self.at(m + 2, m + 1) * sub;
            if !safe_to_square(p, q, r) {
                p = (rr * ss - w) / sub + self.at(m, m + 1);
                q = self.at(m + 1, m + 1) - z - rr - ss;
                r = self.at(m + 2, m + 1);
                let inverse = 1.0 / (p.abs() + q.abs() + r.abs());
                p *= inverse;
                q *= inverse;
                r *= inverse;
            }
            if m == l {
                break;
            }
            let u = self.at(m, m - 1).abs() * (q.abs() + r.abs());
            let v = p.abs() * (self.at(m - 1, m - 1).abs() + z.abs() + self.at(m + 1, m + 1).abs());
            if u <= eps * v {
                break;
            }
            m -= 1;
        }
        for i in m + 2..nn + 1 {
            *self.at_mut(i, i - 2) = 0.0;
            if i != m + 2 {
                *self.at_mut(i, i - 3) = 0.0;
            }
        }
        // Chase the bulge down with 3 × 3 Householder reflections.
        for k in m..nn {
            let mut scale = 1.0;
            if k != m {
                p = self.at(k, k - 1);
                q = self.at(k + 1, k - 1);
                r = if k + 1 != nn { self.at(k + 2, k - 1) } else { 0.0 };
                if !safe_to_square(p, q, r) {
                    scale = p.abs() + q.abs() + r.abs();
                    if scale != 0.0 {
                        let inverse = 1.0 / scale;
                        p *= inverse;
                        q *= inverse;
                        r *= inverse;
                    }
                }
            }
            let s = sign((p * p + q * q + r * r).sqrt(), p);
            if s == 0.0 {
                continue;
            }
            if k != m {
                *self.at_mut(k, k - 1) = -s * scale;
            }
            p += s;
            let inverse_s = 1.0 / s;
            let hx = p * inverse_s;
            if k == m && l != m {
                // The reflector scales h(m, m−1) by 1 − hx = −p/s (LAPACK
                // dlahqr; EISPACK approximates the factor by −1).
                *self.at_mut(k, k - 1) *= 1.0 - hx;
            }
            let hy = q * inverse_s;
            let hz = r * inverse_s;
            let inverse_p = 1.0 / p;
            q *= inverse_p;
            r *= inverse_p;
            // The reflector from the left on rows k..k+2 and from the right on columns k..k+2, as
            // EISPACK's loops (the same operations in the same order), written over row slices so
            // that the loops carry no bounds checks and no test of `k + 1 != nn` per entry.
            let i_max = nn.min(k + 3);
            let (upper, lower) = self.a.split_at_mut(k + 1);
            let row_k = &mut upper[k][k..=nn];
            if k + 1 != nn {
                let (row_k1, row_k2) = lower.split_at_mut(1);
                let width = row_k.len();
                let (x, y, z) = (&mut row_k[..width], &mut row_k1[0][k..k + width], &mut row_k2[0][k..k + width]);
                for j in 0..width {
                    let t = x[j] + q * y[j] + r * z[j];
                    z[j] -= t * hz;
                    y[j] -= t * hy;
                    x[j] -= t * hx;
                }
                for row in &mut self.a[l..=i_max] {
                    let [x, y, z] = &mut row[k..k + 3] else { unreachable!("a slice of three") };
                    let t = hx * *x + hy * *y + hz * *z;
                    *z -= t * r;
                    *y -= t * q;
                    *x -= t;
                }
            } else {
                let width = row_k.len();
                let (x, y) = (&mut row_k[..width], &mut lower[0][k..k + width]);
                for j in 0..width {
                    let t = x[j] + q * y[j];
                    y[j] -= t * hy;
                    x[j] -= t * hx;
                }
                for row in &mut self.a[l..=i_max] {
                    let [x, y] = &mut row[k..k + 2] else { unreachable!("a slice of two") };
                    let t = hx * *x + hy * *y;
                    *y -= t * q;
                    *x -= t;
                }
            }
        }
    }
}

/// Whether `p² + q² + r²` can be formed without overflow or harmful
/// underflow.
#[inline(always)]
fn safe_to_square(p: f64, q: f64, r: f64) -> bool {
    const LOW: f64 = 1e-140;
    const HIGH: f64 = 1e140;
    let largest = p.abs().max(q.abs()).max(r.abs());
    largest > LOW && largest < HIGH
}

/// `|a|` with the sign of `b` (Fortran `SIGN`; `b = -0.0` counts as positive).
#[inline(always)]
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, Schur};

    /// Seeded samples ([`crate::seeded_uniform`]), uniform in `[lo, hi)`.
    struct Rng<F: FnMut() -> f64>(F);
    impl<F: FnMut() -> f64> Rng<F> {
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * (self.0)()
        }
        fn matrix(&mut self, n: usize) -> DMatrix<f64> {
            DMatrix::from_fn(n, n, |_, _| self.range(-1.0, 1.0))
        }
    }

    /// Largest distance from an eigenvalue of `x` to the nearest unused one of `y` (greedy by
    /// nearest; enough for sets whose errors are far smaller than their separations, or equal).
    fn set_distance(x: &[Complex64], y: &[Complex64]) -> f64 {
        let mut used = vec![false; y.len()];
        let mut worst: f64 = 0.0;
        for a in x {
            let (j, d) = (0..y.len())
                .filter(|&j| !used[j])
                .map(|j| (j, (a - y[j]).norm()))
                .min_by(|p, q| p.1.total_cmp(&q.1))
                .expect("as many values");
            used[j] = true;
            worst = worst.max(d);
        }
        worst
    }

    /// The stack solver against nalgebra's Schur form on seeded matrices of every order from 2 to
    /// the largest it takes (each unrolled order, the shared 32 × 32 array below and at its end):
    /// dense; similar to a diagonal with clustered eigenvalues (pairs 1e-9 apart); similar to a
    /// defective matrix (2 × 2 and 3 × 3 Jordan blocks, whose eigenvalues rounding moves by about
    /// `ε^{1/2}` and `ε^{1/3}`, so the tolerance is wider there); and with zero patterns that the
    /// reduction and the deflation meet: an assembled vehicle's state-matrix shape `[0 I; X Y]`,
    /// block upper triangular, and half of the entries zero. Tolerances are scaled by `‖A‖₁`.
    #[test]
    fn agrees_with_nalgebra_on_dense_clustered_defective_and_sparse_matrices() {
        let mut rng = Rng(crate::seeded_uniform(0x5eed_f2a1));
        for n in 2..=MAX_ORDER {
            for case in 0..6 {
                let (a, relative_tolerance) = match case {
                    0 => (rng.matrix(n), 1e-10),
                    1 | 2 => {
                        // S D S⁻¹ with a well-conditioned S = I + small random part.
                        let s = DMatrix::identity(n, n) + rng.matrix(n) * (0.3 / n as f64);
                        let inverse = s.clone().try_inverse().expect("near the identity");
                        let mut d = DMatrix::zeros(n, n);
                        let mut i = 0;
                        while i < n {
                            let value = rng.range(-5.0, 5.0);
                            d[(i, i)] = value;
                            if case == 1 && i + 1 < n {
                                d[(i + 1, i + 1)] = value + 1e-9;
                                i += 1;
                            } else if case == 2 && i + 2 < n {
                                // A Jordan block of order 2 or 3.
                                let order = if i % 2 == 0 { 2 } else { 3 }.min(n - i);
                                for k in 1..order {
                                    d[(i + k, i + k)] = value;
                                    d[(i + k - 1, i + k)] = 1.0;
                                }
                                i += order - 1;
                            }
                            i += 1;
                        }
                        (&s * d * inverse, if case == 1 { 1e-8 } else { 1e-4 })
                    }
                    3 => {
                        let half = n / 2;
                        let mut a = DMatrix::zeros(n, n);
                        for i in 0..half {
                            a[(i, i + half)] = 1.0;
                        }
                        for i in half..n {
                            for j in 0..n {
                                a[(i, j)] = rng.range(-1e3, 1e3) * if j < half { 1.0 } else { 1e-2 };
                            }
                        }
                        (a, 1e-10)
                    }
                    4 => {
                        let mut a = rng.matrix(n);
                        let split = n / 3;
                        for i in split.max(1)..n {
                            for j in 0..split.max(1) {
                                a[(i, j)] = 0.0;
                            }
                        }
                        (a, 1e-10)
                    }
                    _ => (rng.matrix(n).map(|x| if x.abs() < 0.5 { 0.0 } else { x }), 1e-10),
                };
                let mut ours = vec![Complex64::new(0.0, 0.0); n];
                assert!(small_eigenvalues(n, |i, j| a[(i, j)], &mut ours), "n = {n}, case {case}: no convergence");
                let reference: Vec<Complex64> = Schur::new(a.clone()).complex_eigenvalues().iter().copied().collect();
                let norm = a.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
                let distance = set_distance(&ours, &reference);
                assert!(distance <= relative_tolerance * norm, "n = {n}, case {case}: distance {distance:e}\n{a}");
                // Complex eigenvalues come in exact conjugate pairs.
                for z in ours.iter().filter(|z| z.im != 0.0) {
                    assert!(ours.contains(&z.conj()), "n = {n}, case {case}: {z} without its conjugate");
                }
            }
        }
    }
}
