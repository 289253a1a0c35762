//! Eigenvalues of small real matrices (`n ≤ 8`) on the stack.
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
//! 3. Francis implicit double-shift QR, deflating `1 × 1` and `2 × 2` blocks.
//!
//! It exists because nalgebra's general Schur decomposition allocates and
//! accumulates the orthogonal factor, which costs several times more than
//! the eigenvalues alone for the 4 × 4 matrices we solve thousands of times.
//! Results are checked against nalgebra in the tests.

use num_complex::Complex64;

/// Largest order handled on the stack.
pub(crate) const MAX_ORDER: usize = 8;
const STRIDE: usize = MAX_ORDER;
/// Iterations allowed per eigenvalue before giving up (EISPACK uses 30).
const MAX_ITERATIONS_PER_ROOT: usize = 30;

/// Row-major `n × n` matrix with a fixed stride, `n ≤ MAX_ORDER`.
pub(crate) struct SmallMatrix {
    a: [f64; MAX_ORDER * MAX_ORDER],
    n: usize,
}

impl SmallMatrix {
    /// Copies `n × n` entries given by `entry(i, j)`. Requires `n ≤ MAX_ORDER`.
    pub(crate) fn from_fn(n: usize, entry: impl Fn(usize, usize) -> f64) -> Self {
        debug_assert!(n <= MAX_ORDER);
        let mut a = [0.0; MAX_ORDER * MAX_ORDER];
        for i in 0..n {
            for j in 0..n {
                a[i * STRIDE + j] = entry(i, j);
            }
        }
        Self { a, n }
    }

    #[inline(always)]
    fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i * STRIDE + j]
    }

    #[inline(always)]
    fn at_mut(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.a[i * STRIDE + j]
    }

    /// All eigenvalues written to `out[..n]` (unordered; complex pairs are
    /// exact conjugates). Destroys the matrix. Returns `false` if the QR
    /// iteration failed to converge or produced a non-finite value.
    pub(crate) fn eigenvalues_into(mut self, out: &mut [Complex64]) -> bool {
        self.balance();
        self.reduce_to_hessenberg();
        self.hessenberg_qr(out) && out[..self.n].iter().all(|z| z.re.is_finite() && z.im.is_finite())
    }

    /// Diagonal similarity by powers of two (EISPACK `balanc` without the
    /// permutation step).
    fn balance(&mut self) {
        const RADIX: f64 = 2.0;
        const RADIX_SQ: f64 = RADIX * RADIX;
        let n = self.n;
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
        let n = self.n;
        for m in 1..n.saturating_sub(1) {
            let mut pivot = 0.0;
            let mut pivot_row = m;
            for j in m..n {
                if self.at(j, m - 1).abs() > pivot.abs() {
                    pivot = self.at(j, m - 1);
                    pivot_row = j;
                }
            }
            if pivot_row != m {
                for j in m - 1..n {
                    self.a.swap(pivot_row * STRIDE + j, m * STRIDE + j);
                }
                for j in 0..n {
                    self.a.swap(j * STRIDE + pivot_row, j * STRIDE + m);
                }
            }
            if pivot != 0.0 {
                for i in m + 1..n {
                    let mut y = self.at(i, m - 1);
                    if y != 0.0 {
                        y /= pivot;
                        *self.at_mut(i, m - 1) = 0.0;
                        for j in m..n {
                            let amj = self.at(m, j);
                            *self.at_mut(i, j) -= y * amj;
                        }
                        for j in 0..n {
                            let aji = self.at(j, i);
                            *self.at_mut(j, m) += y * aji;
                        }
                    }
                }
            }
        }
    }

    /// Francis double-shift QR on an upper Hessenberg matrix (EISPACK `hqr`).
    fn hessenberg_qr(&mut self, out: &mut [Complex64]) -> bool {
        let n = self.n;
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
                    if self.at(l, l - 1).abs() <= eps * s {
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
                        out[nn] = if z != 0.0 {
                            Complex64::new(x - w / z, 0.0)
                        } else {
                            Complex64::new(x + z, 0.0)
                        };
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
                    for i in 0..=nn {
                        *self.at_mut(i, i) -= x;
                    }
                    let s = self.at(nn, nn - 1).abs() + self.at(nn - 1, nn - 2).abs();
                    x = 0.75 * s;
                    y = x;
                    w = -0.4375 * s * s;
                }
                iterations += 1;
                self.double_shift_sweep(l, nn, x, y, w);
            }
        }
        true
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
            p = (rr * ss - w) / self.at(m + 1, m) + self.at(m, m + 1);
            q = self.at(m + 1, m + 1) - z - rr - ss;
            r = self.at(m + 2, m + 1);
            let s = p.abs() + q.abs() + r.abs();
            p /= s;
            q /= s;
            r /= s;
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
        for i in m + 2..=nn {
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
                scale = p.abs() + q.abs() + r.abs();
                if scale != 0.0 {
                    p /= scale;
                    q /= scale;
                    r /= scale;
                }
            }
            let s = sign((p * p + q * q + r * r).sqrt(), p);
            if s == 0.0 {
                continue;
            }
            if k == m {
                if l != m {
                    *self.at_mut(k, k - 1) = -self.at(k, k - 1);
                }
            } else {
                *self.at_mut(k, k - 1) = -s * scale;
            }
            p += s;
            let hx = p / s;
            let hy = q / s;
            let hz = r / s;
            q /= p;
            r /= p;
            for j in k..=nn {
                let mut t = self.at(k, j) + q * self.at(k + 1, j);
                if k + 1 != nn {
                    t += r * self.at(k + 2, j);
                    *self.at_mut(k + 2, j) -= t * hz;
                }
                *self.at_mut(k + 1, j) -= t * hy;
                *self.at_mut(k, j) -= t * hx;
            }
            let i_max = nn.min(k + 3);
            for i in l..=i_max {
                let mut t = hx * self.at(i, k) + hy * self.at(i, k + 1);
                if k + 1 != nn {
                    t += hz * self.at(i, k + 2);
                    *self.at_mut(i, k + 2) -= t * r;
                }
                *self.at_mut(i, k + 1) -= t * q;
                *self.at_mut(i, k) -= t;
            }
        }
    }
}

/// `|a|` with the sign of `b` (Fortran `SIGN`; `b = -0.0` counts as positive).
#[inline(always)]
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}
