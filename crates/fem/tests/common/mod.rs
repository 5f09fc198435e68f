//! Test models shared by the integration tests of `lce-fem`.

// each test file is its own crate and uses a part of these
#![allow(dead_code)]

use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState, Support, SupportKind};
use lce_fem::section::{Actuation, Material, PenetrationProfile};

/// A strip `length` × `width` of triangles (`nx` × `ny` cells), clamped at x = 0: thickness 1,
/// E = 1, ν = 0.3, exponential light profile with penetration depth 0.1, spontaneous strains
/// (`strain_parallel`, `strain_perpendicular`) about a director at `director_deg` from x.
pub fn clamped_strip(
    (length, width): (f64, f64),
    (nx, ny): (usize, usize),
    (strain_parallel, strain_perpendicular): (f64, f64),
    director_deg: f64,
) -> ShellModel {
    let mesh = Mesh::rectangle(length, width, nx, ny, CellKind::Tri);
    let clamp = Support {
        nodes: mesh.node_sets["x_min"].clone(),
        kind: SupportKind::Clamped,
    };
    shell(
        mesh,
        (strain_parallel, strain_perpendicular),
        director_deg,
        &[clamp],
    )
}

/// The shell of `clamped_strip` on any mesh and supports: thickness 1, E = 1, ν = 0.3,
/// exponential light profile with penetration depth 0.1.
pub fn shell(
    mesh: Mesh,
    (strain_parallel, strain_perpendicular): (f64, f64),
    director_deg: f64,
    supports: &[Support],
) -> ShellModel {
    ShellModel::new(
        mesh,
        1.0,
        Material {
            young: 1.0,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel,
            strain_perpendicular,
            profile: PenetrationProfile::Exponential {
                penetration_depth: 0.1,
            },
        },
        director_deg,
        supports,
        &[],
    )
    .unwrap()
}

/// The largest distance between corresponding nodes of two states.
pub fn max_distance(a: &ShellState, b: &ShellState) -> f64 {
    a.positions
        .iter()
        .zip(&b.positions)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

/// The Newton settings of the adjoint checks: equilibria converged far below the finite
/// differences' step, so that the differences carry no solver noise.
pub fn adjoint_settings() -> lce_fem::solver::NewtonSettings {
    lce_fem::solver::NewtonSettings {
        load_steps: 4,
        tolerance: 1e-13,
        max_iterations: 40,
        ..Default::default()
    }
}

/// J = |x_tip − target|² / L² with L = 20, and ∂J/∂x_tip.
pub fn tip_objective(s: &ShellState, tip: usize, target: [f64; 3]) -> (f64, [f64; 3]) {
    let x = s.positions[tip];
    let d = [x[0] - target[0], x[1] - target[1], x[2] - target[2]];
    let l2 = 400.0;
    (
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / l2,
        [2.0 * d[0] / l2, 2.0 * d[1] / l2, 2.0 * d[2] / l2],
    )
}

/// The adjoint gradient of `tip_objective` (tip the node nearest (20, 0, 0), target
/// (15, 1, 8)) against central differences (step 1e-5) of warm-started equilibria.
pub struct AdjointCheck {
    pub gradient: Vec<f64>,
    /// Largest relative error over the sampled components above 1e-3 of the largest.
    pub worst: f64,
    /// How many sampled components were compared.
    pub checked: usize,
    /// ∂J/∂u of the equilibrium, the adjoint's right-hand side.
    pub dj_du: Vec<f64>,
    pub state: ShellState,
    /// The solver of the equilibrium, holding its factorised tangent.
    pub solver: lce_fem::multilevel::EquilibriumSolver,
}

/// Runs the check of [`AdjointCheck`] at the illumination `illum`, sampling every
/// (n / `samples` + 1)-th cell.
pub fn adjoint_against_differences(
    model: &ShellModel,
    illum: &[f64],
    samples: usize,
) -> AdjointCheck {
    use lce_fem::multilevel::EquilibriumSolver;
    use lce_fem::sensitivity::{add_node_translation_gradient, illumination_gradient};
    use lce_fem::solver::{SolveStatus, Start};
    let tip = model
        .mesh
        .nearest_node([20.0, 0.0, 0.0], None)
        .unwrap()
        .node;
    let target = [15.0, 1.0, 8.0];
    let mut solver = EquilibriumSolver::new(model, adjoint_settings()).unwrap();
    let eq = solver
        .solve(model, illum, Start::Cold, &mut |_| {})
        .unwrap();
    assert_eq!(eq.status, SolveStatus::Converged);
    let (_, g) = tip_objective(&eq.state, tip, target);
    let mut dj_du = vec![0.0; model.n_equations];
    add_node_translation_gradient(model, tip, g, &mut dj_du);
    let gradient = illumination_gradient(
        model,
        &eq.state,
        &mut solver.newton.linear,
        illum,
        1.0,
        &dj_du,
    )
    .unwrap();
    let gmax = gradient.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for e in (0..model.n_cells()).step_by(model.n_cells() / samples + 1) {
        let mut fd = [0.0; 2];
        for (k, sgn) in [1.0, -1.0].iter().enumerate() {
            let mut il = illum.to_vec();
            il[e] += sgn * h;
            let start = Start::Warm {
                state: eq.state.clone(),
                reuse_factorisation: false,
            };
            let eqp = EquilibriumSolver::new(model, adjoint_settings())
                .unwrap()
                .solve(model, &il, start, &mut |_| {})
                .unwrap();
            assert_eq!(eqp.status, SolveStatus::Converged);
            fd[k] = tip_objective(&eqp.state, tip, target).0;
        }
        let fd = (fd[0] - fd[1]) / (2.0 * h);
        if gradient[e].abs() > 1e-3 * gmax {
            worst = worst.max((fd - gradient[e]).abs() / gradient[e].abs());
            checked += 1;
        }
    }
    AdjointCheck {
        gradient,
        worst,
        checked,
        dj_du,
        state: eq.state,
        solver,
    }
}
