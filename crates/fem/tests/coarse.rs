//! The coarse-mesh start of cold solves (docs/theory.md §6): its maps between the meshes
//! (exact for rigid motions and affine fields, the Hermite midpoint on a bent edge, the lit
//! area kept), and cold solves started from it reach the load-stepped equilibrium, falling
//! back to load stepping when the start is poor.

mod common;

use common::{clamped_strip, max_distance};
use lce_fem::coarse::CoarseLevel;
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState, Support, SupportKind};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::rotation::exp_so3;
use lce_fem::solver::{Equilibrium, NewtonSettings, SolveStatus, Start};
use nalgebra::{Matrix3, Vector3};

fn model(mesh: Mesh, strain: f64, supports: &[Support]) -> ShellModel {
    common::shell(mesh, (strain, 0.0), 0.0, supports)
}

/// Unsupported 16 × 8 and 8 × 4 strips of 8 × 2 (the maps only).
fn nested_pair() -> (ShellModel, ShellModel) {
    let fine = model(Mesh::rectangle(8.0, 2.0, 16, 8, CellKind::Tri), -0.1, &[]);
    let coarse = model(Mesh::rectangle(8.0, 2.0, 8, 4, CellKind::Tri), -0.1, &[]);
    (fine, coarse)
}

fn start(fine: &ShellModel, coarse: ShellModel) -> CoarseLevel {
    CoarseLevel::new(fine, coarse).expect("a coarsening")
}

/// The coarse state x = f(X), R = g(X) at every coarse node.
fn coarse_state(
    coarse: &ShellModel,
    f: impl Fn(Vector3<f64>) -> Vector3<f64>,
    g: impl Fn(Vector3<f64>) -> Matrix3<f64>,
) -> ShellState {
    let mut s = ShellState::reference(&coarse.mesh);
    for (n, p) in coarse.mesh.nodes.iter().enumerate() {
        let x = Vector3::from(*p);
        s.positions[n] = f(x);
        s.rotations[n] = g(x);
    }
    s
}

#[test]
fn prolongation_reproduces_rigid_motions_and_affine_displacements() {
    let (fine, coarse) = nested_pair();
    let cs = start(&fine, coarse.clone());
    let r = exp_so3(&Vector3::new(0.7, -1.9, 0.4));
    let c = Vector3::new(1.5, -2.0, 0.25);
    let rigid = cs.prolongate(&fine, &coarse_state(&coarse, |x| r * x + c, |_| r));
    let a = Matrix3::new(0.1, -0.2, 0.0, 0.05, 0.3, 0.0, 0.2, -0.1, 0.0);
    let affine = cs.prolongate(
        &fine,
        &coarse_state(&coarse, |x| x + a * x + c, |_| Matrix3::identity()),
    );
    let (mut e_rigid, mut e_rot, mut e_affine) = (0.0f64, 0.0f64, 0.0f64);
    for (n, p) in fine.mesh.nodes.iter().enumerate() {
        let x = Vector3::from(*p);
        e_rigid = e_rigid.max((rigid.positions[n] - (r * x + c)).norm());
        e_rot = e_rot.max((rigid.rotations[n] - r).norm());
        e_affine = e_affine.max((affine.positions[n] - (x + a * x + c)).norm());
        assert!((affine.rotations[n] - Matrix3::identity()).norm() < 1e-14);
    }
    assert!(
        e_rigid < 1e-13 && e_rot < 1e-13 && e_affine < 1e-13,
        "{e_rigid:e} {e_rot:e} {e_affine:e}"
    );
}

#[test]
fn prolongation_puts_the_midpoints_of_a_bent_strip_on_its_arc() {
    // the strip bent about y into a circle of curvature k: x = (sin ks/k, y, (1 - cos ks)/k),
    // nodal rotation about y by -ks
    let (fine, coarse) = nested_pair();
    let cs = start(&fine, coarse.clone());
    let k = 0.4;
    let arc =
        |x: Vector3<f64>| Vector3::new((k * x[0]).sin() / k, x[1], (1.0 - (k * x[0]).cos()) / k);
    let turn = |x: Vector3<f64>| exp_so3(&Vector3::new(0.0, -k * x[0], 0.0));
    let s = cs.prolongate(&fine, &coarse_state(&coarse, arc, turn));
    // coarse cells are 1 long in x: linear interpolation would miss the arc by the sagitta
    let sagitta = k / 8.0;
    let mut worst = 0.0f64;
    for (n, p) in fine.mesh.nodes.iter().enumerate() {
        let x = Vector3::from(*p);
        worst = worst.max((s.positions[n] - arc(x)).norm());
        assert!((s.rotations[n] - turn(x)).norm() < 1e-12);
    }
    eprintln!("largest distance to the arc {worst:e}, sagitta {sagitta:e}");
    assert!(worst < 1e-2 * sagitta, "{worst:e} against {sagitta:e}");
}

#[test]
fn restriction_keeps_the_lit_area() {
    let (fine, coarse) = nested_pair();
    let cs = start(&fine, coarse.clone());
    let level: Vec<f64> = (0..fine.n_cells())
        .map(|i| ((i * 7919) % 13) as f64 / 12.0)
        .collect();
    let coarse_level = cs.restrict(&level);
    let lit = |m: &ShellModel, l: &[f64]| -> f64 {
        m.mesh.cell_areas().iter().zip(l).map(|(a, l)| a * l).sum()
    };
    let (f, c) = (lit(&fine, &level), lit(&coarse, &coarse_level));
    assert!((f - c).abs() < 1e-12 * f, "{f} {c}");
    assert!(coarse_level.iter().all(|l| (0.0..=1.0).contains(l)));
}

/// A 60 × 10 strip clamped at x = 0 with a lit band over its root half.
fn pinch_strip(nx: usize, ny: usize, strain: f64) -> (ShellModel, Vec<f64>) {
    let m = if strain == -0.1 {
        clamped_strip((60.0, 10.0), (nx, ny), (strain, 0.0), 0.0)
    } else {
        let mesh = Mesh::rectangle(60.0, 10.0, nx, ny, CellKind::Tri);
        let clamp = Support {
            nodes: mesh.node_sets["x_min"].clone(),
            kind: SupportKind::Clamped,
        };
        model(mesh, strain, &[clamp])
    };
    let level = m
        .mesh
        .cell_centroids()
        .iter()
        .map(|c| if c[0] < 30.0 { 1.0 } else { 0.2 })
        .collect();
    (m, level)
}

fn settings() -> NewtonSettings {
    NewtonSettings {
        tolerance: 1e-10,
        ..Default::default()
    }
}

/// A cold solve of `model` under `level` with the coarse levels `levels` (finest first).
fn cold(model: &ShellModel, level: &[f64], levels: Vec<CoarseLevel>) -> Equilibrium {
    EquilibriumSolver::new(model, settings())
        .unwrap()
        .with_coarse_levels(levels)
        .unwrap()
        .solve(model, level, Start::Cold, &mut |_| {})
        .unwrap()
}

#[test]
fn a_coarse_started_cold_solve_reaches_the_load_stepped_equilibrium() {
    let (fine, level) = pinch_strip(40, 8, -0.1);
    let plain = cold(&fine, &level, Vec::new());
    // two levels: 20 × 4, whose own start is 10 × 2
    let (mid, _) = pinch_strip(20, 4, -0.1);
    let (low, _) = pinch_strip(10, 2, -0.1);
    let lower = start(&mid, low);
    let eq = cold(&fine, &level, vec![start(&fine, mid), lower]);
    assert_eq!(eq.status, SolveStatus::Converged);
    assert_eq!(plain.status, SolveStatus::Converged);
    let d = max_distance(&eq.state, &plain.state);
    eprintln!(
        "coarse start: {} Newton iterations on the fine mesh (+ {} on the coarser ones); \
         load stepping: {} in {} increments; distance {d:e}",
        eq.iterations, eq.coarse_iterations, plain.iterations, plain.load_steps
    );
    // the tip moves by about 20 here; both solves are converged to 1e-10
    assert!(d < 1e-6, "{d:e}");
    assert_eq!(eq.load_steps, 1, "the coarse start must not fall back");
    assert!(eq.coarse_iterations > 0);
    assert!(eq.iterations <= 4 && eq.iterations < plain.iterations);
}

#[test]
fn a_poor_coarse_start_falls_back_to_load_stepping() {
    // the coarse model's light strain is five times the fine one's: its equilibrium is
    // rolled up far past the fine one, and Newton from there does not converge
    let (fine, level) = pinch_strip(40, 8, -0.1);
    let (wrong, _) = pinch_strip(20, 4, -0.5);
    let plain = cold(&fine, &level, Vec::new());
    let eq = cold(&fine, &level, vec![start(&fine, wrong)]);
    assert_eq!(eq.status, SolveStatus::Converged);
    eprintln!(
        "fallback: {} load steps, {} Newton iterations, {} on the coarse mesh",
        eq.load_steps, eq.iterations, eq.coarse_iterations
    );
    assert!(eq.load_steps > 1, "expected the fallback to load stepping");
    assert!(eq.coarse_iterations > 0);
    let d = max_distance(&eq.state, &plain.state);
    assert!(d < 1e-6, "{d:e}");
}

#[test]
fn a_coarse_start_on_a_curved_mesh_reaches_the_load_stepped_equilibrium() {
    // an annular sector clamped along one straight edge: fine nodes on the outer arc lie
    // outside the coarse mesh's chords and take clamped weights
    let annulus = |nr, nt| {
        let mesh = Mesh::annulus(6.0, 10.0, 90.0, nr, nt, CellKind::Tri);
        let clamp = Support {
            nodes: mesh.node_sets["theta_min"].clone(),
            kind: SupportKind::Clamped,
        };
        model(mesh, -0.1, &[clamp])
    };
    let (fine, coarse) = (annulus(4, 24), annulus(2, 12));
    let level = vec![0.6; fine.n_cells()];
    let plain = cold(&fine, &level, Vec::new());
    let eq = cold(&fine, &level, vec![start(&fine, coarse)]);
    assert_eq!(eq.status, SolveStatus::Converged);
    eprintln!(
        "annulus: {} Newton iterations (+ {} coarse), load stepping {}",
        eq.iterations, eq.coarse_iterations, plain.iterations
    );
    assert_eq!(eq.load_steps, 1);
    let d = max_distance(&eq.state, &plain.state);
    assert!(d < 1e-6, "{d:e}");
}

#[test]
fn a_mesh_that_is_no_coarsening_gives_no_level() {
    let (fine, coarse) = nested_pair();
    // the coarse mesh of half the domain leaves fine nodes far outside it
    let half = model(Mesh::rectangle(4.0, 2.0, 8, 4, CellKind::Tri), -0.1, &[]);
    assert!(CoarseLevel::new(&fine, half).is_none());
    // a coarse mesh finer than the fine one has cells that hold no fine cell
    let finer = model(Mesh::rectangle(8.0, 2.0, 32, 16, CellKind::Tri), -0.1, &[]);
    assert!(CoarseLevel::new(&fine, finer).is_none());
    // a reference mesh off the plane z = 0
    let mut lifted = coarse.mesh.clone();
    lifted.nodes[0][2] = 0.1;
    assert!(CoarseLevel::new(&fine, model(lifted, -0.1, &[])).is_none());
    assert!(CoarseLevel::new(&fine, coarse).is_some());
}

#[test]
fn prolongation_keeps_the_two_sides_of_a_closed_annulus_apart() {
    // a full ring: the edges theta_min and theta_max have coincident but distinct nodes
    // (made exactly coincident here; the generator leaves them 1e-15 apart, which alone
    // would put each on its side). A coarse state that lifts the theta_max side by 1 and
    // leaves the theta_min side must carry over to the fine nodes of each side.
    let ring = |nr, nt| {
        let mut mesh = Mesh::annulus(6.0, 10.0, 360.0, nr, nt, CellKind::Tri);
        let (lo, hi) = (
            mesh.node_sets["theta_min"].clone(),
            mesh.node_sets["theta_max"].clone(),
        );
        for (a, b) in lo.iter().zip(&hi) {
            mesh.nodes[*b] = mesh.nodes[*a];
        }
        model(mesh, -0.1, &[])
    };
    let (fine, coarse) = (ring(4, 32), ring(2, 16));
    let cs = start(&fine, coarse.clone());
    let mut state = ShellState::reference(&coarse.mesh);
    for &n in &coarse.mesh.node_sets["theta_max"] {
        state.positions[n][2] = 1.0;
    }
    let s = cs.prolongate(&fine, &state);
    for &n in &fine.mesh.node_sets["theta_max"] {
        assert!(
            (s.positions[n][2] - 1.0).abs() < 1e-12,
            "node {n}: {}",
            s.positions[n]
        );
    }
    for &n in &fine.mesh.node_sets["theta_min"] {
        assert!(
            s.positions[n][2].abs() < 1e-12,
            "node {n}: {}",
            s.positions[n]
        );
    }
}
