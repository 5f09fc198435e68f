//! The design file's `solver` settings reach the Newton solver and change the work, not the
//! answer (docs/theory.md §6):
//! - `secant_steps`: the curling strip of `designs/strip-arc.json` solves to the same tip with
//!   and without the secant-accelerated chord steps, with fewer Newton iterations with them,
//!   and `result.json` counts the steps;
//! - `coarse_start`: `designs/pinch.json` under uniform light solves to the same tip from the
//!   coarse-mesh equilibrium (30 × 5 cells) as by load stepping, in one increment of a few
//!   Newton iterations, and `result.json` counts the coarse ones.

mod common;
use common::{distance, probe_position, result, run_ok, s, Design, Scratch};

fn simulate(design: &Design, tag: &str) -> serde_json::Value {
    let dir = Scratch::new(tag);
    let file = dir.design("design.json", design);
    let out = dir.join("out");
    run_ok(&["simulate", s(&file), "--out", s(&out)]);
    result(&out)
}

/// Both runs converged, to the same tip within 1e-5: both meet the default tolerance of 1e-8
/// (the strips are 60 long).
fn assert_same_answer(with: &serde_json::Value, without: &serde_json::Value) {
    for r in [with, without] {
        assert_eq!(r["status"], "converged");
    }
    let (a, b) = (probe_position(with, "tip"), probe_position(without, "tip"));
    let d = distance(&a, &b);
    assert!(d < 1e-5, "tips {a:?} and {b:?}");
}

#[test]
fn secant_steps_from_the_design_file_change_the_work_not_the_answer() {
    let base = Design::shipped("strip-arc.json");
    let plain = base.clone().set("solver.secant_steps", 0);
    let with = simulate(&base, "secant-on");
    let without = simulate(&plain, "secant-off");
    assert_same_answer(&with, &without);
    let steps = |r: &serde_json::Value| r["newton"]["secant_steps"].as_u64().unwrap();
    let iterations = |r: &serde_json::Value| r["newton"]["iterations"].as_u64().unwrap();
    eprintln!(
        "with: {} Newton iterations + {} secant steps; without: {} + {}",
        iterations(&with),
        steps(&with),
        iterations(&without),
        steps(&without)
    );
    assert_eq!(steps(&without), 0);
    assert!(steps(&with) > 0);
    assert!(iterations(&with) < iterations(&without));
}

#[test]
fn the_coarse_start_from_the_design_file_changes_the_work_not_the_answer() {
    let base = Design::shipped("pinch.json").uniform_light(0.5);
    let plain = base.clone().set("solver.coarse_start", false);
    let with = simulate(&base, "coarse-on");
    let without = simulate(&plain, "coarse-off");
    assert_same_answer(&with, &without);
    let newton = |r: &serde_json::Value, k: &str| r["newton"][k].as_u64().unwrap();
    eprintln!(
        "coarse start: {} increment, {} Newton iterations + {} coarse; load stepping: {} \
         increments, {} Newton iterations",
        newton(&with, "load_steps"),
        newton(&with, "iterations"),
        newton(&with, "coarse_iterations"),
        newton(&without, "load_steps"),
        newton(&without, "iterations")
    );
    assert_eq!(newton(&with, "load_steps"), 1);
    assert!(newton(&with, "coarse_iterations") > 0);
    assert_eq!(newton(&without, "coarse_iterations"), 0);
    assert!(newton(&with, "iterations") < newton(&without, "iterations"));
}
