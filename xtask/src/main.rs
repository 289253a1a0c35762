//! `cargo xtask`: the users' entry point.
//!
//! * `cargo xtask verify [--check] [--json FILE]` — checks every claim of the
//!   ledger, prints the summary and the discrepancies, regenerates the reports
//!   under `derivations/` and compares the results with the golden snapshots
//!   under `golden/`. Exit 0 when everything matches the golden state (a
//!   discrepancy with the paper is a finding, not a failure); 1 on any drift,
//!   stale report or check that failed to run. `--check` never writes.

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "cargo xtask", about = "railstab: verify Wickens (1965)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check every claim of the paper, regenerate reports, compare with golden snapshots.
    Verify {
        /// Never write: fail if a report is stale or a snapshot drifted (CI).
        #[arg(long)]
        check: bool,
        /// Write the whole result as JSON to FILE.
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
    },
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."))
}

/// The insta snapshot file body (header + contents), as insta writes it.
fn snapshot_body(contents: &str) -> String {
    format!("---\nsource: tests/golden.rs\nexpression: snapshot\n---\n{contents}")
}

/// The contents of an insta snapshot file (after its header).
fn snapshot_contents(text: &str) -> Option<&str> {
    let rest = text.strip_prefix("---\n")?;
    let end = rest.find("\n---\n")?;
    Some(&rest[end + 5..])
}

fn verify(check: bool, json: Option<PathBuf>) -> Result<bool, String> {
    let root = workspace_root();
    let started = std::time::Instant::now();
    let v = ledger::run(&ledger::Inputs::under(&root))?;
    let counts = v.counts();
    println!("Wickens (1965): {} claims checked in {:.2} s", v.results.len(), started.elapsed().as_secs_f64());
    for (verdict, n) in &counts {
        println!("  {verdict:<30} {n}");
    }
    let discrepancies: Vec<_> = v.results.iter().filter(|r| r.verdict == ledger::Verdict::Discrepancy).collect();
    if !discrepancies.is_empty() {
        println!("\nDiscrepancies with the paper (findings):");
        for r in discrepancies {
            println!(
                "  {:<26} printed {:<12} computed {:<12} rel {:<9} {}",
                r.id,
                r.printed.chars().take(12).collect::<String>(),
                r.computed_raw.map_or("-".into(), |x| ledger::sig(x, 6)),
                r.rel_error.map_or("-".into(), |x| ledger::sig(x, 2)),
                r.diagnosis.as_deref().unwrap_or("")
            );
        }
    }
    let mut ok = true;
    for (id, e) in &v.errors {
        eprintln!("error: {id}: {e}");
        ok = false;
    }
    if let Some(path) = json {
        let text = serde_json::to_string_pretty(&v.to_json()).map_err(|e| e.to_string())?;
        std::fs::write(&path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    }
    // Reports and figures: regenerate, or in --check mode compare byte for byte.
    let mut files: Vec<(PathBuf, String)> =
        ledger::report::render(&v).into_iter().map(|(p, c)| (root.join("derivations").join(p), c)).collect();
    for (name, svg) in ledger::paper_figures::all(&v.context)? {
        files.push((root.join("derivations/figures").join(name), svg));
    }
    for (path, contents) in &files {
        let current = std::fs::read_to_string(path).ok();
        if current.as_deref() == Some(contents.as_str()) {
            continue;
        }
        if check {
            eprintln!("stale: {} (run `cargo xtask verify` and commit)", path.display());
            ok = false;
        } else {
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
            }
            std::fs::write(path, contents).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    // Golden snapshots (insta format): verdicts and values, derived expressions.
    let snapshots =
        [("golden__verdicts.snap", v.verdict_snapshot()), ("golden__expressions.snap", v.expression_snapshot())];
    for (name, contents) in snapshots {
        let path = root.join("golden").join(name);
        let stored = std::fs::read_to_string(&path).ok();
        if stored.as_deref().and_then(snapshot_contents).map(str::trim_end) == Some(contents.trim_end()) {
            continue;
        }
        ok = false;
        eprintln!("drift from golden: {}", path.display());
        if !check {
            let pending = path.with_extension("snap.new");
            std::fs::write(&pending, snapshot_body(&contents)).map_err(|e| e.to_string())?;
            eprintln!("  new snapshot written to {}; review with `cargo insta review`", pending.display());
        }
    }
    Ok(ok)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Verify { check, json } => verify(check, json),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
