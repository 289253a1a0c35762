//! Helpers shared by the integration tests.
#![allow(dead_code)] // each test crate uses a different subset

use numeric::{Complex64, DMatrix, NumericError, SecondOrderSystem};

/// Deterministic xorshift64* generator, so failures reproduce exactly.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (bits >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// `n × n` matrix with independent entries uniform in `[-1, 1)`.
    pub fn matrix(&mut self, n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |_, _| self.range(-1.0, 1.0))
    }
}

/// Wickens' (1965) two-degree-of-freedom wheelset in dimensionless form:
/// `P(s) = [[s² + (μ/v)s + ε₂, −μ], [μα, j s² + (μ/v)s + ε₁]]`.
pub const MU: f64 = 16.7;
pub const ALPHA: f64 = 0.571;
pub const J: f64 = 0.640;
pub const E1: f64 = 0.1176;
pub const E2: f64 = 0.0694 + 0.6562;

pub fn wheelset(v: f64) -> Result<DMatrix<f64>, NumericError> {
    SecondOrderSystem {
        mass: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, J]),
        damping: DMatrix::from_row_slice(2, 2, &[MU / v, 0.0, 0.0, MU / v]),
        stiffness: DMatrix::from_row_slice(2, 2, &[E2, -MU, MU * ALPHA, E1]),
    }
    .state_matrix()
}

/// Frobenius norm of a complex matrix.
pub fn frobenius(m: &DMatrix<Complex64>) -> f64 {
    m.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

/// `e^{A t}` by scaling and squaring with a 30-term Taylor series: an
/// independent reference for the integrators (no eigen-decomposition).
pub fn expm(a: &DMatrix<f64>, t: f64) -> DMatrix<f64> {
    let n = a.nrows();
    let scaled_norm = a.iter().map(|x| x.abs()).sum::<f64>() * t.abs();
    let squarings = scaled_norm.max(1.0).log2().ceil() as i32 + 4;
    let step = a * (t / 2f64.powi(squarings));
    let mut term = DMatrix::<f64>::identity(n, n);
    let mut sum = term.clone();
    for k in 1..=30 {
        term = &term * &step / k as f64;
        sum += &term;
    }
    for _ in 0..squarings {
        sum = &sum * &sum;
    }
    sum
}

/// Rotation of the plane spanned by coordinates `i` and `j` (to hide block
/// structure behind a fixed orthogonal similarity).
pub fn givens(n: usize, i: usize, j: usize, angle: f64) -> DMatrix<f64> {
    let mut g = DMatrix::<f64>::identity(n, n);
    let (s, c) = angle.sin_cos();
    g[(i, i)] = c;
    g[(j, j)] = c;
    g[(i, j)] = -s;
    g[(j, i)] = s;
    g
}

/// A fixed, dense orthogonal 4 × 4 matrix.
pub fn mixing_rotation() -> DMatrix<f64> {
    givens(4, 0, 2, 0.7) * givens(4, 1, 3, -0.4) * givens(4, 0, 1, 1.1) * givens(4, 2, 3, 0.3)
}

/// `[[σ, ω], [−ω, σ]]` blocks on the diagonal: eigenvalues `σ_k ± iω_k`.
pub fn oscillator_blocks(blocks: &[(f64, f64)]) -> DMatrix<f64> {
    let n = 2 * blocks.len();
    let mut a = DMatrix::<f64>::zeros(n, n);
    for (k, &(sigma, omega)) in blocks.iter().enumerate() {
        a[(2 * k, 2 * k)] = sigma;
        a[(2 * k + 1, 2 * k + 1)] = sigma;
        a[(2 * k, 2 * k + 1)] = omega;
        a[(2 * k + 1, 2 * k)] = -omega;
    }
    a
}
