//! Newton–Raphson equilibrium with actuation/load increments, backtracking line search and
//! automatic step cutting and growth (docs/theory.md §6).

use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::assembly::{gather_nodes, Assembler, TangentForm};
use crate::coarse::CoarseStart;
use crate::corotational::Vec18;
use crate::error::FemError;
use crate::linear::LinearSolver;
use crate::model::{ShellModel, ShellState};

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
pub struct Equilibrium {
    pub state: ShellState,
    pub load_factor: f64,
    pub status: SolveStatus,
    pub load_steps: usize,
    pub iterations: usize,
    /// Secant-accelerated chord steps of this solve (not counted in `iterations`).
    pub secant_steps: usize,
    /// Newton iterations on the coarser meshes of a coarse-mesh start, all levels (not
    /// counted in `iterations`; also those of a coarse start that failed).
    pub coarse_iterations: usize,
    pub final_residual: f64,
    pub energy: f64,
    pub time_assembly: Duration,
}

/// What the last warm start learned about its predictor's error, for the next one
/// (docs/theory.md §6): the part of the converged state that the first-order predictor
/// missed, Σ of the Newton corrections after it (plus the part of this memory that was
/// applied), and the norm of the predictor step that missed it.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictorMemory {
    pub correction: Vec<f64>,
    pub step_norm: f64,
}

impl PredictorMemory {
    /// Add a correction made after the predictor (a Newton step or secant steps).
    fn add(&mut self, v: &[f64]) {
        for (a, d) in self.correction.iter_mut().zip(v) {
            *a += d;
        }
    }
}

/// Residual norms after the last warm start's predictor, relative to the reference force:
/// the first-order step alone, and with the remembered second-order correction added.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictorCheck {
    pub first_order: f64,
    pub corrected: f64,
}

/// Residual norm.
fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The Newton driver owns the assembler and the factorisation so both are reused.
pub struct Newton {
    pub assembler: Assembler,
    pub linear: LinearSolver,
    pub settings: NewtonSettings,
    pub time_assembly: Duration,
    /// Assembly time and Newton iterations summed over every solve of this driver (for
    /// benchmarks; `time_assembly` is that of the last solve).
    pub total_assembly: Duration,
    pub total_iterations: usize,
    /// Secant-accelerated chord steps summed over every solve (each one residual-only
    /// assembly and one triangular solve).
    pub total_secant_steps: usize,
    /// Residual norm below which round-off dominates: 4 ε |X|max √(Σ_e |K̄_e|²).
    pub noise_floor: f64,
    /// Use the current factorisation for the first iteration of the next warm-started
    /// solve: set when the start state is the equilibrium whose tangent was factorised last
    /// (the previous design), so that the first step is a predictor with the equilibrated
    /// tangent instead of one carrying the not-yet-relaxed eigenstress of the new pattern.
    pub reuse_factorisation: bool,
    reuse_first: bool,
    /// The second-order part of the last warm start's predictor (None before the first warm
    /// start, after a cold solve, or when restored from a checkpoint without it).
    pub predictor_memory: Option<PredictorMemory>,
    /// Both candidate predictor residuals of the last warm start, if it had a memory.
    pub last_predictor: Option<PredictorCheck>,
    /// The coarse-mesh start of cold solves (docs/theory.md §6), if the model has one.
    pub coarse: Option<Box<CoarseStart>>,
    /// Abandon the next `newton_at` once its residual has stayed at or above the first for
    /// eight iterations (set for warm and coarse starts, which have load stepping to fall
    /// back on).
    stall_exit: bool,
    /// Element forces at the reference state under unit actuation, f_t(X, 1): the force
    /// there is linear in the actuation scale, f_t(X, s) = s f_t(X, 1), so `reference_force`
    /// needs no assembly once these are known.
    unit_reference_forces: Vec<Vec18>,
}

/// f_t(X, 1) of every element: its internal force at the reference state under unit
/// actuation scale.
fn unit_reference_forces(model: &ShellModel) -> Vec<Vec18> {
    let reference = ShellState::reference(&model.mesh);
    model
        .elements
        .par_iter()
        .map(|el| {
            let (x, r) = gather_nodes(&reference, &el.nodes);
            el.response(&x, &r, 1.0, false).force
        })
        .collect()
}

impl Newton {
    pub fn new(model: &ShellModel, settings: NewtonSettings) -> Self {
        let xmax = model
            .mesh
            .nodes
            .iter()
            .map(|p| p.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .fold(0.0f64, f64::max);
        let kscale = model
            .elements
            .iter()
            .map(|e| e.stiffness.norm_squared())
            .sum::<f64>()
            .sqrt();
        let has_moments = model
            .external
            .chunks(crate::model::NODE_DOFS)
            .any(|c| c[3..].iter().any(|m| *m != 0.0));
        let mut assembler = Assembler::new(model);
        assembler.form = if settings.symmetric_tangent.unwrap_or(!has_moments) {
            TangentForm::SymmetricUpper
        } else {
            TangentForm::Full
        };
        Newton {
            assembler,
            linear: LinearSolver::new(),
            settings,
            time_assembly: Duration::ZERO,
            total_assembly: Duration::ZERO,
            total_iterations: 0,
            total_secant_steps: 0,
            noise_floor: 4.0 * f64::EPSILON * xmax.max(model.mesh.element_size) * kscale,
            reuse_factorisation: false,
            reuse_first: false,
            predictor_memory: None,
            last_predictor: None,
            coarse: None,
            stall_exit: false,
            unit_reference_forces: unit_reference_forces(model),
        }
    }

    /// Reference force at load factor 1: |f*| + |f_ext|, f* the eigen forces of the
    /// illumination at the reference state, Σ_t s_t f_t(X, 1) scattered into the equations.
    pub fn reference_force(&self, model: &ShellModel, illumination: &[f64]) -> f64 {
        let scales = model.element_scales(illumination, 1.0);
        let mut f = vec![0.0; model.n_equations];
        for (e, (unit, s)) in self.unit_reference_forces.iter().zip(&scales).enumerate() {
            Assembler::scatter_element(model, e, &(unit * *s), &mut f);
        }
        let ext: f64 = model
            .equation
            .iter()
            .zip(&model.external)
            .filter(|(e, _)| e.is_some())
            .map(|(_, f)| f * f)
            .sum::<f64>()
            .sqrt();
        norm(&f) + ext
    }

    /// Solve for equilibrium at full load with illumination levels per cell, from `start`
    /// (the reference state if None). With a start state, the full load is tried first in
    /// one increment. Without one, or if that fails, the coarse-mesh start is tried if the
    /// solver has one (`coarse`), and load stepping from the reference is the fallback.
    pub fn solve(
        &mut self,
        model: &ShellModel,
        illumination: &[f64],
        start: Option<&ShellState>,
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Equilibrium, FemError> {
        if !model.restrains_rigid_motion() {
            return Err(FemError::Singular);
        }
        if illumination.len() != model.n_cells() {
            return Err(FemError::IlluminationLength {
                expected: model.n_cells(),
                got: illumination.len(),
            });
        }
        let f_ref = self.reference_force(model, illumination).max(1e-300);
        self.time_assembly = Duration::ZERO;
        let secant_before = self.total_secant_steps;
        let reuse = std::mem::take(&mut self.reuse_factorisation) && self.linear.is_factorized();
        if let Some(s0) = start {
            if let Some(eq) =
                self.full_load_from(model, illumination, s0.clone(), f_ref, (reuse, reuse), log)?
            {
                return Ok(eq);
            }
        }
        self.predictor_memory = None;
        let coarse_iterations = match self.coarse_started(model, illumination, f_ref, log)? {
            Ok(eq) => return Ok(eq),
            Err(spent) => spent,
        };
        let mut eq = self.load_stepping(model, illumination, f_ref, log)?;
        eq.secant_steps = self.total_secant_steps - secant_before;
        eq.coarse_iterations = coarse_iterations;
        Ok(eq)
    }

    /// A cold solve started from the coarse-mesh equilibrium (docs/theory.md §6): the coarse
    /// model is solved from its flat state (with its own coarse start, or by load stepping),
    /// the state is prolongated to this mesh and Newton runs at full load from there. The
    /// inner error holds the coarse Newton iterations spent when there is no coarse start
    /// (0), or the coarse solve or the Newton iterations from it failed; the caller then
    /// load-steps from the flat state.
    fn coarse_started(
        &mut self,
        model: &ShellModel,
        illumination: &[f64],
        f_ref: f64,
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Result<Equilibrium, usize>, FemError> {
        let Some(coarse) = self.coarse.as_mut() else {
            return Ok(Err(0));
        };
        let level = coarse.restrict(illumination);
        let before = coarse.newton.total_iterations;
        let solved = coarse
            .newton
            .solve(&coarse.model, &level, None, &mut |_| {});
        let spent = coarse.newton.total_iterations - before
            + solved.as_ref().map_or(0, |eq| eq.coarse_iterations);
        let eq = match solved {
            Ok(eq) if eq.status == SolveStatus::Converged => eq,
            _ => return Ok(Err(spent)),
        };
        let state = coarse.prolongate(model, &eq.state);
        Ok(
            match self.full_load_from(model, illumination, state, f_ref, (false, true), log)? {
                Some(eq) => Ok(Equilibrium {
                    coarse_iterations: spent,
                    ..eq
                }),
                None => Err(spent),
            },
        )
    }

    /// Newton at full load from `state` (a warm or coarse start, in one increment), logged as
    /// one step; the equilibrium if it converged. `(reuse, stall_exit)`: the first
    /// iteration uses the factorisation held (a warm start from the previous design's
    /// equilibrium, with its second-order predictor); the start is abandoned by the stall
    /// rule (load stepping is the fallback: coarse starts, and warm starts that reuse).
    fn full_load_from(
        &mut self,
        model: &ShellModel,
        illumination: &[f64],
        mut state: ShellState,
        f_ref: f64,
        (reuse, stall_exit): (bool, bool),
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Option<Equilibrium>, FemError> {
        let secant_before = self.total_secant_steps;
        self.reuse_first = reuse;
        self.stall_exit = stall_exit;
        let (ok, residuals) =
            self.newton_at(model, illumination, &mut state, 1.0, f_ref, None, false)?;
        log(&StepLog {
            load_factor: 1.0,
            increment: 1.0,
            converged: ok,
            residuals: residuals.clone(),
            reference: f_ref,
        });
        Ok(ok.then(|| Equilibrium {
            state,
            load_factor: 1.0,
            status: SolveStatus::Converged,
            load_steps: 1,
            iterations: residuals.len(),
            secant_steps: self.total_secant_steps - secant_before,
            coarse_iterations: 0,
            final_residual: *residuals.last().unwrap_or(&0.0),
            energy: self.assembler.element_energies().iter().sum(),
            time_assembly: self.time_assembly,
        }))
    }

    fn load_stepping(
        &mut self,
        model: &ShellModel,
        illumination: &[f64],
        f_ref: f64,
        log: &mut dyn FnMut(&StepLog),
    ) -> Result<Equilibrium, FemError> {
        let s = self.settings;
        let base = 1.0 / s.load_steps.max(1) as f64;
        let mut state = ShellState::reference(&model.mesh);
        let mut lambda = 0.0;
        let mut dl = base;
        let mut steps = 0;
        let mut iterations = 0;
        let mut final_residual = 0.0;
        let mut energy = 0.0;
        let mut searching = false;
        let mut tangent_at_state = false;
        while lambda < 1.0 - 1e-14 {
            let target = (lambda + dl).min(1.0);
            let mut trial = state.clone();
            let (ok, residuals) = self.newton_at(
                model,
                illumination,
                &mut trial,
                target,
                f_ref,
                Some(IncrementStart {
                    load: lambda,
                    factorised: tangent_at_state,
                }),
                searching,
            )?;
            // a converged increment ends with the tangent of its state factorised
            tangent_at_state = ok;
            iterations += residuals.len();
            log(&StepLog {
                load_factor: target,
                increment: target - lambda,
                converged: ok,
                residuals: residuals.clone(),
                reference: f_ref * target,
            });
            if ok {
                state = trial;
                lambda = target;
                steps += 1;
                final_residual = *residuals.last().unwrap_or(&0.0);
                energy = self.assembler.element_energies().iter().sum();
                searching = false;
                if residuals.len() <= 6 {
                    dl = (dl * 3.0).min(10.0 * base);
                }
            } else if s.line_search && !searching {
                // retry the same increment with the line search before cutting it
                searching = true;
            } else {
                searching = false;
                dl *= 0.5;
                if dl < s.min_step {
                    return Ok(Equilibrium {
                        state,
                        load_factor: lambda,
                        status: SolveStatus::Failed {
                            last_load_factor: lambda,
                            reason: format!(
                                "Newton did not converge at load factor {target:.6} and the increment fell below min_step = {}",
                                s.min_step
                            ),
                        },
                        load_steps: steps,
                        iterations,
                        secant_steps: 0,
                        coarse_iterations: 0,
                        final_residual,
                        energy,
                        time_assembly: self.time_assembly,
                    });
                }
            }
        }
        Ok(Equilibrium {
            state,
            load_factor: 1.0,
            status: SolveStatus::Converged,
            load_steps: steps,
            iterations,
            secant_steps: 0,
            coarse_iterations: 0,
            final_residual,
            energy,
            time_assembly: self.time_assembly,
        })
    }

    /// The residual test of convergence: |r| ≤ tolerance × reference, or |r| at the
    /// round-off floor (`noise_floor`). `reference` is the applied load floored by the
    /// element force scale (see `newton_at`).
    fn residual_converged(&self, rn: f64, reference: f64) -> bool {
        rn <= self.settings.tolerance * reference || rn <= self.noise_floor
    }

    /// Add the assembly time since `t` to this solve's and to the running total.
    fn count_assembly(&mut self, t: Instant) {
        let dt = t.elapsed();
        self.time_assembly += dt;
        self.total_assembly += dt;
    }

    /// Newton iterations at fixed load factor `lambda`; the state is updated in place.
    /// Returns whether it converged and the residual norms per iteration. On convergence the
    /// last factorisation is that of the converged state (for adjoint solves).
    ///
    /// `predictor`: the load factor at which `state` is in equilibrium. The first
    /// iteration then uses the tangent there (an Euler predictor): the tangent at the new
    /// load factor would carry the geometric stiffness of the not yet relaxed eigenstress
    /// (a strip whose contraction is still prevented is in tension), which wrecks the step.
    #[allow(clippy::too_many_arguments)]
    pub fn newton_at(
        &mut self,
        model: &ShellModel,
        illumination: &[f64],
        state: &mut ShellState,
        lambda: f64,
        f_ref: f64,
        predictor: Option<IncrementStart>,
        use_line_search: bool,
    ) -> Result<(bool, Vec<f64>), FemError> {
        let s = self.settings;
        let scales = model.element_scales(illumination, lambda);
        let base_reference = (f_ref * lambda).max(1e-300);
        let mut residuals = Vec::new();
        let mut energy0 = None;
        // a warm start learns its predictor's second-order error for the next one
        let warm = self.reuse_first;
        let stall_exit = std::mem::take(&mut self.stall_exit);
        let mut learned: Option<PredictorMemory> = None;
        for it in 0..=s.max_iterations {
            let t = Instant::now();
            let reuse_first = std::mem::take(&mut self.reuse_first);
            let ev = match predictor {
                _ if it == 0 && reuse_first => self
                    .assembler
                    .evaluate(model, state, &scales, lambda, false),
                Some(start) if it == 0 => {
                    if !start.factorised {
                        let s0 = model.element_scales(illumination, start.load);
                        self.assembler.evaluate(model, state, &s0, start.load, true);
                    }
                    self.assembler
                        .evaluate(model, state, &scales, lambda, false)
                }
                _ => self.assembler.evaluate(model, state, &scales, lambda, true),
            };
            self.count_assembly(t);
            self.total_iterations += 1;
            let rn = norm(&ev.residual);
            residuals.push(rn);
            if !rn.is_finite() {
                return Ok((false, residuals));
            }
            let factorised = reuse_first || predictor.is_some_and(|p| p.factorised);
            if !(it == 0 && factorised) {
                self.linear.factorize_tangent(&self.assembler)?;
            }
            let fresh_tangent = it > 0 || (predictor.is_none() && !reuse_first);
            // reference: the applied load, floored by the element force scale so that the
            // tolerance never asks for less than the round-off of the assembly
            let reference = base_reference.max(ev.element_force_norm);
            let small = self.residual_converged(rn, reference);
            if rn > 1e6 * residuals[0].max(reference) {
                return Ok((false, residuals));
            }
            // the correction with the current factorisation; its energy |Δu·r| is the
            // second convergence measure (a triangular solve, so testing it costs no assembly)
            let mut delta: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
            match self.linear.solve(&mut delta) {
                Ok(()) => {}
                Err(FemError::Singular) if it == 0 && lambda <= 1.0 => {
                    return Err(FemError::Singular)
                }
                Err(e) => return Err(e),
            }
            let e = delta
                .iter()
                .zip(&ev.residual)
                .map(|(d, r)| d * r)
                .sum::<f64>()
                .abs();
            let e0 = *energy0.get_or_insert(e);
            let energy_ok = e <= s.tolerance * e0;
            if small && fresh_tangent && (it == 0 || energy_ok || rn <= self.noise_floor) {
                if warm {
                    self.predictor_memory = learned;
                }
                return Ok((true, residuals));
            }
            if it == s.max_iterations {
                return Ok((false, residuals));
            }
            // a warm start still above its first residual after eight full iterations is not
            // converging: hand over to load stepping instead of using up the iterations (on
            // the 4x pinch mesh, starts that stayed above it for four or five iterations
            // still converged in 10 and 14)
            if stall_exit && it >= 8 && residuals[1..].iter().all(|r| *r >= residuals[0]) {
                return Ok((false, residuals));
            }
            // rigid-body mode: a huge correction means the model is not supported
            let dmax = delta.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if dmax > 1e8 * model.mesh.element_size.max(1.0) {
                return Err(FemError::Singular);
            }
            let mut trial = state.clone();
            trial.apply_increment(model, &delta, 1.0);
            if use_line_search {
                trial = self.line_search(model, state, &delta, &ev.residual, &scales, lambda);
            }
            if warm && it == 0 {
                let t = Instant::now();
                let (chosen, applied) =
                    self.second_order_predictor(model, trial, &delta, &scales, lambda, reference);
                self.count_assembly(t);
                trial = chosen;
                learned = Some(PredictorMemory {
                    correction: applied,
                    step_norm: norm(&delta),
                });
            } else if let Some(m) = learned.as_mut() {
                m.add(&delta);
            }
            *state = trial;
            // with the tangent just factorised still a good one, a nearly converged iterate
            // is finished by secant-accelerated chord steps instead of a new factorisation
            if fresh_tangent && s.secant_steps > 0 {
                if let Some((better, increment)) =
                    self.secant_chord(model, state, &scales, lambda, base_reference)
                {
                    if let Some(m) = learned.as_mut() {
                        m.add(&increment);
                    }
                    *state = better;
                }
            }
        }
        // not reached (the last iteration returns above); a failed warm start leaves no
        // memory: its predictor took it, and `solve` clears it before load stepping
        Ok((false, residuals))
    }

    /// Secant-accelerated chord steps from `x`, the iterate a Newton step has just reached,
    /// with the factorisation P of the iterate it left (docs/theory.md §6): Anderson
    /// acceleration (Anderson 1965; Walker & Ni 2011, type II, full history) of the chord
    /// map g(s) = s − P⁻¹ r(x ⊕ s) on the increment s from x. Step j + 1 takes
    /// s_{j+1} = s_j + f_j − (ΔS + ΔF) γ, f_j = g(s_j) − s_j, with ΔS, ΔF the differences of
    /// the earlier s and f and γ minimising |f_j − ΔF γ|; each step costs one residual-only
    /// assembly and one triangular solve. Tried only when |r(x)| is within `secant_window`
    /// of the reference and not yet converged; stops when converged, after `secant_steps`,
    /// or when the residual exceeds ten times the best. Returns the best iterate and its
    /// increment from x, or None if no step improved on x.
    fn secant_chord(
        &mut self,
        model: &ShellModel,
        x: &ShellState,
        scales: &[f64],
        lambda: f64,
        base_reference: f64,
    ) -> Option<(ShellState, Vec<f64>)> {
        let s = self.settings;
        let t = Instant::now();
        let ev = self.assembler.evaluate(model, x, scales, lambda, false);
        self.count_assembly(t);
        let r0 = norm(&ev.residual);
        let reference = base_reference.max(ev.element_force_norm);
        if !r0.is_finite()
            || r0 > s.secant_window * reference
            || self.residual_converged(r0, reference)
        {
            return None;
        }
        let mut f: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
        self.linear.solve(&mut f).ok()?;
        let n = f.len();
        let mut increment = vec![0.0; n];
        let (mut d_s, mut d_f): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (Vec::new(), Vec::new());
        let mut previous: Option<(Vec<f64>, Vec<f64>)> = None;
        let mut best: Option<(f64, ShellState, Vec<f64>)> = None;
        for _ in 0..s.secant_steps {
            if let Some((s_prev, f_prev)) = previous.take() {
                d_s.push(increment.iter().zip(&s_prev).map(|(a, b)| a - b).collect());
                d_f.push(f.iter().zip(&f_prev).map(|(a, b)| a - b).collect());
            }
            let mut next: Vec<f64> = increment.iter().zip(&f).map(|(a, b)| a + b).collect();
            if !d_f.is_empty() {
                let a = nalgebra::DMatrix::from_fn(n, d_f.len(), |i, j| d_f[j][i]);
                let b = nalgebra::DVector::from_column_slice(&f);
                let gamma = a.svd(true, true).solve(&b, 1e-12).ok()?;
                for (j, g) in gamma.iter().enumerate() {
                    for ((v, ds), df) in next.iter_mut().zip(&d_s[j]).zip(&d_f[j]) {
                        *v -= g * (ds + df);
                    }
                }
            }
            previous = Some((std::mem::replace(&mut increment, next), f.clone()));
            let mut y = x.clone();
            y.apply_increment(model, &increment, 1.0);
            let t = Instant::now();
            let ev = self.assembler.evaluate(model, &y, scales, lambda, false);
            self.count_assembly(t);
            self.total_secant_steps += 1;
            let rn = norm(&ev.residual);
            if !rn.is_finite() {
                break;
            }
            let best_r = best.as_ref().map_or(r0, |b| b.0);
            if rn < best_r {
                best = Some((rn, y, increment.clone()));
            }
            if self.residual_converged(rn, base_reference.max(ev.element_force_norm))
                || rn > 10.0 * best_r
            {
                break;
            }
            f = ev.residual.iter().map(|r| -r).collect();
            if self.linear.solve(&mut f).is_err() {
                break;
            }
        }
        best.map(|(_, y, inc)| (y, inc))
    }

    /// The second-order predictor of a warm start (docs/theory.md §6). The first-order
    /// predictor u₀ + d (d = −K₀⁻¹ r(u₀), K₀ the previous design's tangent) misses the
    /// equilibrium by a term quadratic in the design change. The last warm start measured
    /// that term as the sum e of its Newton corrections; with a step of similar direction or
    /// its reverse (MMA steps either continue or oscillate) the new term is about
    /// c e, c = (|d|/|d_prev|)². Both u₀ + d and u₀ + d + c e are evaluated (two
    /// residual-only assemblies) and the one with the smaller residual is kept. Returns
    /// the chosen state and the part of the memory it applied (zero or c e).
    fn second_order_predictor(
        &mut self,
        model: &ShellModel,
        first_order: ShellState,
        delta: &[f64],
        scales: &[f64],
        lambda: f64,
        reference: f64,
    ) -> (ShellState, Vec<f64>) {
        self.last_predictor = None;
        let zero = vec![0.0; delta.len()];
        let Some(m) = self.predictor_memory.take() else {
            return (first_order, zero);
        };
        if m.correction.len() != delta.len() || m.step_norm.is_nan() || m.step_norm <= 0.0 {
            return (first_order, zero);
        }
        let c = (norm(delta) / m.step_norm).powi(2);
        let mut corrected = first_order.clone();
        corrected.apply_increment(model, &m.correction, c);
        let ra = norm(
            &self
                .assembler
                .evaluate(model, &first_order, scales, lambda, false)
                .residual,
        );
        let rb = norm(
            &self
                .assembler
                .evaluate(model, &corrected, scales, lambda, false)
                .residual,
        );
        self.last_predictor = Some(PredictorCheck {
            first_order: ra / reference,
            corrected: rb / reference,
        });
        if rb < ra {
            (corrected, m.correction.iter().map(|v| c * v).collect())
        } else {
            (first_order, zero)
        }
    }

    /// Line search on the directional residual s(α) = Δ·r(u + αΔ) (Crisfield 1991, §9.3):
    /// the full step is kept when |s(1)| ≤ 0.8 |s(0)|; otherwise α is found by secant
    /// (regula falsi) steps on s, kept within [0.1, 1], at most three trials.
    fn line_search(
        &mut self,
        model: &ShellModel,
        state: &ShellState,
        delta: &[f64],
        r0: &[f64],
        scales: &[f64],
        lambda: f64,
    ) -> ShellState {
        let dot = |r: &[f64]| delta.iter().zip(r).map(|(d, r)| d * r).sum::<f64>();
        let s0 = dot(r0);
        let (mut a_lo, mut s_lo) = (0.0, s0);
        let mut alpha = 1.0;
        let mut best = (f64::INFINITY, 1.0);
        for _ in 0..4 {
            let mut trial = state.clone();
            trial.apply_increment(model, delta, alpha);
            let t = Instant::now();
            let r = self
                .assembler
                .evaluate(model, &trial, scales, lambda, false)
                .residual;
            self.count_assembly(t);
            let sa = dot(&r);
            if !sa.is_finite() {
                alpha *= 0.5;
                continue;
            }
            if sa.abs() < best.0 {
                best = (sa.abs(), alpha);
            }
            if sa.abs() <= 0.8 * s0.abs() {
                return trial;
            }
            // secant between the bracket point and the trial
            let next = if (sa > 0.0) == (s_lo > 0.0) {
                // no sign change yet: extrapolate/interpolate from the origin
                alpha * s0 / (s0 - sa)
            } else {
                a_lo + (alpha - a_lo) * s_lo / (s_lo - sa)
            };
            if (sa > 0.0) == (s_lo > 0.0) {
                a_lo = alpha;
                s_lo = sa;
            }
            alpha = if next.is_finite() {
                next.clamp(0.1, 1.0)
            } else {
                0.5 * alpha
            };
        }
        let mut trial = state.clone();
        trial.apply_increment(model, delta, best.1);
        trial
    }
}
