//! Tip displacement (issue 4, Must show b): the optimised pattern against the best single lit
//! band of the same area, found by an exhaustive scan of band positions (small mesh).
//!
//! With the tip angle θ(s) non-decreasing along the strip (light only bends one way) and the
//! lift ∫ sin θ ds, the best pattern bends as early as possible up to θ = π/2 and then stays
//! straight. At ε∥ = −0.1 the lit length 12 bends the strip by about 0.6 rad, so the root
//! band is optimal and the optimiser must tie it; at ε∥ = −0.3 it would over-bend (about
//! 1.7 rad), so the optimum lights less than allowed and must beat every band of area S.

use std::process::Command;

fn design(illumination: &str, strain: f64) -> String {
    format!(
        r#"{{
  "name": "tipsmall",
  "geometry": {{"kind": "rectangle", "length": 30.0, "width": 4.0, "thickness": 1.0}},
  "mesh": {{"nx": 30, "ny": 2, "element": "tri"}},
  "material": {{"young": 1.0, "poisson": 0.3}},
  "actuation": {{"strain_parallel": {strain}, "strain_perpendicular": 0.0, "director_deg": 0.0,
                "profile": {{"kind": "exponential", "penetration_depth": 0.1}}}},
  "supports": [{{"edge": "x_min", "kind": "clamped"}}],
  "probes": {{"tip": [30.0, 2.0, 0.0]}},
  "illumination": {illumination},
  "objective": {{"kind": "tip_displacement", "edge": "x_max", "direction": [0, 0, 1]}},
  "constraints": {{"illuminated_fraction_max": 0.4}},
  "filter": {{"radius": 1.2, "projection": {{"eta": 0.5, "beta_max": 32.0}}}},
  "optimizer": {{"method": "mma", "max_iterations": 150, "tolerance": 1e-5, "move_limit": 0.2}}
}}"#
    )
}

fn result(args: &[&str]) -> serde_json::Value {
    let out = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
    let o = Command::new(env!("CARGO_BIN_EXE_lce-design"))
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(
        &std::fs::read_to_string(std::path::Path::new(out).join("result.json")).unwrap(),
    )
    .unwrap()
}

/// (best band lift, optimised lift, optimised fraction)
fn scan_and_optimise(strain: f64) -> (f64, f64, f64) {
    let dir = std::env::temp_dir().join(format!("lce-tip-{}-{strain}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // the mean z displacement of the x_max edge is the probe's z displacement here (the
    // edge stays straight across the width by symmetry): use the tip probe
    let mut best = f64::NEG_INFINITY;
    let mut best_a = 0.0;
    for a in 0..=18 {
        let a = a as f64;
        let f = dir.join(format!("band{a}.json"));
        std::fs::write(
            &f,
            design(
                &format!(
                    r#"{{"kind": "rects", "rects": [[{a}, 0.0, {}, 4.0]]}}"#,
                    a + 12.0
                ),
                strain,
            ),
        )
        .unwrap();
        let r = result(&[
            "simulate",
            f.to_str().unwrap(),
            "--out",
            dir.join(format!("b{a}")).to_str().unwrap(),
        ]);
        assert!((r["illuminated_fraction"].as_f64().unwrap() - 0.4).abs() < 1e-9);
        let w = r["probes"]["tip"]["displacement"][2].as_f64().unwrap();
        if w > best {
            best = w;
            best_a = a;
        }
    }
    let f = dir.join("opt.json");
    std::fs::write(&f, design(r#"{"kind": "optimise"}"#, strain)).unwrap();
    let r = result(&[
        "optimise",
        f.to_str().unwrap(),
        "--out",
        dir.join("opt").to_str().unwrap(),
    ]);
    let w = r["probes"]["tip"]["displacement"][2].as_f64().unwrap();
    let frac = r["illuminated_fraction"].as_f64().unwrap();
    eprintln!(
        "strain {strain}: best band [{best_a}, {}]: w = {best:.5}; optimised: w = {w:.5}, fraction {frac:.5}",
        best_a + 12.0
    );
    assert!(frac <= 0.4 + 1e-3, "fraction {frac}");
    (best, w, frac)
}

#[test]
fn optimised_pattern_ties_the_root_band_when_it_is_optimal() {
    let (best, w, _) = scan_and_optimise(-0.1);
    assert!(w >= best * (1.0 - 1e-3), "optimised {w} < best band {best}");
}

#[test]
fn optimised_pattern_beats_every_single_band_when_a_band_over_bends() {
    let (best, w, frac) = scan_and_optimise(-0.3);
    // measured: +1.0 % with 0.36 of the area lit
    assert!(
        w >= best * (1.0 + 5e-3),
        "optimised {w} does not beat best band {best}"
    );
    assert!(
        frac < 0.4 - 0.01,
        "the optimum should light less than allowed: {frac}"
    );
}
