//! The crawling film's findings (docs/results-dynamics.md): a film 20 × 2 × 0.5 mm lying on the
//! floor arches away from the light (ε∥ = −0.1 across it, +0.05 along it) under a cycle whose
//! unloading is 8× faster than its loading (80 ms up, 10 ms hold, 10 ms down, 140 ms period).
//! - On a frictionless floor the floor's forces are vertical, so the horizontal momentum of
//!   the film changes only by the residual Newton leaves in each step (relative 1e-8 of the
//!   force scale of the balance): the centre of mass does not move along the film beyond
//!   1e-9 mm per cycle (observed on the full model, 20 × 2 cells: 1e-12 mm).
//! - With the front foot at μ = 0.4 and the rear one at 0.1 the film crawls forward, towards
//!   the foot that grips more, by more than 0.05 mm in a cycle (full model: 0.13 mm).
//!
//! Reduced model: 10 × 2 cells, one cycle each. Units: mm, N, MPa, s (`device_support`).

mod device_support;

use device_support::{crawl, CrawlCycle, TOLERANCE};

#[test]
fn the_film_crawls_with_friction_asymmetry_and_not_on_a_frictionless_floor() {
    let cycle = CrawlCycle {
        cells: (10, 2),
        ..CrawlCycle::default()
    };
    let frictionless = crawl(1.0, (0.0, 0.0), &cycle, 1);
    let net = frictionless.positions[1] - frictionless.positions[0];
    println!("μ = 0: {frictionless:?}, net {net:.3e} mm");
    assert!(net.abs() < 1e-9, "{net}");
    assert_eq!(frictionless.frictional_work, 0.0);
    assert!(
        frictionless.min_gap >= -TOLERANCE,
        "{}",
        frictionless.min_gap
    );
    // the feet do slide: the film bends, it only does not go anywhere
    assert!(frictionless.slip.0 > 0.05 && frictionless.slip.1 > 0.05);
    let gripping = crawl(1.0, (0.4, 0.1), &cycle, 1);
    let net = gripping.positions[1] - gripping.positions[0];
    println!("μ = 0.4 / 0.1: {gripping:?}, net {net:.3e} mm");
    assert!(net > 0.05, "{net}");
    assert!(gripping.frictional_work > 0.0);
    assert!(gripping.min_gap >= -TOLERANCE, "{}", gripping.min_gap);
}
