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
        messages.iter().any(|m| m.contains("nonlinear: wrong type: expected a table, found an integer (3)")),
        "{messages:?}"
    );
}

#[test]
fn every_problem_is_named_with_key_value_and_reason() {
    let cases: &[(&str, &str)] = &[
        (
            "[nonlinear]\ncreep_law = \"shen_hedrick_elkins\"\nfriction_coefficient = 0.0\n",
            "nonlinear.friction_coefficient: value must be positive, found 0.0",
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
        ("[nonlinear]\ncreep_law = 2\n", "nonlinear.creep_law: wrong type: expected a string, found an integer (2)"),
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
            "nonlinear.flange_stiffness: missing required key (flange_clearance and flange_stiffness go together",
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
            "nonlinear.ramp_rate: value must be positive, found 0.0",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = nan\n",
            "value must be a finite number, found NaN",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nreport_speeds = [40.0, -1.0]\n",
            "nonlinear.report_speeds: element 2: value must be positive, found -1.0",
        ),
        (
            "[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nbranch_steps = 2.5\n",
            "nonlinear.branch_steps: found 2.5: must be a whole number from 4 to 400",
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

/// The port onto raildyn's reader: unknown keys of the vehicle and of the table are named together
/// up to raildyn's limit and the rest counted once, each table's accepted keys listed once.
#[test]
fn unknown_keys_are_named_once_and_counted_with_the_vehicles() {
    let limit = raildyn::vehicle::MAX_UNKNOWN_KEYS_NAMED;
    let vehicle_unknown = 5;
    let table_unknown = 30;
    let mut text = with_table("[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\n");
    for i in 0..table_unknown {
        text.push_str(&format!("zz_nonsense_{i} = 1\n"));
    }
    let top: String = (0..vehicle_unknown).map(|i| format!("qq_nonsense_{i} = 1\n")).collect();
    let text = format!("{top}{text}");
    let messages = problems(&text);
    let named = messages.iter().filter(|m| m.contains("nonsense_") && m.contains("unknown key")).count();
    assert_eq!(named, limit, "{messages:?}");
    let more = format!("and {} more unknown keys", vehicle_unknown + table_unknown - limit);
    assert_eq!(messages.iter().filter(|m| m.contains("more unknown key")).count(), 1, "{messages:?}");
    assert!(messages.iter().any(|m| m.ends_with(&more)), "expected {more:?} in {messages:?}");
    let listed = messages.iter().filter(|m| m.contains("in [nonlinear]")).count();
    assert!(listed <= 1, "the table's accepted keys listed {listed} times: {messages:?}");
    // The vehicle's unknown keys come first, as raildyn orders them.
    let first = messages.iter().position(|m| m.contains("qq_nonsense_")).unwrap();
    let table = messages.iter().position(|m| m.contains("zz_nonsense_")).unwrap();
    assert!(first < table, "{messages:?}");
    // Below the limit, each is named, none counted.
    let few = with_table("[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nzz_a = 1\nzz_b = 2\n");
    let messages = problems(&few);
    assert!(messages.iter().any(|m| m.starts_with("test.toml: nonlinear.zz_a: unknown key")), "{messages:?}");
    assert!(messages.iter().any(|m| m.starts_with("test.toml: nonlinear.zz_b: unknown key")), "{messages:?}");
    assert!(!messages.iter().any(|m| m.contains("more unknown key")), "{messages:?}");
}

/// The port: a whole-file problem (syntax, size, an unreadable path) is raildyn's, said once.
#[test]
fn whole_file_problems_are_raildyns() {
    let broken = with_table("[nonlinear]\ncreep_law = \"cubic\n");
    let ours = problems(&broken);
    let theirs: Vec<String> = raildyn::Vehicle::from_toml_str(&broken, "test.toml")
        .unwrap_err()
        .to_string()
        .lines()
        .map(str::to_owned)
        .collect();
    assert_eq!(ours, theirs);
    assert!(ours.len() == 1 && ours[0].contains("TOML syntax error at line"), "{ours:?}");
    let huge = format!("{}\n# {}\n", with_table(""), "x".repeat(raildyn::vehicle::MAX_FILE_BYTES));
    let ours = problems(&huge);
    assert!(ours.len() == 1 && ours[0].contains("a vehicle file is at most"), "{ours:?}");
    let missing = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/no-such-vehicle.toml");
    let error = HuntingVehicle::from_file(&missing).unwrap_err().to_string();
    assert!(error.contains("no-such-vehicle.toml: cannot read the file"), "{error}");
    // A whole number out of range is named with the number as written.
    let messages =
        problems(&with_table("[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nbranch_steps = 500\n"));
    assert!(
        messages.iter().any(|m| m.contains("nonlinear.branch_steps: found 500: must be a whole number from 4 to 400")),
        "{messages:?}"
    );
    let messages =
        problems(&with_table("[nonlinear]\ncreep_law = \"cubic\"\nfriction_coefficient = 0.3\nbranch_steps = \"9\"\n"));
    assert!(
        messages.iter().any(|m| m.contains(
            "nonlinear.branch_steps: wrong type: expected a whole number from 4 to 400, found the string \"9\""
        )),
        "{messages:?}"
    );
}
