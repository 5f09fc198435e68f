//! The jumping strip's threshold (docs/results-dynamics.md): a strip 10 × 2 × 0.5 mm lying on
//! the floor, lit over its top face (ε∥ = −0.1), curls its ends up; with the light ramped up over
//! 50 ms some node stays on the floor throughout (the smallest gap never exceeds the gap
//! tolerance 1e-7 mm), with it ramped up over 5 ms every node leaves the floor and the lowest
//! one rises more than 0.5 mm (the full model, 10 × 2 cells, 1.19 mm).
//!
//! The model is the study's (10 × 2 cells; the threshold of the study lies between 20 ms,
//! which lifts by 4e-4 mm, and 30 ms, which does not); the long run is followed to 10 ms after
//! the ramp, the short one until it lands. Units: mm, N, MPa, s (`device_support`).

mod device_support;

use device_support::{jump, TOLERANCE};

#[test]
fn a_slow_curl_stays_on_the_floor_and_a_fast_one_jumps() {
    let slow = jump(10.0, (10, 2), 0.05, 0.01);
    println!("loading 50 ms: {slow:?}");
    assert!(slow.failed.is_none(), "{:?}", slow.failed);
    assert!(slow.lifted_at.is_none());
    assert!(slow.clearance <= TOLERANCE, "{}", slow.clearance);
    assert!(slow.min_gap >= -TOLERANCE, "{}", slow.min_gap);
    let fast = jump(10.0, (10, 2), 0.005, 0.06);
    println!("loading 5 ms: {fast:?}");
    assert!(fast.failed.is_none(), "{:?}", fast.failed);
    assert!(fast.lifted_at.is_some());
    assert!(fast.clearance > 0.5, "{}", fast.clearance);
    assert!(fast.min_gap >= -TOLERANCE, "{}", fast.min_gap);
}
