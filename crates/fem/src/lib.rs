//! lce-fem: corotational shell finite elements for light-actuated liquid-crystal-elastomer
//! sheets. See docs/theory.md for the equations; each is implemented in exactly one function.

// Index loops mirror the equations (sums over nodes and components) in numerical kernels.
#![allow(clippy::needless_range_loop)]

pub mod assembly;
pub mod coarse;
pub mod contact;
pub mod corotational;
pub mod dynamics;
pub mod eigen;
pub mod element;
pub mod error;
pub mod heat;
pub mod linear;
pub mod mesh;
pub mod model;
pub mod multilevel;
pub mod nonlinear;
pub mod rotation;
pub mod section;
pub mod sensitivity;
pub mod solver;
pub mod statics;
pub mod support;
pub mod thermal;
pub mod thermal_field;

pub use error::{FemError, LinearError};
