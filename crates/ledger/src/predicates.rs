//! Qualitative statements of the paper, each decided by a computation on the
//! derived model at the example (raw data and printed intermediates).

use crate::check::Context;
use crate::claims::Claim;
use crate::derived::Derived;
use crate::quantities::compute;
use crate::verdict::{ClaimResult, Verdict, sig};
use algebra::{Poly, RatFunc, Var};
use raildyn::evaluate::{Bindings, evaluate};

fn speed(ctx: &Context, model: &str, b: &Bindings) -> Result<f64, String> {
    compute(&ctx.symbolic, model, "critical_speed", b).map(|c| c.value)
}

/// Recomputes every group of `model` from (modified) physical bindings.
fn regroup(ctx: &Context, model: &str, physical: &Bindings) -> Result<Bindings, String> {
    let m = ctx.symbolic.model_for(model);
    let mut b = physical.clone();
    for g in &m.groups {
        b.insert(g.name.to_owned(), evaluate(&g.value, physical).map_err(|e| e.to_string())?);
    }
    Ok(b)
}

fn scaled(b: &Bindings, names: &[&str], factor: f64) -> Bindings {
    let mut out = b.clone();
    for n in names {
        if let Some(x) = out.get_mut(*n) {
            *x *= factor;
        }
    }
    out
}

fn homogeneous_of_degree_zero(ctx: &Context, name: &str, vars: &[&str]) -> Result<bool, String> {
    let Some(Derived::Scalar(e)) = ctx.symbolic.get(name) else { return Err(format!("no {name}")) };
    let t = RatFunc::from_poly(Poly::symbol("t_scale"));
    let mut scaled = e.clone();
    for v in vars {
        let value = &t * &RatFunc::from_poly(Poly::symbol(v));
        scaled = scaled.substitute(Var::new(v), &value).map_err(|e| e.to_string())?;
    }
    Ok(scaled == *e)
}

/// One cycle of the critical mode at the exact critical speed, integrated in the time domain.
struct Cycle {
    nu: f64,
    v: f64,
    a1: f64,
    a2: f64,
    sin_theta: f64,
    /// 2∫F dτ over one cycle, F the creep dissipation function of eq. (26) with the derived creepages.
    dissipation: f64,
    /// ∫(Pv + MΩ) dτ over one cycle, P and M of eq. (23).
    traction: f64,
    /// Relative change of T + V over the integration.
    energy_drift: f64,
    cycles: usize,
}

fn critical_cycle(ctx: &Context, b: &Bindings) -> Result<Cycle, String> {
    let m = &ctx.symbolic.wheelset;
    let g0 = raildyn::stability::undamped(&m.grouped);
    let vc = compute(&ctx.symbolic, "wheelset", "critical_speed", b)?.value / b["V0"];
    let a = raildyn::stability::state_matrix(&g0, b, 1.0 / vc).map_err(|e| e.to_string())?;
    let pairs = numeric::eigenpairs(&a).map_err(|e| e.to_string())?;
    let critical = pairs
        .iter()
        .filter(|p| p.value.im > 0.0)
        .min_by(|x, y| x.value.re.abs().total_cmp(&y.value.re.abs()))
        .ok_or("no oscillatory eigenvalue at the critical speed")?;
    let nu = critical.value.im;
    // Real motion Re(x e^{iντ}): φ₂ = a₂ sin ντ after a phase shift; amplitudes from the eigenvector.
    let (phi1, phi2) = (critical.vector[0], critical.vector[1]);
    let (a1, a2) = (phi1.norm(), phi2.norm());
    let sin_theta = (phi1 / phi2).arg().sin();
    let (j, e1, e2) = (b["j"], b["eps1"], b["eps2bb"]);
    // The integrands are the paper's printed F (eq. 26), P and M (eq. 23), as collected in the
    // definitions of the eq. (27) claim: never retyped here.
    let energy_claim = ctx.claims.iter().find(|c| c.id == "W65-EQ27").ok_or("the ledger has no W65-EQ27")?;
    let dissipation = crate::check::printed_side(energy_claim, "2*F")?;
    let traction = crate::check::printed_side(energy_claim, "P*v + M*Omega")?;
    let eval_at = |e: &RatFunc, x: &numeric::DVector<f64>| {
        e.eval_f64(&|v: Var| match v.name() {
            "phi1" => Some(x[0]),
            "phi2" => Some(x[1]),
            "phi1d" => Some(x[2]),
            "phi2d" => Some(x[3]),
            "w" => Some(1.0 / vc),
            n => b.get(n).copied(),
        })
        .unwrap_or(f64::NAN)
    };
    let rhs = |_t: f64, x: &numeric::DVector<f64>| {
        let q = numeric::DVector::from_column_slice(&x.as_slice()[..4]);
        let dq = &a * &q;
        let mut out = numeric::DVector::zeros(6);
        out.as_mut_slice()[..4].copy_from_slice(dq.as_slice());
        out[4] = eval_at(&dissipation, x);
        out[5] = eval_at(&traction, x);
        out
    };
    let x0: Vec<f64> = critical.vector.iter().take(4).map(|z| z.re).chain([0.0, 0.0]).collect();
    let x0 = numeric::DVector::from_vec(x0);
    let cycles = 4;
    let period = 2.0 * std::f64::consts::PI / nu;
    let options = numeric::Dopri5Options { rtol: 1e-11, atol: 1e-14, ..Default::default() };
    let trajectory = numeric::dopri5(rhs, 0.0, &x0, cycles as f64 * period, &options).map_err(|e| e.to_string())?;
    let (_, end) = trajectory.last().ok_or("empty trajectory")?;
    let energy =
        |x: &numeric::DVector<f64>| 0.5 * (x[2] * x[2] + j * x[3] * x[3] + e2 * x[0] * x[0] + e1 * x[1] * x[1]);
    let energy_drift = (energy(end) - energy(&x0)) / energy(&x0);
    Ok(Cycle {
        nu,
        v: vc,
        a1,
        a2,
        sin_theta,
        dissipation: end[4] / cycles as f64,
        traction: end[5] / cycles as f64,
        energy_drift,
        cycles,
    })
}

/// A printed cycle formula at the critical mode: `a1`, `a2`, `sin_theta`, `nu`, `vc`, `w = 1/v`, `pi`.
fn evaluate_cycle_formula(e: &RatFunc, c: &Cycle, b: &Bindings) -> Result<f64, String> {
    e.eval_f64(&|v: Var| match v.name() {
        "a1" => Some(c.a1),
        "a2" => Some(c.a2),
        "sin_theta" => Some(c.sin_theta),
        "nu" => Some(c.nu),
        "vc" => Some(c.v),
        "w" => Some(1.0 / c.v),
        "pi" => Some(std::f64::consts::PI),
        n => b.get(n).copied(),
    })
    .map_err(|e| e.to_string())
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Decides a qualitative claim; fills the verdict and the check lines.
pub fn check(ctx: &Context, claim: &Claim, mut r: ClaimResult) -> Result<ClaimResult, String> {
    let (ws, bg) = (&ctx.wheelset, &ctx.bogie);
    let mut lines = Vec::new();
    let holds = match claim.predicate.as_str() {
        "wheelset.theta_side" => {
            let mut ok = true;
            for (name, b) in [("raw data", &ws.raw), ("intermediates", &ws.intermediates)] {
                let theta = compute(&ctx.symbolic, "wheelset", "phase_angle", b)?.value;
                let (e1j, e2) = (b["eps1"] / b["j"], b["eps2bb"]);
                lines.push(format!("{name}: ε₁/j = {} < ε̄̄₂ = {}, θ = {}°", sig(e1j, 4), sig(e2, 4), sig(theta, 6)));
                ok &= e1j < e2 && theta > -90.0 && theta < -80.0;
            }
            ok
        }
        "wheelset.stiffness_stabilising" => {
            let model = "wheelset";
            let b = if model == "bogie" { &bg.raw } else { &ws.raw };
            let base = speed(ctx, model, b)?;
            let stiffer = speed(ctx, model, &regroup(ctx, model, &scaled(b, &["k1", "k2"], 1.1))?)?;
            lines.push(format!("k₁, k₂ × 1.1: critical speed {} → {} ft/s", sig(base, 5), sig(stiffer, 5)));
            stiffer > base
        }
        "wheelset.inertia_destabilising" => {
            let base = speed(ctx, "wheelset", &ws.raw)?;
            let heavier = speed(ctx, "wheelset", &regroup(ctx, "wheelset", &scaled(&ws.raw, &["m", "C"], 1.1))?)?;
            lines.push(format!("m, C × 1.1: critical speed {} → {} ft/s", sig(base, 5), sig(heavier, 5)));
            heavier < base
        }
        "wheelset.contact_angle_destabilising" => {
            let base = speed(ctx, "wheelset", &ws.raw)?;
            let steeper = speed(ctx, "wheelset", &regroup(ctx, "wheelset", &scaled(&ws.raw, &["delta0"], 1.1))?)?;
            lines.push(format!("δ₀ × 1.1: critical speed {} → {} ft/s", sig(base, 5), sig(steeper, 5)));
            steeper < base
        }
        "wheelset.wear_lowers_critical_speed" => {
            let worn = speed(ctx, "wheelset", &ws.raw)?;
            let new = speed(ctx, "wheelset", &ws.raw_coned)?;
            lines.push(format!("coned {} ft/s, worn (the file's tread radius) {} ft/s", sig(new, 5), sig(worn, 5)));
            worn < new
        }
        "wheelset.frequency_independent_of_creep_scale" => {
            let ok = homogeneous_of_degree_zero(ctx, "wheelset.nuc_sq", &["mu", "mu_p"])?;
            lines.push("symbolic: ν_c²(tμ, tμ′) = ν_c²(μ, μ′) identically".into());
            ok
        }
        "wheelset.v0_independent_of_creep_scale" => {
            let ok = homogeneous_of_degree_zero(ctx, "wheelset.v0_sq", &["mu", "mu_p"])?;
            lines.push("symbolic: v₀²(tμ, tμ′) = v₀²(μ, μ′) identically".into());
            ok
        }
        "wheelset.low_creep_raises_speed" => {
            let base = speed(ctx, "wheelset", &ws.raw)?;
            let low = speed(ctx, "wheelset", &scaled(&ws.raw, &["mu", "mu_p"], 0.1))?;
            lines.push(format!("μ, μ′ × 0.1: critical speed {} → {} ft/s", sig(base, 6), sig(low, 6)));
            low > base
        }
        "wheelset.creep_ratio_stabilising" => {
            let base = compute(&ctx.symbolic, "wheelset", "critical_speed_approx", &ws.raw)?.value;
            let more =
                compute(&ctx.symbolic, "wheelset", "critical_speed_approx", &scaled(&ws.raw, &["mu"], 1.2))?.value;
            lines.push(format!(
                "ε₁/j = {} < ε̄̄₂ = {}; μ/μ′ × 1.2: v₀ {} → {} ft/s",
                sig(ws.raw["eps1"] / ws.raw["j"], 4),
                sig(ws.raw["eps2bb"], 4),
                sig(base, 5),
                sig(more, 5)
            ));
            more > base && ws.raw["eps1"] / ws.raw["j"] < ws.raw["eps2bb"]
        }
        "wheelset.conformal_limit_finite" => {
            let r_p = ws.raw["R_p"];
            let (mut approx, mut exact) = (Vec::new(), Vec::new());
            for gap in [1e-3, 1e-5, 1e-7] {
                let mut p = ws.raw.clone();
                p.insert("R".into(), r_p * (1.0 + gap));
                let b = regroup(ctx, "wheelset", &p)?;
                approx.push(compute(&ctx.symbolic, "wheelset", "critical_speed_approx", &b)?.value);
                exact.push(compute(&ctx.symbolic, "wheelset", "critical_speed", &b).ok().map(|c| c.value));
            }
            let show = |x: &Option<f64>| x.map_or("stable at all speeds".to_owned(), |v| format!("{} ft/s", sig(v, 7)));
            lines.push(format!(
                "R = R′(1 + 10⁻³, 10⁻⁵, 10⁻⁷): approximate v₀ (eq. 14/34) = {}, {}, {} ft/s; exact (Hurwitz) {}, {}, {}",
                sig(approx[0], 7),
                sig(approx[1], 7),
                sig(approx[2], 7),
                show(&exact[0]),
                show(&exact[1]),
                show(&exact[2])
            ));
            let approx_finite =
                approx.iter().all(|v| v.is_finite()) && ((approx[2] - approx[1]) / approx[1]).abs() < 1e-4;
            if approx_finite && exact[2].is_none() {
                r.diagnosis = Some(
                    "holds for the approximate formula (14)/(34) only: as R → R′ the gravitational stiffness grows \
                     without bound and the exact Hurwitz condition gives stability at all speeds (the inequality \
                     W65-ALLSPEEDS is met)"
                        .into(),
                );
                false
            } else {
                approx_finite && exact.iter().all(Option::is_some)
            }
        }
        "wheelset.suspension_damping_lowers_kinematic_frequency" => {
            let Some(Derived::Scalar(e)) = ctx.symbolic.get("wheelset.kinematic_damped_nu_sq") else {
                return Err("no kinematic".into());
            };
            let at = |z: f64| {
                e.eval_f64(&|v: Var| match v.name() {
                    "zeta1" | "zeta2" => Some(z),
                    "w" => Some(1.0),
                    n => ws.raw.get(n).copied(),
                })
            };
            let (a, b) = (at(0.0).map_err(|e| e.to_string())?, at(1.0).map_err(|e| e.to_string())?);
            lines.push(format!("at v = 1: ν² = {} without, {} with ζ₁ = ζ₂ = 1", sig(a, 6), sig(b, 6)));
            b < a
        }
        "bogie.wavelength_nearly_twice" => {
            let ratio = compute(&ctx.symbolic, "bogie", "kinematic_wavelength", &bg.raw)?.value
                / compute(&ctx.symbolic, "wheelset", "kinematic_wavelength", &ws.raw)?.value;
            lines.push(format!("bogie / wheelset kinematic wavelength = {} (= √(1 + β²) when μ = μ′)", sig(ratio, 5)));
            r.computed_raw = Some(ratio);
            (1.9..2.0).contains(&ratio)
        }
        "energy.cycle_balance" => {
            let c = critical_cycle(ctx, &ws.raw)?;
            lines.push(format!(
                "Dormand–Prince (rtol 1e-11) over {} cycles of the critical mode at v_c = {}: 2∫F = {}, ∫(Pv + MΩ) = {} per cycle, \
                 relative difference {}; T + V changes by {}",
                c.cycles,
                sig(c.v, 10),
                sig(c.dissipation, 10),
                sig(c.traction, 10),
                sig(relative(c.dissipation, c.traction), 2),
                sig(c.energy_drift, 2)
            ));
            r.computed_raw = Some(c.dissipation);
            r.computed_intermediates = Some(c.traction);
            r.rel_error = Some(relative(c.dissipation, c.traction));
            relative(c.dissipation, c.traction) < 1e-6 && c.energy_drift.abs() < 1e-6
        }
        "energy.eq30" | "energy.eq31" => {
            let c = critical_cycle(ctx, &ws.raw)?;
            let printed_formula =
                crate::check::printed_side(claim, claim.printed.split_once('=').map_or("", |x| x.1).trim())?;
            let printed = evaluate_cycle_formula(&printed_formula, &c, &ws.raw)?;
            let (integrated, name) = if claim.predicate == "energy.eq30" {
                (c.dissipation, "2∫F")
            } else {
                (c.traction, "v∫P + Ω∫M")
            };
            lines.push(format!(
                "printed closed form with a₁ = {}, a₂ = {}, sin θ = {}: {}; time integration: {name} = {} per cycle",
                sig(c.a1, 8),
                sig(c.a2, 8),
                sig(c.sin_theta, 8),
                sig(printed, 10),
                sig(integrated, 10)
            ));
            r.computed_raw = Some(integrated);
            r.computed_intermediates = Some(printed);
            r.rel_error = Some(relative(printed, integrated));
            relative(printed, integrated) < 1e-6
        }
        "energy.eq33" => {
            let c = critical_cycle(ctx, &ws.raw)?;
            let b = &ws.raw;
            let printed_formula =
                crate::check::printed_side(claim, claim.printed.split_once('=').map_or("", |x| x.1).trim())?;
            let v0 = compute(&ctx.symbolic, "wheelset", "critical_speed_approx", b)?.value / b["V0"];
            // `root` stands for the square root as printed, √(αv₀); the alternative reading is √α·v₀.
            let mut as_printed_b = b.clone();
            as_printed_b.insert("root".into(), (b["alpha"] * v0).sqrt());
            as_printed_b.insert("v0".into(), v0);
            let mut other_b = as_printed_b.clone();
            other_b.insert("root".into(), b["alpha"].sqrt() * v0);
            let as_printed = evaluate_cycle_formula(&printed_formula, &c, &as_printed_b)?;
            let as_derived = evaluate_cycle_formula(&printed_formula, &c, &other_b)?;
            lines.push(format!(
                "time integration 2∫F = {} per cycle; printed √(αv₀) reading {}, √α·v₀ reading {}",
                sig(c.dissipation, 8),
                sig(as_printed, 8),
                sig(as_derived, 8)
            ));
            r.computed_raw = Some(c.dissipation);
            r.computed_intermediates = Some(as_printed);
            r.rel_error = Some(relative(as_printed, c.dissipation));
            if relative(as_printed, c.dissipation) >= 1e-6 && relative(as_derived, c.dissipation) < 1e-6 {
                r.diagnosis = Some(format!(
                    "as printed, π v_c/√(α v₀) is off by {}; with π v_c/(√α v₀) it agrees to {} — hypothesis: the \
                     square root was meant over α only",
                    sig(relative(as_printed, c.dissipation), 2),
                    sig(relative(as_derived, c.dissipation).max(1e-16), 2)
                ));
            }
            relative(as_printed, c.dissipation) < 1e-6
        }
        other => return Err(format!("{}: unknown predicate {other}", claim.id)),
    };
    r.verdict = if holds { Verdict::Confirmed } else { Verdict::Discrepancy };
    if !holds && r.diagnosis.is_none() {
        r.diagnosis = Some("the computation contradicts the statement".into());
    }
    r.checks = lines;
    Ok(r)
}
