//! Checking one claim: formulas symbolically (identity, approximation, or a
//! discrepancy with a searched diagnosis) and numerically at the example;
//! numbers from raw data and from printed intermediates; qualitative
//! statements by computed predicates.

use crate::claims::{Claim, ClaimKind, printed_number};
use crate::derived::{Derived, Symbolic, leading_order};
use crate::quantities::{Example, compute, slips};
use crate::verdict::{ClaimResult, Verdict, sig};
use algebra::{Poly, RatFunc, SymbolTable, Var, parse};
use raildyn::Model;
use raildyn::evaluate::Bindings;

/// The context every check runs in.
pub struct Context {
    /// Derived models and expressions.
    pub symbolic: Symbolic,
    /// The wheelset example.
    pub wheelset: Example,
    /// The bogie example.
    pub bogie: Example,
    /// LaTeX names.
    pub symbols: SymbolTable,
    /// The ledger's claims (a value may be computed through a formula claim).
    pub claims: Vec<Claim>,
}

/// Symbol confusions tried on a discrepant formula (each is a hypothesis about the print or the OCR).
const SWAPS: &[(&str, &str, &str)] = &[
    ("mu", "mu_p", "μ printed where μ′ is meant (a lost prime)"),
    ("mu_p", "mu", "μ′ printed where μ is meant"),
    ("eps2", "eps2b", "ε₂ printed where ε̄₂ is meant (a lost bar)"),
    ("eps2", "eps2bb", "ε₂ printed where ε̄̄₂ is meant (lost bars)"),
    ("eps2b", "eps2bb", "ε̄₂ printed where ε̄̄₂ is meant (a lost bar)"),
    ("j", "jbar", "j printed where j̄ is meant (a lost bar)"),
];

fn var(n: &str) -> Var {
    Var::new(n)
}

fn parse_expr(text: &str, claim: &Claim) -> Result<RatFunc, String> {
    parse(text).map_err(|e| format!("{}: cannot parse `{text}`: {e}", claim.id))
}

/// The printed side as a rational function, with definitions substituted and `v = 1/w`.
pub(crate) fn printed_side(claim: &Claim, text: &str) -> Result<RatFunc, String> {
    let mut e = parse_expr(text, claim)?;
    // Definitions may refer to each other: substitute until none is left (bounded).
    for _ in 0..4 {
        for (name, def) in &claim.definitions {
            let value = parse_expr(def, claim)?;
            e = e.substitute(var(name), &value).map_err(|err| format!("{}: {err}", claim.id))?;
        }
    }
    let one_over_w = RatFunc::one().checked_div(&RatFunc::from_poly(Poly::symbol("w"))).map_err(|e| e.to_string())?;
    e.substitute(var("v"), &one_over_w).map_err(|err| format!("{}: {err}", claim.id))
}

fn assume(e: &RatFunc, claim: &Claim) -> Result<RatFunc, String> {
    let mut e = e.clone();
    for (name, value) in &claim.assume {
        e = e.substitute(var(name), &parse_expr(value, claim)?).map_err(|err| err.to_string())?;
    }
    Ok(e)
}

/// Expands group symbols and the geometric quantities λ, ε into the physical quantities.
fn physical(model: &Model, e: &RatFunc) -> Result<RatFunc, String> {
    let mut e = model.groups_to_physical(e).map_err(|e| e.to_string())?;
    for (name, value) in [("lambda", model.derivation.result("lambda")), ("eps", model.derivation.result("eps"))] {
        if let Some(value) = value {
            e = e.substitute(var(name), value).map_err(|e| e.to_string())?;
        }
    }
    Ok(e)
}

/// Reduces `e` modulo `x² = value` for each relation (x appears then at most linearly).
fn reduce(e: &Poly, relations: &[(Var, RatFunc)]) -> Result<RatFunc, String> {
    let mut out = RatFunc::from_poly(e.clone());
    for (x, value) in relations {
        let mut acc = RatFunc::zero();
        let num = out.numer().clone();
        for (k, c) in num.coefficients_in(*x).iter().enumerate() {
            let even = value.pow((k / 2) as i32).map_err(|e| e.to_string())?;
            let odd = if k % 2 == 1 { RatFunc::from_poly(Poly::var(*x)) } else { RatFunc::one() };
            acc = &acc + &(&(&RatFunc::from_poly(c.clone()) * &even) * &odd);
        }
        out = acc;
    }
    Ok(out)
}

fn critical_relations(ctx: &Context, model: &str) -> Result<Vec<(Var, RatFunc)>, String> {
    let get = |n: &str| match ctx.symbolic.get(&format!("{model}.{n}")) {
        Some(Derived::Scalar(e)) => Ok(e.clone()),
        _ => Err(format!("no {model}.{n}")),
    };
    // a₂² first: its value contains ν and w, which are reduced after it.
    Ok(vec![(var("a2"), get("amplitude_ratio_sq")?), (var("nu"), get("nuc_sq")?), (var("w"), get("wc_sq")?)])
}

/// True when `a = b`, modulo the critical-point relations if given.
fn equal(a: &RatFunc, b: &RatFunc, relations: &[(Var, RatFunc)]) -> Result<bool, String> {
    if relations.is_empty() {
        return Ok(a == b);
    }
    let diff = &(a.numer() * &b.denom()) - &(b.numer() * &a.denom());
    Ok(reduce(&diff, relations)?.is_zero())
}

/// Describes `ratio` when it is a monomial (a constant times powers of symbols).
fn simple_factor(ratio: &RatFunc, symbols: &SymbolTable) -> Option<String> {
    let single = |p: &Poly| p.len() == 1;
    let den_ok = ratio.denom_factors().iter().all(|(f, _)| single(f));
    (single(ratio.numer()) && den_ok && ratio != &RatFunc::one()).then(|| symbols.ratfunc(ratio))
}

fn bindings_for<'a>(ctx: &'a Context, model: &str) -> &'a Bindings {
    if model == "bogie" { &ctx.bogie.raw } else { &ctx.wheelset.raw }
}

/// Arbitrary but fixed test values for coordinates, the Laplace variable, the speed, and the
/// suspension dampings (zero in the example, so that damping terms are exercised).
const FIXED: &[(&str, f64)] = &[
    ("d1", 200.0),
    ("d2", 300.0),
    ("zeta1", 0.02),
    ("zeta2", 0.03),
    ("s", 0.37),
    ("q1", 0.011),
    ("q2", 0.0043),
    ("q1d", 0.031),
    ("q2d", -0.017),
    ("q1dd", 0.21),
    ("q2dd", -0.13),
    ("V", 90.0),
    ("Q1", 1200.0),
    ("phi1", 0.013),
    ("phi2", 0.007),
    ("phi1d", 0.02),
    ("phi2d", -0.011),
    ("phi1dd", 0.05),
    ("phi2dd", 0.03),
];

fn fixed_value(name: &str) -> Option<f64> {
    FIXED.iter().find(|f| f.0 == name).map(|f| f.1)
}

/// Values for the free symbols of a formula when it is evaluated at the example:
/// the example's groups and physical data, the critical point for `ν` and `w`
/// where the claim is about it, and fixed arbitrary values for the rest.
fn evaluate_at_example(ctx: &Context, claim: &Claim, model: &str, e: &RatFunc) -> Option<f64> {
    let b = bindings_for(ctx, model);
    let critical = |n: &str| match ctx.symbolic.get(&format!("{model}.{n}")) {
        Some(Derived::Scalar(x)) => x.eval_f64(&|v: Var| b.get(v.name()).copied()).ok(),
        _ => None,
    };
    let (nu, w) = if claim.at_critical.is_empty() {
        (Some(0.61), Some(1.0 / 0.9))
    } else {
        (critical("nuc_sq").map(f64::sqrt), critical("wc_sq").map(f64::sqrt))
    };
    let lookup = |v: Var| match v.name() {
        "nu" => nu,
        "w" => w,
        n => fixed_value(n).or_else(|| b.get(n).copied()),
    };
    e.eval_f64(&lookup).ok()
}

fn model_of(claim: &Claim) -> &'static str {
    if claim.topic == "bogie"
        || claim.derived.starts_with("bogie")
        || claim.derived.starts_with("BG")
        || claim.quantity.starts_with("bogie")
        || claim.predicate.starts_with("bogie")
    {
        "bogie"
    } else {
        "wheelset"
    }
}

fn blank(claim: &Claim) -> ClaimResult {
    ClaimResult {
        id: claim.id.clone(),
        source: claim.source.clone(),
        topic: claim.topic.clone(),
        kind: claim.kind,
        title: claim.title.clone(),
        printed: if claim.kind == ClaimKind::Matrix {
            claim.matrix.iter().map(|r| format!("[{}]", r.join(", "))).collect::<Vec<_>>().join("; ")
        } else {
            claim.printed.clone()
        },
        unit: (!claim.unit.is_empty()).then(|| claim.unit.clone()),
        computed_raw: None,
        computed_intermediates: None,
        rel_error: None,
        verdict: Verdict::NotCheckable,
        diagnosis: None,
        ocr_suspect: claim.ocr_suspect,
        derived_text: None,
        derived_latex: None,
        printed_latex: None,
        checks: vec![],
        notes: [claim.reading.clone(), claim.note.clone()].into_iter().filter(|s| !s.is_empty()).collect(),
    }
}

/// Checks one claim.
pub fn check(ctx: &Context, claim: &Claim) -> Result<ClaimResult, String> {
    if !claim.not_checkable.is_empty() {
        let mut r = blank(claim);
        r.diagnosis = Some(claim.not_checkable.clone());
        return Ok(r);
    }
    match claim.kind {
        ClaimKind::Formula | ClaimKind::Equation | ClaimKind::Inequality => check_formula(ctx, claim),
        ClaimKind::Matrix => check_matrix(ctx, claim),
        ClaimKind::Value => check_value(ctx, claim),
        ClaimKind::Qualitative => crate::predicates::check(ctx, claim, blank(claim)),
    }
}

fn derived_scalar(ctx: &Context, claim: &Claim) -> Result<RatFunc, String> {
    match ctx.symbolic.get(&claim.derived) {
        Some(Derived::Scalar(e)) => Ok(e.clone()),
        Some(Derived::Matrix(_)) => Err(format!("{}: {} is a matrix", claim.id, claim.derived)),
        None => Err(format!("{}: no derived expression named {}", claim.id, claim.derived)),
    }
}

pub(crate) fn rhs_text(claim: &Claim) -> &str {
    match claim.kind {
        ClaimKind::Formula => claim.printed.split_once('=').map_or(claim.printed.as_str(), |(_, r)| r.trim()),
        _ => claim.printed.split(['=', '>']).next().unwrap_or("").trim(),
    }
}

fn check_formula(ctx: &Context, claim: &Claim) -> Result<ClaimResult, String> {
    let mut r = blank(claim);
    let model_name = model_of(claim);
    let model = ctx.symbolic.model_for(model_name);
    let derived = derived_scalar(ctx, claim)?;
    let printed_text = rhs_text(claim);
    let printed = printed_side(claim, printed_text)?;
    // Keep only the listed powers of s on both sides.
    let (printed, derived) = if claim.coefficients.is_empty() {
        (printed, derived)
    } else {
        let s = var("s");
        let keep = |e: &RatFunc| -> Result<RatFunc, String> {
            let mut out = RatFunc::zero();
            for k in &claim.coefficients {
                let c = raildyn::derivation::coefficient(e, s, *k).map_err(|e| e.to_string())?;
                out = &out + &(&c * &RatFunc::from_poly(Poly::var(s).pow(*k)));
            }
            Ok(out)
        };
        (keep(&printed)?, keep(&derived)?)
    };
    r.printed_latex = Some(ctx.symbols.ratfunc(&printed));
    r.derived_text = Some(derived.to_string());
    r.derived_latex = Some(ctx.symbols.ratfunc(&derived));
    let relations = if claim.at_critical.is_empty() { vec![] } else { critical_relations(ctx, model_name)? };
    let holds_in = |p: &RatFunc, d: &RatFunc, rels: &[(Var, RatFunc)]| -> Result<bool, String> {
        match claim.kind {
            ClaimKind::Formula => equal(p, d, rels),
            ClaimKind::Equation => {
                if !rels.is_empty() {
                    return Ok(reduce(p.numer(), rels)?.is_zero());
                }
                let ratio = p.checked_div(d).map_err(|e| e.to_string())?;
                Ok(simple_factor(&ratio, &ctx.symbols).is_some() || ratio == RatFunc::one())
            }
            _ => {
                let ratio = p.checked_div(d).map_err(|e| e.to_string())?;
                let positive = ratio.numer().has_positive_coefficients()
                    && ratio.denom_factors().iter().all(|(f, e)| f.has_positive_coefficients() || e % 2 == 0);
                Ok(positive)
            }
        }
    };
    // First in the group symbols (cheap); then, if that fails, in the physical quantities, where
    // relations between groups (ε̄̄₂ = ε₂ + ε̄₂, μ̄ = μ + μ′β², …) and physical assumptions apply.
    let (p_group, d_group) = (assume(&printed, claim)?, assume(&derived, claim)?);
    let in_groups = holds_in(&p_group, &d_group, &relations)?;
    let physical_forms = if in_groups || !claim.large.is_empty() {
        None
    } else {
        let rels: Vec<(Var, RatFunc)> =
            relations.iter().map(|(x, e)| Ok((*x, physical(model, e)?))).collect::<Result<_, String>>()?;
        let d = assume(&physical(model, &d_group)?, claim)?;
        let p = assume(&physical(model, &p_group)?, claim)?;
        Some((p, d, rels))
    };
    let holds = |p: &RatFunc| -> Result<bool, String> {
        match &physical_forms {
            Some((_, d, rels)) => holds_in(&assume(&physical(model, &assume(p, claim)?)?, claim)?, d, rels),
            None => holds_in(&assume(p, claim)?, &d_group, &relations),
        }
    };
    let in_physical = match &physical_forms {
        Some((p, d, rels)) => holds_in(p, d, rels)?,
        None => false,
    };
    let assumed = if claim.assume.is_empty() {
        String::new()
    } else {
        format!(" under {}", claim.assume.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", "))
    };
    if in_groups || in_physical {
        r.verdict = Verdict::Identity;
        let what = match claim.kind {
            ClaimKind::Equation => "the printed equation has the derived zero set",
            ClaimKind::Inequality => "the printed inequality is the derived condition times a positive factor",
            _ => "exact identity with the derived expression",
        };
        let at =
            if relations.is_empty() { "" } else { ", modulo the critical-point relations ν² = ν_c², w² = w_c²" };
        let space = if in_groups { "the non-dimensional groups" } else { "the physical quantities" };
        r.checks.push(format!("symbolic: {what}{at}{assumed} (compared in {space})"));
    } else if !claim.large.is_empty() {
        let large: Vec<Var> = claim.large.iter().map(|n| var(n)).collect();
        let ratio = printed.checked_div(&derived).map_err(|e| e.to_string())?;
        let (lead, order) = leading_order(&ratio, &large).map_err(|e| e.to_string())?;
        let deviation = &ratio - &RatFunc::one();
        let (_, error_order) = if deviation.is_zero() {
            (RatFunc::zero(), 0)
        } else {
            leading_order(&deviation, &large).map_err(|e| e.to_string())?
        };
        if order == 0 && lead == RatFunc::one() {
            r.verdict = Verdict::Approximation;
            r.checks.push(format!(
                "symbolic: printed/derived → 1 as {} → ∞; relative error of order (1/{})^{}",
                claim.large.join(", "),
                claim.large[0],
                error_order
            ));
        } else {
            r.verdict = Verdict::Discrepancy;
            r.diagnosis = Some(match simple_factor(&lead, &ctx.symbols) {
                Some(f) => format!(
                    "to leading order printed = derived × ${f}$: a constant factor wrong in the printed formula"
                ),
                None => format!("not even the leading order agrees: printed/derived → {lead}"),
            });
        }
    } else {
        r.verdict = Verdict::Discrepancy;
        let mut found = Vec::new();
        if claim.kind == ClaimKind::Formula
            && let Some((p_phys, d_phys, _)) = &physical_forms
        {
            let ratio = p_phys.checked_div(d_phys).map_err(|e| e.to_string())?;
            if let Some(f) = simple_factor(&ratio, &ctx.symbols) {
                found.push(format!("printed = derived × ${f}$ (a factor too many or dropped)"));
            }
        }
        for (from, to, why) in SWAPS {
            if !printed_text.contains(from) {
                continue;
            }
            let edited =
                printed.substitute(var(from), &RatFunc::from_poly(Poly::symbol(to))).map_err(|e| e.to_string())?;
            if holds(&edited)? {
                found.push(format!("holds with {why} — hypothesis"));
            }
        }
        r.diagnosis = Some(if found.is_empty() {
            "no slip in the documented family (symbol confusions, a simple dropped factor) reproduces the printed form"
                .into()
        } else {
            found.join("; ")
        });
        r.checks.push(format!("symbolic: printed ≠ derived{assumed}"));
    }
    // Numerically at the example (raw data).
    let (p_eval, d_eval) = match &physical_forms {
        Some((p, d, _)) => (p, d),
        None => (&p_group, &d_group),
    };
    let d_num = evaluate_at_example(ctx, claim, model_name, d_eval);
    let p_num = evaluate_at_example(ctx, claim, model_name, p_eval);
    // Also at a generic point: the example has μ = μ′ and k₁ = k₂, which hides some confusions.
    let mut generic_rel = None;
    if claim.kind == ClaimKind::Formula {
        let generic = |e: &RatFunc| {
            let skew = [("mu_p", 1.13), ("f_p", 1.13), ("eps1", 1.21), ("k1", 1.21), ("j", 0.93), ("C", 0.93)];
            let b = bindings_for(ctx, model_name);
            let lookup = |v: Var| {
                let base = b.get(v.name()).copied();
                skew.iter().find(|s| s.0 == v.name()).map(|s| s.1).zip(base).map(|(f, x)| f * x).or(base)
            };
            let relations_ok = claim.at_critical.is_empty();
            // At the critical point of the skewed parameters when the claim is about it.
            let critical = |n: &str| match ctx.symbolic.get(&format!("{model_name}.{n}")) {
                Some(Derived::Scalar(x)) => x.eval_f64(&|v: Var| lookup(v)).ok().map(f64::sqrt),
                _ => None,
            };
            let (nu, w) =
                if relations_ok { (Some(0.61), Some(1.0 / 0.9)) } else { (critical("nuc_sq"), critical("wc_sq")) };
            let value = |v: Var| match v.name() {
                "nu" => nu,
                "w" => w,
                n => fixed_value(n).or_else(|| lookup(v)),
            };
            e.eval_f64(&value).ok()
        };
        if let (Some(d), Some(p)) = (generic(d_eval), generic(p_eval)) {
            let rel = if d != 0.0 { ((p - d) / d).abs() } else { (p - d).abs() };
            generic_rel = Some(rel);
            r.checks.push(format!(
                "numeric at a generic point (μ′ = 1.13μ, ε₁ × 1.21, j × 0.93): derived {}, printed {}, relative difference {}",
                sig(d, 10),
                sig(p, 10),
                if rel < 1e-12 { "below 1e-12".to_owned() } else { sig(rel, 3) }
            ));
        }
    }
    if claim.kind == ClaimKind::Formula {
        r.computed_raw = d_num;
        r.computed_intermediates = p_num;
        if let (Some(d), Some(p)) = (d_num, p_num) {
            let rel = if d != 0.0 { ((p - d) / d).abs() } else { (p - d).abs() };
            // The larger of the errors at the example and at the generic point.
            r.rel_error = Some(generic_rel.map_or(rel, |g: f64| g.max(rel)));
            r.checks.push(format!(
                "numeric at the {model_name} example: derived {}, printed {}, relative difference {}",
                sig(d, 10),
                sig(p, 10),
                sig(rel.max(1e-300), 3)
            ));
        }
    } else if let Some(p) = p_num {
        r.computed_intermediates = Some(p);
        r.checks.push(format!("numeric at the {model_name} example: printed expression = {}", sig(p, 8)));
    }
    Ok(r)
}

fn check_matrix(ctx: &Context, claim: &Claim) -> Result<ClaimResult, String> {
    let mut r = blank(claim);
    let model_name = model_of(claim);
    let model = ctx.symbolic.model_for(model_name);
    let derived = match ctx.symbolic.get(&claim.derived) {
        Some(Derived::Matrix(m)) => m.clone(),
        _ => return Err(format!("{}: no derived matrix {}", claim.id, claim.derived)),
    };
    let rows = &claim.matrix;
    if rows.len() != derived.rows() || rows.iter().any(|row| row.len() != derived.cols()) {
        return Err(format!("{}: the printed matrix is not {}×{}", claim.id, derived.rows(), derived.cols()));
    }
    let mut mismatched = Vec::new();
    let mut printed_entries = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        for (k, text) in row.iter().enumerate() {
            let p = printed_side(claim, text)?;
            let d = RatFunc::from_poly(derived.get(i, k).clone());
            if physical(model, &p)? != physical(model, &d)? {
                mismatched.push((i, k, text.clone(), d));
            }
            printed_entries.push(p);
        }
    }
    r.derived_text = Some(format!("{derived}").trim_end().replace('\n', "; "));
    r.derived_latex = Some(matrix_latex(&ctx.symbols, &derived));
    if mismatched.is_empty() {
        r.verdict = Verdict::Identity;
        r.checks.push(
            "symbolic: every entry equals the derived non-dimensional matrix (compared in the physical quantities)"
                .into(),
        );
    } else {
        r.verdict = Verdict::Discrepancy;
        let entries: Vec<String> = mismatched
            .iter()
            .map(|(i, k, t, d)| format!("entry ({},{}): printed `{t}`, derived `{d}`", i + 1, k + 1))
            .collect();
        r.checks.push(format!("symbolic: {}", entries.join("; ")));
        let mut found = Vec::new();
        for (from, to, why) in SWAPS {
            let ok = mismatched.iter().all(|(_, _, text, d)| {
                printed_side(claim, text)
                    .and_then(|p| {
                        p.substitute(var(from), &RatFunc::from_poly(Poly::symbol(to))).map_err(|e| e.to_string())
                    })
                    .and_then(|p| Ok(physical(model, &p)? == physical(model, d)?))
                    .unwrap_or(false)
            });
            if ok {
                found.push(format!("the printed entries hold with {why} — hypothesis"));
            }
        }
        r.diagnosis = Some(if found.is_empty() {
            "no symbol confusion in the documented family explains it".into()
        } else {
            found.join("; ")
        });
    }
    // Numeric: determinant at a test point, printed against derived.
    let mut printed_matrix = algebra::Matrix::zeros(derived.rows(), derived.cols());
    for (n, e) in printed_entries.into_iter().enumerate() {
        printed_matrix.set(n / derived.cols(), n % derived.cols(), e);
    }
    let derived_rf = derived.map(|p| RatFunc::from_poly(p.clone()));
    if let (Ok(dp), Ok(dd)) = (printed_matrix.det(), derived_rf.det()) {
        let (p, d) = (
            evaluate_at_example(ctx, claim, model_name, &physical(model, &dp)?),
            evaluate_at_example(ctx, claim, model_name, &physical(model, &dd)?),
        );
        if let (Some(p), Some(d)) = (p, d) {
            r.computed_raw = Some(d);
            r.computed_intermediates = Some(p);
            r.rel_error = Some(((p - d) / d).abs());
            r.checks.push(format!(
                "numeric: determinant at s = 0.37, w = 1/0.9 at the example: derived {}, printed {}",
                sig(d, 10),
                sig(p, 10)
            ));
        }
    }
    Ok(r)
}

/// LaTeX `pmatrix` of a polynomial matrix.
pub fn matrix_latex(symbols: &SymbolTable, m: &algebra::Matrix<Poly>) -> String {
    let rows: Vec<String> = (0..m.rows())
        .map(|i| (0..m.cols()).map(|k| symbols.poly(m.get(i, k))).collect::<Vec<_>>().join(" & "))
        .collect();
    format!("\\begin{{pmatrix}} {} \\end{{pmatrix}}", rows.join(" \\\\ "))
}

fn check_value(ctx: &Context, claim: &Claim) -> Result<ClaimResult, String> {
    let mut r = blank(claim);
    let printed = printed_number(&claim.printed)
        .ok_or_else(|| format!("{}: printed value {:?} is not a number", claim.id, claim.printed))?;
    let (model, rest) =
        claim.quantity.split_once('.').ok_or_else(|| format!("{}: quantity must be model.name", claim.id))?;
    let (coned, quantity) = match rest.strip_prefix("coned.") {
        Some(q) => (true, q),
        None => (false, rest),
    };
    let example = if model == "bogie" { &ctx.bogie } else { &ctx.wheelset };
    let (raw, inter) =
        if coned { (&example.raw_coned, &example.intermediates_coned) } else { (&example.raw, &example.intermediates) };
    let is_group = ctx.symbolic.model_for(model).group(quantity).is_some();
    let (raw_value, inter_value) = {
        let raw_c = compute(&ctx.symbolic, model, quantity, raw)?;
        r.checks.extend(raw_c.checks.iter().map(|c| format!("raw data: {c}")));
        let inter_value = if !claim.formula.is_empty() {
            // The paper's own printed formula at its printed intermediates (the claimed value left out).
            let f = ctx
                .claims
                .iter()
                .find(|c| c.id == claim.formula)
                .ok_or_else(|| format!("{}: no formula claim {}", claim.id, claim.formula))?;
            let e = printed_side(f, rhs_text(f))?;
            let mut b = inter.clone();
            if is_group {
                b.remove(quantity);
            }
            // Only a formula that uses some printed intermediate gives a second, independent value.
            let printed_keys = if model == "bogie" { &ctx.bogie.printed } else { &ctx.wheelset.printed };
            let uses_printed = e.variables().iter().any(|v| printed_keys.iter().any(|k| k == v.name()));
            if uses_printed {
                let value = e.eval_f64(&|v: Var| b.get(v.name()).copied()).map_err(|e| format!("{}: {e}", claim.id))?;
                r.checks.push(format!("printed intermediates through the printed formula {} ({})", f.id, rhs_text(f)));
                Some(value)
            } else {
                r.checks.push(format!(
                    "the printed formula {} ({}) uses raw data only: no second value",
                    f.id,
                    rhs_text(f)
                ));
                None
            }
        } else if is_group {
            // The printed group is itself a printed intermediate: comparing it with itself proves nothing.
            None
        } else {
            Some(compute(&ctx.symbolic, model, quantity, inter)?.value)
        };
        (raw_c.value, inter_value)
    };
    r.computed_raw = Some(raw_value);
    r.computed_intermediates = inter_value;
    let within = |x: f64| (x - printed.value).abs() <= printed.half_unit * (1.0 + 1e-9);
    let rel = |x: f64| ((x - printed.value) / printed.value).abs();
    r.checks.push(format!(
        "printed {} ± {} {}: from raw data {}, from printed intermediates {}",
        claim.printed,
        sig(printed.half_unit, 1),
        claim.unit,
        sig(raw_value, 6),
        inter_value.map_or("– (the printed value is itself an intermediate)".into(), |x| sig(x, 6))
    ));
    if within(raw_value) {
        r.verdict = Verdict::Reproduced;
        r.rel_error = Some(rel(raw_value));
    } else if inter_value.is_some_and(within) {
        r.verdict = Verdict::ReproducedViaIntermediates;
        r.rel_error = Some(rel(raw_value));
        r.diagnosis = Some(format!(
            "the raw data give {} ({} off); the printed rounded intermediates reproduce the printed value",
            sig(raw_value, 5),
            pct(rel(raw_value))
        ));
    } else {
        r.verdict = Verdict::Discrepancy;
        r.rel_error = Some(rel(raw_value));
        let mut found = Vec::new();
        let decimals = (-(2.0 * printed.half_unit).log10()).round() as i32;
        let scale = 10f64.powi(decimals);
        for (set_name, x) in
            [("raw data", Some(raw_value)), ("printed intermediates", inter_value.filter(|_| !is_group))]
        {
            let Some(x) = x else { continue };
            if found.is_empty()
                && ((x * scale).trunc() / scale - printed.value).abs() < 1e-9 * printed.value.abs().max(1.0)
            {
                found.push(format!(
                    "the value from the {set_name}, {}, truncated instead of rounded — hypothesis",
                    sig(x, 6)
                ));
            }
            for (f, why) in [(2.0, "a factor 2 too many"), (0.5, "a factor 2 dropped")] {
                if found.is_empty() && within(x * f) {
                    found.push(format!(
                        "the value from the {set_name} with {why} in the final formula gives {} — hypothesis",
                        sig(x * f, 5)
                    ));
                }
            }
        }
        let printed_conicity = ctx.wheelset.intermediates.get("lambda").copied();
        let mut tried = 2;
        // For a printed group the intermediates contain the printed value itself: search the raw data only.
        let sets: &[(&str, &Bindings)] =
            if is_group { &[("raw data", raw)] } else { &[("raw data", raw), ("printed intermediates", inter)] };
        for &(set_name, base) in sets {
            if !found.is_empty() {
                break;
            }
            for slip in slips(base, printed_conicity) {
                tried += 1;
                let q = if slip.approximate {
                    if quantity != "critical_speed" {
                        continue;
                    }
                    "critical_speed_approx"
                } else {
                    quantity
                };
                if let Ok(c) = compute(&ctx.symbolic, model, q, &slip.bindings)
                    && within(c.value)
                {
                    found.push(format!(
                        "{} from the {set_name} with {} gives {} — hypothesis (slip {tried} of the documented family)",
                        claim.printed,
                        slip.description,
                        sig(c.value, 5)
                    ));
                    break;
                }
            }
            if !found.is_empty() {
                break;
            }
        }
        r.diagnosis = Some(if found.is_empty() {
            format!(
                "neither the raw data ({}) nor the printed intermediates ({}) reproduce it, and none of the {tried} slips of the documented family does",
                sig(raw_value, 5),
                inter_value.map_or("not applicable".into(), |x| sig(x, 5))
            )
        } else {
            found.join("; ")
        });
    }
    Ok(r)
}

fn pct(x: f64) -> String {
    format!("{}%", sig(100.0 * x, 2))
}
