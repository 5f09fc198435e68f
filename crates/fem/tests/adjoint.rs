//! Adjoint gradient of a probe position objective with respect to the illumination levels,
//! against central finite differences of converged equilibria.

mod common;

use lce_fem::model::{ShellModel, ShellState};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::sensitivity::{add_node_translation_gradient, illumination_gradient};
use lce_fem::solver::{NewtonSettings, SolveStatus, Start};
use rand::{Rng, SeedableRng};

fn strip(nx: usize, ny: usize, width: f64) -> ShellModel {
    common::clamped_strip((20.0, width), (nx, ny), (-0.05, 0.01), 10.0)
}

fn settings() -> NewtonSettings {
    NewtonSettings {
        load_steps: 4,
        tolerance: 1e-13,
        max_iterations: 40,
        ..Default::default()
    }
}

/// J = |x_tip - target|² / L²
fn objective(s: &ShellState, tip: usize, target: [f64; 3]) -> (f64, [f64; 3]) {
    let x = s.positions[tip];
    let d = [x[0] - target[0], x[1] - target[1], x[2] - target[2]];
    let l2 = 400.0;
    (
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / l2,
        [2.0 * d[0] / l2, 2.0 * d[1] / l2, 2.0 * d[2] / l2],
    )
}

fn check(model: ShellModel) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(17);
    let illum: Vec<f64> = (0..model.n_cells())
        .map(|_| rng.random_range(0.2..0.9))
        .collect();
    let tip = model
        .mesh
        .nearest_node([20.0, 0.0, 0.0], None)
        .unwrap()
        .node;
    let target = [15.0, 1.0, 8.0];
    let mut solver = EquilibriumSolver::new(&model, settings()).unwrap();
    let eq = solver
        .solve(&model, &illum, Start::Cold, &mut |_| {})
        .unwrap();
    assert_eq!(eq.status, SolveStatus::Converged);
    let (_, g) = objective(&eq.state, tip, target);
    let mut dj = vec![0.0; model.n_equations];
    add_node_translation_gradient(&model, tip, g, &mut dj);
    let grad = illumination_gradient(
        &model,
        &eq.state,
        &mut solver.newton.linear,
        &illum,
        1.0,
        &dj,
    )
    .unwrap();
    let gmax = grad.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for e in (0..model.n_cells()).step_by(model.n_cells() / 12 + 1) {
        let mut fd = [0.0; 2];
        for (k, sgn) in [1.0, -1.0].iter().enumerate() {
            let mut il = illum.clone();
            il[e] += sgn * h;
            let start = Start::Warm {
                state: eq.state.clone(),
                reuse_factorisation: false,
            };
            let eqp = EquilibriumSolver::new(&model, settings())
                .unwrap()
                .solve(&model, &il, start, &mut |_| {})
                .unwrap();
            assert_eq!(eqp.status, SolveStatus::Converged);
            fd[k] = objective(&eqp.state, tip, target).0;
        }
        let fd = (fd[0] - fd[1]) / (2.0 * h);
        if grad[e].abs() > 1e-3 * gmax {
            worst = worst.max((fd - grad[e]).abs() / grad[e].abs());
            checked += 1;
        }
    }
    eprintln!("adjoint vs FD: worst relative error {worst:e} over {checked} components");
    assert!(checked >= 5);
    assert!(worst < 1e-5, "{worst:e}");
}

#[test]
fn adjoint_gradient_matches_finite_differences_on_a_strip() {
    check(strip(12, 2, 3.0));
}

#[test]
fn adjoint_gradient_matches_finite_differences_on_a_wide_plate() {
    check(strip(6, 6, 20.0));
}
