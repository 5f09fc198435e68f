//! What the pictures share in look: the font, the colour map of illumination levels (0 dark
//! to 1 lit) and the plot colours, and the number formats of tick labels and scale bars
//! (lengths in the design's units).

use plotters::style::RGBColor;

pub(crate) const FONT: &str = "sans-serif";

/// Marker colours of the 2D plots: blue for wanted positions, red for reached (computed)
/// ones, green for refined ones.
pub(crate) const MARK_BLUE: RGBColor = RGBColor(40, 80, 200);
pub(crate) const MARK_RED: RGBColor = RGBColor(200, 40, 40);
pub(crate) const MARK_GREEN: RGBColor = RGBColor(20, 150, 60);

/// Perceptually ordered map from dark blue-violet (0) through teal to yellow (1).
pub fn colour_map(t: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 6] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.2, [65.0, 68.0, 135.0]),
        (0.4, [42.0, 120.0, 142.0]),
        (0.6, [34.0, 168.0, 132.0]),
        (0.8, [122.0, 209.0, 81.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    for w in STOPS.windows(2) {
        let (t0, c0) = w[0];
        let (t1, c1) = w[1];
        if t <= t1 {
            let s = (t - t0) / (t1 - t0);
            let c = |k: usize| (c0[k] + s * (c1[k] - c0[k])).round() as u8;
            return RGBColor(c(0), c(1), c(2));
        }
    }
    RGBColor(253, 231, 37)
}

/// `c` with every channel scaled by `s` (shading), rounded and clamped to 0..=255.
pub(crate) fn scale_colour(c: RGBColor, s: f64) -> RGBColor {
    let f = |v: u8| ((v as f64) * s).round().clamp(0.0, 255.0) as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

/// A tick label: at most four decimals without trailing zeros, scientific notation outside
/// [1e-3, 1e5) in magnitude; zero (and anything not finite) as "0".
pub(crate) fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

/// A "nice" length near `target` (1, 2 or 5 times a power of ten).
pub(crate) fn nice_length(target: f64) -> f64 {
    if target <= 0.0 || !target.is_finite() {
        return 1.0;
    }
    let p = 10f64.powf(target.log10().floor());
    let m = target / p;
    let n = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    n * p
}
