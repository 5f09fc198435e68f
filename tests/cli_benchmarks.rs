//! The shipped benchmark designs (designs/benchmarks/) reproduce their reference values
//! through the binary: the published ABAQUS S4R results of Sze, Liu & Lo (2004) for the
//! cantilever under end shear and the slit annular plate, and the exact circle of the strip
//! rolled up by an end moment.

mod common;
use common::{result, run_ok, s, shipped, Scratch};

fn simulate(name: &str) -> serde_json::Value {
    let design = shipped(&format!("benchmarks/{name}.json"));
    let out = Scratch::new(name);
    run_ok(&["simulate", s(&design), "--out", s(&out)]);
    result(&out)
}

fn disp(r: &serde_json::Value, probe: &str, k: usize) -> f64 {
    r["probes"][probe]["displacement"][k].as_f64().unwrap()
}

#[test]
fn cantilever_end_shear_design_matches_s4r() {
    let r = simulate("cantilever-end-shear");
    let (mu, w) = (-disp(&r, "tip", 0), disp(&r, "tip", 2));
    assert!((mu - 3.286).abs() < 0.01 * 3.286, "-u {mu}");
    assert!((w - 6.698).abs() < 0.01 * 6.698, "w {w}");
}

#[test]
fn end_moment_design_closes_the_circle() {
    let r = simulate("end-moment-rollup");
    // tip back at the clamp: displacement (-12, 0, 0) within 1% of L
    let e = ((disp(&r, "tip", 0) + 12.0).powi(2) + disp(&r, "tip", 2).powi(2)).sqrt();
    assert!(e < 0.12, "tip {e} from the clamp");
}

#[test]
fn slit_annular_plate_design_matches_s4r() {
    let r = simulate("slit-annular-plate");
    let (wa, wb) = (disp(&r, "A", 2), disp(&r, "B", 2));
    assert!((wa - 13.891).abs() < 0.02 * 13.891, "w_A {wa}");
    assert!((wb - 17.528).abs() < 0.02 * 17.528, "w_B {wb}");
}
