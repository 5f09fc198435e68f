//! The checks of `solver.path_following` (docs/design-files.md, "solver (defaults)").

use super::{Check, Checker};
use crate::schema::{PathFollowing, Solver};

pub(super) fn path_following(c: &Checker, s: &Solver) -> Check {
    let Some(PathFollowing::ArcLength {
        initial_increment,
        max_steps,
        desired_iterations,
        max_length,
        min_length,
    }) = &s.path_following
    else {
        return Ok(());
    };
    let f = "solver.path_following";
    c.fraction(&format!("{f}.initial_increment"), *initial_increment, false)?;
    c.count(&format!("{f}.max_steps"), *max_steps, 1)?;
    if *desired_iterations < 1 || *desired_iterations > s.max_newton_iterations {
        return c.fail(
            format!("{f}.desired_iterations"),
            format!(
                "must be in 1..={} (solver.max_newton_iterations; got {desired_iterations})",
                s.max_newton_iterations
            ),
        );
    }
    c.finite(&format!("{f}.max_length"), *max_length)?;
    if *max_length < 1.0 {
        return c.fail(
            format!("{f}.max_length"),
            format!("must be >= 1 (got {max_length})"),
        );
    }
    c.fraction(&format!("{f}.min_length"), *min_length, false)
}
