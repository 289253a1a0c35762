//! Checks written for mutants that survived `cargo mutants` (see docs/mutation-testing.md).
//!
//! Each compares the pipeline with something it is not built from: here rigid-body kinematics.
//! A point at longitudinal offset `x` on a body with lateral displacement `y` and yaw `ψ` moves
//! laterally by `y + xψ`. So a wheelset carried at offset `a`, or a connection attached at `x = a`
//! on the upper body, must act exactly like one at offset 0 seen through the change of coordinates
//! `T = [[1, a], [0, 1]]` on that body's `(y, ψ)`: the stiffness and damping parts of `P(p)` are
//! congruent, `K(a) = Tᵀ K(0) T` (the mass part, the bodies' own `diag(m, I)`, does not move).
//! The pipeline's own symmetric vehicles (wheelsets at ±b) cannot tell `y + xψ` from `y − xψ`;
//! a single offset point can.

use algebra::{Matrix, RatFunc, Var};
use raildyn::Derivation;
use raildyn::assembly::{Anchor, Assembly, Body, Connection, Coordinates, StepIds, derive};
use raildyn::derivation::{coefficient, int, sym};
use raildyn::model::contact_geometry;

fn steps() -> StepIds {
    StepIds {
        creepages: "T-CREEPAGES",
        rail_forces: "T-RAIL-FORCES",
        lagrange: "T-LAGRANGE",
        physical: "T-PHYSICAL",
        lagrange_title: "Lagrange",
        lagrange_input: "test assembly".into(),
    }
}

fn body(name: &str, index: usize, wheelsets_on_rails: Vec<RatFunc>) -> Body {
    Body {
        name: name.into(),
        description: name.into(),
        mass: sym(&format!("m_{name}")),
        yaw_inertia: sym(&format!("I_{name}")),
        lateral: 2 * index,
        yaw: 2 * index + 1,
        wheelsets_on_rails,
    }
}

/// `P(p)` of an assembly, through the pipeline.
fn physical(assembly: &Assembly) -> Matrix<RatFunc> {
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation).expect("contact geometry");
    derive(assembly, &contact, &mut derivation).expect("derivation").physical
}

/// The part of `P(p)` free of `p²` (stiffness + p·damping).
fn without_mass(m: &Matrix<RatFunc>) -> Matrix<RatFunc> {
    let p = Var::new("p");
    m.map(|e| {
        let c2 = coefficient(e, p, 2).expect("polynomial in p");
        e - &(&c2 * &(&sym("p") * &sym("p")))
    })
}

/// `T` on the `(y, ψ)` of body `index` of an `n`-coordinate assembly: `y ↦ y + aψ`.
fn offset_transform(n: usize, index: usize, a: &RatFunc) -> Matrix<RatFunc> {
    let mut t = Matrix::identity(n);
    t.set(2 * index, 2 * index + 1, a.clone());
    t
}

fn congruent(m: &Matrix<RatFunc>, t: &Matrix<RatFunc>) -> Matrix<RatFunc> {
    t.transpose().mul(m).expect("sizes").mul(t).expect("sizes")
}

#[test]
fn a_wheelset_carried_at_an_offset_moves_with_y_plus_x_psi() {
    let a = &int(3) * &sym("b");
    let one = |offset: RatFunc| Assembly {
        kind: "offset_wheelset",
        coordinates: Coordinates::named(&["y", "psi"]),
        bodies: vec![body("w", 0, vec![offset])],
        connections: Vec::new(),
        steps: steps(),
    };
    let at_offset = without_mass(&physical(&one(a.clone())));
    let centred = without_mass(&physical(&one(int(0))));
    let expected = congruent(&centred, &offset_transform(2, 0, &a));
    for i in 0..2 {
        for k in 0..2 {
            assert_eq!(at_offset.get(i, k), expected.get(i, k), "entry ({i},{k}) of P(p) − p²M");
        }
    }
    // The offset couples yaw to the lateral creep force: the check is not vacuous.
    assert_ne!(at_offset.get(0, 1), centred.get(0, 1));
}

#[test]
fn a_connection_attached_at_x_on_the_upper_body_deflects_with_y_plus_x_psi() {
    let a = sym("a");
    let pair = |at: RatFunc| Assembly {
        kind: "offset_connection",
        coordinates: Coordinates::named(&["y_u", "psi_u", "y_l", "psi_l"]),
        bodies: vec![body("u", 0, Vec::new()), body("l", 1, Vec::new())],
        connections: vec![Connection {
            upper: Anchor::Body(0),
            lower: 1,
            at,
            half_span: sym("h"),
            k_longitudinal: sym("kx"),
            c_longitudinal: sym("cx"),
            k_lateral: sym("ky"),
            c_lateral: sym("cy"),
        }],
        steps: steps(),
    };
    let attached = without_mass(&physical(&pair(a.clone())));
    let centred = without_mass(&physical(&pair(int(0))));
    let expected = congruent(&centred, &offset_transform(4, 0, &a));
    for i in 0..4 {
        for k in 0..4 {
            assert_eq!(attached.get(i, k), expected.get(i, k), "entry ({i},{k}) of P(p) − p²M");
        }
    }
    // By hand: V ∋ 2 · ½ k_y (y_l − y_u − aψ_u)², so ∂²V/∂y_l∂ψ_u = −2 k_y a.
    let by_hand = -&(&(&int(2) * &sym("ky")) * &a);
    assert_eq!(&coefficient(attached.get(2, 1), Var::new("p"), 0).expect("p⁰"), &by_hand);
}

#[test]
fn exact_decimal_is_the_decimal_written_including_its_sign() {
    use algebra::Rational;
    use raildyn::system::exact_decimal;
    // −0.1 is exactly −1/10 (not the binary double nearest to it), and so on.
    let cases = [(-0.1, -1, 10), (0.1, 1, 10), (-2.5e-3, -1, 400), (-3.0e6, -3_000_000, 1)];
    for (x, num, den) in cases {
        assert_eq!(exact_decimal(x), Rational::new(num, den), "{x}");
        assert_eq!(exact_decimal(x).map(|r| r.to_f64()), Some(x), "{x} reads back");
    }
    assert_eq!(exact_decimal(f64::NAN), None);
}

/// A stability picture written by hand: boundaries at the given speeds, `true` where stability is lost.
fn picture(stable_at_low_speed: bool, boundaries: &[(i64, bool)]) -> raildyn::ExactStability {
    use algebra::{IntPoly, Rational};
    let boundaries = boundaries
        .iter()
        .map(|&(v, destabilising)| raildyn::StabilityBoundary {
            bracket: (Rational::integer(v), Rational::integer(v)),
            speed: v as f64,
            destabilising,
        })
        .collect();
    raildyn::ExactStability { hurwitz_minor: IntPoly::new(Vec::new()), stable_at_low_speed, boundaries }
}

#[test]
fn the_first_loss_of_stability_above_a_speed_is_read_off_the_boundaries() {
    // Stable below 10, unstable on (10, 20), stable on (20, 30), unstable above 30. Above a speed
    // the vehicle is stable at, the first loss is the next destabilising boundary; at a speed
    // where it is unstable (or exactly at a loss of stability) there is none.
    let s = picture(true, &[(10, true), (20, false), (30, true)]);
    let above = |lower: f64| s.critical_above(lower).map(|b| b.speed);
    assert_eq!(s.critical().map(|b| b.speed), Some(10.0));
    assert_eq!(above(5.0), Some(10.0));
    assert_eq!(above(10.0), None, "at the loss of stability itself");
    assert_eq!(above(15.0), None, "unstable there");
    assert_eq!(above(20.0), Some(30.0), "at the regain of stability");
    assert_eq!(above(25.0), Some(30.0));
    assert_eq!(above(35.0), None);
    // Unstable at low speed, stable on (10, 20): no classical critical speed, but one above 15.
    let u = picture(false, &[(10, false), (20, true)]);
    assert_eq!(u.critical().map(|b| b.speed), None);
    assert_eq!(u.critical_above(5.0).map(|b| b.speed), None);
    assert_eq!(u.critical_above(15.0).map(|b| b.speed), Some(20.0));
    // Stable at every speed.
    assert_eq!(picture(true, &[]).critical_above(1.0).map(|b| b.speed), None);
}

#[test]
fn the_reported_hurwitz_minor_is_primitive_and_free_of_w() {
    // ExactStability::hurwitz_minor is documented as Δ_{n−1}(w) divided by its content and by the
    // largest power of w dividing it: the gcd of its integer coefficients is 1 and its constant
    // coefficient is not zero. The raw minors of these vehicles have a content above 1 (rows scaled
    // to integers), so a minor multiplied by its content instead of divided fails.
    use num_integer::Integer;
    for file in ["wickens-wheelset.toml", "freight-wagon.toml", "flexible-bogie.toml"] {
        let path = format!("{}/../../vehicles/{file}", env!("CARGO_MANIFEST_DIR"));
        let vehicle = raildyn::Vehicle::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let minor = raildyn::exact_stability(&vehicle).expect("exact stability").hurwitz_minor;
        let c = minor.coefficients();
        let content = c.iter().fold(num_bigint::BigInt::from(0), |g, x| g.gcd(x));
        assert_eq!(content, num_bigint::BigInt::from(1), "{file}: content of the minor");
        assert!(c.first().is_some_and(|x| x != &num_bigint::BigInt::from(0)), "{file}: a factor w left");
    }
}

#[test]
fn the_eigenvalue_scan_of_the_grouped_paper_models_finds_the_exact_in_speed_critical_speed() {
    // The scan of the non-dimensional grouped matrix (state matrix in w = 1/v, eigenvalues) against
    // the exact-in-speed Hurwitz test of the dimensional matrices (rationals, no groups, no
    // eigenvalues): V_c = V₀ · v_c to 1e-9 for the paper's wheelset and bogie.
    use raildyn::stability::critical_speed_from_eigenvalues;
    for (file, model) in
        [("wickens-wheelset.toml", raildyn::wheelset().unwrap()), ("wickens-bogie.toml", raildyn::bogie().unwrap())]
    {
        let path = format!("{}/../../vehicles/{file}", env!("CARGO_MANIFEST_DIR"));
        let vehicle = raildyn::Vehicle::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let raildyn::Vehicle::Paper(spec) = &vehicle else { panic!("flat file") };
        let bindings = raildyn::evaluate::group_bindings(&model, spec).unwrap();
        let crossing = critical_speed_from_eigenvalues(&model.grouped, &bindings, 0.1, 10.0)
            .expect("scan")
            .expect("the paper's vehicles hunt");
        let exact = raildyn::exact_critical_speed(&vehicle).unwrap().expect("the paper's vehicles hunt");
        let scanned = spec.reference_speed() * crossing.parameter;
        assert!((scanned - exact.speed).abs() < 1e-9 * exact.speed, "{file}: {scanned} vs {}", exact.speed);
        // A speed interval that is not positive, increasing and finite is refused as such (not by the scan).
        for (lower, upper) in [(0.0, 1.0), (-1.0, 1.0), (1.0, 1.0), (2.0, 1.0), (0.1, f64::INFINITY), (f64::NAN, 1.0)] {
            let message = match critical_speed_from_eigenvalues(&model.grouped, &bindings, lower, upper) {
                Err(e) => e.to_string(),
                Ok(_) => panic!("{file}: [{lower}, {upper}] accepted"),
            };
            assert!(message.contains("must be positive and increasing"), "{file}: [{lower}, {upper}]: {message}");
        }
    }
}

#[test]
fn a_last_minor_with_an_odd_power_of_w_is_not_the_paper_form() {
    // det = s⁴ + w s³ + (3 + w + w²) s² + w s + 1: by hand Δ₃ = a₁a₂a₃ − a₀a₃² − a₁²a₄
    // = w²(3 + w + w²) − w² − w² = w²(1 + w + w²), not w^k times a polynomial in w², so the closed
    // form v_c² = −c₁/c₀ does not apply (p₁/p₃ = 1 is free of w, so only that test can refuse it).
    let det = algebra::parse_poly("s^4 + w*s^3 + (3 + w + w^2)*s^2 + w*s + 1").expect("parses");
    let grouped = algebra::Matrix::from_rows(vec![vec![det]]).expect("1 × 1");
    let point = raildyn::stability::critical_point(&grouped);
    assert!(point.is_err(), "accepted: v_c² = {:?}", point.map(|p| p.speed_sq.to_string()));
}

#[test]
fn the_contact_geometry_derivation_records_its_steps_and_results() {
    // Each step is recorded under its ID and its named results can be looked up. By hand from the
    // tangency of the two arcs: δ_A = δ₀ + q₁/(R − R′), so r_A − r₀ ≈ (R/2)(δ_A² − δ₀²) has the
    // q₁-coefficient λ = Rδ₀/(R − R′), and ε = l/(R − R′).
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation).expect("derives");
    let ids: Vec<&str> = derivation.steps.iter().map(|s| s.id).collect();
    assert_eq!(ids, ["WS-CONTACT-ANGLE", "WS-ROLLING-RADIUS", "WS-NORMAL-REACTIONS", "WS-GRAVITATIONAL-STIFFNESS"]);
    let gap = &sym("R") - &sym("R_p");
    let lambda = (&sym("R") * &sym("delta0")).checked_div(&gap).expect("R ≠ R′");
    let eps = sym("l").checked_div(&gap).expect("R ≠ R′");
    assert_eq!(derivation.result("lambda"), Some(&lambda));
    assert_eq!(derivation.result("eps"), Some(&eps));
    assert_eq!(contact.conicity, lambda);
    let step = derivation.step("WS-ROLLING-RADIUS").expect("the rolling-radius step");
    assert!(step.results.iter().any(|(name, value)| name == "lambda" && value == &lambda));
    assert!(derivation.step("WS-NO-SUCH-STEP").is_none() && derivation.result("no such result").is_none());
}

#[test]
fn drop_products_drops_exactly_the_products_of_the_small_quantity_with_a_coordinate() {
    // e = δ₀ + δ₀q₁ + q₁ + δ₀²Q₁ + W: the products of δ₀ with q₁ or Q₁ are δ₀q₁ and δ₀²Q₁; δ₀ alone
    // and W are not products with a coordinate, and q₁ has no δ₀.
    use raildyn::derivation::drop_products;
    let (d, q, f, w) = (sym("delta0"), sym("q1"), sym("Q1"), sym("W"));
    let e = &(&(&(&d + &(&d * &q)) + &q) + &(&(&d * &d) * &f)) + &w;
    let (kept, dropped) =
        drop_products(&e, Var::new("delta0"), &[Var::new("q1"), Var::new("Q1")]).expect("a polynomial");
    assert_eq!(kept, &(&d + &q) + &w);
    assert_eq!(dropped, &(&d * &q) + &(&(&d * &d) * &f));
    // In the derivation: N′δ′ − Nδ = −W q₁/(R − R′) + r₀δ₀Q₁/l by hand (N, N′ = W/2 ∓ r₀Q₁/(2l),
    // δ, δ′ = δ₀ ± q₁/(R − R′)); the second term is the product dropped.
    let mut derivation = Derivation::default();
    contact_geometry(&mut derivation).expect("derives");
    let gap = &sym("R") - &sym("R_p");
    let by_hand_dropped = (&(&sym("r0") * &d) * &f).checked_div(&sym("l")).expect("l ≠ 0");
    let by_hand_kept = -&(&w * &q).checked_div(&gap).expect("R ≠ R′");
    assert_eq!(derivation.result("dropped"), Some(&by_hand_dropped));
    assert_eq!(derivation.result("N_p*delta_B - N*delta_A"), Some(&by_hand_kept));
}

// ---- The paper's models (model.rs) against equations of motion written out by hand ----
//
// The wheelset (mass m, yaw inertia C) with lateral displacement y = q₁ and yaw ψ = q₂, contact A at
// lateral +l with rolling radius r₀ + λy, B at −l with r₀ − λy, λ = Rδ₀/(R − R′). Contact point
// (x, y) = (Vt ∓ lψ, y ± l), so the creepages are γ_A = −lψ̇/V − λy/r₀ = −γ_B (longitudinal) and
// γ′ = ẏ/V − ψ (lateral, both wheels). Virtual work of −fγ, −f′γ′: Q_y = −2f′(ẏ/V − ψ),
// Q_ψ = fl(γ_A − γ_B) = −2fl²ψ̇/V − 2flλy/r₀. The normal reactions W/2 at angles δ₀ ± y/(R − R′)
// give the lateral resultant −W y/(R − R′). Suspension per side: k₂, d₂ lateral; k₁, d₁
// longitudinal at ±d (a yaw stiffness 2k₁d²). So P(p)·(y, ψ) = 0 with
//   P₁₁ = m p² + (2d₂ + 2f′/V) p + 2k₂ + W/(R − R′),   P₁₂ = −2f′,
//   P₂₁ = 2flλ/r₀,                                     P₂₂ = C p² + (2d₁d² + 2fl²/V) p + 2k₁d².
// The rigid bogie (Mb, Ib) carries such wheelsets at ±b, whose axles move by y ± bψ: the sums over
// a = ±b of a and of a² give Q_y = −2f′(2ẏ/V − 2ψ) − 2W y/(R − R′) and
// Q_ψ = −4fl²ψ̇/V − 4flλy/r₀ − 4f′b²ψ̇/V − 2W b²ψ/(R − R′).
//
// Non-dimensional (q₁ = lφ₁, p = (V₀/l)s, V = V₀/w, force row over mV₀²/l, moment row over mV₀²):
//   G₁₁ = s² + (2d₂l/(mV₀) + 2f′l w/(mV₀²)) s + (2k₂ + W/(R − R′)) l²/(mV₀²),   G₁₂ = −2f′l/(mV₀²),
//   G₂₁ = 2fl²λ/(r₀mV₀²),   G₂₂ = C/(ml²) s² + (2d₁d²/(mV₀l) + 2fl w/(mV₀²)) s + 2k₁d²/(mV₀²).

fn parsed(text: &str) -> RatFunc {
    algebra::parse(text).unwrap_or_else(|e| panic!("`{text}`: {e:?}"))
}

fn assert_matrix(found: &Matrix<RatFunc>, expected: [[&str; 2]; 2], what: &str) {
    assert_eq!((found.rows(), found.cols()), (2, 2), "{what}: size");
    for (i, row) in expected.iter().enumerate() {
        for (k, text) in row.iter().enumerate() {
            assert_eq!(found.get(i, k), &parsed(text), "{what} entry ({}, {}): expected {text}", i + 1, k + 1);
        }
    }
}

const LAMBDA: &str = "(R*delta0/(R - R_p))";

#[test]
fn the_paper_wheelset_is_the_equations_of_motion_written_by_hand() {
    let m = raildyn::wheelset().expect("derives");
    assert_eq!(m.kind, "wheelset");
    // The step IDs the claims cite (derivations/claims.toml), in the order of the derivation.
    let ids: Vec<&str> = m.derivation.steps.iter().map(|s| s.id).collect();
    let contact = ["WS-CONTACT-ANGLE", "WS-ROLLING-RADIUS", "WS-NORMAL-REACTIONS", "WS-GRAVITATIONAL-STIFFNESS"];
    let rest = ["CREEPAGES", "RAIL-FORCES", "LAGRANGE", "PHYSICAL-MATRIX", "NONDIM", "GROUPS"];
    assert_eq!(ids[..4], contact);
    assert_eq!(ids[4..], rest.map(|r| format!("WS-{r}")));
    let physical = [
        ["m*p^2 + (2*d2 + 2*f_p/V)*p + 2*k2 + W/(R - R_p)", "-2*f_p"],
        [&format!("2*f*l*{LAMBDA}/r0"), "C*p^2 + (2*d1*d^2 + 2*f*l^2/V)*p + 2*k1*d^2"],
    ];
    assert_matrix(&m.physical, physical, "P(p)");
    let general = raildyn::model::paper_physical("wheelset").expect("derives");
    assert_eq!(general.kind, "wheelset");
    assert_matrix(&general.physical, physical, "P(p) of paper_physical(\"wheelset\")");
    assert_matrix(
        &m.nondimensional,
        [
            ["s^2 + (2*d2*l/(m*V0) + 2*f_p*l*w/(m*V0^2))*s + (2*k2 + W/(R - R_p))*l^2/(m*V0^2)", "-2*f_p*l/(m*V0^2)"],
            [
                &format!("2*f*l^2*{LAMBDA}/(r0*m*V0^2)"),
                "C/(m*l^2)*s^2 + (2*d1*d^2/(m*V0*l) + 2*f*l*w/(m*V0^2))*s + 2*k1*d^2/(m*V0^2)",
            ],
        ],
        "G(s, w)",
    );
    // Each group is the coefficient its slot names, read off G by hand above.
    let groups = [
        ("mu_p", "2*f_p*l/(m*V0^2)".to_owned()),
        ("zeta2", "2*d2*l/(m*V0)".to_owned()),
        ("eps2", "2*k2*l^2/(m*V0^2)".to_owned()),
        ("eps2b", "W*l^2/((R - R_p)*m*V0^2)".to_owned()),
        ("eps2bb", "(2*k2 + W/(R - R_p))*l^2/(m*V0^2)".to_owned()),
        ("mu", "2*f*l/(m*V0^2)".to_owned()),
        ("zeta1", "2*d1*d^2/(m*V0*l)".to_owned()),
        ("j", "C/(m*l^2)".to_owned()),
        ("eps1", "2*k1*d^2/(m*V0^2)".to_owned()),
        // G₂₁ / μ
        ("alpha", format!("l*{LAMBDA}/r0")),
    ];
    assert_eq!(m.groups.len(), groups.len(), "groups: {:?}", m.groups.iter().map(|g| g.name).collect::<Vec<_>>());
    for (name, value) in &groups {
        let g = m.group(name).unwrap_or_else(|| panic!("no group {name}"));
        assert_eq!(g.value, parsed(value), "group {name}");
    }
    assert!(m.group("no_such_group").is_none());
    // Where each is read, as the reports print it (the slot: entry, powers, filter, divisor).
    for (name, defined_by) in [
        ("mu_p", "coefficient of s^1 w^1 in entry (1,1)"),
        ("eps2", "coefficient of s^0 w^0 in entry (1,1), terms containing k2"),
        ("j", "coefficient of s^2 w^0 in entry (2,2)"),
        ("alpha", "(coefficient of s^0 w^0 in entry (2,1)) / mu"),
    ] {
        assert_eq!(m.group(name).expect("a group").defined_by, defined_by, "{name}");
    }
    // G in the groups: the total stiffness eps2bb rather than eps2 + eps2b, and G₂₁ = α μ.
    let grouped = [["s^2 + (mu_p*w + zeta2)*s + eps2bb", "-mu_p"], ["alpha*mu", "j*s^2 + (mu*w + zeta1)*s + eps1"]];
    for (i, row) in grouped.iter().enumerate() {
        for (k, text) in row.iter().enumerate() {
            let expected = algebra::parse_poly(text).expect("a polynomial");
            assert_eq!(m.grouped.get(i, k), &expected, "grouped entry ({}, {})", i + 1, k + 1);
        }
    }
    // det G of a 2 × 2 by hand, G₁₁G₂₂ − G₁₂G₂₁, and back in physical quantities.
    let g = |i: usize, k: usize| RatFunc::from_poly(m.grouped.get(i, k).clone());
    let det = &(&g(0, 0) * &g(1, 1)) - &(&g(0, 1) * &g(1, 0));
    assert_eq!(RatFunc::from_poly(m.characteristic_polynomial().expect("det")), det);
    let physical_det = &(m.nondimensional.get(0, 0) * m.nondimensional.get(1, 1))
        - &(m.nondimensional.get(0, 1) * m.nondimensional.get(1, 0));
    assert_eq!(m.groups_to_physical(&det).expect("substitutes"), physical_det);
}

#[test]
fn the_paper_bogie_is_the_equations_of_motion_written_by_hand() {
    let m = raildyn::bogie().expect("derives");
    assert_eq!(m.kind, "bogie");
    let ids: Vec<&str> = m.derivation.steps.iter().map(|s| s.id).collect();
    let rest = ["CREEPAGES", "RAIL-FORCES", "LAGRANGE", "PHYSICAL-MATRIX", "NONDIM", "GROUPS"];
    assert_eq!(ids[4..], rest.map(|r| format!("BG-{r}")));
    let physical = [
        ["Mb*p^2 + (2*d2 + 4*f_p/V)*p + 2*k2 + 2*W/(R - R_p)", "-4*f_p"],
        [
            &format!("4*f*l*{LAMBDA}/r0"),
            "Ib*p^2 + (2*d1*d^2 + 4*f*l^2/V + 4*f_p*b^2/V)*p + 2*k1*d^2 + 2*W*b^2/(R - R_p)",
        ],
    ];
    assert_matrix(&m.physical, physical, "P(p)");
    let general = raildyn::model::paper_physical("bogie").expect("derives");
    assert_eq!(general.kind, "bogie");
    assert_matrix(&general.physical, physical, "P(p) of paper_physical(\"bogie\")");
    // The bogie's own groups, read off its G by hand as for the wheelset; the wheelset's keep their values.
    let own = [
        ("gamma", "Mb/m"),
        ("eps2s", "(2*k2 + 2*W/(R - R_p))*l^2/(m*V0^2)"),
        ("jbar", "Ib/(m*l^2)"),
        // (s¹w¹ coefficient of G₂₂) / 2
        ("mubar", "2*(f*l^2 + f_p*b^2)/(l*m*V0^2)"),
        ("eps1s", "(2*k1*d^2 + 2*W*b^2/(R - R_p))/(m*V0^2)"),
        ("beta", "b/l"),
        ("mu_p", "2*f_p*l/(m*V0^2)"),
        ("zeta2", "2*d2*l/(m*V0)"),
        ("mu", "2*f*l/(m*V0^2)"),
        ("zeta1", "2*d1*d^2/(m*V0*l)"),
    ];
    for (name, value) in own {
        let g = m.group(name).unwrap_or_else(|| panic!("no group {name}"));
        assert_eq!(g.value, parsed(value), "group {name}");
    }
    for (name, defined_by) in
        [("mubar", "(coefficient of s^1 w^1 in entry (2,2)) / 2"), ("gamma", "coefficient of s^2 w^0 in entry (1,1)")]
    {
        assert_eq!(m.group(name).expect("a group").defined_by, defined_by, "{name}");
    }
    let grouped = [
        ["gamma*s^2 + (2*mu_p*w + zeta2)*s + eps2s", "-2*mu_p"],
        ["2*alpha*mu", "jbar*s^2 + (2*mubar*w + zeta1)*s + eps1s"],
    ];
    for (i, row) in grouped.iter().enumerate() {
        for (k, text) in row.iter().enumerate() {
            let expected = algebra::parse_poly(text).expect("a polynomial");
            assert_eq!(m.grouped.get(i, k), &expected, "grouped entry ({}, {})", i + 1, k + 1);
        }
    }
}

#[test]
fn every_contact_geometry_result_is_the_hand_derivation() {
    // Tangency of the arcs: δ_A, δ_B = δ₀ ± q₁/(R − R′). Rolling radii to first order in q₁:
    // (R/2)(δ² − δ₀²) = ±Rδ₀q₁/(R − R′) = ±λq₁ (no constant part: r = r₀ in the central position).
    // Equilibrium N + N′ = W, (N′ − N)l = r₀Q₁: N, N′ = W/2 ∓ r₀Q₁/(2l). The resultant −Wq₁/(R − R′)
    // is a stiffness W/(R − R′).
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation).expect("derives");
    for (name, text) in [
        ("delta_A", "delta0 + q1/(R - R_p)"),
        ("delta_B", "delta0 - q1/(R - R_p)"),
        ("eps", "l/(R - R_p)"),
        ("r_A - r0", &format!("{LAMBDA}*q1")),
        ("r_B - r0", &format!("-{LAMBDA}*q1")),
        ("lambda", LAMBDA),
        ("N", "W/2 - r0*Q1/(2*l)"),
        ("N_p", "W/2 + r0*Q1/(2*l)"),
        ("gravitational stiffness", "W/(R - R_p)"),
    ] {
        assert_eq!(derivation.result(name), Some(&parsed(text)), "{name}");
    }
    assert_eq!(contact.conicity, parsed(LAMBDA));
    assert_eq!(contact.eps, parsed("l/(R - R_p)"));
    assert_eq!(contact.gravitational_stiffness, parsed("W/(R - R_p)"));
}

// ---- The assembled vehicles (model.rs builders) against P(p) written out by hand ----
//
// A connection between an upper body (y_u, ψ_u) and a lower body (y, ψ), attached at x on the upper
// body, is a pair of lateral springs and dampers (k_y, c_y per side) on the deflection y − y_u − xψ_u
// and a pair of longitudinal ones (k_x, c_x) at ±h on ±h(ψ_u − ψ). With K = k_y + c_y p and
// X = k_x + c_x p its part of P(p) is 2K on the lateral deflection squared and 2h²X on the yaw
// difference squared: ∂²/∂y² = 2K, ∂²/∂y∂y_u = −2K, ∂²/∂y∂ψ_u = −2xK, ∂²/∂ψ_u² gains 2x²K + 2h²X,
// ∂²/∂ψ∂ψ_u = −2h²X. A wheelset adds its own rail terms (the paper wheelset's, above). Every
// vehicle here is symmetric, so the couplings at +x and −x cancel on the diagonal but not off it.

/// `P(p)` of `n` coordinates with the entries given as text, all others zero.
fn sparse(n: usize, entries: &[(usize, usize, String)]) -> Matrix<RatFunc> {
    let mut m: Matrix<RatFunc> = Matrix::zeros(n, n);
    for (i, k, text) in entries {
        assert!(m.get(*i, *k).is_zero(), "entry ({i}, {k}) given twice");
        m.set(*i, *k, parsed(text));
    }
    m
}

/// The rows of a wheelset whose coordinates are `w`, `w + 1`, in the `level` suspension of the body
/// whose coordinates are `u`, `u + 1`, attached there at `x`.
fn wheelset_rows(w: usize, u: usize, x: &str, level: &str) -> Vec<(usize, usize, String)> {
    let (k, h2x) = (format!("(ky_{level} + cy_{level}*p)"), format!("h_{level}^2*(kx_{level} + cx_{level}*p)"));
    vec![
        (w, w, format!("m*p^2 + 2*f_p/V*p + W/(R - R_p) + 2*{k}")),
        (w, w + 1, "-2*f_p".into()),
        (w, u, format!("-2*{k}")),
        (w, u + 1, format!("-2*({x})*{k}")),
        (w + 1, w, format!("2*f*l*{LAMBDA}/r0")),
        (w + 1, w + 1, format!("C*p^2 + 2*f*l^2/V*p + 2*{h2x}")),
        (w + 1, u + 1, format!("-2*{h2x}")),
    ]
}

fn assert_rows(found: &Matrix<RatFunc>, expected: &Matrix<RatFunc>, rows: std::ops::Range<usize>, what: &str) {
    assert_eq!((found.rows(), found.cols()), (expected.rows(), expected.cols()), "{what}: size");
    for i in rows {
        for k in 0..expected.cols() {
            assert_eq!(found.get(i, k), expected.get(i, k), "{what}: entry ({i}, {k})");
        }
    }
}

#[test]
fn the_two_axle_vehicle_is_its_body_and_wheelsets_at_plus_and_minus_a() {
    let model = raildyn::two_axle_vehicle().expect("derives");
    assert_eq!(model.kind, "two_axle_vehicle");
    let (k, x) = ("(ky_p + cy_p*p)", "(kx_p + cx_p*p)");
    let mut entries = vec![
        (0, 0, format!("m_c*p^2 + 4*{k}")),
        (0, 2, format!("-2*{k}")),
        (0, 4, format!("-2*{k}")),
        (1, 1, format!("I_c*p^2 + 4*a^2*{k} + 4*h_p^2*{x}")),
        (1, 2, format!("-2*a*{k}")),
        (1, 3, format!("-2*h_p^2*{x}")),
        (1, 4, format!("2*a*{k}")),
        (1, 5, format!("-2*h_p^2*{x}")),
    ];
    entries.extend(wheelset_rows(2, 0, "a", "p"));
    entries.extend(wheelset_rows(4, 0, "-a", "p"));
    assert_rows(&model.physical, &sparse(6, &entries), 0..6, "two-axle vehicle");
    let ids: Vec<&str> = model.derivation.steps.iter().map(|s| s.id).collect();
    assert_eq!(&ids[4..], ["TA-CREEPAGES", "TA-RAIL-FORCES", "TA-LAGRANGE", "TA-PHYSICAL-MATRIX"]);
}

#[test]
fn the_flexible_bogie_is_its_frame_and_wheelsets_at_plus_and_minus_b() {
    let model = raildyn::flexible_bogie().expect("derives");
    assert_eq!(model.kind, "flexible_bogie");
    let (k, x) = ("(ky_p + cy_p*p)", "(kx_p + cx_p*p)");
    let (ks, xs) = ("(ky_s + cy_s*p)", "(kx_s + cx_s*p)");
    let mut entries = vec![
        (0, 0, format!("m_f*p^2 + 4*{k} + 2*{ks}")),
        (0, 2, format!("-2*{k}")),
        (0, 4, format!("-2*{k}")),
        (1, 1, format!("I_f*p^2 + 4*b^2*{k} + 4*h_p^2*{x} + 2*h_s^2*{xs}")),
        (1, 2, format!("-2*b*{k}")),
        (1, 3, format!("-2*h_p^2*{x}")),
        (1, 4, format!("2*b*{k}")),
        (1, 5, format!("-2*h_p^2*{x}")),
    ];
    entries.extend(wheelset_rows(2, 0, "b", "p"));
    entries.extend(wheelset_rows(4, 0, "-b", "p"));
    assert_rows(&model.physical, &sparse(6, &entries), 0..6, "flexible bogie");
    let ids: Vec<&str> = model.derivation.steps.iter().map(|s| s.id).collect();
    assert_eq!(&ids[4..], ["FB-CREEPAGES", "FB-RAIL-FORCES", "FB-LAGRANGE", "FB-PHYSICAL-MATRIX"]);
    assert_eq!(model.coordinate(1), ("psi_f".into(), "bogie frame".into()));
    assert_eq!(model.coordinate(4), ("y_w2".into(), "trailing wheelset".into()));
}

#[test]
fn the_bogie_vehicle_is_its_body_frames_at_plus_and_minus_a_and_wheelsets_at_plus_and_minus_b() {
    let model = raildyn::bogie_vehicle().expect("derives");
    assert_eq!(model.kind, "bogie_vehicle");
    let (k, x) = ("(ky_p + cy_p*p)", "(kx_p + cx_p*p)");
    let (ks, xs) = ("(ky_s + cy_s*p)", "(kx_s + cx_s*p)");
    let mut entries = vec![
        (0, 0, format!("m_c*p^2 + 4*{ks}")),
        (0, 2, format!("-2*{ks}")),
        (0, 4, format!("-2*{ks}")),
        (1, 1, format!("I_c*p^2 + 4*a^2*{ks} + 4*h_s^2*{xs}")),
        (1, 2, format!("-2*a*{ks}")),
        (1, 3, format!("-2*h_s^2*{xs}")),
        (1, 4, format!("2*a*{ks}")),
        (1, 5, format!("-2*h_s^2*{xs}")),
    ];
    // Frame f1 (coordinates 2, 3) at +a with wheelsets w1, w2 (6, 8); f2 (4, 5) at −a with w3, w4 (10, 12).
    for (frame, sign, wheelsets) in [(2, "", [6, 8]), (4, "-", [10, 12])] {
        entries.extend([
            (frame, 0, format!("-2*{ks}")),
            (frame, 1, format!("-2*({sign}a)*{ks}")),
            (frame, frame, format!("m_f*p^2 + 2*{ks} + 4*{k}")),
            (frame, wheelsets[0], format!("-2*{k}")),
            (frame, wheelsets[1], format!("-2*{k}")),
            (frame + 1, 1, format!("-2*h_s^2*{xs}")),
            (frame + 1, frame + 1, format!("I_f*p^2 + 2*h_s^2*{xs} + 4*b^2*{k} + 4*h_p^2*{x}")),
            (frame + 1, wheelsets[0], format!("-2*b*{k}")),
            (frame + 1, wheelsets[0] + 1, format!("-2*h_p^2*{x}")),
            (frame + 1, wheelsets[1], format!("2*b*{k}")),
            (frame + 1, wheelsets[1] + 1, format!("-2*h_p^2*{x}")),
        ]);
        entries.extend(wheelset_rows(wheelsets[0], frame, "b", "p"));
        entries.extend(wheelset_rows(wheelsets[1], frame, "-b", "p"));
    }
    assert_rows(&model.physical, &sparse(14, &entries), 0..14, "bogie vehicle");
    let ids: Vec<&str> = model.derivation.steps.iter().map(|s| s.id).collect();
    assert_eq!(&ids[4..], ["BV-CREEPAGES", "BV-RAIL-FORCES", "BV-LAGRANGE", "BV-PHYSICAL-MATRIX"]);
}
