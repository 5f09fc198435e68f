//! Warm starts that fail: a warm start that is not converging hands over
//! to load stepping from the flat state after a few iterations instead of using up the
//! iteration limit, and the fallback reaches the same equilibrium as a cold solve.

mod common;

use common::max_distance;
use lce_fem::model::ShellModel;
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::solver::{NewtonSettings, SolveStatus, Start, StepLog};

fn strip() -> ShellModel {
    common::clamped_strip((60.0, 10.0), (60, 4), (-0.1, 0.0), 0.0)
}

fn band(model: &ShellModel, from: f64, to: f64) -> Vec<f64> {
    model
        .mesh
        .cell_centroids()
        .iter()
        .map(|c| if c[0] >= from && c[0] < to { 1.0 } else { 0.0 })
        .collect()
}

/// Warm start from the equilibrium of pattern `a` to pattern `b`, as the optimisation driver
/// does it (predictor with the factorisation held); returns the solve's step logs, its
/// equilibrium and that of a cold solve of `b`.
fn warm_then_cold(
    model: &ShellModel,
    a: (f64, f64),
    b: (f64, f64),
) -> (
    Vec<StepLog>,
    lce_fem::solver::Equilibrium,
    lce_fem::solver::Equilibrium,
) {
    // a tolerance two digits below the default, so that the equilibria can be compared to
    // 1e-6 (at 1e-8 an accepted state may sit up to ~1e-5 from the exact one on this strip)
    let settings = NewtonSettings {
        tolerance: 1e-10,
        ..Default::default()
    };
    let mut solver = EquilibriumSolver::new(model, settings).unwrap();
    let first = solver
        .solve(model, &band(model, a.0, a.1), Start::Cold, &mut |_| {})
        .unwrap();
    assert_eq!(first.status, SolveStatus::Converged);
    let mut logs = Vec::new();
    let start = Start::Warm {
        state: first.state,
        reuse_factorisation: true,
    };
    let warm = solver
        .solve(model, &band(model, b.0, b.1), start, &mut |s| {
            logs.push(s.clone())
        })
        .unwrap();
    // the reference: a cold solve converged far below the tolerance, so that the distance
    // measures the warm (or handed-over) solve's own error
    let tight = NewtonSettings {
        tolerance: 1e-12,
        ..settings
    };
    let cold = EquilibriumSolver::new(model, tight)
        .unwrap()
        .solve(model, &band(model, b.0, b.1), Start::Cold, &mut |_| {})
        .unwrap();
    (logs, warm, cold)
}

#[test]
fn a_diverging_warm_start_hands_over_to_load_stepping_early() {
    let model = strip();
    // from the fully lit strip (rolled up more than once) to a lit tip half: the full-load
    // Newton iteration from the rolled state does not converge (without the early hand-over
    // it used all 25 iterations and failed)
    let (logs, warm, cold) = warm_then_cold(&model, (0.0, 60.0), (30.0, 60.0));
    eprintln!(
        "first attempt: {} iterations, converged {}; then {} load steps",
        logs[0].residuals.len(),
        logs[0].converged,
        logs.len() - 1
    );
    assert!(!logs[0].converged);
    assert!(logs[0].residuals.len() <= 9, "{:?}", logs[0].residuals);
    assert!(
        logs.len() > 1,
        "no load stepping after the failed warm start"
    );
    assert_eq!(warm.status, SolveStatus::Converged);
    let d = max_distance(&warm.state, &cold.state);
    eprintln!("fallback against cold: {d:e}");
    assert!(d <= 1e-6, "fallback and cold solve differ by {d:e}");
}

#[test]
fn a_slow_but_converging_warm_start_is_kept() {
    let model = strip();
    // a large pattern change whose warm start converges in 10 iterations, its first three
    // residuals above the starting one: the hand-over rule (still above after eight) must
    // leave it alone
    let (logs, warm, cold) = warm_then_cold(&model, (20.0, 60.0), (0.0, 30.0));
    eprintln!(
        "warm start: {} iterations, converged {}: {:?}",
        logs[0].residuals.len(),
        logs[0].converged,
        logs[0].residuals
    );
    assert!(logs[0].converged && logs.len() == 1);
    let r = &logs[0].residuals;
    assert!(r.len() > 5);
    assert!(r[1..4].iter().all(|v| *v >= r[0]), "not a near miss: {r:?}");
    let d = max_distance(&warm.state, &cold.state);
    eprintln!("warm against cold: {d:e}");
    assert!(d <= 1e-6, "warm and cold solve differ by {d:e}");
}
