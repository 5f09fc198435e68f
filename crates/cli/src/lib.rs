//! lce-design's library half: design files, the design-to-model build, pictures and VTK
//! output. The binary (`main.rs`) wires them into commands.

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
