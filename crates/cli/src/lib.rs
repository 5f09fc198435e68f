//! lce-design's library half: the commands, each reading its arguments, calling the
//! libraries (lce_designfile, lce_opt, lce_output, lce_pictures) and writing the files; the
//! binary (`main.rs`) parses the command line and turns a [`error::CommandError`] into the
//! exit status.

pub mod check;
pub mod dynamics;
pub mod error;
pub mod gradcheck;
pub mod inverse;
pub mod material;
pub mod optimise;
pub mod output;
pub mod render;
pub mod simulate;
pub mod sweep;
pub mod thermal;
pub mod transient;
