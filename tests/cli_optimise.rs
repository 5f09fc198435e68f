//! End-to-end optimisation: the tip position of a known single-band pattern of area fraction
//! S, computed by `simulate`, given as the target of `optimise`, is reached; every output file
//! is written with the fields and sizes of docs/design-files.md, and the written pattern.csv
//! simulates back to the reported tip position.

mod common;
use common::{distance, png_size, probe_position, result, run, s, Design, Scratch};

const L: f64 = 30.0;

/// The 30 × 4 strip on 30 × 2 cells, the illumination still to be given.
fn strip() -> Design {
    Design::cantilever("small", [L, 4.0], [30, 2], -0.1)
}

#[test]
fn optimise_reaches_the_tip_position_of_a_known_band_and_writes_every_output() {
    let dir = Scratch::new("opt");
    // 1. the tip position of a lit band [9, 24] × width (S = 0.5)
    let band = dir.design("band.json", &strip().lit_rects(&[[9.0, 0.0, 24.0, 4.0]]));
    let (code, msg) = run(&["simulate", s(&band), "--out", s(&dir.join("band"))]);
    assert_eq!(code, 0, "{msg}");
    let r = result(&dir.join("band"));
    let target = probe_position(&r, "tip");
    assert!((r["illuminated_fraction"].as_f64().unwrap() - 0.5).abs() < 1e-12);
    // 2. optimise towards it
    let design = strip()
        .optimised()
        .position("tip", [target[0], target[1], target[2]])
        .area_limit(0.5)
        .non_discreteness_limit(0.02)
        .filter(1.2)
        .projection(0.5, 64.0)
        .mma(250, 1e-4, 0.2);
    let opt = dir.design("opt.json", &design);
    let out = dir.join("opt");
    let (code, msg) = run(&["optimise", s(&opt), "--out", s(&out)]);
    assert_eq!(code, 0, "{msg}");
    let r = result(&out);
    // the result.json fields of docs/design-files.md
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
    let pos = probe_position(&r, "tip");
    let err = distance(&pos, &target);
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
        s(&opt),
        "--pattern",
        s(&out.join("pattern.csv")),
        "--out",
        s(&back),
    ]);
    assert_eq!(code, 0, "{msg}");
    let d = distance(&probe_position(&result(&back), "tip"), &pos);
    assert!(
        d < 1e-6 * L,
        "pattern.csv does not reproduce the optimum: {d}"
    );
}
