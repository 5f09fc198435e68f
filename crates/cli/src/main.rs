//! lce-design: where to shine light on an LCE shell so that it bends into a wanted shape.

use lce_design::render_command;
use lce_design::{gradcheck, inverse, optimise, output};
use lce_designfile::{self as design, build};

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand};
use lce_fem::solver::{SolveStatus, Start};
use lce_output::result::Timing;

#[derive(Parser)]
#[command(
    name = "lce-design",
    version,
    about = "Find where to shine light on a liquid-crystal-elastomer shell so that it bends into a wanted shape"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Forward analysis: the equilibrium shape under the design's (or a given) illumination.
    Simulate {
        design: PathBuf,
        /// Illumination pattern (pattern.csv written by this tool) instead of the design's.
        #[arg(long)]
        pattern: Option<PathBuf>,
        /// Output folder (default out/<design name>/).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Optimise the illumination pattern of a design (`optimize` is accepted too).
    #[command(alias = "optimize")]
    Optimise {
        /// The design file (not needed with --resume).
        #[arg(required_unless_present = "resume")]
        design: Option<PathBuf>,
        /// Output folder (default out/<design name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue the stopped run whose checkpoint.json is in this folder (results go
        /// there too). With a design file as well, the checkpoint must belong to it.
        #[arg(long, conflicts_with = "out")]
        resume: Option<PathBuf>,
        /// Write checkpoint.json every N iterations (0: never). A path objective counts the
        /// iterations over the whole path and also writes one whenever a target is finished.
        #[arg(long, default_value_t = 10)]
        checkpoint_every: usize,
        /// Stop after this many iterations, counted from the start of the run (for a path
        /// objective: summed over all targets, so the stop may fall inside a target), leaving
        /// a checkpoint to resume from.
        #[arg(long)]
        stop_after: Option<usize>,
    },
    /// The pattern picture again, from a run folder (its pattern.csv and design.json) or a
    /// pattern file: at report quality (default), or with --mask as a printable mask at the
    /// shell's true size.
    Render(render_command::RenderArgs),
    /// Validate a design file and print what it describes.
    Check { design: PathBuf },
    /// Inverse design: fit a lookup curve of pattern centre against target ratio.
    Inverse {
        #[command(subcommand)]
        command: InverseCommand,
    },
    /// Compare the adjoint gradient of the objective and the area constraint with central
    /// finite differences at random elements of a random design; prints one JSON line.
    Gradcheck {
        design: PathBuf,
        /// Number of random elements to check.
        #[arg(long, default_value_t = 8)]
        samples: usize,
        /// Seed of the random design and of the element choice.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Finite-difference step on the design variables.
        #[arg(long, default_value_t = 1e-5)]
        step: f64,
        /// Projection sharpness beta (the continuation starts at 1).
        #[arg(long, default_value_t = 1.0)]
        beta: f64,
    },
}

#[derive(Subcommand)]
enum InverseCommand {
    /// Optimise one design per target ratio of a sweep file and fit the pattern centre as a
    /// polynomial of the ratio; writes curve.json and curve.png.
    Fit {
        sweep: PathBuf,
        /// Output folder (default out/<base design name>-sweep/).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Build the pattern a fitted curve predicts for target ratio R and verify it by a
    /// forward analysis; writes lookup.csv, lookup.md, lookup.png and one folder per ratio.
    Lookup {
        curve: PathBuf,
        /// One target ratio.
        #[arg(long, conflicts_with = "targets")]
        target: Option<f64>,
        /// Several target ratios, comma separated.
        #[arg(long, value_delimiter = ',')]
        targets: Option<Vec<f64>>,
        /// Output folder (default out/<design name>-lookup/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// After the forward check, run up to N optimisation iterations (MMA, the base
        /// design's settings, beta at beta_max) started from each looked-up pattern; the
        /// refined pattern and shape go to lookup-R/refined/.
        #[arg(long, default_value_t = 0)]
        refine: usize,
    },
}

/// A failure with its exit status: 2 for bad input, 1 for a failed computation.
struct Failure {
    code: u8,
    error: anyhow::Error,
}

impl From<design::DesignError> for Failure {
    fn from(e: design::DesignError) -> Self {
        Failure {
            code: 2,
            error: e.into(),
        }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure { code: 1, error: e }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate {
            design,
            pattern,
            out,
        } => simulate(&design, pattern.as_deref(), out),
        Command::Check { design } => check(&design),
        Command::Render(args) => render_command::run(args).map_err(|e| Failure {
            code: e.code,
            error: e.error,
        }),
        Command::Inverse {
            command: InverseCommand::Fit { sweep, out },
        } => inverse::fit(&sweep, out).map_err(|e| Failure {
            code: e.code,
            error: e.error,
        }),
        Command::Inverse {
            command:
                InverseCommand::Lookup {
                    curve,
                    target,
                    targets,
                    out,
                    refine,
                },
        } => {
            let list: Vec<f64> = target.map(|t| vec![t]).or(targets).unwrap_or_default();
            if list.is_empty() {
                Err(Failure {
                    code: 2,
                    error: anyhow::anyhow!("inverse lookup needs --target R or --targets R1,R2,.."),
                })
            } else {
                inverse::lookup(&curve, &list, out, refine).map_err(|e| Failure {
                    code: e.code,
                    error: e.error,
                })
            }
        }
        Command::Optimise {
            design,
            out,
            resume,
            checkpoint_every,
            stop_after,
        } => optimise::run(optimise::OptimiseArgs {
            design,
            out,
            resume,
            checkpoint_every,
            stop_after,
            quiet: false,
        })
        .map_err(|e| Failure {
            code: e.code,
            error: e.error,
        }),
        Command::Gradcheck {
            design,
            samples,
            seed,
            step,
            beta,
        } => gradcheck::run(&design, samples, seed, step, beta).map_err(|e| Failure {
            code: e.code,
            error: e.error,
        }),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(f) => {
            eprintln!("error: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}

fn check(path: &Path) -> Result<u8, Failure> {
    let d = design::load_design(path)?;
    let built = build::build(&d).map_err(|e| Failure {
        code: 2,
        error: anyhow::anyhow!("{}: {e}", path.display()),
    })?;
    println!("{}", d.describe());
    println!(
        "model: {} nodes, {} triangles, {} design cells, {} equations",
        built.model.mesh.n_nodes(),
        built.model.mesh.triangles.len(),
        built.model.n_cells(),
        built.model.n_equations
    );
    for p in &built.probes {
        println!(
            "probe '{}' -> node {} at {:?} (distance {:.3e})",
            p.name, p.node, p.reference, p.distance
        );
        if let Some(w) = &p.warning {
            println!("warning: {w}");
        }
    }
    println!("{}: ok", path.display());
    Ok(0)
}

fn out_dir(d: &design::Design, out: Option<PathBuf>) -> Result<PathBuf, Failure> {
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&d.name));
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    Ok(dir)
}

fn simulate(path: &Path, pattern: Option<&Path>, out: Option<PathBuf>) -> Result<u8, Failure> {
    let t0 = Instant::now();
    let text = design::read_text(path)?;
    let d = design::parse_design(&text, path)?;
    // a model the design file cannot be built into (or coarsened): exit 2, naming the file
    let invalid = |e: lce_fem::FemError| Failure {
        code: 2,
        error: anyhow::anyhow!("{}: {e}", path.display()),
    };
    let built = build::build(&d).map_err(invalid)?;
    let model = &built.model;
    let level = build::illumination(&d, &model.mesh, pattern)?;
    let dir = out_dir(&d, out)?;
    output::write_design_copy(&dir, &text).context("writing design.json")?;
    for p in &built.probes {
        if let Some(w) = &p.warning {
            eprintln!("warning: {w}");
        }
    }
    eprintln!(
        "{}: {} nodes, {} cells, {} equations",
        d.name,
        model.mesh.n_nodes(),
        model.n_cells(),
        model.n_equations
    );
    let mut solver = build::newton(&d, model).map_err(invalid)?;
    let t_fem = Instant::now();
    let eq = solver
        .solve(model, &level, Start::Cold, &mut |s| {
            eprintln!(
                "  load {:.4} (+{:.4}): {} after {} iterations, |r| = {:.2e}",
                s.load_factor,
                s.increment,
                if s.converged {
                    "converged"
                } else {
                    "not converged, cutting"
                },
                s.residuals.len(),
                s.residuals.last().copied().unwrap_or(0.0)
            )
        })
        .map_err(|e| Failure {
            code: if e.is_bad_input() { 2 } else { 1 },
            error: anyhow::anyhow!("{}: {e}", path.display()),
        })?;
    let fem_s = t_fem.elapsed().as_secs_f64();
    if eq.coarse_iterations > 0 {
        eprintln!(
            "  ({} Newton iterations on coarser meshes for the start, docs/theory.md §6)",
            eq.coarse_iterations
        );
    }
    let energies = solver.shell.assembler.element_energies().to_vec();
    let timing = Timing {
        total_s: Some(t0.elapsed().as_secs_f64()),
        fem_s: Some(fem_s),
        ..Timing::default()
    };
    let result = output::shape_result(&d, &built, &level, &eq, "simulate", timing, ());
    output::write_outputs(&result, &built, &level, &eq, &energies, &dir)
        .context("writing results")?;
    optimise::write_pattern(&model.mesh, &level, &dir).context("writing the pattern")?;
    match &eq.status {
        SolveStatus::Converged => {
            eprintln!("converged; results in {}", dir.display());
            Ok(0)
        }
        SolveStatus::Failed {
            last_load_factor,
            reason,
        } => {
            eprintln!(
                "error: the solve did not converge: {reason}; the last converged load factor is {last_load_factor:.6}, its state is written to {}",
                dir.display()
            );
            Ok(1)
        }
    }
}
