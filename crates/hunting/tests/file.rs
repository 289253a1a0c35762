//! The `[nonlinear]` table: the example files read, and every bad input named.

use hunting::{CreepLaw, HuntingVehicle};
use std::path::Path;

fn example(file: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    std::fs::read_to_string(path).unwrap()
}

/// The example wheelset with its `[nonlinear]` table replaced by `table`.
fn with_table(table: &str) -> String {
    let text = example("hunting-wheelset.toml");
    let start = text.find("\n[nonlinear]").unwrap() + 1;
    format!("{}{table}", &text[..start])
}

fn problems(text: &str) -> Vec<String> {
    match HuntingVehicle::from_toml_str(text, "test.toml") {
        Ok(_) => Vec::new(),
        Err(e) => e.to_string().lines().map(str::to_owned).collect(),
    }
}

#[test]
fn example_files_read_and_raildyn_leaves_the_table_alone() {
    for file in ["hunting-wheelset.toml", "hunting-coach.toml"] {
        let text = example(file);
        let read = HuntingVehicle::from_toml_str(&text, file).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read.nonlinear.nonlinearity.creep_law, CreepLaw::ShenHedrickElkins);
        assert_eq!(read.nonlinear.nonlinearity.friction_coefficient, 0.3);
        // The linear analysis reads the same file, ignoring the table.
        let plain = raildyn::Vehicle::from_toml_str(&text, file).unwrap();
        assert_eq!(plain, read.vehicle);
    }
    // A flat file of the paper's kind takes the table too.
    let flat = example("wickens-wheelset.toml") + "\n[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.25\n";
    let read = HuntingVehicle::from_toml_str(&flat, "flat.toml").unwrap();
    assert_eq!(read.nonlinear.nonlinearity.creep_law, CreepLaw::Cubic);
    // A `nonlinear` key that is not a table stays an unknown key for raildyn.
    let wrong = example("wickens-wheelset.toml") + "\nnonlinear = 3\n";
    assert!(raildyn::Vehicle::from_toml_str(&wrong, "x.toml").is_err());
    let messages = problems(&wrong);
    assert!(
        messages.iter().any(|m| m.contains("nonlinear: wrong type: expected a table, found the integer 3")),
        "{messages:?}"
    );
}

#[test]
fn every_problem_is_named_with_key_value_and_reason() {
    let cases: &[(&str, &str)] = &[
        (
            "[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\nfriction_coefficient = 0.0\n",
            "nonlinear.friction_coefficient: the friction coefficient μ must be positive, found 0.0",
        ),
        (
            "[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\nfriction_coefficient = -0.3\n",
            "must be positive, found -0.3",
        ),
        (
            "[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\n",
            "nonlinear.friction_coefficient: missing required key (μ, required by creep_law = \"shen_hedrick_elkins\")",
        ),
        ("[nonlinear]\ncreep_law = \"linear\"\nfriction_coefficient = 0.3\n", "the linear creep law does not saturate"),
        (
            "[nonlinear]\ncreep_law = \"shen-hedrick-elkins\"\nfriction_coefficient = 0.3\n",
            "unknown creep law \"shen-hedrick-elkins\" (did you mean \"shen_hedrick_elkins\"?)",
        ),
        ("[nonlinear]\ncreep_law = 2\n", "nonlinear.creep_law: wrong type: expected a string, found the integer 2"),
        ("[nonlinear]\nfriction_coefficient = 0.3\n", "nonlinear.creep_law: missing required key"),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nflange_clearance = -0.001\nflange_stiffness = 1e7\n",
            "nonlinear.flange_clearance: a negative flange clearance (-0.001 m) is an overlap",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nflange_clearance = 0.0\nflange_stiffness = 1e7\n",
            "keeps the flange always in contact",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nflange_clearance = 0.01\n",
            "nonlinear.flange_stiffness: missing: flange_clearance and flange_stiffness go together",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nflange_clearance = 0.01\nflange_stiffness = \"stiff\"\n",
            "nonlinear.flange_stiffness: wrong type: expected a number, found the string \"stiff\"",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coeficient = 0.3\n",
            "nonlinear.friction_coeficient: unknown key; did you mean `friction_coefficient`?",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nspeed_range = [80.0, 20.0]\n",
            "nonlinear.speed_range: expected two increasing speeds [lowest, highest] m/s, found [80.0, 20.0]",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nramp_rate = 0\n",
            "nonlinear.ramp_rate: the ramp rate (a deceleration) must be positive, found 0.0",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = nan\n",
            "value must be a finite number, found NaN",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nreport_speeds = [40.0, -1.0]\n",
            "nonlinear.report_speeds: element 2: a speed must be positive, found -1.0",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nbranch_steps = 2.5\n",
            "nonlinear.branch_steps: expected a whole number from 4 to 400, found the number 2.5",
        ),
        ("", "nonlinear: missing table [nonlinear]"),
    ];
    for (table, expected) in cases {
        let messages = problems(&with_table(table));
        assert!(messages.iter().any(|m| m.contains(expected)), "{table}: expected {expected:?} in {messages:?}");
        assert!(messages.iter().all(|m| m.starts_with("test.toml: ")), "{messages:?}");
    }
    // Several problems at once, together with the vehicle's own.
    let text = with_table("[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = -1\nramp_rate = -2\n")
        .replace("mass = 1500.0", "mass = -1500.0");
    let messages = problems(&text);
    assert!(messages.len() >= 3, "{messages:?}");
    assert!(messages.iter().any(|m| m.contains("wheelset.mass")), "{messages:?}");
}
