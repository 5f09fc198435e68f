//! Smoothed Heaviside projection: values at 0, η, 1 and the derivative
//! against central finite differences.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use lce_opt::projection::{Continuation, HeavisideProjection};

#[test]
fn endpoint_and_threshold_values() {
    for &(eta, beta) in &[
        (0.5, 1.0),
        (0.5, 8.0),
        (0.3, 16.0),
        (0.7, 64.0),
        (0.5, 512.0),
    ] {
        let p = HeavisideProjection::new(eta, beta).unwrap();
        let (t0, t1) = ((beta * eta).tanh(), (beta * (1.0 - eta)).tanh());
        assert!(p.value(0.0).abs() < 1e-15, "P(0) = {}", p.value(0.0));
        assert!(
            (p.value(1.0) - 1.0).abs() < 1e-15,
            "P(1) = {}",
            p.value(1.0)
        );
        assert!((p.value(eta) - t0 / (t0 + t1)).abs() < 1e-15);
        // slice API agrees with the scalar one
        let xs = [0.0, eta, 1.0];
        let mut out = [0.0; 3];
        p.project(&xs, &mut out);
        assert_eq!(out, [p.value(0.0), p.value(eta), p.value(1.0)]);
    }
    // η = 0.5: P(η) = 1/2 for every β
    assert!((HeavisideProjection::new(0.5, 37.0).unwrap().value(0.5) - 0.5).abs() < 1e-15);
}

#[test]
fn derivative_matches_central_differences() {
    let xs: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
    for &(eta, beta) in &[(0.5, 1.0), (0.4, 8.0), (0.6, 32.0)] {
        let p = HeavisideProjection::new(eta, beta).unwrap();
        let mut d = vec![0.0; xs.len()];
        p.derivative(&xs, &mut d);
        let h = 1e-6;
        for (x, dx) in xs.iter().zip(&d) {
            let fd = (p.value(x + h) - p.value(x - h)) / (2.0 * h);
            // central difference error ≈ h² P'''/6 ≤ 1e-12 β³ plus rounding
            // 1e-16/h: relative tolerance 1e-6 against max(1, |P'|)
            assert!(
                (fd - dx).abs() < 1e-6 * dx.abs().max(1.0),
                "η={eta} β={beta} x={x}: fd {fd} vs {dx}"
            );
        }
    }
}

#[test]
fn invalid_parameters_and_continuation() {
    assert!(HeavisideProjection::new(1.5, 1.0).is_err());
    assert!(HeavisideProjection::new(0.5, 0.0).is_err());
    let c = Continuation {
        beta_start: 1.0,
        beta_max: 20.0,
        factor: 2.0,
        ..Continuation::default()
    };
    let mut seq = vec![c.beta_start];
    while let Some(b) = c.next_beta(*seq.last().unwrap()) {
        seq.push(b);
    }
    assert_eq!(seq, vec![1.0, 2.0, 4.0, 8.0, 16.0, 20.0]);
    assert!(!c.should_raise(5, 1e-3));
    assert!(c.should_raise(20, 1e-3));
    assert!(!c.should_raise(20, 0.1));
    assert!(c.should_raise(50, 0.1));
}
