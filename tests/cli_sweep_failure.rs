//! A `sweep` whose point does not converge (docs/design-files.md, "Output (`sweep`)"): exit
//! status 1, the message naming the field, its value and the last converged load factor,
//! and sweep.csv holding exactly the points before it.

mod common;
use common::{run, s, Design, Scratch};
use serde_json::json;

#[test]
fn a_failed_point_exits_1_with_the_points_before_it_written() {
    let dir = Scratch::new("sweep-failure");
    // one load step, two Newton iterations and no increment below one half: a contraction
    // of 0.1 % converges, one of 1 % cannot
    let design = Design::cantilever("sweep-failure", [10.0, 2.0], [10, 2], -0.1)
        .set("geometry.thickness", 0.2)
        .set(
            "actuation.profile",
            json!({"kind": "exponential", "penetration_depth": 0.05}),
        )
        .uniform_light(1.0)
        .set(
            "solver",
            json!({"load_steps": 1, "max_newton_iterations": 2, "min_step": 0.5,
                   "newton_tolerance": 1e-10}),
        );
    let file = dir.design("fail.json", &design);
    let out = dir.join("sweep");
    let (code, text) = run(&[
        "sweep",
        s(&file),
        "--field",
        "actuation.strain_parallel",
        "--values=-0.001,-0.01,-0.5",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    for needle in [
        "fail.json",
        "actuation.strain_parallel = -0.01 did not converge",
        "the last converged load factor is 0.000000",
        "the 1 points before it are written",
    ] {
        assert!(text.contains(needle), "no '{needle}' in {text}");
    }
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(rows[0].starts_with("value,tip_x,"), "{csv}");
    assert!(rows[1].starts_with("-0.001,"), "{csv}");
}
