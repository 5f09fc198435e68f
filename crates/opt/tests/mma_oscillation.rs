//! Oscillation regression tests: MMA on two unconstrained quadratics that it
//! is known *not* to solve in 20 iterations (mmapy's `mma_function` and
//! `mma_function2` examples).
//!
//! What they show: MMA's separable approximation p/(U−x) + q/(x−L) has no
//! information on the curvature of f; after a few overshoots the
//! oscillation rule (γ = 0.7) pulls the asymptotes in until they sit at the
//! minimum distance asy_min·Δ = 0.01·99 = 0.99 from x. From then on the
//! approximation's minimiser lies beyond the move bound
//! β = x + (1 − albefa)·0.99 = x + 0.891 (resp. below α), so the iterate
//! jumps across the optimum by exactly 0.891 per iteration: a period-2 limit
//! cycle. (GCMMA's conservative inner loop, not implemented here, is the
//! cure.) The tests pin the whole trajectory to mmapy's logged one — an
//! independent implementation of the same 2007-note rules — and assert the
//! limit cycle, so any change to the asymptote/move-limit rules shows up.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use lce_opt::mma::{MmaSettings, MmaState};

/// mmapy `examples/mma_function.log` (4 printed decimals).
const MMAPY_F1: [f64; 20] = [
    45.5500, 90.1000, 36.6400, 74.0620, 47.8666, 66.2034, 53.3676, 44.3826, 55.1646, 47.6172,
    52.9004, 49.2022, 51.7909, 49.9788, 51.2335, 50.3425, 49.4515, 50.5207, 49.6297, 50.5207,
];

/// mmapy `examples/mma_function2.log` (4 printed decimals).
const MMAPY_F2: [[f64; 2]; 20] = [
    [20.8000, 20.8000],
    [40.6000, 40.6000],
    [60.4000, 20.8000],
    [40.6000, 40.6000],
    [60.4000, 20.8000],
    [40.6000, 39.1368],
    [60.4000, 26.3010],
    [44.9971, 17.3160],
    [55.7791, 28.0980],
    [48.2317, 20.5506],
    [53.5149, 25.8338],
    [49.8167, 22.1356],
    [52.4054, 24.7243],
    [50.5933, 26.5365],
    [49.3248, 24.3619],
    [50.8470, 25.8841],
    [49.7815, 24.8186],
    [50.6725, 25.7096],
    [49.7815, 24.8186],
    [50.6725, 25.7096],
];

/// Tolerance against the logs: they print 4 decimals (±5e-5); the
/// subproblems are 1-D/2-D and solved to ~1e-14 here and to mmapy's
/// epsimin = 1e-7 there, so 1e-3 leaves ample room yet catches any rule
/// change (which moves iterates by ≥ 0.1).
const LOG_TOL: f64 = 1e-3;

#[test]
fn quadratic_1d_limit_cycle_matches_mmapy() {
    // min (x − 50)² + 25, x ∈ [1, 100], x0 = 1, move 1.0, one dummy
    // constraint g = 0 with zero gradient (as in mmapy).
    let mut settings = MmaSettings::new(1);
    settings.move_limit = 1.0;
    let mut state = MmaState::new(1, 1);
    let mut x = vec![1.0];
    let mut traj = Vec::new();
    for _ in 0..20 {
        let f0 = (x[0] - 50.0f64).powi(2) + 25.0;
        let df0 = [2.0 * (x[0] - 50.0)];
        state
            .update(
                &settings,
                &mut x,
                &[1.0],
                &[100.0],
                f0,
                &df0,
                &[0.0],
                &[0.0],
            )
            .unwrap();
        traj.push(x[0]);
    }
    eprintln!("1-D trajectory: {traj:?}");
    for (k, (&ours, &theirs)) in traj.iter().zip(&MMAPY_F1).enumerate() {
        assert!(
            (ours - theirs).abs() < LOG_TOL,
            "iteration {}: {ours} vs mmapy {theirs}",
            k + 1
        );
    }
    // not converged: period-2 cycle of amplitude 0.9 · 0.01 · 99 = 0.891
    let (a, b, c) = (traj[17], traj[18], traj[19]);
    assert!((a - c).abs() < 1e-9, "x18 = {a}, x20 = {c}");
    assert!(
        ((a - b).abs() - 0.891).abs() < 1e-9,
        "jump {}",
        (a - b).abs()
    );
    assert!((c - 50.0).abs() > 0.4, "unexpectedly converged: {c}");
    // the last subproblem's asymptotes sat at their minimum distance from its
    // expansion point x19
    let xk = state.x_old1[0];
    assert!((xk - b).abs() < 1e-12);
    assert!((state.upp[0] - xk - 0.99).abs() < 1e-9 && (xk - state.low[0] - 0.99).abs() < 1e-9);
}

#[test]
fn quadratic_2d_limit_cycle_matches_mmapy() {
    // min (x1 − 50)² + (x2 − 25)² + 25, x ∈ [1, 100]², x0 = (1, 1), move 0.2.
    // (mmapy's driver aliases the dummy constraint's gradient to df0; with a
    // zero constraint value that changes iterates by < 1e-8, so the intended
    // zero gradient is used here.)
    let mut settings = MmaSettings::new(1);
    settings.move_limit = 0.2;
    let mut state = MmaState::new(2, 1);
    let mut x = vec![1.0, 1.0];
    let f = |x: &[f64]| (x[0] - 50.0f64).powi(2) + (x[1] - 25.0f64).powi(2) + 25.0;
    let mut traj = Vec::new();
    for _ in 0..20 {
        let df0 = [2.0 * (x[0] - 50.0), 2.0 * (x[1] - 25.0)];
        let f0 = f(&x);
        state
            .update(
                &settings,
                &mut x,
                &[1.0; 2],
                &[100.0; 2],
                f0,
                &df0,
                &[0.0],
                &[0.0; 2],
            )
            .unwrap();
        traj.push([x[0], x[1]]);
    }
    eprintln!("2-D trajectory: {traj:?}");
    for (k, (ours, theirs)) in traj.iter().zip(&MMAPY_F2).enumerate() {
        for i in 0..2 {
            assert!(
                (ours[i] - theirs[i]).abs() < LOG_TOL,
                "iteration {}: {ours:?} vs mmapy {theirs:?}",
                k + 1
            );
        }
    }
    // move limit 0.2·99 = 19.8 binds in the first iterations
    assert!((traj[0][0] - 20.8).abs() < 1e-9 && (traj[0][1] - 20.8).abs() < 1e-9);
    // final period-2 cycle, f still ≈ 25.96 (optimum 25)
    for i in 0..2 {
        assert!((traj[17][i] - traj[19][i]).abs() < 1e-9);
        assert!(((traj[18][i] - traj[19][i]).abs() - 0.891).abs() < 1e-9);
    }
    let f_end = f(&traj[19]);
    assert!((f_end - 25.9557).abs() < 1e-3, "f = {f_end}");
}
