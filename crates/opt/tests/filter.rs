//! Density filter: partition of unity, constant preservation, exact
//! transpose, identity limit, and a 1e5-point build.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use lce_opt::filter::DensityFilter;
use lce_opt::OptError;
use rand::{rngs::StdRng, Rng, SeedableRng};

/// Irregular point cloud on a curved shell patch (a cylinder section), with
/// random areas: nothing structured about it.
fn cloud(n: usize, seed: u64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut r = StdRng::seed_from_u64(seed);
    let pts = (0..n)
        .map(|_| {
            let th: f64 = 1.5 * r.random::<f64>();
            let z: f64 = 2.0 * r.random::<f64>();
            [th.cos(), th.sin(), z]
        })
        .collect();
    let areas = (0..n).map(|_| 0.5 + r.random::<f64>()).collect();
    (pts, areas)
}

#[test]
fn weights_sum_to_one_and_constants_are_preserved() {
    let (pts, areas) = cloud(3000, 1);
    let f = DensityFilter::new(&pts, &areas, 0.15).unwrap();
    assert_eq!(f.len(), 3000);
    let mut worst: f64 = 0.0;
    for e in 0..f.len() {
        let s: f64 = f.row(e).map(|(_, w)| w).sum();
        worst = worst.max((s - 1.0).abs());
        assert!(f.row(e).all(|(_, w)| w > 0.0));
        assert!(
            f.row(e).any(|(j, _)| j == e),
            "row {e} lacks its own element"
        );
    }
    // a row sum is ~50 terms of O(1/50): rounding ~1e-16 each
    assert!(worst < 1e-14, "max |Σ_j F_ej − 1| = {worst}");
    let x = vec![0.37; f.len()];
    let mut out = vec![0.0; f.len()];
    f.apply(&x, &mut out);
    let dev = out.iter().map(|v| (v - 0.37).abs()).fold(0.0, f64::max);
    assert!(dev < 1e-14, "constant field changed by {dev}");
    eprintln!(
        "filter: n = 3000, nnz = {}, max row-sum error {worst:.1e}, constant error {dev:.1e}",
        f.nnz()
    );
}

#[test]
fn transpose_passes_dot_product_test() {
    let (pts, areas) = cloud(5000, 2);
    let f = DensityFilter::new(&pts, &areas, 0.12).unwrap();
    let mut r = StdRng::seed_from_u64(9);
    let mut worst: f64 = 0.0;
    for _ in 0..5 {
        let x: Vec<f64> = (0..f.len()).map(|_| r.random::<f64>() - 0.5).collect();
        let y: Vec<f64> = (0..f.len()).map(|_| r.random::<f64>() - 0.5).collect();
        let (mut fx, mut fty) = (vec![0.0; f.len()], vec![0.0; f.len()]);
        f.apply(&x, &mut fx);
        f.apply_transpose(&y, &mut fty);
        let a: f64 = fx.iter().zip(&y).map(|(p, q)| p * q).sum();
        let b: f64 = x.iter().zip(&fty).map(|(p, q)| p * q).sum();
        let scale: f64 = fx.iter().zip(&y).map(|(p, q)| (p * q).abs()).sum();
        worst = worst.max((a - b).abs() / scale);
    }
    eprintln!("filter dot-product test: max |<Fx,y> − <x,Fᵀy>| / Σ|Fx·y| = {worst:.2e}");
    // same products summed in a different order: relative 1e-15 expected
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn small_radius_gives_identity_and_bad_radius_is_rejected() {
    let (pts, areas) = cloud(500, 3);
    let f = DensityFilter::new(&pts, &areas, 1e-9).unwrap();
    assert_eq!(f.nnz(), 500);
    let x: Vec<f64> = (0..500).map(|i| i as f64).collect();
    let mut out = vec![0.0; 500];
    // identity up to the rounding of (w A x)/(w A): a few ulp
    let close = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(p, q)| (p - q).abs() <= 4.0 * f64::EPSILON * q.abs())
    };
    f.apply(&x, &mut out);
    assert!(close(&out, &x));
    f.apply_transpose(&x, &mut out);
    assert!(close(&out, &x));
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            DensityFilter::new(&pts, &areas, r),
            Err(OptError::InvalidParameter { name: "radius", .. })
        ));
    }
    assert!(matches!(
        DensityFilter::new(&pts, &areas[..10], 0.1),
        Err(OptError::DimensionMismatch { .. })
    ));
}

#[test]
fn hat_weights_match_definition() {
    // three collinear points, unit areas except the last
    let pts = [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.2, 0.0, 0.0]];
    let areas = [1.0, 1.0, 2.0];
    let f = DensityFilter::new(&pts, &areas, 1.0).unwrap();
    // row 1: w = (0.5, 1.0, 0.3) · A = (0.5, 1.0, 0.6), sum 2.1
    let row: Vec<(usize, f64)> = f.row(1).collect();
    let expect = [(0, 0.5 / 2.1), (1, 1.0 / 2.1), (2, 0.6 / 2.1)];
    for ((j, w), (je, we)) in row.iter().zip(expect) {
        assert_eq!(*j, je);
        assert!((w - we).abs() < 1e-15);
    }
    // row 0 does not reach point 2 (distance 1.2 > r)
    assert_eq!(f.row(0).count(), 2);
}

#[test]
fn builds_a_1e5_point_filter() {
    // 1e5 points on a 2×2 shell patch, radius ≈ 2.5 × spacing (~20 neighbours)
    let (pts, areas) = cloud(100_000, 4);
    let t = std::time::Instant::now();
    let f = DensityFilter::new(&pts, &areas, 0.02).unwrap();
    let built = t.elapsed();
    let x = vec![1.0; f.len()];
    let mut out = vec![0.0; f.len()];
    f.apply(&x, &mut out);
    assert!(out.iter().all(|v| (v - 1.0).abs() < 1e-14));
    eprintln!(
        "filter: 1e5 points, nnz = {} ({:.1} per row), built in {built:?}",
        f.nnz(),
        f.nnz() as f64 / 1e5
    );
}
