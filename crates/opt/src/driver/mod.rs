//! The optimisation loop (docs/theory.md §9), readable in one screen like top88's:
//! ρ → filter → projection → equilibrium → objective and constraint → adjoint → MMA or OC
//! update → log, with β continuation, stopping on design and objective change or the
//! iteration limit. Its steps are the small functions of [`step`].
//!
//! β lives in [`DriverState::beta`] alone: the continuation raises it there, and every
//! evaluation is given the projection at that β.

mod step;

use std::time::Instant;

use lce_fem::model::ShellState;
use lce_fem::solver::{PredictorMemory, SolveStatus};
use lce_fem::FemError;

use crate::mma::MmaState;
use crate::problem::{DesignEvaluation, IlluminationProblem};
use crate::projection::Continuation;
use crate::OptError;
use step::{
    converged, count_iteration, evaluate, keep_best, prepare, raise_beta, remember_equilibrium,
    solve_failure, target_reached, update,
};

/// Which update rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Mma,
    Oc,
}

/// Driver settings.
#[derive(Debug, Clone, PartialEq)]
pub struct DriverSettings {
    pub method: Method,
    pub max_iterations: usize,
    /// Stop when max |Δρ| < tolerance or the relative objective change < tolerance, at the
    /// final β.
    pub tolerance: f64,
    pub move_limit: f64,
    /// MMA's initial asymptote distance, a fraction of the variable range (Svanberg's 0.5).
    /// It bounds the first two steps (x ± 0.9 · asy_init, inside the move limit); a warm start
    /// from a near-optimal design takes a smaller one, and the asymptotes then widen by 1.2
    /// per iteration while the steps keep their direction.
    pub asy_init: f64,
    pub continuation: Continuation,
}

/// One line of the optimisation history.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationLog {
    pub iteration: usize,
    pub objective: f64,
    /// Illuminated fraction minus its limit (feasible ≤ 0).
    pub constraint: f64,
    pub change: f64,
    pub non_discreteness: f64,
    pub beta: f64,
    pub kkt_residual: f64,
    pub newton_iterations: usize,
    pub seconds: f64,
    pub fem_s: f64,
    pub adjoint_s: f64,
    pub update_s: f64,
}

/// Which test of [`StopReason::Converged`] stopped the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// A position target reached: |x_p − x*| / L below the tolerance (checked before the
    /// update, so the last design evaluated is the one reported).
    TargetDistance,
    /// max |Δρ| of the last update below the tolerance.
    DesignChange,
    /// The relative objective change of the last iteration below the tolerance.
    ObjectiveChange,
}

impl Criterion {
    /// The words result.json's `stop` uses for it ("… below optimizer.tolerance").
    pub fn text(self) -> &'static str {
        match self {
            Criterion::TargetDistance => "distance to the target",
            Criterion::DesignChange => "design change",
            Criterion::ObjectiveChange => "objective change",
        }
    }
}

impl std::fmt::Display for Criterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.text())
    }
}

/// Why the loop stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// At the final β: a position target reached within tolerance × L by a feasible design,
    /// or (after at least `min_interval` iterations there) the design change or the relative
    /// objective change below the tolerance (`criterion` says which).
    Converged {
        criterion: Criterion,
    },
    MaxIterations,
    /// The caller asked to stop (for a checkpoint to resume from).
    Interrupted,
    SolveFailed {
        last_load_factor: f64,
        message: String,
    },
}

/// Continuation and optimiser state: everything a resumed run needs.
#[derive(Debug, Clone)]
pub struct DriverState {
    pub rho: Vec<f64>,
    /// The projection sharpness of the next evaluation (the continuation's β).
    pub beta: f64,
    pub iterations_at_beta: usize,
    pub iteration: usize,
    pub mma: MmaState,
    pub last_objective: Option<f64>,
    /// Objective scale fixed at the first iteration (MMA works with f0 / scale).
    pub objective_scale: f64,
    pub warm_start: Option<ShellState>,
    /// Illumination of the design whose equilibrium is `warm_start` (its tangent is the
    /// factorisation the next warm start begins with).
    pub prev_illumination: Option<Vec<f64>>,
    /// The Newton solver's second-order predictor memory after the last evaluation.
    pub predictor_memory: Option<PredictorMemory>,
    /// The best design evaluated at the final β (None before the final β is reached).
    pub best: Option<BestDesign>,
    /// One line per iteration done, in order (`history[k].iteration == k + 1`).
    pub history: Vec<IterationLog>,
}

/// A design evaluated by the loop, kept because MMA is not monotone: near a reached target
/// it overshoots and cycles, so the design after the last update need not be the best one.
#[derive(Debug, Clone, PartialEq)]
pub struct BestDesign {
    /// The iteration that evaluated it (1-based, as in the history).
    pub iteration: usize,
    pub rho: Vec<f64>,
    pub objective: f64,
    /// Largest constraint excess, max(0, g, ND − ND_max): 0 for a feasible design.
    pub violation: f64,
}

impl BestDesign {
    /// Order: any feasible design beats an infeasible one; feasible designs by the
    /// objective, infeasible ones by the excess.
    pub fn better_than(&self, objective: f64, violation: f64) -> bool {
        match (self.violation <= 0.0, violation <= 0.0) {
            (true, true) => self.objective < objective,
            (true, false) => true,
            (false, true) => false,
            (false, false) => self.violation < violation,
        }
    }
}

/// The constraint excess of an evaluation, max(0, g, ND − ND_max).
pub fn violation(problem: &IlluminationProblem, ev: &DesignEvaluation) -> f64 {
    let nd = problem
        .non_discreteness_max
        .map_or(0.0, |b| ev.non_discreteness - b);
    ev.constraint.max(nd).max(0.0)
}

impl DriverState {
    /// The state before the first iteration of a run with this continuation (β at its
    /// `beta_start`).
    pub fn at_start(rho0: Vec<f64>, continuation: &Continuation) -> Self {
        Self::new(rho0, continuation.beta_start)
    }

    pub fn new(rho0: Vec<f64>, beta_start: f64) -> Self {
        let n = rho0.len();
        DriverState {
            rho: rho0,
            beta: beta_start,
            iterations_at_beta: 0,
            iteration: 0,
            mma: MmaState::new(n, 1),
            last_objective: None,
            objective_scale: 0.0,
            warm_start: None,
            prev_illumination: None,
            predictor_memory: None,
            best: None,
            history: Vec::new(),
        }
    }

    /// The β the last evaluation was projected with: that of the last iteration (the
    /// continuation may have raised `beta` after it), or `beta` before any iteration.
    pub fn evaluated_beta(&self) -> f64 {
        self.history.last().map_or(self.beta, |l| l.beta)
    }
}

/// Rebuild the Newton solver's state a resumed run needs, exactly as the interrupted run had
/// it: the factorisation of the tangent at the warm-start state under its own illumination
/// (through a thermal chain, its temperature field; assembly is deterministic) and the
/// predictor memory.
pub fn restore_factorisation(
    problem: &mut IlluminationProblem,
    state: &DriverState,
) -> Result<(), DriverError> {
    if let Some(m) = &state.predictor_memory {
        if m.correction.len() != problem.model.n_equations {
            return Err(OptError::Configuration(format!(
                "the predictor memory has {} entries, the model {} equations",
                m.correction.len(),
                problem.model.n_equations
            ))
            .into());
        }
    }
    problem.solver.newton.predictor_memory = state.predictor_memory.clone();
    if let (Some(ws), Some(il)) = (&state.warm_start, &state.prev_illumination) {
        let field = problem.shell_field(il)?;
        problem
            .solver
            .factorise_tangent_at(&problem.model, ws, &field)?;
    }
    Ok(())
}

/// Errors of the driver.
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    #[error(transparent)]
    Fem(#[from] FemError),
    #[error(transparent)]
    Opt(#[from] OptError),
}

/// Run the loop from `state` until a stop criterion. `on_iteration` sees every line (already
/// in `state.history`) and may ask to stop early (`Ok(false)`, e.g. for a checkpoint to
/// resume from) or fail (its error ends the loop). Errors of the loop are converted into the
/// caller's error type.
pub fn optimise<E: From<DriverError>>(
    problem: &mut IlluminationProblem,
    settings: &DriverSettings,
    state: &mut DriverState,
    on_iteration: &mut dyn FnMut(&IterationLog, &DriverState) -> Result<bool, E>,
) -> Result<StopReason, E> {
    let mma = prepare(problem, settings, state)?;
    while state.iteration < settings.max_iterations {
        let t0 = Instant::now();
        let ev = evaluate(problem, &state.rho, state.beta, state.warm_start.as_ref())?;
        let t_eval = t0.elapsed().as_secs_f64();
        if let Some(stop) = solve_failure(&ev) {
            return Ok(stop);
        }
        remember_equilibrium(problem, state, &ev);
        let final_beta = settings.continuation.next_beta(state.beta).is_none();
        let excess = violation(problem, &ev);
        if final_beta {
            keep_best(state, &ev, excess);
        }
        if final_beta && excess <= 0.0 && target_reached(problem, &ev, settings.tolerance) {
            let log = count_iteration(state, &ev, [0.0, f64::NAN], [t_eval, 0.0], t0);
            on_iteration(&log, state)?;
            let criterion = Criterion::TargetDistance;
            return Ok(StopReason::Converged { criterion });
        }
        let step = update(problem, settings, &mma, state, &ev, final_beta)?;
        let change_kkt = [step.change, step.kkt_residual];
        let log = count_iteration(state, &ev, change_kkt, [t_eval, step.seconds], t0);
        let settled = final_beta && state.iterations_at_beta >= settings.continuation.min_interval;
        let criterion = converged(step.change, step.relative_objective_change, settings);
        if let (true, Some(criterion)) = (settled, criterion) {
            on_iteration(&log, state)?;
            return Ok(StopReason::Converged { criterion });
        }
        raise_beta(settings, state, step.change);
        if !on_iteration(&log, state)? {
            return Ok(StopReason::Interrupted);
        }
    }
    Ok(StopReason::MaxIterations)
}

/// How a run ended: why the loop stopped, and the design it reports ([`reported_design`]).
#[derive(Debug, Clone)]
pub struct Outcome {
    pub stop: StopReason,
    /// The reported design's evaluation.
    pub evaluation: DesignEvaluation,
    /// Its design variables.
    pub rho: Vec<f64>,
    /// The iteration that evaluated it if it is the kept best design (None: the design after
    /// the last update).
    pub best_iteration: Option<usize>,
    /// Strain energy per triangle at its equilibrium.
    pub element_energies: Vec<f64>,
}

/// [`optimise`] from `state`, then the evaluation of the design the run reports.
pub fn run<E: From<DriverError>>(
    problem: &mut IlluminationProblem,
    settings: &DriverSettings,
    state: &mut DriverState,
    on_iteration: &mut dyn FnMut(&IterationLog, &DriverState) -> Result<bool, E>,
) -> Result<Outcome, E> {
    let stop = optimise(problem, settings, state, on_iteration)?;
    let (evaluation, rho, best_iteration) = reported_design(problem, state)?;
    let element_energies = problem.solver.shell.assembler.element_energies().to_vec();
    Ok(Outcome {
        stop,
        evaluation,
        rho,
        best_iteration,
        element_energies,
    })
}

/// The design a run reports: the one after the last update, unless the loop evaluated a
/// better one at the final β (`DriverState::best`; MMA is not monotone near a reached
/// target), both projected with the β of the last iteration ([`DriverState::evaluated_beta`]).
/// Returns its evaluation, its design variables and, if it is the kept best design, the
/// iteration that evaluated it.
pub fn reported_design(
    problem: &mut IlluminationProblem,
    state: &DriverState,
) -> Result<(DesignEvaluation, Vec<f64>, Option<usize>), DriverError> {
    let beta = state.evaluated_beta();
    let ev = evaluate(problem, &state.rho, beta, state.warm_start.as_ref())?;
    if let Some(best) = &state.best {
        let solved = ev.equilibrium.status == SolveStatus::Converged;
        if !solved || best.better_than(ev.objective, violation(problem, &ev)) {
            let from = ev.equilibrium.state.clone();
            let ev = evaluate(problem, &best.rho, beta, Some(&from))?;
            return Ok((ev, best.rho.clone(), Some(best.iteration)));
        }
    }
    Ok((ev, state.rho.clone(), None))
}

#[cfg(test)]
mod tests {
    use super::{BestDesign, DriverState, IterationLog};

    fn kept(objective: f64, violation: f64) -> BestDesign {
        BestDesign {
            iteration: 1,
            rho: vec![],
            objective,
            violation,
        }
    }

    #[test]
    fn feasible_designs_rank_by_objective_and_beat_infeasible_ones() {
        assert!(kept(1.0, 0.0).better_than(2.0, 0.0));
        assert!(!kept(2.0, 0.0).better_than(1.0, 0.0));
        assert!(kept(5.0, 0.0).better_than(1.0, 1e-3));
        assert!(!kept(1.0, 1e-3).better_than(5.0, 0.0));
        assert!(kept(1.0, 1e-3).better_than(0.5, 2e-3));
        assert!(!kept(1.0, 1e-3).better_than(1.0, 1e-3));
    }

    /// The continuation may raise β after the last iteration; the reported design is still
    /// projected with the β that iteration used.
    #[test]
    fn evaluated_beta_is_that_of_the_last_iteration() {
        let mut s = DriverState::new(vec![0.5; 3], 1.0);
        assert_eq!(s.evaluated_beta(), 1.0);
        s.history.push(IterationLog {
            iteration: 1,
            objective: 1.0,
            constraint: 0.0,
            change: 0.1,
            non_discreteness: 1.0,
            beta: 8.0,
            kkt_residual: 0.0,
            newton_iterations: 3,
            seconds: 0.0,
            fem_s: 0.0,
            adjoint_s: 0.0,
            update_s: 0.0,
        });
        s.iteration = 1;
        s.beta = 16.0;
        assert_eq!(s.evaluated_beta(), 8.0);
    }
}
