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

/// Generalised coordinates `q`, velocities `q̇` and accelerations `q̈`.
#[derive(Clone, Debug)]
pub struct Coordinates {
    /// Displacements: lateral `q1`, yaw `q2`.
    pub q: [Var; 2],
    /// Velocities `q1d`, `q2d`.
    pub qd: [Var; 2],
    /// Accelerations `q1dd`, `q2dd`.
    pub qdd: [Var; 2],
}

impl Coordinates {
    fn lateral_and_yaw() -> Coordinates {
        Coordinates { q: [var("q1"), var("q2")], qd: [var("q1d"), var("q2d")], qdd: [var("q1dd"), var("q2dd")] }
    }

    fn all(&self) -> Vec<Var> {
        self.q.iter().chain(&self.qd).chain(&self.qdd).copied().collect()
    }

    /// `d/dt e` for `e` depending on `q` and `q̇` (chain rule).
    fn time_derivative(&self, e: &RatFunc) -> RatFunc {
        let mut out = RatFunc::zero();
        for i in 0..2 {
            out = &out + &(&e.derivative(self.q[i]) * &RatFunc::from_poly(Poly::var(self.qd[i])));
            out = &out + &(&e.derivative(self.qd[i]) * &RatFunc::from_poly(Poly::var(self.qdd[i])));
        }
        out
    }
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

/// A wheelset mounted at longitudinal offset `offset` in a rigid frame whose
/// lateral displacement and yaw are the coordinates `q1`, `q2`.
struct MountedWheelset {
    offset: RatFunc,
}

/// The generalised forces on the frame from the rails, with the creepages of each wheel.
fn rail_forces(
    coordinates: &Coordinates,
    wheelsets: &[MountedWheelset],
    contact: &Contact,
    derivation: &mut Derivation,
    prefix: &'static str,
) -> Result<[RatFunc; 2], ModelError> {
    let (q1, q2) = (RatFunc::from_poly(Poly::var(coordinates.q[0])), RatFunc::from_poly(Poly::var(coordinates.q[1])));
    let (l, r0, v) = (sym("l"), sym("r0"), sym("V"));
    let (f, f_p) = (sym("f"), sym("f_p"));
    let lambda = &contact.conicity;
    let coords: Vec<Var> = coordinates.all();
    let mut generalised = [RatFunc::zero(), RatFunc::zero()];
    let mut creep_results = Vec::new();
    for (k, ws) in wheelsets.iter().enumerate() {
        // The axle centre of this wheelset moves laterally by y = q₁ + a·q₂ (a its offset).
        let lateral = &q1 + &(&ws.offset * &q2);
        for (side, c) in [("A", l.clone()), ("B", -&l)] {
            // Body-fixed contact point (a, c) in world axes, linearised: (Vt + a − c·q₂, q₁ + a·q₂ + c).
            let x = &ws.offset - &(&c * &q2);
            let y = &lateral + &c;
            let x_rate = &v + &coordinates.time_derivative(&x);
            let y_rate = coordinates.time_derivative(&y);
            // Wheel spins at V/r₀ with rolling radius r₀ ± λ y; its rolling velocity points along the yawed wheel.
            let sign = if side == "A" { int(1) } else { int(-1) };
            let radius = &r0 + &(&sign * &(lambda * &lateral));
            let rolling_speed = in_step(prefix, (&v * &radius).checked_div(&r0))?;
            let rolling_x = rolling_speed.clone();
            let rolling_y = &rolling_speed * &q2;
            let gamma = first_order(&in_step(prefix, (&x_rate - &rolling_x).checked_div(&v))?, &coords)?;
            let gamma_p = first_order(&in_step(prefix, (&y_rate - &rolling_y).checked_div(&v))?, &coords)?;
            let (fx, fy) = (-&(&f * &gamma), -&(&f_p * &gamma_p));
            for (i, qi) in coordinates.q.iter().enumerate() {
                let virtual_work = &(&fx * &x.derivative(*qi)) + &(&fy * &y.derivative(*qi));
                generalised[i] = &generalised[i] + &virtual_work;
            }
            let label = if wheelsets.len() == 1 { side.to_owned() } else { format!("{}{}", side, k + 1) };
            creep_results.push((format!("gamma_{label}"), gamma));
            creep_results.push((format!("gamma_p_{label}"), gamma_p));
        }
        // Lateral resultant of the normal reactions of this wheelset, acting at its axle.
        let gravity = -&(&contact.gravitational_stiffness * &lateral);
        for (i, qi) in coordinates.q.iter().enumerate() {
            generalised[i] = &generalised[i] + &(&gravity * &lateral.derivative(*qi));
        }
    }
    let id = if prefix == "WS" { "WS-CREEPAGES" } else { "BG-CREEPAGES" };
    derivation.push(Step {
        id,
        title: "Creepages (eqs. 6, 7)",
        input: "creepage = (actual − pure-rolling velocity of the contact point) / V, longitudinal and lateral".into(),
        operation: "differentiate the linearised contact-point positions, subtract the rolling velocity V r/r₀ along \
                    the yawed wheel, divide by V, keep the first order"
            .into(),
        results: creep_results,
    });
    let id = if prefix == "WS" { "WS-RAIL-FORCES" } else { "BG-RAIL-FORCES" };
    derivation.push(Step {
        id,
        title: "Generalised forces from the rails (eq. 8)",
        input: "creep forces −f γ, −f′ γ′ at each contact; normal-reaction resultant of each wheelset".into(),
        operation: "virtual work: Qᵢ = Σ (Fₓ ∂x/∂qᵢ + F_y ∂y/∂qᵢ)".into(),
        results: vec![("Q1".into(), generalised[0].clone()), ("Q2".into(), generalised[1].clone())],
    });
    Ok(generalised)
}

/// Inertia and suspension of the body on which the rails act.
struct Carrier {
    mass: RatFunc,
    yaw_inertia: RatFunc,
}

/// Equations of motion by Lagrange's equations; returns `[EOM₁, EOM₂]` (each `= 0`)
/// and records the suspension-only left-hand sides (eq. 1).
fn lagrange(
    coordinates: &Coordinates,
    carrier: &Carrier,
    rail: &[RatFunc; 2],
    derivation: &mut Derivation,
    id: &'static str,
) -> Result<[RatFunc; 2], ModelError> {
    let half = RatFunc::constant(Rational::HALF);
    let qd = |i: usize| RatFunc::from_poly(Poly::var(coordinates.qd[i]));
    let q = |i: usize| RatFunc::from_poly(Poly::var(coordinates.q[i]));
    let kinetic = &half * &(&(&carrier.mass * &(&qd(0) * &qd(0))) + &(&carrier.yaw_inertia * &(&qd(1) * &qd(1))));
    // Suspension to the body: on each side (c = ±d) a longitudinal spring k₁ and damper d₁
    // at (0, c), deflected by −c·q₂, and a lateral spring k₂ and damper d₂ deflected by q₁.
    let (k1, k2, d1, d2, d) = (sym("k1"), sym("k2"), sym("d1"), sym("d2"), sym("d"));
    let mut potential = RatFunc::zero();
    let mut dissipation = RatFunc::zero();
    for c in [d.clone(), -&d] {
        let longitudinal = -&(&c * &q(1));
        let longitudinal_rate = -&(&c * &qd(1));
        potential = &potential + &(&half * &(&k1 * &(&longitudinal * &longitudinal)));
        potential = &potential + &(&half * &(&k2 * &(&q(0) * &q(0))));
        dissipation = &dissipation + &(&half * &(&d1 * &(&longitudinal_rate * &longitudinal_rate)));
        dissipation = &dissipation + &(&half * &(&d2 * &(&qd(0) * &qd(0))));
    }
    let mut suspension_lhs = Vec::new();
    let mut equations = [RatFunc::zero(), RatFunc::zero()];
    for i in 0..2 {
        let momentum = kinetic.derivative(coordinates.qd[i]);
        let lhs = &(&coordinates.time_derivative(&momentum) + &dissipation.derivative(coordinates.qd[i]))
            + &potential.derivative(coordinates.q[i]);
        equations[i] = &lhs - &rail[i];
        suspension_lhs.push((format!("lhs{}", i + 1), lhs));
    }
    let mut results =
        vec![("T".into(), kinetic), ("V_suspension".into(), potential), ("D_suspension".into(), dissipation)];
    results.extend(suspension_lhs);
    results.push(("EOM1".into(), equations[0].clone()));
    results.push(("EOM2".into(), equations[1].clone()));
    derivation.push(Step {
        id,
        title: "Equations of motion (eq. 1)",
        input: "T = ½M q̇₁² + ½I q̇₂²; springs and dampers k₁, d₁ at lateral ±d (longitudinal) and k₂, d₂ (lateral), per side".into(),
        operation: "Lagrange: d/dt ∂T/∂q̇ᵢ + ∂D/∂q̇ᵢ + ∂V/∂qᵢ = Qᵢ".into(),
        results,
    });
    Ok(equations)
}

/// The physical matrix `P(p)` with `P(p)·q = 0` for `q ∝ e^{pt}`.
fn physical_matrix(coordinates: &Coordinates, equations: &[RatFunc; 2]) -> Result<Matrix<RatFunc>, ModelError> {
    let p = sym(names::P);
    let p2 = &p * &p;
    let mut m = Matrix::zeros(2, 2);
    for (i, eom) in equations.iter().enumerate() {
        let mut rebuilt = RatFunc::zero();
        for k in 0..2 {
            let (c0, c1, c2) = (
                eom.derivative(coordinates.q[k]),
                eom.derivative(coordinates.qd[k]),
                eom.derivative(coordinates.qdd[k]),
            );
            if c0
                .variables()
                .iter()
                .chain(&c1.variables())
                .chain(&c2.variables())
                .any(|v| coordinates.all().contains(v))
            {
                return Err(ModelError::Form(format!("equation {} is not linear in the coordinates", i + 1)));
            }
            let entry = &(&c0 + &(&c1 * &p)) + &(&c2 * &p2);
            rebuilt = &(&(&rebuilt + &(&c0 * &sym(coordinates.q[k].name()))) + &(&c1 * &sym(coordinates.qd[k].name())))
                + &(&c2 * &sym(coordinates.qdd[k].name()));
            m.set(i, k, entry);
        }
        if rebuilt != *eom {
            return Err(ModelError::Form(format!("equation {} has terms free of the coordinates", i + 1)));
        }
    }
    Ok(m)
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

/// Derives the elastically restrained wheelset (eqs. 1–9, 11, 36).
pub fn wheelset() -> Result<Model, ModelError> {
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation)?;
    let coordinates = Coordinates::lateral_and_yaw();
    let rail = rail_forces(&coordinates, &[MountedWheelset { offset: int(0) }], &contact, &mut derivation, "WS")?;
    let carrier = Carrier { mass: sym("m"), yaw_inertia: sym("C") };
    let equations = lagrange(&coordinates, &carrier, &rail, &mut derivation, "WS-LAGRANGE")?;
    finish("wheelset", derivation, &coordinates, &equations, WHEELSET_SLOTS, &[], "WS")
}

/// Derives the rigid bogie: two wheelsets at `±b = ±βl` in a rigid frame (eq. 41).
pub fn bogie() -> Result<Model, ModelError> {
    let wheelset_groups = wheelset()?.groups;
    let mut derivation = Derivation::default();
    let contact = contact_geometry(&mut derivation)?;
    let coordinates = Coordinates::lateral_and_yaw();
    let mounted = [MountedWheelset { offset: sym("b") }, MountedWheelset { offset: -&sym("b") }];
    let rail = rail_forces(&coordinates, &mounted, &contact, &mut derivation, "BG")?;
    let carrier = Carrier { mass: sym("Mb"), yaw_inertia: sym("Ib") };
    let equations = lagrange(&coordinates, &carrier, &rail, &mut derivation, "BG-LAGRANGE")?;
    let mut model = finish("bogie", derivation, &coordinates, &equations, BOGIE_SLOTS, &wheelset_groups, "BG")?;
    // The wheelset groups keep their meaning; β = b/l is a group too.
    let beta =
        Group { name: "beta", value: in_step("BG", sym("b").checked_div(&sym("l")))?, defined_by: "b / l".into() };
    model.groups.push(beta);
    Ok(model)
}

fn finish(
    kind: &'static str,
    mut derivation: Derivation,
    coordinates: &Coordinates,
    equations: &[RatFunc; 2],
    slots: &[Slot],
    known: &[Group],
    prefix: &'static str,
) -> Result<Model, ModelError> {
    let physical = physical_matrix(coordinates, equations)?;
    derivation.push(Step {
        id: if prefix == "WS" { "WS-PHYSICAL-MATRIX" } else { "BG-PHYSICAL-MATRIX" },
        title: "Physical matrix P(p)",
        input: "equations of motion, linear in q, q̇, q̈".into(),
        operation: "q ∝ e^{pt}: entry (i,k) = ∂EOMᵢ/∂q_k + p ∂EOMᵢ/∂q̇_k + p² ∂EOMᵢ/∂q̈_k".into(),
        results: matrix_results("P", &physical),
    });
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

fn matrix_results(name: &str, m: &Matrix<RatFunc>) -> Vec<(String, RatFunc)> {
    let mut out = Vec::new();
    for i in 0..m.rows() {
        for k in 0..m.cols() {
            out.push((format!("{name}[{},{}]", i + 1, k + 1), m.get(i, k).clone()));
        }
    }
    out
}
