//! `lce-design optimise`: find the illumination pattern of a design (docs/theory.md §9, docs/design-files.md).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, Context};
use indicatif::{ProgressBar, ProgressStyle};
use lce_opt::driver::{self, DriverSettings, DriverState, IterationLog, Method, StopReason};
use lce_opt::projection::Continuation;
use lce_output::result::{Optimised, SolveFailure, Status, Timing};

mod path;

use path::{run_path, PathRun};

use crate::checkpoint::Checkpoint;
use crate::problem::{failed, CommandError};
use crate::{atomic, output};
use lce_designfile::{self as design, build, problem, OptimizerMethod};

/// The driver settings `optimise` runs a design's `optimizer` block with (β continuation
/// up to `beta_max`, Svanberg's initial asymptotes).
pub fn driver_settings(opt: &design::Optimizer, beta_max: f64) -> DriverSettings {
    DriverSettings {
        method: match opt.method {
            OptimizerMethod::Mma => Method::Mma,
            OptimizerMethod::Oc => Method::Oc,
        },
        max_iterations: opt.max_iterations,
        tolerance: opt.tolerance,
        move_limit: opt.move_limit,
        asy_init: 0.5,
        continuation: Continuation::doubling(beta_max, opt.max_iterations),
    }
}

/// Command-line options of `optimise`.
pub struct OptimiseArgs {
    pub design: Option<PathBuf>,
    pub out: Option<PathBuf>,
    /// Continue the run whose checkpoint is in this folder (results go there too).
    pub resume: Option<PathBuf>,
    /// Write checkpoint.json every N iterations (0: never); for a path objective N counts
    /// the iterations over the whole path, and a checkpoint is also written whenever a target
    /// is finished.
    pub checkpoint_every: usize,
    /// Stop after this many iterations (counted from the start of the run; for a path
    /// objective summed over all targets), leaving a checkpoint, e.g. to split a long run
    /// into batch jobs.
    pub stop_after: Option<usize>,
    /// No per-iteration lines (runs in parallel, e.g. an inverse-design sweep).
    pub quiet: bool,
}

pub fn run(args: OptimiseArgs) -> Result<u8, CommandError> {
    let t0 = Instant::now();
    let resumed = match &args.resume {
        Some(dir) => Some(crate::checkpoint::read(dir).map_err(|e| CommandError {
            code: 2,
            error: e.into(),
        })?),
        None => None,
    };
    let (path, design_text) = match (&resumed, &args.design) {
        (Some(ck), given) => {
            if let (Some(given), Some(dir)) = (given, &args.resume) {
                same_design(ck, given, dir)?;
            }
            (PathBuf::from(&ck.design_path), ck.design_text.clone())
        }
        (None, Some(p)) => (
            p.clone(),
            std::fs::read_to_string(p).map_err(|e| CommandError {
                code: 2,
                error: anyhow!("{}: cannot read the file: {e}", p.display()),
            })?,
        ),
        (None, None) => {
            return Err(CommandError {
                code: 2,
                error: anyhow!("optimise needs a design file or --resume DIR"),
            })
        }
    };
    let path = path.as_path();
    let d = design::parse_design(&design_text, path)?;
    if !d.illumination.is_optimise() {
        return Err(CommandError {
            code: 2,
            error: anyhow!(
                "{}: field 'illumination.kind': optimise needs kind 'optimise' (got '{}'); use simulate for a fixed pattern",
                path.display(),
                d.illumination.kind_name()
            ),
        });
    }
    let opt = d.optimizer.clone().ok_or_else(|| CommandError {
        code: 2,
        error: anyhow!(
            "{}: field 'optimizer': required for optimise",
            path.display()
        ),
    })?;
    let beta_max = d
        .filter
        .as_ref()
        .map(|f| f.projection.beta_max)
        .unwrap_or(16.0);
    let mut pb = problem(path, &d, 1.0)?;
    let built = build::build(&d).map_err(failed)?;
    let dir = match (&args.resume, args.out) {
        (Some(r), _) => r.clone(),
        (None, Some(o)) => o,
        (None, None) => PathBuf::from("out").join(&d.name),
    };
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create {}", dir.display()))
        .map_err(failed)?;
    if !matches!(d.objective, Some(design::Objective::Path { .. })) {
        output::write_design_copy(&dir, &design_text)
            .with_context(|| format!("writing {}", dir.join("design.json").display()))
            .map_err(failed)?;
    }
    let settings = driver_settings(&opt, beta_max);
    let n = pb.model.n_cells();
    let path_targets = match &d.objective {
        Some(design::Objective::Path { targets, .. }) => Some(targets.as_slice()),
        _ => None,
    };
    if let Some(ck) = &resumed {
        ck.check(
            n,
            pb.model.mesh.n_nodes(),
            1 + pb.non_discreteness_max.is_some() as usize,
            path_targets,
            settings.max_iterations,
        )
        .map_err(|e| CommandError {
            code: 2,
            error: anyhow!(
                "{}: the checkpoint does not fit its design '{}': {e:#}",
                dir.join(crate::checkpoint::FILE).display(),
                d.name
            ),
        })?;
    }
    if let Some(design::Objective::Path {
        probe,
        targets,
        transition_penalty,
    }) = &d.objective
    {
        let node = built
            .probes
            .iter()
            .find(|p| &p.name == probe)
            .map(|p| p.node)
            .expect("validated probe");
        return run_path(PathRun {
            d: &d,
            built: &built,
            pb: &mut pb,
            settings: &settings,
            dir: &dir,
            node,
            targets,
            gamma: *transition_penalty,
            t0,
            design_path: path,
            design_text: &design_text,
            resume: resumed,
            checkpoint_every: args.checkpoint_every,
            stop_after: args.stop_after,
            quiet: args.quiet,
        });
    }
    let (mut state, mut history) = match resumed {
        Some(ck) => (ck.state, ck.history),
        None => (
            DriverState::at_start(vec![pb.fraction_max; n], &settings.continuation),
            Vec::new(),
        ),
    };
    resume_problem(&mut pb, &state, &history)?;
    if state.iteration > 0 {
        eprintln!(
            "resuming at iteration {} (beta {})",
            state.iteration, state.beta
        );
    }
    if !args.quiet {
        eprintln!(
            "{}: {} cells, {} equations, {:?}, at most {} iterations, beta 1 -> {beta_max}",
            d.name, n, pb.model.n_equations, settings.method, settings.max_iterations
        );
    }
    let bar = (!args.quiet && std::io::stderr().is_terminal()).then(|| {
        let b = ProgressBar::new(settings.max_iterations as u64);
        b.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}").expect("template"));
        b
    });
    let mut checkpoint_error = None;
    let stop = driver::optimise(&mut pb, &settings, &mut state, &mut |log, st| {
        let line = progress_line(log);
        match &bar {
            Some(b) => {
                b.set_position(log.iteration as u64);
                b.println(&line);
            }
            None if !args.quiet => eprintln!("{line}"),
            None => {}
        }
        history.push(log.clone());
        let stop_now = args.stop_after.is_some_and(|k| log.iteration >= k);
        let due = args.checkpoint_every > 0 && log.iteration % args.checkpoint_every == 0;
        if stop_now || due {
            if let Err(e) = crate::checkpoint::write(&dir, path, &design_text, st, &history, None) {
                checkpoint_error = Some(e);
                return false;
            }
        }
        !stop_now
    })
    .map_err(failed)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if let Some(e) = checkpoint_error {
        return Err(failed(format!("cannot write the checkpoint: {e:#}")));
    }
    let (final_ev, _, best_iteration) = driver::reported_design(&mut pb, &state).map_err(failed)?;
    let energies = pb.solver.shell.assembler.element_energies().to_vec();
    let (status, code) = status_of(&stop);
    let sum = |f: fn(&IterationLog) -> f64| history.iter().map(f).sum::<f64>();
    let timing = Timing {
        total_s: Some(t0.elapsed().as_secs_f64()),
        fem_s: Some(sum(|l| l.fem_s)),
        adjoint_s: Some(sum(|l| l.adjoint_s)),
        update_s: Some(sum(|l| l.update_s)),
    };
    let extra = Optimised {
        objective: final_ev.objective,
        objective_reported: Some(pb.objective.reported(final_ev.objective)),
        iterations: state.iteration,
        best_iteration,
        beta: state.beta,
        stop: Some(match &stop {
            StopReason::Converged { criterion } => format!("{criterion} below optimizer.tolerance"),
            StopReason::MaxIterations => "iteration limit".to_string(),
            StopReason::Interrupted => format!(
                "stopped after {} iterations (--stop-after); continue with optimise --resume {}",
                state.iteration,
                dir.display()
            ),
            StopReason::SolveFailed { .. } => "equilibrium solve failed".to_string(),
        }),
    };
    let (level, eq) = (&final_ev.illumination, &final_ev.equilibrium);
    let mut result = output::shape_result(&d, &built, level, eq, "optimise", timing, extra);
    result.status = status;
    if let StopReason::SolveFailed {
        last_load_factor,
        message,
    } = &stop
    {
        result.failure = Some(SolveFailure {
            last_load_factor: *last_load_factor,
            message: message.clone(),
        });
    }
    output::write_outputs(&result, &built, level, eq, &energies, &dir).map_err(failed)?;
    write_pattern(&pb.model.mesh, &final_ev.illumination, &dir).map_err(failed)?;
    write_history(&history, &dir).map_err(failed)?;
    if !args.quiet {
        eprintln!(
            "{status} after {} iterations; results in {}",
            state.iteration,
            dir.display()
        );
    }
    Ok(code)
}

/// The progress line of one iteration (iteration, objective, constraint, change,
/// non-discreteness, β, seconds).
fn progress_line(log: &IterationLog) -> String {
    format!(
        "it {:4}  J {:.6e}  g {:+.3e}  change {:.3e}  nd {:.3}  beta {:>4}  {:.2}s",
        log.iteration,
        log.objective,
        log.constraint,
        log.change,
        log.non_discreteness,
        log.beta,
        log.seconds
    )
}

/// pattern.csv (element, centroid x, y, level) and pattern.png.
pub fn write_pattern(mesh: &lce_fem::mesh::Mesh, level: &[f64], dir: &Path) -> anyhow::Result<()> {
    let c = mesh.cell_centroids();
    let c2: Vec<[f64; 2]> = c.iter().map(|p| [p[0], p[1]]).collect();
    let csv = design::pattern_csv(&c2, level)?;
    atomic::write_atomic(&dir.join("pattern.csv"), csv.as_bytes())?;
    let (polygons, bounds) = lce_pictures::plan_polygons(mesh);
    let w = 1600u32;
    let aspect = (bounds[3] - bounds[1]) / (bounds[2] - bounds[0]).max(1e-12);
    let h = ((w as f64 * aspect) as u32).clamp(200, 1600);
    lce_pictures::pattern_png(
        &dir.join("pattern.png"),
        &polygons,
        level,
        bounds,
        0.0,
        "",
        lce_pictures::PatternScale::Size(w, h + 120),
    )?;
    Ok(())
}

/// history.csv and history.png.
pub fn write_history(history: &[IterationLog], dir: &Path) -> anyhow::Result<()> {
    let mut csv = String::from("iteration,objective,constraint,change,non_discreteness,beta,kkt_residual,newton_iterations,seconds\n");
    for l in history {
        csv.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{},{:e},{},{:e}\n",
            l.iteration,
            l.objective,
            l.constraint,
            l.change,
            l.non_discreteness,
            l.beta,
            l.kkt_residual,
            l.newton_iterations,
            l.seconds
        ));
    }
    atomic::write_atomic(&dir.join("history.csv"), csv.as_bytes())?;
    if history.is_empty() {
        return Ok(());
    }
    let col = |f: fn(&IterationLog) -> f64| history.iter().map(f).collect::<Vec<f64>>();
    let (it, obj, con, ch) = (
        col(|l| l.iteration as f64),
        col(|l| l.objective),
        col(|l| l.constraint),
        col(|l| l.change),
    );
    lce_pictures::history_png(
        &dir.join("history.png"),
        &[
            ("iteration", &it),
            ("objective", &obj),
            ("constraint", &con),
            ("change", &ch),
        ],
    )?;
    Ok(())
}

/// `optimise DESIGN.json --resume DIR`: the checkpoint must belong to that design (same JSON
/// contents, whatever the layout); otherwise the resumed run would silently continue another
/// design's optimisation.
fn same_design(ck: &Checkpoint, given: &Path, dir: &Path) -> Result<(), CommandError> {
    let bad = |e: anyhow::Error| CommandError { code: 2, error: e };
    let text = std::fs::read_to_string(given)
        .map_err(|e| bad(anyhow!("{}: cannot read the file: {e}", given.display())))?;
    let theirs: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| bad(anyhow!("{}: not a JSON design file: {e}", given.display())))?;
    let ours: serde_json::Value = serde_json::from_str(&ck.design_text).map_err(|e| {
        bad(anyhow!(
            "{}: damaged checkpoint, its design is not JSON: {e}",
            dir.join(crate::checkpoint::FILE).display()
        ))
    })?;
    if theirs != ours {
        return Err(bad(anyhow!(
            "{} belongs to another design: '{}' (from {}), not {} ('{}'); resume without the design file, or start a new run with --out",
            dir.join(crate::checkpoint::FILE).display(),
            ours["name"].as_str().unwrap_or("?"),
            ck.design_path,
            given.display(),
            theirs["name"].as_str().unwrap_or("?"),
        )));
    }
    Ok(())
}

/// Put the problem where the interrupted run had it: the factorisation the next warm start
/// begins with, and the projection of the last iteration (used by the final evaluation even
/// if no iteration is left to run).
fn resume_problem(
    pb: &mut lce_opt::problem::IlluminationProblem,
    state: &DriverState,
    history: &[IterationLog],
) -> Result<(), CommandError> {
    driver::restore_factorisation(pb, state).map_err(failed)?;
    if let Some(last) = history.last() {
        pb.set_beta(last.beta).map_err(failed)?;
    }
    Ok(())
}

/// result.json's `status` (docs/design-files.md "The optimisation problem") and the exit
/// status of a stopped optimisation.
pub(crate) fn status_of(stop: &StopReason) -> (Status, u8) {
    match stop {
        StopReason::Converged { .. } => (Status::Converged, 0),
        StopReason::MaxIterations | StopReason::Interrupted => (Status::MaxIterations, 0),
        StopReason::SolveFailed { .. } => (Status::SolveFailed, 1),
    }
}
