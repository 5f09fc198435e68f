//! Large-rotation shell benchmarks of Sze, Liu & Lo (2004), "Popular benchmark problems for
//! geometric nonlinear analysis of shells", Finite Elem. Anal. Des. 40:1551–1569.
//! Reference values: ABAQUS S4R from the paper at full load; at intermediate load fractions the
//! exact inextensible elastica (cantilever, computed here by shooting) and the exact circle
//! (roll-up).

use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{edge_loads, NodalLoad, ShellModel, ShellState, Support, SupportKind};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use lce_fem::solver::{NewtonSettings, SolveStatus, Start};
use nalgebra::Vector3;

fn no_light() -> Actuation {
    Actuation {
        strain_parallel: 0.0,
        strain_perpendicular: 0.0,
        profile: PenetrationProfile::Uniform,
    }
}

fn strip_model(
    len: f64,
    nx: usize,
    load: &dyn Fn(&Mesh) -> Vec<NodalLoad>,
    scale: f64,
) -> ShellModel {
    let mesh = Mesh::rectangle(len, 1.0, nx, 1, CellKind::Tri);
    let clamp = Support {
        nodes: mesh.node_sets["x_min"].clone(),
        kind: SupportKind::Clamped,
    };
    let mut loads = load(&mesh);
    for l in loads.iter_mut() {
        l.force *= scale;
        l.moment *= scale;
    }
    ShellModel::new(
        mesh,
        0.1,
        Material {
            young: 1.2e6,
            poisson: 0.0,
        },
        no_light(),
        0.0,
        &[clamp],
        &loads,
    )
    .unwrap()
}

fn solve(model: &ShellModel, steps: usize) -> ShellState {
    let mut solver = EquilibriumSolver::new(
        model,
        NewtonSettings {
            load_steps: steps,
            tolerance: 1e-9,
            ..Default::default()
        },
    )
    .unwrap();
    let illum = vec![0.0; model.n_cells()];
    let eq = solver
        .solve(model, &illum, Start::Cold, &mut |s| {
            if std::env::var("SZE_LOG").is_ok() {
                eprintln!(
                    "lf {:.5} ok {} res {:?}",
                    s.load_factor,
                    s.converged,
                    s.residuals
                        .iter()
                        .map(|r| r / s.reference)
                        .collect::<Vec<_>>()
                );
            }
        })
        .unwrap();
    assert_eq!(eq.status, SolveStatus::Converged);
    eq.state
}

/// Mean tip displacement over the x_max edge nodes.
fn tip(model: &ShellModel, s: &ShellState) -> Vector3<f64> {
    let e = &model.mesh.node_sets["x_max"];
    e.iter()
        .map(|&n| s.displacement(&model.mesh, n))
        .sum::<Vector3<f64>>()
        / e.len() as f64
}

/// Inextensible elastica of a cantilever under a fixed vertical tip force:
/// θ'' = -k cos θ (k = P/EI), θ(0) = 0, θ'(L) = 0. Returns (x(L), z(L)).
fn elastica(k: f64, len: f64) -> (f64, f64) {
    let n = 20000;
    let h = len / n as f64;
    let shoot = |c: f64| {
        // state (θ, θ', x, z)
        let f = |s: [f64; 4]| [s[1], -k * s[0].cos(), s[0].cos(), s[0].sin()];
        let mut s = [0.0, c, 0.0, 0.0];
        for _ in 0..n {
            let k1 = f(s);
            let k2 = f(std::array::from_fn(|i| s[i] + 0.5 * h * k1[i]));
            let k3 = f(std::array::from_fn(|i| s[i] + 0.5 * h * k2[i]));
            let k4 = f(std::array::from_fn(|i| s[i] + h * k3[i]));
            for i in 0..4 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        s
    };
    // θ'(L) as a function of c = θ'(0) changes sign on (0, kL]
    let (mut lo, mut hi) = (1e-9, k * len);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid)[1] > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let s = shoot(0.5 * (lo + hi));
    (s[2], s[3])
}

#[test]
fn cantilever_under_end_shear() {
    let len = 10.0;
    let ei = 1.2e6 * 1.0 * 0.1f64.powi(3) / 12.0;
    // ABAQUS S4R (Sze et al. 2004) at P = 4: -u = 3.286, w = 6.698
    for (frac, reference) in [
        (0.25, None),
        (0.5, None),
        (0.75, None),
        (1.0, Some((3.286, 6.698))),
    ] {
        let model = strip_model(
            len,
            16,
            &|m| {
                edge_loads(
                    m,
                    &m.node_sets["x_max"],
                    Vector3::new(0.0, 0.0, 4.0),
                    Vector3::zeros(),
                )
            },
            frac,
        );
        let s = solve(&model, 10);
        let d = tip(&model, &s);
        let (x, z) = elastica(4.0 * frac / ei, len);
        let (mu, w) = reference.unwrap_or((len - x, z));
        eprintln!(
            "P = {:.1}: -u = {:.4} (ref {mu:.4}), w = {:.4} (ref {w:.4}); elastica -u {:.4} w {:.4}",
            4.0 * frac, -d[0], d[2], len - x, z
        );
        assert!((-d[0] - mu).abs() < 0.01 * len, "-u {} vs {mu}", -d[0]);
        assert!((d[2] - w).abs() < 0.01 * len, "w {} vs {w}", d[2]);
        assert!(
            (-d[0] - mu).abs() < 0.01 * mu.max(1.0) && (d[2] - w).abs() < 0.01 * w,
            "1% of the value"
        );
    }
}

#[test]
fn end_moment_rolls_strip_into_circle() {
    let len = 12.0;
    let m_full = 50.0 * std::f64::consts::PI / 3.0;
    for frac in [0.25, 0.5, 0.75, 1.0] {
        let model = strip_model(
            len,
            16,
            &|m| {
                edge_loads(
                    m,
                    &m.node_sets["x_max"],
                    Vector3::zeros(),
                    Vector3::new(0.0, -m_full, 0.0),
                )
            },
            frac,
        );
        let s = solve(&model, 20);
        let d = tip(&model, &s);
        let th = 2.0 * std::f64::consts::PI * frac;
        let r = len / th;
        let (x, z) = (r * th.sin(), r * (1.0 - th.cos()));
        let err = ((len + d[0] - x).powi(2) + (d[2] - z).powi(2)).sqrt();
        eprintln!(
            "M = {frac} Mmax: -u = {:.4} (exact {:.4}), w = {:.4} (exact {:.4}), error {:.2e} L",
            -d[0],
            len - x,
            d[2],
            z,
            err / len
        );
        assert!(err < 0.01 * len, "tip error {err}");
    }
}

#[test]
fn slit_annular_plate_under_lifting_line_force() {
    let mesh = Mesh::annulus(6.0, 10.0, 360.0, 10, 80, CellKind::Tri);
    let clamp = Support {
        nodes: mesh.node_sets["theta_min"].clone(),
        kind: SupportKind::Clamped,
    };
    let loads = edge_loads(
        &mesh,
        &mesh.node_sets["theta_max"],
        Vector3::new(0.0, 0.0, 3.2),
        Vector3::zeros(),
    );
    let model = ShellModel::new(
        mesh,
        0.03,
        Material {
            young: 21e6,
            poisson: 0.0,
        },
        no_light(),
        0.0,
        &[clamp],
        &loads,
    )
    .unwrap();
    let s = solve(&model, 20);
    let e = &model.mesh.node_sets["theta_max"];
    let wa = s.displacement(&model.mesh, e[0])[2];
    let wb = s.displacement(&model.mesh, *e.last().unwrap())[2];
    eprintln!("slit annulus: w_A = {wa:.4} (ref 13.891), w_B = {wb:.4} (ref 17.528)");
    assert!((wa - 13.891).abs() < 0.02 * 13.891);
    assert!((wb - 17.528).abs() < 0.02 * 17.528);
}
