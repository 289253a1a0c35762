//! A vehicle whose values leave double precision is refused with a message that names the inputs
//! at fault, their values and the problem — not an intermediate quantity (issue #12).

use analysis::{Analyzer, Options};
use raildyn::vehicle::VehicleSpec;
use std::path::Path;

fn wheelset_with(changes: &[(&str, f64)]) -> VehicleSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/wickens-wheelset.toml");
    let mut t: toml::Table =
        VehicleSpec::from_file(&path).expect("vehicle file").to_toml_string().parse().expect("toml");
    for (k, v) in changes {
        t.insert((*k).into(), toml::Value::Float(*v));
    }
    VehicleSpec::from_toml_str(&t.to_string(), "wheelset").expect("a valid file: the range is the analysis's limit")
}

#[test]
fn huge_creep_coefficients_are_named_with_their_values() {
    let spec = wheelset_with(&[("creep_longitudinal", 1e160), ("creep_lateral", 1e160)]);
    let error = Analyzer::new(spec.model())
        .expect("analyzer")
        .analyze(&spec, &Options::default())
        .expect_err("1e160 lb creep coefficients are refused");
    assert!(
        error.starts_with("creep_longitudinal = 1e160 and creep_lateral = 1e160 are out of range: "),
        "the message names the inputs and values first: {error}"
    );
    assert!(error.contains("orders of magnitude") && error.contains("overflows double precision"), "{error}");
    assert!(!error.contains("NaN") && !error.contains("inf"), "{error}");
}

#[test]
fn the_paper_wheelset_is_not_out_of_range() {
    let spec = wheelset_with(&[]);
    let a = Analyzer::new(spec.model()).expect("analyzer").analyze(&spec, &Options::default()).expect("analysis");
    assert!(!a.sensitivities.is_empty());
}
