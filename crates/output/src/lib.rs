//! The files lce-design writes: every file atomically ([`atomic`]) and the shell for
//! ParaView as a VTK XML unstructured grid ([`vtu`]).

pub mod atomic;
pub mod vtu;
