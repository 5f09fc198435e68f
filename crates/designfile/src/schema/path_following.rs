//! `solver.path_following` (docs/design-files.md, "solver (defaults)"): how `simulate`
//! follows the equilibrium path from the flat state to full load when load stepping is not
//! to be used, for a path through limit points (docs/theory.md §6, "Path following").

use serde::{Deserialize, Serialize};

/// The path-following method of `simulate`; absent: load stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PathFollowing {
    /// Crisfield's cylindrical arc length: the load factor an unknown, each step bounded
    /// by the length of its increment.
    ArcLength {
        /// Load-factor increment of the first step, in (0, 1] (default 0.05).
        #[serde(default = "initial_increment")]
        initial_increment: f64,
        /// Steps allowed, ≥ 1 (default 200).
        #[serde(default = "max_steps")]
        max_steps: usize,
        /// Corrector iterations a step aims at, 1 to `max_newton_iterations` (default 5).
        #[serde(default = "desired_iterations")]
        desired_iterations: usize,
        /// Largest arc length as a multiple of the first, ≥ 1 (default 10).
        #[serde(default = "max_length")]
        max_length: f64,
        /// Smallest arc length as a fraction of the first, in (0, 1] (default 1e-4).
        #[serde(default = "min_length")]
        min_length: f64,
    },
}

fn initial_increment() -> f64 {
    0.05
}

fn max_steps() -> usize {
    200
}

fn desired_iterations() -> usize {
    5
}

fn max_length() -> f64 {
    10.0
}

fn min_length() -> f64 {
    1e-4
}
