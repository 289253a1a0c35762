//! The paper's figures 4, 6, 7 and 8, regenerated from computed data. The data functions
//! (`fig4_locus`, …) are shared with the figure claims (`check/figure.rs`), so a figure's
//! verdict is decided on exactly the data it draws.

use crate::check::Context;
use crate::derived::Derived;
use crate::quantities::compute;
use charts::{Chart, Marker, Scale, Series, VLine, render_svg};
use raildyn::evaluate::{Bindings, evaluate};
use raildyn::stability::{state_matrix, undamped};

fn log_space(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| a * (b / a).powf(i as f64 / (n - 1) as f64)).collect()
}

fn vc_ft_s(ctx: &Context, b: &Bindings) -> Option<f64> {
    compute(&ctx.symbolic, "wheelset", "critical_speed", b).ok().map(|c| c.value)
}

fn vc_formula(ctx: &Context, name: &str, b: &Bindings) -> Option<f64> {
    let Some(Derived::Scalar(e)) = ctx.symbolic.get(name) else { return None };
    let x = e.eval_f64(&|v: algebra::Var| b.get(v.name()).copied()).ok()?;
    (x > 0.0).then(|| x.sqrt() * b["V0"])
}

/// The speeds of Fig. 4 (non-dimensional v).
pub const FIG4_SPEEDS: (f64, f64, usize) = (0.01, 1.5, 150);
/// The fixed speed of Fig. 7 and its creep range (μ = μ′).
pub const FIG7_SPEED: f64 = 0.5;
/// The creep range of Fig. 7 (μ = μ′, log-spaced).
pub const FIG7_CREEP: (f64, f64, usize) = (0.01, 1000.0, 400);

/// Fig. 4 data: the wheelset's roots against the speed v (no suspension damping).
pub fn fig4_locus(ctx: &Context) -> Result<numeric::RootLocus, String> {
    let b = &ctx.wheelset.raw;
    let g0 = undamped(&ctx.symbolic.wheelset.grouped);
    let (lo, hi, n) = FIG4_SPEEDS;
    let speeds: Vec<f64> = (1..=n).map(|i| lo + (hi - lo) * (i - 1) as f64 / (n - 1) as f64).collect();
    let family = |v: f64| {
        state_matrix(&g0, b, 1.0 / v)
            .map_err(|_| numeric::NumericError::InvalidArgument { what: "v", reason: "state matrix" })
    };
    numeric::root_locus(family, &speeds).map_err(|e| e.to_string())
}

/// Fig. 4: the oscillatory roots of the wheelset as the speed rises.
pub fn fig4(ctx: &Context) -> Result<String, String> {
    let b = &ctx.wheelset.raw;
    let locus = fig4_locus(ctx)?;
    let mut chart = Chart::new(
        "Fig. 4 — example wheelset (the paper's data, no suspension damping): oscillatory root as v rises 0.01 → 1.5",
        "real part η (non-dimensional)",
        "imaginary part ν (non-dimensional)",
    )
    .with_zero_lines(true);
    for (k, branch) in locus.branches.iter().enumerate() {
        // The oscillatory constituent: the branch with the smallest modulus at the top speed.
        let points: Vec<(f64, f64)> =
            branch.iter().map(|(_, z)| (z.re, z.im)).filter(|p| p.1 > 0.0 && p.0.abs() < 0.5).collect();
        if points.len() > 10 {
            chart = chart.with_series(Series::line(format!("branch {}", k + 1), points));
        }
    }
    let vc = vc_ft_s(ctx, b).ok_or("no critical speed")? / b["V0"];
    let nu = compute(&ctx.symbolic, "wheelset", "critical_frequency", b)?.value * 2.0 * std::f64::consts::PI * b["l"]
        / b["V0"];
    chart = chart.with_marker(Marker::new(format!("critical: v_c = {}", sigfig::sig(vc, 4)), 0.0, nu));
    render_svg(&chart).map_err(|e| e.to_string())
}

/// A curve of the exact critical speed (ft/s) against a parameter; `None` where stable at all speeds.
pub type ExactCurve = Vec<(f64, Option<f64>)>;

/// Fig. 6 data: (μ = μ′, exact critical speed) and the approximate (eq. 14) curve.
pub fn fig6_curves(ctx: &Context) -> (ExactCurve, Vec<(f64, f64)>) {
    let b = &ctx.wheelset.raw;
    let mut exact = Vec::new();
    let mut approx = Vec::new();
    for mu in log_space(0.3, 3000.0, 160) {
        let mut p = b.clone();
        p.insert("mu".into(), mu);
        p.insert("mu_p".into(), mu);
        exact.push((mu, vc_formula(ctx, "wheelset.vc_sq", &p)));
        if let Some(v) = vc_formula(ctx, "wheelset.v0_sq", &p) {
            approx.push((mu, v));
        }
    }
    (exact, approx)
}

/// Fig. 6: critical speed against the creep coefficient μ = μ′.
pub fn fig6(ctx: &Context) -> Result<String, String> {
    let b = &ctx.wheelset.raw;
    let (exact, approx) = fig6_curves(ctx);
    let exact = exact.into_iter().map(|(mu, v)| v.map_or(Series::BREAK, |v| (mu, v))).collect();
    let example = vc_ft_s(ctx, b).ok_or("no critical speed")?;
    let chart = Chart::new(
        "Fig. 6 — example wheelset (α, j, ε₁, ε̄̄₂ of the paper's data, no damping): critical speed against μ = μ′",
        "μ = μ′ (log scale); above μ ≈ 3 the two curves coincide",
        "critical speed (ft/s)",
    )
    .with_x_scale(Scale::Log10)
    .with_series(Series::line("approximate, eq. (14)", approx))
    .with_series(Series::line("exact (Hurwitz Δ₃ = 0)", exact))
    .with_marker(Marker::new("paper's example", b["mu"], example));
    render_svg(&chart).map_err(|e| e.to_string())
}

/// Fig. 7 data: the wheelset's roots at v = [`FIG7_SPEED`] as μ = μ′ runs over [`FIG7_CREEP`].
pub fn fig7_locus(ctx: &Context) -> Result<numeric::RootLocus, String> {
    let b = ctx.wheelset.raw.clone();
    let g0 = undamped(&ctx.symbolic.wheelset.grouped);
    let (lo, hi, n) = FIG7_CREEP;
    let creep = log_space(lo, hi, n);
    let family = |mu: f64| {
        let mut p = b.clone();
        p.insert("mu".into(), mu);
        p.insert("mu_p".into(), mu);
        state_matrix(&g0, &p, 1.0 / FIG7_SPEED)
            .map_err(|_| numeric::NumericError::InvalidArgument { what: "mu", reason: "state matrix" })
    };
    numeric::root_locus(family, &creep).map_err(|e| e.to_string())
}

/// Fig. 7: root locus of the wheelset as μ = μ′ goes from 0 to ∞ at a fixed speed.
pub fn fig7(ctx: &Context) -> Result<String, String> {
    let locus = fig7_locus(ctx)?;
    let mut chart = Chart::new(
        "Fig. 7 — example wheelset at v = 0.5 (α, j, ε₁, ε̄̄₂ of the paper's data, no damping): roots as μ = μ′ goes 0.01 → 1000",
        "real part (the large subsidences below −3 leave the frame and are not drawn)",
        "imaginary part",
    )
    .with_zero_lines(true)
    .with_x_range(-3.0, 0.5)
    .with_y_range(-1.5, 1.5);
    for (k, branch) in locus.branches.iter().enumerate() {
        // Points outside the frame break the line: a root is never drawn on an artificial edge.
        let points: Vec<(f64, f64)> =
            branch.iter().map(|(_, z)| if z.re >= -3.0 { (z.re, z.im) } else { Series::BREAK }).collect();
        chart = chart.with_series(Series::line(format!("root {}", k + 1), points));
    }
    render_svg(&chart).map_err(|e| e.to_string())
}

/// Fig. 8 data: (R′/R, exact critical speed in ft/s) with R′ fixed; R′/R = 0 is the coned wheel.
pub fn fig8_curve(ctx: &Context) -> Vec<(f64, f64)> {
    let raw = &ctx.wheelset.raw;
    let m = &ctx.symbolic.wheelset;
    let r_p = raw["R_p"];
    let mut exact = Vec::new();
    for i in 0..=98 {
        let ratio = i as f64 / 100.0;
        let mut p = raw.clone();
        if ratio == 0.0 {
            p.remove("R");
        } else {
            p.insert("R".into(), r_p / ratio);
        }
        for g in &m.groups {
            if let Ok(x) = evaluate(&g.value, &p) {
                p.insert(g.name.to_owned(), x);
            }
        }
        if let Some(v) = vc_ft_s(ctx, &p) {
            exact.push((ratio, v));
        }
    }
    exact
}

/// Fig. 8: critical speed against R′/R (rail-head over tread radius), R′ fixed.
pub fn fig8(ctx: &Context) -> Result<String, String> {
    let raw = &ctx.wheelset.raw;
    let r_p = raw["R_p"];
    let example = vc_ft_s(ctx, raw).ok_or("no critical speed")?;
    let chart = Chart::new(
        "Fig. 8 — example wheelset (R′ = 0.690 ft, δ₀, W, stiffnesses and creep of the paper's data): critical speed against R′/R",
        "R′/R (R′ fixed, tread radius R varied)",
        "critical speed (ft/s)",
    )
    .with_series(Series::line("exact critical speed", fig8_curve(ctx)))
    .with_marker(Marker::new("paper's example (worn)", r_p / raw["R"], example))
    .with_vline(VLine::new(0.0, "coned"));
    render_svg(&chart).map_err(|e| e.to_string())
}

/// All four figures as `(file name, SVG)`.
pub fn all(ctx: &Context) -> Result<Vec<(&'static str, String)>, String> {
    Ok(vec![
        ("fig4-oscillatory-root.svg", fig4(ctx)?),
        ("fig6-creep.svg", fig6(ctx)?),
        ("fig7-root-locus.svg", fig7(ctx)?),
        ("fig8-profile.svg", fig8(ctx)?),
    ])
}
