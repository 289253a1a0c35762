//! Fuzzing the two readers of untrusted text: the expression parser (the ledger's printed
//! formulas) and the vehicle-file reader.
//!
//! No nightly toolchain (and so no cargo-fuzz) can be had on the project's machines, so this is
//! a seeded, structure-aware harness: inputs are generated from the grammar and from mutations
//! of real inputs (token splices, deletions, duplications, extreme numbers, deep nesting, random
//! bytes). Each input must give `Ok` or an error — never a panic — within a time bound.
//!
//! * `cargo test -p railstab-tests --test fuzz` replays the kept corpus (`tests/fuzz-corpus/`):
//!   inputs that once crashed, hung or found a new kind of error, now regression tests.
//! * `FUZZ_SECONDS=600 cargo test -p railstab-tests --test fuzz -- --ignored` fuzzes for that
//!   long (default 20 s per target; `FUZZ_SEED` picks the seed) and writes each input that
//!   panics or is slow to `target/fuzz-findings/` for adding to the corpus.

use railstab_tests::Rng;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The longest one input may take before it counts as a hang.
const SLOW: Duration = Duration::from_secs(2);

fn corpus(kind: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz-corpus").join(kind);
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(&dir).expect("corpus folder").map(|e| e.expect("entry").path()).collect();
    files.sort();
    files.into_iter().map(|p| (p.clone(), std::fs::read(&p).expect("corpus file"))).collect()
}

fn parse_expression(bytes: &[u8]) -> bool {
    algebra::parse(&String::from_utf8_lossy(bytes)).is_ok()
}

/// The reader `analyze` uses: any kind of vehicle, nested (`[primary]`, `[body]`, …) or flat (the
/// paper's models, which it hands to `VehicleSpec::from_toml_str`).
fn read_vehicle(bytes: &[u8]) -> bool {
    raildyn::Vehicle::from_toml_str(&String::from_utf8_lossy(bytes), "fuzz.toml").is_ok()
}

/// Runs `target` on `input`: `Err` with a description when it panics or is slow.
fn run(target: fn(&[u8]) -> bool, input: &[u8]) -> Result<bool, String> {
    let started = Instant::now();
    let outcome = catch_unwind(AssertUnwindSafe(|| target(input)));
    let elapsed = started.elapsed();
    match outcome {
        Err(_) => Err("panicked".into()),
        Ok(_) if elapsed > SLOW => Err(format!("took {elapsed:?}")),
        Ok(ok) => Ok(ok),
    }
}

#[test]
fn the_expression_corpus_replays_without_a_panic_or_a_hang() {
    let inputs = corpus("expressions");
    assert!(inputs.len() >= 10, "the corpus is missing");
    for (path, bytes) in inputs {
        run(parse_expression, &bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

#[test]
fn the_vehicle_corpus_replays_without_a_panic_or_a_hang() {
    let inputs = corpus("vehicles");
    assert!(inputs.len() >= 10, "the corpus is missing");
    for (path, bytes) in inputs {
        run(read_vehicle, &bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

const EXPRESSION_TOKENS: &[&str] = &[
    "x",
    "mu",
    "alpha",
    "q1d",
    "phi2",
    "v",
    "w",
    "_",
    "a1b2",
    "(",
    ")",
    "+",
    "-",
    "*",
    "/",
    "^",
    "^-",
    "^(",
    "0",
    "1",
    "2",
    "16.7",
    "3.0e6",
    "1e4096",
    "1e-4096",
    "1e99999",
    ".5",
    "5.",
    "1.2.3",
    "e",
    "E",
    " ",
    "\t",
    "\n",
    "$",
    "é",
    "∞",
    "\u{0}",
    "999999999999999999999999",
    "^1000",
    "^-1000",
    "^2147483648",
];

/// An expression built from tokens, with bursts of nesting and repetition.
fn random_expression(rng: &mut Rng) -> String {
    let mut out = String::new();
    let length = 1 + rng.below(60) as usize;
    for _ in 0..length {
        match rng.below(20) {
            0 => out.push_str(&"(".repeat(rng.below(400) as usize)),
            1 => out.push_str(&"-".repeat(rng.below(400) as usize)),
            2 => {
                let terms: Vec<String> = (0..2 + rng.below(12)).map(|i| format!("x{i}")).collect();
                out.push_str(&format!("({})^{}", terms.join("+"), rng.below(60)));
            }
            _ => out.push_str(EXPRESSION_TOKENS[rng.below(EXPRESSION_TOKENS.len() as u64) as usize]),
        }
    }
    out
}

/// A mutation of `seed`: splice, delete, duplicate or overwrite a span, or insert random bytes.
fn mutate(rng: &mut Rng, seed: &[u8], extra: &[&str]) -> Vec<u8> {
    let mut bytes = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = bytes.len().max(1) as u64;
        let (a, b) = {
            let a = rng.below(n) as usize;
            (a.min(bytes.len()), (a + rng.below(40) as usize).min(bytes.len()))
        };
        match rng.below(5) {
            0 => {
                bytes.drain(a..b);
            }
            1 => {
                let span = bytes[a..b].to_vec();
                for _ in 0..rng.below(50) {
                    bytes.splice(a..a, span.iter().copied());
                }
            }
            2 => {
                let token = extra[rng.below(extra.len() as u64) as usize];
                bytes.splice(a..b, token.bytes());
            }
            3 => {
                let random: Vec<u8> = (0..rng.below(16)).map(|_| rng.below(256) as u8).collect();
                bytes.splice(a..a, random);
            }
            _ => {
                let at = rng.below(n) as usize % (bytes.len() + 1);
                bytes.splice(at..at, b"\n".iter().copied());
            }
        }
    }
    bytes
}

const VEHICLE_TOKENS: &[&str] = &[
    " = ",
    "=",
    "\"inf\"",
    "\"-inf\"",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "5e-324",
    "0",
    "-0.0",
    "1",
    "\"si\"",
    "\"imperial\"",
    "\"wheelset\"",
    "\"bogie\"",
    "\"flexible_bogie\"",
    "\"bogie_vehicle\"",
    "[primary]",
    "[body]",
    "[",
    "]",
    "[[x]]",
    "[wheel_rail]",
    "{",
    "}",
    "\"",
    "'",
    "#",
    "\n",
    "true",
    "1979-05-27",
    "[1, 2]",
    "k_lateral",
    "tread_radius",
    "model",
    "units",
    "axle_load",
    "\"R'\"",
    "K_Lateral",
    "a.b.c",
    "\\u0000",
];

fn fuzz_for(kind: &str, target: fn(&[u8]) -> bool, mut make: impl FnMut(&mut Rng) -> Vec<u8>) {
    let seconds: u64 = std::env::var("FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(20);
    let seed: u64 = std::env::var("FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1965);
    let mut rng = Rng(seed);
    let findings = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fuzz-findings").join(kind);
    let deadline = Instant::now() + Duration::from_secs(seconds);
    let (mut cases, mut accepted, mut failures) = (0u64, 0u64, Vec::new());
    // A watchdog for hangs: an input still running after 5 × SLOW is written out and ends the run.
    let current = std::sync::Arc::new(std::sync::Mutex::new((Instant::now(), Vec::<u8>::new(), false)));
    {
        let (current, findings, kind) = (current.clone(), findings.clone(), kind.to_owned());
        std::thread::spawn(move || {
            loop {
                std::thread::sleep(Duration::from_millis(200));
                let guard = current.lock().unwrap_or_else(|e| e.into_inner());
                if guard.2 {
                    return;
                }
                if guard.0.elapsed() > SLOW * 5 {
                    std::fs::create_dir_all(&findings).expect("findings folder");
                    let path = findings.join(format!("hang-{seed}"));
                    std::fs::write(&path, &guard.1).expect("finding");
                    eprintln!("{kind}: an input hangs; written to {}", path.display());
                    std::process::exit(1);
                }
            }
        });
    }
    // Panics are caught and counted; keep their messages off the terminal.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    while Instant::now() < deadline {
        let input = make(&mut rng);
        cases += 1;
        *current.lock().unwrap_or_else(|e| e.into_inner()) = (Instant::now(), input.clone(), false);
        match run(target, &input) {
            Ok(ok) => accepted += u64::from(ok),
            Err(e) => {
                std::fs::create_dir_all(&findings).expect("findings folder");
                let path = findings.join(format!("case-{seed}-{cases}"));
                std::fs::write(&path, &input).expect("finding");
                failures.push(format!("{}: {e}", path.display()));
            }
        }
    }
    current.lock().unwrap_or_else(|e| e.into_inner()).2 = true;
    std::panic::set_hook(hook);
    println!("{kind}: {cases} inputs in {seconds} s (seed {seed}), {accepted} accepted, {} failures", failures.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
#[ignore = "long-running fuzzer: FUZZ_SECONDS=600 cargo test -p railstab-tests --test fuzz -- --ignored"]
fn fuzz_the_expression_parser() {
    let seeds: Vec<Vec<u8>> = corpus("expressions").into_iter().map(|(_, b)| b).collect();
    fuzz_for("expressions", parse_expression, |rng| {
        if rng.below(2) == 0 {
            random_expression(rng).into_bytes()
        } else {
            let seed = &seeds[rng.below(seeds.len() as u64) as usize];
            mutate(rng, seed, EXPRESSION_TOKENS)
        }
    });
}

#[test]
#[ignore = "long-running fuzzer: FUZZ_SECONDS=600 cargo test -p railstab-tests --test fuzz -- --ignored"]
fn fuzz_the_vehicle_file_reader() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut seeds: Vec<Vec<u8>> = corpus("vehicles").into_iter().map(|(_, b)| b).collect();
    for file in std::fs::read_dir(root.join("vehicles")).expect("vehicles") {
        let path = file.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            seeds.push(std::fs::read(path).expect("vehicle"));
        }
    }
    fuzz_for("vehicles", read_vehicle, |rng| {
        let seed = &seeds[rng.below(seeds.len() as u64) as usize];
        mutate(rng, seed, VEHICLE_TOKENS)
    });
}
