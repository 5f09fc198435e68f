//! The crawling film (docs/results-dynamics.md): a film lying on the floor, its director across
//! it, is lit over its whole top face in cycles: the lit face contracts across the film and
//! expands along it, so the film arches away from the light and its two ends, the feet, slide
//! together; the light falls 8× faster than it rose, and the arch flattens fast. The feet meet
//! the floor with different friction: the front foot (node set `tip`) with μ, the rear one
//! (`tail`) with μ/4. Each run prints one CSV line: the bending strength (a factor on ε∥), μ of
//! the tip and of the tail, the net displacement of the centre of mass along the film per cycle
//! (the mean over the cycles, and that of the last cycle), the frictional work per cycle, the
//! slip distance of the tip and the tail per cycle, and the cost (steps, wall time, time and
//! Newton iterations per step).
//!
//! Run: `cargo run --release -p lce-fem --example device_crawl -- [study]` with study
//! `friction` (μ from 0 to 1 at full bending), `bending` (strength 0.1–1 at μ = 0.8) or `all`
//! (default). Units and film: `tests/device_support/mod.rs` (mm, N, MPa, s; E = 1 MPa,
//! ρ = 1000 kg/m³, h = 0.5 mm, ε∥ = −0.1 across, ε⊥ = +0.05 along); the film is 20 × 2 mm on
//! 20 × 2 cells; the cycle: loading 80 ms, hold 10 ms, unloading 10 ms, period 140 ms; three
//! cycles.

#[path = "../tests/device_support/mod.rs"]
mod device_support;

use std::time::Instant;

use device_support::{crawl, CrawlCycle};

fn main() {
    let study = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    println!("strength,mu_tip,mu_tail,net_per_cycle_mm,last_cycle_mm,frictional_work_per_cycle_nmm,tip_slip_per_cycle_mm,tail_slip_per_cycle_mm,steps,wall_s,ms_per_step,newton_per_step");
    let mut runs: Vec<(f64, f64)> = Vec::new();
    if study == "friction" || study == "all" {
        for mu in [0.0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0] {
            runs.push((1.0, mu));
        }
    }
    if study == "bending" || study == "all" {
        for strength in [0.1, 0.25, 0.5, 0.75] {
            runs.push((strength, 0.8));
        }
    }
    let cycle = CrawlCycle::default();
    for (strength, mu) in runs {
        let t0 = Instant::now();
        let c = crawl(strength, (mu, 0.25 * mu), &cycle, 3);
        let wall = t0.elapsed().as_secs_f64();
        let cycles = c.positions.len() - 1;
        let net = (c.positions[cycles] - c.positions[0]) / cycles as f64;
        let last = c.positions[cycles] - c.positions[cycles - 1];
        println!(
            "{strength},{mu},{},{net:.5e},{last:.5e},{:.5e},{:.5e},{:.5e},{},{wall:.2},{:.3},{:.2}",
            0.25 * mu,
            c.frictional_work / cycles as f64,
            c.slip.0 / cycles as f64,
            c.slip.1 / cycles as f64,
            c.steps,
            wall * 1e3 / c.steps as f64,
            c.iterations as f64 / c.steps as f64,
        );
    }
}
