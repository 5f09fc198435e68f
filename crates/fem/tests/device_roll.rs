//! The rolling band's findings (docs/results-dynamics.md): a closed band R = 5 mm, 2 mm wide,
//! 0.5 mm thick, its director circumferential, rests on the floor (μ = 0.5) and is lit from the
//! upper left (the light travels toward +x and down at 45°) on the sector θ = 120° about the
//! light; the lit outer face contracts around the band, the lit sector flattens, the centre of
//! mass moves away from the light past the contact and the band rolls away from the light,
//! ever faster: the lit sector stays where the light is while the band turns under it.
//! - With the full light (ε∥ = −0.1) the centre of mass moves toward +x, away from the light,
//!   by more than 1 mm in 160 ms (full run: 1.79 mm; 9.5 mm in 300 ms), and the band rolls
//!   rather than slides: its centre moves by R times the angle it turned within 10 % of the
//!   distance (observed: 6 %, the 0.1 mm by which the flattening itself moves the centre of
//!   mass included; 0.6 % over 300 ms). The sector lights 36 θ/360 = 12 of the 36 cells, to
//!   one cell either side of each edge (observed: 13).
//! - With a tenth of the light the band moves less than a fifth as far in the same time
//!   (observed: 0.23 mm, an eighth): the flattening, and with it the offset of the centre of
//!   mass that drives the rolling, is ten times smaller.
//!
//! Reduced model: the band of `RollBand::default()` (36 × 1 cells, steps of 1 ms), followed to
//! 160 ms. Units: mm, N, MPa, s (`device_support`).

mod device_support;

use device_support::{roll, RollBand, TOLERANCE};

#[test]
fn the_band_rolls_away_from_the_light_and_much_less_with_too_little_light() {
    let band = RollBand::default();
    let lit = roll(&band, 0.16, 0.02);
    let distance = lit.positions.last().unwrap() - lit.positions[0];
    println!("full light: {lit:?}, distance {distance:.4} mm");
    assert!(distance > 1.0, "{distance}");
    let rolled = band.radius * lit.rotation;
    assert!(
        (distance - rolled).abs() < 0.1 * distance,
        "{distance} against R φ = {rolled}"
    );
    let sector_cells = band.sector_deg / 360.0 * band.cells.0 as f64;
    assert!(
        (lit.lit_cells as f64 - sector_cells).abs() <= 2.0,
        "{} lit against {sector_cells}",
        lit.lit_cells
    );
    assert!(lit.min_gap >= -TOLERANCE, "{}", lit.min_gap);
    let dim = roll(
        &RollBand {
            intensity: 0.1,
            ..band
        },
        0.16,
        0.02,
    );
    let dim_distance = dim.positions.last().unwrap() - dim.positions[0];
    println!("a tenth of the light: {dim:?}, distance {dim_distance:.4} mm");
    assert!(
        dim_distance.abs() < 0.2 * distance,
        "{dim_distance} against {distance}"
    );
    assert!(dim.min_gap >= -TOLERANCE, "{}", dim.min_gap);
}
