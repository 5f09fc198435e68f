//! lce-design's library half: pictures, VTK output and the commands' work on the designs
//! that lce_designfile reads. The binary (`main.rs`) wires them into commands.

pub mod atomic;
pub mod checkpoint;
pub mod gradcheck;
pub mod inverse;
pub mod optimise;
pub mod output;
pub mod problem;
pub mod render;
pub mod render_command;
pub mod vtu;
