//! Design files of lce-design (docs/design-files.md), in stages: [`load`] reads the JSON into
//! the types of [`schema`], `validate` checks them without file access, [`resolve`] reads the
//! files the design refers to (relative to its folder), [`build`] makes the FEM model of the
//! design and [`problem`](mod@problem) its optimisation problem and the settings of the loop
//! that optimises it. [`sweep`] reads the sweep and curve files of inverse design, [`plan`]
//! checks the job options of a sweep plan, [`lab`] the lab files of `lce-design material` (a
//! material point of the nematic law and its load path), [`thermal`] the `thermal` section,
//! the route of a thermal design (heat solve → shell) and the field of a `lce-design sweep`.
//! [`dynamics`] the `dynamics` section (its checks and the integrator's settings, floor and
//! light schedule of a design). `describe` gives the summary that `lce-design check` prints; `geometry` measures the
//! undeformed rectangle or annulus for the checks, `points` the points of the other kinds
//! against their mesh; `shell` gives each geometry kind's named sets, length scale and mesh;
//! `kinds` the names of the parts' kinds; `normal` the normal of a symmetry plane.

pub mod build;
mod describe;
pub mod director;
pub mod dynamics;
pub mod error;
mod fields;
mod format;
mod geometry;
mod kinds;
pub mod lab;
pub mod load;
mod normal;
pub mod pattern;
pub mod plan;
mod points;
pub mod problem;
pub mod resolve;
pub mod schema;
mod shell;
pub mod sweep;
pub mod thermal;
mod validate;

pub use director::CellDirectors;
pub use error::DesignError;
pub use load::{load_design, load_design_for_mesh, parse_design};
pub use pattern::{
    check_pattern_centroids, parse_pattern_csv, pattern_csv, read_pattern_csv, PatternLengthError,
    PATTERN_HEADER, PATTERN_HEADER_3D,
};
pub use problem::{problem, ProblemError};
pub use resolve::read_text;
pub use schema::*;
pub use shell::ShellCache;
pub use validate::MAX_ELEMENTS;
