//! The errors of reading a design file or a pattern file.

use std::path::{Path, PathBuf};

/// Everything that can be wrong with a design file or a pattern file. The messages always
/// start with the file; field errors name the dotted field path.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// The file cannot be read.
    #[error("{}: cannot read the file: {source}", file.display())]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Not valid JSON (or a number JSON cannot hold).
    #[error("{}:{line}:{column}: invalid JSON{}: {msg}", file.display(), near(path))]
    Syntax {
        file: PathBuf,
        line: usize,
        column: usize,
        /// Dotted path of the value being read when the error happened ("" at the top).
        path: String,
        msg: String,
    },
    /// Valid JSON that does not fit the design structure: unknown or missing field, wrong
    /// type, unknown `kind`.
    #[error("{}:{line}:{column}: {}: {msg}", file.display(), at(path))]
    Schema {
        file: PathBuf,
        line: usize,
        column: usize,
        /// Dotted path of the enclosing object or the offending field ("" at the top).
        path: String,
        msg: String,
    },
    /// A value outside its allowed range, or an inconsistency between fields.
    #[error("{}: field '{field}': {msg}", file.display())]
    Invalid {
        file: PathBuf,
        field: String,
        msg: String,
    },
    /// A problem in a `pattern.csv` file (line numbers from 1).
    #[error("{}{}: {msg}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Pattern {
        file: PathBuf,
        line: Option<usize>,
        msg: String,
    },
}

fn near(path: &str) -> String {
    if path.is_empty() {
        String::new()
    } else {
        format!(" in field '{path}'")
    }
}

fn at(path: &str) -> String {
    if path.is_empty() {
        "top level".to_string()
    } else {
        format!("field '{path}'")
    }
}

impl DesignError {
    /// The file the error is about.
    pub fn file(&self) -> &Path {
        match self {
            DesignError::Io { file, .. }
            | DesignError::Syntax { file, .. }
            | DesignError::Schema { file, .. }
            | DesignError::Invalid { file, .. }
            | DesignError::Pattern { file, .. } => file,
        }
    }

    /// The dotted field path, when the error is about a field.
    pub fn field(&self) -> Option<&str> {
        match self {
            DesignError::Syntax { path, .. } | DesignError::Schema { path, .. } => {
                Some(path.as_str())
            }
            DesignError::Invalid { field, .. } => Some(field.as_str()),
            _ => None,
        }
    }
}
