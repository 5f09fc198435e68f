//! End-to-end: a lab whose step cannot be solved ends `lce-design material` with exit status 1,
//! a message naming the case, the step and the last converged F_xx, T and t, and the rows so
//! far and the six plots written (docs/design-files.md, "Output (`material`)").
//!
//! The lab quenches a free sample of a second-order Landau law (docs/theory.md §13) whose
//! Landau drive is 10⁶ times the rubber modulus. Its equilibrium order Q = √(a₀(T_c − T)/c)
//! is 0.775 at 250 K, inside the step-length tensor's range Q < 1, and the ramp to 250 K
//! converges step by step; one more step to 150 K asks for Q = √1.6 = 1.26, past the range:
//! the rubber's barrier at Q → 1 (ℓ⊥ = ℓ₀(1 − Q) → 0) is 10⁻⁶ of the drive, the trial
//! points of the step's Newton iteration land past Q = 1 where the law refuses them, and the
//! step stalls.

mod common;
use common::{png_size, run, s, Scratch};

use serde_json::json;

const PLOTS: [&str; 6] = [
    "stress",
    "strains",
    "director",
    "order",
    "microstructure",
    "energy",
];

#[test]
fn a_step_past_the_laws_range_exits_1_naming_the_case_the_step_and_the_last_state() {
    let dir = Scratch::new("material-failure");
    let ramp = json!({"kind": "temperature", "to": 250.0, "steps": 6});
    let lab = json!({
        "name": "quench",
        "material": {
            "shear_modulus": 1.0, "bulk_modulus": 1000.0, "semi_softness": 0.0,
            "cross_link_order": 0.0, "cross_link_temperature": 310.0, "director_angle": 0.0,
            "landau": {"kind": "second_order", "a0": 0.01, "c": 1.0, "t_c": 310.0},
            "landau_scale": 1.0e6
        },
        "order": "equilibrium",
        "path": [ramp],
        "cases": [
            {"label": "to 250 K"},
            {"label": "to 150 K",
             "path": [ramp, {"kind": "temperature", "to": 150.0, "steps": 1}]}
        ]
    });
    let f = dir.write("quench.json", &lab.to_string());
    let out = dir.join("out");
    let (code, text) = run(&["material", s(&f), "--out", s(&out)]);
    assert_eq!(code, 1, "{text}");
    for part in [
        "quench.json",
        "case 'to 150 K'",
        "step 7",
        "did not converge",
        "the last converged step is 6",
        "F_xx = 0.667462",
        "T = 250.000000",
        "t = 0.000000",
    ] {
        assert!(text.contains(part), "'{part}' not in: {text}");
    }
    // both cases' converged rows, the first case's cross-linking state first
    let csv = std::fs::read_to_string(out.join("material.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 14, "{csv}");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (case, step, temperature, order) =
        (col("case"), col("step"), col("temperature"), col("order"));
    for (k, row) in rows.iter().enumerate() {
        let label = if k < 7 {
            "\"to 250 K\""
        } else {
            "\"to 150 K\""
        };
        assert_eq!(row[case], label);
        assert_eq!(row[step], (k % 7).to_string());
        let t: f64 = row[temperature].parse().unwrap();
        assert_eq!(t, 310.0 - 10.0 * (k % 7) as f64);
        // the equilibrium order of the drive, the rubber's share 10⁻⁶ of it
        let q: f64 = row[order].parse().unwrap();
        let landau = (0.01 * (310.0 - t)).sqrt();
        assert!(
            (q - landau).abs() < 1e-4,
            "row {k}: Q = {q}, Landau {landau}"
        );
    }
    for plot in PLOTS {
        assert_eq!(
            png_size(&out.join(format!("material-{plot}.png"))),
            (900, 600)
        );
    }
}
