//! Helpers shared by the end-to-end tests of the `lce-design` binary.

// each test file is its own crate and uses a part of these
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run the binary with `args`.
pub fn lce(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lce-design"))
        .args(args)
        .output()
        .unwrap()
}

/// Run the binary; its exit code (-1 if killed) and its standard output followed by its
/// standard error.
pub fn run(args: &[&str]) -> (i32, String) {
    let out = lce(args);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.code().unwrap_or(-1), text)
}

/// Run the binary, asserting that it succeeds; its standard output and error.
pub fn run_ok(args: &[&str]) -> String {
    let (code, text) = run(args);
    assert_eq!(code, 0, "lce-design {}: {text}", args.join(" "));
    text
}

/// A fresh, empty folder in the temporary directory, unique to this test process and tag.
pub fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lce-test-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A JSON file, parsed.
pub fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The objective column (the second) of a run's history.csv, one value per iteration row.
pub fn history_objectives(p: &Path) -> Vec<f64> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect()
}
