//! The optimisation loop (docs/theory.md §9), readable in one screen like top88's:
//! ρ → filter → projection → equilibrium → objective and constraint → adjoint → MMA or OC
//! update → log, with β continuation, stopping on design and objective change or the
//! iteration limit.

use std::time::Instant;

use lce_fem::model::ShellState;
use lce_fem::solver::{PredictorMemory, SolveStatus};
use lce_fem::FemError;

use crate::mma::{MmaSettings, MmaState};
use crate::oc::OcSettings;
use crate::problem::{DesignEvaluation, IlluminationProblem};
use crate::projection::Continuation;
use crate::update::{DesignUpdate, Mma, Oc, Responses};
use crate::OptError;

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
        }
    }
}

/// Rebuild the Newton solver's state a resumed run needs, exactly as the interrupted run had
/// it: the factorisation of the tangent at the warm-start state under its own illumination
/// (assembly is deterministic) and the predictor memory.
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
        problem
            .solver
            .factorise_tangent_at(&problem.model, ws, il)?;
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

/// Count the iteration just done (its objective is the next one's reference) and return its
/// history line; `change_kkt` = [design change, KKT residual].
fn count_iteration(
    state: &mut DriverState,
    ev: &DesignEvaluation,
    change_kkt: [f64; 2],
    t0: Instant,
    t_eval: f64,
    update_s: f64,
) -> IterationLog {
    state.last_objective = Some(ev.objective);
    state.iteration += 1;
    state.iterations_at_beta += 1;
    IterationLog {
        iteration: state.iteration,
        objective: ev.objective,
        constraint: ev.constraint,
        change: change_kkt[0],
        non_discreteness: ev.non_discreteness,
        beta: state.beta,
        kkt_residual: change_kkt[1],
        newton_iterations: ev.equilibrium.iterations,
        seconds: t0.elapsed().as_secs_f64(),
        fem_s: t_eval - ev.adjoint_s,
        adjoint_s: ev.adjoint_s,
        update_s,
    }
}

/// Run the loop from `state` until a stop criterion; `on_iteration` sees every line and may
/// ask to stop early (return false), e.g. for checkpoints or a user interrupt.
pub fn optimise(
    problem: &mut IlluminationProblem,
    settings: &DriverSettings,
    state: &mut DriverState,
    on_iteration: &mut dyn FnMut(&IterationLog, &DriverState) -> bool,
) -> Result<StopReason, DriverError> {
    let mma = prepare(problem, settings, state)?;
    while state.iteration < settings.max_iterations {
        let t0 = Instant::now();
        problem.set_beta(state.beta)?;
        let ev = problem.evaluate(&state.rho, state.warm_start.as_ref())?;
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
            let log = count_iteration(state, &ev, [0.0, f64::NAN], t0, t_eval, 0.0);
            on_iteration(&log, state);
            let criterion = Criterion::TargetDistance;
            return Ok(StopReason::Converged { criterion });
        }
        let t1 = Instant::now();
        let old = state.rho.clone();
        let responses = responses(problem, &ev, state.objective_scale, final_beta);
        let step = rule(settings, &mut state.mma, &mma).update(&mut state.rho, &responses)?;
        let update_s = t1.elapsed().as_secs_f64();
        let change = max_change(&state.rho, &old);
        let rel_obj = relative_objective_change(state, ev.objective);
        let log = count_iteration(
            state,
            &ev,
            [change, step.kkt_residual],
            t0,
            t_eval,
            update_s,
        );
        let settled = final_beta && state.iterations_at_beta >= settings.continuation.min_interval;
        if let (true, Some(criterion)) = (settled, converged(change, rel_obj, settings)) {
            on_iteration(&log, state);
            return Ok(StopReason::Converged { criterion });
        }
        raise_beta(settings, state, change);
        if !on_iteration(&log, state) {
            return Ok(StopReason::Interrupted);
        }
    }
    Ok(StopReason::MaxIterations)
}

/// Check the state against the problem (a fresh state gets one MMA row per constraint: the
/// area fraction and, if bounded, the non-discreteness) and return MMA's settings.
fn prepare(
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
fn solve_failure(ev: &DesignEvaluation) -> Option<StopReason> {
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
fn remember_equilibrium(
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
fn keep_best(state: &mut DriverState, ev: &DesignEvaluation, excess: f64) {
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
fn target_reached(problem: &IlluminationProblem, ev: &DesignEvaluation, tolerance: f64) -> bool {
    problem.transition.is_none()
        && problem
            .objective
            .relative_distance(ev.objective)
            .is_some_and(|d| d < tolerance)
}

/// The responses the update sees: the scaled objective (`mma_objective`), the area constraint
/// g/S and, with a non-discreteness bound, ND/ND_max − 1 ≤ 0, switched on at the final β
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
    let fmax = problem.fraction_max;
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
fn converged(change: f64, rel_obj: f64, settings: &DriverSettings) -> Option<Criterion> {
    if change < settings.tolerance {
        Some(Criterion::DesignChange)
    } else if rel_obj < settings.tolerance {
        Some(Criterion::ObjectiveChange)
    } else {
        None
    }
}

/// The β continuation: raise β when the continuation says the design has settled at this β.
fn raise_beta(settings: &DriverSettings, state: &mut DriverState, change: f64) {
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

/// The design a run reports: the one after the last update, unless the loop evaluated a
/// better one at the final β (`DriverState::best`; MMA is not monotone near a reached
/// target). Returns its evaluation, its design variables and, if it is the kept best design,
/// the iteration that evaluated it.
pub fn reported_design(
    problem: &mut IlluminationProblem,
    state: &DriverState,
) -> Result<(DesignEvaluation, Vec<f64>, Option<usize>), DriverError> {
    let ev = problem.evaluate(&state.rho, state.warm_start.as_ref())?;
    if let Some(best) = &state.best {
        let solved = ev.equilibrium.status == SolveStatus::Converged;
        if !solved || best.better_than(ev.objective, violation(problem, &ev)) {
            let from = ev.equilibrium.state.clone();
            let ev = problem.evaluate(&best.rho, Some(&from))?;
            return Ok((ev, best.rho.clone(), Some(best.iteration)));
        }
    }
    Ok((ev, state.rho.clone(), None))
}

#[cfg(test)]
mod tests {
    use super::BestDesign;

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
}
