//! The fitted inverse-design curve: the pattern centre (design length units) of each swept
//! design against its target ratio, and the least-squares polynomial through them.

use std::path::Path;

use plotters::prelude::*;

use crate::chart::{canvas, extent, xy_chart, Axes};
use crate::file::{input_err, write_image};
use crate::style::MARK_RED;
use crate::RenderError;

/// Fitted inverse-design curve: the swept points (pattern centre against target ratio) as
/// red dots and the least-squares polynomial c(r) (coefficients highest degree first) as a
/// blue line over the swept ratios and 5 % beyond, like thesis Fig. 2.9; the caption gives
/// c(r) and its R².
pub fn curve_png(
    path: &Path,
    x: &[f64],
    y: &[f64],
    coefficients: &[f64],
    r2: f64,
    size: (u32, u32),
) -> Result<(), RenderError> {
    if x.is_empty() || x.len() != y.len() || x.iter().chain(y).any(|v| !v.is_finite()) {
        return Err(input_err(path, "points must be finite and as many x as y"));
    }
    let poly = |t: f64| coefficients.iter().fold(0.0, |acc, c| acc * t + c);
    let (x0, x1) = extent(x.iter().copied());
    let pad_x = 0.05 * (x1 - x0).max(1e-9);
    let samples: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let t = x0 - pad_x + (x1 - x0 + 2.0 * pad_x) * i as f64 / 200.0;
            (t, poly(t))
        })
        .collect();
    let (y0, y1) = extent(y.iter().copied().chain(samples.iter().map(|s| s.1)));
    let pad_y = 0.1 * (y1 - y0).max(1e-9);
    let terms: Vec<String> = coefficients
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let p = coefficients.len() - 1 - k;
            match p {
                0 => format!("{c:+.3}"),
                1 => format!("{c:+.3} r"),
                _ => format!("{c:+.3} r^{p}"),
            }
        })
        .collect();
    let caption = format!("c(r) = {}   (R² = {r2:.4})", terms.join(" "));
    let axes = Axes {
        caption: &caption,
        caption_size: 22,
        x_label_area: 45,
        y_label_area: 70,
        x_desc: "target ratio r",
        y_desc: "pattern centre x",
        desc_size: None,
    };
    write_image(path, |tmp| {
        let root = canvas(tmp, size)?;
        let mut chart = xy_chart(
            &root,
            &axes,
            (x0 - pad_x)..(x1 + pad_x),
            (y0 - pad_y)..(y1 + pad_y),
        )?;
        chart.draw_series(LineSeries::new(
            samples.iter().copied(),
            BLUE.stroke_width(2),
        ))?;
        chart.draw_series(
            x.iter()
                .zip(y)
                .map(|(a, b)| Circle::new((*a, *b), 6, MARK_RED.filled())),
        )?;
        root.present()?;
        Ok(())
    })
}
