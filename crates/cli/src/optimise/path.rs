//! `optimise` with a path objective: one optimised pattern per target ([`lce_opt::path`]),
//! with checkpoints across the targets and the per-target and path outputs.

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use lce_fem::model::ShellState;
use lce_opt::driver::{self, DriverSettings, DriverState, IterationLog, StopReason};
use lce_opt::path::{aim_at_target, pattern_change, start_of_target, Previous};
use lce_output::result::{
    self, MeshSummary, Optimised, PathResult, PathTargetShape, Status, TargetRow, Timing,
};

use super::{progress_line, resume_problem, status_of, write_history, write_pattern};
use crate::checkpoint::{Checkpoint, FinishedTarget, PathProgress};
use crate::output;
use crate::problem::{failed, CommandError};
use lce_designfile::{self as design, build};

/// Everything a path optimisation needs.
pub(super) struct PathRun<'a> {
    pub(super) d: &'a design::Design,
    pub(super) built: &'a build::Built,
    pub(super) pb: &'a mut lce_opt::problem::IlluminationProblem,
    pub(super) settings: &'a DriverSettings,
    pub(super) dir: &'a Path,
    pub(super) node: usize,
    pub(super) targets: &'a [[f64; 3]],
    pub(super) gamma: f64,
    pub(super) t0: Instant,
    pub(super) design_path: &'a Path,
    pub(super) design_text: &'a str,
    /// The checkpoint to continue from (already checked against the design).
    pub(super) resume: Option<Checkpoint>,
    pub(super) checkpoint_every: usize,
    /// Stop once this many iterations, summed over the targets, are done.
    pub(super) stop_after: Option<usize>,
    pub(super) quiet: bool,
}

/// Path tracing (docs/design-files.md, "The optimisation problem"): one pattern per target,
/// each started and aimed by [`lce_opt::path`].
///
/// Checkpoints (`--checkpoint-every N`, `--stop-after K`) count iterations over the whole
/// path: N and K refer to the sum of the iterations of the finished targets and of the
/// current one. When checkpoints are on, one is also written whenever a target is finished
/// (holding the next target's starting state), so that a resumed run never repeats a
/// finished target.
pub(super) fn run_path(mut r: PathRun<'_>) -> Result<u8, CommandError> {
    let length = r.d.geometry.length_scale();
    let n = r.pb.model.n_cells();
    let n_targets = r.targets.len();
    let (mut progress, mut resumed) = match r.resume.take() {
        Some(ck) => (ck.path.unwrap_or_default(), Some((ck.state, ck.history))),
        None => (PathProgress::default(), None),
    };
    if let Some((s, _)) = &resumed {
        eprintln!(
            "resuming at target {} of {n_targets}, its iteration {} (beta {}); {} iterations of the path done",
            (progress.target + 1).min(n_targets),
            s.iteration,
            s.beta,
            progress.iterations_done() + s.iteration
        );
    }
    let (dir, design_path, design_text) = (r.dir, r.design_path, r.design_text);
    let (every, stop_after, quiet) = (r.checkpoint_every, r.stop_after, r.quiet);
    let max_iterations = r.settings.max_iterations;
    let checkpoint = |st: &DriverState, h: &[IterationLog], p: &PathProgress| {
        crate::checkpoint::write(dir, design_path, design_text, st, h, Some(p))
            .map_err(|e| failed(format!("cannot write the checkpoint: {e:#}")))
    };
    let resume_hint = format!("continue with optimise --resume {}", dir.display());
    // the equilibrium of the last finished target, when computed in this process (a resumed
    // run has it as the warm start of the checkpoint's driver state)
    let mut previous_state: Option<ShellState> = None;
    while progress.target < n_targets {
        let k = progress.target;
        let target = r.targets[k];
        let (mut state, mut history) = match resumed.take() {
            Some((s, h)) => {
                resume_problem(r.pb, &s, &h)?;
                (s, h)
            }
            None => {
                let prev = progress.finished.last().zip(previous_state.take());
                let s = start_of_target(
                    prev.map(|(f, ws)| previous(f, ws)),
                    n,
                    r.pb.fraction_max,
                    &r.settings.continuation,
                );
                // the Newton state a target starts with (the previous target's equilibrium
                // tangent, no predictor memory), as a run resumed here rebuilds it
                driver::restore_factorisation(r.pb, &s).map_err(failed)?;
                (s, Vec::new())
            }
        };
        let anchor = progress.finished.last().map(|f| f.rho.as_slice());
        aim_at_target(r.pb, r.node, target, length, anchor, r.gamma);
        let before = progress.iterations_done();
        let mut checkpoint_error = None;
        let stop = driver::optimise(r.pb, r.settings, &mut state, &mut |log, st| {
            history.push(log.clone());
            let total = before + log.iteration;
            if !quiet {
                eprintln!("target {}/{n_targets}  {}", k + 1, progress_line(log));
            }
            let stop_now = stop_after.is_some_and(|s| total >= s);
            let due = every > 0 && total % every == 0;
            if stop_now || due {
                if let Err(e) = checkpoint(st, &history, &progress) {
                    checkpoint_error = Some(e);
                    return false;
                }
            }
            // a stop at the target's last iteration is a stop between targets (below)
            !stop_now || log.iteration >= max_iterations
        })
        .map_err(failed)?;
        if let Some(e) = checkpoint_error {
            return Err(e);
        }
        let interrupted = stop == StopReason::Interrupted;
        let total = before + state.iteration;
        let (ev, rho, best_iteration) = driver::reported_design(r.pb, &state).map_err(failed)?;
        let energies = r.pb.solver.shell.assembler.element_energies().to_vec();
        let (status, _) = status_of(&stop);
        let folder = format!("target-{:02}", k + 1);
        let sub = r.dir.join(&folder);
        std::fs::create_dir_all(&sub).map_err(failed)?;
        output::write_design_copy(&sub, r.design_text)
            .with_context(|| format!("writing {}", sub.join("design.json").display()))
            .map_err(failed)?;
        let x = ev.equilibrium.state.positions[r.node];
        let err = lce_opt::objective::distance([x[0], x[1], x[2]], target);
        let change = anchor.map(|a| pattern_change(&rho, a));
        let stop_text = interrupted.then(|| {
            format!(
                "stopped after {total} iterations of the path (--stop-after), in target {} of {n_targets}; {resume_hint}",
                k + 1
            )
        });
        let extra = PathTargetShape {
            optimised: Optimised {
                objective: ev.objective,
                objective_reported: None,
                iterations: state.iteration,
                best_iteration,
                beta: state.beta,
                stop: stop_text.clone(),
            },
            target,
            error: err,
            pattern_change: change,
        };
        let (level, eq) = (&ev.illumination, &ev.equilibrium);
        let mut result = output::shape_result(
            r.d,
            r.built,
            level,
            eq,
            "optimise",
            Timing::default(),
            extra,
        );
        result.status = status;
        output::write_outputs(&result, r.built, level, eq, &energies, &sub).map_err(failed)?;
        write_pattern(&r.pb.model.mesh, &ev.illumination, &sub).map_err(failed)?;
        write_history(&history, &sub).map_err(failed)?;
        eprintln!(
            "target {}/{}: {status} after {} iterations, reached within {:.3e} ({:.3}% of L)",
            k + 1,
            n_targets,
            state.iteration,
            err,
            100.0 * err / length
        );
        let row = TargetRow {
            folder,
            target,
            position: [x[0], x[1], x[2]],
            error: err,
            error_percent_of_length: 100.0 * err / length,
            status,
            iterations: state.iteration,
            pattern_change: change,
            stopped: interrupted,
        };
        let done = FinishedTarget {
            row,
            rho,
            illumination: ev.illumination.clone(),
            positions: ev
                .equilibrium
                .state
                .positions
                .iter()
                .map(|p| [p[0], p[1], p[2]])
                .collect(),
        };
        if interrupted {
            // the checkpoint is written; report the path so far, the current target too
            let mut shown = progress.finished.clone();
            shown.push(done);
            return write_path_outputs(&r, &shown, stop_text);
        }
        progress.finished.push(done);
        progress.target += 1;
        let stop_here = stop_after.is_some_and(|s| total >= s) && progress.target < n_targets;
        if every > 0 || stop_after.is_some() {
            let next = start_of_target(
                progress
                    .finished
                    .last()
                    .map(|f| previous(f, ev.equilibrium.state.clone())),
                n,
                r.pb.fraction_max,
                &r.settings.continuation,
            );
            checkpoint(&next, &[], &progress)?;
        }
        if stop_here {
            let text = format!(
                "stopped after {total} iterations of the path (--stop-after), before target {} of {n_targets}; {resume_hint}",
                progress.target + 1
            );
            return write_path_outputs(&r, &progress.finished, Some(text));
        }
        previous_state = Some(ev.equilibrium.state);
    }
    write_path_outputs(&r, &progress.finished, None)
}

/// A finished target as the next one starts from it.
fn previous(f: &FinishedTarget, equilibrium: ShellState) -> Previous<'_> {
    Previous {
        rho: &f.rho,
        illumination: &f.illumination,
        equilibrium,
    }
}

/// The top-level outputs of a path run from its finished targets: result.json (`targets`,
/// docs/design-files.md "The optimisation problem"), path.png and path.gif. `stop`: why a stopped run ended early.
fn write_path_outputs(
    r: &PathRun<'_>,
    finished: &[FinishedTarget],
    stop: Option<String>,
) -> Result<u8, CommandError> {
    let mesh = &r.pb.model.mesh;
    let n_targets = r.targets.len();
    let failed_any = finished.iter().any(|f| f.row.status == Status::SolveFailed);
    let status = match (failed_any, &stop) {
        (true, _) => Status::SolveFailed,
        (false, Some(_)) => Status::MaxIterations,
        (false, None) => Status::Converged,
    };
    let path_result = PathResult {
        design: r.d.name.clone(),
        command: "optimise".to_string(),
        status,
        objective_kind: "path".to_string(),
        transition_penalty: r.gamma,
        mesh: MeshSummary::of(mesh, None),
        targets: finished.iter().map(|f| f.row.clone()).collect(),
        timing: Timing {
            total_s: Some(r.t0.elapsed().as_secs_f64()),
            ..Timing::default()
        },
        stop: stop.clone(),
    };
    result::write(&r.dir.join("result.json"), &path_result).map_err(failed)?;
    let wanted: Vec<[f64; 2]> = r.targets[..finished.len()]
        .iter()
        .map(|t| [t[0], t[2]])
        .collect();
    let reached: Vec<[f64; 2]> = finished
        .iter()
        .map(|f| [f.positions[r.node][0], f.positions[r.node][2]])
        .collect();
    let frames: Vec<lce_pictures::ShapeFrame> = finished
        .iter()
        .enumerate()
        .map(|(k, f)| lce_pictures::ShapeFrame {
            title: format!("{}: target {} of {}", r.d.name, k + 1, n_targets),
            deformed: f.positions.clone(),
            level: f.illumination.clone(),
        })
        .collect();
    lce_pictures::path_png(&r.dir.join("path.png"), &wanted, &reached, (1000, 800))
        .map_err(failed)?;
    lce_pictures::deformed_gif(
        &r.dir.join("path.gif"),
        &frames,
        &mesh.nodes,
        &mesh.cells,
        &mesh.boundary_edges(),
        (900, 700),
        800,
    )
    .map_err(failed)?;
    match &stop {
        Some(s) => eprintln!("{s}; results so far in {}", r.dir.display()),
        None => eprintln!("results in {}", r.dir.display()),
    }
    Ok(if failed_any { 1 } else { 0 })
}
