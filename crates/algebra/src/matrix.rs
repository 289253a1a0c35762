//! Dense matrices over an exact ring, and their determinants.
//!
//! Three determinant algorithms are provided, and they must agree exactly:
//!
//! * [`Matrix::det_minors`] — Laplace expansion along rows with the minors
//!   memoised by their column set. It never multiplies by a zero entry, so its
//!   cost follows the sparsity: for the banded matrices of mechanics (each
//!   coordinate coupled to a few others) it does far fewer products than the
//!   other two. At most `n·2^(n−1)` products, so it is used up to `n = 16`.
//! * [`Matrix::det_berkowitz`] — Berkowitz's division-free algorithm,
//!   `O(n⁴)` ring products independent of sparsity; the choice for dense
//!   matrices.
//! * [`Matrix::det_bareiss`] — fraction-free Gaussian elimination; needs exact
//!   division (every division in it is exact by Sylvester's identity). Kept as
//!   an independent check; on symbolic matrices its intermediate entries swell.
//!
//! [`Matrix::det`] picks: expansion by minors when at most half the entries
//! are non-zero or `n ≤ 4`, Berkowitz otherwise (and for `n > 16`).

use crate::poly::{AlgebraError, Poly};
use crate::ratfunc::RatFunc;
use crate::rational::Rational;
use std::collections::HashMap;
use std::fmt;

/// The ring operations the matrix algorithms need.
pub trait Ring: Clone + PartialEq {
    /// Additive identity.
    fn zero() -> Self;
    /// Multiplicative identity.
    fn one() -> Self;
    /// True for the additive identity.
    fn is_zero(&self) -> bool;
    /// `self + other`.
    fn add(&self, other: &Self) -> Self;
    /// `self − other`.
    fn sub(&self, other: &Self) -> Self;
    /// `self · other`.
    fn mul(&self, other: &Self) -> Self;
    /// `−self`.
    fn neg(&self) -> Self;
    /// `self / other` when it is exact.
    fn div_exact(&self, other: &Self) -> Result<Self, AlgebraError>;
}

/// The ring operations through the types' own operators; only the constants and the
/// exact division differ.
macro_rules! ring_by_operators {
    ($t:ty, $zero:expr, $one:expr, $div:expr) => {
        impl Ring for $t {
            fn zero() -> Self {
                $zero
            }
            fn one() -> Self {
                $one
            }
            fn is_zero(&self) -> bool {
                <$t>::is_zero(self)
            }
            fn add(&self, o: &Self) -> Self {
                self + o
            }
            fn sub(&self, o: &Self) -> Self {
                self - o
            }
            fn mul(&self, o: &Self) -> Self {
                self * o
            }
            fn neg(&self) -> Self {
                -self
            }
            fn div_exact(&self, o: &Self) -> Result<Self, AlgebraError> {
                $div(self, o)
            }
        }
    };
}

ring_by_operators!(Poly, Poly::zero(), Poly::int(1), Poly::div_exact);
ring_by_operators!(Rational, Rational::ZERO, Rational::ONE, |a: &Rational, o: &Rational| a
    .checked_div(o)
    .ok_or(AlgebraError::DivisionByZero));
ring_by_operators!(RatFunc, RatFunc::zero(), RatFunc::one(), RatFunc::checked_div);

/// A dense `rows × cols` matrix, stored row by row.
#[derive(Clone, PartialEq)]
pub struct Matrix<T> {
    rows: usize,
    cols: usize,
    data: Vec<T>,
}

/// A matrix of polynomials.
pub type PolyMatrix = Matrix<Poly>;

impl<T: Ring> Matrix<T> {
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Matrix<T> {
        Matrix { rows, cols, data: vec![T::zero(); rows * cols] }
    }

    /// The identity matrix.
    pub fn identity(n: usize) -> Matrix<T> {
        let mut m = Matrix::zeros(n, n);
        for i in 0..n {
            m.set(i, i, T::one());
        }
        m
    }

    /// A matrix from its rows; an error if they are ragged.
    pub fn from_rows(rows: Vec<Vec<T>>) -> Result<Matrix<T>, AlgebraError> {
        let cols = rows.first().map_or(0, Vec::len);
        if rows.iter().any(|r| r.len() != cols) {
            return Err(AlgebraError::Shape("rows of different lengths".into()));
        }
        let n = rows.len();
        Ok(Matrix { rows: n, cols, data: rows.into_iter().flatten().collect() })
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Entry `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> &T {
        &self.data[i * self.cols + j]
    }

    /// Sets entry `(i, j)`.
    pub fn set(&mut self, i: usize, j: usize, value: T) {
        self.data[i * self.cols + j] = value;
    }

    /// Applies `f` to every entry.
    pub fn map<U: Ring>(&self, f: impl Fn(&T) -> U) -> Matrix<U> {
        Matrix { rows: self.rows, cols: self.cols, data: self.data.iter().map(f).collect() }
    }

    /// Applies a fallible `f` to every entry.
    pub fn try_map<U: Ring, E>(&self, f: impl Fn(&T) -> Result<U, E>) -> Result<Matrix<U>, E> {
        let data = self.data.iter().map(f).collect::<Result<Vec<U>, E>>()?;
        Ok(Matrix { rows: self.rows, cols: self.cols, data })
    }

    /// Matrix product; an error when the shapes do not fit.
    pub fn mul(&self, other: &Matrix<T>) -> Result<Matrix<T>, AlgebraError> {
        if self.cols != other.rows {
            return Err(AlgebraError::Shape(format!(
                "cannot multiply {}×{} by {}×{}",
                self.rows, self.cols, other.rows, other.cols
            )));
        }
        let mut out = Matrix::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for j in 0..other.cols {
                let mut acc = T::zero();
                for k in 0..self.cols {
                    let (a, b) = (self.get(i, k), other.get(k, j));
                    if !a.is_zero() && !b.is_zero() {
                        acc = acc.add(&a.mul(b));
                    }
                }
                out.set(i, j, acc);
            }
        }
        Ok(out)
    }

    /// Entry-wise sum; an error when the shapes differ.
    pub fn add(&self, other: &Matrix<T>) -> Result<Matrix<T>, AlgebraError> {
        if (self.rows, self.cols) != (other.rows, other.cols) {
            return Err(AlgebraError::Shape("cannot add matrices of different shapes".into()));
        }
        let data = self.data.iter().zip(&other.data).map(|(a, b)| a.add(b)).collect();
        Ok(Matrix { rows: self.rows, cols: self.cols, data })
    }

    /// The transpose.
    pub fn transpose(&self) -> Matrix<T> {
        let mut out = Matrix::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                out.set(j, i, self.get(i, j).clone());
            }
        }
        out
    }

    /// The leading `k × k` block.
    pub fn leading_block(&self, k: usize) -> Matrix<T> {
        let mut out = Matrix::zeros(k, k);
        for i in 0..k {
            for j in 0..k {
                out.set(i, j, self.get(i, j).clone());
            }
        }
        out
    }

    /// Fraction of entries that are non-zero.
    pub fn density(&self) -> f64 {
        if self.data.is_empty() {
            return 0.0;
        }
        self.data.iter().filter(|x| !x.is_zero()).count() as f64 / self.data.len() as f64
    }

    fn require_square(&self) -> Result<usize, AlgebraError> {
        if self.rows != self.cols {
            return Err(AlgebraError::Shape(format!("determinant of a non-square {}×{} matrix", self.rows, self.cols)));
        }
        Ok(self.rows)
    }

    /// The determinant, by the method suited to the matrix's structure (see the module doc).
    pub fn det(&self) -> Result<T, AlgebraError> {
        let n = self.require_square()?;
        if n <= 16 && (n <= 4 || self.density() <= 0.5) { self.det_minors() } else { self.det_berkowitz() }
    }

    /// Determinant by Laplace expansion with memoised minors.
    pub fn det_minors(&self) -> Result<T, AlgebraError> {
        let n = self.require_square()?;
        if n == 0 {
            return Ok(T::one());
        }
        if n > 16 {
            return Err(AlgebraError::Shape("expansion by minors is limited to 16×16".into()));
        }
        let mut memo: HashMap<u32, T> = HashMap::new();
        Ok(self.minor(0, (1u32 << n) - 1, &mut memo))
    }

    /// Determinant of rows `row..n` and the columns in `columns` (a bit set).
    fn minor(&self, row: usize, columns: u32, memo: &mut HashMap<u32, T>) -> T {
        if row == self.rows {
            return T::one();
        }
        if let Some(v) = memo.get(&columns) {
            return v.clone();
        }
        let mut acc = T::zero();
        let mut position = 0;
        for j in 0..self.cols {
            if columns & (1 << j) == 0 {
                continue;
            }
            let entry = self.get(row, j);
            if !entry.is_zero() {
                let sub = self.minor(row + 1, columns & !(1 << j), memo);
                if !sub.is_zero() {
                    let product = entry.mul(&sub);
                    acc = if position % 2 == 0 { acc.add(&product) } else { acc.sub(&product) };
                }
            }
            position += 1;
        }
        memo.insert(columns, acc.clone());
        acc
    }

    /// Determinant by Berkowitz's division-free algorithm.
    pub fn det_berkowitz(&self) -> Result<T, AlgebraError> {
        let n = self.require_square()?;
        let coefficients = self.characteristic_coefficients()?;
        let last = coefficients[n].clone();
        Ok(if n % 2 == 0 { last } else { last.neg() })
    }

    /// Coefficients `[1, c₁, …, cₙ]` of `det(x·I − A) = xⁿ + c₁xⁿ⁻¹ + … + cₙ`,
    /// by Berkowitz's algorithm (no divisions).
    pub fn characteristic_coefficients(&self) -> Result<Vec<T>, AlgebraError> {
        let n = self.require_square()?;
        if n == 0 {
            return Ok(vec![T::one()]);
        }
        let mut vect = vec![T::one(), self.get(0, 0).neg()];
        for r in 1..n {
            // Leading block M = A[0..r, 0..r], row R = A[r, 0..r], column C = A[0..r, r].
            let mut toeplitz = Vec::with_capacity(r + 2);
            toeplitz.push(T::one());
            toeplitz.push(self.get(r, r).neg());
            let mut w: Vec<T> = (0..r).map(|i| self.get(i, r).clone()).collect();
            for k in 0..r {
                let rw = (0..r).fold(T::zero(), |acc, i| {
                    let a = self.get(r, i);
                    if a.is_zero() || w[i].is_zero() { acc } else { acc.add(&a.mul(&w[i])) }
                });
                toeplitz.push(rw.neg());
                if k + 1 < r {
                    w = (0..r)
                        .map(|i| {
                            (0..r).fold(T::zero(), |acc, j| {
                                let a = self.get(i, j);
                                if a.is_zero() || w[j].is_zero() { acc } else { acc.add(&a.mul(&w[j])) }
                            })
                        })
                        .collect();
                }
            }
            // new[i] = Σ_j toeplitz[i − j] · vect[j]
            let next: Vec<T> = (0..r + 2)
                .map(|i| {
                    (0..vect.len()).filter(|&j| j <= i).fold(T::zero(), |acc, j| {
                        let t = &toeplitz[i - j];
                        if t.is_zero() || vect[j].is_zero() { acc } else { acc.add(&t.mul(&vect[j])) }
                    })
                })
                .collect();
            vect = next;
        }
        Ok(vect)
    }

    /// Determinant by Bareiss's fraction-free elimination (with row pivoting).
    pub fn det_bareiss(&self) -> Result<T, AlgebraError> {
        let n = self.require_square()?;
        if n == 0 {
            return Ok(T::one());
        }
        let mut a: Vec<Vec<T>> = (0..n).map(|i| (0..n).map(|j| self.get(i, j).clone()).collect()).collect();
        let mut previous = T::one();
        let mut negate = false;
        for k in 0..n - 1 {
            if a[k][k].is_zero() {
                match (k + 1..n).find(|&i| !a[i][k].is_zero()) {
                    Some(i) => {
                        a.swap(k, i);
                        negate = !negate;
                    }
                    None => return Ok(T::zero()),
                }
            }
            for i in k + 1..n {
                for j in k + 1..n {
                    let t = a[k][k].mul(&a[i][j]).sub(&a[i][k].mul(&a[k][j]));
                    a[i][j] = t.div_exact(&previous)?;
                }
                a[i][k] = T::zero();
            }
            previous = a[k][k].clone();
        }
        let d = a[n - 1][n - 1].clone();
        Ok(if negate { d.neg() } else { d })
    }
}

impl<T: fmt::Display> fmt::Display for Matrix<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for i in 0..self.rows {
            let row: Vec<String> = (0..self.cols).map(|j| self.data[i * self.cols + j].to_string()).collect();
            writeln!(f, "[{}]", row.join(", "))?;
        }
        Ok(())
    }
}

impl<T: fmt::Display> fmt::Debug for Matrix<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}
