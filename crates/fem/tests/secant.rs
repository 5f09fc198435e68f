//! Secant-accelerated chord steps (docs/theory.md §6): after a Newton step lands within the
//! window of the tolerance, Anderson-accelerated chord steps with the factorisation just made
//! finish the solve, so that the next tangent is assembled and factorised only at the
//! converged state. On a sequence of warm-started solves they must reach the same equilibria
//! as plain Newton (and as cold solves) with fewer factorisations.

mod common;

use common::max_distance;
use lce_fem::linear::SparseSolver;
use lce_fem::model::{ShellModel, ShellState};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::solver::{Equilibrium, NewtonSettings, SolveStatus, Start};

fn strip() -> ShellModel {
    common::clamped_strip((30.0, 4.0), (30, 2), (-0.1, 0.0), 0.0)
}

/// Pattern k: a lit root band whose edge moves outwards by a fraction of a cell per step, as
/// MMA iterates drift.
fn pattern(model: &ShellModel, k: usize) -> Vec<f64> {
    let edge = 10.0 + 0.4 * k as f64;
    model
        .mesh
        .cell_centroids()
        .iter()
        .map(|c| 1.0 / (1.0 + ((c[0] - edge) / 1.5).exp()))
        .collect()
}

/// Warm-started solve of pattern `k` from `start`, the equilibrium of pattern `from`, whose
/// factorisation is made afresh so that every variant starts from the same one.
fn warm_solve(
    model: &ShellModel,
    settings: NewtonSettings,
    start: &ShellState,
    from: usize,
    k: usize,
) -> (Equilibrium, usize, usize) {
    let mut solver = EquilibriumSolver::new(model, settings).unwrap();
    solver
        .factorise_tangent_at(model, start, &pattern(model, from))
        .unwrap();
    let before = solver.newton.linear.timings().factorisations;
    let mut final_reference = 0.0;
    let warm = Start::Warm {
        state: start.clone(),
        reuse_factorisation: true,
    };
    let eq = solver
        .solve(model, &pattern(model, k), warm, &mut |log| {
            final_reference = log.reference
        })
        .unwrap();
    assert_eq!(eq.status, SolveStatus::Converged);
    assert_eq!(
        eq.load_steps, 1,
        "pattern {k}: the warm start must not fall back"
    );
    // the accepted state meets the tolerance, |r| ≤ tol · max(λ|f_ref|, √Σ|f_e|²)
    let scales = model.element_scales(&pattern(model, k), 1.0);
    let ev = solver
        .shell
        .assembler
        .evaluate(model, &eq.state, &scales, 1.0, false);
    let r = ev.residual.iter().map(|v| v * v).sum::<f64>().sqrt();
    let bound = settings.tolerance * final_reference.max(ev.element_force_norm);
    assert!(r <= bound, "pattern {k}: residual {r:e} above {bound:e}");
    (
        eq,
        solver.newton.linear.timings().factorisations - before,
        solver.newton.total_secant_steps,
    )
}

/// Plain Newton at a tolerance two digits below the default, so that equilibria compare to
/// 1e-6.
fn plain() -> NewtonSettings {
    NewtonSettings {
        tolerance: 1e-10,
        secant_steps: 0,
        ..Default::default()
    }
}

/// The cold-solved (plain Newton) equilibrium of pattern `k`.
fn cold(model: &ShellModel, k: usize) -> ShellState {
    EquilibriumSolver::new(model, plain())
        .unwrap()
        .solve(model, &pattern(model, k), Start::Cold, &mut |_| {})
        .unwrap()
        .state
}

#[test]
fn secant_steps_reach_the_same_equilibria_with_fewer_factorisations() {
    let model = strip();
    let plain = plain();
    let secant = NewtonSettings {
        secant_steps: 6,
        ..plain
    };
    let mut state = cold(&model, 0);
    let (mut f_plain, mut f_secant, mut steps) = (0, 0, 0);
    for k in 1..8 {
        let (a, fa, sa) = warm_solve(&model, plain, &state, k - 1, k);
        let (b, fb, sb) = warm_solve(&model, secant, &state, k - 1, k);
        assert_eq!(sa, 0);
        let (d_plain, d_cold) = (
            max_distance(&a.state, &b.state),
            max_distance(&b.state, &cold(&model, k)),
        );
        assert!(
            d_plain < 1e-6 && d_cold < 1e-6,
            "pattern {k}: {d_plain:e} {d_cold:e}"
        );
        eprintln!(
            "pattern {k}: factorisations {fa} plain, {fb} with {sb} secant steps; final residuals {:.1e} / {:.1e}",
            a.final_residual, b.final_residual
        );
        f_plain += fa;
        f_secant += fb;
        steps += sb;
        state = a.state;
    }
    eprintln!("factorisations: {f_plain} plain, {f_secant} with {steps} secant steps");
    assert!(steps > 0, "no secant step was taken");
    assert!(f_secant < f_plain, "{f_secant} against {f_plain}");
}

#[test]
fn a_closed_window_leaves_plain_newton_unchanged() {
    let model = strip();
    let plain = plain();
    let closed = NewtonSettings {
        secant_steps: 6,
        secant_window: 0.0,
        ..plain
    };
    let start = cold(&model, 0);
    let (a, fa, _) = warm_solve(&model, plain, &start, 0, 1);
    let (b, fb, sb) = warm_solve(&model, closed, &start, 0, 1);
    assert_eq!(sb, 0);
    assert_eq!(fa, fb);
    assert_eq!(a.iterations, b.iterations);
    assert_eq!(a.state, b.state);
}

#[test]
fn steps_that_do_not_converge_hand_back_to_newton() {
    // a window wide enough to try the steps from far-off iterates, where the chord map with
    // a stale factorisation diverges: the best iterate is kept and Newton goes on from it,
    // to the same equilibrium as a cold solve
    let model = strip();
    let wide = NewtonSettings {
        secant_steps: 6,
        secant_window: 0.5,
        ..plain()
    };
    let start = cold(&model, 0);
    let (eq, factorisations, steps) = warm_solve(&model, wide, &start, 0, 12);
    let d = max_distance(&eq.state, &cold(&model, 12));
    eprintln!("pattern 12 from 0: {factorisations} factorisations, {steps} secant steps, {d:e} from the cold solve");
    // more steps than one run allows: an earlier run ended without converging and Newton
    // took over from its best iterate (10 steps in 3 factorised iterations when written)
    assert!(steps > wide.secant_steps, "{steps} secant steps");
    assert!(d < 1e-6, "{d:e}");
}
