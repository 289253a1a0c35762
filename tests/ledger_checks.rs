//! The ledger covers the paper, and its checks can fail (mutation guard).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

#[test]
fn ledger_covers_every_numbered_equation() {
    let ledger = ledger::claims::load(&root().join("derivations/claims.toml")).expect("ledger parses");
    for n in 1..=44 {
        let tags = [format!("eq. ({n})"), format!("eq. ({n}a)"), format!("eq. ({n}b)")];
        let covered = ledger.claims.iter().any(|c| tags.iter().any(|t| c.source.contains(t.as_str())));
        assert!(covered, "no claim cites eq. ({n})");
    }
}

/// Runs the verification on a mutated copy of the ledger.
fn run_with_ledger(tag: &str, text: &str) -> ledger::Verification {
    let dir = std::env::temp_dir().join(format!("railstab-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("claims.toml");
    std::fs::write(&path, text).expect("write mutated ledger");
    let mut inputs = ledger::Inputs::under(&root());
    inputs.ledger = path;
    ledger::run(&inputs).expect("verification runs")
}

fn verdict(v: &ledger::Verification, id: &str) -> ledger::Verdict {
    v.results.iter().find(|r| r.id == id).map(|r| r.verdict).expect("claim present")
}

#[test]
fn mutated_printed_value_and_formula_change_the_verdicts() {
    let original = std::fs::read_to_string(root().join("derivations/claims.toml")).expect("ledger");
    let baseline = run_with_ledger("baseline", &original);
    assert_eq!(verdict(&baseline, "W65-V-WS-VCRIT"), ledger::Verdict::ReproducedViaIntermediates);
    assert_eq!(verdict(&baseline, "W65-EQ15"), ledger::Verdict::Identity);
    // One printed number and one printed coefficient changed.
    let mutated = original.replace("printed = \"94.9\"", "printed = \"96.2\"").replace(
        "printed = \"nu_c^2 = (mu_p*eps1 + mu*eps2bb)/(j*mu_p + mu)\"",
        "printed = \"nu_c^2 = (mu_p*eps1 + mu*eps2bb)/(j*mu_p + 2*mu)\"",
    );
    let v = run_with_ledger("mutated", &mutated);
    assert_eq!(verdict(&v, "W65-V-WS-VCRIT"), ledger::Verdict::Discrepancy);
    assert_eq!(verdict(&v, "W65-EQ15"), ledger::Verdict::Discrepancy);
}

#[test]
fn json_has_the_documented_shape() {
    let v = run_with_ledger("json", &std::fs::read_to_string(root().join("derivations/claims.toml")).expect("ledger"));
    let j = v.to_json();
    let claims = j["claims"].as_array().expect("claims array");
    assert_eq!(claims.len(), v.results.len());
    for key in [
        "id",
        "source",
        "kind",
        "printed",
        "unit",
        "computed_raw",
        "computed_intermediates",
        "rel_error",
        "verdict",
        "diagnosis",
    ] {
        assert!(claims[0].get(key).is_some(), "missing {key}");
    }
    let vcrit = claims.iter().find(|c| c["id"] == "W65-V-WS-VCRIT").expect("vcrit");
    assert!(vcrit["computed_raw"].as_f64().is_some_and(|x| (x - 94.73).abs() < 0.01));
}
