//! `lce-design gradcheck` (issue 3, Must show d): adjoint gradients of the position and
//! tip-displacement objectives, through filter and projection (beta 1 and 8), on a flat strip
//! and a wide plate, agree with central differences to 1e-5 on components above 1e-3 of the
//! largest.

use std::process::Command;

fn design(length: f64, width: f64, nx: usize, ny: usize, objective: &str) -> String {
    format!(
        r#"{{
  "name": "gc",
  "geometry": {{"kind": "rectangle", "length": {length}, "width": {width}, "thickness": 1.0}},
  "mesh": {{"nx": {nx}, "ny": {ny}, "element": "tri"}},
  "material": {{"young": 1.0, "poisson": 0.3}},
  "actuation": {{"strain_parallel": -0.05, "strain_perpendicular": 0.0, "director_deg": 0.0,
                "profile": {{"kind": "exponential", "penetration_depth": 0.1}}}},
  "supports": [{{"edge": "x_min", "kind": "clamped"}}],
  "probes": {{"tip": [{length}, {half}, 0.0]}},
  "illumination": {{"kind": "optimise"}},
  "objective": {objective},
  "constraints": {{"illuminated_fraction_max": 0.5}},
  "filter": {{"radius": 2.5, "projection": {{"eta": 0.5, "beta_max": 16.0}}}},
  "optimizer": {{"method": "mma", "max_iterations": 10, "tolerance": 1e-4, "move_limit": 0.2}}
}}"#,
        half = width / 2.0
    )
}

fn gradcheck(text: &str, tag: &str, beta: f64) -> serde_json::Value {
    let dir = std::env::temp_dir().join(format!("lce-gc-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("d.json");
    std::fs::write(&f, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lce-design"))
        .args([
            "gradcheck",
            f.to_str().unwrap(),
            "--samples",
            "6",
            "--beta",
            &beta.to_string(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn adjoint_gradients_match_central_differences() {
    let position = r#"{"kind": "position", "probe": "tip", "target": [14.0, 1.5, 9.0]}"#;
    let tip = r#"{"kind": "tip_displacement", "edge": "x_max", "direction": [0, 0, 1]}"#;
    for (geom, (l, w, nx, ny)) in [("strip", (20.0, 3.0, 16, 2)), ("plate", (12.0, 12.0, 8, 8))] {
        for (name, obj) in [("position", position), ("tip", tip)] {
            for beta in [1.0, 8.0] {
                let r = gradcheck(
                    &design(l, w, nx, ny, obj),
                    &format!("{geom}-{name}-{beta}"),
                    beta,
                );
                let e = r["max_rel_error"].as_f64().unwrap();
                eprintln!("{geom} {name} beta {beta}: max_rel_error {e:e}");
                assert_eq!(r["samples"], 6);
                assert!(e < 1e-5, "{geom} {name} beta {beta}: {e:e}");
            }
        }
    }
}
