//! Error type of the crate.

use thiserror::Error;

/// Errors returned by the optimiser crate.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptError {
    /// Two inputs that must agree in length do not.
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument (or pair of arguments) is inconsistent.
        what: &'static str,
        /// The length that was required.
        expected: usize,
        /// The length that was supplied.
        got: usize,
    },

    /// A scalar parameter is outside its admissible range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name as it appears in the API.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the admissible range is.
        reason: &'static str,
    },

    /// A NaN or infinity was found in an input array.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// First offending index.
        index: usize,
    },

    /// Lower bound above upper bound for a design variable.
    #[error("empty box for variable {index}: lower bound {lower} > upper bound {upper}")]
    InvalidBounds {
        /// Variable index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },

    /// The optimality-criteria update was given an objective sensitivity of
    /// the wrong sign.
    #[error(
        "optimality criteria needs non-positive objective sensitivities (df0/dx <= 0, \
         i.e. the objective must not increase when material is added), but \
         df0[{index}] = {value} > 0; use MMA for this problem, or flip the sign \
         convention of your objective"
    )]
    OcPositiveSensitivity {
        /// First offending index.
        index: usize,
        /// The positive sensitivity value.
        value: f64,
    },

    /// The optimality-criteria update was given a non-positive constraint
    /// coefficient.
    #[error(
        "optimality criteria needs strictly positive constraint coefficients \
         (v[e] > 0), but v[{index}] = {value}"
    )]
    OcNonPositiveConstraint {
        /// First offending index.
        index: usize,
        /// The value found.
        value: f64,
    },

    /// The optimiser and the problem do not fit together (e.g. a state saved with another
    /// number of constraints, or a constraint the chosen method cannot handle).
    #[error("{0}")]
    Configuration(String),

    /// The MMA subproblem solver did not return a usable solution.
    #[error("MMA subproblem solver failed: {0}")]
    Subproblem(String),
}
