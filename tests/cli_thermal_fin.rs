//! The heat problem through the binary (docs/theory.md §12, docs/design-files.md "thermal"):
//! `designs/thermal-fin.json` is a strip fin whose base is held at T₀ and whose faces convect
//! to T∞ with no light absorbed. Its temperature is the fin's closed form
//! T − T∞ = (T₀ − T∞) cosh(m(L − x))/cosh(mL), m = √(2h_c/(k h)), the cut edges not
//! convecting. Linear triangles give the nodal temperatures at second order in the cell size:
//! within 0.1 % of T − T∞ at the shipped 40 cells along, with an observed order within 0.1 of 2
//! between 20, 40 and 80 cells. What convects from the faces enters through the base (the
//! power balance, to 1e-10 relative).

mod common;
use common::{result, run_ok, s, Design, Scratch};

/// T₀, T∞ (K), k (W/(m K)), h_c (W/(m² K)), h and L (m), as in designs/thermal-fin.json.
const BASE: f64 = 330.0;
const AMBIENT: f64 = 293.15;
const CONDUCTIVITY: f64 = 0.238;
const FILM: f64 = 5.0;
const THICKNESS: f64 = 0.5e-3;
const LENGTH: f64 = 10e-3;

/// (T − T∞)/(T₀ − T∞) at x mm from the base.
fn fin_excess(x_mm: f64) -> f64 {
    let m = (2.0 * FILM / (CONDUCTIVITY * THICKNESS)).sqrt();
    (m * (LENGTH - x_mm * 1e-3)).cosh() / (m * LENGTH).cosh()
}

/// The largest error of the probes' T − T∞, relative to each probe's own
/// excess, at `nx` cells along, and the power balance's relative residual.
fn fin_errors(dir: &Scratch, nx: usize) -> (f64, f64) {
    let design = dir.join(format!("fin-{nx}.json"));
    let out = dir.join(format!("out-{nx}"));
    std::fs::write(
        &design,
        Design::shipped("thermal-fin.json").mesh(nx, 2).text(),
    )
    .unwrap();
    run_ok(&["simulate", s(&design), "--out", s(&out)]);
    let th = &result(&out)["thermal"];
    let mut worst: f64 = 0.0;
    for (probe, x) in [
        ("x2", 2.0),
        ("x4", 4.0),
        ("x6", 6.0),
        ("x8", 8.0),
        ("tip", 10.0),
    ] {
        let t = th["probe_temperatures"][probe].as_f64().unwrap();
        let exact = fin_excess(x);
        worst = worst.max(((t - AMBIENT) / (BASE - AMBIENT) - exact).abs() / exact);
    }
    let convected = th["convected_power"].as_f64().unwrap();
    let fixed = th["fixed_power"].as_f64().unwrap();
    let absorbed = th["absorbed_power"].as_f64().unwrap();
    assert_eq!(absorbed, 0.0);
    (worst, (convected + fixed).abs() / convected)
}

#[test]
fn a_strip_fin_matches_the_closed_form_at_second_order() {
    let dir = Scratch::new("thermal-fin");
    let errors: Vec<(f64, f64)> = [20, 40, 80]
        .iter()
        .map(|&nx| fin_errors(&dir, nx))
        .collect();
    let orders: Vec<f64> = errors
        .windows(2)
        .map(|w| (w[0].0 / w[1].0).log2())
        .collect();
    eprintln!("fin errors at 20/40/80 cells: {errors:?}; orders {orders:?}");
    assert!(errors[1].0 < 1e-3, "{errors:?}");
    for p in &orders {
        assert!((p - 2.0).abs() < 0.1, "order {p}");
    }
    for (_, balance) in &errors {
        assert!(*balance < 1e-10, "{balance}");
    }
}
