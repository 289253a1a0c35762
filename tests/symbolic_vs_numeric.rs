//! Symbolic against numeric: the Hurwitz root of the derived model against the eigenvalue
//! crossing at the paper's printed non-dimensional values, and `analyze` against `verify`.

use analysis::Analyzer;
use raildyn::evaluate::Bindings;
use raildyn::vehicle::VehicleSpec;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

/// The printed intermediates of the example wheelset, read from the ledger (the printed side).
fn printed_wheelset_groups() -> Bindings {
    let ledger = ledger::claims::load(&root().join("derivations/claims.toml")).expect("ledger");
    let mut b: Bindings =
        ledger.intermediates["wheelset"].values.iter().map(|(k, v)| (k.clone(), v.parse().expect("number"))).collect();
    let total = b["eps2"] + b["eps2b"];
    b.insert("eps2bb".into(), total);
    b.insert("zeta1".into(), 0.0);
    b.insert("zeta2".into(), 0.0);
    b
}

#[test]
fn hurwitz_root_and_eigenvalue_crossing_agree_at_the_printed_values() {
    let model = raildyn::wheelset().expect("derives");
    let b = printed_wheelset_groups();
    let cp = raildyn::stability::undamped_critical_point(&model).expect("critical point");
    let hurwitz = raildyn::stability::evaluate_in_groups(&cp.speed_sq, &b).expect("evaluates").sqrt();
    let g0 = raildyn::stability::undamped(&model.grouped);
    let crossing =
        raildyn::stability::critical_speed_from_eigenvalues(&g0, &b, 0.05, 5.0).expect("scan").expect("a crossing");
    assert!(
        ((crossing.parameter - hurwitz) / hurwitz).abs() < 1e-10,
        "Hurwitz {hurwitz} vs eigenvalues {}",
        crossing.parameter
    );
    // The crossing frequency is ν_c = √(p₁/p₃).
    let nu = raildyn::stability::evaluate_in_groups(&cp.frequency_sq, &b).expect("evaluates").sqrt();
    assert!(((crossing.frequency - nu) / nu).abs() < 1e-9, "{} vs {nu}", crossing.frequency);
}

#[test]
fn analyze_reproduces_verify_for_the_paper_vehicles() {
    let v = ledger::run(&ledger::Inputs::under(&root())).expect("verification");
    let computed = |id: &str| v.results.iter().find(|r| r.id == id).and_then(|r| r.computed_raw).expect("value");
    for (file, id) in
        [("vehicles/wickens-wheelset.toml", "W65-V-WS-VCRIT"), ("vehicles/wickens-bogie.toml", "W65-V-BG-VCRIT")]
    {
        let spec = VehicleSpec::from_file(root().join(file)).expect("vehicle");
        let a = Analyzer::new(spec.model())
            .expect("analyzer")
            .analyze(&spec, &analysis::Options::default())
            .expect("analysis");
        let (x, y) = (a.critical_speed.expect("critical speed"), computed(id));
        assert!(((x - y) / y).abs() < 1e-9, "{file}: analyze {x} vs verify {y}");
        let e = a.critical_speed_eigen.expect("eigen crossing");
        assert!(((x - e) / x).abs() < 1e-9, "{file}: Hurwitz {x} vs eigenvalues {e}");
    }
}

#[test]
fn si_and_imperial_files_give_the_same_analysis() {
    let read = |f: &str| VehicleSpec::from_file(root().join(f)).expect("vehicle");
    let (imperial, si) = (read("vehicles/wickens-wheelset.toml"), read("vehicles/wickens-wheelset-si.toml"));
    let analyzer = Analyzer::new(imperial.model()).expect("analyzer");
    let options = analysis::Options::default();
    let (a, b) =
        (analyzer.analyze(&imperial, &options).expect("imperial"), analyzer.analyze(&si, &options).expect("si"));
    let ft = 0.3048;
    let (x, y) = (a.critical_speed.expect("speed") * ft, b.critical_speed.expect("speed"));
    assert!(((x - y) / y).abs() < 1e-9, "{x} m/s vs {y} m/s");
    // The wavelength of each file against Klingel's formula 2π√(r₀l/λ), λ = Rδ₀/(R − R′), evaluated in
    // that file's own units (not one analysis converted into the other).
    let wavelength = |x: &analysis::Analysis| x.kinematic_wavelength.expect("the paper's models have one");
    for (spec, analysed) in [(&imperial, &a), (&si, &b)] {
        let r = spec.tread_radius().finite().expect("profiled");
        let lambda = r * spec.contact_angle() / (r - spec.rail_head_radius());
        let klingel = std::f64::consts::TAU * (spec.rolling_radius() * spec.contact_half_distance() / lambda).sqrt();
        assert!(((wavelength(analysed) - klingel) / klingel).abs() < 1e-12, "{} vs {klingel}", wavelength(analysed));
    }
    assert!(((wavelength(&a) * ft - wavelength(&b)) / wavelength(&b)).abs() < 1e-6);
    // Sensitivities are dimensionless: the same in both systems, and derived = finite differences.
    for (k, s) in &a.sensitivities {
        assert!((s - b.sensitivities[k]).abs() < 1e-7, "{k}: {s} vs {}", b.sensitivities[k]);
        if let Some(fd) = a.sensitivities_fd.get(k) {
            assert!((s - fd).abs() < 1e-5 * (1.0 + s.abs()), "{k}: derived {s} vs finite differences {fd}");
        }
    }
}
