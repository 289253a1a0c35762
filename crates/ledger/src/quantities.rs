//! Numbers: the quantities the paper states, computed from parameter sets.
//!
//! A parameter set binds the group symbols (and the few physical lengths and
//! speeds needed for dimensional results). Four sets per example: the raw
//! physical data through the derived groups, the paper's printed rounded
//! intermediates, and the coned-wheel variants of both (the coned raw set
//! comes from the same vehicle with `R = ∞`; the coned intermediates keep the
//! printed groups and recompute only what coning changes, `α = δ₀l/r₀` and
//! `ε̄₂ = 0`, from the raw data).

use crate::derived::Symbolic;
use raildyn::evaluate::{Bindings, group_bindings};
use raildyn::stability::{critical_speed_from_eigenvalues, undamped};
use raildyn::vehicle::VehicleSpec;
use std::f64::consts::PI;

/// The parameter sets of one example.
#[derive(Clone, Debug)]
pub struct Example {
    /// `wheelset` or `bogie`.
    pub model: &'static str,
    /// From the raw physical data.
    pub raw: Bindings,
    /// From the printed intermediates.
    pub intermediates: Bindings,
    /// Raw data, coned wheels.
    pub raw_coned: Bindings,
    /// Printed intermediates, coned wheels.
    pub intermediates_coned: Bindings,
    /// The symbols the paper prints intermediate values for.
    pub printed: Vec<String>,
}

fn coned(spec: &VehicleSpec) -> Result<VehicleSpec, String> {
    let mut table: toml::Table = spec.to_toml_string().parse().map_err(|e| format!("coned variant: {e}"))?;
    table.insert("tread_radius".into(), toml::Value::String("inf".into()));
    VehicleSpec::from_toml_str(&table.to_string(), "coned variant").map_err(|e| e.to_string())
}

/// Builds the parameter sets of an example from its vehicle file and printed intermediates.
pub fn example(
    symbolic: &Symbolic,
    model: &'static str,
    spec: &VehicleSpec,
    printed: &std::collections::BTreeMap<String, String>,
) -> Result<Example, String> {
    let m = if model == "bogie" { &symbolic.bogie } else { &symbolic.wheelset };
    let raw = group_bindings(m, spec).map_err(|e| e.to_string())?;
    let raw_coned = group_bindings(m, &coned(spec)?).map_err(|e| e.to_string())?;
    let mut intermediates = raw.clone();
    for (k, v) in printed {
        let x: f64 = v.parse().map_err(|_| format!("intermediate {k} = {v:?} is not a number"))?;
        intermediates.insert(k.clone(), x);
    }
    // Composite of printed parts: total lateral stiffness.
    if printed.contains_key("eps2") && printed.contains_key("eps2b") && !printed.contains_key("eps2bb") {
        let total = intermediates["eps2"] + intermediates["eps2b"];
        intermediates.insert("eps2bb".into(), total);
    }
    // Quantities the intermediates do not give keep their raw values; say which in the report.
    let mut intermediates_coned = intermediates.clone();
    for k in ["alpha", "lambda", "eps", "eps2b"] {
        intermediates_coned.insert(k.into(), raw_coned[k]);
    }
    intermediates_coned.insert("eps2bb".into(), intermediates["eps2"]);
    if model == "bogie" {
        intermediates_coned.insert("eps1s".into(), intermediates["eps1"]);
        intermediates_coned.insert("eps2s".into(), intermediates["eps2"]);
    }
    Ok(Example {
        model,
        raw,
        intermediates,
        raw_coned,
        intermediates_coned,
        printed: printed.keys().cloned().collect(),
    })
}

fn eval(symbolic: &Symbolic, name: &str, b: &Bindings, extra: &[(&str, f64)]) -> Result<f64, String> {
    let e = match symbolic.get(name) {
        Some(crate::derived::Derived::Scalar(e)) => e,
        _ => return Err(format!("no derived scalar {name}")),
    };
    let lookup =
        |v: algebra::Var| extra.iter().find(|(n, _)| *n == v.name()).map(|x| x.1).or_else(|| b.get(v.name()).copied());
    e.eval_f64(&lookup).map_err(|err| format!("{name}: {err}"))
}

/// Largest relative difference accepted between the eigenvalue crossing and the Hurwitz root.
pub const CRITICAL_SPEED_AGREEMENT: f64 = 1e-9;
/// Largest difference accepted between the eigenvector's phase and the derived phase angle, degrees.
pub const PHASE_AGREEMENT_DEG: f64 = 1e-6;

/// `|a − b| / |b|`, or an error naming both when it exceeds `tolerance`.
pub fn agreeing(a: f64, b: f64, tolerance: f64, what_a: &str, what_b: &str) -> Result<f64, String> {
    let rel = ((a - b) / b).abs();
    if rel <= tolerance {
        Ok(rel)
    } else {
        Err(format!("{what_a} ({a}) differs from {what_b} ({b}) by {rel:e}, more than {tolerance:e}"))
    }
}

/// The difference `a − b` of two phase angles in degrees, taken on the circle into (−180°, 180°], or an
/// error naming both when it exceeds [`PHASE_AGREEMENT_DEG`] or is not a number.
pub fn phase_agreeing(eigen_theta: f64, theta: f64) -> Result<f64, String> {
    let difference = (eigen_theta - theta + 540.0).rem_euclid(360.0) - 180.0;
    // Written so that a NaN angle fails: `NaN > tolerance` is false.
    if difference.abs() <= PHASE_AGREEMENT_DEG {
        Ok(difference)
    } else {
        Err(format!(
            "the eigenvector's phase {eigen_theta}° differs from the derived {theta}° by {difference}° (at most {PHASE_AGREEMENT_DEG}°)"
        ))
    }
}

/// A computed quantity with its eigenvalue cross-check where there is one; a cross-check that
/// fails its tolerance makes the quantity fail.
#[derive(Clone, Debug)]
pub struct Computed {
    /// The value.
    pub value: f64,
    /// Independent check lines.
    pub checks: Vec<String>,
}

/// Computes the named quantity (`critical_speed`, `critical_frequency`, …) for `model` on bindings `b`.
pub fn compute(symbolic: &Symbolic, model: &str, quantity: &str, b: &Bindings) -> Result<Computed, String> {
    let p = |n: &str| format!("{model}.{n}");
    let get = |n: &str| b.get(n).copied().ok_or_else(|| format!("{n} is not bound"));
    let (v0, l) = (get("V0")?, get("l")?);
    let plain = |value: f64| Ok(Computed { value, checks: vec![] });
    match quantity {
        "critical_speed" | "critical_speed_approx" => {
            let exact = quantity == "critical_speed";
            let vc_sq = eval(symbolic, &p(if exact { "vc_sq" } else { "v0_sq" }), b, &[])?;
            if vc_sq <= 0.0 {
                return Err("stable at all speeds (v_c² ≤ 0)".into());
            }
            let vc = vc_sq.sqrt();
            let mut checks = vec![];
            if exact {
                let m = symbolic.model_for(model);
                let crossing = critical_speed_from_eigenvalues(&undamped(&m.grouped), b, 0.02 * vc, 5.0 * vc)
                    .map_err(|e| e.to_string())?;
                let c = crossing.ok_or("the eigenvalue scan found no crossing near the Hurwitz root")?;
                let rel =
                    agreeing(c.parameter, vc, CRITICAL_SPEED_AGREEMENT, "the eigenvalue crossing", "the Hurwitz root")?;
                checks.push(format!(
                    "eigenvalues of the state matrix: first crossing at v = {}, relative difference {} (at most {CRITICAL_SPEED_AGREEMENT:e})",
                    crate::verdict::sig(c.parameter, 10),
                    if rel < 1e-12 { "below 1e-12".to_owned() } else { crate::verdict::sig(rel, 2) }
                ));
            }
            Ok(Computed { value: vc * v0, checks })
        }
        "critical_frequency" => plain(eval(symbolic, &p("nuc_sq"), b, &[])?.sqrt() * v0 / (2.0 * PI * l)),
        "max_damping_factor" => plain(eval(symbolic, &p("low_speed_damping_sq"), b, &[])?.sqrt()),
        "phase_angle" => {
            let nu = eval(symbolic, &p("nuc_sq"), b, &[])?.sqrt();
            let w = eval(symbolic, &p("wc_sq"), b, &[])?.sqrt();
            let re = eval(symbolic, &p("phi_ratio_re"), b, &[("nu", nu), ("w", w)])?;
            let im = eval(symbolic, &p("phi_ratio_im"), b, &[("nu", nu), ("w", w)])?;
            let theta = im.atan2(re).to_degrees();
            let mut checks = vec![];
            let m = symbolic.model_for(model);
            let c = critical_speed_from_eigenvalues(&undamped(&m.grouped), b, 0.02 / w, 5.0 / w)
                .map_err(|e| e.to_string())?
                .ok_or("the eigenvalue scan found no crossing for the phase check")?;
            // State vector (φ₁, φ₂, φ₁′, φ₂′): phase of φ₁ relative to φ₂.
            let ratio = c.eigenvector[0] / c.eigenvector[1];
            let eigen_theta = ratio.arg().to_degrees();
            phase_agreeing(eigen_theta, theta)?;
            checks.push(format!(
                "eigenvector at the eigenvalue crossing: arg(φ₁/φ₂) = {}° (agrees to {PHASE_AGREEMENT_DEG}°)",
                crate::verdict::sig(eigen_theta, 8)
            ));
            Ok(Computed { value: theta, checks })
        }
        "kinematic_wavelength" => {
            let nu_at_unit_speed = eval(symbolic, &p("kinematic_nu_sq"), b, &[("w", 1.0)])?.sqrt();
            plain(2.0 * PI * l / nu_at_unit_speed)
        }
        "conicity" => plain(get("alpha")? * get("r0")? / l),
        "lateral_natural_frequency" => {
            plain(eval(symbolic, &p("lateral_natural_nu_sq"), b, &[])?.sqrt() * v0 / (2.0 * PI * l))
        }
        group => plain(get(group)?),
    }
}

/// A slip: a documented way the printed number could have been produced.
pub struct Slip {
    /// What it is, for the diagnosis.
    pub description: String,
    /// The bindings it uses.
    pub bindings: Bindings,
    /// Whether to use the approximate formula instead of the exact one.
    pub approximate: bool,
}

/// The documented family of slips tried on a discrepant number, in order:
/// the paper's approximate formula for the exact one; a group scaled by a dropped
/// factor (2, ½, l/r₀, r₀/l); a lost bar (ε̄̄₂ read as ε₂ or ε̄₂); the printed
/// conicity λ = 0.40 used for α and ε̄₂, with ε rounded to three figures.
pub fn slips(base: &Bindings, printed_conicity: Option<f64>) -> Vec<Slip> {
    let mut out = vec![Slip {
        description: "the approximate formula (eq. 14 or 42) for the exact critical speed".into(),
        bindings: base.clone(),
        approximate: true,
    }];
    let (l, r0) = (base.get("l").copied().unwrap_or(1.0), base.get("r0").copied().unwrap_or(1.0));
    let factors = [
        (2.0, "a factor 2 too many"),
        (0.5, "a factor 2 dropped"),
        (l / r0, "a factor l/r₀ too many"),
        (r0 / l, "a factor l/r₀ dropped"),
    ];
    for g in ["alpha", "mu", "mu_p", "j", "jbar", "gamma", "mubar", "eps1", "eps2", "eps2b", "eps2bb", "eps1s", "eps2s"]
    {
        let Some(&x) = base.get(g) else { continue };
        for (f, why) in factors {
            let mut b = base.clone();
            b.insert(g.into(), x * f);
            if g == "eps2" || g == "eps2b" {
                let t = b["eps2"] + b["eps2b"];
                b.insert("eps2bb".into(), t);
            }
            // For α = λl/r₀, dropping l/r₀ means the conicity λ was used for α.
            let reading = if g == "alpha" && f == r0 / l { " (α read as λ)" } else { "" };
            out.push(Slip { description: format!("{g} with {why}{reading}"), bindings: b, approximate: false });
        }
    }
    for (from, to) in [("eps2bb", "eps2"), ("eps2bb", "eps2b"), ("eps1s", "eps1"), ("eps2s", "eps2")] {
        if let (Some(_), Some(&y)) = (base.get(from), base.get(to)) {
            let mut b = base.clone();
            b.insert(from.into(), y);
            out.push(Slip {
                description: format!("a lost bar: {to} used for {from}"),
                bindings: b,
                approximate: false,
            });
        }
    }
    if let Some(lambda) = printed_conicity {
        for round_eps in [false, true] {
            let mut b = base.clone();
            let (r, delta0) = (base.get("R").copied(), base.get("delta0").copied());
            let (Some(r), Some(delta0), Some(&w), Some(&m), Some(&v0)) =
                (r, delta0, base.get("W"), base.get("m"), base.get("V0"))
            else {
                continue;
            };
            let mut eps = lambda * l / (r * delta0);
            if round_eps {
                eps = round_sig(eps, 3);
            }
            b.insert("alpha".into(), lambda * l / r0);
            b.insert("eps2b".into(), w * eps * l / (m * v0 * v0));
            let t = b["eps2"] + b["eps2b"];
            b.insert("eps2bb".into(), t);
            let what =
                if round_eps { ", and ε = λl/(Rδ₀) rounded to three figures" } else { ", and ε = λl/(Rδ₀)" };
            out.push(Slip {
                description: format!("the printed conicity λ = {lambda} for α = λl/r₀ and for ε̄₂{what}"),
                bindings: b,
                approximate: false,
            });
        }
    }
    out
}

/// `x` rounded to `n` significant figures.
pub fn round_sig(x: f64, n: i32) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let scale = 10f64.powi(n - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

#[cfg(test)]
mod tests {
    use super::{agreeing, phase_agreeing};

    #[test]
    fn a_cross_check_fails_beyond_its_tolerance() {
        assert!(agreeing(1.0 + 1e-10, 1.0, 1e-9, "a", "b").is_ok());
        let e = agreeing(1.0 + 1e-8, 1.0, 1e-9, "the crossing", "the root").unwrap_err();
        assert!(e.contains("the crossing") && e.contains("the root") && e.contains("more than 1e-9"), "{e}");
        assert!(agreeing(f64::NAN, 1.0, 1e-9, "a", "b").is_err(), "NaN never agrees");
    }

    #[test]
    fn a_phase_cross_check_fails_beyond_its_tolerance_and_on_nan() {
        assert!(phase_agreeing(-30.0 + 5e-7, -30.0).is_ok());
        let e = phase_agreeing(-30.0 + 3e-6, -30.0).unwrap_err();
        assert!(e.contains("differs from the derived -30°") && e.contains("at most 0.000001°"), "{e}");
        // The same direction written on either side of ±180° agrees; opposite directions do not.
        let across = phase_agreeing(179.9999999, -179.9999999).expect("2e-7° apart on the circle");
        assert!((across + 2e-7).abs() < 1e-9, "{across}");
        assert!(phase_agreeing(150.0, -30.0).is_err(), "a sign-flipped eigenvector is 180° off");
        assert!(phase_agreeing(f64::NAN, -30.0).is_err() && phase_agreeing(-30.0, f64::NAN).is_err());
    }
}
