//! Design files of lce-design (docs/design-files.md): their structure, checks and summary,
//! the pattern files they refer to, and the FEM model and optimisation problem they describe.

pub mod build;
pub mod schema;

pub use schema::*;
