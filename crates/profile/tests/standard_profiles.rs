//! The standard profiles of `profile::standard` checked against what their published definitions
//! imply but do not state: the eight published sections of S1002 join without a step or a kink
//! at their bounds (a mistyped coefficient would open one), its flange is 28 mm high at 55 mm
//! from the taping line; the 60E1 head's last arc meets its 1:20 flank tangentially (to the
//! rounding of the published breakpoints) and the head is symmetric. The shipped CSV files are
//! what the generators write.

use profile::contact::Profile;
use profile::standard;

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn s1002_sections_join_continuously_and_smoothly() {
    let f = standard::s1002_depth;
    let h = 1e-7;
    for &b in &standard::s1002_bounds()[1..8] {
        let (left, right) = (f(b - h), f(b + h));
        let slope_left = (f(b - h) - f(b - 1e-4)) / (1e-4 - h);
        let slope_right = (f(b + 1e-4) - f(b + h)) / (1e-4 - h);
        println!("s = {b}: step {:.3e} mm, kink {:.3e}", right - left, slope_right - slope_left);
        // Printed precision: 10 significant digits per coefficient. Section C's terms are large
        // (Σ|c_k s^k| ≈ 1e6 mm at s = −35) and cancel, so its ends can step by up to half a unit
        // of the 10th digit of that sum; elsewhere the terms are of the order of the result.
        let c_terms: f64 = standard::S1002_SECTION_C.iter().enumerate().map(|(k, c)| c * b.abs().powi(k as i32)).sum();
        let tolerance = if b == -35.0 || b == -26.0 { 5e-10 * c_terms } else { 1e-5 };
        assert!((right - left).abs() < tolerance, "a step of {} mm at s = {b} (allowed {tolerance})", right - left);
        assert!((slope_right - slope_left).abs() < 2e-3, "a kink of {} at s = {b}", slope_right - slope_left);
    }
    assert_eq!(f(0.0), 0.0, "the taping line is on the nominal rolling circle");
    assert_eq!(f(-55.0), 28.0, "flange height");
    let highest = (0..=13000).map(|k| -70.0 + k as f64 * 0.01).map(f).fold(f64::MIN, f64::max);
    assert!((highest - 28.0).abs() < 1e-9, "{highest}");
}

#[test]
fn the_60e1_head_meets_its_flank_tangentially() {
    let arcs = standard::rail_60e1_arcs();
    let last = arcs[2];
    // Slope angle of the R 13 arc where it ends, against the 1:20 flank's atan(20).
    let phi = ((last.end - last.centre.0) / last.radius).asin();
    let flank = 20.0f64.atan();
    println!("R13 ends at {:.4}°, flank {:.4}°", phi.to_degrees(), flank.to_degrees());
    assert!((phi - flank).abs() < 0.05f64.to_radians(), "{} vs {}", phi.to_degrees(), flank.to_degrees());
    // Each arc ends where the next begins, at the same height (tangency makes the slopes agree).
    for k in 0..2 {
        let (a, b) = (arcs[k], arcs[k + 1]);
        let z =
            |arc: standard::RailArc, y: f64| arc.centre.1 + (arc.radius.powi(2) - (y - arc.centre.0).powi(2)).sqrt();
        assert!((z(a, a.end) - z(b, a.end)).abs() < 1e-9, "arc {k}");
    }
    for y in [0.0, 5.0, 15.0, 30.0, 36.5] {
        assert_eq!(standard::rail_60e1_height(y), standard::rail_60e1_height(-y));
    }
    assert_eq!(standard::rail_60e1_height(0.0), 0.0);
}

#[test]
fn the_shipped_files_are_what_the_generators_write() {
    for (name, text) in standard::shipped_files().expect("generated") {
        let path = root().join("vehicles/profiles").join(name);
        let shipped = std::fs::read_to_string(&path).expect("shipped");
        assert!(
            shipped == text,
            "{} differs from the generator; run `cargo run -p profile --example standard_profiles -- vehicles/profiles`",
            path.display()
        );
        Profile::parse(&shipped, name).expect("readable by the profile reader");
    }
}

#[test]
fn circular_arcs_that_are_no_tread_on_a_rail_head_are_refused() {
    let ok = standard::circular_arcs(300.0, 150.0, 0.05, 1435.0, 1360.0, 14.0, 0.5).expect("a valid pair");
    // l from the construction: half the gauge, less the contact's offset from the gauge point.
    assert!(ok.half_contact_distance_mm > 700.0 && ok.half_contact_distance_mm < 1435.0 / 2.0 + 70.0);
    for (r, rr, delta, depth, spacing, word) in [
        (150.0, 150.0, 0.05, 14.0, 0.5, "must exceed"),
        (300.0, -1.0, 0.05, 14.0, 0.5, "must exceed"),
        (300.0, 150.0, 2.0, 14.0, 0.5, "contact angle"),
        (300.0, 150.0, f64::NAN, 14.0, 0.5, "contact angle"),
        (300.0, 150.0, 0.05, 175.0, 0.5, "no track"),
        (300.0, 150.0, 0.05, 14.0, 0.0, "spacing"),
    ] {
        let e = standard::circular_arcs(r, rr, delta, 1435.0, 1360.0, depth, spacing).expect_err("refused");
        assert!(e.message.contains(word), "{r} {rr} {delta} {depth} {spacing}: {}", e.message);
    }
}
