//! Wheelset and bogie models derived from contact geometry, rolling kinematics,
//! linear creep and Lagrange's equations.
//!
//! Assumptions (Wickens 1965, §§ "Equations of motion", "Application to bogies"):
//! small displacements and small contact angle `δ₀`; the wheel tread (radius
//! `R`) and rail head (radius `R′ < R`) are circular arcs in the transverse
//! plane; wheels rotate at `V/r₀`; creep forces are linear in the creepages,
//! `−f·γ` and `−f′·γ′`, with constant coefficients; the body moves forward at
//! constant speed `V` with no lateral motion; the bogie frame is rigid.
//!
//! Every model goes through the same pipeline — [`contact_geometry`],
//! creepages and generalised forces by virtual work, Lagrange's equations,
//! the physical matrix `P(p)` (with `p = d/dt`), the non-dimensional matrix
//! in `s = (l/V₀)·d/dt` and `w = 1/v = V₀/V`, and the non-dimensional groups
//! read off its coefficients.

use crate::assembly::{self, Anchor, Assembly, Body, Connection, Coordinates, StepIds, matrix_results};
use crate::derivation::{Derivation, ModelError, Step, coefficient, drop_products, first_order, in_step, int, sym};
use algebra::{Matrix, Poly, RatFunc, Rational, Var};

/// Names of the symbols the models use (plain-text parser syntax).
pub mod names {
    /// Physical quantities (all positive), with their meaning.
    pub const PHYSICAL: &[(&str, &str)] = &[
        ("m", "wheelset mass"),
        ("C", "wheelset yaw moment of inertia"),
        ("W", "axle load"),
        ("k1", "longitudinal suspension stiffness, per side"),
        ("k2", "lateral suspension stiffness, per side"),
        ("d1", "longitudinal suspension viscous damping, per side"),
        ("d2", "lateral suspension viscous damping, per side"),
        ("d", "lateral half-span of the longitudinal suspension"),
        ("l", "half the distance between the contact points"),
        ("r0", "rolling radius in the central position"),
        ("f", "longitudinal creep coefficient"),
        ("f_p", "lateral creep coefficient f′"),
        ("R", "transverse radius of the wheel tread"),
        ("R_p", "transverse radius of the rail head R′"),
        ("delta0", "contact angle in the central position δ₀"),
        ("V", "forward speed"),
        ("V0", "reference speed"),
        ("Mb", "bogie mass γm (frame with both wheelsets)"),
        ("Ib", "bogie yaw moment of inertia j̄ml²"),
        ("b", "semi-wheelbase βl"),
    ];
    /// The non-dimensional Laplace variable `s = (l/V₀) d/dt`.
    pub const S: &str = "s";
    /// `w = 1/v = V₀/V`.
    pub const W_INV_SPEED: &str = "w";
    /// The physical Laplace variable `p = d/dt`.
    pub const P: &str = "p";
}

fn var(name: &str) -> Var {
    Var::new(name)
}

/// Results of the contact-geometry derivation (Fig. 2, eqs. 2–5).
#[derive(Clone, Debug)]
pub struct Contact {
    /// Effective conicity `λ = Rδ₀/(R − R′)`.
    pub conicity: RatFunc,
    /// `ε = l/(R − R′)`.
    pub eps: RatFunc,
    /// Gravitational lateral stiffness: the resultant is `−stiffness · q₁`.
    pub gravitational_stiffness: RatFunc,
}

/// Contact geometry: contact angles, rolling radii, normal reactions and their lateral resultant.
pub fn contact_geometry(derivation: &mut Derivation) -> Result<Contact, ModelError> {
    let q1 = sym("q1");
    let (r, r_p, delta0, l) = (sym("R"), sym("R_p"), sym("delta0"), sym("l"));
    let gap = &r - &r_p;
    // Internal contact of two circular arcs: the lateral offset of the tread centre
    // from the rail-head centre is (R − R′) sin δ ≈ (R − R′) δ; displacing the wheelset
    // by q₁ adds q₁ to it on wheel A and subtracts it on wheel B.
    let delta_a = in_step("WS-CONTACT-ANGLE", (&(&gap * &delta0) + &q1).checked_div(&gap))?;
    let delta_b = in_step("WS-CONTACT-ANGLE", (&(&gap * &delta0) - &q1).checked_div(&gap))?;
    let eps = in_step("WS-CONTACT-ANGLE", l.checked_div(&gap))?;
    derivation.push(Step {
        id: "WS-CONTACT-ANGLE",
        title: "Contact angles (eqs. 2, 3)",
        input: "tangency of tread arc R and rail-head arc R′: lateral offset of their centres (R − R′) sin δ ≈ (R − R′) δ, \
                equal to its central value (R − R′) δ₀ plus ±q₁"
            .into(),
        operation: "solve the tangency condition for δ on each wheel".into(),
        results: vec![("delta_A".into(), delta_a.clone()), ("delta_B".into(), delta_b.clone()), ("eps".into(), eps.clone())],
    });

    // Rolling radius: r − r₀ = R (cos δ₀ − cos δ) ≈ (R/2)(δ² − δ₀²), kept to first order in q₁.
    let half = RatFunc::constant(Rational::HALF);
    let radius_change = |delta: &RatFunc| -> Result<RatFunc, ModelError> {
        let change = &(&half * &r) * &(&(delta * delta) - &(&delta0 * &delta0));
        first_order(&change, &[var("q1")])
    };
    let r_a = radius_change(&delta_a)?;
    let r_b = radius_change(&delta_b)?;
    let conicity = coefficient(&r_a, var("q1"), 1)?;
    derivation.push(Step {
        id: "WS-ROLLING-RADIUS",
        title: "Rolling radii and effective conicity (eqs. 4, 5)",
        input: "r − r₀ = R (cos δ₀ − cos δ), cos x ≈ 1 − x²/2".into(),
        operation: "substitute δ from WS-CONTACT-ANGLE and keep the first order in q₁".into(),
        results: vec![("r_A - r0".into(), r_a), ("r_B - r0".into(), r_b), ("lambda".into(), conicity.clone())],
    });

    // Normal reactions from vertical and roll equilibrium: N + N′ = W, (N′ − N) l = r₀ Q₁,
    // Q₁ being the lateral force the rails exert (acting r₀ below the axle).
    let (w, r0, q1_force) = (sym("W"), sym("r0"), sym("Q1"));
    let system = in_step("WS-NORMAL-REACTIONS", Matrix::from_rows(vec![vec![int(1), int(1)], vec![-&l, l.clone()]]))?;
    let rhs = [w.clone(), &r0 * &q1_force];
    let (n_a, n_b) = solve_2x2(&system, &rhs, "WS-NORMAL-REACTIONS")?;
    derivation.push(Step {
        id: "WS-NORMAL-REACTIONS",
        title: "Normal reactions",
        input: "vertical equilibrium N + N′ = W; roll equilibrium (N′ − N) l = r₀ Q₁".into(),
        operation: "solve the two linear equations (Cramer's rule)".into(),
        results: vec![("N".into(), n_a.clone()), ("N_p".into(), n_b.clone())],
    });

    // Lateral resultant of the normal reactions, N′δ′ − Nδ (Fig. 2 sign convention).
    let resultant = &(&n_b * &delta_b) - &(&n_a * &delta_a);
    let linear = first_order(&resultant, &[var("q1"), var("Q1")])?;
    let (kept, dropped) = drop_products(&linear, var("delta0"), &[var("q1"), var("Q1")])?;
    let gravitational_stiffness = -&coefficient(&kept, var("q1"), 1)?;
    derivation.push(Step {
        id: "WS-GRAVITATIONAL-STIFFNESS",
        title: "Lateral resultant of the normal reactions",
        input: "N′δ′ − Nδ with N, N′ from WS-NORMAL-REACTIONS and δ, δ′ from WS-CONTACT-ANGLE".into(),
        operation: "expand to first order in q₁ and Q₁, then drop products of δ₀ with them (δ₀ is of the order of the \
                    displacements)"
            .into(),
        results: vec![
            ("N_p*delta_B - N*delta_A".into(), kept),
            ("dropped".into(), dropped),
            ("gravitational stiffness".into(), gravitational_stiffness.clone()),
        ],
    });
    Ok(Contact { conicity, eps, gravitational_stiffness })
}

fn solve_2x2(a: &Matrix<RatFunc>, rhs: &[RatFunc; 2], step: &str) -> Result<(RatFunc, RatFunc), ModelError> {
    let det = in_step(step, a.det())?;
    let mut a0 = a.clone();
    a0.set(0, 0, rhs[0].clone());
    a0.set(1, 0, rhs[1].clone());
    let mut a1 = a.clone();
    a1.set(0, 1, rhs[0].clone());
    a1.set(1, 1, rhs[1].clone());
    let x0 = in_step(step, in_step(step, a0.det())?.checked_div(&det))?;
    let x1 = in_step(step, in_step(step, a1.det())?.checked_div(&det))?;
    Ok((x0, x1))
}

/// A non-dimensional group: its name and its value in physical quantities.
#[derive(Clone, Debug)]
pub struct Group {
    /// Name in parser syntax (`mu_p`, `eps2bb`, …).
    pub name: &'static str,
    /// Value in the physical quantities.
    pub value: RatFunc,
    /// Where it was read off the non-dimensional matrix.
    pub defined_by: String,
}

/// Where a group is read from: entry, powers of `s` and `w`, an optional
/// filter (terms containing a variable), and optional divisor (another group)
/// and integer multiplicity.
struct Slot {
    name: &'static str,
    entry: (usize, usize),
    s_power: u32,
    w_power: u32,
    containing: Option<&'static str>,
    divided_by: Option<&'static str>,
    multiplicity: i64,
}

const fn slot(name: &'static str, entry: (usize, usize), s_power: u32, w_power: u32) -> Slot {
    Slot { name, entry, s_power, w_power, containing: None, divided_by: None, multiplicity: 1 }
}

/// A derived model.
#[derive(Clone, Debug)]
pub struct Model {
    /// `"wheelset"` or `"bogie"`.
    pub kind: &'static str,
    /// The derivation steps, in order.
    pub derivation: Derivation,
    /// `P(p)` in physical quantities (`p = d/dt`), rows: lateral force, yaw moment.
    pub physical: Matrix<RatFunc>,
    /// The non-dimensional matrix in `s`, `w` and physical quantities.
    pub nondimensional: Matrix<RatFunc>,
    /// The groups read off `nondimensional`.
    pub groups: Vec<Group>,
    /// The non-dimensional matrix in `s`, `w` and the group symbols.
    pub grouped: Matrix<Poly>,
}

impl Model {
    /// The group called `name`.
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// The characteristic polynomial `det G(s)` in `s`, `w` and the group symbols.
    pub fn characteristic_polynomial(&self) -> Result<Poly, ModelError> {
        in_step("characteristic polynomial", self.grouped.det())
    }

    /// Replaces every group symbol by its value in physical quantities.
    pub fn groups_to_physical(&self, e: &RatFunc) -> Result<RatFunc, ModelError> {
        let mut out = e.clone();
        for g in &self.groups {
            out = in_step("groups_to_physical", out.substitute(Var::new(g.name), &g.value))?;
        }
        Ok(out)
    }
}

fn nondimensionalise(physical: &Matrix<RatFunc>) -> Result<Matrix<RatFunc>, ModelError> {
    let (l, m, v0) = (sym("l"), sym("m"), sym("V0"));
    let p_value = in_step("WS-NONDIM", (&v0 * &sym(names::S)).checked_div(&l))?;
    let v_value = in_step("WS-NONDIM", v0.checked_div(&sym(names::W_INV_SPEED)))?;
    // Lengths by l (q₁ = l φ₁), time by l/V₀, forces by m V₀²/l, moments by m V₀².
    let force_scale = in_step("WS-NONDIM", (&m * &(&v0 * &v0)).checked_div(&l))?;
    let scales = [force_scale.clone(), &force_scale * &l];
    let column = [l.clone(), int(1)];
    let mut out = Matrix::zeros(2, 2);
    for (i, scale) in scales.iter().enumerate() {
        for (k, column_scale) in column.iter().enumerate() {
            let e = physical.get(i, k) * column_scale;
            let e = in_step("WS-NONDIM", e.substitute(var(names::P), &p_value))?;
            let e = in_step("WS-NONDIM", e.substitute(var("V"), &v_value))?;
            let e = in_step("WS-NONDIM", e.checked_div(scale))?;
            for x in [names::S, names::W_INV_SPEED] {
                if e.denom_contains(var(x)) {
                    return Err(ModelError::Form(format!("entry ({i},{k}) is not polynomial in {x}: {e}")));
                }
            }
            out.set(i, k, e);
        }
    }
    Ok(out)
}

fn read_groups(nd: &Matrix<RatFunc>, slots: &[Slot], known: &[Group]) -> Result<Vec<Group>, ModelError> {
    let mut groups: Vec<Group> = Vec::new();
    for s in slots {
        let entry = nd.get(s.entry.0, s.entry.1);
        let c = coefficient(&coefficient(entry, var(names::S), s.s_power)?, var(names::W_INV_SPEED), s.w_power)?;
        let c = match s.containing {
            Some(x) => {
                let x = var(x);
                let num = Poly::from_terms(c.numer().terms().iter().filter(|t| t.0.exponent(x) > 0).cloned());
                RatFunc::over_denominator_of(num, &c)
            }
            None => c,
        };
        let mut value = in_step("groups", c.checked_div(&RatFunc::constant(Rational::integer(s.multiplicity))))?;
        if let Some(divisor) = s.divided_by {
            let g = groups
                .iter()
                .chain(known)
                .find(|g| g.name == divisor)
                .ok_or_else(|| ModelError::Form(format!("group {divisor} must be read before {}", s.name)))?;
            value = in_step("groups", value.checked_div(&g.value))?;
        }
        let mut defined_by =
            format!("coefficient of s^{} w^{} in entry ({},{})", s.s_power, s.w_power, s.entry.0 + 1, s.entry.1 + 1);
        if let Some(x) = s.containing {
            defined_by.push_str(&format!(", terms containing {x}"));
        }
        if s.multiplicity != 1 {
            defined_by = format!("({defined_by}) / {}", s.multiplicity);
        }
        if let Some(d) = s.divided_by {
            defined_by = format!("({defined_by}) / {d}");
        }
        groups.push(Group { name: s.name, value, defined_by });
    }
    Ok(groups)
}

/// Writes a coefficient as a small expression in the groups: `k·g`, `k·g·h` or `g + h`
/// with `k ∈ {±1, ±2, ±4}`, or a constant.
fn express_in_groups(c: &RatFunc, groups: &[Group]) -> Option<Poly> {
    if let Some(p) = c.as_poly()
        && let Some(k) = p.as_constant()
    {
        return Some(Poly::constant(k));
    }
    let multiples = [1i64, -1, 2, -2, 4, -4];
    for g in groups {
        for k in multiples {
            if *c == &RatFunc::constant(Rational::integer(k)) * &g.value {
                return Some(Poly::symbol(g.name).scale(&Rational::integer(k)));
            }
        }
    }
    for (i, g) in groups.iter().enumerate() {
        for h in &groups[i..] {
            let product = &g.value * &h.value;
            for k in multiples {
                if *c == &RatFunc::constant(Rational::integer(k)) * &product {
                    return Some((&Poly::symbol(g.name) * &Poly::symbol(h.name)).scale(&Rational::integer(k)));
                }
            }
            if *c == &g.value + &h.value {
                return Some(&Poly::symbol(g.name) + &Poly::symbol(h.name));
            }
        }
    }
    None
}

fn group_matrix(nd: &Matrix<RatFunc>, groups: &[Group]) -> Result<Matrix<Poly>, ModelError> {
    let (s, w) = (var(names::S), var(names::W_INV_SPEED));
    let mut out = Matrix::zeros(nd.rows(), nd.cols());
    for i in 0..nd.rows() {
        for k in 0..nd.cols() {
            let e = nd.get(i, k);
            let mut entry = Poly::zero();
            let num = e.numer();
            for a in 0..=num.degree_in(s).unwrap_or(0) {
                let cs = coefficient(e, s, a)?;
                for b in 0..=cs.numer().degree_in(w).unwrap_or(0) {
                    let c = coefficient(&cs, w, b)?;
                    if c.is_zero() {
                        continue;
                    }
                    let g = express_in_groups(&c, groups).ok_or_else(|| {
                        ModelError::Form(format!(
                            "coefficient of s^{a} w^{b} in entry ({},{}) = {c} is not a group",
                            i + 1,
                            k + 1
                        ))
                    })?;
                    let monomial = &Poly::var(s).pow(a) * &Poly::var(w).pow(b);
                    entry = &entry + &(&g * &monomial);
                }
            }
            out.set(i, k, entry);
        }
    }
    Ok(out)
}

fn check_grouping(model: &Model) -> Result<(), ModelError> {
    for i in 0..2 {
        for k in 0..2 {
            let back = model.groups_to_physical(&RatFunc::from_poly(model.grouped.get(i, k).clone()))?;
            if back != *model.nondimensional.get(i, k) {
                return Err(ModelError::Form(format!(
                    "grouped entry ({},{}) does not reproduce the derived one",
                    i + 1,
                    k + 1
                )));
            }
        }
    }
    Ok(())
}

const WHEELSET_SLOTS: &[Slot] = &[
    slot("mu_p", (0, 0), 1, 1),
    slot("zeta2", (0, 0), 1, 0),
    Slot { containing: Some("k2"), ..slot("eps2", (0, 0), 0, 0) },
    Slot { containing: Some("W"), ..slot("eps2b", (0, 0), 0, 0) },
    slot("eps2bb", (0, 0), 0, 0),
    slot("mu", (1, 1), 1, 1),
    slot("zeta1", (1, 1), 1, 0),
    slot("j", (1, 1), 2, 0),
    slot("eps1", (1, 1), 0, 0),
    Slot { divided_by: Some("mu"), ..slot("alpha", (1, 0), 0, 0) },
];

const BOGIE_SLOTS: &[Slot] = &[
    slot("gamma", (0, 0), 2, 0),
    slot("eps2s", (0, 0), 0, 0),
    slot("jbar", (1, 1), 2, 0),
    Slot { multiplicity: 2, ..slot("mubar", (1, 1), 1, 1) },
    slot("eps1s", (1, 1), 0, 0),
];

/// Step IDs of the paper's two models (their wording is the paper's eq. 1).
fn paper_steps(prefix: &'static str) -> StepIds {
    let ws = prefix == "WS";
    StepIds {
        creepages: if ws { "WS-CREEPAGES" } else { "BG-CREEPAGES" },
        rail_forces: if ws { "WS-RAIL-FORCES" } else { "BG-RAIL-FORCES" },
        lagrange: if ws { "WS-LAGRANGE" } else { "BG-LAGRANGE" },
        physical: if ws { "WS-PHYSICAL-MATRIX" } else { "BG-PHYSICAL-MATRIX" },
        lagrange_title: "Equations of motion (eq. 1)",
        lagrange_input: "T = ½M q̇₁² + ½I q̇₂²; springs and dampers k₁, d₁ at lateral ±d (longitudinal) and k₂, d₂ (lateral), per side".into(),
    }
}

/// One body with coordinates `q1` (lateral) and `q2` (yaw), carrying wheelsets at
/// `offsets` and hung from the ground by the paper's suspension `k₁, k₂, d₁, d₂` at `±d`.
fn paper_assembly(
    kind: &'static str,
    mass: &str,
    yaw_inertia: &str,
    offsets: Vec<RatFunc>,
    prefix: &'static str,
) -> Assembly {
    let body = Body {
        name: kind.into(),
        description: kind.into(),
        mass: sym(mass),
        yaw_inertia: sym(yaw_inertia),
        lateral: 0,
        yaw: 1,
        wheelsets_on_rails: offsets,
    };
    let suspension = Connection {
        upper: Anchor::Ground,
        lower: 0,
        at: int(0),
        half_span: sym("d"),
        k_longitudinal: sym("k1"),
        c_longitudinal: sym("d1"),
        k_lateral: sym("k2"),
        c_lateral: sym("d2"),
    };
    Assembly {
        kind,
        coordinates: Coordinates::named(&["q1", "q2"]),
        bodies: vec![body],
        connections: vec![suspension],
        steps: paper_steps(prefix),
    }
}

/// Interns the paper models' symbols in the order their derivation first used them before the
/// general pipeline: the interning order fixes the order of terms, hence of floating-point
/// sums, and so keeps the generated reports byte-identical.
fn intern_in_paper_order(names: &[&str]) {
    for name in names {
        let _ = Var::new(name);
    }
}

/// The paper's wheelset as an assembly: one wheelset on the rails, hung from the ground.
pub fn wheelset_assembly() -> Assembly {
    intern_in_paper_order(&[
        "q1", "q2", "q1d", "q2d", "q1dd", "q2dd", "l", "r0", "V", "f", "f_p", "m", "C", "k1", "k2", "d1", "d2", "d",
    ]);
    paper_assembly("wheelset", "m", "C", vec![int(0)], "WS")
}

/// The paper's rigid bogie as an assembly: one rigid body carrying wheelsets at `±b`.
pub fn bogie_assembly() -> Assembly {
    intern_in_paper_order(&[
        "q1", "q2", "q1d", "q2d", "q1dd", "q2dd", "b", "l", "r0", "V", "f", "f_p", "Mb", "Ib", "k1", "k2", "d1", "d2",
        "d",
    ]);
    paper_assembly("bogie", "Mb", "Ib", vec![sym("b"), -&sym("b")], "BG")
}

/// Derives the elastically restrained wheelset (eqs. 1–9, 11, 36).
pub fn wheelset() -> Result<Model, ModelError> {
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation)?;
    let assembly = wheelset_assembly();
    let derived = assembly::derive(&assembly, &contact, &mut derivation)?;
    finish("wheelset", derivation, derived.physical, WHEELSET_SLOTS, &[], "WS")
}

/// Derives the rigid bogie: two wheelsets at `±b = ±βl` in a rigid frame (eq. 41).
pub fn bogie() -> Result<Model, ModelError> {
    let wheelset_groups = wheelset()?.groups;
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation)?;
    let assembly = bogie_assembly();
    let derived = assembly::derive(&assembly, &contact, &mut derivation)?;
    let mut model = finish("bogie", derivation, derived.physical, BOGIE_SLOTS, &wheelset_groups, "BG")?;
    // The wheelset groups keep their meaning; β = b/l is a group too.
    let beta =
        Group { name: "beta", value: in_step("BG", sym("b").checked_div(&sym("l")))?, defined_by: "b / l".into() };
    model.groups.push(beta);
    Ok(model)
}

fn finish(
    kind: &'static str,
    mut derivation: Derivation,
    physical: Matrix<RatFunc>,
    slots: &[Slot],
    known: &[Group],
    prefix: &'static str,
) -> Result<Model, ModelError> {
    let nondimensional = nondimensionalise(&physical)?;
    derivation.push(Step {
        id: if prefix == "WS" { "WS-NONDIM" } else { "BG-NONDIM" },
        title: "Non-dimensional equations (eq. 9 / 41)",
        input: "q₁ = l φ₁, q₂ = φ₂, d/dt = (V₀/l) s, V = V₀/w".into(),
        operation: "substitute; divide the force row by m V₀²/l and the moment row by m V₀²".into(),
        results: matrix_results("G", &nondimensional),
    });
    let mut groups = read_groups(&nondimensional, slots, known)?;
    let own_results = groups.iter().map(|g| (g.name.to_owned(), g.value.clone())).collect();
    groups.extend(known.iter().cloned());
    // Prefer the composite total stiffness over its parts when both match.
    let mut candidates = groups.clone();
    candidates.sort_by_key(|g| if g.name == "eps2bb" { 0 } else { 1 });
    let grouped = group_matrix(&nondimensional, &candidates)?;
    derivation.push(Step {
        id: if prefix == "WS" { "WS-GROUPS" } else { "BG-GROUPS" },
        title: "Non-dimensional groups",
        input: "the coefficients of the non-dimensional matrix".into(),
        operation: "name each coefficient; re-express every entry in the names and check it reproduces the matrix"
            .into(),
        results: own_results,
    });
    let model = Model { kind, derivation, physical, nondimensional, groups, grouped };
    check_grouping(&model)?;
    Ok(model)
}

/// Symbols of the assembled vehicles (beyond the wheel–rail symbols `l`, `r0`, `f`,
/// `f_p`, `R`, `R_p`, `delta0`, `W` and the wheelset's `m`, `C`).
pub mod assembly_names {
    /// Physical quantities (all positive, dampings non-negative), with their meaning.
    pub const PHYSICAL: &[(&str, &str)] = &[
        ("h_p", "primary suspension half-span"),
        ("kx_p", "primary longitudinal stiffness, per side"),
        ("ky_p", "primary lateral stiffness, per side"),
        ("cx_p", "primary longitudinal viscous damping, per side"),
        ("cy_p", "primary lateral viscous damping, per side"),
        ("m_f", "bogie frame mass (frame alone)"),
        ("I_f", "bogie frame yaw moment of inertia (frame alone)"),
        ("b", "semi-wheelbase of a bogie"),
        ("h_s", "secondary suspension half-span"),
        ("kx_s", "secondary longitudinal stiffness, per side"),
        ("ky_s", "secondary lateral stiffness, per side"),
        ("cx_s", "secondary longitudinal viscous damping, per side"),
        ("cy_s", "secondary lateral viscous damping, per side"),
        ("m_c", "car body mass"),
        ("I_c", "car body yaw moment of inertia"),
        ("a", "semi-spacing of the bogie centres or axles on the car body"),
    ];
}

/// A model derived by the general pipeline in its physical parameters only.
#[derive(Clone, Debug)]
pub struct PhysicalModel {
    /// Model kind, e.g. `"bogie_vehicle"`.
    pub kind: &'static str,
    /// The derivation steps, in order.
    pub derivation: Derivation,
    /// The assembly it was derived from.
    pub assembly: Assembly,
    /// `P(p)`, one row per coordinate, in physical quantities (`p = d/dt`).
    pub physical: Matrix<RatFunc>,
}

impl PhysicalModel {
    /// Name of coordinate `i` and the body it belongs to.
    pub fn coordinate(&self, i: usize) -> (String, String) {
        let name = self.assembly.coordinates.q[i].name().to_owned();
        let body = self.assembly.bodies.iter().find(|b| b.lateral == i || b.yaw == i);
        (name, body.map(|b| b.description.clone()).unwrap_or_default())
    }
}

/// Builds assemblies body by body with coordinates `y_<name>`, `psi_<name>`.
struct Builder {
    names: Vec<String>,
    bodies: Vec<Body>,
    connections: Vec<Connection>,
}

impl Builder {
    fn body(&mut self, name: &str, description: &str, mass: RatFunc, yaw_inertia: RatFunc, rails: bool) -> usize {
        let lateral = self.names.len();
        self.names.push(format!("y_{name}"));
        self.names.push(format!("psi_{name}"));
        self.bodies.push(Body {
            name: name.into(),
            description: description.into(),
            mass,
            yaw_inertia,
            lateral,
            yaw: lateral + 1,
            wheelsets_on_rails: if rails { vec![int(0)] } else { Vec::new() },
        });
        self.bodies.len() - 1
    }

    fn wheelset(&mut self, name: &str, description: &str) -> usize {
        self.body(name, description, sym("m"), sym("C"), true)
    }

    /// A connection of the `primary` (`_p`) or `secondary` (`_s`) symbols.
    fn connect(&mut self, upper: Anchor, lower: usize, at: RatFunc, level: &str) {
        self.connections.push(Connection {
            upper,
            lower,
            at,
            half_span: sym(&format!("h_{level}")),
            k_longitudinal: sym(&format!("kx_{level}")),
            c_longitudinal: sym(&format!("cx_{level}")),
            k_lateral: sym(&format!("ky_{level}")),
            c_lateral: sym(&format!("cy_{level}")),
        });
    }

    fn finish(self, kind: &'static str, prefix: &'static str, input: &str) -> Assembly {
        let names: Vec<&str> = self.names.iter().map(String::as_str).collect();
        let ids = match prefix {
            "FB" => ["FB-CREEPAGES", "FB-RAIL-FORCES", "FB-LAGRANGE", "FB-PHYSICAL-MATRIX"],
            "TA" => ["TA-CREEPAGES", "TA-RAIL-FORCES", "TA-LAGRANGE", "TA-PHYSICAL-MATRIX"],
            _ => ["BV-CREEPAGES", "BV-RAIL-FORCES", "BV-LAGRANGE", "BV-PHYSICAL-MATRIX"],
        };
        Assembly {
            kind,
            coordinates: Coordinates::named(&names),
            bodies: self.bodies,
            connections: self.connections,
            steps: StepIds {
                creepages: ids[0],
                rail_forces: ids[1],
                lagrange: ids[2],
                physical: ids[3],
                lagrange_title: "Equations of motion (Lagrange)",
                lagrange_input: input.into(),
            },
        }
    }
}

fn builder() -> Builder {
    Builder { names: Vec::new(), bodies: Vec::new(), connections: Vec::new() }
}

/// A bogie frame; `label` prefixes the descriptions ("front bogie ").
fn add_frame(builder: &mut Builder, frame_name: &str, label: &str) -> usize {
    let description = if label.is_empty() { "bogie frame".to_owned() } else { format!("{label}frame") };
    builder.body(frame_name, &description, sym("m_f"), sym("I_f"), false)
}

/// The two wheelsets of `frame`, at `±b`, in the primary suspension.
fn add_wheelsets(builder: &mut Builder, frame: usize, label: &str, wheelset_names: [&str; 2]) {
    for (name, (position, offset)) in wheelset_names.iter().zip([("leading", sym("b")), ("trailing", -&sym("b"))]) {
        let w = builder.wheelset(name, &format!("{label}{position} wheelset"));
        builder.connect(Anchor::Body(frame), w, offset, "p");
    }
}

/// The assembly of a flexible bogie: a frame (`m_f`, `I_f`) with two wheelsets at `±b`
/// in the primary suspension, the frame in the secondary suspension to a body moving straight on.
pub fn flexible_bogie_assembly() -> Assembly {
    let mut b = builder();
    let frame = add_frame(&mut b, "f", "");
    add_wheelsets(&mut b, frame, "", ["w1", "w2"]);
    b.connect(Anchor::Ground, frame, int(0), "s");
    b.finish(
        "flexible_bogie",
        "FB",
        "T = ½ Σ (m ẏ² + I ψ̇²) over frame and wheelsets; primary pairs kx_p, cx_p at ±h_p (longitudinal) and ky_p, \
         cy_p (lateral) between frame (at x = ±b) and each wheelset; secondary pairs kx_s, cx_s at ±h_s and ky_s, cy_s \
         between the ground and the frame centre",
    )
}

/// The assembly of a two-axle vehicle: a car body (`m_c`, `I_c`) with wheelsets at `±a`
/// in the primary suspension.
pub fn two_axle_vehicle_assembly() -> Assembly {
    let mut b = builder();
    let body = b.body("c", "car body", sym("m_c"), sym("I_c"), false);
    for (name, (position, offset)) in ["w1", "w2"].iter().zip([("leading", sym("a")), ("trailing", -&sym("a"))]) {
        let w = b.wheelset(name, &format!("{position} wheelset"));
        b.connect(Anchor::Body(body), w, offset, "p");
    }
    b.finish(
        "two_axle_vehicle",
        "TA",
        "T = ½ Σ (m ẏ² + I ψ̇²) over body and wheelsets; primary pairs kx_p, cx_p at ±h_p (longitudinal) and ky_p, \
         cy_p (lateral) between the body (at x = ±a) and each wheelset",
    )
}

/// The assembly of a bogie vehicle: a car body with two flexible bogies at `±a` in the
/// secondary suspension (attached at the frame centres), each with two wheelsets at `±b`.
pub fn bogie_vehicle_assembly() -> Assembly {
    let mut b = builder();
    let body = b.body("c", "car body", sym("m_c"), sym("I_c"), false);
    let front = add_frame(&mut b, "f1", "front bogie ");
    let rear = add_frame(&mut b, "f2", "rear bogie ");
    add_wheelsets(&mut b, front, "front bogie ", ["w1", "w2"]);
    add_wheelsets(&mut b, rear, "rear bogie ", ["w3", "w4"]);
    b.connect(Anchor::Body(body), front, sym("a"), "s");
    b.connect(Anchor::Body(body), rear, -&sym("a"), "s");
    // Descriptions of the wheelsets read "front bogie, leading wheelset".
    for body in &mut b.bodies {
        body.description = body.description.replacen("bogie ", "bogie, ", 1).replace("bogie, frame", "bogie frame");
    }
    b.finish(
        "bogie_vehicle",
        "BV",
        "T = ½ Σ (m ẏ² + I ψ̇²) over body, frames and wheelsets; primary pairs kx_p, cx_p at ±h_p and ky_p, cy_p \
         between each frame (at x = ±b) and its wheelsets; secondary pairs kx_s, cx_s at ±h_s and ky_s, cy_s between \
         the body (at x = ±a) and each frame centre",
    )
}

fn derive_physical(assembly: Assembly) -> Result<PhysicalModel, ModelError> {
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation)?;
    let derived = assembly::derive(&assembly, &contact, &mut derivation)?;
    Ok(PhysicalModel { kind: assembly.kind, derivation, assembly, physical: derived.physical })
}

/// Derives the flexible bogie (frame + 2 wheelsets, 6 coordinates).
pub fn flexible_bogie() -> Result<PhysicalModel, ModelError> {
    derive_physical(flexible_bogie_assembly())
}

/// Derives the two-axle vehicle (body + 2 wheelsets, 6 coordinates).
pub fn two_axle_vehicle() -> Result<PhysicalModel, ModelError> {
    derive_physical(two_axle_vehicle_assembly())
}

/// Derives the bogie vehicle (body + 2 frames + 4 wheelsets, 14 coordinates).
pub fn bogie_vehicle() -> Result<PhysicalModel, ModelError> {
    derive_physical(bogie_vehicle_assembly())
}

/// The paper's wheelset or rigid bogie through the same general pipeline, in physical quantities.
pub fn paper_physical(kind: &str) -> Result<PhysicalModel, ModelError> {
    match kind {
        "wheelset" => derive_physical(wheelset_assembly()),
        _ => derive_physical(bogie_assembly()),
    }
}

/// Checks written for mutants that survived `cargo mutants` (docs/mutation-testing.md): the private
/// group matching and the grouping check, on cases worked by hand.
#[cfg(test)]
mod mutation_kills {
    use super::*;

    fn group(name: &'static str, value: &str) -> Group {
        Group { name, value: algebra::parse(value).expect("parses"), defined_by: String::new() }
    }

    fn poly(text: &str) -> Poly {
        algebra::parse_poly(text).expect("a polynomial")
    }

    #[test]
    fn a_coefficient_is_written_as_a_multiple_a_product_or_a_sum_of_groups() {
        let groups = [group("g", "x/z"), group("h", "y")];
        let express = |text: &str| express_in_groups(&algebra::parse(text).expect("parses"), &groups);
        assert_eq!(express("3/2"), Some(poly("3/2")));
        for k in ["1", "-1", "2", "-2", "4", "-4"] {
            assert_eq!(express(&format!("{k}*x/z")), Some(poly(&format!("{k}*g"))), "{k} g");
            assert_eq!(express(&format!("{k}*x*y/z")), Some(poly(&format!("{k}*g*h"))), "{k} g h");
            assert_eq!(express(&format!("{k}*y^2")), Some(poly(&format!("{k}*h^2"))), "{k} h h");
        }
        assert_eq!(express("x/z + y"), Some(poly("g + h")));
        // Not k g, k g h or g + h with k in {±1, ±2, ±4}.
        for text in ["3*x/z", "x/z - y", "x/z + 2*y", "x*y", "x^2*y/z^2", "z"] {
            assert_eq!(express(text), None, "{text}");
        }
    }

    #[test]
    fn a_grouping_that_does_not_reproduce_the_matrix_is_refused() {
        let model = wheelset().expect("derives");
        assert!(check_grouping(&model).is_ok());
        for (i, k) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let mut wrong = model.clone();
            let entry = wrong.grouped.get(i, k) + &Poly::symbol("mu");
            wrong.grouped.set(i, k, entry);
            assert!(check_grouping(&wrong).is_err(), "entry ({i}, {k}) changed and accepted");
        }
    }
}
