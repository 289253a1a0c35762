//! Provenance of every claim against the OCR copy of the paper: each verbatim passage (`ocr`, or
//! the printed sentence of a statement where no `ocr` is given) occurs in the copy, starting at the
//! claim's `line`, whitespace normalised and nothing else; the page breaks the ledger lists are
//! exactly the mid-sentence breaks of the copy.
//!
//! The copy is `../shared/paper/wickens-1965.txt` beside the workspace, or the file named by
//! `RAILSTAB_PAPER_OCR`. It is not part of the repository; without it this test fails and says so.

use ledger::claims::{ClaimKind, Ledger, load};
use std::path::PathBuf;

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ledger() -> Ledger {
    load(&workspace().join("derivations/claims.toml")).expect("the ledger loads")
}

fn paper_lines() -> Vec<String> {
    let path = std::env::var_os("RAILSTAB_PAPER_OCR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join("../shared/paper/wickens-1965.txt"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "the OCR copy of the paper is needed to check the ledger's provenance: {}: {e} (set RAILSTAB_PAPER_OCR to its path)",
            path.display()
        )
    });
    text.split('\n').map(str::to_owned).collect()
}

/// The copy with every run of whitespace made one space, and for each byte of it the line (1-based).
fn normalised(lines: &[String]) -> (String, Vec<u32>) {
    let (mut text, mut line_of) = (String::new(), Vec::new());
    for (k, line) in lines.iter().enumerate() {
        for word in line.split_whitespace() {
            if !text.is_empty() {
                text.push(' ');
                line_of.push(k as u32 + 1);
            }
            text.push_str(word);
            line_of.extend(std::iter::repeat_n(k as u32 + 1, word.len()));
        }
    }
    (text, line_of)
}

fn squash(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn every_verbatim_passage_occurs_in_the_copy_at_its_line() {
    let ledger = ledger();
    let (text, line_of) = normalised(&paper_lines());
    let mut problems = Vec::new();
    for c in &ledger.claims {
        if c.line == 0 {
            problems.push(format!("{}: no `line` locating it in the OCR copy", c.id));
            continue;
        }
        // A statement's printed sentence is verbatim unless an `ocr` passage is given; a formula, a
        // matrix or a number is entered in the parser's syntax, so it needs the `ocr` passage.
        let passage = if !c.ocr.is_empty() {
            &c.ocr
        } else if matches!(c.kind, ClaimKind::Qualitative | ClaimKind::Figure) {
            &c.printed
        } else {
            problems.push(format!("{}: a {:?} claim needs its verbatim `ocr` passage", c.id, c.kind));
            continue;
        };
        let wanted = squash(passage);
        let starts: Vec<u32> = text.match_indices(&wanted).map(|(i, _)| line_of[i]).collect();
        if starts.is_empty() {
            problems.push(format!("{}: {:?} does not occur in the OCR copy", c.id, wanted));
        } else if !starts.contains(&c.line) {
            problems.push(format!("{}: found starting on line(s) {starts:?}, not on line {}", c.id, c.line));
        }
        // A printed number is part of its passage.
        if c.kind == ClaimKind::Value && !squash(&c.ocr).contains(c.printed.trim()) {
            problems.push(format!("{}: the printed value {} is not in its passage", c.id, c.printed));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_listed_page_breaks_are_the_copys_mid_sentence_breaks() {
    let lines = paper_lines();
    let start = lines.iter().position(|l| l.trim() == "INTRODUCTION").expect("the INTRODUCTION heading");
    let end = lines.iter().position(|l| l.trim() == "REFERENCES").expect("the REFERENCES heading");
    let prose = |l: &str| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with("$$") && !t.starts_with("FIG.")
    };
    let mut found = Vec::new();
    for k in start..end {
        let line = lines[k].trim();
        if !prose(line) || !line.chars().last().is_some_and(char::is_alphanumeric) {
            continue;
        }
        // The next line of text, past blank lines and figure captions placed in the break.
        let next = lines[k + 1..end].iter().map(|l| l.trim()).find(|l| !l.is_empty() && !l.starts_with("FIG."));
        if next.is_some_and(|n| {
            !n.starts_with("$$") && n.chars().next().is_some_and(|c| c.is_lowercase() || c.is_ascii_digit())
        }) {
            found.push(k as u32 + 1);
        }
    }
    let ledger = ledger();
    assert_eq!(ledger.paper.page_breaks, found, "the ledger's page_breaks against the copy's mid-sentence breaks");
    assert_eq!(ledger.paper.pages, [319, 341]);
}

#[test]
fn page_bounds_count_the_breaks_on_each_side() {
    let p = ledger().paper;
    let n = p.page_breaks.len() as u32;
    // Before the first break: p. 319 up to 341 − n; after the last: 319 + n up to p. 341.
    assert_eq!(p.page_bounds(1), (319, 341 - n));
    assert_eq!(p.page_bounds(10_000), (319 + n, 341));
    // A line just after the first break has passed one of them.
    assert_eq!(p.page_bounds(p.page_breaks[0] + 1), (320, 341 - n + 1));
}
