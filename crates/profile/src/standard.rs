//! Two standard profiles generated from their published definitions, in the input frames of
//! [`crate::geometry`] (millimetres, `z` up):
//!
//! * **S1002 wheel** (EN 13715; UIC 510-2, 4th ed. 2004): eight sections A–H over the lateral
//!   coordinate `s` from the taping line (the nominal rolling circle, 70 mm from the wheel's inner
//!   face; `s < 0` towards the flange), each a polynomial or a circular arc giving `F(s)`, how far
//!   the profile lies radially outside the rolling circle (the flange tip is `F = 28` mm). Section bounds and coefficients as published for S1002; read from the S1002
//!   function attributed to H. Netter (DLR Oberpfaffenhofen), which circulates in public code
//!   (located with railstab's search of public repositories; the index did not name the
//!   repository). Here `y = s + 70` (from the inner face) and `z = −F(s)`.
//! * **60E1 rail head** (EN 13674-1; formerly UIC 60): circular arcs R 300, R 80 and R 13 mm,
//!   tangent to one another, meeting at the half widths 20.456/2, 52.053/2 and 72.000/2 mm, then
//!   a straight flank at 1:20; construction as documented for GENSYS,
//!   <http://gensys.se/doc_html/kpf/create_UIC60.html> ("Creation of a rail profile from a
//!   drawing"). The centres follow from tangency: R 300 about (0, −300), R 80 about
//!   ((300 − 80) sin φ₁, −300 + (300 − 80) cos φ₁) with sin φ₁ = X₁/300, and likewise for R 13.
//!   Symmetric, top at the origin, `y` across the head.
//!
//! The definitions are checked against themselves (`tests/standard_profiles.rs`): the published
//! sections of S1002 join continuously at their bounds and give the 28 mm flange height; the rail's
//! arcs meet the 1:20 flank tangentially to the breakpoints' rounding and the head is 72 mm wide.

use crate::contact::Profile;
use crate::table::InputError;

/// S1002 section bounds in `s` (mm), from the flange back (H) to the field side (A).
const S1002_BOUNDS: [f64; 9] =
    [-70.0, -62.764705882, -49.662510381, -39.764473993, -38.426669071, -35.0, -26.0, 32.15796, 60.0];

/// Section C of S1002: `F(s) = −Σ c_k s^k`, the published coefficients (10 significant digits).
pub const S1002_SECTION_C: [f64; 8] = [
    4.320221063e+03,
    1.038384026e+03,
    1.065501873e+02,
    6.051367875,
    2.054332446e-01,
    4.169739389e-03,
    4.687195829e-05,
    2.252755540e-07,
];

/// Distance of the taping line from the wheel's inner face (mm).
pub const S1002_TAPING_LINE_MM: f64 = 70.0;

/// `F(s)` of S1002 (mm, positive outward from the rolling circle, i.e. downward towards the rail).
///
/// Sections (published coefficients):
/// A `AA − BA s`; B `−BB s + CB s² − DB s³ + EB s⁴ − FB s⁵ + GB s⁶ − HB s⁷ + IB s⁸`;
/// C `−AC − BC s − … − HC s⁷`; D `AD − √(BD² − (s + CD)²)`; E `−AE − BE s`;
/// F, G, H `A + √(B² − (s + C)²)`.
pub fn s1002_depth(s: f64) -> f64 {
    let circle = |a: f64, b: f64, c: f64| a + (b * b - (s + c) * (s + c)).max(0.0).sqrt();
    let poly = |coefficients: &[f64]| coefficients.iter().rev().fold(0.0, |acc, c| acc * s + c);
    let b = S1002_BOUNDS;
    if s < b[1] {
        circle(9.519259302, 20.5, 49.5) // H
    } else if s < b[2] {
        circle(16.0, 12.0, 55.0) // G
    } else if s < b[3] {
        circle(8.834924130, 20.0, 58.558326413) // F
    } else if s < b[4] {
        -93.576667419 - 2.747477419 * s // E
    } else if s < b[5] {
        16.446 - (13.0f64 * 13.0 - (s + 26.210665) * (s + 26.210665)).max(0.0).sqrt() // D
    } else if s < b[6] {
        -poly(&S1002_SECTION_C) // C
    } else if s < b[7] {
        poly(&[
            0.0,
            -3.358537058e-02,
            1.565681624e-03,
            -2.810427944e-05,
            5.844240864e-08,
            -1.562379023e-08,
            5.309217349e-15,
            -5.957839843e-12,
            2.646656573e-13,
        ]) // B
    } else {
        1.364323640 - 0.066666667 * s // A
    }
}

/// The S1002 section bounds in `s` (mm).
pub fn s1002_bounds() -> [f64; 9] {
    S1002_BOUNDS
}

/// Points of `s` every `spacing` over `[from, to]` with `bounds` inserted, increasing, without
/// near-duplicates.
fn grid_with(from: f64, to: f64, spacing: f64, bounds: &[f64]) -> Vec<f64> {
    let n = ((to - from) / spacing).round() as i64;
    let mut s: Vec<f64> = (0..=n).map(|k| from + k as f64 * spacing).chain(bounds.iter().copied()).collect();
    s.retain(|x| (from..=to).contains(x));
    s.sort_by(f64::total_cmp);
    s.dedup_by(|a, b| (*a - *b).abs() < 1e-6 * spacing.max(1e-3));
    s
}

/// The S1002 wheel sampled every `spacing_mm` (plus the section bounds), in the wheel frame of
/// [`crate::geometry`]: `y = s + 70` from the inner face, `z = −F(s)`.
///
/// # Errors
/// A spacing that is not positive or gives more than 100,000 points.
pub fn s1002_wheel(spacing_mm: f64) -> Result<Profile, InputError> {
    check_spacing(spacing_mm, 130.0)?;
    let points: Vec<(f64, f64)> = grid_with(S1002_BOUNDS[0], S1002_BOUNDS[8], spacing_mm, &S1002_BOUNDS)
        .into_iter()
        .map(|s| (s + S1002_TAPING_LINE_MM, -s1002_depth(s) + 0.0))
        .collect();
    Profile::from_points(&points)
}

/// The 60E1 head's arcs: radius, centre `(y, z)` (z up, top at the origin) and the half width
/// where each ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailArc {
    /// Radius (mm).
    pub radius: f64,
    /// Centre (mm).
    pub centre: (f64, f64),
    /// Half width at which the arc ends (mm).
    pub end: f64,
}

/// The radii of the 60E1 head (mm).
const RAIL_60E1_RADII: [f64; 3] = [300.0, 80.0, 13.0];
/// The half widths where they end (mm): 20.456/2, 52.053/2, 72.000/2.
const RAIL_60E1_BREAKS: [f64; 3] = [20.456 / 2.0, 52.053 / 2.0, 72.000 / 2.0];
/// Flank slope below the R 13 arc: 1 across per 20 down.
const RAIL_60E1_FLANK: f64 = 20.0;

/// The three arcs of the 60E1 head, each tangent to the one before at its start.
pub fn rail_60e1_arcs() -> [RailArc; 3] {
    let mut arcs = [RailArc { radius: 0.0, centre: (0.0, 0.0), end: 0.0 }; 3];
    let mut centre = (0.0, -RAIL_60E1_RADII[0]);
    for k in 0..3 {
        if k > 0 {
            // Tangent at the previous arc's end: the new centre lies on the same normal.
            let previous = arcs[k - 1];
            let phi = ((previous.end - previous.centre.0) / previous.radius).asin();
            let shift = previous.radius - RAIL_60E1_RADII[k];
            centre = (previous.centre.0 + shift * phi.sin(), previous.centre.1 + shift * phi.cos());
        }
        arcs[k] = RailArc { radius: RAIL_60E1_RADII[k], centre, end: RAIL_60E1_BREAKS[k] };
    }
    arcs
}

/// Height `z` (mm, ≤ 0) of the 60E1 head at half width `|y|`, down the flank to any depth.
pub fn rail_60e1_height(y: f64) -> f64 {
    let y = y.abs();
    let arcs = rail_60e1_arcs();
    for arc in &arcs {
        if y <= arc.end {
            return arc.centre.1 + (arc.radius * arc.radius - (y - arc.centre.0).powi(2)).max(0.0).sqrt();
        }
    }
    let last = arcs[2];
    let z_end = last.centre.1 + (last.radius * last.radius - (last.end - last.centre.0).powi(2)).max(0.0).sqrt();
    z_end - RAIL_60E1_FLANK * (y - last.end)
}

/// The 60E1 head sampled every `spacing_mm` over `±half_width_mm` (plus the arcs' ends), rail
/// frame of [`crate::geometry`] (upright, top at the origin).
///
/// # Errors
/// A spacing that is not positive or gives more than 100,000 points.
pub fn rail_60e1(spacing_mm: f64, half_width_mm: f64) -> Result<Profile, InputError> {
    check_spacing(spacing_mm, 2.0 * half_width_mm)?;
    let breaks: Vec<f64> = RAIL_60E1_BREAKS.iter().flat_map(|b| [-b, *b]).collect();
    let points: Vec<(f64, f64)> = grid_with(-half_width_mm, half_width_mm, spacing_mm, &breaks)
        .into_iter()
        .map(|y| (y, rail_60e1_height(y)))
        .collect();
    Profile::from_points(&points)
}

fn check_spacing(spacing_mm: f64, span_mm: f64) -> Result<(), InputError> {
    if spacing_mm.is_finite() && spacing_mm > 0.0 && span_mm.is_finite() && span_mm / spacing_mm <= 1e5 {
        Ok(())
    } else {
        Err(InputError {
            source: "standard profile".into(),
            line: None,
            message: format!(
                "a spacing of {spacing_mm} mm over {span_mm} mm is not a positive grid of at most 100,000 points"
            ),
        })
    }
}

/// Two circular arcs as point profiles: the geometry of a concave tread on a rail head (the
/// two-arc model of the linear theory), for checking profile-pair results against its closed forms.
#[derive(Clone, Debug)]
pub struct ArcPair {
    /// The tread arc, `z = 0` on the nominal rolling circle, `±30` mm about the central contact.
    pub wheel: Profile,
    /// The rail head arc, top at the origin, `y` from −70 to 70 mm.
    pub rail: Profile,
    /// `l`: half the distance between the two central contact points (mm), from the construction.
    pub half_contact_distance_mm: f64,
}

/// The tread arc of radius `R` (`tread_radius_mm`) touching the rail head arc of radius `R′`
/// (`rail_head_radius_mm`, `R′ < R`) at the contact angle `δ₀` (`contact_angle`, radians), both
/// sampled every `spacing_mm` in the frames of [`crate::geometry`], for a track of gauge
/// `gauge_mm` measured `gauge_depth_mm` below the rail top and wheels `back_to_back_mm` apart.
///
/// Construction: the rail's contact point lies at `p = −R′ sin δ₀` across the head, the tread's
/// centre at `(R − R′) sin δ₀` from the rail's, so the arcs share their normal there; the wheel's
/// contact point lies `(gauge − back_to_back)/2 + p − y_g` from its inner face, `y_g` the gauge
/// point of the head.
///
/// # Errors
/// Radii not positive or `R ≤ R′`, `δ₀` outside `(−π/2, π/2)`, a gauge depth beyond the head
/// (`0 ≤ depth < R′`), or a spacing that gives no positive grid of at most 100,000 points.
pub fn circular_arcs(
    tread_radius_mm: f64,
    rail_head_radius_mm: f64,
    contact_angle: f64,
    gauge_mm: f64,
    back_to_back_mm: f64,
    gauge_depth_mm: f64,
    spacing_mm: f64,
) -> Result<ArcPair, InputError> {
    let (r, rr) = (tread_radius_mm, rail_head_radius_mm);
    let refuse = |message: String| InputError { source: "circular arcs".into(), line: None, message };
    if !(rr > 0.0 && r > rr && r.is_finite()) {
        return Err(refuse(format!("the tread radius {r} mm must exceed the rail head radius {rr} mm > 0")));
    }
    if contact_angle.is_nan() || contact_angle.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(refuse(format!("the contact angle {contact_angle} rad is not within (−π/2, π/2)")));
    }
    if !((0.0..rr).contains(&gauge_depth_mm) && gauge_mm.is_finite() && back_to_back_mm.is_finite()) {
        return Err(refuse(format!(
            "a gauge of {gauge_mm} mm at {gauge_depth_mm} mm depth on a {rr} mm head with back-to-back {back_to_back_mm} mm is no track"
        )));
    }
    check_spacing(spacing_mm, 140.0)?;
    let grid = |from: f64, to: f64| {
        let n = ((to - from) / spacing_mm).round() as i64;
        (0..=n).map(move |k| from + k as f64 * spacing_mm)
    };
    let rail: Vec<(f64, f64)> = grid(-70.0, 70.0).map(|y| (y, (rr * rr - y * y).max(0.0).sqrt() - rr)).collect();
    let y_gauge = -(rr * rr - (rr - gauge_depth_mm).powi(2)).sqrt();
    let p = -rr * contact_angle.sin();
    let centre = (r - rr) * contact_angle.sin();
    let height = |y: f64| (r * r - (y - centre).powi(2)).sqrt();
    let u_contact = 0.5 * (gauge_mm - back_to_back_mm) + p - y_gauge;
    let wheel: Vec<(f64, f64)> =
        grid(u_contact - 30.0, u_contact + 30.0).map(|u| (u, height(u - u_contact + p) - height(p))).collect();
    Ok(ArcPair {
        wheel: Profile::from_points(&wheel)?,
        rail: Profile::from_points(&rail)?,
        half_contact_distance_mm: 0.5 * gauge_mm + p - y_gauge,
    })
}

/// A profile as the CSV `y_mm,z_mm` that [`Profile::parse`] reads, `comment` lines first (`# `
/// prefixed), values with 12 significant digits.
pub fn to_csv(profile: &Profile, comment: &str) -> String {
    let mut out: String = comment.lines().map(|l| format!("# {l}\n")).collect();
    out.push_str("y_mm,z_mm\n");
    for (y, z) in profile.points() {
        out.push_str(&format!("{},{}\n", round12(y), round12(z)));
    }
    out
}

/// `x` rounded to 12 significant digits, shortest form (so files are stable across platforms).
fn round12(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// Spacing of the shipped profile files (mm).
pub const SHIPPED_SPACING_MM: f64 = 0.1;
/// Half width of the shipped rail file (mm): down the 1:20 flank to about 30 mm below the top.
pub const SHIPPED_RAIL_HALF_WIDTH_MM: f64 = 36.8;

/// The shipped files `(name, CSV text)`: `s1002-wheel.csv` and `60e1-rail.csv`.
///
/// # Errors
/// None for the shipped spacing; the type is that of the generators.
pub fn shipped_files() -> Result<[(&'static str, String); 2], InputError> {
    let wheel = to_csv(
        &s1002_wheel(SHIPPED_SPACING_MM)?,
        "S1002 wheel profile (EN 13715; UIC 510-2, 4th ed. 2004), generated by profile::standard::s1002_wheel\n\
         from the published section polynomials and arcs A-H (coefficients as in H. Netter's S1002 function,\n\
         DLR Oberpfaffenhofen); every 0.1 mm plus the section bounds.\n\
         Frame of cargo xtask contact-geometry: y from the wheel's inner face (taping line at y = 70),\n\
         z up, z = 0 on the nominal rolling circle (radius r0 - z). Regenerate:\n\
         cargo run -p profile --example standard_profiles -- vehicles/profiles",
    );
    let rail = to_csv(
        &rail_60e1(SHIPPED_SPACING_MM, SHIPPED_RAIL_HALF_WIDTH_MM)?,
        "60E1 (UIC 60) rail head (EN 13674-1), generated by profile::standard::rail_60e1: tangent arcs\n\
         R 300, R 80, R 13 mm ending at half widths 20.456/2, 52.053/2, 72.000/2 mm, then a 1:20 flank\n\
         (construction as documented at http://gensys.se/doc_html/kpf/create_UIC60.html);\n\
         every 0.1 mm plus the arcs' ends. Upright (not inclined), top at the origin, z up, y across the head.\n\
         Regenerate: cargo run -p profile --example standard_profiles -- vehicles/profiles",
    );
    Ok([("s1002-wheel.csv", wheel), ("60e1-rail.csv", rail)])
}
