//! Optimiser building blocks for illumination-pattern topology optimisation of
//! light-actuated (liquid-crystal elastomer) shells.
//!
//! * [`filter`]: linear-hat density filter on arbitrary point clouds
//!   (Bruns & Tortorelli 2001; Bourdin 2001).
//! * [`projection`]: smoothed Heaviside projection, tanh form
//!   (Wang, Lazarov & Sigmund 2011), with a simple β-continuation helper.
//! * [`mma`]: the Method of Moving Asymptotes (Svanberg 1987, asymptote and
//!   coefficient rules of Svanberg's 2007 note) whose convex subproblem is solved
//!   as a second-order cone program by Clarabel.
//! * [`oc`]: optimality-criteria update for a single linear resource constraint.
//! * [`update`]: the [`update::DesignUpdate`] trait both implement, fed with
//!   [`update::Responses`].
//! * [`driver`]: the optimisation loop with β continuation, best-design keeping and the
//!   stop tests, and the outcome of a run (the design it reports).
//! * [`gradcheck`]: adjoint gradients against central finite differences.
//! * [`inverse`]: inverse design from a sweep: polynomial fit, the lookup of a target ratio
//!   on the fitted curve (pattern translation), reach, the refinement of a looked-up pattern.
//! * [`objective`]: position and tip-displacement objectives of the equilibrium state.
//! * [`path`]: path tracing: the loop over the targets, each with its start, objective and
//!   transition penalty.
//! * [`problem`]: ρ → filter → projection → illumination → equilibrium → objective and area
//!   constraint, with adjoint gradients.
//! * [`thermal`]: the thermal chain of a problem, level → absorbed power → temperature →
//!   the shell's field, and the power budget.
//!
//! All fallible functions return [`OptError`].

// Index loops mirror the subscripted equations in the docs.
#![allow(clippy::needless_range_loop)]

pub mod driver;
pub mod filter;
pub mod gradcheck;
pub mod inverse;
pub mod mma;
pub mod objective;
pub mod oc;
pub mod path;
pub mod problem;
pub mod projection;
pub mod thermal;
pub mod update;

mod error;
pub use error::OptError;
