//! The claims ledger as data: `derivations/claims.toml`.
//!
//! Every claim carries a stable ID (`W65-…`), where it stands in the paper,
//! what the paper prints (a formula in the parser's syntax, or a number with
//! its unit — the printed precision sets the tolerance) and what it is
//! checked against (a derived expression or a computed quantity).

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The whole ledger file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ledger {
    /// Bibliographic data.
    pub paper: Paper,
    /// The paper's own printed, rounded intermediate values, per example.
    pub intermediates: BTreeMap<String, Intermediates>,
    /// The assumptions the claims rest on, cited by ID in every claim's report section.
    #[serde(default, rename = "assumption")]
    pub assumptions: Vec<Assumption>,
    /// Statements of the paper deliberately not claimed, with the reason (listed in the index).
    #[serde(default)]
    pub left_out: Vec<LeftOut>,
    /// The claims, in ledger order.
    #[serde(rename = "claim")]
    pub claims: Vec<Claim>,
}

/// A statement of the paper that is deliberately not a claim.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct LeftOut {
    /// Where it stands and what it says.
    pub what: String,
    /// Why it is not claimed.
    pub why: String,
}

/// One assumption of the paper's model.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Assumption {
    /// Stable ID (`A1`, …).
    pub id: String,
    /// The assumption, with where the paper states it.
    pub text: String,
    /// Which claims rest on it: `all`, or `large-creep` (the claims that are approximations for large μ, μ′).
    pub applies: String,
}

/// The paper.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Paper {
    /// Title.
    pub title: String,
    /// Author.
    pub author: String,
    /// Year.
    pub year: u32,
    /// Journal reference.
    pub journal: String,
    /// The journal's first and last page.
    pub pages: [u32; 2],
    /// The lines of the OCR copy at whose end the text breaks off mid-sentence and continues after
    /// a page break (or a figure placed at a page boundary): the OCR copy has no page numbers, so
    /// these bound the journal page of a line (see [`Paper::page_bounds`]).
    #[serde(default)]
    pub page_breaks: Vec<u32>,
}

impl Paper {
    /// The journal pages a passage starting on OCR line `line` can be on: every listed break before
    /// it moves the first possible page on by one, every break at or after it moves the last
    /// possible page back by one (the breaks not visible in the OCR copy stay unknown).
    pub fn page_bounds(&self, line: u32) -> (u32, u32) {
        let before = self.page_breaks.iter().filter(|b| **b < line).count() as u32;
        let after = self.page_breaks.len() as u32 - before;
        (self.pages[0] + before, self.pages[1] - after)
    }
}

/// Printed intermediate values of one example.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Intermediates {
    /// Where they are printed.
    pub source: String,
    /// Symbol → printed value (as text, so the precision is kept).
    pub values: BTreeMap<String, String>,
}

/// What kind of statement a claim is.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClaimKind {
    /// `lhs = rhs`, compared with a derived expression.
    Formula,
    /// `expr = 0`: the zero set is compared (equal up to a non-zero factor).
    Equation,
    /// `expr > 0`, compared with a derived condition up to a positive factor.
    Inequality,
    /// A 2×2 matrix of equations of motion.
    Matrix,
    /// A printed number.
    Value,
    /// A statement checked by a computed predicate.
    Qualitative,
    /// What the text says a figure shows, checked on the figure's computed data.
    Figure,
}

/// One claim of the paper.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Stable citation ID.
    pub id: String,
    /// Where it stands in the paper.
    pub source: String,
    /// Report topic.
    pub topic: String,
    /// Kind of statement.
    pub kind: ClaimKind,
    /// One-line description.
    pub title: String,
    /// The printed statement: `lhs = rhs` or an expression (formula kinds), a number (values),
    /// or the sentence (qualitative).
    #[serde(default)]
    pub printed: String,
    /// For matrices: the printed rows.
    #[serde(default)]
    pub matrix: Vec<Vec<String>>,
    /// The line of the OCR copy (`wickens-1965.txt`) where the claim's passage starts (0: not located).
    #[serde(default)]
    pub line: u32,
    /// The passage verbatim from the OCR copy, where the printed statement as entered here (a
    /// formula in the parser's syntax, a number, an abridged sentence) differs from it.
    #[serde(default)]
    pub ocr: String,
    /// How the OCR text was read, where it is ambiguous.
    #[serde(default)]
    pub reading: String,
    /// Name of the derived expression it is compared with.
    #[serde(default)]
    pub derived: String,
    /// Definitions substituted into the printed side first (`delta1 = "mu*w + zeta1"`).
    #[serde(default, rename = "where")]
    pub definitions: BTreeMap<String, String>,
    /// Assumptions under which the printed form is meant (`f_p = "f"`).
    #[serde(default)]
    pub assume: BTreeMap<String, String>,
    /// For approximations: the symbols that are large.
    #[serde(default)]
    pub large: Vec<String>,
    /// Reduce modulo the critical-point relations of this model (`wheelset` or `bogie`).
    #[serde(default)]
    pub at_critical: String,
    /// For values: the computed quantity.
    #[serde(default)]
    pub quantity: String,
    /// For values: the unit.
    #[serde(default)]
    pub unit: String,
    /// For figure claims: the figure (`fig4`, `fig6`, `fig7`, `fig8`).
    #[serde(default)]
    pub figure: String,
    /// For qualitative claims: the computed predicate.
    #[serde(default)]
    pub predicate: String,
    /// Free-text note for the report.
    #[serde(default)]
    pub note: String,
    /// For a value that the paper computes by one of its own formulas: the ID of that
    /// formula claim, whose printed side is evaluated at the printed intermediates.
    #[serde(default)]
    pub formula: String,
    /// Compare only these powers of `s` (e.g. `[0, 1]`: "the coefficients of order one and zero").
    #[serde(default)]
    pub coefficients: Vec<u32>,
    /// True when a discrepancy is more likely a defect of the OCR copy than of the paper.
    #[serde(default)]
    pub ocr_suspect: bool,
    /// The claim whose discrepancy this one follows from (a number computed from an already-wrong
    /// number): it is grouped under that root cause and counted once.
    #[serde(default)]
    pub follows: String,
    /// Derived expressions shown evaluated at the example as the intermediate steps of a
    /// multi-step result.
    #[serde(default)]
    pub steps: Vec<String>,
    /// Assumptions (IDs of the ledger's list) this claim rests on beyond those that apply to all
    /// claims or follow from `large` (e.g. `A5` for a statement the paper makes for large creep).
    #[serde(default)]
    pub rests_on: Vec<String>,
    /// Why the claim cannot be checked here (then it is `not-checkable`).
    #[serde(default)]
    pub not_checkable: String,
}

/// Reads and parses the ledger file.
pub fn load(path: &Path) -> Result<Ledger, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    parse(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses ledger text; checks that IDs are unique.
pub fn parse(text: &str) -> Result<Ledger, String> {
    let ledger: Ledger = toml::from_str(text).map_err(|e| e.to_string())?;
    let mut seen = std::collections::BTreeSet::new();
    for c in &ledger.claims {
        if !seen.insert(c.id.as_str()) {
            return Err(format!("claim ID {} is used twice", c.id));
        }
        if let Some(a) = c.rests_on.iter().find(|a| !ledger.assumptions.iter().any(|x| &x.id == *a)) {
            return Err(format!("claim {}: `rests_on` names {a}, which is not in the list of assumptions", c.id));
        }
        if !c.not_checkable.is_empty() {
            continue;
        }
        // Each kind is checked against something named in its claim: say so when it is not.
        let (field, value, meaning) = match c.kind {
            ClaimKind::Formula | ClaimKind::Equation | ClaimKind::Inequality | ClaimKind::Matrix => {
                ("derived", &c.derived, "the derived expression it is checked against")
            }
            ClaimKind::Qualitative => ("predicate", &c.predicate, "the computed predicate that decides it"),
            ClaimKind::Figure => ("figure", &c.figure, "the figure whose data decide it"),
            ClaimKind::Value => continue,
        };
        if value.trim().is_empty() {
            return Err(format!("claim {}: `{field}` is missing or empty; it names {meaning}", c.id));
        }
    }
    Ok(ledger)
}

/// The number of decimal places and significant figures of a printed number, and its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrintedNumber {
    /// The value.
    pub value: f64,
    /// Half a unit in the last printed digit.
    pub half_unit: f64,
}

/// Reads `"12.3"` as 12.3 ± 0.05, `"250"` as 250 ± 0.5, `"-7.25"` as −7.25 ± 0.005.
pub fn printed_number(text: &str) -> Option<PrintedNumber> {
    let t = text.trim();
    let value: f64 = t.parse().ok()?;
    let mantissa = t.split(['e', 'E']).next()?;
    let exponent: i32 = t.split(['e', 'E']).nth(1).map_or(Some(0), |e| e.parse().ok())?;
    let decimals = mantissa.split('.').nth(1).map_or(0, str::len) as i32;
    Some(PrintedNumber { value, half_unit: 0.5 * 10f64.powi(exponent - decimals) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_precision() {
        assert!((printed_number("12.3").unwrap().half_unit - 0.05).abs() < 1e-15);
        let p = printed_number("250").unwrap();
        assert_eq!((p.value, p.half_unit), (250.0, 0.5));
        let p = printed_number("-7.25").unwrap();
        assert!((p.half_unit - 0.005).abs() < 1e-15);
        assert!(printed_number("abc").is_none());
    }
}
