//! Golden snapshots of the verification: every verdict and value, every derived expression.
//!
//! This file lives in `golden/` beside its snapshots on purpose: cargo-insta looks for pending
//! snapshots (`*.snap.new`) in the folder of each test target's source file, so `cargo insta
//! review`, `pending-snapshots` and `accept` find `golden/` (see `tests/insta_workflow.rs`).
//! A change shows up as a reviewable diff; CI (`INSTA_UPDATE=no`) fails on drift.

use std::path::Path;

fn verification() -> ledger::Verification {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root");
    ledger::run(&ledger::Inputs::under(root)).expect("verification runs")
}

#[test]
fn verdicts_and_expressions_match_golden() {
    let v = verification();
    assert!(v.errors.is_empty(), "checks that failed to run: {:?}", v.errors);
    insta::with_settings!({ snapshot_path => ".", omit_expression => true }, {
        insta::assert_snapshot!("verdicts", v.verdict_snapshot());
        insta::assert_snapshot!("expressions", v.expression_snapshot());
    });
    // insta compares contents with trailing whitespace trimmed and ignores the header; `cargo xtask
    // verify --check` compares the whole file. Both must agree: the stored files must be exactly
    // what insta writes and what `Verification::golden_files` describes.
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").join("golden");
    for (name, body) in v.golden_files() {
        let stored = std::fs::read_to_string(golden.join(name)).expect("stored snapshot");
        assert!(
            stored == body,
            "golden/{name}: header or whitespace differs from the canonical form; \
             run `cargo xtask verify` and `cargo insta accept`"
        );
    }
    // The reports hold what the snapshots do not: each check's supporting numbers (a region's
    // fractions, a time integration's step ratio, …). `cargo xtask verify --check` compares them;
    // so does this, so that the crates' own tests (what cargo-mutants runs) see a change in them.
    let derivations = golden.parent().expect("workspace root").join("derivations");
    for (path, body) in ledger::report::render(&v) {
        let stored = std::fs::read_to_string(derivations.join(&path)).unwrap_or_default();
        assert!(stored == body, "derivations/{path} is not what the verification writes; run `cargo xtask verify`");
    }
}
