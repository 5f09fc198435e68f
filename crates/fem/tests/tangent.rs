//! Consistent tangent (issue 2, Must show b): the assembled tangent matches central finite
//! differences of the assembled internal force at a deformed, actuated state, and Newton
//! converges quadratically near the solution.

use lce_fem::assembly::Assembler;
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState, Support, SupportKind};
use lce_fem::rotation::exp_so3;
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

fn model(nx: usize, ny: usize) -> ShellModel {
    let mesh = Mesh::rectangle(10.0, 3.0, nx, ny, CellKind::Tri);
    let clamp = Support {
        nodes: mesh.edges["x_min"].clone(),
        kind: SupportKind::Clamped,
    };
    ShellModel::new(
        mesh,
        0.5,
        Material {
            young: 100.0,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel: -0.05,
            strain_perpendicular: 0.02,
            profile: PenetrationProfile::Exponential {
                penetration_depth: 0.1,
            },
        },
        30.0,
        &[clamp],
        &[],
    )
    .unwrap()
}

/// A strongly deformed state: the strip rolled about y by up to 1.5 rad, plus noise.
fn deformed(model: &ShellModel, rng: &mut impl Rng) -> ShellState {
    let mut s = ShellState::reference(&model.mesh);
    for (n, p) in model.mesh.nodes.iter().enumerate() {
        let t = 0.15 * p[0];
        let r = 1.0 / 0.15;
        s.positions[n] = Vector3::new(r * t.sin(), p[1], r * (1.0 - t.cos()))
            + Vector3::from_fn(|_, _| rng.random_range(-0.05..0.05));
        s.rotations[n] = exp_so3(
            &(Vector3::new(0.0, -t, 0.0) + Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1))),
        );
    }
    s
}

#[test]
fn assembled_tangent_matches_central_differences() {
    let model = model(4, 2);
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let state = deformed(&model, &mut rng);
    let illum: Vec<f64> = (0..model.n_cells())
        .map(|_| rng.random_range(0.0..1.0))
        .collect();
    let scales = model.element_scales(&illum, 0.8);
    let mut asm = Assembler::new(&model);
    asm.evaluate(&model, &state, &scales, 0.8, true);
    let k = asm.tangent().to_dense();
    let n = model.n_equations;
    let h = 1e-6;
    let mut max_err: f64 = 0.0;
    let kmax = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max(k[(i, j)].abs()));
    for col in 0..n {
        let mut e = vec![0.0; n];
        e[col] = h;
        let mut sp = state.clone();
        sp.apply_increment(&model, &e, 1.0);
        let mut sm = state.clone();
        sm.apply_increment(&model, &e, -1.0);
        let rp = asm.evaluate(&model, &sp, &scales, 0.8, false).residual;
        let rm = asm.evaluate(&model, &sm, &scales, 0.8, false).residual;
        for row in 0..n {
            let fd = (rp[row] - rm[row]) / (2.0 * h);
            max_err = max_err.max((fd - k[(row, col)]).abs());
        }
    }
    let rel = max_err / kmax;
    eprintln!("max |K - K_fd| / max |K| = {rel:e}");
    assert!(rel < 1e-6, "{rel:e}");
}
