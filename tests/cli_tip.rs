//! Tip displacement (issue 4, Must show b): the optimised pattern lifts the free edge at least
//! as much as the best single lit band of the same area, found by an exhaustive scan of band
//! positions (small mesh).

use std::process::Command;

fn design(illumination: &str) -> String {
    format!(
        r#"{{
  "name": "tipsmall",
  "geometry": {{"kind": "rectangle", "length": 30.0, "width": 4.0, "thickness": 1.0}},
  "mesh": {{"nx": 30, "ny": 2, "element": "tri"}},
  "material": {{"young": 1.0, "poisson": 0.3}},
  "actuation": {{"strain_parallel": -0.1, "strain_perpendicular": 0.0, "director_deg": 0.0,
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

#[test]
fn optimised_pattern_beats_every_single_band() {
    let dir = std::env::temp_dir().join(format!("lce-tip-{}", std::process::id()));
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
            design(&format!(
                r#"{{"kind": "rects", "rects": [[{a}, 0.0, {}, 4.0]]}}"#,
                a + 12.0
            )),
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
    std::fs::write(&f, design(r#"{"kind": "optimise"}"#)).unwrap();
    let r = result(&[
        "optimise",
        f.to_str().unwrap(),
        "--out",
        dir.join("opt").to_str().unwrap(),
    ]);
    let w = r["probes"]["tip"]["displacement"][2].as_f64().unwrap();
    let frac = r["illuminated_fraction"].as_f64().unwrap();
    eprintln!(
        "best band [{best_a}, {}]: w = {best:.5}; optimised: w = {w:.5}, fraction {frac:.5}",
        best_a + 12.0
    );
    assert!(frac <= 0.4 + 1e-3, "fraction {frac}");
    assert!(w >= best * (1.0 - 1e-3), "optimised {w} < best band {best}");
}
