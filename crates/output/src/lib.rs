//! The files lce-design writes: every file atomically ([`atomic`]), result.json and
//! checkpoint.json as typed serde structures ([`result`], [`checkpoint`]) and the shell for
//! ParaView as a VTK XML unstructured grid ([`vtu`]).

pub mod atomic;
pub mod checkpoint;
mod nullable;
pub mod result;
pub mod vtu;
