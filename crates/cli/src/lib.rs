//! lce-design's library half: the commands' work on the designs that lce_designfile reads
//! (the pictures are the `lce_pictures` crate, the files `lce_output`). The binary
//! (`main.rs`) wires them into commands.

/// Atomic writes and checkpoint.json (lce-output), for the modules here that write files.
pub use lce_output::{atomic, checkpoint};

pub mod gradcheck;
pub mod inverse;
pub mod optimise;
pub mod output;
pub mod problem;
pub mod render_command;
