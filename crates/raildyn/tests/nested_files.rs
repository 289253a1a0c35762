//! Nested vehicle files: every problem at once, keyed `table.key`, with suggestions;
//! tables that do not belong to the kind; the nested wheelset equals the flat one.

use raildyn::units::UnitSystem;
use raildyn::vehicle::{ProblemKind, VehicleSpec};
use raildyn::{Vehicle, VehicleKind};

fn vehicles(name: &str) -> String {
    format!("{}/../../vehicles/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn coach_text() -> String {
    std::fs::read_to_string(vehicles("passenger-coach.toml")).unwrap()
}

#[test]
fn every_problem_is_reported_at_once() {
    let text = "wheelset_mass = 3.0\nzzz = 1\n".to_owned()
        + &coach_text()
            .replace("k_lateral = 5.0e6", "k_latral = 5.0e6")
            .replace("mass = 2500.0", "mass = -2500.0")
            .replace("semi_spacing = 8.5", "semi_spacing = \"far\"")
            .replace("units = \"si\"", "units = \"metric\"")
        + "\nqqqqqqq = 1\n";
    let error = Vehicle::from_toml_str(&text, "coach.toml").unwrap_err();
    let message = error.to_string();
    let kinds: Vec<(&str, &ProblemKind)> = error.problems.iter().map(|p| (p.key.as_str(), &p.kind)).collect();
    assert!(kinds.iter().any(|(k, p)| *k == "units" && matches!(p, ProblemKind::UnknownUnits { .. })), "{message}");
    assert!(
        kinds.iter().any(|(k, p)| *k == "primary.k_latral"
            && matches!(p, ProblemKind::UnknownKey { suggestion: Some(s) } if s == "k_lateral")),
        "{message}"
    );
    assert!(kinds.iter().any(|(k, p)| *k == "primary.k_lateral" && matches!(p, ProblemKind::MissingKey { .. })));
    assert!(kinds.iter().any(|(k, p)| *k == "frame.mass" && matches!(p, ProblemKind::NotPositive { .. })));
    assert!(kinds.iter().any(|(k, p)| *k == "body.semi_spacing" && matches!(p, ProblemKind::WrongType { .. })));
    assert!(
        kinds.iter().any(|(k, p)| *k == "wheelset_mass"
            && matches!(p, ProblemKind::UnknownKey { suggestion: Some(s) } if s == "[wheelset] mass")),
        "{message}"
    );
    assert!(message.contains("zzz: unknown key; the accepted keys are model, units, reference_speed and the tables"));
    assert!(
        message.contains("body.qqqqqqq: unknown key; the accepted keys are mass, yaw_inertia, semi_spacing in [body]")
    );
    assert!(message.lines().all(|l| l.starts_with("coach.toml: ")), "{message}");
}

#[test]
fn a_table_of_another_kind_is_named() {
    let text = std::fs::read_to_string(vehicles("freight-wagon.toml")).unwrap()
        + "\n[frame]\nmass = 1.0\nyaw_inertia = 1.0\nsemi_wheelbase = 1.0\n";
    let error = Vehicle::from_toml_str(&text, "wagon.toml").unwrap_err();
    assert_eq!(error.problems.len(), 1, "{error}");
    assert_eq!(error.problems[0].key, "frame");
    assert!(matches!(error.problems[0].kind, ProblemKind::NotInModel { model: "two_axle_vehicle", .. }));
    assert!(error.to_string().contains("does not belong to a two_axle_vehicle file"), "{error}");
}

#[test]
fn missing_tables_and_overlapping_bogies() {
    let text = coach_text()
        .replace("[secondary]", "[secondary_suspension]")
        .replace("semi_spacing = 8.5", "semi_spacing = 1.0");
    let error = Vehicle::from_toml_str(&text, "coach.toml").unwrap_err();
    let keys: Vec<&str> = error.problems.iter().map(|p| p.key.as_str()).collect();
    assert!(keys.contains(&"secondary"), "{error}");
    assert!(keys.contains(&"secondary_suspension"), "{error}");
    assert!(error.problems.iter().any(|p| matches!(p.kind, ProblemKind::BogiesOverlap { .. })), "{error}");
}

#[test]
fn syntax_errors_keep_their_line() {
    let error = Vehicle::from_toml_str("model = \"bogie_vehicle\"\n[wheel_rail\n", "bad.toml").unwrap_err();
    assert!(matches!(error.problems[0].kind, ProblemKind::Syntax { line: Some(2), .. }), "{error}");
}

#[test]
fn nested_wheelset_reads_as_the_flat_one() {
    let flat = VehicleSpec::from_file(vehicles("wickens-wheelset-si.toml")).unwrap();
    let nested = format!(
        "model = \"wheelset\"\nunits = \"si\"\nreference_speed = {:?}\n[wheel_rail]\nrolling_radius = {:?}\n\
         contact_half_distance = {:?}\ntread_radius = {:?}\nrail_head_radius = {:?}\ncontact_angle = {:?}\n\
         axle_load = {:?}\ncreep_longitudinal = {:?}\ncreep_lateral = {:?}\n[wheelset]\nmass = {:?}\n\
         yaw_inertia = {:?}\n[primary]\nhalf_span = {:?}\nk_longitudinal = {:?}\nk_lateral = {:?}\n",
        flat.reference_speed(),
        flat.rolling_radius(),
        flat.contact_half_distance(),
        flat.tread_radius().to_f64(),
        flat.rail_head_radius(),
        flat.contact_angle(),
        flat.axle_load(),
        flat.creep_longitudinal(),
        flat.creep_lateral(),
        flat.wheelset_mass(),
        flat.wheelset_yaw_inertia(),
        flat.suspension_half_span(),
        flat.k_longitudinal(),
        flat.k_lateral(),
    );
    assert_eq!(Vehicle::from_toml_str(&nested, "nested.toml").unwrap(), Vehicle::Paper(flat));
}

#[test]
fn files_round_trip_through_either_unit_system() {
    for name in ["passenger-coach.toml", "flexible-bogie.toml", "freight-wagon.toml"] {
        let Vehicle::Assembly(spec) = Vehicle::from_file(vehicles(name)).unwrap() else { panic!("{name}") };
        let again = Vehicle::from_toml_str(&spec.to_toml_string(), name).unwrap();
        assert_eq!(again, Vehicle::Assembly(spec.clone()));
        let imperial = spec.to_units(UnitSystem::Imperial);
        assert!(Vehicle::from_toml_str(&imperial.to_toml_string(), name).is_ok());
        assert_eq!(imperial.kind(), spec.kind());
    }
    assert_eq!(VehicleKind::from_name("bogie_vehicle"), Some(VehicleKind::BogieVehicle));
}

#[test]
fn flat_files_keep_working() {
    for name in ["wickens-wheelset.toml", "wickens-bogie.toml", "wickens-wheelset-si.toml"] {
        let vehicle = Vehicle::from_file(vehicles(name)).unwrap();
        assert_eq!(vehicle, Vehicle::Paper(VehicleSpec::from_file(vehicles(name)).unwrap()));
    }
}

/// Issue #12's unknown-key flood, in the nested format: every unknown key of a table repeated that
/// table's accepted keys, so the message grew with the file (40,000 keys: megabytes of stderr). As
/// in the flat format, the first few are named, the rest counted, and each list of accepted keys is
/// given once.
#[test]
fn many_unknown_keys_in_a_nested_file_are_named_once_and_counted() {
    use raildyn::vehicle::MAX_UNKNOWN_KEYS_NAMED;
    let top: String = (0..20_000).map(|i| format!("junk_top_{i} = 1\n")).collect();
    let primary: String = (0..20_000).map(|i| format!("junk_{i} = 1\n")).collect();
    let text = top + &coach_text().replacen("[primary]", &format!("[primary]\n{primary}"), 1);
    assert!(text.len() < raildyn::vehicle::MAX_FILE_BYTES, "the file must pass the size limit");
    let error = Vehicle::from_toml_str(&text, "coach.toml").unwrap_err();
    let unknown = |p: &&raildyn::vehicle::Problem| {
        matches!(p.kind, ProblemKind::UnknownKey { .. } | ProblemKind::UnknownNestedKey { .. })
    };
    let named = error.problems.iter().filter(unknown).count();
    assert_eq!(named, MAX_UNKNOWN_KEYS_NAMED, "{error}");
    let more: Vec<_> =
        error.problems.iter().filter(|p| matches!(p.kind, ProblemKind::MoreUnknownKeys { .. })).collect();
    assert_eq!(more.len(), 1, "{error}");
    assert_eq!(more[0].kind, ProblemKind::MoreUnknownKeys { count: 40_000 - MAX_UNKNOWN_KEYS_NAMED });
    let message = error.to_string();
    for list in ["the accepted keys are model, units", "k_lateral, k_yaw"] {
        assert!(message.matches(list).count() <= 1, "`{list}` is listed more than once:\n{message}");
    }
    assert!(message.contains("the accepted keys are"), "{message}");
    assert!(message.len() < 6_000, "the message grows with the file: {} bytes", message.len());
    // Every problem that is not an unknown key is still reported (none here).
    assert!(error.problems.iter().all(|p| unknown(&p) || matches!(p.kind, ProblemKind::MoreUnknownKeys { .. })));
}
