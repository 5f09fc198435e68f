//! The design file's `solver` settings reach the Newton solver and change the work, not the
//! answer (docs/theory.md §6):
//! - `secant_steps`: the curling strip of `designs/strip-arc.json` solves to the same tip with
//!   and without the secant-accelerated chord steps, with fewer Newton iterations with them,
//!   and `result.json` counts the steps;
//! - `coarse_start`: `designs/pinch.json` under uniform light solves to the same tip from the
//!   coarse-mesh equilibrium (30 × 5 cells) as by load stepping, in one increment of a few
//!   Newton iterations, and `result.json` counts the coarse ones.

mod common;

use common::{json, run_ok, s, scratch};

fn simulate(design: &serde_json::Value, tag: &str) -> serde_json::Value {
    let dir = scratch(tag);
    let file = dir.join("design.json");
    std::fs::write(&file, design.to_string()).unwrap();
    let out = dir.join("out");
    run_ok(&["simulate", s(&file), "--out", s(&out)]);
    json(&out.join("result.json"))
}

fn tip(r: &serde_json::Value) -> Vec<f64> {
    r["probes"]["tip"]["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn secant_steps_from_the_design_file_change_the_work_not_the_answer() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let base: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{root}/designs/strip-arc.json")).unwrap(),
    )
    .unwrap();
    let mut plain = base.clone();
    plain["solver"]["secant_steps"] = serde_json::json!(0);
    let with = simulate(&base, "secant-on");
    let without = simulate(&plain, "secant-off");
    for r in [&with, &without] {
        assert_eq!(r["status"], "converged");
    }
    let (a, b) = (tip(&with), tip(&without));
    let d = distance(&a, &b);
    // both meet the default tolerance of 1e-8 (the strip is 60 long)
    assert!(d < 1e-5, "tips {a:?} and {b:?}");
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
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut base: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{root}/designs/pinch.json")).unwrap(),
    )
    .unwrap();
    base["illumination"] = serde_json::json!({"kind": "uniform", "level": 0.5});
    let mut plain = base.clone();
    plain["solver"]["coarse_start"] = serde_json::json!(false);
    let with = simulate(&base, "coarse-on");
    let without = simulate(&plain, "coarse-off");
    for r in [&with, &without] {
        assert_eq!(r["status"], "converged");
    }
    let (a, b) = (tip(&with), tip(&without));
    let d = distance(&a, &b);
    // both meet the default tolerance of 1e-8 (the strip is 60 long)
    assert!(d < 1e-5, "tips {a:?} and {b:?}");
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
