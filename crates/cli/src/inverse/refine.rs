//! `inverse lookup --refine N`: optimisation iterations started from a looked-up pattern.

use std::path::{Path, PathBuf};
use std::time::Instant;

use lce_output::result::{Optimised, RefinedShape, Status, Timing};

use crate::optimise;
use crate::problem::{bad, failed, CommandError};
use lce_designfile::{self as design, build};
use lce_opt::objective::distance;

/// What a refinement reached.
pub(super) struct Refined {
    pub(super) reached: [f64; 3],
    pub(super) error: f64,
    /// Error of the first iterate, P(F(ρ0)) of the looked-up pattern ρ0.
    pub(super) start_error: f64,
    pub(super) fraction: f64,
    pub(super) iterations: usize,
    /// The iteration whose design is reported (iterations + 1: the design after the last
    /// update).
    pub(super) best_iteration: usize,
    pub(super) status: Status,
    pub(super) stop: String,
    pub(super) code: u8,
    pub(super) folder: PathBuf,
}

/// `--refine N`: the base design's optimisation problem (its filter, projection, area limit
/// and optimizer tolerance), aimed at the lookup's wanted position, run for at most N MMA
/// iterations from the looked-up pattern. The start is a 0/1 pattern, so the projection starts
/// at β = beta_max (from β = 1 the pattern would be smeared grey before it could improve),
/// and MMA's first steps are kept small (see `REFINE_ASY_INIT`).
pub(super) struct Refiner {
    pb: lce_opt::problem::IlluminationProblem,
    settings: lce_opt::driver::DriverSettings,
    node: usize,
    length: f64,
}

/// MMA's initial asymptote distance for a refinement. At β = beta_max only the cells at the
/// pattern's edges have a projection slope, and there it is large (β/2 at the threshold), so
/// a full move limit of these cells shifts the edges by a whole cell and overshoots a target
/// that is already within a fraction of a cell. Close asymptotes bound the first steps to
/// 0.9 × this value; they widen by 1.2 per iteration while the steps keep their direction and
/// narrow by 0.7 when they oscillate.
const REFINE_ASY_INIT: f64 = 0.05;

impl Refiner {
    pub(super) fn new(
        base: &Path,
        d: &design::Design,
        node: usize,
        iterations: usize,
    ) -> Result<Self, CommandError> {
        let opt = d.optimizer.clone().ok_or_else(|| {
            bad(
                base,
                "optimizer",
                "--refine needs the base design's optimizer settings",
            )
        })?;
        let beta = d
            .filter
            .as_ref()
            .map(|f| f.projection.beta_max)
            .unwrap_or(16.0);
        let pb = design::problem(base, d, beta)?;
        let settings = lce_opt::driver::DriverSettings {
            method: lce_opt::driver::Method::Mma,
            max_iterations: iterations,
            tolerance: opt.tolerance,
            move_limit: opt.move_limit,
            asy_init: REFINE_ASY_INIT,
            continuation: lce_opt::projection::Continuation {
                beta_start: beta,
                ..lce_opt::projection::Continuation::doubling(beta, iterations)
            },
        };
        Ok(Refiner {
            pb,
            settings,
            node,
            length: d.geometry.length_scale(),
        })
    }

    pub(super) fn run(
        &mut self,
        d: &design::Design,
        built: &build::Built,
        wanted: [f64; 3],
        start: &[f64],
        start_eq: &lce_fem::solver::Equilibrium,
        dir: &Path,
    ) -> Result<Refined, CommandError> {
        use lce_opt::driver::{self, DriverState};
        let t0 = Instant::now();
        let failed = |e: &dyn std::fmt::Display| failed(format!("refinement: {e}"));
        self.pb.objective = lce_opt::objective::Objective::Position {
            node: self.node,
            target: wanted,
            length: self.length,
        };
        let mut state = DriverState::at_start(start.to_vec(), &self.settings.continuation);
        if start_eq.status == lce_fem::solver::SolveStatus::Converged {
            state.warm_start = Some(start_eq.state.clone());
            state.prev_illumination = Some(start.to_vec());
            driver::restore_factorisation(&mut self.pb, &state).map_err(|e| failed(&e))?;
        }
        // MMA is not monotone here: near the target it overshoots and the asymptotes narrow
        // again, so the refined design is the best one evaluated (`DriverState::best`: the
        // lowest objective within the constraints), unless the last update improved on it
        let mut history = Vec::new();
        let stop = driver::optimise(&mut self.pb, &self.settings, &mut state, &mut |log, _| {
            history.push(log.clone());
            true
        })
        .map_err(|e| failed(&e))?;
        let (ev, _, best) =
            driver::reported_design(&mut self.pb, &state).map_err(|e| failed(&e))?;
        // the reported design is the kept best one, or else the last design: after the last
        // update (iteration + 1), unless the run stopped on the target distance, which stops
        // before updating, so that its last design is the one iteration `state.iteration`
        // evaluated
        let stopped_before_update = matches!(
            stop,
            lce_opt::driver::StopReason::Converged {
                criterion: lce_opt::driver::Criterion::TargetDistance
            }
        );
        let best_iteration = best.unwrap_or(state.iteration + usize::from(!stopped_before_update));
        let energies = self.pb.solver.shell.assembler.element_energies().to_vec();
        let (status, code) = optimise::status_of(&stop);
        let stop_text = match &stop {
            lce_opt::driver::StopReason::Converged { criterion } => {
                format!("{criterion} below optimizer.tolerance")
            }
            lce_opt::driver::StopReason::SolveFailed { message, .. } => {
                format!("equilibrium solve failed: {message}")
            }
            _ => "iteration limit (--refine)".to_string(),
        };
        let x = ev.equilibrium.state.positions[self.node];
        let reached = [x[0], x[1], x[2]];
        let error = distance(reached, wanted);
        let start_error = history
            .first()
            .map(|l| self.pb.objective.reported(l.objective))
            .unwrap_or(f64::NAN);
        let fraction = self.pb.fraction(&ev.illumination);
        std::fs::create_dir_all(dir).map_err(|e| failed(&e))?;
        let sum = |f: fn(&lce_opt::driver::IterationLog) -> f64| history.iter().map(f).sum::<f64>();
        let timing = Timing {
            total_s: Some(t0.elapsed().as_secs_f64()),
            fem_s: Some(sum(|l| l.fem_s)),
            adjoint_s: Some(sum(|l| l.adjoint_s)),
            update_s: Some(sum(|l| l.update_s)),
        };
        let extra = RefinedShape {
            optimised: Optimised {
                objective: ev.objective,
                objective_reported: Some(error),
                iterations: state.iteration,
                best_iteration: Some(best_iteration),
                beta: state.beta,
                stop: Some(stop_text.clone()),
            },
            target: wanted,
            error,
            error_percent_of_length: 100.0 * error / self.length,
            start_error,
        };
        let (level, eq) = (&ev.illumination, &ev.equilibrium);
        let command = "inverse lookup --refine";
        let mut result = crate::output::shape_result(d, built, level, eq, command, timing, extra);
        result.status = status;
        crate::output::write_outputs(&result, built, level, eq, &energies, dir)
            .map_err(|e| failed(&e))?;
        optimise::write_pattern(&self.pb.model.mesh, &ev.illumination, dir)
            .map_err(|e| failed(&e))?;
        optimise::write_history(&history, dir).map_err(|e| failed(&e))?;
        Ok(Refined {
            reached,
            error,
            start_error,
            fraction,
            iterations: state.iteration,
            best_iteration,
            status,
            stop: stop_text,
            code,
            folder: dir.to_path_buf(),
        })
    }
}
