//! Figure claims: what the paper's text says a figure shows (where a locus crosses the axis, a
//! coalescence, a limit, a trend), decided on the very data the regenerated figure draws
//! ([`crate::paper_figures`]). The claim's `figure` field names the figure (`fig4`, …).

use super::{Checker, Context};
use crate::claims::{Claim, ClaimKind};
use crate::paper_figures::{FIG7_SPEED, fig4_locus, fig6_curves, fig7_locus, fig8_curve};
use crate::verdict::{ClaimResult, Verdict, sig};
use algebra::Var;

/// Decides figure claims.
pub struct FigureChecker;

impl Checker for FigureChecker {
    fn kinds(&self) -> &'static [ClaimKind] {
        &[ClaimKind::Figure]
    }

    fn check(&self, ctx: &Context, claim: &Claim, mut r: ClaimResult) -> Result<ClaimResult, String> {
        let holds = match claim.figure.as_str() {
            "fig4" => fig4(ctx, &mut r)?,
            "fig6" => fig6(ctx, &mut r)?,
            "fig7" => fig7(ctx, &mut r)?,
            "fig8" => fig8(ctx, &mut r)?,
            other => return Err(format!("{}: unknown figure {other:?}", claim.id)),
        };
        r.verdict = if holds { Verdict::Confirmed } else { Verdict::Discrepancy };
        if !holds && r.diagnosis.is_none() {
            r.diagnosis = Some("the figure's computed data contradict what the text says it shows".into());
        }
        Ok(r)
    }
}

fn scalar_at(ctx: &Context, name: &str, extra: &[(&str, f64)]) -> Result<f64, String> {
    let b = &ctx.wheelset.raw;
    ctx.scalar(name)?
        .eval_f64(&|v: Var| extra.iter().find(|x| x.0 == v.name()).map(|x| x.1).or_else(|| b.get(v.name()).copied()))
        .map_err(|e| format!("{name}: {e}"))
}

/// Fig. 4: the oscillatory root crosses into the right half-plane once as v rises, at the critical
/// speed, with frequency ν_c; beyond it the kinematic frequency √α v exceeds ν_c.
fn fig4(ctx: &Context, r: &mut ClaimResult) -> Result<bool, String> {
    let locus = fig4_locus(ctx)?;
    let vc = scalar_at(ctx, "wheelset.vc_sq", &[])?.sqrt();
    let nuc = scalar_at(ctx, "wheelset.nuc_sq", &[])?.sqrt();
    let alpha = ctx.wheelset.raw["alpha"];
    let mut crossings = Vec::new();
    for branch in &locus.branches {
        for pair in branch.windows(2) {
            let ((v0, z0), (v1, z1)) = (pair[0], pair[1]);
            if z0.im > 0.0 && z0.re < 0.0 && z1.re >= 0.0 {
                let t = -z0.re / (z1.re - z0.re);
                crossings.push((v0 + t * (v1 - v0), z0.im + t * (z1.im - z0.im)));
            }
        }
    }
    let step = (crate::paper_figures::FIG4_SPEEDS.1 - crate::paper_figures::FIG4_SPEEDS.0)
        / (crate::paper_figures::FIG4_SPEEDS.2 - 1) as f64;
    r.checks.push(format!(
        "locus data ({} speeds, step {}): {} crossing(s) of the imaginary axis by an oscillatory root{}; Hurwitz v_c = {}, ν_c = {}; kinematic frequency √α v_c = {}",
        crate::paper_figures::FIG4_SPEEDS.2,
        sig(step, 2),
        crossings.len(),
        crossings.iter().map(|(v, nu)| format!(" at v = {}, ν = {}", sig(*v, 5), sig(*nu, 5))).collect::<String>(),
        sig(vc, 6),
        sig(nuc, 6),
        sig(alpha.sqrt() * vc, 6)
    ));
    Ok(fig4_holds(&crossings, step, vc, nuc, alpha))
}

/// What Fig. 4's text says of the locus data: exactly one crossing `(v, ν)` of the imaginary axis, within
/// one speed step of the Hurwitz v_c and within 1 % of ν_c, and √α v_c ≥ ν_c.
fn fig4_holds(crossings: &[(f64, f64)], step: f64, vc: f64, nuc: f64, alpha: f64) -> bool {
    crossings.len() == 1
        && (crossings[0].0 - vc).abs() < step
        && ((crossings[0].1 - nuc) / nuc).abs() < 0.01
        && alpha.sqrt() * vc > nuc * (1.0 - 1e-9)
}

/// Fig. 6 (text after it): extremely large variations in the creep coefficient have negligible
/// effect on the critical speed. Over μ = μ′ ≥ 3 (the curves coincide there) the exact critical
/// speed must vary by less than 5 %; the stable region at small creep is reported, not required
/// (the text ties it to the inequality W65-ALLSPEEDS, not to the figure).
fn fig6(ctx: &Context, r: &mut ClaimResult) -> Result<bool, String> {
    let (exact, _) = fig6_curves(ctx);
    let large: Vec<f64> = exact.iter().filter(|(mu, _)| *mu >= 3.0).filter_map(|(_, v)| *v).collect();
    let (lo, hi) = large.iter().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    let stable_below = exact.iter().filter(|(_, v)| v.is_none()).map(|(mu, _)| *mu).fold(0.0f64, f64::max);
    let all_defined = large.len() == exact.iter().filter(|(mu, _)| *mu >= 3.0).count();
    r.checks.push(format!(
        "curve data: over μ = μ′ from 3 to 3000 (a factor 1000) the exact critical speed lies in [{}, {}] ft/s, a spread of {}; stable at all speeds for μ up to {}",
        sig(lo, 5),
        sig(hi, 5),
        sig((hi - lo) / lo, 2),
        if stable_below > 0.0 { sig(stable_below, 3) } else { "– (none in the range)".into() }
    ));
    Ok(all_defined && (hi - lo) / lo < 0.05)
}

/// Fig. 7 (text): for large creep two real roots (sectors A, B) and a complex pair; as the creep
/// falls the two real roots meet at C and become a complex pair; for small creep two damped
/// oscillations at the uncoupled frequencies ν² = ε₁/j and ε̄̄₂, damping proportional to creep.
fn fig7(ctx: &Context, r: &mut ClaimResult) -> Result<bool, String> {
    let locus = fig7_locus(ctx)?;
    let creep = locus.parameters();
    let real_count = |k: usize| locus.branches.iter().filter(|b| b[k].1.im.abs() <= 1e-9 * b[k].1.norm()).count();
    let counts: Vec<usize> = (0..creep.len()).map(real_count).collect();
    let changes: Vec<usize> = (1..counts.len()).filter(|&k| counts[k] != counts[k - 1]).collect();
    let coalescence = changes.first().map(|&k| creep[k]);
    let b = &ctx.wheelset.raw;
    let (lateral, yaw) = (b["eps2bb"], b["eps1"] / b["j"]);
    let small: Vec<numeric::Complex64> = locus.branches.iter().map(|br| br[0].1).filter(|z| z.im > 0.0).collect();
    let mut freqs: Vec<f64> = small.iter().map(|z| z.im * z.im).collect();
    freqs.sort_by(f64::total_cmp);
    let mut expected = [lateral.min(yaw), lateral.max(yaw)];
    expected.sort_by(f64::total_cmp);
    let freq_ok = freqs.len() == 2 && freqs.iter().zip(expected).all(|(f, e)| ((f - e) / e).abs() < 0.01);
    // Damping ∝ creep: the real parts at the two smallest creep values of the sweep.
    let ratio_of_damping = {
        let re = |k: usize| -> f64 { locus.branches.iter().filter(|br| br[k].1.im > 0.0).map(|br| -br[k].1.re).sum() };
        (re(1) / re(0), creep[1] / creep[0])
    };
    r.checks.push(format!(
        "locus data at v = {FIG7_SPEED}: real roots {} at μ = {} and {} at μ = {}; the count changes at μ ≈ {} (the coalescence C){}; at μ = {} the oscillations have ν² = {} (ε̄̄₂ = {}, ε₁/j = {}); damping grows by {} when μ grows by {}",
        counts.last().copied().unwrap_or(0),
        sig(*creep.last().unwrap_or(&0.0), 3),
        counts.first().copied().unwrap_or(0),
        sig(creep[0], 3),
        coalescence.map_or("–".into(), |c| sig(c, 3)),
        if changes.len() > 1 { format!(" and {} more time(s)", changes.len() - 1) } else { String::new() },
        sig(creep[0], 3),
        freqs.iter().map(|f| sig(*f, 4)).collect::<Vec<_>>().join(", "),
        sig(lateral, 4),
        sig(yaw, 4),
        sig(ratio_of_damping.0, 4),
        sig(ratio_of_damping.1, 4)
    ));
    let proportional = ((ratio_of_damping.0 - ratio_of_damping.1) / ratio_of_damping.1).abs() < 0.01;
    Ok(counts.last() == Some(&2) && counts.first() == Some(&0) && changes.len() == 1 && freq_ok && proportional)
}

/// Fig. 8 with eq. (35): decreasing the tread radius (raising R′/R) is stabilising where
/// F > ε₂ + (μ′/μ)ε₁; the slope of the computed curve has the sign of the derived condition.
fn fig8(ctx: &Context, r: &mut ClaimResult) -> Result<bool, String> {
    let curve = fig8_curve(ctx);
    let condition = ctx.scalar("wheelset.stabilising_tread_condition")?;
    let raw = &ctx.wheelset.raw;
    let (mut agree, mut total) = (0, 0);
    for pair in curve.windows(2) {
        let ((x0, v0), (x1, v1)) = (pair[0], pair[1]);
        if x0 == 0.0 {
            continue;
        }
        let mid = 0.5 * (x0 + x1);
        let mut p = raw.clone();
        p.insert("R".into(), raw["R_p"] / mid);
        let c = condition.eval_f64(&|v: Var| p.get(v.name()).copied()).map_err(|e| e.to_string())?;
        total += 1;
        agree += usize::from((v1 > v0) == (c > 0.0));
    }
    r.checks.push(format!(
        "curve data: the exact critical speed rises with R′/R exactly where the derived eq. (35) condition holds at {agree}/{total} intervals"
    ));
    if agree != total {
        r.diagnosis = Some(format!(
            "the condition of eq. (35) is derived from the approximate v₀ (eq. 34); the exact curve's slope disagrees with it on {} of {total} intervals",
            total - agree
        ));
    }
    Ok(total > 0 && agree == total)
}

/// Kills of cargo-mutants survivors (issue #12; docs/mutation-testing.md).
#[cfg(test)]
mod mutation_kills {
    use super::fig4_holds;

    /// The crossing frequency must lie within 1 % of ν_c *relative*, whatever ν_c is: the paper's
    /// wheelset has v_c = 0.947282, ν_c = 0.721031, α = 0.579529 (dimensionless). A crossing 1.5 %
    /// off in frequency is refused and one 0.5 % off accepted, at ν_c and at ν_c/10 and 10 ν_c
    /// (with α scaled so that √α v_c ≥ ν_c still holds); a second crossing, or one more than a
    /// speed step from v_c, is refused.
    #[test]
    fn fig4_crossing_frequency_is_within_one_percent_relative() {
        let (vc, step) = (0.947282, 0.01);
        for scale in [0.1, 1.0, 10.0] {
            let (nuc, alpha) = (0.721031 * scale, 0.579529 * scale * scale);
            assert!(fig4_holds(&[(vc, nuc * 1.005)], step, vc, nuc, alpha), "ν_c = {nuc}");
            assert!(fig4_holds(&[(vc, nuc * 0.995)], step, vc, nuc, alpha), "ν_c = {nuc}");
            assert!(!fig4_holds(&[(vc, nuc * 1.015)], step, vc, nuc, alpha), "ν_c = {nuc}");
            assert!(!fig4_holds(&[(vc, nuc * 0.985)], step, vc, nuc, alpha), "ν_c = {nuc}");
            assert!(!fig4_holds(&[(vc, nuc), (vc + 0.5, nuc)], step, vc, nuc, alpha));
            assert!(!fig4_holds(&[(vc + 1.5 * step, nuc)], step, vc, nuc, alpha));
        }
    }
}
