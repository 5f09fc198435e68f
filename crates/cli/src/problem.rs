//! The commands' error type: a failure with its exit status, and how the errors of the design
//! library map to it.

use std::path::Path;

use anyhow::anyhow;
use lce_designfile::problem::ProblemError;
use lce_designfile::DesignError;

/// A failure with its exit status (2 bad input, 1 computation).
pub struct CommandError {
    pub code: u8,
    pub error: anyhow::Error,
}

impl From<DesignError> for CommandError {
    fn from(e: DesignError) -> Self {
        CommandError {
            code: 2,
            error: e.into(),
        }
    }
}

/// A design without an optimisation problem is bad input (2), as is a projection sharpness
/// out of range (the `--beta` option); a filter that cannot be formed is a failed
/// computation (1).
impl From<ProblemError> for CommandError {
    fn from(e: ProblemError) -> Self {
        match e {
            ProblemError::Design(e) => e.into(),
            ProblemError::Model { .. } => CommandError {
                code: 2,
                error: anyhow!("{e}"),
            },
            ProblemError::Beta { file, source } => bad(&file, "--beta", source),
            ProblemError::Filter(e) => failed(e),
        }
    }
}

pub(crate) fn bad(path: &Path, field: &str, msg: impl std::fmt::Display) -> CommandError {
    CommandError {
        code: 2,
        error: anyhow!("{}: field '{field}': {msg}", path.display()),
    }
}

pub(crate) fn failed(e: impl std::fmt::Display) -> CommandError {
    CommandError {
        code: 1,
        error: anyhow!("{e}"),
    }
}
