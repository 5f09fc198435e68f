//! MMA on a separable problem with 1e5 variables and a closed-form optimum:
//!
//! ```text
//!   min f0 = (1/n) Σ c_j / x_j   s.t.   g = (1/n) Σ x_j − V ≤ 0,   0.01 ≤ x_j ≤ 1,
//! ```
//!
//! with c_j ∈ [1, 4] (seeded random) and V = 0.5. Stationarity
//! `−c_j/x_j² + λ = 0` gives `x_j = √(c_j/λ)`, and the active constraint
//! `(1/n) Σ x_j = V` gives `√λ = (1/n) Σ √c_k / V`, so
//! `x*_j = V n √c_j / Σ_k √c_k` ∈ [0.33, 0.67] (box inactive) and
//! `f* = (Σ √c)² / (n² V)`. Objective and constraint are means, as in
//! topology optimisation (volume fraction, normalised compliance), so the
//! KKT residual is on the same scale as for the small reference problems.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations

mod common;
use common::{print_history, run_mma, Eval};
use lce_opt::mma::MmaSettings;
use rand::{rngs::StdRng, Rng, SeedableRng};

#[test]
fn separable_1e5_reaches_closed_form_optimum() {
    let n = 100_000;
    let v = 0.5;
    let mut rng = StdRng::seed_from_u64(7);
    let c: Vec<f64> = (0..n).map(|_| 1.0 + 3.0 * rng.random::<f64>()).collect();
    let ssum: f64 = c.iter().map(|v| v.sqrt()).sum();
    let xstar: Vec<f64> = c.iter().map(|cj| v * n as f64 * cj.sqrt() / ssum).collect();
    let fstar = ssum * ssum / (n as f64 * n as f64 * v);
    assert!(xstar.iter().all(|&x| x > 0.01 && x < 1.0));

    let nf = n as f64;
    let eval = |x: &[f64]| -> Eval {
        let f0 = (0..n).map(|j| c[j] / x[j]).sum::<f64>() / nf;
        let df0 = (0..n).map(|j| -c[j] / (x[j] * x[j]) / nf).collect();
        let g = vec![x.iter().sum::<f64>() / nf - v];
        (f0, df0, g, vec![1.0 / nf; n])
    };
    let settings = MmaSettings::new(1);
    let hist = run_mma(
        eval,
        &vec![0.5; n],
        &vec![0.01; n],
        &vec![1.0; n],
        &settings,
        30,
        1e-8,
    );
    print_history("separable 1e5", &hist);
    let last = hist.last().unwrap();
    let xerr = last
        .x
        .iter()
        .zip(&xstar)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "separable 1e5: {} iterations, f0 = {:.12} (f* = {fstar:.12}), max|x - x*| = {xerr:.3e}, kkt = {:.3e}",
        hist.len(),
        last.f0,
        last.kkt
    );
    // "solved to 1e-6": every variable within 1e-6 of the closed form
    assert!(xerr < 1e-6, "max |x - x*| = {xerr}");
    assert!(
        (last.f0 - fstar).abs() / fstar < 1e-9,
        "f0 = {}, f* = {fstar}",
        last.f0
    );
    assert!(last.kkt < 1e-5, "kkt = {}", last.kkt);
    assert!(hist.iter().all(|r| r.status.ends_with("+polished")));
}
