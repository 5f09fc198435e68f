//! Checkpoint and resume: an optimisation stopped at iteration k and resumed ends with the
//! same design as an uninterrupted run: same iterations, same history, same result to 1e-12
//! (here: bitwise); also with the non-discreteness bound's second MMA constraint, and from a
//! checkpoint without checksum.

mod common;
use common::{json, pattern_levels, result, run_ok, s, Design, Scratch};

use std::path::{Path, PathBuf};

/// The 30 × 4 strip whose tip is to reach (24, 2, 14) with at most half of it lit, run to 45
/// iterations (the tolerance is too small to stop it earlier).
fn design() -> Design {
    Design::cantilever("resume", [30.0, 4.0], [30, 2], -0.1)
        .optimised()
        .position("tip", [24.0, 2.0, 14.0])
        .area_limit(0.5)
        .filter(1.2)
        .projection(0.5, 8.0)
        .mma(45, 1e-9, 0.2)
}

/// `design` optimised into `dir/a` uninterrupted and into `dir/b` stopped after `stop_after`
/// iterations (with its checkpoint); the two folders.
fn uninterrupted_and_stopped(dir: &Scratch, design: &Design, stop_after: usize) -> [PathBuf; 2] {
    let f = dir.design("d.json", design);
    let (a, b) = (dir.join("a"), dir.join("b"));
    run_ok(&["optimise", s(&f), "--out", s(&a)]);
    run_ok(&[
        "optimise",
        s(&f),
        "--out",
        s(&b),
        "--stop-after",
        &stop_after.to_string(),
    ]);
    [a, b]
}

#[test]
fn resumed_run_ends_with_the_same_design() {
    assert_resume_matches(&design(), "plain", 17);
}

/// With the non-discreteness bound the optimiser carries two MMA constraints; stopped after
/// the bound has switched on (at the final β) and resumed, the run still ends bitwise as the
/// uninterrupted one: the checkpoint's two constraints fit the design.
#[test]
fn resumed_run_with_the_non_discreteness_bound_ends_with_the_same_design() {
    assert_resume_matches(&design().non_discreteness_limit(0.05), "nd", 36);
}

fn assert_resume_matches(design: &Design, tag: &str, stop_after: usize) {
    let dir = Scratch::new(tag);
    let [a, b] = uninterrupted_and_stopped(&dir, design, stop_after);
    assert_eq!(result(&b)["iterations"], stop_after);
    assert!(b.join("checkpoint.json").exists());
    run_ok(&["optimise", "--resume", s(&b)]);
    let (ra, rb) = (result(&a), result(&b));
    assert_eq!(ra["iterations"], rb["iterations"]);
    let (ja, jb) = (
        ra["objective"].as_f64().unwrap(),
        rb["objective"].as_f64().unwrap(),
    );
    assert!(
        (ja - jb).abs() <= 1e-12 * ja.abs().max(1e-300),
        "{ja} vs {jb}"
    );
    // the designs agree level by level to 1e-12
    let (pa, pb) = (
        pattern_levels(&a.join("pattern.csv")),
        pattern_levels(&b.join("pattern.csv")),
    );
    assert_eq!(pa.len(), pb.len());
    for (x, y) in pa.iter().zip(&pb) {
        assert!((x - y).abs() <= 1e-12, "{x} vs {y}");
    }
    // and the histories (iteration, objective, constraint, change) are the same
    let hist = |d: &Path| -> Vec<String> {
        std::fs::read_to_string(d.join("history.csv"))
            .unwrap()
            .lines()
            .map(|l| l.split(',').take(4).collect::<Vec<_>>().join(","))
            .collect()
    };
    assert_eq!(hist(&a), hist(&b));
}

/// A checkpoint without `checksum` and `path` (the format of single-target runs before path
/// runs could be resumed) is still read, and the resumed run still ends with the
/// uninterrupted run's design.
#[test]
fn checkpoint_without_checksum_is_still_read() {
    let dir = Scratch::new("old");
    let [a, b] = uninterrupted_and_stopped(&dir, &design().set("optimizer.max_iterations", 20), 9);
    let ck = b.join("checkpoint.json");
    let mut v = json(&ck);
    assert!(v.get("path").is_none());
    assert!(v.as_object_mut().unwrap().remove("checksum").is_some());
    std::fs::write(&ck, v.to_string()).unwrap();
    run_ok(&["optimise", "--resume", s(&b)]);
    let read = |d: &Path| std::fs::read_to_string(d.join("pattern.csv")).unwrap();
    assert_eq!(read(&a), read(&b));
}
