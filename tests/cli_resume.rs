//! Checkpoint and resume (issue 4, Must show d): an optimisation stopped at iteration k and
//! resumed ends with the same design as an uninterrupted run: same iterations, same history,
//! same result to 1e-12 (here: bitwise).

mod common;
use common::run_ok;

const DESIGN: &str = r#"{
  "name": "resume",
  "geometry": {"kind": "rectangle", "length": 30.0, "width": 4.0, "thickness": 1.0},
  "mesh": {"nx": 30, "ny": 2, "element": "tri"},
  "material": {"young": 1.0, "poisson": 0.3},
  "actuation": {"strain_parallel": -0.1, "strain_perpendicular": 0.0, "director_deg": 0.0,
                "profile": {"kind": "exponential", "penetration_depth": 0.1}},
  "supports": [{"edge": "x_min", "kind": "clamped"}],
  "probes": {"tip": [30.0, 2.0, 0.0]},
  "illumination": {"kind": "optimise"},
  "objective": {"kind": "position", "probe": "tip", "target": [24.0, 2.0, 14.0]},
  "constraints": {"illuminated_fraction_max": 0.5},
  "filter": {"radius": 1.2, "projection": {"eta": 0.5, "beta_max": 8.0}},
  "optimizer": {"method": "mma", "max_iterations": 45, "tolerance": 1e-9, "move_limit": 0.2}
}"#;

#[test]
fn resumed_run_ends_with_the_same_design() {
    assert_resume_matches(DESIGN, "plain", 17);
}

/// With the non-discreteness bound the optimiser carries two MMA constraints; stopped after
/// the bound has switched on (at the final β) and resumed, the run still ends bitwise as the
/// uninterrupted one (the checkpoint used to be refused as having "2 constraints, the design
/// 1").
#[test]
fn resumed_run_with_the_non_discreteness_bound_ends_with_the_same_design() {
    let design = DESIGN.replace(
        r#""illuminated_fraction_max": 0.5}"#,
        r#""illuminated_fraction_max": 0.5, "non_discreteness_max": 0.05}"#,
    );
    assert!(design.contains("non_discreteness_max"));
    assert_resume_matches(&design, "nd", 36);
}

fn assert_resume_matches(design: &str, tag: &str, stop_after: usize) {
    let dir = std::env::temp_dir().join(format!("lce-resume-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("d.json");
    std::fs::write(&f, design).unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    run_ok(&[
        "optimise",
        f.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
    ]);
    run_ok(&[
        "optimise",
        f.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
        "--stop-after",
        &stop_after.to_string(),
    ]);
    let stopped: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("result.json")).unwrap()).unwrap();
    assert_eq!(stopped["iterations"], stop_after);
    assert!(b.join("checkpoint.json").exists());
    run_ok(&["optimise", "--resume", b.to_str().unwrap()]);
    let read = |d: &std::path::Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    let ra: serde_json::Value = serde_json::from_str(&read(&a, "result.json")).unwrap();
    let rb: serde_json::Value = serde_json::from_str(&read(&b, "result.json")).unwrap();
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
    let levels = |t: String| -> Vec<f64> {
        t.lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
            .collect()
    };
    let (pa, pb) = (
        levels(read(&a, "pattern.csv")),
        levels(read(&b, "pattern.csv")),
    );
    assert_eq!(pa.len(), pb.len());
    for (x, y) in pa.iter().zip(&pb) {
        assert!((x - y).abs() <= 1e-12, "{x} vs {y}");
    }
    // and the histories (iteration, objective, constraint, change) are the same
    let hist = |t: String| -> Vec<String> {
        t.lines()
            .map(|l| l.split(',').take(4).collect::<Vec<_>>().join(","))
            .collect()
    };
    assert_eq!(hist(read(&a, "history.csv")), hist(read(&b, "history.csv")));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A checkpoint in the format written before path runs could be resumed (no `checksum`, no
/// `path`) is still read, and the resumed run still ends with the uninterrupted run's design.
#[test]
fn checkpoint_without_checksum_is_still_read() {
    let dir = std::env::temp_dir().join(format!("lce-resume-old-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("d.json");
    std::fs::write(
        &f,
        DESIGN.replace("\"max_iterations\": 45", "\"max_iterations\": 20"),
    )
    .unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    run_ok(&[
        "optimise",
        f.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
    ]);
    run_ok(&[
        "optimise",
        f.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
        "--stop-after",
        "9",
    ]);
    let ck = b.join("checkpoint.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&ck).unwrap()).unwrap();
    assert!(v.get("path").is_none());
    assert!(v.as_object_mut().unwrap().remove("checksum").is_some());
    std::fs::write(&ck, v.to_string()).unwrap();
    run_ok(&["optimise", "--resume", b.to_str().unwrap()]);
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("pattern.csv")).unwrap();
    assert_eq!(read(&a), read(&b));
    let _ = std::fs::remove_dir_all(&dir);
}
