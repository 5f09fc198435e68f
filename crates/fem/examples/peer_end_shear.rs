//! The end-shear plate of the Kratos comparison (docs/peers.md, scripts/peers/run.sh): a
//! 10 × 2 × 0.1 plate (E = 1.2e6, ν = 0.3) of NX × NY cells of two triangles, clamped at
//! x = 0, with a total shear P in z on the edge x = 10 (lumped on its nodes by
//! `model::edge_loads`), solved cold by load stepping from `STEPS` equal increments with the
//! relative residual tolerance `TOL`, one repeat after another on a fresh solver.
//!
//! `--mesh FILE` writes the mesh, the clamped nodes and the nodal loads as JSON for the peer
//! (the same nodes, triangles in the same order and node order, the same nodal forces).
//! Prints one JSON line: Newton iterations as the solver counts them (one per residual
//! evaluation of an increment, including the one that finds it converged), the corrections
//! (iterations less the converged increments: the count of a Newton loop that tests
//! convergence after each update), factorisations' worth of secant steps, each increment,
//! the median wall time of the solves and the tip displacement (node nearest (10, 1, 0)).
//!
//! Run: `cargo run --release -p lce-fem --example peer_end_shear -- NX NY [P] [STEPS] [TOL]
//! [REPEATS] [--mesh FILE]`.

use std::time::Instant;

use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{edge_loads, NodalLoad, ShellModel, Support, SupportKind};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use lce_fem::solver::{NewtonSettings, SolveStatus, Start, StepLog};
use nalgebra::Vector3;

/// The mesh, the clamped nodes and the nodal loads as one JSON object.
fn mesh_json(mesh: &Mesh, clamped: &[usize], loads: &[NodalLoad]) -> String {
    let nodes: Vec<String> = mesh
        .nodes
        .iter()
        .map(|p| format!("[{:e},{:e},{:e}]", p[0], p[1], p[2]))
        .collect();
    let tris: Vec<String> = mesh
        .triangles
        .iter()
        .map(|t| format!("[{},{},{}]", t[0], t[1], t[2]))
        .collect();
    let fixed: Vec<String> = clamped.iter().map(|n| n.to_string()).collect();
    let forces: Vec<String> = loads
        .iter()
        .map(|l| {
            format!(
                "[{},{:e},{:e},{:e}]",
                l.node, l.force[0], l.force[1], l.force[2]
            )
        })
        .collect();
    format!(
        "{{\"nodes\":[{}],\"triangles\":[{}],\"clamped\":[{}],\"loads\":[{}]}}",
        nodes.join(","),
        tris.join(","),
        fixed.join(","),
        forces.join(",")
    )
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mesh_out = args.iter().position(|a| a == "--mesh").map(|i| {
        let path = args.get(i + 1).expect("--mesh FILE").clone();
        args.drain(i..i + 2);
        path
    });
    let num = |i: usize, default: f64| -> f64 {
        args.get(i)
            .map(|a| a.parse().expect("a number"))
            .unwrap_or(default)
    };
    let nx = num(0, 50.0) as usize;
    let ny = num(1, 10.0) as usize;
    let shear = num(2, 8.0);
    let steps = num(3, 5.0) as usize;
    let tolerance = num(4, 1e-8);
    let repeats = num(5, 3.0) as usize;

    let mesh = Mesh::rectangle(10.0, 2.0, nx, ny, CellKind::Tri);
    let clamped = mesh.node_sets["x_min"].clone();
    let loads = edge_loads(
        &mesh,
        &mesh.node_sets["x_max"],
        Vector3::new(0.0, 0.0, shear),
        Vector3::zeros(),
    );
    if let Some(path) = mesh_out {
        std::fs::write(&path, mesh_json(&mesh, &clamped, &loads)).expect("write the mesh");
    }
    let tip = mesh
        .nearest_node([10.0, 1.0, 0.0], Some("x_max"))
        .expect("tip node")
        .node;
    let model = ShellModel::new(
        mesh,
        0.1,
        Material {
            young: 1.2e6,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel: 0.0,
            strain_perpendicular: 0.0,
            profile: PenetrationProfile::Uniform,
        },
        0.0,
        &[Support {
            nodes: clamped,
            kind: SupportKind::Clamped,
        }],
        &loads,
    )
    .expect("model");
    let settings = NewtonSettings {
        load_steps: steps,
        tolerance,
        ..Default::default()
    };
    let illumination = vec![0.0; model.n_cells()];
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let mut increments: Vec<String> = Vec::new();
        let t = Instant::now();
        let mut solver = EquilibriumSolver::new(&model, settings).expect("solver");
        let eq = solver
            .solve(&model, &illumination, Start::Cold, &mut |s: &StepLog| {
                let relative: Vec<String> = s
                    .residuals
                    .iter()
                    .map(|r| format!("{:.6e}", r / s.reference))
                    .collect();
                increments.push(format!(
                    "{{\"load\":{:.6},\"iterations\":{},\"relative_residuals\":[{}],\"converged\":{}}}",
                    s.load_factor,
                    s.residuals.len(),
                    relative.join(","),
                    s.converged
                ));
            })
            .expect("solve");
        times.push(t.elapsed().as_secs_f64() * 1e3);
        assert_eq!(eq.status, SolveStatus::Converged, "the solve failed");
        last = Some((eq, increments));
    }
    let (eq, increments) = last.expect("one solve");
    times.sort_by(f64::total_cmp);
    let u = eq.state.displacement(&model.mesh, tip);
    let converged = increments.iter().filter(|s| s.ends_with("true}")).count();
    println!(
        "{{\"nx\":{nx},\"ny\":{ny},\"equations\":{},\"iterations\":{},\"corrections\":{},\"secant_steps\":{},\"increments\":[{}],\"solve_ms\":{:.3},\"tip\":[{:e},{:e},{:e}]}}",
        model.n_equations,
        eq.iterations,
        eq.iterations - converged,
        eq.secant_steps,
        increments.join(","),
        times[times.len() / 2],
        u[0],
        u[1],
        u[2]
    );
}
