//! lce-design: where to shine light on an LCE shell so that it bends into a wanted shape.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use lce_design::error::CommandError;
use lce_design::material;
use lce_design::{check, dynamics, gradcheck, inverse, optimise, render, simulate, sweep};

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
    /// The motion in time of a design with a `dynamics` section (inertia, gravity, the
    /// light's schedule, a floor with friction); writes history.csv and .png, a VTU series
    /// with motion.pvd, motion.gif and result.json.
    Dynamics(dynamics::DynamicsArgs),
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
    Render(render::RenderArgs),
    /// Validate a design file and print what it describes.
    Check { design: PathBuf },
    /// One equilibrium per value of a scalar field of the design (e.g. thermal.heat.power);
    /// writes sweep.csv and sweep.png.
    Sweep(sweep::SweepArgs),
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
    /// A material point of the nematic elastomer law along the load paths of a lab file
    /// (stretch at an angle to the director, biaxial, shear, heating); writes material.csv
    /// and its plots.
    Material {
        lab: PathBuf,
        /// Output folder (default out/<lab name>/).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum InverseCommand {
    /// Optimise one design per target ratio of a sweep file and fit the pattern centre as a
    /// polynomial of the ratio; writes curve.json and curve.png (with --plan: writes the sweep
    /// as a plan for a batch system instead, docs/cluster.md).
    Fit {
        sweep: PathBuf,
        /// Output folder (default out/<base design name>-sweep/).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        plan: inverse::PlanArgs,
    },
    /// Fit the curve of a sweep plan (written by `inverse fit --plan DIR`) from its finished
    /// cases; writes curve.json and curve.png into DIR, or lists the missing and failed cases
    /// (exit 1).
    Collect { dir: PathBuf },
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

/// A closed output pipe (`lce-design check … | head`) ends the process quietly, as it ends
/// other Unix tools, instead of making `println!` panic: SIGPIPE gets back its default
/// action, which the Rust runtime replaces by "ignore".
#[cfg(unix)]
fn default_sigpipe() {
    // SAFETY: called first in `main`, before any other thread exists; SIG_DFL is a valid
    // action for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    #[cfg(unix)]
    default_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate {
            design,
            pattern,
            out,
        } => simulate::run(&design, pattern.as_deref(), out),
        Command::Check { design } => check::run(&design),
        Command::Dynamics(args) => dynamics::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Render(args) => render::run(args),
        Command::Inverse {
            command: InverseCommand::Fit { sweep, out, plan },
        } => inverse::fit(&sweep, out, &plan),
        Command::Inverse {
            command: InverseCommand::Collect { dir },
        } => inverse::collect(&dir),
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
                Err(CommandError::bad_input(
                    "inverse lookup needs --target R or --targets R1,R2,..",
                ))
            } else {
                inverse::lookup(&curve, &list, out, refine)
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
        }),
        Command::Gradcheck {
            design,
            samples,
            seed,
            step,
            beta,
        } => gradcheck::run(&design, samples, seed, step, beta),
        Command::Material { lab, out } => material::run(&lab, out),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(error) = e.error() {
                eprintln!("error: {error:#}");
            }
            ExitCode::from(e.exit_code())
        }
    }
}
