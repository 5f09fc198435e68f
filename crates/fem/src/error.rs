//! Errors of the finite-element library.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum FemError {
    #[error("invalid model: {0}")]
    InvalidModel(String),
    #[error("element {element}: {reason}")]
    BadElement { element: usize, reason: String },
    /// The supports leave a rigid-body motion free, so no tangent of the model can be
    /// factorised: found when the solver is built (bad input).
    #[error("the shell is not supported against rigid motion (the tangent is singular); add a clamped or pinned support")]
    Unsupported,
    /// A zero pivot, a non-finite correction or a correction of rigid-body size met during a
    /// solve of a supported model: the equilibrium path reached a limit or bifurcation point,
    /// where the tangent is singular (a failed solve).
    #[error("the tangent became singular during the solve (a limit or bifurcation point of the equilibrium path); the last converged load factor is {last_load_factor:.6}")]
    SingularTangent { last_load_factor: f64 },
    #[error("linear solver failed: {0}")]
    LinearSolver(String),
    #[error("illumination has {got} levels but the mesh has {expected} cells")]
    IlluminationLength { expected: usize, got: usize },
}

impl FemError {
    /// Whether the error lies in what was given to the library (the model or its data) rather
    /// than in a computation that failed on valid input; the command line exits with status 2
    /// for the first and 1 for the second.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            FemError::InvalidModel(_)
                | FemError::BadElement { .. }
                | FemError::Unsupported
                | FemError::IlluminationLength { .. }
        )
    }
}

/// Failures of a sparse linear solver.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LinearError {
    /// A zero pivot in the numeric factorisation, or a solve whose solution is not finite.
    #[error("the matrix is singular")]
    Singular,
    #[error("no factorisation to solve with")]
    NotFactorised,
    /// The symbolic analysis or its scratch memory failed.
    #[error("symbolic analysis: {0}")]
    Analysis(String),
}

impl From<LinearError> for FemError {
    fn from(e: LinearError) -> Self {
        FemError::LinearSolver(e.to_string())
    }
}
