//! `lce-design inverse fit` and `lookup` on a small strip: one optimisation per ratio, the
//! fitted coefficients equal a direct least-squares computation on the stored points (the
//! normal equations, another route than the tool's QR), R² is reported; bad sweep files and
//! unreachable targets exit 2 before anything is optimised or solved; `--refine` writes its
//! columns and folders.

mod common;
use common::{floats, json, result, run, s, Design, Scratch};

use std::path::{Path, PathBuf};

use serde_json::json;

/// The 30 × 4 strip on 30 × 2 cells whose tip is to reach (24, 2, 14) with at most half of
/// it lit.
fn base() -> Design {
    Design::cantilever("swsmall", [30.0, 4.0], [30, 2], -0.1)
        .optimised()
        .position("tip", [24.0, 2.0, 14.0])
        .area_limit(0.5)
        .filter(1.2)
        .projection(0.5, 8.0)
        .mma(60, 1e-5, 0.2)
}

/// A sweep file's contents: the targets origin + r · span for the ratios r.
fn sweep(base: &str, ratios: &[f64], origin: [f64; 3], span: [f64; 3]) -> serde_json::Value {
    json!({"base": base, "ratios": ratios, "origin": origin, "span": span})
}

/// The sweep of `base.json` along (−6, 0, 14) from the tip's rest position (30, 2, 0).
fn tip_sweep(ratios: &[f64]) -> String {
    sweep("base.json", ratios, [30.0, 2.0, 0.0], [-6.0, 0.0, 14.0]).to_string()
}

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

#[test]
fn fit_matches_direct_least_squares() {
    let dir = Scratch::new("fit");
    dir.design("base.json", &base());
    let sweep = dir.write("sweep.json", &tip_sweep(&[0.6, 0.7, 0.8, 0.9, 1.0]));
    let out = dir.join("out");
    let (code, msg) = run(&["inverse", "fit", s(&sweep), "--out", s(&out)]);
    assert_eq!(code, 0, "{msg}");
    let curve = json(&out.join("curve.json"));
    let pts = curve["points"].as_array().unwrap();
    assert_eq!(pts.len(), 5);
    let x: Vec<f64> = pts.iter().map(|p| p["ratio"].as_f64().unwrap()).collect();
    let y: Vec<f64> = pts.iter().map(|p| p["center"].as_f64().unwrap()).collect();
    for p in pts {
        assert!(Path::new(p["folder"].as_str().unwrap())
            .join("pattern.png")
            .exists());
    }
    let c = floats(&curve["coefficients"]);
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
    let dir = Scratch::new("bad");
    dir.design("base.json", &base());
    dir.design(
        "tipbase.json",
        &base().tip_displacement("x_max", [0.0, 0.0, 1.0]),
    );
    let (zero, x) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let mut unknown = sweep("base.json", &[0.6, 0.7, 0.8], zero, x);
    unknown["colour"] = json!(1);
    for (tag, text, needle) in [
        (
            "few",
            sweep("base.json", &[0.6, 0.7], zero, x).to_string(),
            "ratios",
        ),
        ("unknown", unknown.to_string(), "colour"),
        (
            "missing",
            sweep("nope.json", &[0.6, 0.7, 0.8], zero, x).to_string(),
            "base",
        ),
        (
            "tip",
            sweep("tipbase.json", &[0.6, 0.7, 0.8], zero, x).to_string(),
            "position",
        ),
        // target (12, 2, 42) at r = 3: farther from the clamped edge than the strip can reach
        (
            "far",
            tip_sweep(&[0.6, 0.8, 3.0]),
            "ratio 3: the target (12.000, 2.000, 42.000) cannot be reached",
        ),
    ] {
        let f = dir.write(&format!("{tag}.json"), &text);
        let (code, msg) = run(&["inverse", "fit", s(&f), "--out", s(&dir.join(tag))]);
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
fn hand_curve(dir: &Scratch, coefficients: &[f64]) -> PathBuf {
    let point =
        |ratio: f64, center: f64| json!({"ratio": ratio, "center": center, "folder": "none"});
    let curve = json!({
        "design": "swsmall",
        "base": s(&dir.join("base.json")),
        "coefficients": coefficients,
        "r_squared": 1.0,
        "origin": [30.0, 2.0, 0.0],
        "span": [-6.0, 0.0, 14.0],
        "points": [point(0.6, 26.0), point(0.8, 18.0), point(1.0, 10.0)],
    });
    dir.write("curve.json", &curve.to_string())
}

#[test]
fn unreachable_lookup_targets_exit_2() {
    let dir = Scratch::new("unreach");
    dir.design("base.json", &base());
    // c(r) = 50 − 40 r: on the shell (0 ≤ c ≤ 30) for r in [0.5, 1.25]
    let curve = hand_curve(&dir, &[-40.0, 50.0]);
    let out = dir.join("out");
    let lookup = |t: &str| {
        run(&[
            "inverse",
            "lookup",
            s(&curve),
            "--targets",
            t,
            "--out",
            s(&out),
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
    let curve = hand_curve(&dir, &[]);
    let (code, msg) = run(&["inverse", "lookup", s(&curve), "--target", "0.7"]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("'coefficients'"), "{msg}");
}

#[test]
fn lookup_warns_on_extrapolation_and_rejects_a_curve_of_another_design() {
    let dir = Scratch::new("look");
    dir.design("base.json", &base());
    let sweep = dir.write("sweep.json", &tip_sweep(&[0.6, 0.8, 1.0]));
    let fit = dir.join("fit");
    let (code, msg) = run(&["inverse", "fit", s(&sweep), "--out", s(&fit)]);
    assert_eq!(code, 0, "{msg}");
    let curve = fit.join("curve.json");
    // `inverse lookup` of the fitted curve at the ratio `target`, into `dir/out`
    let lookup = |target: &str, refine: &[&str], out: &str| {
        let out = dir.join(out);
        let mut args = vec!["inverse", "lookup", s(&curve), "--target", target];
        args.extend(refine);
        args.extend(["--out", s(&out)]);
        run(&args)
    };
    // inside the range: no warning; outside: a warning and extrapolation, still exit 0
    let (code, msg) = lookup("0.7", &[], "in");
    assert_eq!(code, 0, "{msg}");
    assert!(!msg.contains("extrapolat"), "{msg}");
    // without --refine: exactly the lookup.csv columns of docs/design-files.md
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
    // --refine: the refined columns after those, a refined/ folder, lookup.json fields
    let (code, msg) = lookup("0.7", &["--refine", "4"], "ref");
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
    let res = result(&refined);
    assert_eq!(res["command"], "inverse lookup --refine");
    assert!((res["error"].as_f64().unwrap() - row[12]).abs() < 1e-12);
    let hist = std::fs::read_to_string(refined.join("history.csv")).unwrap();
    assert_eq!(hist.lines().count() as f64, 1.0 + row[14]);
    // every iteration runs at beta_max (8 in this base design)
    assert!(hist
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(5) == Some("8")));
    let (code, msg) = lookup("1.3", &[], "out");
    assert_eq!(code, 0, "{msg}");
    assert!(
        msg.contains("outside the fitted range") && msg.contains("extrapolating"),
        "{msg}"
    );
    // no target
    let (code, msg) = run(&["inverse", "lookup", s(&curve)]);
    assert_eq!(code, 2, "{msg}");
    // the base file now holds another design
    dir.design("base.json", &base().set("name", "other"));
    let (code, msg) = lookup("0.7", &[], "x");
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains("curve.json") && msg.contains("'design'"),
        "{msg}"
    );
}
