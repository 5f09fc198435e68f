//! The steps of the optimisation loop (`driver::optimise`, docs/theory.md §9): evaluation,
//! responses, update, bookkeeping of the best design and the stop and continuation tests.

use std::time::Instant;

use lce_fem::model::ShellState;
use lce_fem::solver::SolveStatus;

use super::{
    BestDesign, Criterion, DriverError, DriverSettings, DriverState, IterationLog, Method,
    StopReason,
};
use crate::mma::{ClarabelOptions, MmaSettings, MmaState, SubproblemSolver};
use crate::oc::OcSettings;
use crate::problem::{DesignEvaluation, IlluminationProblem};
use crate::update::{DesignUpdate, Mma, Oc, Responses};
use crate::OptError;

/// The objective as MMA sees it, scaled to 10 at the first iteration (J₁ = 10 s). A squared
/// distance J = |x_p − x*|²/L² (+ the transition penalty) is passed as 10 √(J/J₁): the same
/// minimisers, but a gradient that does not vanish at a reached target, so that MMA's
/// separable approximation keeps its curvature there instead of letting the step run to the
/// asymptotes (docs/theory.md §9).
fn mma_objective(problem: &IlluminationProblem, ev: &DesignEvaluation, s: f64) -> (f64, Vec<f64>) {
    if problem.objective.relative_distance(ev.objective).is_some() {
        let j1 = 10.0 * s;
        let r = (ev.objective.max(1e-300) / j1).sqrt();
        let df0 = ev
            .objective_gradient
            .iter()
            .map(|g| 10.0 * g / (2.0 * r * j1))
            .collect();
        (10.0 * r, df0)
    } else {
        (
            ev.objective / s,
            ev.objective_gradient.iter().map(|g| g / s).collect(),
        )
    }
}

/// The design `rho` evaluated under the projection at `beta`, Newton started from `start`.
pub(super) fn evaluate(
    problem: &mut IlluminationProblem,
    rho: &[f64],
    beta: f64,
    start: Option<&ShellState>,
) -> Result<DesignEvaluation, DriverError> {
    let projection = problem.projection(beta)?;
    Ok(problem.evaluate(rho, &projection, start)?)
}

/// Count the iteration just done (its objective is the next one's reference), add its line
/// to the history and return it; `change_kkt` = [design change, KKT residual], `seconds` =
/// [evaluation, update].
pub(super) fn count_iteration(
    state: &mut DriverState,
    ev: &DesignEvaluation,
    change_kkt: [f64; 2],
    seconds: [f64; 2],
    t0: Instant,
) -> IterationLog {
    state.last_objective = Some(ev.objective);
    state.iteration += 1;
    state.iterations_at_beta += 1;
    let log = IterationLog {
        iteration: state.iteration,
        objective: ev.objective,
        constraint: ev.constraint,
        change: change_kkt[0],
        non_discreteness: ev.non_discreteness,
        beta: state.beta,
        kkt_residual: change_kkt[1],
        newton_iterations: ev.equilibrium.iterations,
        seconds: t0.elapsed().as_secs_f64(),
        fem_s: seconds[0] - ev.adjoint_s,
        adjoint_s: ev.adjoint_s,
        update_s: seconds[1],
    };
    state.history.push(log.clone());
    log
}

/// What one update of the design did.
pub(super) struct Update {
    /// max_e |Δρ_e|.
    pub change: f64,
    pub kkt_residual: f64,
    /// The iteration's relative objective change (`relative_objective_change`).
    pub relative_objective_change: f64,
    pub seconds: f64,
}

/// One update of ρ by the rule of `settings.method` from the responses of `ev`.
pub(super) fn update(
    problem: &IlluminationProblem,
    settings: &DriverSettings,
    mma: &MmaSettings,
    state: &mut DriverState,
    ev: &DesignEvaluation,
    final_beta: bool,
) -> Result<Update, DriverError> {
    let t1 = Instant::now();
    let old = state.rho.clone();
    let responses = responses(problem, ev, state.objective_scale, final_beta);
    let step = rule(settings, &mut state.mma, mma).update(&mut state.rho, &responses)?;
    let seconds = t1.elapsed().as_secs_f64();
    Ok(Update {
        change: max_change(&state.rho, &old),
        kkt_residual: step.kkt_residual,
        relative_objective_change: relative_objective_change(state, ev.objective),
        seconds,
    })
}

/// Check the state against the problem (a fresh state gets one MMA row per constraint: the
/// area fraction and, if bounded, the non-discreteness) and return MMA's settings.
pub(super) fn prepare(
    problem: &IlluminationProblem,
    settings: &DriverSettings,
    state: &mut DriverState,
) -> Result<MmaSettings, DriverError> {
    let n = state.rho.len();
    let m = 1 + problem.non_discreteness_max.is_some() as usize;
    if state.mma.m != m {
        if state.mma.iteration > 0 {
            return Err(OptError::Configuration(format!(
                "the optimiser state has {} constraints, the problem {m}",
                state.mma.m
            ))
            .into());
        }
        state.mma = MmaState::new(n, m);
    }
    if m > 1 && settings.method == Method::Oc {
        return Err(OptError::Configuration(
            "OC handles the area constraint only; a non-discreteness bound needs MMA".into(),
        )
        .into());
    }
    let mut mma = MmaSettings::new(m);
    // Clarabel solves every subproblem here. The fast path (`mma::dual`) gives the same
    // updates to round-off, but the position objectives of the shipped designs amplify
    // round-off over their iterations, and the designs' reference histories
    // (tests/regression.rs) are those of this path.
    mma.solver = SubproblemSolver::Clarabel(ClarabelOptions::default());
    mma.move_limit = settings.move_limit;
    mma.asy_init = settings.asy_init;
    Ok(mma)
}

/// The update rule of `settings.method`.
fn rule<'a>(
    settings: &DriverSettings,
    state: &'a mut MmaState,
    mma: &'a MmaSettings,
) -> Box<dyn DesignUpdate + 'a> {
    match settings.method {
        Method::Mma => Box::new(Mma {
            state,
            settings: mma,
        }),
        Method::Oc => Box::new(Oc {
            settings: OcSettings {
                move_limit: settings.move_limit,
                ..Default::default()
            },
        }),
    }
}

/// The stop of a design whose equilibrium failed, None if it converged.
pub(super) fn solve_failure(ev: &DesignEvaluation) -> Option<StopReason> {
    match &ev.equilibrium.status {
        SolveStatus::Failed {
            last_load_factor,
            reason,
        } => Some(StopReason::SolveFailed {
            last_load_factor: *last_load_factor,
            message: reason.clone(),
        }),
        _ => None,
    }
}

/// Keep the equilibrium (and the Newton solver's memory) the next design starts from, and
/// fix the objective scale at the first iteration.
pub(super) fn remember_equilibrium(
    problem: &IlluminationProblem,
    state: &mut DriverState,
    ev: &DesignEvaluation,
) {
    state.warm_start = Some(ev.equilibrium.state.clone());
    state.prev_illumination = Some(ev.illumination.clone());
    state.predictor_memory = problem.solver.newton.predictor_memory.clone();
    if state.objective_scale == 0.0 {
        state.objective_scale = ev.objective.abs().max(1e-12) / 10.0;
    }
}

/// Keep the design just evaluated if it beats the best one so far (`BestDesign::better_than`).
pub(super) fn keep_best(state: &mut DriverState, ev: &DesignEvaluation, excess: f64) {
    if ev.objective.is_finite()
        && state
            .best
            .as_ref()
            .is_none_or(|b| !b.better_than(ev.objective, excess))
    {
        state.best = Some(BestDesign {
            iteration: state.iteration + 1,
            rho: state.rho.clone(),
            objective: ev.objective,
            violation: excess,
        });
    }
}

/// A position target reached within tolerance × L (not with a transition penalty, whose
/// minimum is unknown): the loop stops before updating.
pub(super) fn target_reached(
    problem: &IlluminationProblem,
    ev: &DesignEvaluation,
    tolerance: f64,
) -> bool {
    problem.transition.is_none()
        && problem
            .objective
            .relative_distance(ev.objective)
            .is_some_and(|d| d < tolerance)
}

/// The responses the update sees: the scaled objective (`mma_objective`), the area constraint
/// g/S (the power budget g/P_max) and, with a non-discreteness bound, ND/ND_max − 1 ≤ 0, switched on at the final β
/// (before it the projection cannot make the filtered field discrete; the row stays,
/// inactive, to keep m fixed).
fn responses(
    problem: &IlluminationProblem,
    ev: &DesignEvaluation,
    scale: f64,
    final_beta: bool,
) -> Responses {
    let n = ev.objective_gradient.len();
    let (objective, objective_gradient) = mma_objective(problem, ev, scale);
    let fmax = problem.constraint_scale();
    let mut constraints = vec![ev.constraint / fmax];
    let mut dg: Vec<f64> = ev.constraint_gradient.iter().map(|g| g / fmax).collect();
    if let Some(nd_max) = problem.non_discreteness_max {
        if final_beta {
            constraints.push(ev.non_discreteness / nd_max - 1.0);
            dg.extend(ev.non_discreteness_gradient.iter().map(|d| d / nd_max));
        } else {
            constraints.push(-1.0);
            dg.extend(std::iter::repeat_n(0.0, n));
        }
    }
    Responses {
        objective,
        objective_gradient,
        constraints,
        constraint_gradients: dg,
    }
}

/// max_e |ρ_e − ρ_old,e|.
fn max_change(rho: &[f64], old: &[f64]) -> f64 {
    rho.iter()
        .zip(old)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
}

/// The relative objective change against the last iteration, floored at 1e-6 of the initial
/// objective (10 × the scale) so that an objective tending to zero (a reachable target) can
/// still stop; infinite at the first iteration.
fn relative_objective_change(state: &DriverState, objective: f64) -> f64 {
    let floor = 1e-6 * 10.0 * state.objective_scale;
    state
        .last_objective
        .map(|j| (objective - j).abs() / j.abs().max(floor))
        .unwrap_or(f64::INFINITY)
}

/// Which change fell below the tolerance, the design's first.
pub(super) fn converged(change: f64, rel_obj: f64, settings: &DriverSettings) -> Option<Criterion> {
    if change < settings.tolerance {
        Some(Criterion::DesignChange)
    } else if rel_obj < settings.tolerance {
        Some(Criterion::ObjectiveChange)
    } else {
        None
    }
}

/// The β continuation: raise β when the continuation says the design has settled at this β.
pub(super) fn raise_beta(settings: &DriverSettings, state: &mut DriverState, change: f64) {
    if settings
        .continuation
        .should_raise(state.iterations_at_beta, change)
    {
        if let Some(b) = settings.continuation.next_beta(state.beta) {
            state.beta = b;
            state.iterations_at_beta = 0;
        }
    }
}
