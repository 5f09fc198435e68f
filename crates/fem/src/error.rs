//! Errors of the finite-element library.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum FemError {
    #[error("invalid model: {0}")]
    InvalidModel(String),
    #[error("element {element}: {reason}")]
    BadElement { element: usize, reason: String },
    #[error("the shell is not supported against rigid motion (the tangent is singular); add a clamped or pinned support")]
    Singular,
    #[error("linear solver failed: {0}")]
    LinearSolver(String),
    #[error("illumination has {got} levels but the mesh has {expected} cells")]
    IlluminationLength { expected: usize, got: usize },
}
