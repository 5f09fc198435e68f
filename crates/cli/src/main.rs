//! lce-design: where to shine light on an LCE shell so that it bends into a wanted shape.

use lce_design::{atomic, build, design, gradcheck, render, vtu};

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand};
use lce_fem::model::ShellState;
use lce_fem::rotation::log_so3;
use lce_fem::solver::{Equilibrium, Newton, SolveStatus};
use serde_json::{json, Value};

#[derive(Parser)]
#[command(
    name = "lce-design",
    version,
    about = "Find where to shine light on a liquid-crystal-elastomer shell so that it bends into a wanted shape"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Forward analysis: the equilibrium shape under the design's (or a given) illumination.
    Simulate {
        design: PathBuf,
        /// Illumination pattern (pattern.csv written by this tool) instead of the design's.
        #[arg(long)]
        pattern: Option<PathBuf>,
        /// Output folder (default out/<design name>/).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate a design file and print what it describes.
    Check { design: PathBuf },
    /// Compare the adjoint gradient of the objective and the area constraint with central
    /// finite differences at random elements of a random design; prints one JSON line.
    Gradcheck {
        design: PathBuf,
        /// Number of random elements to check.
        #[arg(long, default_value_t = 8)]
        samples: usize,
        /// Seed of the random design and of the element choice.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Finite-difference step on the design variables.
        #[arg(long, default_value_t = 1e-5)]
        step: f64,
        /// Projection sharpness beta (the continuation starts at 1).
        #[arg(long, default_value_t = 1.0)]
        beta: f64,
    },
}

/// A failure with its exit status: 2 for bad input, 1 for a failed computation.
struct Failure {
    code: u8,
    error: anyhow::Error,
}

impl From<design::DesignError> for Failure {
    fn from(e: design::DesignError) -> Self {
        Failure {
            code: 2,
            error: e.into(),
        }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure { code: 1, error: e }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate {
            design,
            pattern,
            out,
        } => simulate(&design, pattern.as_deref(), out),
        Command::Check { design } => check(&design),
        Command::Gradcheck {
            design,
            samples,
            seed,
            step,
            beta,
        } => gradcheck::run(&design, samples, seed, step, beta).map_err(|e| Failure {
            code: e.code,
            error: e.error,
        }),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(f) => {
            eprintln!("error: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}

fn check(path: &Path) -> Result<u8, Failure> {
    let d = design::load_design(path)?;
    let built = build::build(&d).map_err(|e| Failure {
        code: 2,
        error: anyhow::anyhow!("{}: {e}", path.display()),
    })?;
    println!("{}", d.describe());
    println!(
        "model: {} nodes, {} triangles, {} design cells, {} equations",
        built.model.mesh.n_nodes(),
        built.model.mesh.triangles.len(),
        built.model.n_cells(),
        built.model.n_equations
    );
    for p in &built.probes {
        println!(
            "probe '{}' -> node {} at {:?} (distance {:.3e})",
            p.name, p.node, p.reference, p.distance
        );
        if let Some(w) = &p.warning {
            println!("warning: {w}");
        }
    }
    println!("{}: ok", path.display());
    Ok(0)
}

fn out_dir(d: &design::Design, out: Option<PathBuf>) -> Result<PathBuf, Failure> {
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&d.name));
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    Ok(dir)
}

fn simulate(path: &Path, pattern: Option<&Path>, out: Option<PathBuf>) -> Result<u8, Failure> {
    let t0 = Instant::now();
    let d = design::load_design(path)?;
    let built = build::build(&d).map_err(|e| Failure {
        code: 2,
        error: anyhow::anyhow!("{}: {e}", path.display()),
    })?;
    let model = &built.model;
    let level = build::illumination(&d, &model.mesh, pattern)?;
    let dir = out_dir(&d, out)?;
    for p in &built.probes {
        if let Some(w) = &p.warning {
            eprintln!("warning: {w}");
        }
    }
    eprintln!(
        "{}: {} nodes, {} cells, {} equations",
        d.name,
        model.mesh.n_nodes(),
        model.n_cells(),
        model.n_equations
    );
    let mut newton = Newton::new(model, build::newton_settings(&d));
    let t_fem = Instant::now();
    let eq = newton
        .solve(model, &level, None, &mut |s| {
            eprintln!(
                "  load {:.4} (+{:.4}): {} after {} iterations, |r| = {:.2e}",
                s.load_factor,
                s.increment,
                if s.converged {
                    "converged"
                } else {
                    "not converged, cutting"
                },
                s.residuals.len(),
                s.residuals.last().copied().unwrap_or(0.0)
            )
        })
        .map_err(|e| Failure {
            code: if matches!(e, lce_fem::FemError::Singular) {
                2
            } else {
                1
            },
            error: anyhow::anyhow!("{}: {e}", path.display()),
        })?;
    let fem_s = t_fem.elapsed().as_secs_f64();
    let energies = newton.assembler.element_energies().to_vec();
    write_outputs(
        &d,
        &built,
        &level,
        &eq,
        &energies,
        &dir,
        "simulate",
        json!({"total_s": t0.elapsed().as_secs_f64(), "fem_s": fem_s}),
    )
    .context("writing results")?;
    match &eq.status {
        SolveStatus::Converged => {
            eprintln!("converged; results in {}", dir.display());
            Ok(0)
        }
        SolveStatus::Failed {
            last_load_factor,
            reason,
        } => {
            eprintln!(
                "error: the solve did not converge: {reason}; the last converged load factor is {last_load_factor:.6}, its state is written to {}",
                dir.display()
            );
            Ok(1)
        }
    }
}

fn probes_json(built: &build::Built, state: &ShellState) -> Value {
    let mut m = serde_json::Map::new();
    for p in &built.probes {
        let x = state.positions[p.node];
        let mut v = json!({
            "reference": p.reference,
            "position": [x[0], x[1], x[2]],
            "displacement": [x[0] - p.reference[0], x[1] - p.reference[1], x[2] - p.reference[2]],
            "node": p.node,
        });
        if let Some(w) = &p.warning {
            v["warning"] = json!(w);
        }
        m.insert(p.name.clone(), v);
    }
    Value::Object(m)
}

#[allow(clippy::too_many_arguments)]
fn write_outputs(
    d: &design::Design,
    built: &build::Built,
    level: &[f64],
    eq: &Equilibrium,
    element_energy: &[f64],
    dir: &Path,
    command: &str,
    timing: Value,
) -> anyhow::Result<()> {
    let model = &built.model;
    let mesh = &model.mesh;
    let stats = build::pattern_stats(mesh, level);
    let (status, last) = match &eq.status {
        SolveStatus::Converged => ("converged", None),
        SolveStatus::Failed {
            last_load_factor, ..
        } => ("solve_failed", Some(*last_load_factor)),
    };
    let mut result = json!({
        "design": d.name,
        "command": command,
        "status": status,
        "mesh": {"nodes": mesh.n_nodes(), "elements": mesh.n_cells(), "triangles": mesh.triangles.len(), "dofs": 6 * mesh.n_nodes(), "equations": model.n_equations},
        "probes": probes_json(built, &eq.state),
        "illuminated_fraction": stats.illuminated_fraction,
        "pattern_center": if stats.center[0].is_finite() { json!(stats.center) } else { Value::Null },
        "non_discreteness": stats.non_discreteness,
        "newton": {"load_steps": eq.load_steps, "iterations": eq.iterations, "final_residual": eq.final_residual},
        "load_factor": eq.load_factor,
        "strain_energy": eq.energy,
        "timing": timing,
    });
    if let Some(l) = last {
        result["last_load_factor"] = json!(l);
        if let SolveStatus::Failed { reason, .. } = &eq.status {
            result["message"] = json!(reason);
        }
    }
    atomic::write_atomic(
        &dir.join("result.json"),
        serde_json::to_string_pretty(&result)?.as_bytes(),
    )?;

    // per-node and per-cell fields
    let deformed: Vec<[f64; 3]> = eq
        .state
        .positions
        .iter()
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let displacement: Vec<[f64; 3]> = (0..mesh.n_nodes())
        .map(|n| {
            let u = eq.state.displacement(mesh, n);
            [u[0], u[1], u[2]]
        })
        .collect();
    let rotation: Vec<[f64; 3]> = eq
        .state
        .rotations
        .iter()
        .map(|r| {
            let t = log_so3(r);
            [t[0], t[1], t[2]]
        })
        .collect();
    let mut cell_energy = vec![0.0; mesh.n_cells()];
    for (t, e) in element_energy.iter().enumerate() {
        cell_energy[mesh.triangle_cell[t]] += e;
    }
    let tri_level: Vec<f64> = mesh.triangle_cell.iter().map(|&c| level[c]).collect();
    render::deformed_png(
        &dir.join("deformed.png"),
        &format!("{}: deformed shape ({status})", d.name),
        &deformed,
        &mesh.nodes,
        &mesh.triangles,
        &tri_level,
        &mesh.boundary_edges(),
        (1200, 900),
    )?;
    vtu::write_vtu(
        &dir.join("shape.vtu"),
        &deformed,
        &mesh.cells,
        &[
            ("displacement", &displacement),
            ("rotation_vector", &rotation),
        ],
        &[("illumination", level), ("strain_energy", &cell_energy)],
    )?;
    Ok(())
}
