//! `optimise` with a single objective: one run of the loop, with checkpoints, and its
//! outputs.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use lce_opt::driver::{self, DriverSettings, DriverState, StopReason};
use lce_opt::problem::IlluminationProblem;
use lce_output::checkpoint::Checkpoint;
use lce_output::result::{Optimised, ShapeResult, SolveFailure, Status, Timing};

use super::{progress_line, Run};
use crate::error::CommandError;
use crate::output;
use crate::render::plan_view;

/// Optimise from the checkpoint `resumed` (already checked against the design) or from the
/// uniform design ρ = S (`IlluminationProblem::start_level`).
pub(super) fn run(
    r: &Run<'_>,
    pb: &mut IlluminationProblem,
    settings: &DriverSettings,
    resumed: Option<Checkpoint>,
) -> Result<(), CommandError> {
    let n = pb.n_variables();
    let mut state = match resumed {
        Some(ck) => ck.state,
        None => DriverState::at_start(vec![pb.start_level(); n], &settings.continuation),
    };
    // the factorisation the next warm start begins with, as the interrupted run had it
    driver::restore_factorisation(pb, &state)?;
    if state.iteration > 0 {
        eprintln!(
            "resuming at iteration {} (beta {})",
            state.iteration, state.beta
        );
    }
    let (quiet, every, stop_after) = (r.args.quiet, r.args.checkpoint_every, r.args.stop_after);
    if !quiet {
        eprintln!(
            "{}: {} cells, {} equations, {:?}, at most {} iterations, beta 1 -> {}",
            r.d.name,
            n,
            pb.model.n_equations,
            settings.method,
            settings.max_iterations,
            settings.continuation.beta_max
        );
    }
    let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
        let b = ProgressBar::new(settings.max_iterations as u64);
        b.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}").expect("template"));
        b
    });
    let outcome = driver::run(pb, settings, &mut state, &mut |log, st| {
        match &bar {
            Some(b) => {
                b.set_position(log.iteration as u64);
                b.println(progress_line(log));
            }
            None if !quiet => eprintln!("{}", progress_line(log)),
            None => {}
        }
        let stop_now = stop_after.is_some_and(|k| log.iteration >= k);
        if stop_now || (every > 0 && log.iteration.is_multiple_of(every)) {
            r.checkpoint(st, None)?;
        }
        Ok::<_, CommandError>(!stop_now)
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let outcome = outcome?;
    let status = Status::of_stop(&outcome.stop);
    let stop = match &outcome.stop {
        StopReason::Converged { criterion } => format!("{criterion} below optimizer.tolerance"),
        StopReason::MaxIterations => "iteration limit".to_string(),
        StopReason::Interrupted => format!(
            "stopped after {} iterations (--stop-after); continue with optimise --resume {}",
            state.iteration,
            r.dir.display()
        ),
        StopReason::SolveFailed { .. } => "equilibrium solve failed".to_string(),
    };
    let extra = Optimised {
        objective_reported: Some(pb.objective.reported(outcome.evaluation.objective)),
        stop: Some(stop),
        ..Optimised::of(&outcome, &state)
    };
    let timing = Timing::of_run(r.t0.elapsed().as_secs_f64(), &state.history);
    let mut result = ShapeResult::of_outcome(r.d, r.built, &outcome, "optimise", timing, extra);
    if let Some(failure) = SolveFailure::of_stop(&outcome.stop) {
        result.failure = Some(failure);
    }
    let (ev, dir) = (&outcome.evaluation, r.dir);
    let (level, eq, energies) = (&ev.illumination, &ev.equilibrium, &outcome.element_energies);
    output::write_outputs(&result, r.built, level, eq, energies, dir)
        .map_err(CommandError::failed)?;
    output::write_pattern(&pb.model.mesh, level, plan_view(&r.d.geometry), dir)
        .map_err(CommandError::failed)?;
    output::write_history(&state.history, dir).map_err(CommandError::failed)?;
    if !quiet {
        eprintln!(
            "{status} after {} iterations; results in {}",
            state.iteration,
            dir.display()
        );
    }
    match status {
        Status::SolveFailed => Err(CommandError::SolveFailed),
        _ => Ok(()),
    }
}
