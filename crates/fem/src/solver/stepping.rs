//! Load stepping from the initial state (docs/theory.md §6): equal increments to start, a
//! failed increment retried with the line search and then halved, a fast one letting the next
//! grow.

use std::time::Duration;

use crate::error::FemError;
use crate::linear::SparseSolver;
use crate::nonlinear::NonlinearProblem;

use super::iteration::{FirstStep, IterationPlan};
use super::{Equilibrium, Newton, SolveStatus, StepLog};

/// Where a load increment starts: the converged state's load factor, for the increment's
/// first (Euler) step with the tangent there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IncrementStart {
    /// Load factor at which the state is in equilibrium.
    pub load: f64,
    /// The linear solver already holds the tangent of this state and load factorised (the
    /// previous increment converged here), so the first step neither assembles nor
    /// factorises it again.
    pub factorised: bool,
}

impl<L: SparseSolver> Newton<L> {
    /// Load increments from the initial state at λ = 0 up to λ = 1: `load_steps` equal
    /// increments to start; an increment that fails is retried once with the line search,
    /// then halved; one that converges in at most six iterations lets the next grow
    /// threefold (up to ten times the first). Below `min_step` the solve stops with
    /// `SolveStatus::Failed` and the last converged state. The secant steps and assembly
    /// time reported are those of the increments.
    pub fn load_stepping<P: NonlinearProblem>(
        &mut self,
        problem: &mut P,
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Equilibrium<P::State>, FemError> {
        let s = self.settings;
        let before = self.work();
        let f_ref = problem.reference();
        let base = 1.0 / s.load_steps.max(1) as f64;
        let mut state = problem.initial_state();
        let mut lambda = 0.0;
        let mut dl = base;
        let mut steps = 0;
        let mut iterations = 0;
        let mut final_residual = 0.0;
        let mut energy = 0.0;
        let mut searching = false;
        let mut tangent_at_state = false;
        let mut failure = None;
        while lambda < 1.0 - 1e-14 {
            let target = (lambda + dl).min(1.0);
            let mut trial = state.clone();
            let plan = IterationPlan {
                first: FirstStep::Euler(IncrementStart {
                    load: lambda,
                    factorised: tangent_at_state,
                }),
                line_search: searching,
                stall_exit: false,
            };
            let run = self.iterate(problem, &mut trial, target, plan)?;
            // a converged increment ends with the tangent of its state factorised
            tangent_at_state = run.converged();
            iterations += run.residuals.len();
            log(&StepLog {
                load_factor: target,
                increment: target - lambda,
                converged: run.converged(),
                residuals: run.residuals.clone(),
                reference: f_ref * target,
            });
            if let Some(e) = run.energy {
                state = trial;
                lambda = target;
                steps += 1;
                final_residual = *run.residuals.last().unwrap_or(&0.0);
                energy = e;
                searching = false;
                if run.residuals.len() <= 6 {
                    dl = (dl * 3.0).min(10.0 * base);
                }
            } else if s.line_search && !searching {
                // retry the same increment with the line search before cutting it
                searching = true;
            } else {
                searching = false;
                dl *= 0.5;
                if dl < s.min_step {
                    failure = Some(SolveStatus::Failed {
                        last_load_factor: lambda,
                        reason: format!(
                            "Newton did not converge at load factor {target:.6} and the increment fell below min_step = {}",
                            s.min_step
                        ),
                    });
                    break;
                }
            }
        }
        // a failed increment leaves the last converged state and its load factor
        let load_factor = if failure.is_some() { lambda } else { 1.0 };
        let mut eq = Equilibrium {
            state,
            load_factor,
            status: failure.unwrap_or(SolveStatus::Converged),
            load_steps: steps,
            iterations,
            secant_steps: 0,
            coarse_iterations: 0,
            final_residual,
            energy,
            time_assembly: Duration::ZERO,
        };
        self.charge(&mut eq, before);
        Ok(eq)
    }
}
