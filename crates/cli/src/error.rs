//! The commands' error type: its variant decides the exit status, and each library error
//! type is mapped to a variant in one place (the `From` impls below).

use std::path::Path;

use anyhow::anyhow;
use lce_designfile::problem::ProblemError;
use lce_designfile::DesignError;
use lce_fem::dynamics::DynamicsError;
use lce_fem::FemError;
use lce_opt::driver::DriverError;
use lce_opt::gradcheck::GradcheckError;
use lce_opt::OptError;
use lce_output::checkpoint::{CheckpointError, ForeignDesign};
use lce_output::result::ResultError;
use lce_pictures::RenderError;

/// Why a command did not succeed.
#[derive(Debug)]
pub enum CommandError {
    /// The input is wrong: a design, sweep, curve, pattern or checkpoint file, or an option
    /// (exit status 2).
    BadInput(anyhow::Error),
    /// A computation or a write failed on valid input (exit status 1).
    Failed(anyhow::Error),
    /// The results are written, but an equilibrium solve failed; the command has said so
    /// (exit status 1, nothing more printed).
    SolveFailed,
}

impl CommandError {
    /// The process's exit status.
    pub fn exit_code(&self) -> u8 {
        match self {
            CommandError::BadInput(_) => 2,
            CommandError::Failed(_) | CommandError::SolveFailed => 1,
        }
    }

    /// What to print after "error: " (None for a failed solve the command has reported).
    pub fn error(&self) -> Option<&anyhow::Error> {
        match self {
            CommandError::BadInput(e) | CommandError::Failed(e) => Some(e),
            CommandError::SolveFailed => None,
        }
    }

    /// Bad input, with the message `msg`.
    pub fn bad_input(msg: impl std::fmt::Display) -> Self {
        CommandError::BadInput(anyhow!("{msg}"))
    }

    /// A bad value of the field (or option) `field` of the file `path`.
    pub fn bad_field(path: &Path, field: &str, msg: impl std::fmt::Display) -> Self {
        Self::bad_input(format!("{}: field '{field}': {msg}", path.display()))
    }

    /// A failed computation, with the message `msg`.
    pub fn failed(msg: impl std::fmt::Display) -> Self {
        CommandError::Failed(anyhow!("{msg}"))
    }

    /// The same failure, its message prefixed with the file `path` ("path: message").
    pub fn in_file(self, path: &Path) -> Self {
        self.context(path.display().to_string())
    }

    /// The same failure, its message prefixed with `prefix` ("prefix: message").
    pub fn context(self, prefix: impl std::fmt::Display + Send + Sync + 'static) -> Self {
        match self {
            CommandError::BadInput(e) => CommandError::BadInput(e.context(prefix)),
            CommandError::Failed(e) => CommandError::Failed(e.context(prefix)),
            CommandError::SolveFailed => CommandError::SolveFailed,
        }
    }
}

/// The text of an input file; a file that cannot be read is bad input.
pub fn read_input(path: &Path) -> Result<String, CommandError> {
    std::fs::read_to_string(path).map_err(|e| {
        CommandError::bad_input(format!("{}: cannot read the file: {e}", path.display()))
    })
}

impl From<DesignError> for CommandError {
    fn from(e: DesignError) -> Self {
        CommandError::BadInput(e.into())
    }
}

/// A design without an optimisation problem, or whose model cannot be built, is bad input;
/// a filter that cannot be formed is a failed computation.
impl From<ProblemError> for CommandError {
    fn from(e: ProblemError) -> Self {
        match e {
            ProblemError::Design(e) => e.into(),
            ProblemError::Model { .. } => CommandError::bad_input(e),
            ProblemError::Filter(e) => CommandError::failed(e),
        }
    }
}

/// The model or its data given to the FEM library are bad input; a solve that failed on
/// them is a failed computation (`FemError::is_bad_input`).
impl From<FemError> for CommandError {
    fn from(e: FemError) -> Self {
        if e.is_bad_input() {
            CommandError::BadInput(e.into())
        } else {
            CommandError::Failed(e.into())
        }
    }
}

/// Dynamics settings or a snapshot that do not fit the model are bad input; a step that
/// failed at the smallest step size is a failed computation; FEM and contact errors by
/// their kind.
impl From<DynamicsError> for CommandError {
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::InvalidSettings(_) | DynamicsError::Contact(_) => {
                CommandError::BadInput(e.into())
            }
            DynamicsError::StepTooSmall { .. } => CommandError::Failed(e.into()),
            DynamicsError::Fem(e) => e.into(),
        }
    }
}

impl From<OptError> for CommandError {
    fn from(e: OptError) -> Self {
        CommandError::failed(e)
    }
}

impl From<DriverError> for CommandError {
    fn from(e: DriverError) -> Self {
        match e {
            DriverError::Fem(e) => e.into(),
            DriverError::Opt(e) => e.into(),
        }
    }
}

impl From<GradcheckError> for CommandError {
    fn from(e: GradcheckError) -> Self {
        match e {
            GradcheckError::Fem(e) => e.into(),
            _ => CommandError::failed(e),
        }
    }
}

/// A checkpoint that cannot be read, or is damaged, is bad input; one that cannot be written
/// is a failure.
impl From<CheckpointError> for CommandError {
    fn from(e: CheckpointError) -> Self {
        match e {
            CheckpointError::Encode(_) | CheckpointError::Write(_) => {
                CommandError::failed(format!("cannot write the checkpoint: {e:#}"))
            }
            _ => CommandError::BadInput(e.into()),
        }
    }
}

impl From<ForeignDesign> for CommandError {
    fn from(e: ForeignDesign) -> Self {
        CommandError::bad_input(e)
    }
}

impl From<ResultError> for CommandError {
    fn from(e: ResultError) -> Self {
        CommandError::Failed(e.into())
    }
}

/// A picture of data the user gave that cannot be drawn is bad input.
impl From<RenderError> for CommandError {
    fn from(e: RenderError) -> Self {
        match e {
            RenderError::Input { .. } => CommandError::BadInput(e.into()),
            RenderError::Draw { .. } => CommandError::Failed(e.into()),
        }
    }
}

/// An error of writing the results (the file-writing helpers of the commands, which join
/// several libraries' errors) is a failure.
impl From<anyhow::Error> for CommandError {
    fn from(e: anyhow::Error) -> Self {
        CommandError::Failed(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(e: &CommandError) -> String {
        e.error().map(|e| format!("{e:#}")).unwrap_or_default()
    }

    #[test]
    fn fem_errors_are_bad_input_or_failures_by_their_kind() {
        let unsupported = CommandError::from(FemError::Unsupported);
        assert_eq!(unsupported.exit_code(), 2);
        let singular = CommandError::from(FemError::SingularTangent {
            last_load_factor: 0.5,
        });
        assert_eq!(singular.exit_code(), 1);
        let named = singular.in_file(Path::new("d.json"));
        assert!(shown(&named).starts_with("d.json: the tangent became singular"));
        let driver = CommandError::from(DriverError::Fem(FemError::Unsupported));
        assert_eq!(driver.exit_code(), 2);
    }

    #[test]
    fn checkpoints_that_cannot_be_written_are_failures() {
        let io = std::io::Error::other("disk full");
        let e = CommandError::from(CheckpointError::Write(io));
        assert_eq!(e.exit_code(), 1);
        assert_eq!(shown(&e), "cannot write the checkpoint: disk full");
        let e = CommandError::from(CheckpointError::NotACheckpoint {
            path: "c.json".into(),
        });
        assert_eq!(
            (e.exit_code(), shown(&e)),
            (2, "c.json: not a checkpoint".into())
        );
    }

    #[test]
    fn a_reported_failed_solve_prints_nothing_more() {
        assert_eq!(CommandError::SolveFailed.exit_code(), 1);
        assert!(CommandError::SolveFailed.error().is_none());
    }
}
