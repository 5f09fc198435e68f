//! lce-design's library half: design files, the design-to-model build and VTK output (the
//! pictures are the `lce_pictures` crate). The binary (`main.rs`) wires them into commands.

pub mod atomic;
pub mod build;
pub mod checkpoint;
pub mod design;
pub mod gradcheck;
pub mod inverse;
pub mod optimise;
pub mod output;
pub mod problem;
pub mod render_command;
pub mod vtu;
