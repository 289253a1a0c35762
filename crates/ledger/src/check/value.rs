//! Value claims (a printed number): computed from the raw physical data and from the paper's
//! printed intermediates, compared within the printed precision, and on a discrepancy searched
//! against the documented family of slips.
//!
//! The path: [`quantity_of`] → [`computed_values`] → [`decide`] → [`diagnose`] (every slip of the
//! family in [`candidates`], the likelihood of a coincidence in [`chance_of_a_match`]).

use super::{Checker, Context, printed_side, rhs_text};
use crate::claims::{Claim, ClaimKind, PrintedNumber, printed_number};
use crate::quantities::{compute, slips};
use crate::verdict::{ClaimResult, Verdict, sig};
use algebra::Var;
use raildyn::evaluate::Bindings;

/// Decides value claims.
pub struct ValueChecker;

impl Checker for ValueChecker {
    fn kinds(&self) -> &'static [ClaimKind] {
        &[ClaimKind::Value]
    }

    fn check(&self, ctx: &Context, claim: &Claim, mut r: ClaimResult) -> Result<ClaimResult, String> {
        let printed = printed_number(&claim.printed)
            .ok_or_else(|| format!("{}: printed value {:?} is not a number", claim.id, claim.printed))?;
        let q = quantity_of(ctx, claim)?;
        let (raw_value, inter_value) = computed_values(ctx, claim, &q, &mut r)?;
        r.computed_raw = Some(raw_value);
        r.computed_intermediates = inter_value;
        r.checks.push(format!(
            "printed {} ± {} {}: from raw data {}, from printed intermediates {}",
            claim.printed,
            sig(printed.half_unit, 1),
            claim.unit,
            sig(raw_value, 6),
            inter_value.map_or("– (the printed value is itself an intermediate)".into(), |x| sig(x, 6))
        ));
        decide(ctx, claim, &q, printed, raw_value, inter_value, &mut r);
        Ok(r)
    }
}

/// What a value claim is about: `model.quantity` or `model.coned.quantity`.
struct Quantity<'a> {
    model: &'a str,
    name: &'a str,
    raw: &'a Bindings,
    intermediates: &'a Bindings,
    /// The quantity is a printed group (its printed value is itself an intermediate).
    is_group: bool,
}

fn quantity_of<'a>(ctx: &'a Context, claim: &'a Claim) -> Result<Quantity<'a>, String> {
    let (model, rest) =
        claim.quantity.split_once('.').ok_or_else(|| format!("{}: quantity must be model.name", claim.id))?;
    let (coned, name) = match rest.strip_prefix("coned.") {
        Some(q) => (true, q),
        None => (false, rest),
    };
    let example = ctx.example(model);
    let (raw, intermediates) =
        if coned { (&example.raw_coned, &example.intermediates_coned) } else { (&example.raw, &example.intermediates) };
    let is_group = ctx.symbolic.model_for(model).group(name).is_some();
    Ok(Quantity { model, name, raw, intermediates, is_group })
}

/// The value from the raw data, and a second value from the printed intermediates where
/// there is an independent one.
fn computed_values(
    ctx: &Context,
    claim: &Claim,
    q: &Quantity,
    r: &mut ClaimResult,
) -> Result<(f64, Option<f64>), String> {
    let raw_c = compute(&ctx.symbolic, q.model, q.name, q.raw)?;
    r.checks.extend(raw_c.checks.iter().map(|c| format!("raw data: {c}")));
    let inter_value = if !claim.formula.is_empty() {
        // The paper's own printed formula at its printed intermediates (the claimed value left out).
        let f = ctx.claim(&claim.formula).map_err(|e| format!("{}: {e}", claim.id))?;
        let e = printed_side(f, rhs_text(f))?;
        let mut b = q.intermediates.clone();
        if q.is_group {
            b.remove(q.name);
        }
        // Only a formula that uses some printed intermediate gives a second, independent value.
        let printed_keys = &ctx.example(q.model).printed;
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
    } else if q.is_group {
        // The printed group is itself a printed intermediate: comparing it with itself proves nothing.
        None
    } else {
        Some(compute(&ctx.symbolic, q.model, q.name, q.intermediates)?.value)
    };
    Ok((raw_c.value, inter_value))
}

/// Reproduced (raw data within the printed precision), reproduced via the printed
/// intermediates, or a discrepancy with a diagnosis.
fn decide(
    ctx: &Context,
    claim: &Claim,
    q: &Quantity,
    printed: PrintedNumber,
    raw_value: f64,
    inter_value: Option<f64>,
    r: &mut ClaimResult,
) {
    let within = |x: f64| (x - printed.value).abs() <= printed.half_unit * (1.0 + 1e-9);
    let rel = |x: f64| ((x - printed.value) / printed.value).abs();
    r.rel_error = Some(rel(raw_value));
    if within(raw_value) {
        r.verdict = Verdict::Reproduced;
    } else if inter_value.is_some_and(within) {
        r.verdict = Verdict::ReproducedViaIntermediates;
        r.diagnosis = Some(format!(
            "the raw data give {} ({} off); the printed rounded intermediates reproduce the printed value",
            sig(raw_value, 5),
            pct(rel(raw_value))
        ));
    } else {
        r.verdict = Verdict::Discrepancy;
        r.diagnosis = Some(diagnose(ctx, claim, q, printed, raw_value, inter_value));
    }
}

/// A candidate explanation of a printed number: what was done, and the value it gives.
struct Candidate {
    description: String,
    value: f64,
}

/// Every slip of the documented family, tried on the raw data and (when independent) the printed
/// intermediates: truncation instead of rounding, a factor 2 in the final formula, then the slips
/// of [`slips`] (approximate formula, dropped factors, lost bars, misread conicity).
fn candidates(
    ctx: &Context,
    q: &Quantity,
    printed: PrintedNumber,
    raw_value: f64,
    inter_value: Option<f64>,
) -> Vec<Candidate> {
    let mut out = Vec::new();
    let decimals = (-(2.0 * printed.half_unit).log10()).round() as i32;
    let scale = 10f64.powi(decimals);
    for (set_name, x) in [("raw data", Some(raw_value)), ("printed intermediates", inter_value.filter(|_| !q.is_group))]
    {
        let Some(x) = x else { continue };
        out.push(Candidate {
            description: format!("the value from the {set_name}, {}, truncated instead of rounded", sig(x, 6)),
            value: (x * scale).trunc() / scale,
        });
        for (f, why) in [(2.0, "a factor 2 too many"), (0.5, "a factor 2 dropped")] {
            out.push(Candidate {
                description: format!("the value from the {set_name} with {why} in the final formula"),
                value: x * f,
            });
        }
    }
    let printed_conicity = ctx.wheelset.intermediates.get("lambda").copied();
    // For a printed group the intermediates contain the printed value itself: search the raw data only.
    let sets: &[(&str, &Bindings)] = if q.is_group {
        &[("raw data", q.raw)]
    } else {
        &[("raw data", q.raw), ("printed intermediates", q.intermediates)]
    };
    for &(set_name, base) in sets {
        for slip in slips(base, printed_conicity) {
            let name = match (slip.approximate, q.name) {
                (true, "critical_speed") => "critical_speed_approx",
                (true, _) => continue,
                (false, n) => n,
            };
            if let Ok(c) = compute(&ctx.symbolic, q.model, name, &slip.bindings)
                && c.value.is_finite()
            {
                out.push(Candidate {
                    description: format!("the {set_name} with {}", slip.description),
                    value: c.value,
                });
            }
        }
    }
    out
}

/// How likely a coincidence is: each candidate is treated as a value drawn independently and
/// log-uniformly over the spread of all candidates, [min, max]; it lands in the printed window
/// [|P| − h, |P| + h] (half a unit in the last digit) with probability
/// p = ln((|P| + h)/(|P| − h)) / ln(max/min), so that at least one of N lands there with
/// probability 1 − (1 − p)^N.
fn chance_of_a_match(values: &[f64], printed: PrintedNumber) -> f64 {
    let positive: Vec<f64> = values.iter().map(|x| x.abs()).filter(|x| *x > 0.0 && x.is_finite()).collect();
    let (lo, hi) = positive.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
    let p = printed.value.abs();
    let window =
        if printed.half_unit < p { ((p + printed.half_unit) / (p - printed.half_unit)).ln() } else { f64::INFINITY };
    let spread = if hi > lo { (hi / lo).ln().max(window) } else { window };
    let per_candidate = (window / spread).min(1.0);
    1.0 - (1.0 - per_candidate).powi(values.len() as i32)
}

/// Searches the whole documented family of slips: every slip that reproduces the printed number
/// is listed; with one alone and a chance match unlikely (< 5 %) it is a finding, otherwise a
/// hypothesis with the likelihood of a coincidence.
fn diagnose(
    ctx: &Context,
    claim: &Claim,
    q: &Quantity,
    printed: PrintedNumber,
    raw_value: f64,
    inter_value: Option<f64>,
) -> String {
    let within = |x: f64| (x - printed.value).abs() <= printed.half_unit * (1.0 + 1e-9);
    let all = candidates(ctx, q, printed, raw_value, inter_value);
    let chance = chance_of_a_match(&all.iter().map(|c| c.value).collect::<Vec<_>>(), printed);
    let matches: Vec<&Candidate> = all.iter().filter(|c| within(c.value)).collect();
    let tried = all.len();
    let likelihood = format!(
        "a chance match among {tried} slips at the printed precision ± {} has probability ≈ {}",
        sig(printed.half_unit, 1),
        pct(chance)
    );
    match matches.as_slice() {
        [] => format!(
            "neither the raw data ({}) nor the printed intermediates ({}) reproduce it, and none of the {tried} slips of the documented family does",
            sig(raw_value, 5),
            inter_value.map_or("not applicable".into(), |x| sig(x, 5))
        ),
        [only] if chance < 0.05 => format!(
            "finding: {} gives {}; it alone of the {tried} slips tried reproduces {} ({likelihood})",
            only.description,
            sig(only.value, 5),
            claim.printed
        ),
        several => format!(
            "hypothesis ({} of {tried} slips reproduce {}; {likelihood}): {}",
            several.len(),
            claim.printed,
            several
                .iter()
                .map(|c| format!("{} gives {}", c.description, sig(c.value, 5)))
                .collect::<Vec<_>>()
                .join("; ")
        ),
    }
}

fn pct(x: f64) -> String {
    format!("{}%", sig(100.0 * x, 2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::printed_number;

    #[test]
    fn chance_of_a_match_by_hand() {
        // Two slips spread over [1, e] (ln(max/min) = 1), printed "2.0" (± 0.05): each lands in
        // [1.95, 2.05] with p = ln(2.05/1.95) = 0.0500104; one of two with 1 − (1 − p)² = 0.0975197.
        let p = chance_of_a_match(&[1.0, std::f64::consts::E], printed_number("2.0").unwrap());
        assert!((p - 0.097_519_7).abs() < 1e-6, "{p}");
        // One slip alone, or all at one value: the window is the whole spread, a certain match.
        assert_eq!(chance_of_a_match(&[3.0], printed_number("3.0").unwrap()), 1.0);
        // Zero and non-finite values do not widen the spread, but count as slips tried.
        let q = chance_of_a_match(&[1.0, std::f64::consts::E, 0.0, f64::NAN], printed_number("2.0").unwrap());
        let p1 = (2.05f64 / 1.95).ln();
        assert!((q - (1.0 - (1.0 - p1).powi(4))).abs() < 1e-12, "{q}");
    }

    #[test]
    fn chance_of_a_match_against_simulation() {
        // k slips drawn log-uniformly over [0.1, 10]: the fraction of trials in which one lands
        // within ± half a unit of "0.73" agrees with the estimate to 4.5 standard errors.
        let printed = printed_number("0.73").unwrap();
        let (lo, hi) = (0.1f64, 10.0f64);
        let mut rng = super::super::region::SplitMix(2024);
        for k in [2usize, 5, 40] {
            // k values whose spread is [lo, hi]: the estimate depends only on k and the spread.
            let values: Vec<f64> = [lo, hi].into_iter().chain(std::iter::repeat_n(1.0, k - 2)).collect();
            let estimate = chance_of_a_match(&values, printed);
            let trials = 40_000;
            let hits = (0..trials)
                .filter(|_| {
                    (0..k)
                        .map(|_| (lo.ln() + (hi.ln() - lo.ln()) * rng.unit()).exp())
                        .fold(false, |any, x| any | ((x - printed.value).abs() <= printed.half_unit))
                })
                .count() as f64
                / trials as f64;
            let se = (estimate * (1.0 - estimate) / trials as f64).sqrt();
            assert!((hits - estimate).abs() < 4.5 * se, "k = {k}: simulated {hits}, estimated {estimate}");
        }
    }
}
