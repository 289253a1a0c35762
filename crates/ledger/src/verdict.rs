//! Verdicts and the result record of one claim.

use serde::Serialize;
use std::fmt;

/// The outcome of checking a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// An exact polynomial identity with the derived expression.
    Identity,
    /// Agrees with the derived expression to leading order (in a stated limit).
    Approximation,
    /// A number reproduced from the paper's raw physical data within its printed precision.
    Reproduced,
    /// A number reproduced only from the paper's own rounded intermediates.
    ReproducedViaIntermediates,
    /// A qualitative statement confirmed by computation.
    Confirmed,
    /// Does not hold: see the diagnosis.
    Discrepancy,
    /// Cannot be checked here (the reason is given).
    NotCheckable,
}

impl Verdict {
    /// The kebab-case name used in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Identity => "identity",
            Verdict::Approximation => "approximation",
            Verdict::Reproduced => "reproduced",
            Verdict::ReproducedViaIntermediates => "reproduced-via-intermediates",
            Verdict::Confirmed => "confirmed",
            Verdict::Discrepancy => "discrepancy",
            Verdict::NotCheckable => "not-checkable",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Everything the check of one claim found.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimResult {
    /// Stable citation ID.
    pub id: String,
    /// Where it stands in the paper.
    pub source: String,
    /// Report topic.
    pub topic: String,
    /// Kind of statement.
    pub kind: crate::claims::ClaimKind,
    /// One-line description.
    pub title: String,
    /// The printed statement.
    pub printed: String,
    /// Unit of a printed number.
    pub unit: Option<String>,
    /// Numbers: the value from the raw physical data. Formulas: the derived side evaluated at the example.
    pub computed_raw: Option<f64>,
    /// Numbers: the value from the paper's printed intermediates. Formulas: the printed side evaluated at the
    /// example (raw data), so that `rel_error` is the error of the printed formula there.
    pub computed_intermediates: Option<f64>,
    /// Relative error of the printed value (numbers) or of the printed formula at the example.
    pub rel_error: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
    /// Cause of a discrepancy, when one is found (a hypothesis), or why a claim is not checkable.
    pub diagnosis: Option<String>,
    /// A discrepancy more likely caused by the OCR copy than by the paper.
    pub ocr_suspect: bool,
    /// The derived expression (plain text).
    #[serde(skip)]
    pub derived_text: Option<String>,
    /// The derived expression (LaTeX).
    #[serde(skip)]
    pub derived_latex: Option<String>,
    /// The printed expression as read (LaTeX).
    #[serde(skip)]
    pub printed_latex: Option<String>,
    /// Check lines for the report (identity test, numeric test, eigenvalue cross-check).
    #[serde(skip)]
    pub checks: Vec<String>,
    /// How the OCR text was read, and notes.
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Formats a float to `digits` significant figures, stably (for snapshots and reports).
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-4..=6).contains(&magnitude) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let s = format!("{:.*}", decimals, x);
    if s.starts_with("-0") && s.trim_start_matches(['-', '0', '.']).is_empty() { s[1..].to_owned() } else { s }
}

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn significant_figures() {
        assert_eq!(sig(94.72817, 6), "94.7282");
        assert_eq!(sig(-89.0412, 5), "-89.041");
        assert_eq!(sig(0.000123456, 3), "0.000123");
        assert_eq!(sig(2.5e-9, 3), "2.50e-9");
        assert_eq!(sig(0.0, 3), "0");
    }
}
