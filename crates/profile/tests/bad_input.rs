//! Every malformed Δr table is refused with a message that names the line.

use profile::DeltaR;

fn refused(text: &str) -> (Option<usize>, String) {
    let e = DeltaR::parse(text, "dr.csv").expect_err("must be refused");
    let shown = e.to_string();
    assert!(shown.starts_with("dr.csv"), "{shown}");
    (e.line, shown)
}

#[test]
fn not_a_function_of_y() {
    let (line, m) = refused("y_mm,dr_mm\n-1,-0.1\n0,0\n# comment\n0,0.2\n1,0.1\n");
    assert_eq!(line, Some(5));
    assert!(m.contains("not a function") && m.contains("line 3"), "{m}");
}

#[test]
fn duplicate_rows() {
    let (line, m) = refused("y_mm,dr_mm\n-1,-0.1\n0,0\n1,0.1\n1,0.1\n");
    assert_eq!(line, Some(5));
    assert!(m.contains("duplicate") && m.contains("line 4"), "{m}");
}

#[test]
fn fewer_than_three_points() {
    let (line, m) = refused("# two points only\ny_mm,dr_mm\n-1,-0.1\n1,0.1\n");
    assert_eq!(line, None);
    assert!(m.contains("2 data rows") && m.contains("at least 3"), "{m}");
}

#[test]
fn nan_and_infinity() {
    let (line, m) = refused("y_mm,dr_mm\n-1,-0.1\n0,NaN\n1,0.1\n");
    assert_eq!(line, Some(3));
    assert!(m.contains("dr_mm") && m.contains("finite"), "{m}");
    let (line, _) = refused("y_mm,dr_mm\n-1,-0.1\ninf,0\n1,0.1\n");
    assert_eq!(line, Some(3));
    let d = DeltaR::from_points(&[(0.0, 0.0), (1.0, f64::NAN), (2.0, 1.0)]).expect_err("NaN point");
    assert_eq!(d.line, Some(2));
}

#[test]
fn non_monotone_grid() {
    let (line, m) = refused("y_mm,dr_mm\n-2,-0.2\n-1,-0.1\n1,0.1\n0,0\n2,0.2\n");
    assert_eq!(line, Some(5));
    assert!(m.contains("non-monotone") && m.contains("line 4"), "{m}");
}

#[test]
fn a_decreasing_grid_is_accepted_in_reverse() {
    let dr = DeltaR::parse("y_mm,dr_mm\n2,0.2\n0,0\n-2,-0.2\n", "dr.csv").expect("monotone, decreasing");
    assert_eq!(dr.y(), &[-2.0, 0.0, 2.0]);
    assert_eq!(dr.lines(), &[4, 3, 2]);
}

#[test]
fn values_that_look_like_metres() {
    let (line, m) = refused("y_mm,dr_mm\n-0.012,-0.0006\n0,0\n0.01,0.0005\n");
    assert_eq!(line, Some(2), "the line with the largest |y|");
    assert!(m.contains("metres") && m.contains("millimetres"), "{m}");
}

#[test]
fn header_fields_and_numbers() {
    let (line, m) = refused("# Δr of wheelset 7\ny,dr\n0,0\n");
    assert_eq!(line, Some(2));
    assert!(m.contains("y_mm,dr_mm"), "{m}");
    let (line, m) = refused("y_mm,dr_mm\n-1,-0.1\n0,0,7\n1,0.1\n");
    assert_eq!(line, Some(3));
    assert!(m.contains("3 fields"), "{m}");
    let (line, m) = refused("y_mm,dr_mm\n-1,-0.1\n0,zero\n1,0.1\n");
    assert_eq!(line, Some(3));
    assert!(m.contains("`zero` is not a number"), "{m}");
    let (line, m) = refused("# only comments\n\n");
    assert_eq!(line, None);
    assert!(m.contains("no header"), "{m}");
}

#[test]
fn comments_blank_lines_and_trailing_comments_are_ignored() {
    let dr = DeltaR::parse("# source: synthetic\n\ny_mm, dr_mm  # header\n-1, -0.1\n\n0,0 # centre\n1,0.1\n", "dr.csv")
        .expect("valid");
    assert_eq!(dr.y().len(), 3);
    assert_eq!(dr.lines(), &[4, 6, 7]);
}

#[test]
fn profiles_are_refused_the_same_way() {
    use profile::contact::Profile;
    let e = Profile::parse("y_mm,dr_mm\n0,0\n1,0\n2,0\n", "rail.csv").expect_err("wrong header");
    assert!(e.to_string().contains("rail.csv: line 1") && e.to_string().contains("y_mm,z_mm"), "{e}");
    let e = Profile::parse("y_mm,z_mm\n-0.03,0\n0,0.0001\n0.03,0\n", "rail.csv").expect_err("metres");
    assert!(e.to_string().contains("metres"), "{e}");
    let e = Profile::parse("y_mm,z_mm\n0,0\n2,1\n1,0.5\n", "wheel.csv").expect_err("turns back");
    assert_eq!(e.line, Some(4));
}

/// A device that never ends (`/dev/zero` reports a size of 0) is read only up to the limit and
/// refused, as a Δr table and as a profile.
#[test]
fn an_endless_device_is_refused_after_the_limit() {
    let zero = std::path::Path::new("/dev/zero");
    if !zero.exists() {
        return;
    }
    let e = profile::DeltaR::from_file(zero).expect_err("a Δr table of zeros without end");
    assert!(e.to_string().contains("holds more than 1048576 bytes"), "{e}");
    let e = profile::contact::Profile::from_file(zero).expect_err("a profile of zeros without end");
    assert!(e.to_string().contains("holds more than 1048576 bytes"), "{e}");
    assert_eq!(profile::read_bounded(zero, 10).expect("readable"), None);
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    let text = std::fs::read_to_string(&here).expect("manifest");
    assert_eq!(profile::read_bounded(&here, text.len() as u64).expect("readable"), Some(text.clone()));
    assert_eq!(profile::read_bounded(&here, text.len() as u64 - 1).expect("readable"), None);
}
