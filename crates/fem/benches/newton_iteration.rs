//! Time per Newton iteration (assembly, numeric factorisation, solve) on tri meshes of a
//! 10 × 2 plate under end shear, for 1 and 2 threads. Run: `cargo bench -p lce-fem`.
//! Prints medians of repeated runs; docs/performance.md records the numbers.

use std::time::{Duration, Instant};

use lce_fem::assembly::Assembler;
use lce_fem::linear::{LinearSolver, SparseSolver};
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{edge_loads, ShellModel, ShellState, Support, SupportKind};
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use nalgebra::Vector3;

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<f64>().ok())
            })
        })
        .map(|kb| kb / 1024.0)
        .unwrap_or(f64::NAN)
}

fn main() {
    let meshes = [(50, 10), (100, 20), (200, 40), (400, 80)];
    let reps = 5;
    println!("mesh      threads  dofs    nnz(K)    assembly_ms  symbolic_ms  numeric_ms  solve_ms  iteration_ms  peak_rss_MB");
    for &(nx, ny) in &meshes {
        let mesh = Mesh::rectangle(10.0, 2.0, nx, ny, CellKind::Tri);
        let clamp = Support {
            nodes: mesh.node_sets["x_min"].clone(),
            kind: SupportKind::Clamped,
        };
        let loads = edge_loads(
            &mesh,
            &mesh.node_sets["x_max"],
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::zeros(),
        );
        let model = ShellModel::new(
            mesh,
            0.1,
            Material {
                young: 1.2e6,
                poisson: 0.3,
            },
            Actuation {
                strain_parallel: -0.05,
                strain_perpendicular: 0.0,
                profile: PenetrationProfile::Exponential {
                    penetration_depth: 0.02,
                },
            },
            0.0,
            &[clamp],
            &loads,
        )
        .unwrap();
        // a deformed state: one Newton step from the reference
        let illum = vec![0.5; model.n_cells()];
        let scales = model.element_scales(&illum, 1.0);
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut asm = Assembler::new(&model);
                let mut lin = LinearSolver::new(asm.form);
                let mut state = ShellState::reference(&model.mesh);
                let ev = asm.evaluate(&model, &state, &scales, 1.0, true);
                lin.factorize(asm.matrix()).unwrap();
                let mut d: Vec<f64> = ev.residual.iter().map(|r| -r * 0.01).collect();
                lin.solve(&mut d).unwrap();
                state.apply_increment(&model, &d, 1.0);
                let symbolic = lin.timings().symbolic.as_secs_f64() * 1e3;
                let (mut ta, mut tn, mut ts) = (Vec::new(), Vec::new(), Vec::new());
                for _ in 0..reps {
                    let t = Instant::now();
                    let ev = asm.evaluate(&model, &state, &scales, 1.0, true);
                    ta.push(t.elapsed());
                    let t = Instant::now();
                    lin.factorize(asm.matrix()).unwrap();
                    tn.push(t.elapsed());
                    let mut rhs = ev.residual.clone();
                    let t = Instant::now();
                    lin.solve(&mut rhs).unwrap();
                    ts.push(t.elapsed());
                }
                let (a, n, s) = (median(ta), median(tn), median(ts));
                println!(
                    "{:<9} {:<8} {:<7} {:<9} {:<12.2} {:<12.2} {:<11.2} {:<9.2} {:<13.2} {:.0}",
                    format!("{nx}x{ny}"),
                    threads,
                    model.n_equations,
                    asm.nnz(),
                    a,
                    symbolic,
                    n,
                    s,
                    a + n + s,
                    peak_rss_mb()
                );
            });
        }
    }
}
