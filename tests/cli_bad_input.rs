//! End-to-end: broken design files give exit status 2 and a message that names the file and
//! the field, never a panic (issue 2, Must show e).

mod common;
use common::{run, scratch};

const GOOD: &str = r#"{
  "name": "good",
  "geometry": {"kind": "rectangle", "length": 20.0, "width": 4.0, "thickness": 1.0},
  "mesh": {"nx": 8, "ny": 2, "element": "tri"},
  "material": {"young": 1.0, "poisson": 0.3},
  "actuation": {"strain_parallel": -0.05, "strain_perpendicular": 0.0, "director_deg": 0.0,
                "profile": {"kind": "exponential", "penetration_depth": 0.1}},
  "supports": [{"edge": "x_min", "kind": "clamped"}],
  "loads": [],
  "probes": {"tip": [20.0, 2.0, 0.0]},
  "illumination": {"kind": "uniform", "level": 1.0}
}"#;

/// Replace `from` by `to` in the good design (the edit must apply).
fn edited(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "edit does not apply: {from}");
    GOOD.replacen(from, to, 1)
}

#[test]
fn good_design_checks_and_simulates() {
    let dir = scratch("good");
    let f = dir.join("good.json");
    std::fs::write(&f, GOOD).unwrap();
    let (code, text) = run(&["check", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{text}");
    let out = dir.join("out");
    let (code, text) = run(&[
        "simulate",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(r["status"], "converged");
    assert_eq!(r["command"], "simulate");
    assert_eq!(r["mesh"]["elements"], 32);
    assert_eq!(r["mesh"]["nodes"], 27);
    assert_eq!(r["mesh"]["dofs"], 162);
    // the lit strip curls up toward the lit face
    assert!(r["probes"]["tip"]["displacement"][2].as_f64().unwrap() > 1.0);
    for f in ["deformed.png", "shape.vtu"] {
        assert!(out.join(f).metadata().unwrap().len() > 100, "{f}");
    }
    let png = std::fs::read(out.join("deformed.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 1200);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 900);
}

#[test]
fn broken_designs_exit_2_naming_file_and_field() {
    let dir = scratch("broken");
    std::fs::write(dir.join("short.csv"), "element,x,y,level\n0,1.0,1.0,0.5\n").unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "malformed",
            GOOD.replacen("}", "", 1)
                .replacen("\"mesh\"", "\"mesh\" \"x\"", 1),
            "JSON",
        ),
        (
            "unknown-top",
            edited("\"loads\": []", "\"loads\": [], \"colour\": 3"),
            "colour",
        ),
        (
            "unknown-nested",
            edited("\"poisson\": 0.3", "\"poisson\": 0.3, \"density\": 1"),
            "density",
        ),
        (
            "negative-thickness",
            edited("\"thickness\": 1.0", "\"thickness\": -1.0"),
            "geometry.thickness",
        ),
        (
            "poisson-half",
            edited("\"poisson\": 0.3", "\"poisson\": 0.5"),
            "material.poisson",
        ),
        ("zero-mesh", edited("\"nx\": 8", "\"nx\": 0"), "mesh.nx"),
        (
            "no-supports",
            edited("[{\"edge\": \"x_min\", \"kind\": \"clamped\"}]", "[]"),
            "supports",
        ),
        (
            "free-only",
            edited("\"kind\": \"clamped\"", "\"kind\": \"free\""),
            "supports",
        ),
        (
            "probe-outside",
            edited("[20.0, 2.0, 0.0]", "[40.0, 2.0, 0.0]"),
            "probes.tip",
        ),
        (
            "nan-string",
            edited("\"young\": 1.0", "\"young\": \"NaN\""),
            "material.young",
        ),
        (
            "infinite",
            edited("\"young\": 1.0", "\"young\": 1e400"),
            "young",
        ),
        (
            "negative-young",
            edited("\"young\": 1.0", "\"young\": -2.0"),
            "material.young",
        ),
        (
            "bad-edge",
            edited("\"edge\": \"x_min\"", "\"edge\": \"r_min\""),
            "supports",
        ),
        (
            "level-out-of-range",
            edited("\"level\": 1.0", "\"level\": 2.0"),
            "illumination.level",
        ),
        (
            "optimise-without-objective",
            edited(
                "{\"kind\": \"uniform\", \"level\": 1.0}",
                "{\"kind\": \"optimise\"}",
            ),
            "objective",
        ),
        (
            "bad-profile",
            edited("\"penetration_depth\": 0.1", "\"penetration_depth\": 0.0"),
            "penetration_depth",
        ),
        (
            "bad-pattern-file",
            edited(
                "{\"kind\": \"uniform\", \"level\": 1.0}",
                "{\"kind\": \"file\", \"path\": \"short.csv\"}",
            ),
            "short.csv",
        ),
        (
            "missing-material",
            GOOD.replacen("\"material\": {\"young\": 1.0, \"poisson\": 0.3},", "", 1),
            "material",
        ),
    ];
    assert!(cases.len() >= 15);
    for (tag, text, field) in cases {
        let f = dir.join(format!("{tag}.json"));
        std::fs::write(&f, &text).unwrap();
        let out = dir.join(format!("out-{tag}"));
        let (code, msg) = run(&[
            "simulate",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{tag}: exit {code}: {msg}");
        assert!(
            msg.contains(&format!("{tag}.json")),
            "{tag}: message does not name the file: {msg}"
        );
        assert!(
            msg.contains(field),
            "{tag}: message does not name '{field}': {msg}"
        );
        assert!(!msg.contains("panicked"), "{tag}: {msg}");
        let (code, _) = run(&["check", f.to_str().unwrap()]);
        assert_eq!(code, 2, "{tag}: check exit {code}");
    }
}

#[test]
fn failed_solve_exits_1_and_writes_last_converged_state() {
    let dir = scratch("fail");
    let f = dir.join("stiff.json");
    // one Newton iteration per increment and a large minimum increment: the solve must fail
    let text = edited(
        "\"illumination\": {\"kind\": \"uniform\", \"level\": 1.0}",
        "\"illumination\": {\"kind\": \"uniform\", \"level\": 1.0},\n  \"solver\": {\"load_steps\": 1, \"newton_tolerance\": 1e-12, \"max_newton_iterations\": 1, \"line_search\": false, \"min_step\": 0.5}",
    );
    std::fs::write(&f, text).unwrap();
    let out = dir.join("out");
    let (code, msg) = run(&[
        "simulate",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{msg}");
    assert!(
        msg.contains("did not converge") && msg.contains("last converged load factor"),
        "{msg}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(r["status"], "solve_failed");
    assert!(r["last_load_factor"].as_f64().unwrap() < 1.0);
    assert!(out.join("deformed.png").exists() && out.join("shape.vtu").exists());
}
