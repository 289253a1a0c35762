//! Root-locus sweeps: eigenvalue branches of a one-parameter family
//! `A(p)` followed continuously over a list of parameter values.

use nalgebra::DMatrix;
use num_complex::Complex64;
use rayon::prelude::*;

use crate::eigen::{eigenvalue_order, eigenvalues_into};
use crate::error::{NumericError, Result, ensure_dimension, ensure_finite};
use crate::tracking::{BranchMatcher, predict};

/// Eigenvalue branches ready for plotting: `branches[b][k] = (p_k, λ_b(p_k))`.
///
/// Every branch has one point per swept parameter value, in sweep order.
/// Branches are numbered by [`eigenvalue_order`] at the first parameter
/// value (branch 0 is the least stable there).
#[derive(Debug, Clone, PartialEq)]
pub struct RootLocus {
    /// One polyline per eigenvalue branch.
    pub branches: Vec<Vec<(f64, Complex64)>>,
}

impl RootLocus {
    /// The parameter values swept (taken from the first branch; empty if the
    /// sweep was empty).
    pub fn parameters(&self) -> Vec<f64> {
        self.branches.first().map(|b| b.iter().map(|&(p, _)| p).collect()).unwrap_or_default()
    }
}

/// Sweeps `family` over `params` (strictly increasing or strictly
/// decreasing, finite) and tracks each eigenvalue branch between steps by
/// optimal assignment against a secant prediction (see the `tracking`
/// notes in the crate docs).
///
/// Continuity is only as good as the sampling: where two branches come
/// closer than one step moves them, a true crossing and an avoided crossing
/// (a sharp turn) produce the same samples, and the secant prediction
/// assumes they cross. Sweep more finely there to tell them apart.
///
/// # Errors
/// Whatever `family` returns; [`NumericError::InvalidArgument`] for a
/// non-monotonic parameter list; [`NumericError::NonFinite`] for a NaN
/// parameter or matrix entry; [`NumericError::DimensionMismatch`] if
/// `A(p)` changes size or is not square.
pub fn root_locus<F>(mut family: F, params: &[f64]) -> Result<RootLocus>
where
    F: FnMut(f64) -> Result<DMatrix<f64>>,
{
    track_branches(params, |k, order, values| spectrum_at(&mut family, params[k], order, values))
}

/// [`root_locus`] with the eigenvalues solved on all of rayon's threads when `A(p)` is of order
/// [`PARALLEL_ORDER`] or more (below it, serially): the same result, bit for bit, since every
/// spectrum is computed alone and the branches are matched afterwards in sweep order.
///
/// # Errors
/// As [`root_locus`] (the error of the first failing parameter value).
pub fn root_locus_parallel<F>(family: F, params: &[f64]) -> Result<RootLocus>
where
    F: Fn(f64) -> Result<DMatrix<f64>> + Sync,
{
    // The spectra from the second parameter value on, last first.
    let mut solved: Vec<Result<Vec<Complex64>>> = Vec::new();
    track_branches(params, |k, order, values| match order {
        Some(n) if n >= PARALLEL_ORDER => {
            if solved.is_empty() {
                solved = params[k..]
                    .par_iter()
                    .map(|&p| {
                        let mut values = Vec::new();
                        spectrum_at(&mut &family, p, order, &mut values).map(|()| values)
                    })
                    .collect();
                solved.reverse();
            }
            *values = solved.pop().ok_or(NumericError::InvalidArgument {
                what: "root-locus parameter list",
                reason: "was swept past its end",
            })??;
            Ok(())
        }
        _ => spectrum_at(&mut &family, params[k], order, values),
    })
}

/// Order of `A(p)` from which [`root_locus_parallel`] and the parallel scan solve on all cores: a
/// solve of order 16 costs about 10 µs, well above the few microseconds rayon needs to hand a task
/// to another thread; the paper's 4 × 4 and 8 × 8 solves stay serial.
pub(crate) const PARALLEL_ORDER: usize = 16;

/// The unsorted eigenvalues of `A(p)` into `values`, after checking that its order is `order` (the
/// first matrix's) when that is known.
fn spectrum_at<F>(family: &mut F, p: f64, order: Option<usize>, values: &mut Vec<Complex64>) -> Result<()>
where
    F: FnMut(f64) -> Result<DMatrix<f64>>,
{
    let a = family(p)?;
    if let Some(n) = order {
        ensure_dimension("family matrix A(p) size", n, a.nrows())?;
    }
    eigenvalues_into(&a, values)
}

/// The branches of a sweep over `params` from `spectrum(k, order, values)`, which puts the unsorted
/// eigenvalues at `params[k]` into `values` (the order of the first matrix given from `k = 1` on);
/// called for `k = 0, 1, …` in turn.
fn track_branches(
    params: &[f64],
    mut spectrum: impl FnMut(usize, Option<usize>, &mut Vec<Complex64>) -> Result<()>,
) -> Result<RootLocus> {
    ensure_finite(params.iter(), "root-locus parameter list")?;
    let increasing = params.windows(2).all(|w| w[0] < w[1]);
    let decreasing = params.windows(2).all(|w| w[0] > w[1]);
    if !(increasing || decreasing) {
        return Err(NumericError::InvalidArgument {
            what: "root-locus parameter list",
            reason: "must be strictly increasing or strictly decreasing",
        });
    }
    let Some(&first) = params.first() else {
        return Ok(RootLocus { branches: Vec::new() });
    };

    let mut values = Vec::new();
    spectrum(0, None, &mut values)?;
    values.sort_unstable_by(eigenvalue_order);
    let n = values.len();
    let mut branches: Vec<Vec<(f64, Complex64)>> = values
        .iter()
        .map(|&z| {
            let mut branch = Vec::with_capacity(params.len());
            branch.push((first, z));
            branch
        })
        .collect();

    let mut matcher = BranchMatcher::default();
    let mut predicted = Vec::with_capacity(n);
    let mut last = values.clone();
    let mut before = values.clone();
    for (k, &p) in params.iter().enumerate().skip(1) {
        spectrum(k, Some(n), &mut values)?;
        let previous = (k >= 2).then(|| (params[k - 2], before.as_slice()));
        predict(previous, params[k - 1], &last, p, &mut predicted);
        matcher.reorder(&last, &predicted, &mut values);
        for (branch, &z) in branches.iter_mut().zip(&values) {
            branch.push((p, z));
        }
        std::mem::swap(&mut before, &mut last);
        last.copy_from_slice(&values);
    }
    Ok(RootLocus { branches })
}

/// Damping factor `ζ* = −Re λ / |Im λ|` of an oscillatory root (`Im λ ≠ 0`);
/// `None` for a real root or a non-finite value. Positive means decaying
/// oscillation; for a lightly damped mode it is close to the damping ratio.
pub fn damping_factor(root: Complex64) -> Option<f64> {
    (root.im != 0.0 && root.re.is_finite() && root.im.is_finite()).then(|| -root.re / root.im.abs())
}
