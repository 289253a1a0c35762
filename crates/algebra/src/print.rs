//! Printing: plain text (read back by [`crate::parse`]) and LaTeX.
//!
//! Terms are printed in an order that depends only on the variable names
//! (total degree first, then names), never on the order variables were first
//! used, so the same polynomial prints identically in every run.

use crate::poly::Poly;
use crate::ratfunc::RatFunc;
use crate::rational::Rational;
use crate::var::Var;
use std::collections::BTreeMap;

/// Writes the terms of `p` in display order, signs between them; each term's
/// coefficient magnitude and factors are formatted by the callers' notation.
fn render_terms(
    p: &Poly,
    coefficient: impl Fn(&Rational) -> String,
    factor: impl Fn(Var, u32) -> String,
    product: &str,
) -> String {
    if p.is_zero() {
        return "0".into();
    }
    let mut out = String::new();
    for (i, (factors, c)) in p.terms_for_display().into_iter().enumerate() {
        out.push_str(match (i, c.signum() < 0) {
            (0, true) => "-",
            (0, false) => "",
            (_, true) => " - ",
            (_, false) => " + ",
        });
        let magnitude = c.abs();
        let mut parts: Vec<String> = Vec::new();
        if !magnitude.is_one() || factors.is_empty() {
            parts.push(coefficient(&magnitude));
        }
        parts.extend(factors.into_iter().map(|(v, e)| factor(v, e)));
        out.push_str(&parts.join(product));
    }
    out
}

/// Plain-text form of a polynomial, e.g. `j*s^4 + mu*w*s^3 - 2*mu_p`.
pub fn poly_to_text(p: &Poly) -> String {
    render_terms(
        p,
        Rational::to_string,
        |v, e| if e == 1 { v.name().to_owned() } else { format!("{}^{e}", v.name()) },
        "*",
    )
}

fn needs_parens(p: &Poly) -> bool {
    p.len() > 1 || p.terms().first().is_some_and(|t| t.1.signum() < 0 || !t.1.is_integer())
}

/// Plain-text form of a rational function, e.g. `2*f*l/(V0^2*m)`.
pub fn ratfunc_to_text(r: &RatFunc) -> String {
    if let Some(p) = r.as_poly() {
        return poly_to_text(p);
    }
    let numerator =
        if needs_parens(r.numer()) { format!("({})", poly_to_text(r.numer())) } else { poly_to_text(r.numer()) };
    let factors: Vec<String> = r
        .denom_factors()
        .iter()
        .map(|(f, e)| {
            let base = if f.len() > 1 { format!("({})", poly_to_text(f)) } else { poly_to_text(f) };
            if *e == 1 { base } else { format!("{base}^{e}") }
        })
        .collect();
    if let [(_, 1)] = r.denom_factors() {
        format!("{numerator}/{}", factors[0])
    } else {
        format!("{numerator}/({})", factors.join("*"))
    }
}

/// How variable names are written in LaTeX.
///
/// Explicit entries win; other names follow a rule: a Greek letter's name
/// becomes the letter (`alpha` → `\alpha`, `eps` → `\varepsilon`), trailing
/// digits become a subscript (`eps1` → `\varepsilon_{1}`), and the suffixes
/// `_p` (prime), `b` (bar), `bb` (double bar), `d` and `dd` (time derivatives,
/// after digits), `s` (star, after digits) and `bar` decorate the symbol (`mu_p` → `\mu'`, `eps2bb` → `\bar{\bar{\varepsilon}}_{2}`).
#[derive(Clone, Debug, Default)]
pub struct SymbolTable {
    entries: BTreeMap<String, String>,
}

const GREEK: &[(&str, &str)] = &[
    ("alpha", "\\alpha"),
    ("beta", "\\beta"),
    ("gamma", "\\gamma"),
    ("delta", "\\delta"),
    ("eps", "\\varepsilon"),
    ("epsilon", "\\varepsilon"),
    ("zeta", "\\zeta"),
    ("eta", "\\eta"),
    ("theta", "\\theta"),
    ("lambda", "\\lambda"),
    ("mu", "\\mu"),
    ("nu", "\\nu"),
    ("xi", "\\xi"),
    ("pi", "\\pi"),
    ("rho", "\\rho"),
    ("sigma", "\\sigma"),
    ("tau", "\\tau"),
    ("phi", "\\phi"),
    ("chi", "\\chi"),
    ("psi", "\\psi"),
    ("omega", "\\omega"),
    ("Omega", "\\Omega"),
    ("Phi", "\\Phi"),
    ("Delta", "\\Delta"),
];

impl SymbolTable {
    /// A table with no explicit entries (the naming rule only).
    pub fn new() -> SymbolTable {
        SymbolTable::default()
    }

    /// Adds an explicit entry.
    pub fn insert(&mut self, name: &str, latex: &str) -> &mut SymbolTable {
        self.entries.insert(name.to_owned(), latex.to_owned());
        self
    }

    /// The LaTeX for `name`.
    pub fn latex(&self, name: &str) -> String {
        if let Some(l) = self.entries.get(name) {
            return l.clone();
        }
        let (stem, prime) = match name.strip_suffix("_p") {
            Some(s) => (s, true),
            None => (name, false),
        };
        let split = stem.find(|c: char| c.is_ascii_digit());
        let (base, digits, decoration) = match split {
            Some(i) => {
                let rest = &stem[i..];
                let d_end = rest.find(|c: char| !c.is_ascii_digit()).unwrap_or(rest.len());
                (&stem[..i], &rest[..d_end], &rest[d_end..])
            }
            None => match stem.strip_suffix("bar") {
                Some(b) if !b.is_empty() => (b, "", "b"),
                _ => (stem, "", ""),
            },
        };
        let letter = GREEK.iter().find(|(n, _)| *n == base).map(|(_, l)| (*l).to_owned()).unwrap_or_else(|| {
            if base.chars().count() == 1 {
                base.to_owned()
            } else {
                format!("\\mathrm{{{}}}", base.replace('_', "\\_"))
            }
        });
        let mut symbol = match decoration {
            "b" => format!("\\bar{{{letter}}}"),
            "bb" => format!("\\bar{{\\bar{{{letter}}}}}"),
            "d" => format!("\\dot{{{letter}}}"),
            "dd" => format!("\\ddot{{{letter}}}"),
            _ => letter,
        };
        if prime {
            symbol.push('\'');
        }
        if !digits.is_empty() {
            symbol = format!("{symbol}_{{{digits}}}");
        }
        if decoration == "s" {
            symbol = format!("{symbol}^{{*}}");
        }
        symbol
    }

    fn var(&self, v: Var) -> String {
        self.latex(v.name())
    }

    /// LaTeX for a polynomial.
    pub fn poly(&self, p: &Poly) -> String {
        render_terms(
            p,
            rational_latex,
            |v, e| {
                let sym = self.var(v);
                if e == 1 { sym } else { format!("{{{sym}}}^{{{e}}}") }
            },
            " ",
        )
    }

    /// LaTeX for a rational function.
    pub fn ratfunc(&self, r: &RatFunc) -> String {
        if let Some(p) = r.as_poly() {
            return self.poly(p);
        }
        let factors: Vec<String> = r
            .denom_factors()
            .iter()
            .map(|(f, e)| {
                let base = if f.len() > 1 { format!("\\left({}\\right)", self.poly(f)) } else { self.poly(f) };
                if *e == 1 { base } else { format!("{{{base}}}^{{{e}}}") }
            })
            .collect();
        format!("\\frac{{{}}}{{{}}}", self.poly(r.numer()), factors.join(" "))
    }
}

fn rational_latex(c: &Rational) -> String {
    if c.is_integer() { c.to_string() } else { format!("\\frac{{{}}}{{{}}}", c.numer(), c.denom()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn naming_rule() {
        let t = SymbolTable::new();
        assert_eq!(t.latex("mu_p"), "\\mu'");
        assert_eq!(t.latex("eps2bb"), "\\bar{\\bar{\\varepsilon}}_{2}");
        assert_eq!(t.latex("eps2b"), "\\bar{\\varepsilon}_{2}");
        assert_eq!(t.latex("alpha"), "\\alpha");
        assert_eq!(t.latex("eps1s"), "\\varepsilon_{1}^{*}");
        assert_eq!(t.latex("mubar"), "\\bar{\\mu}");
        assert_eq!(t.latex("j"), "j");
        assert_eq!(t.latex("V0"), "V_{0}");
        assert_eq!(t.latex("q1d"), "\\dot{q}_{1}");
        assert_eq!(t.latex("phi2dd"), "\\ddot{\\phi}_{2}");
        assert_eq!(t.latex("d1"), "d_{1}");
    }
}
