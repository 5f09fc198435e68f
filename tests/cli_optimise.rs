//! End-to-end optimisation (issue 4, Must show a and e): the tip position of a known
//! single-band pattern of area fraction S, computed by `simulate`, given as the target of
//! `optimise`, is reached; every output file is written and follows SPEC §4.

mod common;
use common::{json, run};

use std::path::{Path, PathBuf};

const L: f64 = 30.0;

fn design(illumination: &str, extra: &str) -> String {
    format!(
        r#"{{
  "name": "small",
  "geometry": {{"kind": "rectangle", "length": {L}, "width": 4.0, "thickness": 1.0}},
  "mesh": {{"nx": 30, "ny": 2, "element": "tri"}},
  "material": {{"young": 1.0, "poisson": 0.3}},
  "actuation": {{"strain_parallel": -0.1, "strain_perpendicular": 0.0, "director_deg": 0.0,
                "profile": {{"kind": "exponential", "penetration_depth": 0.1}}}},
  "supports": [{{"edge": "x_min", "kind": "clamped"}}],
  "probes": {{"tip": [{L}, 2.0, 0.0]}},
  "illumination": {illumination}{extra}
}}"#
    )
}

fn png_size(p: &Path) -> (u32, u32) {
    let b = std::fs::read(p).unwrap();
    assert_eq!(&b[1..4], b"PNG", "{}", p.display());
    (
        u32::from_be_bytes(b[16..20].try_into().unwrap()),
        u32::from_be_bytes(b[20..24].try_into().unwrap()),
    )
}

#[test]
fn optimise_reaches_the_tip_position_of_a_known_band_and_writes_every_output() {
    let dir: PathBuf = std::env::temp_dir().join(format!("lce-opt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // 1. the tip position of a lit band [9, 24] × width (S = 0.5)
    let band = dir.join("band.json");
    std::fs::write(
        &band,
        design(r#"{"kind": "rects", "rects": [[9.0, 0.0, 24.0, 4.0]]}"#, ""),
    )
    .unwrap();
    let (code, msg) = run(&[
        "simulate",
        band.to_str().unwrap(),
        "--out",
        dir.join("band").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{msg}");
    let r = json(&dir.join("band/result.json"));
    let target: Vec<f64> = r["probes"]["tip"]["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!((r["illuminated_fraction"].as_f64().unwrap() - 0.5).abs() < 1e-12);
    // 2. optimise towards it
    let extra = format!(
        r#",
  "objective": {{"kind": "position", "probe": "tip", "target": [{}, {}, {}]}},
  "constraints": {{"illuminated_fraction_max": 0.5, "non_discreteness_max": 0.02}},
  "filter": {{"radius": 1.2, "projection": {{"eta": 0.5, "beta_max": 64.0}}}},
  "optimizer": {{"method": "mma", "max_iterations": 250, "tolerance": 1e-4, "move_limit": 0.2}}"#,
        target[0], target[1], target[2]
    );
    let opt = dir.join("opt.json");
    std::fs::write(&opt, design(r#"{"kind": "optimise"}"#, &extra)).unwrap();
    let out = dir.join("opt");
    let (code, msg) = run(&[
        "optimise",
        opt.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{msg}");
    let r = json(&out.join("result.json"));
    // SPEC §4 fields
    for k in [
        "design",
        "command",
        "status",
        "mesh",
        "probes",
        "objective",
        "iterations",
        "illuminated_fraction",
        "pattern_center",
        "non_discreteness",
        "newton",
        "timing",
    ] {
        assert!(r.get(k).is_some(), "result.json lacks '{k}'");
    }
    assert_eq!(r["command"], "optimise");
    let pos: Vec<f64> = r["probes"]["tip"]["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let err = ((pos[0] - target[0]).powi(2)
        + (pos[1] - target[1]).powi(2)
        + (pos[2] - target[2]).powi(2))
    .sqrt();
    let frac = r["illuminated_fraction"].as_f64().unwrap();
    let nd = r["non_discreteness"].as_f64().unwrap();
    eprintln!(
        "reached within {:.3e} L, fraction {frac:.5}, non-discreteness {nd:.4}, {} iterations",
        err / L,
        r["iterations"]
    );
    assert!(
        err < 5e-3 * L,
        "tip error {err} (target {target:?}, reached {pos:?})"
    );
    assert!(frac <= 0.5 + 1e-3, "fraction {frac}");
    // without the non-discreteness bound this problem ends near 0.1 (grey cells tune the
    // tip position); with it the pattern is a crisp band
    assert!(nd <= 0.02, "non-discreteness {nd}");
    assert_eq!(r["status"], "converged", "{}", r["stop"]);
    // every output, valid images of the expected size
    for f in ["pattern.csv", "history.csv", "shape.vtu"] {
        assert!(out.join(f).metadata().unwrap().len() > 50, "{f}");
    }
    assert_eq!(png_size(&out.join("deformed.png")), (1200, 900));
    assert_eq!(png_size(&out.join("pattern.png")).0, 1600);
    assert!(png_size(&out.join("history.png")).0 > 100);
    let csv = std::fs::read_to_string(out.join("pattern.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 120);
    // the written pattern simulates back to the reported tip position
    let back = dir.join("back");
    let (code, msg) = run(&[
        "simulate",
        opt.to_str().unwrap(),
        "--pattern",
        out.join("pattern.csv").to_str().unwrap(),
        "--out",
        back.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{msg}");
    let rb = json(&back.join("result.json"));
    let pb: Vec<f64> = rb["probes"]["tip"]["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let d = ((pb[0] - pos[0]).powi(2) + (pb[1] - pos[1]).powi(2) + (pb[2] - pos[2]).powi(2)).sqrt();
    assert!(
        d < 1e-6 * L,
        "pattern.csv does not reproduce the optimum: {d}"
    );
}
