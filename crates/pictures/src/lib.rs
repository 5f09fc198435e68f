//! The pictures of lce-design: every PNG and GIF the tool draws.

mod file;
mod view3d;

pub use view3d::*;
