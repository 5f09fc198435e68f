//! The jumping strip (docs/results-dynamics.md): a strip lying on the floor is lit over its
//! whole top face with the light ramped up over a loading time and then held; the lit face
//! contracts, the strip curls its ends up, and if the curl is fast enough its momentum lifts
//! it off the floor. A run follows the strip until `loading` + 60 ms, or until a node touches the floor
//! again after a lift-off while the centre of mass falls (the landing). Each prints one CSV line: the device length, the loading time, whether every node
//! left the floor and when, the largest clearance (the gap of the lowest node at its highest:
//! the jump height), the largest rise of the centre of mass (which includes the curl's own,
//! about 0.4 mm for the 10 mm strip), the time the run ended, the cost (steps, wall time, time
//! and Newton iterations per step) and the integrator's error if it stopped on one.
//!
//! Run: `cargo run --release -p lce-fem --example device_jump -- [study]` with study `time`
//! (10 mm strip, loading times 2–200 ms), `length` (5–20 mm at 5 and 10 ms) or `all`
//! (default). Units and film: `tests/device_support/mod.rs` (mm, N, MPa, s; E = 1 MPa,
//! ρ = 1000 kg/m³, h = 0.5 mm, ε∥ = −0.1); the strip is 2 mm wide, one cell per mm along
//! and 2 across, μ = 0.5.

#[path = "../tests/device_support/mod.rs"]
mod device_support;

use std::time::Instant;

use device_support::jump;

fn main() {
    let study = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    println!("length_mm,loading_ms,lifted,lift_off_ms,clearance_mm,com_rise_mm,end_ms,steps,wall_s,ms_per_step,newton_per_step,failure");
    let mut runs: Vec<(f64, f64)> = Vec::new();
    if study == "time" || study == "all" {
        for loading in [2.0, 5.0, 10.0, 20.0, 30.0, 50.0, 100.0, 200.0] {
            runs.push((10.0, loading));
        }
    }
    if study == "length" || study == "all" {
        for loading in [5.0, 10.0] {
            for length in [5.0, 7.5, 10.0, 15.0, 20.0] {
                runs.push((length, loading));
            }
        }
    }
    for (length, loading) in runs {
        let t0 = Instant::now();
        let j = jump(length, (length.round() as usize, 2), loading * 1e-3, 0.06);
        let wall = t0.elapsed().as_secs_f64();
        println!(
            "{length},{loading},{},{},{:.4},{:.4},{:.2},{},{:.2},{:.3},{:.2},{}",
            j.lifted_at.is_some(),
            j.lifted_at
                .map_or(String::new(), |t| format!("{:.2}", t * 1e3)),
            j.clearance,
            j.rise,
            j.end * 1e3,
            j.steps,
            wall,
            wall * 1e3 / j.steps as f64,
            j.iterations as f64 / j.steps as f64,
            j.failed.as_deref().unwrap_or(""),
        );
    }
}
