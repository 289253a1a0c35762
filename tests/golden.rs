//! Golden snapshots of the verification: every verdict and value, every derived expression.
//! A change shows up as a reviewable diff (`cargo insta review`); CI (`INSTA_UPDATE=no`) fails on drift.

use std::path::Path;

fn verification() -> ledger::Verification {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root");
    ledger::run(&ledger::Inputs::under(root)).expect("verification runs")
}

#[test]
fn verdicts_and_expressions_match_golden() {
    let v = verification();
    assert!(v.errors.is_empty(), "checks that failed to run: {:?}", v.errors);
    insta::with_settings!({ snapshot_path => "../golden", omit_expression => true }, {
        insta::assert_snapshot!("verdicts", v.verdict_snapshot());
        insta::assert_snapshot!("expressions", v.expression_snapshot());
    });
}
