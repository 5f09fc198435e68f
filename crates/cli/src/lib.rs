//! lce-design's library half: the commands' work on the designs that lce_designfile reads,
//! VTK output (the pictures are the `lce_pictures` crate). The binary (`main.rs`) wires them
//! into commands.

pub mod atomic;
pub mod checkpoint;
pub mod gradcheck;
pub mod inverse;
pub mod optimise;
pub mod output;
pub mod problem;
pub mod render_command;
pub mod vtu;
