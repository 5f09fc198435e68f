//! Optimality criteria on a problem with a closed-form optimum:
//!
//! ```text
//!   min Σ c_e / x_e   s.t.   Σ v_e x_e ≤ V,   xmin ≤ x ≤ xmax,
//! ```
//!
//! Stationarity `−c_e/x_e² + λ v_e = 0` gives `x_e = √(c_e/(λ v_e))`, and the
//! active constraint gives `√λ = Σ √(c_e v_e) / V`, so
//! `x*_e = V √(c_e/v_e) / Σ_k √(c_k v_k)`. The OC fixed point
//! `x ← x (c/(λ v x²))^½ = √(c/(λ v))` is exact for this objective, so once
//! the move limit no longer binds the iteration lands on x* up to the
//! bisection tolerance.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use lce_opt::oc::{oc_update, OcSettings};
use lce_opt::OptError;
use rand::{rngs::StdRng, Rng, SeedableRng};

#[test]
fn oc_reaches_sqrt_optimum() {
    let n = 1000;
    let mut rng = StdRng::seed_from_u64(3);
    let c: Vec<f64> = (0..n).map(|_| 1.0 + 3.0 * rng.random::<f64>()).collect();
    let v: Vec<f64> = (0..n).map(|_| 0.5 + rng.random::<f64>()).collect();
    let vol = 0.4 * v.iter().sum::<f64>();
    let s: f64 = (0..n).map(|e| (c[e] * v[e]).sqrt()).sum();
    let xstar: Vec<f64> = (0..n).map(|e| vol * (c[e] / v[e]).sqrt() / s).collect();
    assert!(xstar.iter().all(|&x| x > 1e-3 && x < 1.0));

    let settings = OcSettings::default();
    let (xmin, xmax) = (vec![1e-3; n], vec![1.0; n]);
    let mut x = vec![0.4; n];
    let mut iters = 0;
    let mut last = None;
    for k in 0..50 {
        let df0: Vec<f64> = (0..n).map(|e| -c[e] / (x[e] * x[e])).collect();
        let step = oc_update(&settings, &mut x, &xmin, &xmax, &df0, &v, vol).unwrap();
        iters = k + 1;
        last = Some(step);
        if step.change < 1e-12 {
            break;
        }
    }
    let step = last.unwrap();
    let err = x
        .iter()
        .zip(&xstar)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let lstar = (s / vol).powi(2);
    eprintln!(
        "OC: {iters} updates, max|x - x*| = {err:.2e}, volume {:.12} (V = {vol:.12}), λ = {:.10} (λ* = {lstar:.10}), {} bisections",
        step.volume, step.lambda, step.bisections
    );
    // bisection to relative width 1e-12 in λ ⇒ x accurate to ~1e-12 relative
    assert!(err < 1e-9, "max |x - x*| = {err}");
    assert!((step.volume - vol).abs() < 1e-9 * vol);
    assert!((step.lambda - lstar).abs() < 1e-9 * lstar);
    assert!(step.feasible);
    assert!(iters <= 10, "{iters} updates");
}

#[test]
fn oc_rejects_positive_sensitivity_with_clear_error() {
    let mut x = vec![0.5; 3];
    let err = oc_update(
        &OcSettings::default(),
        &mut x,
        &[0.0; 3],
        &[1.0; 3],
        &[-1.0, 0.5, -2.0],
        &[1.0; 3],
        1.0,
    )
    .unwrap_err();
    assert_eq!(
        err,
        OptError::OcPositiveSensitivity {
            index: 1,
            value: 0.5
        }
    );
    let msg = err.to_string();
    assert!(
        msg.contains("non-positive objective sensitivities") && msg.contains("df0[1] = 0.5"),
        "{msg}"
    );
    assert_eq!(x, vec![0.5; 3], "x must be unchanged on error");
}

#[test]
fn oc_inactive_and_infeasible_constraint() {
    // inactive: V larger than the volume at the upper move limits
    let mut x = vec![0.5; 4];
    let s = OcSettings {
        move_limit: 0.1,
        ..OcSettings::default()
    };
    let step = oc_update(
        &s, &mut x, &[0.0; 4], &[1.0; 4], &[-1.0; 4], &[1.0; 4], 10.0,
    )
    .unwrap();
    assert_eq!(step.lambda, 0.0);
    assert!(x.iter().all(|&v| (v - 0.6).abs() < 1e-15));
    // infeasible within the move limits: all at the lower move limit
    let mut x = vec![0.5; 4];
    let step = oc_update(&s, &mut x, &[0.0; 4], &[1.0; 4], &[-1.0; 4], &[1.0; 4], 0.1).unwrap();
    assert!(!step.feasible);
    assert!(x.iter().all(|&v| (v - 0.4).abs() < 1e-15));
}
