//! Regression suite: the outputs of the shipped designs, compared with stored references in
//! `tests/regression/`, so that a restructuring of the code is shown to leave every number
//! as it was.
//!
//! Compared exactly (the files print shortest round-trip floats, so equal text is equal
//! bits):
//! - `history.csv` of designs/pinch.json, tip.json and path.json (every target), every
//!   column but `seconds`;
//! - the `gradcheck` line of pinch.json, tip.json and path.json (seed 7, 6 samples);
//! - the `probes` of result.json for each shipped benchmark under `simulate`.
//!
//! `LCE_REGRESSION_BLESS=1 cargo test --release --test regression` rewrites the references
//! from the current code instead of comparing; do that only for a change meant to move the
//! numbers, and say so in the commit.

mod common;

use std::path::{Path, PathBuf};

use common::{history_without_seconds, result, run_ok, s, shipped, Scratch};

fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/regression")
}

fn bless() -> bool {
    std::env::var_os("LCE_REGRESSION_BLESS").is_some_and(|v| v == "1")
}

/// Compare `got` with the stored reference `name`, or store it when blessing.
fn check(name: &str, got: &str) {
    let path = reference_dir().join(name);
    if bless() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reference {} cannot be read: {e}", path.display()));
    if want != got {
        let first = want
            .lines()
            .zip(got.lines())
            .enumerate()
            .find(|(_, (a, b))| a != b);
        match first {
            Some((i, (a, b))) => {
                panic!(
                    "{name}: line {} differs\n  reference: {a}\n  now:       {b}",
                    i + 1
                )
            }
            None => panic!(
                "{name}: {} lines in the reference, {} now",
                want.lines().count(),
                got.lines().count()
            ),
        }
    }
}

fn optimise_history(stem: &str) {
    let out = Scratch::new(stem);
    run_ok(&[
        "optimise",
        s(&shipped(&format!("{stem}.json"))),
        "--out",
        s(&out),
    ]);
    let single = out.join("history.csv");
    if single.exists() {
        check(
            &format!("{stem}.history.csv"),
            &history_without_seconds(&single),
        );
    }
    let mut k = 1;
    loop {
        let sub = out.join(format!("target-{k:02}")).join("history.csv");
        if !sub.exists() {
            break;
        }
        check(
            &format!("{stem}.target-{k:02}.history.csv"),
            &history_without_seconds(&sub),
        );
        k += 1;
    }
    assert!(
        single.exists() || k > 1,
        "{stem}: no history.csv was written"
    );
}

#[test]
fn pinch_history() {
    optimise_history("pinch");
}

#[test]
fn tip_history() {
    optimise_history("tip");
}

#[test]
fn path_history() {
    optimise_history("path");
}

#[test]
fn gradcheck_lines() {
    let mut lines = String::new();
    for stem in ["pinch", "tip", "path"] {
        let text = run_ok(&[
            "gradcheck",
            s(&shipped(&format!("{stem}.json"))),
            "--samples",
            "6",
            "--seed",
            "7",
        ]);
        let line = text
            .lines()
            .find(|l| l.starts_with('{'))
            .unwrap_or_else(|| panic!("{stem}: no JSON line in {text}"));
        lines.push_str(line);
        lines.push('\n');
    }
    check("gradcheck.jsonl", &lines);
}

#[test]
fn benchmark_probes() {
    let dir = shipped("benchmarks");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    names.sort();
    assert!(!names.is_empty());
    let mut all = serde_json::Map::new();
    for p in names {
        let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
        let out = Scratch::new(&format!("bench-{stem}"));
        run_ok(&["simulate", s(&p), "--out", s(&out)]);
        all.insert(stem, result(&out)["probes"].clone());
    }
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(all)).unwrap() + "\n";
    check("benchmark-probes.json", &text);
}
