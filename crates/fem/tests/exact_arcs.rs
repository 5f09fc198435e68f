//! Exact arcs: a clamped ν = 0 strip lit uniformly bends into a
//! circular arc. With the small-strain shell law the exact solution is: rotation θ(S) = κS
//! (S the reference arc length, κ = -(12/h³) ε∥ F1) and stretch 1 + ε0 (ε0 = ε∥ F0/h), so the
//! mid-line is x(S) = (1+ε0) sin(κS)/κ, z(S) = (1+ε0)(1 - cos κS)/κ.

use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState, Support, SupportKind};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use lce_fem::solver::{NewtonSettings, Start};
use nalgebra::Vector3;

const L: f64 = 100.0;
const W: f64 = 10.0;
const H: f64 = 1.0;

fn strip(nx: usize, ny: usize, actuation: Actuation) -> ShellModel {
    let mesh = Mesh::rectangle(L, W, nx, ny, CellKind::Tri);
    let clamp = Support {
        nodes: mesh.node_sets["x_min"].clone(),
        kind: SupportKind::Clamped,
    };
    ShellModel::new(
        mesh,
        H,
        Material {
            young: 1.0,
            poisson: 0.0,
        },
        actuation,
        0.0,
        &[clamp],
        &[],
    )
    .unwrap()
}

/// Exact position of the mid-line point at reference arc length s (lit band [a, b]).
fn exact_point(s: f64, a: f64, b: f64, kappa: f64, eps0: f64) -> Vector3<f64> {
    // straight (unstrained) up to a, arc over [a, b], straight after b
    let arc = |t: f64| {
        Vector3::new(
            (1.0 + eps0) * (kappa * t).sin() / kappa,
            0.0,
            (1.0 + eps0) * (1.0 - (kappa * t).cos()) / kappa,
        )
    };
    if s <= a {
        return Vector3::new(s, 0.0, 0.0);
    }
    let t = s.min(b) - a;
    let p = Vector3::new(a, 0.0, 0.0) + arc(t);
    if s <= b {
        return p;
    }
    let th = kappa * (b - a);
    p + Vector3::new(th.cos(), 0.0, th.sin()) * (s - b)
}

fn solve(model: &ShellModel, illum: &[f64]) -> ShellState {
    let mut solver = EquilibriumSolver::new(
        model,
        NewtonSettings {
            load_steps: 8,
            tolerance: 1e-10,
            ..Default::default()
        },
    )
    .unwrap();
    let eq = solver
        .solve(model, illum, Start::Cold, &mut |s| {
            if std::env::var("ARC_LOG").is_ok() {
                eprintln!(
                    "lf {:.4} inc {:.4} ok {} res {:?}",
                    s.load_factor,
                    s.increment,
                    s.converged,
                    s.residuals
                        .iter()
                        .map(|r| r / s.reference)
                        .collect::<Vec<_>>()
                );
            }
        })
        .unwrap();
    assert_eq!(eq.status, lce_fem::solver::SolveStatus::Converged);
    eq.state
}

/// Worst tip-node error (over the width) against the exact arc, relative to L.
fn tip_error(model: &ShellModel, state: &ShellState, a: f64, b: f64, act: &Actuation) -> f64 {
    let kappa = act.strip_curvature(H);
    let eps0 = act.strip_mean_strain(H);
    let mut worst: f64 = 0.0;
    for &n in &model.mesh.node_sets["x_max"] {
        let y = model.mesh.nodes[n][1];
        let exact = exact_point(L, a, b, kappa, eps0) + Vector3::new(0.0, y, 0.0);
        worst = worst.max((state.positions[n] - exact).norm() / L);
    }
    worst
}

fn linear_profile() -> Actuation {
    Actuation {
        strain_parallel: -0.05,
        strain_perpendicular: 0.0,
        profile: PenetrationProfile::Linear,
    }
}

fn exponential_profile() -> Actuation {
    Actuation {
        strain_parallel: -0.1,
        strain_perpendicular: 0.0,
        profile: PenetrationProfile::Exponential {
            penetration_depth: 0.1,
        },
    }
}

#[test]
fn uniform_light_gives_exact_arc_linear_and_exponential() {
    for act in [linear_profile(), exponential_profile()] {
        let angle = act.strip_curvature(H) * L;
        assert!(angle >= 1.5 * std::f64::consts::PI, "bending angle {angle}");
        let model = strip(32, 2, act);
        let illum = vec![1.0; model.n_cells()];
        let state = solve(&model, &illum);
        let err = tip_error(&model, &state, 0.0, L, &act);
        eprintln!(
            "{:?}: angle {angle:.3} rad, tip error {:.3e} L",
            act.profile, err
        );
        assert!(err < 2e-3, "tip error {err:e} of L");
    }
}

#[test]
fn arc_error_falls_at_second_order() {
    let act = linear_profile();
    let mut errs = Vec::new();
    for nx in [8, 16, 32, 64] {
        let model = strip(nx, 1, act);
        let illum = vec![1.0; model.n_cells()];
        let state = solve(&model, &illum);
        errs.push(tip_error(&model, &state, 0.0, L, &act));
    }
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("errors {errs:?} orders {orders:?}");
    for p in &orders {
        assert!((1.8..2.3).contains(p), "observed order {p}");
    }
}

#[test]
fn lit_band_gives_straight_arc_straight() {
    let act = exponential_profile();
    let (a, b) = (25.0, 75.0);
    // 64 cells along the length so that the band edges fall on cell boundaries
    let model = strip(64, 2, act);
    let centroids = model.mesh.cell_centroids();
    let illum: Vec<f64> = centroids
        .iter()
        .map(|c| if c[0] > a && c[0] < b { 1.0 } else { 0.0 })
        .collect();
    let state = solve(&model, &illum);
    let err = tip_error(&model, &state, a, b, &act);
    eprintln!("band tip error {err:.3e} L");
    assert!(err < 2e-3, "tip error {err:e} of L");
}
