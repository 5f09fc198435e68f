//! Optimisation through the thermal route (docs/design-files.md, "thermal" and "The
//! optimisation problem"; docs/theory.md §8, §11–12): the light level of each cell →
//! absorbed power → steady temperature → smoothed Q(T) → thermal strain → shell.
//! - `gradcheck` of a small thermal strip, whose constraint is the power budget: the adjoint
//!   through the shell and the heat equation against central differences, to 1e-6 at β = 1
//!   and β = 8;
//! - `optimise` brings the strip's tip to an in-plane target under the budget, and a run
//!   stopped and resumed from its checkpoint ends bitwise as the run without a stop;
//! - bad budgets and thermal sections that cannot be optimised exit with status 2 naming
//!   the field.

mod common;
use common::{
    history_without_seconds, json, probe_position, result, run, run_ok, s, Design, Scratch,
};
use serde_json::json;

/// A strip 20 mm × 4 mm × 0.5 mm clamped and held at ambient at x = 0, lit by 5000 W/m²
/// (absorptance 0.3) where the pattern says, at most 0.05 W absorbed; its tip at the free
/// end's middle is to move 1 mm towards +y (the strip bends in its plane toward its heated
/// side).
fn strip() -> Design {
    Design::strip("thermal-opt-strip", 20.0, 4.0)
        .set("geometry.thickness", 0.5)
        .mesh(10, 4)
        .set("material", json!({"young": 0.75, "poisson": 0.44}))
        .set(
            "thermal",
            json!({
                "length_unit": "mm",
                "director_deg": 0.0,
                "reference_temperature": 293.15,
                "order": {"kind": "transition", "t_ni": 360.15, "t_s": 356.2, "q_ni": 0.14,
                          "smoothing": 0.5},
                "stretch": {"kind": "linear", "slope": 0.987, "offset": 1.014},
                "heat": {"conductivity": 0.238, "film_coefficient": 10.0, "ambient": 293.15,
                         "absorptance": 0.3, "intensity": 5000.0,
                         "fixed": [{"set": "x_min", "temperature": 293.15}]}
            }),
        )
        .clamped("x_min")
        .probe("tip", [20.0, 2.0, 0.0])
        .optimised()
        .position("tip", [19.0, 3.0, 0.0])
        .set("constraints", json!({"absorbed_power_max": 0.05}))
        .filter(3.0)
        .projection(0.5, 8.0)
        .mma(12, 1e-4, 0.2)
        .set(
            "solver",
            json!({"load_steps": 4, "newton_tolerance": 1e-10}),
        )
}

#[test]
fn the_thermal_adjoint_matches_central_differences() {
    let dir = Scratch::new("thermal-opt-gradcheck");
    let file = dir.design("strip.json", &strip());
    for beta in ["1", "8"] {
        let out = run_ok(&["gradcheck", s(&file), "--samples", "8", "--beta", beta]);
        let line: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
        let err = line["max_rel_error"].as_f64().unwrap();
        assert!(err <= 1e-6, "beta {beta}: {line}");
        // the budget's gradient is a_c P'(F ρ) filtered: not zero
        let c = line["components"][0]["constraint_adjoint"]
            .as_f64()
            .unwrap();
        assert!(c > 0.0, "beta {beta}: {line}");
    }
}

#[test]
fn optimise_reaches_the_target_and_resumes_bitwise() {
    let dir = Scratch::new("thermal-opt-run");
    let file = dir.design("strip.json", &strip());
    let (whole, split) = (dir.join("whole"), dir.join("split"));
    run_ok(&["optimise", s(&file), "--out", s(&whole)]);
    let r = result(&whole);
    // the straight strip is 1.41 mm from the target; the optimised one far nearer
    let tip = probe_position(&r, "tip");
    let d = common::distance(&tip, &[19.0, 3.0, 0.0]);
    assert!(d < 0.1, "tip {tip:?} is {d} mm from the target");
    for f in [
        "pattern.csv",
        "result.json",
        "history.csv",
        "checkpoint.json",
    ] {
        assert!(whole.join(f).exists(), "{f}");
    }
    let out = run_ok(&[
        "optimise",
        s(&file),
        "--out",
        s(&split),
        "--stop-after",
        "5",
    ]);
    assert!(split.join("checkpoint.json").exists(), "{out}");
    assert_eq!(
        json(&split.join("checkpoint.json"))["driver"]["iteration"],
        5
    );
    run_ok(&["optimise", "--resume", s(&split)]);
    assert_eq!(
        history_without_seconds(&whole.join("history.csv")),
        history_without_seconds(&split.join("history.csv"))
    );
    let pattern = |d: &std::path::Path| std::fs::read(d.join("pattern.csv")).unwrap();
    assert_eq!(pattern(&whole), pattern(&split));
}

/// `edit` of the strip exits with status 2, its message naming each of `needles`.
fn rejected(tag: &str, edit: impl Fn(Design) -> Design, needles: &[&str]) {
    let dir = Scratch::new(&format!("thermal-opt-bad-{tag}"));
    let file = dir.design("bad.json", &edit(strip()));
    let (code, text) = run(&["optimise", s(&file), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 2, "{tag}: {text}");
    assert!(text.contains("bad.json"), "{tag}: {text}");
    for n in needles {
        assert!(text.contains(n), "{tag}: no '{n}' in {text}");
    }
    assert!(!dir.join("out").join("result.json").exists(), "{tag}");
}

#[test]
fn bad_budgets_and_unoptimisable_sections_exit_2_naming_the_field() {
    rejected(
        "zero-budget",
        |d| d.set("constraints.absorbed_power_max", 0.0),
        &["constraints.absorbed_power_max", "must be > 0 W (got 0)"],
    );
    rejected(
        "both-limits",
        |d| d.set("constraints.illuminated_fraction_max", 0.5),
        &["constraints.absorbed_power_max", "not both"],
    );
    rejected(
        "no-limit",
        |d| d.set("constraints", json!({})),
        &["constraints", "absorbed_power_max"],
    );
    rejected(
        "total-power",
        |d| {
            d.remove("thermal.heat.intensity")
                .set("thermal.heat.power", 1.0)
        },
        &["thermal.heat.power", "thermal.heat.intensity"],
    );
    rejected(
        "sharp-order",
        |d| d.remove("thermal.order.smoothing"),
        &["thermal.order.smoothing", "no gradient"],
    );
    rejected(
        "transient",
        |d| {
            d.set("thermal.heat.density", 851.0)
                .set("thermal.heat.specific_heat", 1618.0)
                .set(
                    "thermal.transient",
                    json!({"duration": 10.0, "steps": 10, "outputs": 2}),
                )
        },
        &["thermal.transient", "steady temperature"],
    );
    rejected(
        "path",
        |d| d.path("tip", &[[19.0, 3.0, 0.0]]),
        &[
            "objective.kind",
            "'path' is not offered for a thermal design",
        ],
    );
    // a budget without a thermal section
    let dir = Scratch::new("thermal-opt-bad-light");
    let light = Design::cantilever("light-budget", [20.0, 4.0], [10, 4], -0.1)
        .optimised()
        .position("tip", [19.0, 2.0, 1.0])
        .set("constraints", json!({"absorbed_power_max": 0.05}))
        .filter(3.0)
        .mma(5, 1e-4, 0.2);
    let file = dir.design("bad.json", &light);
    let (code, text) = run(&["optimise", s(&file), "--out", s(&dir.join("out"))]);
    assert_eq!(code, 2, "{text}");
    assert!(text.contains("constraints.absorbed_power_max") && text.contains("thermal design"));
}
