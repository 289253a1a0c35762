//! Statements found by the sentence-by-sentence pass over the paper that were not yet claims:
//! the CONCLUDING REMARKS (suspension stiffness, inertia, wear, damping of the kinematic mode,
//! for the wheelset and the bogie), and remarks in the suspension-damping section (eq. 38 at
//! ζ = 0, the size of the damping's effect on the kinematic frequency). Each is decided at the
//! example and, where it is a general statement, over the seeded box of [`super::region`].

use super::region::{Region, eval, fraction};
use super::statement::{regroup, scaled};
use super::{Context, printed_side, rhs_text};
use crate::claims::Claim;
use crate::quantities::compute;
use crate::verdict::{ClaimResult, sig};
use algebra::{Poly, RatFunc, Var};
use raildyn::evaluate::Bindings;

/// The exact critical speed v_c of `model` at group bindings `b`, `None` when stable at all speeds.
fn vc(ctx: &Context, model: &str, b: &Bindings) -> Result<Option<f64>, String> {
    let x = eval(ctx, &format!("{model}.vc_sq"), b, &[])?;
    Ok((x > 0.0).then(|| x.sqrt()))
}

/// The samples of `region` around `base` where `change` moves v_c of `model` the stated way
/// (a change that makes the system stable at all speeds counts as a rise): (held, with a v_c).
fn moved(
    ctx: &Context,
    model: &str,
    region: &Region,
    base: &Bindings,
    change: &dyn Fn(&Bindings) -> Bindings,
    rises: bool,
) -> Result<(usize, usize), String> {
    let (mut held, mut total) = (0, 0);
    for b in region.points(base) {
        let Some(before) = vc(ctx, model, &b)? else { continue };
        total += 1;
        held += usize::from(match vc(ctx, model, &change(&b))? {
            None => rises,
            Some(after) => (after > before) == rises,
        });
    }
    Ok((held, total))
}

/// CONCLUDING REMARKS: increases in suspension stiffness increase the critical speed of the
/// wheelset or bogie. k₁, k₂ × 1.1: for the wheelset ε₁ × 1.1, ε̄̄₂ + 0.1ε₂; for the bogie
/// ε₁* + 0.1ε₁, ε₂* + 0.1ε₂ (ε₁* = ε₁ + 2ε̄₂β², ε₂* = ε₂ + 2ε̄₂): at both examples and over both boxes.
pub(super) fn suspension_stiffness_raises_speed(ctx: &Context, _: &Claim, r: &mut ClaimResult) -> Result<bool, String> {
    let wheelset = |b: &Bindings| {
        let mut c = scaled(b, &["eps1"], 1.1);
        c.insert("eps2bb".into(), b["eps2bb"] + 0.1 * b["eps2"]);
        c
    };
    let bogie = |b: &Bindings| {
        let mut c = b.clone();
        c.insert("eps1s".into(), b["eps1s"] + 0.1 * b["eps1"]);
        c.insert("eps2s".into(), b["eps2s"] + 0.1 * b["eps2"]);
        c
    };
    both_models(ctx, r, "k₁, k₂ × 1.1 raises v_c", &wheelset, &bogie, true)
}

/// CONCLUDING REMARKS: decreasing wheelset or bogie inertia increases the critical speed. Wheelset
/// m, C × 0.9: μ, μ′, ε₁, ε̄̄₂ ÷ 0.9 (all ∝ 1/m), j unchanged; bogie γ, j̄ × 0.9 (its mass and yaw
/// inertia; the wheelset mass m that the groups are divided by unchanged).
pub(super) fn lower_inertia_raises_speed(ctx: &Context, _: &Claim, r: &mut ClaimResult) -> Result<bool, String> {
    let wheelset = |b: &Bindings| scaled(b, &["mu", "mu_p", "eps1", "eps2bb"], 1.0 / 0.9);
    let bogie = |b: &Bindings| scaled(b, &["gamma", "jbar"], 0.9);
    both_models(ctx, r, "inertia × 0.9 raises v_c", &wheelset, &bogie, true)
}

/// One change for each model, at the example and over the model's box.
fn both_models(
    ctx: &Context,
    r: &mut ClaimResult,
    what: &str,
    wheelset: &dyn Fn(&Bindings) -> Bindings,
    bogie: &dyn Fn(&Bindings) -> Bindings,
    rises: bool,
) -> Result<bool, String> {
    let mut ok = true;
    let mut partial = Vec::new();
    for (model, base, region, change) in [
        ("wheelset", &ctx.wheelset.raw, Region::wheelset(&[]), wheelset),
        ("bogie", &ctx.bogie.raw, Region::bogie(&[]), bogie),
    ] {
        let (before, after) = (vc(ctx, model, base)?, vc(ctx, model, &change(base))?);
        let at_example = match (before, after) {
            (Some(b), Some(a)) => (a > b) == rises,
            (Some(_), None) => rises,
            _ => false,
        };
        let v0 = base["V0"];
        r.checks.push(format!(
            "{model} example: v_c {} → {} ft/s",
            before.map_or("none".to_owned(), |v| sig(v * v0, 5)),
            after.map_or("stable at all speeds".to_owned(), |v| sig(v * v0, 5))
        ));
        let (held, total) = moved(ctx, model, &region, base, change, rises)?;
        r.checks.push(format!("{model}, {}: {what} at {}", region.describe(), fraction(held, total)));
        if held < total || total == 0 {
            partial.push(format!("{model}: {}", fraction(held, total)));
        }
        ok &= at_example && total > 0 && held == total;
    }
    if !partial.is_empty() {
        r.diagnosis = Some(format!("holds in part of the region only ({})", partial.join("; ")));
    }
    Ok(ok)
}

/// CONCLUDING REMARKS: wheel tread wear may increase or reduce the critical speed. Worn (the file's
/// R) against coned (R = ∞, same δ₀) for the wheelset, exact v_c, over a box of the physical data:
/// k₁, k₂ × [0.1, 3] log-uniform, W, m, C ± 50 %; both outcomes must occur. Each sample is also
/// compared with the paper's criterion (35), F > ε₂ + μ′ε₁/μ for wear to be stabilising.
pub(super) fn wear_either_way(ctx: &Context, _: &Claim, r: &mut ClaimResult) -> Result<bool, String> {
    const PHYSICAL: &[&str] = &["k1", "k2", "W", "m", "C"];
    let wide = [("k1", 0.1, 3.0), ("k2", 0.1, 3.0)];
    let region = Region { groups: PHYSICAL, ..Region::wheelset(&wide) };
    let ws = &ctx.wheelset;
    let worn = region.points(&ws.raw);
    let coned = region.points(&ws.raw_coned);
    let (mut raises, mut lowers, mut agree, mut n) = (0, 0, 0, 0);
    for (w, c) in worn.iter().zip(&coned) {
        let (w, c) = (regroup(ctx, "wheelset", w)?, regroup(ctx, "wheelset", c)?);
        let (Some(v_worn), Some(v_coned)) = (vc(ctx, "wheelset", &w)?, vc(ctx, "wheelset", &c)?) else { continue };
        n += 1;
        let up = v_worn > v_coned;
        if up {
            raises += 1
        } else {
            lowers += 1
        }
        // F = Wl²/(mV₀²R′) (defined before eq. 34), the criterion (35).
        let f = w["W"] * w["l"] * w["l"] / (w["m"] * w["V0"] * w["V0"] * w["R_p"]);
        agree += usize::from((f > w["eps2"] + w["mu_p"] * w["eps1"] / w["mu"]) == up);
    }
    r.checks.push(format!(
        "{} of the physical data (R = {} ft against R = ∞): wear raises v_c at {} and lowers it at {}; criterion (35) predicts the direction at {}",
        region.describe(),
        sig(ws.raw["R"], 4),
        fraction(raises, n),
        fraction(lowers, n),
        fraction(agree, n)
    ));
    Ok(raises > 0 && lowers > 0)
}

/// CONCLUDING REMARKS: the damping of the kinematic mode is small, particularly for the wheelset —
/// the maximum damping factor (as v → 0, derived) of the wheelset against the bogie's.
pub(super) fn kinematic_damping_smaller_for_wheelset(
    ctx: &Context,
    _: &Claim,
    r: &mut ClaimResult,
) -> Result<bool, String> {
    let ws = compute(&ctx.symbolic, "wheelset", "max_damping_factor", &ctx.wheelset.raw)?.value;
    let bg = compute(&ctx.symbolic, "bogie", "max_damping_factor", &ctx.bogie.raw)?.value;
    r.checks.push(format!(
        "largest damping factor of the kinematic mode (v → 0): wheelset {}, bogie {} (the paper gives no measure of \"small\"; the comparison is decided)",
        sig(ws, 4),
        sig(bg, 4)
    ));
    r.computed_raw = Some(ws / bg);
    Ok(ws < bg)
}

/// After eq. (38): it reduces to eq. (14) when ζ₁ = ζ₂ = 0 — the printed (38) at ζ = 0 against the
/// printed (14) and the derived v₀²: α_c(w) = α exactly when w² = 1/v₀², i.e. α_c(ζ = 0) = α w² v₀²,
/// identically.
pub(super) fn eq38_reduces_to_eq14(ctx: &Context, _: &Claim, r: &mut ClaimResult) -> Result<bool, String> {
    let eq38 = ctx.claim("W65-EQ38")?;
    let eq14 = ctx.claim("W65-EQ14")?;
    let zero = RatFunc::zero();
    let alpha_c = printed_side(eq38, rhs_text(eq38))?
        .substitute(Var::new("zeta1"), &zero)
        .and_then(|e| e.substitute(Var::new("zeta2"), &zero))
        .map_err(|e| e.to_string())?;
    let symbol = |n: &str| RatFunc::from_poly(Poly::symbol(n));
    let w2 = &symbol("w") * &symbol("w");
    let alpha_w2 = &symbol("alpha") * &w2;
    let printed14 = &alpha_w2 * &printed_side(eq14, rhs_text(eq14))?;
    let derived14 = &alpha_w2 * ctx.scalar("wheelset.v0_sq")?;
    let (a, b) = (alpha_c == printed14, alpha_c == derived14);
    r.checks.push(format!(
        "symbolic: printed (38) at ζ₁ = ζ₂ = 0 is ${}$; α w² × printed (14): {}; α w² × derived v₀²: {}",
        ctx.symbols.ratfunc(&alpha_c),
        if a { "identical" } else { "different" },
        if b { "identical" } else { "different" }
    ));
    Ok(a && b)
}

/// After eq. (40): in practical cases suspension damping is small beside the creep damping, so its
/// effect on the kinematic frequency is small at ordinary speeds. "Practical" and "small" as in
/// W65-Q-SUSP-DAMPING: ζ up to 0.1 of the creep damping (ζ₁ = 0.1μ/v, ζ₂ = 0.1μ′/v); a change of ν
/// below 10 %; at v = 0.5, 1, 1.5 over the box.
pub(super) fn damping_small_effect_on_kinematic_frequency(
    ctx: &Context,
    _: &Claim,
    r: &mut ClaimResult,
) -> Result<bool, String> {
    let nu = |b: &Bindings, ratio: f64, v: f64| -> Result<f64, String> {
        let z = [("zeta1", ratio * b["mu"] / v), ("zeta2", ratio * b["mu_p"] / v), ("w", 1.0 / v)];
        Ok(eval(ctx, "wheelset.kinematic_damped_nu_sq", b, &z)?.sqrt())
    };
    let b = &ctx.wheelset.raw;
    let change = |b: &Bindings, v: f64| -> Result<f64, String> { Ok(nu(b, 0.1, v)? / nu(b, 0.0, v)? - 1.0) };
    let at_example = change(b, 1.0)?;
    // The physical dampers of that ratio at V = V₀: ζ₁ = 2d₁d/(mV₀), ζ₂ = 2d₂l/(mV₀) (after eq. 9).
    let (d1, d2) =
        (0.1 * b["mu"] * b["m"] * b["V0"] / (2.0 * b["d"]), 0.1 * b["mu_p"] * b["m"] * b["V0"] / (2.0 * b["l"]));
    r.checks.push(format!(
        "example at v = 1 (V = {} ft/s), ζ = 0.1 of the creep damping (d₁ = {}, d₂ = {} lb s/ft): ν changes by {}%",
        sig(b["V0"], 3),
        sig(d1, 3),
        sig(d2, 3),
        sig(100.0 * at_example, 3)
    ));
    let region = Region::wheelset(&[]);
    let (mut n, mut held, mut worst) = (0, 0, 0.0f64);
    for p in region.points(b) {
        for v in [0.5, 1.0, 1.5] {
            let c = change(&p, v)?;
            n += 1;
            worst = worst.max(c.abs());
            held += usize::from(c.abs() < 0.1);
        }
    }
    r.checks.push(format!(
        "{}, at v = 0.5, 1, 1.5: |Δν/ν| < 10 % at {}; largest {}%",
        region.describe(),
        fraction(held, n),
        sig(100.0 * worst, 3)
    ));
    Ok(at_example.abs() < 0.1 && held == n)
}
