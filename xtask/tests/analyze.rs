//! `cargo xtask analyze` as a user runs it: exit statuses, messages, and no non-finite number in the output.

use std::path::Path;
mod common;
use common::{root, scratch, xtask};

/// The paper's wheelset with `key = value` replaced.
fn wheelset_with(dir: &Path, key: &str, value: &str) -> String {
    let text = std::fs::read_to_string(root().join("vehicles/wickens-wheelset.toml")).expect("paper wheelset");
    let text: String = text
        .lines()
        .map(
            |l| if l.split('=').next().map(str::trim) == Some(key) { format!("{key} = {value}") } else { l.to_owned() },
        )
        .collect::<Vec<_>>()
        .join("\n");
    let path = dir.join(format!("{key}.toml"));
    std::fs::write(&path, text).expect("write vehicle");
    path.display().to_string()
}

fn json_numbers(j: &serde_json::Value, out: &mut Vec<f64>) {
    match j {
        serde_json::Value::Number(n) => out.push(n.as_f64().expect("f64")),
        serde_json::Value::Array(a) => a.iter().for_each(|x| json_numbers(x, out)),
        serde_json::Value::Object(o) => o.values().for_each(|x| json_numbers(x, out)),
        _ => {}
    }
}

#[test]
fn huge_creep_coefficients_give_no_nan_or_infinity() {
    // Issue #12: creep_longitudinal = creep_lateral = 1e160 gave NaN and ±inf sensitivities with exit 0.
    let dir = scratch("huge-creep");
    let text = std::fs::read_to_string(wheelset_with(&dir, "creep_longitudinal", "1e160")).expect("written");
    let text = text.replace("creep_lateral = 3.0e6", "creep_lateral = 1e160");
    let path = dir.join("huge.toml");
    std::fs::write(&path, text).expect("write");
    let json = dir.join("huge.json");
    let (code, stdout, stderr) = xtask(&[
        "analyze",
        &path.display().to_string(),
        "--json",
        &json.display().to_string(),
        "--out",
        &dir.join("report").display().to_string(),
    ]);
    for text in [&stdout, &stderr] {
        for bad in ["NaN", "inf"] {
            assert!(!text.contains(bad), "`{bad}` in the output:\n{stdout}\n{stderr}");
        }
    }
    if code == 0 {
        let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("json");
        let mut numbers = Vec::new();
        json_numbers(&j, &mut numbers);
        assert!(numbers.iter().all(|x| x.is_finite()));
        let report = std::fs::read_to_string(dir.join("report/report.md")).expect("report");
        assert!(!report.contains("NaN") && !report.contains("inf |"), "{report}");
    } else {
        assert_eq!(code, 1, "{stderr}");
        assert!(stderr.starts_with("error: "), "{stderr}");
    }
}

#[test]
fn methods_that_disagree_exit_3_unless_allowed_and_say_which_is_trusted() {
    // Issue #12: creep_lateral = 3e-24 gives 112.68 ft/s (Hurwitz) against 4.148 ft/s (eigenvalues), with exit 0.
    let dir = scratch("disagree");
    let path = wheelset_with(&dir, "creep_lateral", "3e-24");
    let json = dir.join("d.json").display().to_string();
    let out = dir.join("report").display().to_string();
    let (code, stdout, stderr) = xtask(&["analyze", &path, "--json", &json, "--out", &out]);
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("json");
    assert_eq!(j["methods_agree"], serde_json::Value::Bool(false), "{stdout}");
    // The exact evaluation of the Hurwitz conditions confirms the Hurwitz root as the loss of stability.
    assert_eq!(j["trusted_method"], serde_json::Value::String("hurwitz".into()), "{stdout}");
    assert_eq!(code, 3, "{stdout}{stderr}");
    assert!(stderr.contains("disagree") && stderr.contains("--allow-disagreement"), "{stderr}");
    assert!(stderr.contains("trusted") || stderr.contains("trust neither"), "{stderr}");
    let report = std::fs::read_to_string(dir.join("report/report.md")).expect("report");
    assert!(report.contains("disagree"), "{report}");
    let (code, _, stderr) = xtask(&["analyze", &path, "--out", &out, "--allow-disagreement"]);
    assert_eq!(code, 0, "{stderr}");
}

/// A sweep point where the methods disagree is an error status too, naming the point (before, the
/// table said "no" and the run exited 0).
#[test]
fn a_sweep_with_a_disagreeing_point_exits_3_unless_allowed() {
    let dir = scratch("sweep-disagree");
    let out = dir.join("report").display().to_string();
    let sweep = "creep_lateral=3e-24:3e6:2";
    let (code, stdout, stderr) = xtask(&["analyze", "vehicles/wickens-wheelset.toml", "--out", &out, "--sweep", sweep]);
    assert_eq!(code, 3, "{stdout}{stderr}");
    assert!(stderr.contains("disagree at 1 of the sweep's 2 points (creep_lateral=3e-24)"), "{stderr}");
    let table = std::fs::read_to_string(dir.join("report/sweep-creep_lateral.md")).expect("table");
    assert_eq!(table.matches("| no |").count(), 1, "{table}");
    let (code, _, stderr) =
        xtask(&["analyze", "vehicles/wickens-wheelset.toml", "--out", &out, "--sweep", sweep, "--allow-disagreement"]);
    assert_eq!(code, 0, "{stderr}");
}

/// A key the file computes from its contact (Kalker's f′, a Δr table's or a profile pair's δ₀)
/// cannot be swept: the file itself may not give it, and the sweep would silently replace the
/// computed value (before, the Δr and Kalker cases ran and exited 0; found by a bad-input hunt).
#[test]
fn a_sweep_of_a_key_the_file_computes_is_refused() {
    let dir = scratch("sweep-computed");
    let out = dir.join("report");
    for (vehicle, sweep, source) in [
        ("vehicles/worn-wheelset-dr.toml", "contact_angle=0.01:0.05:3", "delta_r_file"),
        ("vehicles/wickens-wheelset-kalker.toml", "creep_lateral=1e6:3e6:3", "creep = \"kalker\""),
        ("vehicles/s1002-60e1-wheelset.toml", "wheel_rail.contact_angle=0.01:0.05:3", "profile pair"),
        ("vehicles/s1002-60e1-wheelset.toml", "tread_radius=0.4:0.6:3", "profile pair"),
    ] {
        let (code, stdout, stderr) =
            xtask(&["analyze", vehicle, "--out", &out.display().to_string(), "--sweep", sweep]);
        assert_eq!(code, 1, "{vehicle} {sweep}: {stdout}{stderr}");
        assert!(stderr.contains("this file computes") && stderr.contains(source), "{vehicle} {sweep}: {stderr}");
        assert!(!out.exists(), "{vehicle} {sweep}: a report was written");
    }
}

#[test]
fn sweep_messages_name_the_point_and_never_say_nan() {
    let (code, _, stderr) =
        xtask(&["analyze", "vehicles/wickens-wheelset.toml", "--sweep", "k_lateral=1e308:-1e308:3"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(!stderr.contains("NaN"), "{stderr}");
    assert!(stderr.contains("sweep point 1 of 3") && stderr.contains("k_lateral"), "{stderr}");
    let (code, _, stderr) =
        xtask(&["analyze", "vehicles/wickens-wheelset.toml", "--sweep", "k_lateral=1:2:18446744073709551616"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("too large") && !stderr.contains("not a whole number"), "{stderr}");
}

#[test]
fn every_sweep_row_is_the_analysis_of_its_own_value() {
    // The points run in parallel; each row must still hold its own point's result. Seven distinct
    // speeds, each compared with a separate `analyze` of the file edited to that value, catch any
    // permutation of the rows (a reversal keeps the middle row, so one row alone would not).
    let dir = scratch("sweep-order");
    let out = dir.join("sweep");
    let (code, _, stderr) = xtask(&[
        "analyze",
        "vehicles/wickens-wheelset.toml",
        "--sweep",
        "k_lateral=1e5:1e6:7",
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let table = std::fs::read_to_string(out.join("sweep-k_lateral.md")).expect("sweep table");
    let rows: Vec<(f64, f64)> = table
        .lines()
        .skip(2)
        .map(|r| {
            let cells: Vec<&str> = r.split('|').map(str::trim).collect();
            (cells[1].parse().expect("value"), cells[2].parse().expect("critical speed"))
        })
        .collect();
    assert_eq!(rows.len(), 7, "{table}");
    for (i, (value, speed)) in rows.iter().enumerate() {
        assert_eq!(*value, 1e5 + 1.5e5 * i as f64, "row {i} is in sweep order: {table}");
        let point = dir.join(format!("point-{i}"));
        std::fs::create_dir_all(&point).expect("point folder");
        let file = wheelset_with(&point, "k_lateral", &format!("{value}"));
        let json = point.join("a.json");
        let (code, _, stderr) = xtask(&[
            "analyze",
            &file,
            "--json",
            &json.display().to_string(),
            "--out",
            &point.join("r").display().to_string(),
        ]);
        assert_eq!(code, 0, "{stderr}");
        let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("json");
        let alone = j["critical_speed"].as_f64().expect("critical speed");
        // The table prints 7 significant digits: half a unit in the 7th digit.
        assert!(((speed - alone) / alone).abs() <= 5e-7, "row {i}: {speed} in the sweep, {alone} alone");
    }
    let speeds: Vec<f64> = rows.iter().map(|r| r.1).collect();
    assert!(speeds.windows(2).all(|w| (w[1] - w[0]).abs() > 1e-3 * w[0]), "distinct speeds: {speeds:?}");
}

#[test]
fn out_naming_an_existing_file_says_so_in_a_sentence() {
    let dir = scratch("out-file");
    let file = dir.join("taken");
    std::fs::write(&file, "x").expect("write");
    let (code, _, stderr) = xtask(&["analyze", "vehicles/wickens-wheelset.toml", "--out", &file.display().to_string()]);
    assert_eq!(code, 1);
    assert!(stderr.contains("is an existing file, not a folder"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).expect("file"), "x");
}

#[test]
fn terminal_output_gives_every_quantity_its_unit_and_no_rounding_noise() {
    let dir = scratch("units");
    let json = dir.join("a.json").display().to_string();
    let (code, stdout, stderr) = xtask(&[
        "analyze",
        "vehicles/wickens-wheelset.toml",
        "--json",
        &json,
        "--out",
        &dir.join("r").display().to_string(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let line = |name: &str| stdout.lines().find(|l| l.contains(name)).unwrap_or_else(|| panic!("{name}: {stdout}"));
    assert!(line("kinematic wavelength").trim_end().ends_with(" ft"), "{stdout}");
    assert!(line("critical frequency").contains(" Hz"), "{stdout}");
    assert!(line("critical speed (Hurwitz)").contains(" ft/s"), "{stdout}");
    assert!(line("maximum damping ratio").contains("dimensionless"), "{stdout}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("json");
    let s = j["sensitivities"].as_object().expect("sensitivities");
    assert!(!s.contains_key("reference_speed"), "V₀ only scales the groups: {s:?}");
    for (k, v) in s {
        let v = v.as_f64().expect("number");
        assert!(v == 0.0 || v.abs() > 1e-12, "{k}: rounding noise {v} reported instead of 0");
    }
    assert!(j["modes"].as_array().is_some_and(|m| !m.is_empty()), "the modes are in the JSON");
    for key in ["minimum_damping_ratio", "min_damping_threshold", "methods_agree", "approx_relative_error_undamped"] {
        assert!(j.get(key).is_some(), "missing {key}");
    }
}
