//! The checks of `solver.path_following` (docs/design-files.md, "solver (defaults)").

use super::{Check, Checker};
use crate::schema::{Design, PathFollowing, Solver};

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

/// `solver.path_following` is taken by `simulate` of a light-driven design only: a design
/// that is optimised, heated (`thermal`) or moved in time (`dynamics`) solves by load
/// stepping or time stepping, so the field is refused there rather than ignored.
pub(super) fn path_following_applies(c: &Checker, d: &Design, optimise: bool) -> Check {
    if d.solver.path_following.is_none() {
        return Ok(());
    }
    let other = if optimise {
        "an optimised illumination (optimise solves by load stepping)"
    } else if d.thermal.is_some() {
        "a thermal design (its shell is solved by load stepping)"
    } else if d.dynamics.is_some() {
        "a dynamics design (it is stepped in time)"
    } else {
        return Ok(());
    };
    c.fail(
        "solver.path_following",
        format!("is not offered for {other}: remove it, or simulate a light-driven design"),
    )
}
