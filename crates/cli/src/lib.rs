//! lce-design's library half: design files, the design-to-model build, pictures and the
//! commands' outputs. The binary (`main.rs`) wires them into commands.

/// Atomic writes and VTK output (lce-output), for the modules here that write files.
pub use lce_output::{atomic, vtu};

pub mod build;
pub mod checkpoint;
pub mod design;
pub mod gradcheck;
pub mod inverse;
pub mod optimise;
pub mod output;
pub mod problem;
pub mod render;
pub mod render_command;
