//! lce-design's library half: design files, the design-to-model build, pictures and the
//! commands' outputs. The binary (`main.rs`) wires them into commands.

/// Atomic writes and checkpoint.json (lce-output), for the modules here that write files.
pub use lce_output::{atomic, checkpoint};

pub mod build;
pub mod design;
pub mod gradcheck;
pub mod inverse;
pub mod optimise;
pub mod output;
pub mod problem;
pub mod render;
pub mod render_command;
