//! `lce-design simulate DESIGN.json [--pattern FILE] [--out DIR]`: the equilibrium shape under
//! the design's (or a given) illumination (docs/design-files.md, "Output (`simulate`)").

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use lce_designfile::{self as design, build};
use lce_fem::model::ShellState;
use lce_fem::nonlinear::NonlinearProblem;
use lce_fem::solver::{ArcStep, SolveStatus, Start, StepLog};
use lce_output::result::{ShapeResult, Timing};

use crate::error::CommandError;
use crate::output;
use crate::render::plan_view;

pub fn run(path: &Path, pattern: Option<&Path>, out: Option<PathBuf>) -> Result<(), CommandError> {
    let t0 = Instant::now();
    let text = design::read_text(path)?;
    let d = design::parse_design(&text, path)?;
    if d.thermal.is_some() {
        let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&d.name));
        return crate::thermal::simulate(path, &d, &text, pattern, &dir, &mut print_step);
    }
    // a model the design file cannot be built into (or solved on): naming the file
    let invalid = |e: lce_fem::FemError| CommandError::from(e).in_file(path);
    let built = build::build(&d).map_err(invalid)?;
    let model = &built.model;
    let level = build::illumination(&d, &model.mesh, pattern)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&d.name));
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    output::write_design_copy(&dir, &text).context("writing design.json")?;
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
    let mut solver = build::newton(&d, model).map_err(invalid)?;
    let t_fem = Instant::now();
    let eq = match build::arc_length_settings(&d) {
        // the path from the flat state to full load by the arc length (docs/theory.md §6)
        Some(arc) => {
            let mut problem = solver.shell.problem(model, &level).map_err(invalid)?;
            let trace = solver
                .newton
                .follow_path(&mut problem, &arc, &[1.0], &mut print_arc_step)
                .map_err(invalid)?;
            for limit in &trace.limit_points {
                eprintln!("  limit point passed at load factor {limit:.6}");
            }
            let eq = trace.into_equilibrium();
            // the element energies of the state reported
            problem.evaluate(&eq.state, eq.load_factor, false);
            eq
        }
        None => solver
            .solve(model, &level, Start::Cold, &mut print_step)
            .map_err(invalid)?,
    };
    let fem_s = t_fem.elapsed().as_secs_f64();
    if eq.coarse_iterations > 0 {
        eprintln!(
            "  ({} Newton iterations on coarser meshes for the start, docs/theory.md §6)",
            eq.coarse_iterations
        );
    }
    let energies = solver.shell.assembler.element_energies().to_vec();
    let timing = Timing {
        total_s: Some(t0.elapsed().as_secs_f64()),
        fem_s: Some(fem_s),
        ..Timing::default()
    };
    let result = ShapeResult::new(&d, &built, &level, &eq, "simulate", timing, ());
    output::write_outputs(&result, &built, &level, &eq, &energies, &dir)
        .context("writing results")?;
    output::write_pattern(&model.mesh, &level, plan_view(&d.geometry), &dir)
        .context("writing the pattern")?;
    report_status(&eq.status, &dir)
}

/// The line of one load increment of the solve.
pub fn print_step(s: &StepLog) {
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
}

/// The line of one arc-length step of the solve.
fn print_arc_step(s: &ArcStep, _: &ShellState) {
    eprintln!(
        "  arc length {:.4e}: load {:.4} after {} iterations",
        s.length, s.load_factor, s.iterations
    )
}

/// How a simulation ended, once its results are written to `dir`: a converged solve says so,
/// a failed one is an error naming the last converged load factor (exit 1).
pub(crate) fn report_status(status: &SolveStatus, dir: &Path) -> Result<(), CommandError> {
    match status {
        SolveStatus::Converged => {
            eprintln!("converged; results in {}", dir.display());
            Ok(())
        }
        SolveStatus::Failed {
            last_load_factor,
            reason,
        } => Err(CommandError::failed(format!(
            "the solve did not converge: {reason}; the last converged load factor is {last_load_factor:.6}, its state is written to {}",
            dir.display()
        ))),
    }
}
