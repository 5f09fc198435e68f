//! The second-order predictor of warm-started solves (docs/theory.md §6): on a sequence of
//! patterns that oscillates about a mean, as MMA's do near an optimum, the remembered
//! second-order correction cuts the residual after the predictor, the solves need fewer
//! Newton iterations, and they converge to the same equilibria as cold solves.

mod common;

use common::max_distance;
use lce_fem::model::ShellModel;
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::solver::{NewtonSettings, SolveStatus, Start};

fn strip() -> ShellModel {
    common::clamped_strip((30.0, 4.0), (30, 2), (-0.1, 0.0), 0.0)
}

/// Pattern k: a lit root band whose edge cells move back and forth (the sign of the
/// perturbation alternates), like an MMA iterate cycling about its optimum.
fn pattern(model: &ShellModel, k: usize) -> Vec<f64> {
    let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
    model
        .mesh
        .cell_centroids()
        .iter()
        .map(|c| {
            let base = if c[0] < 12.0 { 1.0 } else { 0.0 };
            let wiggle = 0.15 * sign * (-((c[0] - 12.0) / 3.0).powi(2)).exp();
            (base + wiggle).clamp(0.0, 1.0)
        })
        .collect()
}

#[test]
fn second_order_predictor_cuts_the_predictor_residual_and_iterations() {
    let model = strip();
    // without the secant steps, which would finish both variants' last iterations alike
    // (crates/fem/tests/secant.rs tests those): the predictor's effect shows in the count of
    // Newton iterations
    let settings = NewtonSettings {
        tolerance: 1e-10,
        secant_steps: 0,
        ..Default::default()
    };
    let mut solver = EquilibriumSolver::new(&model, settings).unwrap();
    let first = solver
        .solve(&model, &pattern(&model, 0), Start::Cold, &mut |_| {})
        .unwrap();
    assert_eq!(first.status, SolveStatus::Converged);
    let mut state = first.state;
    let mut checks = Vec::new();
    let (mut with_memory, mut without_memory) = (0, 0);
    for k in 1..8 {
        let illum = pattern(&model, k);
        let warm = || Start::Warm {
            state: state.clone(),
            reuse_factorisation: true,
        };
        // the same warm start without the memory, with the factorisation the solver holds
        let mut plain = EquilibriumSolver::new(&model, settings).unwrap();
        std::mem::swap(&mut plain.newton.linear, &mut solver.newton.linear);
        let reference = plain.solve(&model, &illum, warm(), &mut |_| {}).unwrap();
        // restore the factorisation the warm start begins with (the previous equilibrium's)
        solver
            .factorise_tangent_at(&model, &state, &pattern(&model, k - 1))
            .unwrap();
        let eq = solver.solve(&model, &illum, warm(), &mut |_| {}).unwrap();
        assert_eq!(eq.status, SolveStatus::Converged);
        assert_eq!(eq.load_steps, 1, "the warm start must not fall back");
        // the same equilibrium as without the memory and as a cold solve
        let cold = EquilibriumSolver::new(&model, settings)
            .unwrap()
            .solve(&model, &illum, Start::Cold, &mut |_| {})
            .unwrap();
        let d_ref = max_distance(&eq.state, &reference.state);
        let d_cold = max_distance(&eq.state, &cold.state);
        assert!(d_ref < 1e-6 && d_cold < 1e-6, "{d_ref:e} {d_cold:e}");
        if k >= 2 {
            let c = solver
                .newton
                .last_predictor
                .expect("a memory from the previous solve");
            checks.push((c.first_order, c.corrected));
            with_memory += eq.iterations;
            without_memory += reference.iterations;
        }
        state = eq.state;
    }
    eprintln!(
        "predictor residuals (first order, corrected): {checks:?}; Newton iterations \
         {with_memory} with the memory, {without_memory} without"
    );
    for (a, b) in &checks {
        assert!(b < &(0.5 * a), "corrected {b:e} against first order {a:e}");
    }
    assert!(with_memory < without_memory);
}
