//! `lce-design inverse fit` and `lookup` on a small strip (issue 5): one optimisation per
//! ratio, the fitted coefficients equal a direct least-squares computation on the stored
//! points, R² is reported; bad sweep files and unreachable targets exit 2 before anything is
//! optimised or solved; `--refine` writes its columns and folders.

mod common;
use common::run;

use std::path::Path;

const BASE: &str = r#"{"name": "swsmall", "geometry": {"kind": "rectangle", "length": 30.0, "width": 4.0, "thickness": 1.0},
 "mesh": {"nx": 30, "ny": 2, "element": "tri"}, "material": {"young": 1.0, "poisson": 0.3},
 "actuation": {"strain_parallel": -0.1, "strain_perpendicular": 0.0, "director_deg": 0.0, "profile": {"kind": "exponential", "penetration_depth": 0.1}},
 "supports": [{"edge": "x_min", "kind": "clamped"}], "probes": {"tip": [30.0, 2.0, 0.0]}, "illumination": {"kind": "optimise"},
 "objective": {"kind": "position", "probe": "tip", "target": [24.0, 2.0, 14.0]},
 "constraints": {"illuminated_fraction_max": 0.5}, "filter": {"radius": 1.2, "projection": {"eta": 0.5, "beta_max": 8.0}},
 "optimizer": {"method": "mma", "max_iterations": 60, "tolerance": 1e-5, "move_limit": 0.2}}"#;

/// Least squares by the normal equations (AᵀA) c = Aᵀy with Gaussian elimination: an
/// independent route from the tool's QR.
fn normal_equations(x: &[f64], y: &[f64], degree: usize) -> Vec<f64> {
    let m = degree + 1;
    let mut a = vec![vec![0.0; m + 1]; m];
    for (xi, yi) in x.iter().zip(y) {
        let row: Vec<f64> = (0..m).map(|j| xi.powi((degree - j) as i32)).collect();
        for i in 0..m {
            for j in 0..m {
                a[i][j] += row[i] * row[j];
            }
            a[i][m] += row[i] * yi;
        }
    }
    for c in 0..m {
        let p = (c..m)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        for r in 0..m {
            if r != c {
                let f = a[r][c] / a[c][c];
                let pivot = a[c].clone();
                for (v, p) in a[r].iter_mut().zip(&pivot).skip(c) {
                    *v -= f * p;
                }
            }
        }
    }
    (0..m).map(|i| a[i][m] / a[i][i]).collect()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let f = dir.join(name);
    std::fs::write(&f, text).unwrap();
    f.to_str().unwrap().to_string()
}

#[test]
fn fit_matches_direct_least_squares() {
    let dir = std::env::temp_dir().join(format!("lce-inv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write(&dir, "base.json", BASE);
    let sweep = write(
        &dir,
        "sweep.json",
        r#"{"base": "base.json", "ratios": [0.6, 0.7, 0.8, 0.9, 1.0], "origin": [30.0, 2.0, 0.0], "span": [-6.0, 0.0, 14.0]}"#,
    );
    let out = dir.join("out");
    let (code, msg) = run(&["inverse", "fit", &sweep, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{msg}");
    let curve: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("curve.json")).unwrap()).unwrap();
    let pts = curve["points"].as_array().unwrap();
    assert_eq!(pts.len(), 5);
    let x: Vec<f64> = pts.iter().map(|p| p["ratio"].as_f64().unwrap()).collect();
    let y: Vec<f64> = pts.iter().map(|p| p["center"].as_f64().unwrap()).collect();
    for p in pts {
        assert!(Path::new(p["folder"].as_str().unwrap())
            .join("pattern.png")
            .exists());
    }
    let c: Vec<f64> = curve["coefficients"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let direct = normal_equations(&x, &y, 2);
    for (a, b) in c.iter().zip(&direct) {
        assert!(
            (a - b).abs() <= 1e-8 * (1.0 + b.abs()),
            "{c:?} vs {direct:?}"
        );
    }
    let r2 = curve["r_squared"].as_f64().unwrap();
    eprintln!("coefficients {c:?}, R² {r2}");
    assert!(r2 >= 0.95, "R² {r2}");
    assert!(out.join("curve.png").exists());
}

#[test]
fn bad_sweeps_exit_2() {
    let dir = std::env::temp_dir().join(format!("lce-inv-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write(&dir, "base.json", BASE);
    write(
        &dir,
        "tipbase.json",
        &BASE.replace(
            r#"{"kind": "position", "probe": "tip", "target": [24.0, 2.0, 14.0]}"#,
            r#"{"kind": "tip_displacement", "edge": "x_max", "direction": [0, 0, 1]}"#,
        ),
    );
    for (tag, text, needle) in [
        (
            "few",
            r#"{"base": "base.json", "ratios": [0.6, 0.7], "origin": [0, 0, 0], "span": [1, 0, 0]}"#,
            "ratios",
        ),
        (
            "unknown",
            r#"{"base": "base.json", "ratios": [0.6, 0.7, 0.8], "origin": [0, 0, 0], "span": [1, 0, 0], "colour": 1}"#,
            "colour",
        ),
        (
            "missing",
            r#"{"base": "nope.json", "ratios": [0.6, 0.7, 0.8], "origin": [0, 0, 0], "span": [1, 0, 0]}"#,
            "base",
        ),
        (
            "tip",
            r#"{"base": "tipbase.json", "ratios": [0.6, 0.7, 0.8], "origin": [0, 0, 0], "span": [1, 0, 0]}"#,
            "position",
        ),
        // target (12, 2, 42) at r = 3: farther from the clamped edge than the strip can reach
        (
            "far",
            r#"{"base": "base.json", "ratios": [0.6, 0.8, 3.0], "origin": [30.0, 2.0, 0.0], "span": [-6.0, 0.0, 14.0]}"#,
            "ratio 3: the target (12.000, 2.000, 42.000) cannot be reached",
        ),
    ] {
        let f = write(&dir, &format!("{tag}.json"), text);
        let (code, msg) = run(&[
            "inverse",
            "fit",
            &f,
            "--out",
            dir.join(tag).to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{tag}: {msg}");
        assert!(
            msg.contains(&format!("{tag}.json")) && msg.contains(needle),
            "{tag}: {msg}"
        );
        // rejected before any optimisation: nothing written
        assert!(!dir.join(tag).exists(), "{tag}: output written");
        if tag == "far" {
            assert!(msg.contains("field 'ratios'"), "{msg}");
            // The binding fixed point is the clamped node (0, 2, 0), 30 along the shell from
            // the tip node (30, 2, 0): |(30 − 6r, 0, 14r)| ≤ 30 · 1.1 between the roots of
            // 232 r² − 360 r + (900 − 33²) = 0.
            let (a, b, c) = (232.0f64, -360.0f64, 900.0 - 33.0f64 * 33.0);
            let s = (b * b - 4.0 * a * c).sqrt();
            let range = format!("[{:.4}, {:.4}]", (-b - s) / (2.0 * a), (-b + s) / (2.0 * a));
            assert!(msg.contains(&range), "{range}: {msg}");
            assert!(msg.contains("is 43.681 from"), "distance: {msg}");
        }
    }
}

/// A curve file by hand (no fit needed: the targets are rejected before any pattern is read).
fn hand_curve(dir: &Path, coefficients: &str) -> String {
    let base = dir.join("base.json");
    write(
        dir,
        "curve.json",
        &format!(
            r#"{{"design": "swsmall", "base": {:?}, "coefficients": {coefficients}, "r_squared": 1.0,
                "origin": [30.0, 2.0, 0.0], "span": [-6.0, 0.0, 14.0],
                "points": [{{"ratio": 0.6, "center": 26.0, "folder": "none"}}, {{"ratio": 0.8, "center": 18.0, "folder": "none"}},
                           {{"ratio": 1.0, "center": 10.0, "folder": "none"}}]}}"#,
            base.to_str().unwrap()
        ),
    )
}

#[test]
fn unreachable_lookup_targets_exit_2() {
    let dir = std::env::temp_dir().join(format!("lce-inv-unreach-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write(&dir, "base.json", BASE);
    // c(r) = 50 − 40 r: on the shell (0 ≤ c ≤ 30) for r in [0.5, 1.25]
    let curve = hand_curve(&dir, "[-40.0, 50.0]");
    let out = dir.join("out");
    let lookup = |t: &str| {
        run(&[
            "inverse",
            "lookup",
            &curve,
            "--targets",
            t,
            "--out",
            out.to_str().unwrap(),
        ])
    };
    // out of reach of any pattern (checked before the curve's centre)
    let (code, msg) = lookup("0.7,3.0");
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains("curve.json")
            && msg.contains("'--target'")
            && msg.contains("ratio 3: the target (12.000, 2.000, 42.000) cannot be reached"),
        "{msg}"
    );
    // reachable, but the predicted centre c(1.3) = -2 is off the shell
    let (code, msg) = lookup("1.3");
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains("curve.json")
            && msg.contains("ratio 1.3: the curve predicts the pattern centre x = -2.000")
            && msg.contains("[0.5000, 1.2500]"),
        "{msg}"
    );
    let (code, msg) = lookup("0.4");
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("x = 34.000"), "{msg}");
    // nothing was solved or written
    assert!(!out.exists());
    // a curve without usable coefficients
    let curve = hand_curve(&dir, "[]");
    let (code, msg) = run(&["inverse", "lookup", &curve, "--target", "0.7"]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("'coefficients'"), "{msg}");
}

#[test]
fn lookup_warns_on_extrapolation_and_rejects_a_curve_of_another_design() {
    let dir = std::env::temp_dir().join(format!("lce-inv-look-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write(&dir, "base.json", BASE);
    let sweep = write(
        &dir,
        "sweep.json",
        r#"{"base": "base.json", "ratios": [0.6, 0.8, 1.0], "origin": [30.0, 2.0, 0.0], "span": [-6.0, 0.0, 14.0]}"#,
    );
    let fit = dir.join("fit");
    let (code, msg) = run(&["inverse", "fit", &sweep, "--out", fit.to_str().unwrap()]);
    assert_eq!(code, 0, "{msg}");
    let curve = fit.join("curve.json");
    let curve = curve.to_str().unwrap();
    // inside the range: no warning; outside: a warning and extrapolation, still exit 0
    let (code, msg) = run(&[
        "inverse",
        "lookup",
        curve,
        "--target",
        "0.7",
        "--out",
        dir.join("in").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{msg}");
    assert!(!msg.contains("extrapolat"), "{msg}");
    // without --refine: exactly the SPEC columns
    let csv = std::fs::read_to_string(dir.join("in").join("lookup.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "ratio,wanted_x,wanted_y,wanted_z,reached_x,reached_y,reached_z,error,error_percent_of_length"
    );
    assert!(!dir
        .join("in")
        .join("lookup-0.7000")
        .join("refined")
        .exists());
    // --refine: refined columns after the SPEC ones, a refined/ folder, lookup.json fields
    let (code, msg) = run(&[
        "inverse",
        "lookup",
        curve,
        "--target",
        "0.7",
        "--refine",
        "4",
        "--out",
        dir.join("ref").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{msg}");
    assert!(msg.contains("refined by"), "{msg}");
    let csv = std::fs::read_to_string(dir.join("ref").join("lookup.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().ends_with(
        "error_percent_of_length,refined_x,refined_y,refined_z,refined_error,refined_error_percent_of_length,refine_iterations"
    ));
    let row: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(row.len(), 15);
    assert!(row[14] >= 1.0 && row[14] <= 4.0, "{row:?}");
    let refined = dir.join("ref").join("lookup-0.7000").join("refined");
    let res: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(refined.join("result.json")).unwrap())
            .unwrap();
    assert_eq!(res["command"], "inverse lookup --refine");
    assert!((res["error"].as_f64().unwrap() - row[12]).abs() < 1e-12);
    let hist = std::fs::read_to_string(refined.join("history.csv")).unwrap();
    assert_eq!(hist.lines().count() as f64, 1.0 + row[14]);
    // every iteration runs at beta_max (8 in this base design)
    assert!(hist
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(5) == Some("8")));
    let (code, msg) = run(&[
        "inverse",
        "lookup",
        curve,
        "--target",
        "1.3",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{msg}");
    assert!(
        msg.contains("outside the fitted range") && msg.contains("extrapolating"),
        "{msg}"
    );
    // no target
    let (code, msg) = run(&["inverse", "lookup", curve]);
    assert_eq!(code, 2, "{msg}");
    // the base file now holds another design
    write(&dir, "base.json", &BASE.replace("\"swsmall\"", "\"other\""));
    let (code, msg) = run(&[
        "inverse",
        "lookup",
        curve,
        "--target",
        "0.7",
        "--out",
        dir.join("x").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains("curve.json") && msg.contains("'design'"),
        "{msg}"
    );
}
