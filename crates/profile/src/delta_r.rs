//! The rolling-radius-difference function `Δr(y) = r_right − r_left` of a
//! wheelset on its track, tabulated against the lateral displacement `y`
//! (both in millimetres) and linearly interpolated between the points.
//!
//! Sign convention (EN 15302): `y` positive towards the right wheel, so a
//! wheelset that centres itself has `Δr < 0` left of its equilibrium and
//! `Δr > 0` right of it. Between points `Δr` is linear; outside the table it is
//! not defined (nothing is extrapolated).

use crate::table::{self, InputError, TableKind};
use std::path::Path;

const KIND: TableKind = TableKind { columns: ["y_mm", "dr_mm"], value_name: "dr_mm", min_span_mm: 0.2 };

/// A tabulated `Δr(y)`: strictly increasing `y`, at least three points.
#[derive(Clone, Debug, PartialEq)]
pub struct DeltaR {
    y: Vec<f64>,
    dr: Vec<f64>,
    lines: Vec<usize>,
}

impl DeltaR {
    /// Reads CSV text (header `y_mm,dr_mm`); `source` names it in messages.
    ///
    /// # Errors
    /// Every problem listed in the crate documentation, with its line.
    pub fn parse(text: &str, source: &str) -> Result<DeltaR, InputError> {
        let t = table::parse(text, source, KIND)?;
        Ok(DeltaR { y: t.y, dr: t.v, lines: t.lines })
    }

    /// Reads a CSV file (see [`DeltaR::parse`]).
    ///
    /// # Errors
    /// The file cannot be read, or [`DeltaR::parse`] refuses it.
    pub fn from_file(path: impl AsRef<Path>) -> Result<DeltaR, InputError> {
        let t = table::read(path.as_ref(), KIND)?;
        Ok(DeltaR { y: t.y, dr: t.v, lines: t.lines })
    }

    /// From `(y, Δr)` points in millimetres, validated like a file (the "line" of a
    /// problem is the 1-based index of the point).
    ///
    /// # Errors
    /// As [`DeltaR::parse`].
    pub fn from_points(points: &[(f64, f64)]) -> Result<DeltaR, InputError> {
        let t = table::from_points(points, KIND)?;
        Ok(DeltaR { y: t.y, dr: t.v, lines: t.lines })
    }

    /// Lateral displacements of the points (mm), increasing.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// `Δr` at the points (mm).
    pub fn dr(&self) -> &[f64] {
        &self.dr
    }

    /// The input line of each point.
    pub fn lines(&self) -> &[usize] {
        &self.lines
    }

    /// The tabulated range `(y_first, y_last)`.
    pub fn range(&self) -> (f64, f64) {
        (self.y[0], self.y[self.y.len() - 1])
    }

    /// Index `i` of the interval `[y_i, y_{i+1}]` holding `y` (clamped to the table).
    pub(crate) fn segment(&self, y: f64) -> usize {
        self.y.partition_point(|&node| node <= y).clamp(1, self.y.len() - 1) - 1
    }

    /// `Δr(y)` on interval `i`, linear between its end points.
    pub(crate) fn on_segment(&self, i: usize, y: f64) -> f64 {
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        self.dr[i] + (self.dr[i + 1] - self.dr[i]) * (y - y0) / (y1 - y0)
    }

    /// `Δr(y)`, or `None` outside the table.
    pub fn at(&self, y: f64) -> Option<f64> {
        let (first, last) = self.range();
        (first..=last).contains(&y).then(|| self.on_segment(self.segment(y), y))
    }
}
