//! The verification of Wickens (1965): the claims ledger, the checks, the
//! verdicts with their diagnoses, the derivation reports and the paper's figures
//! (drawn with the `charts` crate).
//!
//! It owns everything that knows what the paper printed, and nothing else: the printed
//! statements live only in `derivations/claims.toml` (the "printed" side of every comparison)
//! and the vehicle files (the paper's input data); the computed side always comes from the
//! physics below (`raildyn`, `contact`, `numeric`). A claim's tolerance comes from its printed
//! precision ("94.9" claims ±0.05).
//!
//! [`run`] reads `derivations/claims.toml`, derives the models, builds the
//! example parameter sets from `vehicles/`, checks every claim and returns a
//! [`Verification`]; [`report`] turns it into the checked-in Markdown reports.

pub mod check;
pub mod claims;
pub mod derived;
pub mod paper_figures;
pub mod quantities;
pub mod report;
pub mod verdict;

pub use check::Context;
pub use claims::{Claim, ClaimKind, Ledger};
pub use verdict::{ClaimResult, Verdict, sig};

use algebra::SymbolTable;
use raildyn::vehicle::VehicleSpec;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The golden test's source file as insta records it in the snapshot headers (`source:`): the
/// path cargo passes to rustc for the test target `path = "../golden/golden.rs"` of the tests
/// package, not normalised. It lives in `golden/` so that cargo-insta searches that folder.
pub const GOLDEN_SOURCE: &str = "tests/../golden/golden.rs";

/// Where the inputs live, relative to the workspace root.
pub struct Inputs {
    /// The claims ledger.
    pub ledger: PathBuf,
    /// The paper's wheelset.
    pub wheelset: PathBuf,
    /// The paper's bogie.
    pub bogie: PathBuf,
}

impl Inputs {
    /// The default inputs under `root`.
    pub fn under(root: &Path) -> Inputs {
        Inputs {
            ledger: root.join("derivations/claims.toml"),
            wheelset: root.join("vehicles/wickens-wheelset.toml"),
            bogie: root.join("vehicles/wickens-bogie.toml"),
        }
    }
}

/// What produced a verification, for citing its reports: the railstab version and the SHA-256 of
/// every input file. Everything here is determined by the checked-out tree, so reports that carry
/// it stay byte-for-byte reproducible and `cargo xtask verify --check` stays stable across commits;
/// the git commit (which a report cannot contain without changing it) is added to the JSON only.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Provenance {
    /// The railstab version (the workspace version).
    pub railstab_version: &'static str,
    /// SHA-256 (hex) of `derivations/claims.toml`.
    pub ledger_sha256: String,
    /// SHA-256 (hex) of the wheelset vehicle file.
    pub wheelset_sha256: String,
    /// SHA-256 (hex) of the bogie vehicle file.
    pub bogie_sha256: String,
}

/// SHA-256 of a file, in lower-case hex.
fn sha256_of(path: &Path) -> Result<String, String> {
    use sha2::Digest;
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    Ok(sha2::Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect())
}

impl Provenance {
    /// The provenance of a run on `inputs`.
    pub fn of(inputs: &Inputs) -> Result<Provenance, String> {
        Ok(Provenance {
            railstab_version: env!("CARGO_PKG_VERSION"),
            ledger_sha256: sha256_of(&inputs.ledger)?,
            wheelset_sha256: sha256_of(&inputs.wheelset)?,
            bogie_sha256: sha256_of(&inputs.bogie)?,
        })
    }

    /// One line for the reports.
    pub fn line(&self) -> String {
        format!(
            "railstab {} · ledger `claims.toml` SHA-256 `{}` · vehicles SHA-256 `{}` (wheelset), `{}` (bogie)",
            self.railstab_version, self.ledger_sha256, self.wheelset_sha256, self.bogie_sha256
        )
    }
}

/// The result of a verification run.
pub struct Verification {
    /// What produced it.
    pub provenance: Provenance,
    /// The ledger as read.
    pub ledger: Ledger,
    /// The context (models, examples).
    pub context: Context,
    /// One result per claim, in ledger order.
    pub results: Vec<ClaimResult>,
    /// Claims whose check failed to run (ID, error): these make the run fail.
    pub errors: Vec<(String, String)>,
}

/// The symbol table used by the reports.
pub fn symbol_table() -> SymbolTable {
    let mut t = SymbolTable::new();
    t.insert("eps2b", "\\bar{\\varepsilon}_{2}")
        .insert("eps2bb", "\\bar{\\bar{\\varepsilon}}_{2}")
        .insert("eps1s", "\\varepsilon_{1}^{*}")
        .insert("eps2s", "\\varepsilon_{2}^{*}")
        .insert("jbar", "\\bar{j}")
        .insert("mubar", "\\bar{\\mu}")
        .insert("R_p", "R'")
        .insert("f_p", "f'")
        .insert("N_p", "N'")
        .insert("w", "\\tfrac{1}{v}")
        .insert("nu", "\\nu")
        .insert("Mb", "\\gamma m")
        .insert("Ib", "\\bar{j} m l^{2}")
        .insert("b", "\\beta l");
    t
}

/// Runs every check.
pub fn run(inputs: &Inputs) -> Result<Verification, String> {
    let provenance = Provenance::of(inputs)?;
    let ledger = claims::load(&inputs.ledger)?;
    let symbolic = derived::Symbolic::derive().map_err(|e| format!("deriving the models: {e}"))?;
    let read = |p: &Path| VehicleSpec::from_file(p).map_err(|e| e.to_string());
    let (ws_spec, bg_spec) = (read(&inputs.wheelset)?, read(&inputs.bogie)?);
    let empty = BTreeMap::new();
    let printed = |k: &str| ledger.intermediates.get(k).map_or(&empty, |i| &i.values);
    let wheelset = quantities::example(&symbolic, "wheelset", &ws_spec, printed("wheelset"))?;
    let bogie = quantities::example(&symbolic, "bogie", &bg_spec, printed("bogie"))?;
    let context = Context { symbolic, wheelset, bogie, symbols: symbol_table(), claims: ledger.claims.clone() };
    let mut results = Vec::new();
    let mut errors = Vec::new();
    for claim in &ledger.claims {
        match check::check(&context, claim) {
            Ok(mut r) => {
                if claim.line > 0 {
                    let (first, last) = ledger.paper.page_bounds(claim.line);
                    let pages = if first == last { format!("p. {first}") } else { format!("pp. {first}–{last}") };
                    r.locator = Some(format!("OCR line {}, journal {pages}", claim.line));
                }
                r.assumptions = ledger
                    .assumptions
                    .iter()
                    .filter(|a| {
                        a.applies == "all"
                            || (a.applies == "large-creep" && !claim.large.is_empty())
                            || claim.rests_on.contains(&a.id)
                    })
                    .map(|a| a.id.clone())
                    .collect();
                results.push(r)
            }
            Err(e) => errors.push((claim.id.clone(), e)),
        }
    }
    Ok(Verification { provenance, ledger, context, results, errors })
}

impl Verification {
    /// Number of claims per verdict.
    pub fn counts(&self) -> BTreeMap<Verdict, usize> {
        let mut c = BTreeMap::new();
        for r in &self.results {
            *c.entry(r.verdict).or_insert(0) += 1;
        }
        c
    }

    /// The whole result as JSON (`{"paper": …, "claims": […]}`).
    pub fn to_json(&self) -> serde_json::Value {
        let claims: Vec<serde_json::Value> = self
            .results
            .iter()
            .map(|r| {
                serde_json::json!({
                    "id": r.id,
                    "source": r.source,
                    "locator": r.locator,
                    "ocr": r.ocr,
                    "kind": r.kind,
                    "printed": r.printed,
                    "unit": r.unit,
                    "computed_raw": r.computed_raw.filter(|x| x.is_finite()),
                    "computed_intermediates": r.computed_intermediates.filter(|x| x.is_finite()),
                    "rel_error": r.rel_error.filter(|x| x.is_finite()),
                    "verdict": r.verdict.name(),
                    "diagnosis": r.diagnosis,
                    "grade": r.grade(),
                    "follows": r.follows,
                })
            })
            .collect();
        let p = &self.ledger.paper;
        serde_json::json!({
            "paper": { "title": p.title, "author": p.author, "year": p.year, "journal": p.journal },
            "provenance": self.provenance,
            "claims": claims,
        })
    }

    /// The golden snapshot files exactly as insta writes them: `(file name in golden/, whole file)`.
    /// `cargo xtask verify --check` compares these byte for byte (an edited header or added
    /// whitespace is drift); the golden test checks that insta's files are exactly these.
    pub fn golden_files(&self) -> Vec<(&'static str, String)> {
        [("golden__verdicts.snap", self.verdict_snapshot()), ("golden__expressions.snap", self.expression_snapshot())]
            .into_iter()
            .map(|(name, contents)| (name, format!("---\nsource: {GOLDEN_SOURCE}\n---\n{}\n", contents.trim_end())))
            .collect()
    }

    /// The golden snapshot of the verdicts and values (stable text, fixed significant digits).
    pub fn verdict_snapshot(&self) -> String {
        let mut out = String::new();
        for r in &self.results {
            // Rounding noise must not reach the snapshot: tiny values print as bounds.
            let num =
                |x: Option<f64>| x.map_or("-".to_owned(), |v| if v.abs() < 1e-9 { "≈0".to_owned() } else { sig(v, 6) });
            let line = format!(
                "{} | {} | printed {} | raw {} | intermediates {} | rel {} | {}",
                r.id,
                r.verdict,
                r.printed,
                num(r.computed_raw),
                num(r.computed_intermediates),
                r.rel_error.map_or("-".to_owned(), |v| if v < 1e-12 { "<1e-12".to_owned() } else { sig(v, 2) }),
                r.diagnosis.as_deref().unwrap_or("")
            );
            // No trailing whitespace: editors strip it, and the snapshot must survive that.
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }

    /// The golden snapshot of the derived expressions (plain text).
    pub fn expression_snapshot(&self) -> String {
        let mut out = String::new();
        for name in self.context.symbolic.names() {
            if let Some(d) = self.context.symbolic.get(name) {
                let text = match d {
                    derived::Derived::Scalar(e) => e.to_string(),
                    derived::Derived::Matrix(m) => m.to_string().trim_end().replace('\n', "; "),
                };
                out.push_str(format!("{name} = {text}").trim_end());
                out.push('\n');
            }
        }
        out
    }
}
