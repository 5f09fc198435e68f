//! `lce-design inverse lookup` on the shipped sweep (issue 5, Must show b without
//! refinement): at the intermediate ratios 0.65, 0.75, 0.85, 0.95 the looked-up pattern,
//! verified by a forward analysis, reaches within 2% of L of the wanted position.

use std::process::Command;

fn run(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_lce-design"))
        .args(args)
        .output()
        .unwrap();
    let msg = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{msg}");
    msg
}

#[test]
fn lookup_at_intermediate_ratios_reaches_the_targets() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let dir = std::env::temp_dir().join(format!("lce-lookup-{}", std::process::id()));
    let fit = dir.join("fit");
    run(&[
        "inverse",
        "fit",
        &format!("{root}/designs/pinch-sweep.json"),
        "--out",
        fit.to_str().unwrap(),
    ]);
    let curve: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fit.join("curve.json")).unwrap()).unwrap();
    let r2 = curve["r_squared"].as_f64().unwrap();
    assert!(r2 >= 0.95, "R² {r2}");
    let look = dir.join("look");
    let msg = run(&[
        "inverse",
        "lookup",
        fit.join("curve.json").to_str().unwrap(),
        "--targets",
        "0.65,0.75,0.85,0.95",
        "--out",
        look.to_str().unwrap(),
    ]);
    assert!(!msg.contains("extrapolat"), "{msg}");
    let csv = std::fs::read_to_string(look.join("lookup.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "ratio,wanted_x,wanted_y,wanted_z,reached_x,reached_y,reached_z,error,error_percent_of_length"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let d = ((r[1] - r[4]).powi(2) + (r[2] - r[5]).powi(2) + (r[3] - r[6]).powi(2)).sqrt();
        assert!((d - r[7]).abs() < 1e-9, "error column");
        eprintln!("ratio {}: {:.3}% of L", r[0], r[8]);
        assert!(r[8] < 2.0, "ratio {}: {}% of L", r[0], r[8]);
    }
    assert!(look.join("lookup.md").exists() && look.join("lookup.png").exists());
}
