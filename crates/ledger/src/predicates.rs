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
        "wheelset.stiffness_stabilising" | "bogie.stiffness_stabilising" => {
            let model = if claim.predicate.starts_with("bogie") { "bogie" } else { "wheelset" };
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
            lines.push(format!("coned {} ft/s, worn (R = 0.787 ft) {} ft/s", sig(new, 5), sig(worn, 5)));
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
            let mut values = Vec::new();
            for gap in [1e-3, 1e-5, 1e-7] {
                let mut p = ws.raw.clone();
                p.insert("R".into(), r_p * (1.0 + gap));
                values.push(
                    compute(&ctx.symbolic, "wheelset", "critical_speed_approx", &regroup(ctx, "wheelset", &p)?)?.value,
                );
            }
            lines.push(format!(
                "R = R′(1 + 10⁻³, 10⁻⁵, 10⁻⁷): v₀ = {}, {}, {} ft/s",
                sig(values[0], 7),
                sig(values[1], 7),
                sig(values[2], 7)
            ));
            values.iter().all(|v| v.is_finite()) && ((values[2] - values[1]) / values[1]).abs() < 1e-4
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
        other => return Err(format!("{}: unknown predicate {other}", claim.id)),
    };
    r.verdict = if holds { Verdict::Confirmed } else { Verdict::Discrepancy };
    if !holds {
        r.diagnosis = Some("the computation contradicts the statement".into());
    }
    r.checks = lines;
    Ok(r)
}
