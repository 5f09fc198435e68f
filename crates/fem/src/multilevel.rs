//! The equilibrium solver of a shell model over its mesh levels (docs/theory.md §6): Newton
//! on the model from the caller's start; a cold solve, or one whose warm start fails, first
//! solves the coarser levels (`crate::coarse`), each from its own coarser one, and starts
//! from the coarse equilibrium carried over to the finer mesh; load stepping from the flat
//! state is the last fallback on every level.

use crate::coarse::CoarseLevel;
use crate::error::FemError;
use crate::linear::{LinearSolver, SparseSolver};
use crate::model::{ShellModel, ShellState};
use crate::nonlinear::NonlinearProblem;
use crate::solver::{Equilibrium, Newton, NewtonSettings, SolveStatus, Start, StepLog};
use crate::statics::StaticShell;

/// A coarse level with its own static problem and Newton driver.
struct Level {
    coarse: CoarseLevel,
    shell: StaticShell,
    newton: Newton,
}

/// Newton on a shell model and on its coarse levels. The model itself stays with the caller
/// and is passed to each solve (the one the solver was built for).
pub struct EquilibriumSolver {
    /// The driver on the model's own mesh: its linear solver holds the factorisation of the
    /// last converged state (for adjoint solves and the next warm start).
    pub newton: Newton,
    /// The static problem on the model's own mesh (its assembler holds the last evaluation).
    pub shell: StaticShell,
    /// Finest first: `levels[0]` is a coarsening of the model, `levels[k]` of
    /// `levels[k − 1]`.
    levels: Vec<Level>,
}

impl EquilibriumSolver {
    /// The solver of `model` with `settings` and no coarse levels; a model whose supports
    /// leave a rigid-body motion free is refused (`FemError::Unsupported`).
    pub fn new(model: &ShellModel, settings: NewtonSettings) -> Result<Self, FemError> {
        let shell = StaticShell::new(model, settings.symmetric_tangent)?;
        let newton = Newton::new(settings, LinearSolver::new(shell.assembler.form));
        Ok(EquilibriumSolver {
            newton,
            shell,
            levels: Vec::new(),
        })
    }

    /// Add coarse levels for cold solves, finest first (each a `CoarseLevel` of the one
    /// before, the first of the model), each solved with the settings of the model's driver
    /// at this call.
    pub fn with_coarse_levels(mut self, levels: Vec<CoarseLevel>) -> Result<Self, FemError> {
        let settings = self.newton.settings;
        for coarse in levels {
            let shell = StaticShell::new(&coarse.model, settings.symmetric_tangent)?;
            let newton = Newton::new(settings, LinearSolver::new(shell.assembler.form));
            self.levels.push(Level {
                coarse,
                shell,
                newton,
            });
        }
        Ok(self)
    }

    /// Solve for equilibrium of `model` under `illumination` (one level per design cell) at
    /// full load from `start`. A warm start that fails, and a cold start, go to the coarse
    /// levels if there are any, and to load stepping from the flat state after that.
    pub fn solve(
        &mut self,
        model: &ShellModel,
        illumination: &[f64],
        start: Start,
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Equilibrium, FemError> {
        solve_level(
            &mut self.newton,
            &mut self.shell,
            model,
            &mut self.levels,
            illumination,
            start,
            log,
        )
    }

    /// Factorise the tangent of `model` at `state` under `illumination` at full load: the
    /// factorisation a solve that converged there leaves (assembly is deterministic), for a
    /// solver rebuilt to continue a run.
    pub fn factorise_tangent_at(
        &mut self,
        model: &ShellModel,
        state: &ShellState,
        illumination: &[f64],
    ) -> Result<(), FemError> {
        let mut problem = self.shell.problem(model, illumination)?;
        problem.evaluate(state, 1.0, true);
        self.newton.linear.factorize(problem.tangent())?;
        Ok(())
    }
}

/// A solve on one level: the start, then the coarser levels' equilibrium carried over, then
/// load stepping. The coarse iterations reported are all the coarser levels' Newton
/// iterations, also those of a coarse start that failed.
fn solve_level(
    newton: &mut Newton,
    shell: &mut StaticShell,
    model: &ShellModel,
    coarser: &mut [Level],
    illumination: &[f64],
    start: Start,
    log: &mut dyn FnMut(&StepLog),
) -> Result<Equilibrium, FemError> {
    let mut problem = shell.problem(model, illumination)?;
    let before = newton.work();
    if let Some(eq) = newton.attempt(&mut problem, start, log)? {
        return Ok(eq);
    }
    let (prolongated, spent) = match coarser.split_first_mut() {
        Some((level, rest)) => level.start_below(model, rest, illumination),
        None => (None, 0),
    };
    if let Some(state) = prolongated {
        if let Some(mut eq) = newton.attempt(&mut problem, Start::Prolongated { state }, log)? {
            eq.coarse_iterations = spent;
            eq.time_assembly = newton.total_assembly - before.assembly;
            return Ok(eq);
        }
    }
    let mut eq = newton.load_stepping(&mut problem, log)?;
    newton.charge(&mut eq, before);
    eq.coarse_iterations = spent;
    Ok(eq)
}

impl Level {
    /// The start this level gives the finer `model` above it: its cold-solved equilibrium
    /// under the restricted illumination, prolongated, or None if that solve failed; and
    /// the Newton iterations spent on this level and those below it.
    fn start_below(
        &mut self,
        model: &ShellModel,
        coarser: &mut [Level],
        illumination: &[f64],
    ) -> (Option<ShellState>, usize) {
        let restricted = self.coarse.restrict(illumination);
        let before = self.newton.total_iterations;
        let solved = solve_level(
            &mut self.newton,
            &mut self.shell,
            &self.coarse.model,
            coarser,
            &restricted,
            Start::Cold,
            &mut |_| {},
        );
        let spent = self.newton.total_iterations - before
            + solved.as_ref().map_or(0, |eq| eq.coarse_iterations);
        match solved {
            Ok(eq) if eq.status == SolveStatus::Converged => {
                (Some(self.coarse.prolongate(model, &eq.state)), spent)
            }
            _ => (None, spent),
        }
    }
}
