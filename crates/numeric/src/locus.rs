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
    let Some(mut tracker) = Tracker::start(params, &mut family)? else {
        return Ok(RootLocus { branches: Vec::new() });
    };
    let mut values = Vec::with_capacity(tracker.order());
    for (k, &p) in params.iter().enumerate().skip(1) {
        spectrum_at(&mut family, p, Some(tracker.order()), &mut values)?;
        tracker.push(k, &mut values);
    }
    Ok(tracker.finish())
}

/// [`root_locus`] with the eigenvalues solved on all of rayon's threads when `A(p)` is of order 16
/// or more (below it, serially): in chunks of two parameter values per thread,
/// each chunk solved while the one before it is matched (a pipeline). The same result, bit for bit,
/// since every spectrum is computed alone and the branches are matched in sweep order.
///
/// # Errors
/// As [`root_locus`] (the error of the first failing parameter value).
pub fn root_locus_parallel<F>(family: F, params: &[f64]) -> Result<RootLocus>
where
    F: Fn(f64) -> Result<DMatrix<f64>> + Sync,
{
    let Some(mut tracker) = Tracker::start(params, &mut &family)? else {
        return Ok(RootLocus { branches: Vec::new() });
    };
    let order = tracker.order();
    if order < PARALLEL_ORDER {
        let mut values = Vec::with_capacity(order);
        for (k, &p) in params.iter().enumerate().skip(1) {
            spectrum_at(&mut &family, p, Some(order), &mut values)?;
            tracker.push(k, &mut values);
        }
        return Ok(tracker.finish());
    }
    let chunk = 2 * rayon::current_num_threads().max(1);
    let solve = |from: usize, to: usize| -> Vec<Result<Vec<Complex64>>> {
        params[from..to]
            .par_iter()
            .map(|&p| {
                let mut values = Vec::with_capacity(order);
                spectrum_at(&mut &family, p, Some(order), &mut values).map(|()| values)
            })
            .collect()
    };
    let (mut from, mut to) = (1, (1 + chunk).min(params.len()));
    let mut current = solve(from, to);
    while from < to {
        let next_to = (to + chunk).min(params.len());
        let mut next = Vec::new();
        rayon::in_place_scope(|scope| -> Result<()> {
            if to < next_to {
                let next = &mut next;
                scope.spawn(move |_| *next = solve(to, next_to));
            }
            for (k, values) in (from..to).zip(current.drain(..)) {
                tracker.push(k, &mut values?);
            }
            Ok(())
        })?;
        (from, to, current) = (to, next_to, next);
    }
    Ok(tracker.finish())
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

/// The branches of a sweep, built one parameter value at a time.
struct Tracker<'p> {
    params: &'p [f64],
    branches: Vec<Vec<(f64, Complex64)>>,
    matcher: BranchMatcher,
    predicted: Vec<Complex64>,
    last: Vec<Complex64>,
    before: Vec<Complex64>,
}

impl<'p> Tracker<'p> {
    /// Checks `params` and starts the branches at the first one (numbered by [`eigenvalue_order`]);
    /// `None` for an empty sweep.
    fn start<F>(params: &'p [f64], family: &mut F) -> Result<Option<Tracker<'p>>>
    where
        F: FnMut(f64) -> Result<DMatrix<f64>>,
    {
        ensure_finite(params.iter(), "root-locus parameter list")?;
        let increasing = params.windows(2).all(|w| w[0] < w[1]);
        let decreasing = params.windows(2).all(|w| w[0] > w[1]);
        if !(increasing || decreasing) {
            return Err(NumericError::InvalidArgument {
                what: "root-locus parameter list",
                reason: "must be strictly increasing or strictly decreasing",
            });
        }
        let Some(&first) = params.first() else { return Ok(None) };
        let mut values = Vec::new();
        spectrum_at(family, first, None, &mut values)?;
        values.sort_unstable_by(eigenvalue_order);
        let branches = values
            .iter()
            .map(|&z| {
                let mut branch = Vec::with_capacity(params.len());
                branch.push((first, z));
                branch
            })
            .collect();
        Ok(Some(Tracker {
            params,
            branches,
            matcher: BranchMatcher::default(),
            predicted: Vec::with_capacity(values.len()),
            last: values.clone(),
            before: values,
        }))
    }

    /// The order of `A(p)` (that of the first matrix).
    fn order(&self) -> usize {
        self.last.len()
    }

    /// Continues the branches into the eigenvalues `values` at `params[k]`, `k` following the last.
    fn push(&mut self, k: usize, values: &mut [Complex64]) {
        let p = self.params[k];
        let previous = (k >= 2).then(|| (self.params[k - 2], self.before.as_slice()));
        predict(previous, self.params[k - 1], &self.last, p, &mut self.predicted);
        self.matcher.reorder(&self.last, &self.predicted, values);
        for (branch, &z) in self.branches.iter_mut().zip(values.iter()) {
            branch.push((p, z));
        }
        std::mem::swap(&mut self.before, &mut self.last);
        self.last.copy_from_slice(values);
    }

    fn finish(self) -> RootLocus {
        RootLocus { branches: self.branches }
    }
}

/// Damping factor `ζ* = −Re λ / |Im λ|` of an oscillatory root (`Im λ ≠ 0`);
/// `None` for a real root or a non-finite value. Positive means decaying
/// oscillation; for a lightly damped mode it is close to the damping ratio.
pub fn damping_factor(root: Complex64) -> Option<f64> {
    (root.im != 0.0 && root.re.is_finite() && root.im.is_finite()).then(|| -root.re / root.im.abs())
}
