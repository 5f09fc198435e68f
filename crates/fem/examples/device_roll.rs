//! The rolling band (docs/results-dynamics.md): a closed band lying on the floor, its director
//! circumferential, is lit from the upper left (the light travels toward +x and down at 45°)
//! on the sector θ about the light; the lit outer face contracts around the band, the lit
//! sector flattens and the band rolls away from the light. Each run prints one CSV line: the
//! sector θ, the intensity (a factor on ε∥), the displacement of the centre of mass along x
//! (positive: away from the light) at half the run and at its end, the angle the band turned
//! (positive: rolling toward +x) and R times it (the distance of rolling without slip), the
//! most cells lit at once, and the cost (steps, wall time, time and Newton iterations per
//! step).
//!
//! Run: `cargo run --release -p lce-fem --example device_roll -- [study]` with study `sector`
//! (θ from 30° to 180° at full light), `light` (intensity 0.05–0.5 at θ = 120°) or `all`
//! (default); 300 ms each. Units and band: `tests/device_support/mod.rs` (mm, N, MPa, s;
//! E = 1 MPa, ρ = 1000 kg/m³, h = 0.5 mm, ε∥ = −0.1; `RollBand::default()`: R = 5 mm, 2 mm
//! wide, 36 × 1 cells, μ = 0.5, light ramped up over 20 ms, τ = 10 ms, steps of 1 ms).

#[path = "../tests/device_support/mod.rs"]
mod device_support;

use std::time::Instant;

use device_support::{roll, RollBand};

fn main() {
    let study = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    println!("sector_deg,intensity,distance_half_mm,distance_mm,rotation_rad,rolled_mm,lit_cells,steps,wall_s,ms_per_step,newton_per_step");
    let mut runs: Vec<(f64, f64)> = Vec::new();
    if study == "sector" || study == "all" {
        for sector in [30.0, 60.0, 90.0, 120.0, 150.0, 180.0] {
            runs.push((sector, 1.0));
        }
    }
    if study == "light" || study == "all" {
        for intensity in [0.05, 0.1, 0.25, 0.5] {
            runs.push((120.0, intensity));
        }
    }
    let (duration, sample) = (0.3, 0.02);
    for (sector, intensity) in runs {
        let band = RollBand {
            sector_deg: sector,
            intensity,
            ..RollBand::default()
        };
        let t0 = Instant::now();
        let r = roll(&band, duration, sample);
        let wall = t0.elapsed().as_secs_f64();
        let n = r.positions.len() - 1;
        println!(
            "{sector},{intensity},{:.5},{:.5},{:.5},{:.5},{},{},{wall:.2},{:.3},{:.2}",
            r.positions[n / 2] - r.positions[0],
            r.positions[n] - r.positions[0],
            r.rotation,
            band.radius * r.rotation,
            r.lit_cells,
            r.steps,
            wall * 1e3 / r.steps as f64,
            r.iterations as f64 / r.steps as f64,
        );
    }
}
