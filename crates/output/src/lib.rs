//! The files lce-design writes: every file atomically ([`atomic`]), result.json and
//! checkpoint.json as typed serde structures ([`result`], [`checkpoint`]) assembled from what
//! the libraries return ([`run`] for optimisations, [`inverse`] for inverse design, with its
//! curve and lookup files, [`thermal`] for the thermal route's result fields and sweep.csv),
//! the files of a dynamic run ([`dynamics`]: history.csv, the VTU series and its .pvd index,
//! result.json and the run's checkpoint), the sweep plans of `inverse fit --plan` and `inverse collect` ([`plan`]), and the shell
//! for ParaView as a VTK XML unstructured grid ([`vtu`]).

pub mod atomic;
pub mod checkpoint;
pub mod dynamics;
pub mod inverse;
mod nullable;
pub mod plan;
pub mod result;
pub mod run;
pub mod thermal;
pub mod vtu;
