//! Tip displacement: the optimised pattern against the best single lit band of the same
//! area, found by an exhaustive scan of band positions (small mesh).
//!
//! With the tip angle θ(s) non-decreasing along the strip (light only bends one way) and the
//! lift ∫ sin θ ds, the best pattern bends as early as possible up to θ = π/2 and then stays
//! straight. At ε∥ = −0.1 the lit length 12 bends the strip by about 0.6 rad, so the root
//! band is optimal and the optimiser must tie it; at ε∥ = −0.3 it would over-bend (about
//! 1.7 rad), so the optimum lights less than allowed and must beat every band of area S.

mod common;
use common::{result, run_ok, s, Design, Scratch};

/// The 30 × 4 strip on 30 × 2 cells, contracting by `strain` where lit, with the problem of
/// lifting its free end with at most 0.4 of it lit; the illumination still to be given.
fn design(strain: f64) -> Design {
    Design::cantilever("tipsmall", [30.0, 4.0], [30, 2], strain)
        .tip_displacement("x_max", [0.0, 0.0, 1.0])
        .area_limit(0.4)
        .filter(1.2)
        .projection(0.5, 32.0)
        .mma(150, 1e-5, 0.2)
}

/// (best band lift, optimised lift, optimised fraction)
fn scan_and_optimise(strain: f64) -> (f64, f64, f64) {
    let dir = Scratch::new(&strain.to_string());
    // the mean z displacement of the x_max edge is the probe's z displacement here (the
    // edge stays straight across the width by symmetry): use the tip probe
    let mut best = f64::NEG_INFINITY;
    let mut best_a = 0.0;
    for a in 0..=18 {
        let a = a as f64;
        let band = design(strain).lit_rects(&[[a, 0.0, a + 12.0, 4.0]]);
        let f = dir.design(&format!("band{a}.json"), &band);
        let out = dir.join(format!("b{a}"));
        run_ok(&["simulate", s(&f), "--out", s(&out)]);
        let r = result(&out);
        assert!((r["illuminated_fraction"].as_f64().unwrap() - 0.4).abs() < 1e-9);
        let w = r["probes"]["tip"]["displacement"][2].as_f64().unwrap();
        if w > best {
            best = w;
            best_a = a;
        }
    }
    let f = dir.design("opt.json", &design(strain).optimised());
    let out = dir.join("opt");
    run_ok(&["optimise", s(&f), "--out", s(&out)]);
    let r = result(&out);
    let w = r["probes"]["tip"]["displacement"][2].as_f64().unwrap();
    let frac = r["illuminated_fraction"].as_f64().unwrap();
    eprintln!(
        "strain {strain}: best band [{best_a}, {}]: w = {best:.5}; optimised: w = {w:.5}, fraction {frac:.5}",
        best_a + 12.0
    );
    assert!(frac <= 0.4 + 1e-3, "fraction {frac}");
    (best, w, frac)
}

#[test]
fn optimised_pattern_ties_the_root_band_when_it_is_optimal() {
    let (best, w, _) = scan_and_optimise(-0.1);
    assert!(w >= best * (1.0 - 1e-3), "optimised {w} < best band {best}");
}

#[test]
fn optimised_pattern_beats_every_single_band_when_a_band_over_bends() {
    let (best, w, frac) = scan_and_optimise(-0.3);
    // at least 0.5 % higher, with less than the allowed area lit
    assert!(
        w >= best * (1.0 + 5e-3),
        "optimised {w} does not beat best band {best}"
    );
    assert!(
        frac < 0.4 - 0.01,
        "the optimum should light less than allowed: {frac}"
    );
}
