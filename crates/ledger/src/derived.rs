//! The derived side of every formula claim: expressions computed from the
//! models of the `raildyn` crate, never typed in.
//!
//! Names are `model.quantity` (`wheelset.vc_sq`, `bogie.G_undamped`, …); each
//! is computed by a general operation on the derived model: a determinant,
//! a Hurwitz minor, a coefficient, a limit, a leading order.

use algebra::{Matrix, Poly, RatFunc, Rational, Var};
use raildyn::model::names;
use raildyn::stability::{CriticalPoint, critical_point, undamped};
use raildyn::{Model, ModelError};
use std::collections::BTreeMap;

/// A derived expression.
#[derive(Clone, Debug)]
pub enum Derived {
    /// A scalar.
    Scalar(RatFunc),
    /// A matrix of equations of motion.
    Matrix(Matrix<Poly>),
}

/// All models and derived expressions.
pub struct Symbolic {
    /// The wheelset.
    pub wheelset: Model,
    /// The bogie.
    pub bogie: Model,
    /// Exact critical point of the undamped wheelset.
    pub wheelset_critical: CriticalPoint,
    /// Exact critical point of the undamped bogie.
    pub bogie_critical: CriticalPoint,
    entries: BTreeMap<String, Derived>,
}

fn var(name: &str) -> Var {
    Var::new(name)
}

fn rf(p: &Poly) -> RatFunc {
    RatFunc::from_poly(p.clone())
}

pub use raildyn::asymptotics::{leading_order, low_speed_damping_sq};

/// `(Re, Im)` of a polynomial in `s` at `s = iν` (ν a real symbol).
pub fn at_imaginary(p: &Poly, nu: Var) -> (Poly, Poly) {
    let s = var(names::S);
    let mut re = Poly::zero();
    let mut im = Poly::zero();
    for (k, c) in p.coefficients_in(s).iter().enumerate() {
        let term = c * &Poly::var(nu).pow(k as u32);
        match k % 4 {
            0 => re = &re + &term,
            1 => im = &im + &term,
            2 => re = &re - &term,
            _ => im = &im - &term,
        }
    }
    (re, im)
}

/// The kinematic system: stiffnesses, suspension dampings and inertia removed (eq. 10).
fn kinematic(grouped: &Matrix<Poly>, keep_damping: bool) -> Matrix<Poly> {
    let s = var(names::S);
    let removed = |v: Var| {
        let n = v.name();
        let stiffness = n.starts_with("eps");
        let damping = n.starts_with("zeta") && !keep_damping;
        (stiffness || damping).then_some(Rational::ZERO)
    };
    grouped.map(|p| {
        let p = p.partial_eval(&removed);
        Poly::from_terms(p.terms().iter().filter(|t| t.0.exponent(s) < 2).cloned())
    })
}

/// `ν²` of the single oscillatory constituent of a kinematic system `det = c₂s² + c₀`.
fn kinematic_nu_sq(m: &Matrix<Poly>) -> Result<RatFunc, ModelError> {
    let s = var(names::S);
    let det = m.det().map_err(ModelError::in_step("kinematic determinant"))?;
    let c = det.coefficients_in(s);
    if c.len() != 3 || !c[1].is_zero() {
        return Err(ModelError::Form(format!("kinematic determinant is not c2 s^2 + c0: {det}")));
    }
    rf(&c[0]).checked_div(&rf(&c[2])).map_err(ModelError::in_step("kinematic frequency"))
}

impl Symbolic {
    /// Derives both models and every named expression.
    pub fn derive() -> Result<Symbolic, ModelError> {
        let wheelset = raildyn::wheelset()?;
        let bogie = raildyn::bogie()?;
        let wheelset_critical = critical_point(&undamped(&wheelset.grouped))?;
        let bogie_critical = critical_point(&undamped(&bogie.grouped))?;
        let mut s = Symbolic { wheelset, bogie, wheelset_critical, bogie_critical, entries: BTreeMap::new() };
        s.fill()?;
        Ok(s)
    }

    fn put(&mut self, name: &str, e: RatFunc) {
        self.entries.insert(name.to_owned(), Derived::Scalar(e));
    }

    fn fill(&mut self) -> Result<(), ModelError> {
        // Derivation-step results of the wheelset (contact, creep, Lagrange).
        let steps: Vec<(String, RatFunc)> = self
            .wheelset
            .derivation
            .steps
            .iter()
            .flat_map(|st| st.results.iter().map(move |(n, e)| (format!("{}:{}", st.id, n), e.clone())))
            .collect();
        for (n, e) in steps {
            self.put(&n, e);
        }
        let bogie_steps: Vec<(String, RatFunc)> = self
            .bogie
            .derivation
            .steps
            .iter()
            .filter(|st| st.id.starts_with("BG"))
            .flat_map(|st| st.results.iter().map(move |(n, e)| (format!("{}:{}", st.id, n), e.clone())))
            .collect();
        for (n, e) in bogie_steps {
            self.put(&n, e);
        }
        let groups: Vec<(String, RatFunc)> =
            self.bogie.groups.iter().map(|g| (format!("group.{}", g.name), g.value.clone())).collect();
        for (n, e) in groups {
            self.put(&n, e);
        }
        self.fill_energies()?;
        let w = var(names::W_INV_SPEED);
        for (prefix, model_is_wheelset) in [("wheelset", true), ("bogie", false)] {
            let (model, cp) = if model_is_wheelset {
                (self.wheelset.clone(), self.wheelset_critical.clone())
            } else {
                (self.bogie.clone(), self.bogie_critical.clone())
            };
            let grouped = model.grouped.clone();
            let g0 = undamped(&grouped);
            let char_damped = grouped.det().map_err(ModelError::in_step("characteristic polynomial"))?;
            let char0 = g0.det().map_err(ModelError::in_step("characteristic polynomial"))?;
            let kin = kinematic(&grouped, false);
            let kin_damped = kinematic(&grouped, true);
            let large = [var("mu"), var("mu_p"), var("mubar")];
            let (v0_sq, _) = leading_order(&cp.speed_sq, &large)?;
            let low = low_speed_damping_sq(&char0)?;
            let nu_kin = kinematic_nu_sq(&kin)?;
            let nu_kin_damped = kinematic_nu_sq(&kin_damped)?;
            // Kinematic mode (eq. 10): |φ₂/φ₁|² from row 1 at s = iν, with ν² the kinematic frequency.
            let nu = var("nu");
            let modulus_sq = |p: &Poly| {
                let (re, im) = at_imaginary(p, nu);
                &(&re * &re) + &(&im * &im)
            };
            let kin_ratio = even_powers_replaced(&modulus_sq(kin.get(0, 0)), nu, &nu_kin)?
                .checked_div(&even_powers_replaced(&modulus_sq(kin.get(0, 1)), nu, &nu_kin)?)
                .map_err(ModelError::in_step("kinematic amplitude ratio"))?;
            self.put(&format!("{prefix}.kinematic_amplitude_ratio_sq"), kin_ratio);
            self.entries.insert(format!("{prefix}.G"), Derived::Matrix(grouped.clone()));
            self.entries.insert(format!("{prefix}.G_undamped"), Derived::Matrix(g0.clone()));
            self.entries.insert(format!("{prefix}.G_kinematic"), Derived::Matrix(kin));
            self.entries.insert(format!("{prefix}.G_kinematic_damped"), Derived::Matrix(kin_damped));
            let s = var(names::S);
            for (k, p) in char0.coefficients_in(s).iter().enumerate() {
                self.put(&format!("{prefix}.p{k}"), rf(p));
            }
            for (k, p) in char_damped.coefficients_in(s).iter().enumerate() {
                self.put(&format!("{prefix}.damped.p{k}"), rf(p));
            }
            self.put(&format!("{prefix}.characteristic"), rf(&char0));
            // Eq. (13): the quartic split into the factor of the large roots, p₄s² + p₃s + p₂, and the
            // factor of the small roots, s² + (p₂p₁ − p₃p₀)/p₂² s + p₀/p₂ (its coefficients 2η₃, ν₃²).
            let pk: Vec<RatFunc> = char0.coefficients_in(s).iter().map(rf).collect();
            if pk.len() == 5 {
                let s_rf = rf(&Poly::var(s));
                let large_factor = &(&(&pk[4] * &(&s_rf * &s_rf)) + &(&pk[3] * &s_rf)) + &pk[2];
                self.put(&format!("{prefix}.large_root_factor"), large_factor);
                let p2_sq = &pk[2] * &pk[2];
                let two_p2_sq = &p2_sq * &RatFunc::constant(Rational::integer(2));
                let eta3 = (&(&pk[2] * &pk[1]) - &(&pk[3] * &pk[0]))
                    .checked_div(&two_p2_sq)
                    .map_err(ModelError::in_step("η₃"))?;
                self.put(&format!("{prefix}.eta3"), eta3);
                let freq = pk[0].checked_div(&pk[2]).map_err(ModelError::in_step("ν₃²"))?;
                self.put(&format!("{prefix}.nu3_sq"), freq);
            }
            self.put(&format!("{prefix}.delta3"), rf(&cp.hurwitz[2]));
            self.put(&format!("{prefix}.vc_sq"), cp.speed_sq.clone());
            self.put(&format!("{prefix}.wc_sq"), cp.speed_sq.recip().map_err(ModelError::in_step("w_c²"))?);
            self.put(&format!("{prefix}.nuc_sq"), cp.frequency_sq.clone());
            self.put(&format!("{prefix}.v0_sq"), v0_sq.clone());
            self.put(&format!("{prefix}.low_speed_damping_sq"), low);
            self.put(&format!("{prefix}.kinematic_nu_sq"), nu_kin.clone());
            self.put(&format!("{prefix}.kinematic_damped_nu_sq"), nu_kin_damped);
            // Kinematic circular frequency in physical terms: ω² = ν² (V₀/l)², with w = V₀/V.
            let (v0, l, v) = (rf(&Poly::symbol("V0")), rf(&Poly::symbol("l")), rf(&Poly::symbol("V")));
            let w_value = v0.checked_div(&v).map_err(ModelError::in_step("ω"))?;
            let omega_sq = (&nu_kin * &(&v0 * &v0)).checked_div(&(&l * &l)).map_err(ModelError::in_step("ω"))?;
            let omega_sq = omega_sq.substitute(w, &w_value).map_err(ModelError::in_step("ω"))?;
            self.put(&format!("{prefix}.kinematic_omega_sq"), model.groups_to_physical(&omega_sq)?);
            // Dimensional approximate critical speed squared, V₀² v₀² (eq. 34).
            let dimensional = &v0_sq * &(&v0 * &v0);
            self.put(&format!("{prefix}.vcrit_dimensional_sq"), model.groups_to_physical(&dimensional)?);
            // Damped model: frequency at the boundary p₁/p₃, and the critical conicity (Δ₃ linear in α).
            let hd = algebra::Hurwitz::new(&char_damped, s).map_err(ModelError::in_step("Hurwitz"))?;
            let nuc_damped = rf(&hd.p(1)).checked_div(&rf(&hd.p(3))).map_err(ModelError::in_step("ν_c²"))?;
            self.put(&format!("{prefix}.damped.nuc_sq"), nuc_damped);
            let d3 = hd.determinants().map_err(ModelError::in_step("Hurwitz"))?[2].clone();
            let alpha = var("alpha");
            let c = d3.coefficients_in(alpha);
            if c.len() == 2 {
                let alpha_c = (-&rf(&c[0])).checked_div(&rf(&c[1])).map_err(ModelError::in_step("α_c"))?;
                self.put(&format!("{prefix}.damped.alpha_c"), alpha_c);
            }
            // Stable at all speeds when Δ₃ = w^k (c₁ w² + c₀) has no root w² > 0: the condition c₀ > 0.
            let k = cp.hurwitz[2].monomial_gcd().exponent(w);
            self.put(&format!("{prefix}.stable_all_speeds_condition"), rf(&cp.hurwitz[2].coefficient(w, k)));
            self.put(&format!("{prefix}.damped.delta3"), rf(&d3));
            // Decreasing R is stabilising where ∂(V₀²v₀²)/∂R < 0.
            let vdim = model.groups_to_physical(&dimensional)?;
            self.put(&format!("{prefix}.stabilising_tread_condition"), -&vdim.derivative(var("R")));
            // Power balance: φ̇₁·(row 1) + φ̇₂·(row 2) of the undamped equations in the time domain.
            self.put(&format!("{prefix}.power_balance"), rf(&power_balance(&g0)));
            // Mode at the critical point: Φ₁/Φ₂ from the yaw row, −G₂₂(iν)/G₂₁.
            let nu = var("nu");
            let (re22, im22) = at_imaginary(g0.get(1, 1), nu);
            let g21 = rf(g0.get(1, 0));
            let re = (-&rf(&re22)).checked_div(&g21).map_err(ModelError::in_step("mode"))?;
            let im = (-&rf(&im22)).checked_div(&g21).map_err(ModelError::in_step("mode"))?;
            let modulus_sq = &(&re * &re) + &(&im * &im);
            self.put(&format!("{prefix}.phi_ratio_re"), re.clone());
            self.put(&format!("{prefix}.phi_ratio_im"), im.clone());
            self.put(&format!("{prefix}.tan_theta"), im.checked_div(&re).map_err(ModelError::in_step("θ"))?);
            self.put(
                &format!("{prefix}.amplitude_ratio_sq"),
                modulus_sq.recip().map_err(ModelError::in_step("a₂/a₁"))?,
            );
            // Lateral natural frequency: entry (1,1) without creep and damping, c₀/c₂.
            let lateral = kinematic_free_entry(g0.get(0, 0));
            let cs = lateral.coefficients_in(s);
            if cs.len() == 3 {
                let nat = rf(&cs[0]).checked_div(&rf(&cs[2])).map_err(ModelError::in_step("natural frequency"))?;
                self.put(&format!("{prefix}.lateral_natural_nu_sq"), nat);
            }
        }
        Ok(())
    }

    /// Kinetic and potential energy and the creep dissipation function of the wheelset in
    /// non-dimensional form: the physical `T`, `V` (suspension plus the potential of the
    /// gravitational stiffness) and `F = ½ Σ (fγ² + f′γ′²) V` with `q₁ = lφ₁`, `q₂ = φ₂`,
    /// `d/dt = (V₀/l) d/dτ`, `V = V₀/w`, energies divided by `mV₀²` and `F` by `mV₀³/l`.
    fn fill_energies(&mut self) -> Result<(), ModelError> {
        let m = self.wheelset.clone();
        let result = |name: &str| {
            m.derivation.result(name).cloned().ok_or_else(|| ModelError::Form(format!("no step result {name}")))
        };
        let (t, v_susp, stiffness) = (result("T")?, result("V_suspension")?, result("gravitational stiffness")?);
        let sym = |n: &str| rf(&Poly::symbol(n));
        let half = RatFunc::constant(Rational::HALF);
        let (l, v0, mass) = (sym("l"), sym("V0"), sym("m"));
        let w_speed = v0.checked_div(&sym("w")).map_err(ModelError::in_step("energies"))?;
        let substitutions = [
            ("q1", &l * &sym("phi1")),
            ("q2", sym("phi2")),
            ("q1d", &v0 * &sym("phi1d")),
            ("q2d", (&v0 * &sym("phi2d")).checked_div(&l).map_err(ModelError::in_step("energies"))?),
            ("V", w_speed),
        ];
        let nondim = |e: &RatFunc, scale: &RatFunc| -> Result<RatFunc, ModelError> {
            let mut e = e.clone();
            for (name, value) in &substitutions {
                e = e.substitute(var(name), value).map_err(ModelError::in_step("energies"))?;
            }
            e.checked_div(scale).map_err(ModelError::in_step("energies"))
        };
        let energy_scale = &mass * &(&v0 * &v0);
        let power_scale = (&energy_scale * &v0).checked_div(&l).map_err(ModelError::in_step("energies"))?;
        let potential = &v_susp + &(&half * &(&stiffness * &(&sym("q1") * &sym("q1"))));
        let mut dissipation_rate = RatFunc::zero();
        for wheel in ["A", "B"] {
            let (g, gp) = (result(&format!("gamma_{wheel}"))?, result(&format!("gamma_p_{wheel}"))?);
            let term = &(&sym("f") * &(&g * &g)) + &(&sym("f_p") * &(&gp * &gp));
            dissipation_rate = &dissipation_rate + &(&term * &sym("V"));
        }
        let dissipation_function = &half * &dissipation_rate;
        self.put("energy.T", nondim(&t, &energy_scale)?);
        self.put("energy.V", nondim(&potential, &energy_scale)?);
        self.put("energy.F", nondim(&dissipation_function, &power_scale)?);
        // Tractive force P and torque M that hold the wheelset in longitudinal and spin
        // equilibrium against the contact forces, to second order: P balances the
        // longitudinal resultant, in which the lateral creep forces (along the yawed axle)
        // contribute −F_y q₂; M balances the moment of the longitudinal creep forces about
        // the axle, Σ F_x r. Scales: P·V and M·(V/r₀) are powers, so P ÷ mV₀²/l and M ÷ mV₀².
        let mut force = RatFunc::zero();
        let mut torque = RatFunc::zero();
        for wheel in ["A", "B"] {
            let (g, gp) = (result(&format!("gamma_{wheel}"))?, result(&format!("gamma_p_{wheel}"))?);
            let (fx, fy) = (-&(&sym("f") * &g), -&(&sym("f_p") * &gp));
            force = &force - &(&fx - &(&fy * &sym("q2")));
            let radius = &sym("r0") + &result(&format!("r_{wheel} - r0"))?;
            torque = &torque + &(&fx * &radius);
        }
        let force_scale = energy_scale.checked_div(&l).map_err(ModelError::in_step("energies"))?;
        self.put("energy.P", nondim(&force, &force_scale)?);
        self.put("energy.M", nondim(&torque, &energy_scale)?);
        Ok(())
    }

    /// The derived expression called `name`.
    pub fn get(&self, name: &str) -> Option<&Derived> {
        self.entries.get(name)
    }

    /// All names, sorted.
    pub fn names(&self) -> impl Iterator<Item = &String> {
        self.entries.keys()
    }

    /// The model a derived name belongs to (for expanding groups into physical quantities).
    pub fn model_for(&self, name: &str) -> &Model {
        if name.starts_with("bogie") || name.starts_with("BG") { &self.bogie } else { &self.wheelset }
    }
}

/// `Σᵢ φ̇ᵢ (G φ)ᵢ` with `sᵏφⱼ` read as the k-th derivative `phij`, `phijd`, `phijdd`.
fn power_balance(g: &Matrix<Poly>) -> Poly {
    let s = var(names::S);
    let signal = |j: usize, k: usize| Poly::symbol(&format!("phi{}{}", j + 1, "d".repeat(k)));
    let mut total = Poly::zero();
    for i in 0..g.rows() {
        let mut row = Poly::zero();
        for j in 0..g.cols() {
            for (k, c) in g.get(i, j).coefficients_in(s).iter().enumerate() {
                row = &row + &(c * &signal(j, k));
            }
        }
        total = &total + &(&signal(i, 1) * &row);
    }
    total
}

/// `p` with every even power `ν^{2k}` replaced by `value^k`; odd powers are an error.
fn even_powers_replaced(p: &Poly, nu: Var, value: &RatFunc) -> Result<RatFunc, ModelError> {
    let mut out = RatFunc::zero();
    for (k, c) in p.coefficients_in(nu).iter().enumerate() {
        if c.is_zero() {
            continue;
        }
        if k % 2 == 1 {
            return Err(ModelError::Form(format!("odd power of {} in {p}", nu.name())));
        }
        let power = value.pow((k / 2) as i32).map_err(ModelError::in_step("even powers"))?;
        out = &out + &(&rf(c) * &power);
    }
    Ok(out)
}

/// Entry (1,1) with the creep terms (those with `w`) removed: the uncoupled lateral oscillator.
fn kinematic_free_entry(p: &Poly) -> Poly {
    let w = var(names::W_INV_SPEED);
    Poly::from_terms(p.terms().iter().filter(|t| t.0.exponent(w) == 0).cloned())
}
