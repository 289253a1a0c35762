//! The layering of ARCHITECTURE.md's invariants, read from each crate's manifest: algebra → numeric →
//! raildyn → ledger | analysis, with charts and sigfig free of workspace crates, and the user's-vehicle
//! analysis independent of the paper's ledger; contact mechanics and profile geometry are leaves that
//! raildyn's vehicle files may use to compute f, f′ and λ (never the other way round).

use std::path::Path;

const WORKSPACE_CRATES: &[&str] =
    &["algebra", "numeric", "raildyn", "ledger", "analysis", "charts", "sigfig", "contact", "profile", "hunting"];

/// The workspace crates a crate's `[dependencies]` name.
fn workspace_dependencies(krate: &str) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates").join(krate).join("Cargo.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let manifest: toml::Table = text.parse().expect("manifest is TOML");
    let deps = manifest.get("dependencies").and_then(|d| d.as_table()).cloned().unwrap_or_default();
    deps.keys().filter(|k| WORKSPACE_CRATES.contains(&k.as_str())).cloned().collect()
}

#[test]
fn crates_depend_only_downwards() {
    let allowed: &[(&str, &[&str])] = &[
        ("algebra", &[]),
        ("sigfig", &[]),
        ("charts", &[]),
        ("numeric", &["algebra"]),
        ("contact", &[]),
        ("profile", &[]),
        ("raildyn", &["algebra", "numeric", "contact", "profile"]),
        ("ledger", &["algebra", "numeric", "raildyn", "contact", "charts", "sigfig"]),
        ("analysis", &["algebra", "numeric", "raildyn", "charts", "sigfig"]),
        ("hunting", &["algebra", "numeric", "raildyn", "profile", "charts", "sigfig"]),
    ];
    for (krate, ok) in allowed {
        for dep in workspace_dependencies(krate) {
            assert!(ok.contains(&dep.as_str()), "{krate} must not depend on {dep} (ARCHITECTURE.md invariants)");
        }
    }
}
