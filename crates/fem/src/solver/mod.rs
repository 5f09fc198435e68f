//! Newton–Raphson equilibrium of a `NonlinearProblem` (docs/theory.md §6): Newton at full load
//! from an explicit start, load increments with automatic cutting and growth as the fallback,
//! Euler predictors, secant-accelerated chord steps, a second-order predictor for warm starts
//! and a backtracking line search.
//!
//! - `iteration`: Newton iterations at one load factor, and the convergence test;
//! - `stepping`: load stepping from the initial state;
//! - `secant`: the secant-accelerated chord steps;
//! - `predictor`: the second-order predictor of warm starts and its memory;
//! - `line_search`: the line search on the directional residual;
//! - `arc_length`: path following through limit points by the cylindrical arc length.

mod arc_length;
mod iteration;
mod line_search;
mod predictor;
mod secant;
mod stepping;

use std::time::Duration;

pub use arc_length::{
    constraint_root, load_vector, next_length, predictor_sign, ArcLengthSettings, ArcStep,
    PathTrace,
};
pub use iteration::{FirstStep, IterationPlan, Iterations};
pub use predictor::{PredictorCheck, PredictorMemory};
pub use stepping::IncrementStart;

use crate::error::FemError;
use crate::linear::{LinearSolver, SparseSolver};
use crate::model::ShellState;
use crate::nonlinear::NonlinearProblem;

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Number of equal load increments to start with.
    pub load_steps: usize,
    /// Relative residual tolerance: |r| ≤ tol · max(λ|f_ref|, √Σ|f_e|²).
    pub tolerance: f64,
    /// Newton iterations allowed per increment before it is cut.
    pub max_iterations: usize,
    /// Retry a failed increment with a line search before cutting it. Plain Newton is
    /// tried first: for bending-dominated shells the full step, although it overshoots in
    /// energy, lands in the quadratic basin sooner than a damped one.
    pub line_search: bool,
    /// Smallest increment, as a fraction of the full load, before giving up.
    pub min_step: f64,
    /// Factorise the symmetric part of the tangent (LDLᵀ) instead of the full tangent (LU).
    /// None: automatic, symmetric unless the model carries external moments (a fixed-axis
    /// moment is not conservative, and the tangent's skew part then persists at
    /// equilibrium).
    pub symmetric_tangent: Option<bool>,
    /// Secant-accelerated chord steps tried after a Newton step before the next tangent is
    /// assembled and factorised (docs/theory.md §6); 0 turns them off.
    pub secant_steps: usize,
    /// Relative residual |r| / reference below which those steps are tried.
    pub secant_window: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings {
            load_steps: 10,
            tolerance: 1e-8,
            max_iterations: 25,
            line_search: true,
            min_step: 1e-4,
            symmetric_tangent: None,
            secant_steps: 6,
            secant_window: 1e-4,
        }
    }
}

/// Where a solve starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Start<S = ShellState> {
    /// From the initial state, by load stepping.
    Cold,
    /// Newton at full load from the equilibrium of a neighbouring problem (the previous
    /// design). With `reuse_factorisation`, when the linear solver holds a factorisation
    /// (that of `state`'s tangent under the previous problem), the first step uses it: a
    /// first-order predictor with the equilibrated tangent, instead of one carrying the
    /// not yet relaxed eigenstress of the new pattern, followed by the second-order
    /// predictor; such a start also gives up by the stall rule. Otherwise the start is plain
    /// Newton with the tangent at `state`, allowed all `max_iterations`.
    Warm { state: S, reuse_factorisation: bool },
    /// Newton at full load from a state carried over from a coarser mesh's equilibrium
    /// (`multilevel::EquilibriumSolver`); it gives up by the stall rule.
    Prolongated { state: S },
}

/// One accepted or rejected increment, for logs.
#[derive(Debug, Clone)]
pub struct StepLog {
    pub load_factor: f64,
    pub increment: f64,
    pub converged: bool,
    /// Residual norms |r_k| of the Newton iterations of this increment.
    pub residuals: Vec<f64>,
    pub reference: f64,
}

/// How an equilibrium solve ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveStatus {
    Converged,
    /// The increment could not be cut further; the state is the last converged one.
    Failed {
        last_load_factor: f64,
        reason: String,
    },
}

/// Result of an equilibrium solve.
#[derive(Debug, Clone)]
pub struct Equilibrium<S = ShellState> {
    pub state: S,
    pub load_factor: f64,
    pub status: SolveStatus,
    pub load_steps: usize,
    /// Newton iterations of the increments that gave this state (a start that failed
    /// before load stepping is not counted).
    pub iterations: usize,
    /// Secant-accelerated chord steps of this solve (not counted in `iterations`): those of
    /// the start when it converged, of the whole solve when it load-stepped.
    pub secant_steps: usize,
    /// Newton iterations on the coarser meshes of a coarse-mesh start, all levels (not
    /// counted in `iterations`; also those of a coarse start that failed).
    pub coarse_iterations: usize,
    pub final_residual: f64,
    pub energy: f64,
    /// Assembly time of this solve on this mesh.
    pub time_assembly: Duration,
}

/// The Newton driver: the linear solver (whose factorisation outlives a solve, for warm
/// starts and adjoint solves), the settings, the work counters and the predictor memory of
/// warm starts. The problem is given to each solve.
pub struct Newton<L = LinearSolver> {
    pub linear: L,
    pub settings: NewtonSettings,
    /// Assembly time and Newton iterations summed over every solve of this driver.
    pub total_assembly: Duration,
    pub total_iterations: usize,
    /// Secant-accelerated chord steps summed over every solve (each one residual-only
    /// assembly and one triangular solve).
    pub total_secant_steps: usize,
    /// The second-order part of the last warm start's predictor (docs/theory.md §6). A warm
    /// start that reuses the factorisation replaces it when it converges; a solve that
    /// starts cold, or whose start fails, drops it; None too after restoring from a
    /// checkpoint without it.
    pub predictor_memory: Option<PredictorMemory>,
    /// Both candidate predictor residuals of the last warm start, if it had a memory.
    pub last_predictor: Option<PredictorCheck>,
}

/// The work counters of a driver at one moment, to charge a solve with what it did since.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Work {
    pub(crate) secant_steps: usize,
    pub(crate) assembly: Duration,
}

impl<L: SparseSolver> Newton<L> {
    /// A driver with `settings` and `linear`, a solver of the matrix form the problems it is
    /// given assemble their tangents in.
    pub fn new(settings: NewtonSettings, linear: L) -> Self {
        Newton {
            linear,
            settings,
            total_assembly: Duration::ZERO,
            total_iterations: 0,
            total_secant_steps: 0,
            predictor_memory: None,
            last_predictor: None,
        }
    }

    /// Solve for equilibrium at full load (λ = 1) from `start`; load stepping from the
    /// initial state is the fallback when the start fails, and the way a cold solve goes.
    pub fn solve<P: NonlinearProblem>(
        &mut self,
        problem: &mut P,
        start: Start<P::State>,
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Equilibrium<P::State>, FemError> {
        let before = self.work();
        if let Some(eq) = self.attempt(problem, start, log)? {
            return Ok(eq);
        }
        let mut eq = self.load_stepping(problem, log)?;
        self.charge(&mut eq, before);
        Ok(eq)
    }

    /// Newton at full load from a warm or prolongated start, in one increment, logged as one
    /// step: the equilibrium if it converged. None when it did not, or for `Start::Cold`;
    /// the predictor memory is then dropped, since the equilibrium this solve reaches will
    /// not continue the previous one.
    pub fn attempt<P: NonlinearProblem>(
        &mut self,
        problem: &mut P,
        start: Start<P::State>,
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Option<Equilibrium<P::State>>, FemError> {
        let (mut state, plan) = match start {
            Start::Cold => {
                self.predictor_memory = None;
                return Ok(None);
            }
            Start::Warm {
                state,
                reuse_factorisation,
            } => {
                let reuse = reuse_factorisation && self.linear.is_factorized();
                let first = if reuse {
                    FirstStep::Held
                } else {
                    FirstStep::Fresh
                };
                (state, IterationPlan::full_load(first, reuse))
            }
            Start::Prolongated { state } => {
                (state, IterationPlan::full_load(FirstStep::Fresh, true))
            }
        };
        let before = self.work();
        let run = self.iterate(problem, &mut state, 1.0, plan)?;
        log(&StepLog {
            load_factor: 1.0,
            increment: 1.0,
            converged: run.converged(),
            residuals: run.residuals.clone(),
            reference: problem.reference(),
        });
        let Some(energy) = run.energy else {
            self.predictor_memory = None;
            return Ok(None);
        };
        let mut eq = Equilibrium {
            state,
            load_factor: 1.0,
            status: SolveStatus::Converged,
            load_steps: 1,
            iterations: run.residuals.len(),
            secant_steps: 0,
            coarse_iterations: 0,
            final_residual: *run.residuals.last().unwrap_or(&0.0),
            energy,
            time_assembly: Duration::ZERO,
        };
        self.charge(&mut eq, before);
        Ok(Some(eq))
    }

    /// The counters now, for `charge`.
    pub(crate) fn work(&self) -> Work {
        Work {
            secant_steps: self.total_secant_steps,
            assembly: self.total_assembly,
        }
    }

    /// Set the secant steps and assembly time of `eq` to those done since `before`.
    pub(crate) fn charge<S>(&self, eq: &mut Equilibrium<S>, before: Work) {
        eq.secant_steps = self.total_secant_steps - before.secant_steps;
        eq.time_assembly = self.total_assembly - before.assembly;
    }
}
