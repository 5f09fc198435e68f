//! Gravity in statics (docs/design-files.md, "loads"; docs/theory.md §6, "Gravity"): a
//! cantilever under its self-weight q = ρ g h b per unit length deflects at the tip by the
//! Euler–Bernoulli w = qL⁴/(8EI), I = b h³/12, in the small-load limit (ν = 0, so that the
//! strip's bending stiffness is E I with no plate factor), converging with the mesh; bad
//! gravity input exits with status 2 naming the field.

mod common;
use common::{floats, result, run, run_ok, s, Design, Scratch};
use serde_json::json;

const RHO: f64 = 1e-7;
const G: f64 = 10.0;
const YOUNG: f64 = 1000.0;
const H: f64 = 0.2;
const L: f64 = 20.0;

/// The strip 20 × 1 × 0.2 (E = 1000, ν = 0) clamped at x = 0 on nx × 2 cells, under its
/// self-weight along −z, with no light.
fn hanging(nx: usize) -> Design {
    Design::strip("self-weight", L, 1.0)
        .set("geometry.thickness", H)
        .set("material", json!({"young": YOUNG, "poisson": 0.0}))
        .mesh(nx, 2)
        .contraction(0.0)
        .clamped("x_min")
        .set(
            "probes",
            json!({"tip": {"at": [L, 0.5, 0.0], "edge": "x_max"}}),
        )
        .set(
            "loads",
            json!([{"kind": "gravity", "density": RHO, "acceleration": [0.0, 0.0, -G]}]),
        )
        .uniform_light(0.0)
        .set(
            "solver",
            json!({"load_steps": 1, "newton_tolerance": 1e-12}),
        )
}

fn tip_deflection(nx: usize) -> f64 {
    let dir = Scratch::new(&format!("self-weight-{nx}"));
    let file = dir.design("design.json", &hanging(nx));
    let out = dir.join("out");
    run_ok(&["simulate", s(&file), "--out", s(&out)]);
    floats(&result(&out)["probes"]["tip"]["displacement"])[2]
}

#[test]
fn a_cantilever_under_its_weight_matches_euler_bernoulli() {
    // q L⁴/(8 E I) with q = ρ g h b, I = b h³/12: 3 ρ g L⁴/(2 E h²), here L/3333
    let exact = -1.5 * RHO * G * L.powi(4) / (YOUNG * H * H);
    let errors: Vec<f64> = [20, 40]
        .iter()
        .map(|&nx| {
            let w = tip_deflection(nx);
            let e = (w / exact - 1.0).abs();
            eprintln!("nx = {nx}: tip {w:e}, Euler-Bernoulli {exact:e}, error {e:.2e}");
            e
        })
        .collect();
    // the element's bending error falls by about 3 from 20 to 40 cells along
    assert!(errors[1] < 5e-4, "{errors:?}");
    assert!(errors[1] < 0.5 * errors[0], "{errors:?}");
}

#[test]
fn bad_gravity_names_the_field() {
    for (tag, design, words) in [
        (
            "density",
            hanging(4).set("loads.0.density", 0.0),
            ["loads[0].density", "> 0"],
        ),
        (
            "acceleration",
            hanging(4).set("loads.0.acceleration", json!([0.0, 1.0])),
            ["loads[0]", "acceleration"],
        ),
    ] {
        let dir = Scratch::new(&format!("bad-gravity-{tag}"));
        let file = dir.design("design.json", &design);
        let out = dir.join("out");
        let (code, text) = run(&["simulate", s(&file), "--out", s(&out)]);
        assert_eq!(code, 2, "{tag}: {text}");
        assert!(text.contains(s(&file)), "{tag}: {text}");
        for w in words {
            assert!(text.contains(w), "{tag}: no '{w}' in {text}");
        }
        assert!(!out.exists());
    }
}
