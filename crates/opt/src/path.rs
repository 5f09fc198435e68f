//! Path tracing (docs/design-files.md, "The optimisation problem"): one pattern per target
//! of a path, pattern k warm-started from pattern k−1 (its design and its equilibrium; the β
//! continuation restarts), with the transition penalty γ Σ_e (ρ_e − ρ_{k−1,e})² added to the
//! position objective of target k.
//!
//! [`trace`] runs the targets in turn; what a finished target leaves behind (its record, for
//! the next target and for the caller's files) is the caller's type, seen through
//! [`Finished`], and the caller follows the run through a [`PathObserver`].

use lce_fem::model::ShellState;

use crate::driver::{self, DriverError, DriverSettings, DriverState, IterationLog, Outcome};
use crate::objective::Objective;
use crate::problem::IlluminationProblem;
use crate::projection::Continuation;

/// A finished target as the next one starts from it.
pub struct Previous<'a> {
    pub rho: &'a [f64],
    pub illumination: &'a [f64],
    pub equilibrium: ShellState,
}

/// The driver state a target starts from: the previous target's design and equilibrium
/// (the β continuation restarts at its start: at the final β a discrete pattern has
/// vanishing projection slopes and could not move), or the uniform design ρ = S for the
/// first target.
pub fn start_of_target(
    previous: Option<Previous<'_>>,
    n: usize,
    fraction_max: f64,
    continuation: &Continuation,
) -> DriverState {
    match previous {
        None => DriverState::at_start(vec![fraction_max; n], continuation),
        Some(p) => {
            let mut s = DriverState::at_start(p.rho.to_vec(), continuation);
            s.warm_start = Some(p.equilibrium);
            s.prev_illumination = Some(p.illumination.to_vec());
            s
        }
    }
}

/// Aim the problem at `target` for the probe `node` (position objective with length L) and,
/// after the first target, penalise the change from the previous pattern `anchor` with
/// weight `gamma` (none when γ = 0).
pub fn aim_at_target(
    problem: &mut IlluminationProblem,
    node: usize,
    target: [f64; 3],
    length: f64,
    anchor: Option<&[f64]>,
    gamma: f64,
) {
    problem.objective = Objective::Position {
        node,
        target,
        length,
    };
    problem.transition = match (anchor, gamma > 0.0) {
        (Some(rho), true) => Some((rho.to_vec(), gamma)),
        _ => None,
    };
}

/// The mean change of the design from the previous pattern, Σ_e |ρ_e − ρ̂_e| / n.
pub fn pattern_change(rho: &[f64], anchor: &[f64]) -> f64 {
    rho.iter()
        .zip(anchor)
        .map(|(a, b)| (a - b).abs())
        .sum::<f64>()
        / rho.len() as f64
}

/// The path: the probe, its targets, the length scale L of the objective and the weight γ
/// of the transition penalty.
#[derive(Debug, Clone, Copy)]
pub struct Path<'a> {
    pub node: usize,
    pub targets: &'a [[f64; 3]],
    pub length: f64,
    pub gamma: f64,
}

/// What the loop needs of a finished target.
pub trait Finished {
    /// Its design variables ρ_k: the next target's start and penalty anchor.
    fn rho(&self) -> &[f64];
    /// Its illumination: the next target's first solve starts from the equilibrium tangent
    /// under it.
    fn illumination(&self) -> &[f64];
    /// The iterations it took.
    fn iterations(&self) -> usize;
}

/// Where a path run stands: the index (from 0) of the target being optimised (the number of
/// targets once all are done) and the records of the targets before it.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress<T> {
    pub target: usize,
    pub finished: Vec<T>,
}

impl<T> Default for Progress<T> {
    fn default() -> Self {
        Progress {
            target: 0,
            finished: Vec::new(),
        }
    }
}

impl<T: Finished> Progress<T> {
    /// Iterations of the finished targets.
    pub fn iterations_done(&self) -> usize {
        self.finished.iter().map(Finished::iterations).sum()
    }
}

/// A target whose optimisation stopped, as [`trace`] hands it to its observer.
pub struct TargetEnd<'a> {
    /// Its index, from 0.
    pub index: usize,
    pub target: [f64; 3],
    /// How its run ended and the design it reports.
    pub outcome: Outcome,
    /// Its driver state at the stop (iterations, β, history).
    pub state: &'a DriverState,
    /// Iterations of the path so far, this target's included.
    pub total: usize,
    /// Mean |ρ_k − ρ_{k−1}| of the reported design against the previous target's (None for
    /// the first target).
    pub pattern_change: Option<f64>,
}

/// The caller's view of a path run: it keeps the records of the finished targets and may
/// write checkpoints; any of its errors ends the run.
pub trait PathObserver {
    type Finished: Finished;
    type Error: From<DriverError>;
    /// After each iteration of target `target`; `total` counts the iterations over the path,
    /// `stopping` says that the run stops here for `stop_after`.
    fn iteration(
        &mut self,
        target: usize,
        total: usize,
        log: &IterationLog,
        state: &DriverState,
        progress: &Progress<Self::Finished>,
        stopping: bool,
    ) -> Result<(), Self::Error>;
    /// A target stopped (finished, or interrupted by `stop_after`): its record.
    fn target_end(&mut self, end: TargetEnd<'_>) -> Result<Self::Finished, Self::Error>;
    /// A target is finished and the next one would start from `start` (`progress` already
    /// counts the finished one; after the last target it is the state a further target would
    /// start from).
    fn next_target(
        &mut self,
        start: &DriverState,
        progress: &Progress<Self::Finished>,
    ) -> Result<(), Self::Error>;
}

/// How [`trace`] ended.
pub enum PathEnd<T> {
    /// Every target is finished.
    Done,
    /// Stopped for `stop_after` after `total` iterations inside the current target; its
    /// record (not in the progress, which a resumed run continues from).
    InTarget { current: T, total: usize },
    /// Stopped for `stop_after` after `total` iterations, between two targets.
    BeforeTarget { total: usize },
}

/// Optimise the targets of `path` from `progress.target` on, the first from `start` (a
/// resumed run's driver state) or from the uniform design. `stop_after`: stop once this many
/// iterations, summed over the targets, are done; a stop that falls on a target's last
/// iteration is a stop between targets, so that a resumed run never repeats a finished
/// target.
pub fn trace<O: PathObserver>(
    problem: &mut IlluminationProblem,
    settings: &DriverSettings,
    path: &Path<'_>,
    progress: &mut Progress<O::Finished>,
    start: Option<DriverState>,
    stop_after: Option<usize>,
    observer: &mut O,
) -> Result<PathEnd<O::Finished>, O::Error> {
    let (n, fraction_max) = (problem.n_variables(), problem.start_level());
    let continuation = &settings.continuation;
    let mut state = start.unwrap_or_else(|| start_of_target(None, n, fraction_max, continuation));
    while progress.target < path.targets.len() {
        let (k, target) = (progress.target, path.targets[progress.target]);
        // the Newton state the target starts with (the warm start's tangent, the predictor
        // memory), as the interrupted run had it
        driver::restore_factorisation(problem, &state)?;
        let anchor = progress.finished.last().map(|f| f.rho().to_vec());
        aim_at_target(
            problem,
            path.node,
            target,
            path.length,
            anchor.as_deref(),
            path.gamma,
        );
        let before = progress.iterations_done();
        let max_iterations = settings.max_iterations;
        let outcome = driver::run(problem, settings, &mut state, &mut |log, st| {
            let total = before + log.iteration;
            let stopping = stop_after.is_some_and(|s| total >= s);
            observer.iteration(k, total, log, st, progress, stopping)?;
            Ok::<_, O::Error>(!stopping || log.iteration >= max_iterations)
        })?;
        let interrupted = outcome.stop == driver::StopReason::Interrupted;
        let total = before + state.iteration;
        let equilibrium = outcome.evaluation.equilibrium.state.clone();
        let end = TargetEnd {
            index: k,
            target,
            pattern_change: anchor.as_deref().map(|a| pattern_change(&outcome.rho, a)),
            outcome,
            state: &state,
            total,
        };
        let record = observer.target_end(end)?;
        if interrupted {
            return Ok(PathEnd::InTarget {
                current: record,
                total,
            });
        }
        progress.finished.push(record);
        progress.target += 1;
        let last = progress.finished.last().expect("just pushed");
        let previous = Previous {
            rho: last.rho(),
            illumination: last.illumination(),
            equilibrium,
        };
        state = start_of_target(Some(previous), n, fraction_max, continuation);
        observer.next_target(&state, progress)?;
        if stop_after.is_some_and(|s| total >= s) && progress.target < path.targets.len() {
            return Ok(PathEnd::BeforeTarget { total });
        }
    }
    Ok(PathEnd::Done)
}
