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
    /// Where the passage stands in the OCR copy and the journal: `OCR line N, journal p. a–b`.
    pub locator: Option<String>,
    /// The passage verbatim from the OCR copy, where the printed statement differs from it.
    pub ocr: Option<String>,
    /// How the OCR text was read where it is ambiguous (kept apart from the verbatim printed text).
    #[serde(skip)]
    pub reading: Option<String>,
    /// Notes.
    #[serde(skip)]
    pub notes: Vec<String>,
    /// The root-cause claim this discrepancy follows from.
    pub follows: Option<String>,
    /// The IDs of the assumptions it rests on.
    #[serde(skip)]
    pub assumptions: Vec<String>,
}

impl ClaimResult {
    /// The grade of a discrepancy: a formula, a number off beyond its rounding, a number off by at
    /// most one unit in its last printed digit (a rounding-level slip), or a statement.
    pub fn grade(&self) -> Option<&'static str> {
        if self.verdict != Verdict::Discrepancy {
            return None;
        }
        use crate::claims::ClaimKind as K;
        Some(match self.kind {
            K::Formula | K::Equation | K::Inequality | K::Matrix => "formula",
            K::Value => match (crate::claims::printed_number(&self.printed), self.computed_raw) {
                (Some(p), Some(x)) if (x - p.value).abs() <= 2.0 * p.half_unit * (1.0 + 1e-9) => "rounding-level",
                _ => "number beyond rounding",
            },
            K::Qualitative | K::Figure => "statement",
        })
    }
}

pub use sigfig::sig;

#[cfg(test)]
mod mutation_kills {
    use super::*;
    use crate::claims::ClaimKind;

    /// A value claim printed as `printed` whose raw-data computation gave `computed`, found a discrepancy.
    fn value_discrepancy(printed: &str, computed: f64) -> ClaimResult {
        ClaimResult {
            id: "T-VALUE".into(),
            source: String::new(),
            topic: String::new(),
            kind: ClaimKind::Value,
            title: String::new(),
            printed: printed.into(),
            unit: None,
            computed_raw: Some(computed),
            computed_intermediates: None,
            rel_error: None,
            verdict: Verdict::Discrepancy,
            diagnosis: None,
            ocr_suspect: false,
            derived_text: None,
            derived_latex: None,
            printed_latex: None,
            checks: vec![],
            locator: None,
            ocr: None,
            reading: None,
            notes: vec![],
            follows: None,
            assumptions: vec![],
        }
    }

    /// The rule is "at most one unit of the last printed digit off". A value exactly one unit off in
    /// decimal is a hair more in binary (0.4 − 0.3 = 0.10000000000000003 > 0.1): the rule's slack of
    /// 1e-9 relative is what keeps it rounding-level. Computed by hand: printed "0.3", its unit 0.1;
    /// 0.4 is one unit off, 0.4000001 more than one.
    #[test]
    fn a_value_exactly_one_printed_unit_off_is_rounding_level() {
        let (printed, computed) = (0.3_f64, 0.4_f64);
        assert!(computed - printed > 0.1, "the binary difference this test is about");
        assert_eq!(value_discrepancy("0.3", 0.4).grade(), Some("rounding-level"));
        assert_eq!(value_discrepancy("0.3", 0.2).grade(), Some("rounding-level"));
        assert_eq!(value_discrepancy("250", 251.0).grade(), Some("rounding-level"));
        assert_eq!(value_discrepancy("0.3", 0.4000001).grade(), Some("number beyond rounding"));
        assert_eq!(value_discrepancy("250", 251.001).grade(), Some("number beyond rounding"));
    }
}
