//! The optimisation history: one panel per column of history.csv (objective, constraint,
//! change, ...) against the iteration, stacked; a column spanning more than a decade of
//! positive values on a log scale.

use std::path::Path;

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::chart::{canvas, extent};
use crate::file::{input_err, write_image, Fail};
use crate::style::{tick_label, FONT};
use crate::RenderError;

/// Optimisation history: one panel per column against the iteration, stacked. A column
/// named `iteration` (if present) gives the x values; otherwise iterations count from 1. A
/// column whose values are all positive and span more than a decade is drawn on a log
/// scale (the objective, typically). Non-finite values are skipped.
pub fn history_png(path: &Path, columns: &[(&str, &[f64])]) -> Result<(), RenderError> {
    let x_col = columns
        .iter()
        .find(|(n, _)| *n == "iteration")
        .map(|(_, v)| *v);
    let panels: Vec<(&str, &[f64])> = columns
        .iter()
        .filter(|(n, _)| *n != "iteration")
        .map(|(n, v)| (*n, *v))
        .collect();
    if panels.is_empty() {
        return Err(input_err(path, "no columns to plot"));
    }
    let n = panels.iter().map(|(_, v)| v.len()).max().unwrap_or(0);
    if let Some((name, v)) = panels.iter().find(|(_, v)| v.len() != n) {
        return Err(input_err(
            path,
            format!("column '{name}' has {} values, others {n}", v.len()),
        ));
    }
    if let Some(x) = x_col {
        if x.len() != n {
            return Err(input_err(
                path,
                format!("column 'iteration' has {} values, others {n}", x.len()),
            ));
        }
    }
    let xs: Vec<f64> = match x_col {
        Some(x) => x.to_vec(),
        None => (1..=n).map(|i| i as f64).collect(),
    };
    let w = 900u32;
    let panel_h = 230u32;
    let h = panel_h * panels.len() as u32 + 10;
    write_image(path, |tmp| draw_history(tmp, &xs, &panels, (w, h)))
}

/// Colours of the history panels, in turn.
const PANEL_COLOURS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

/// Draws the stacked panels into `tmp`, all over one x range (that of the finite x values).
fn draw_history(
    tmp: &Path,
    xs: &[f64],
    panels: &[(&str, &[f64])],
    size: (u32, u32),
) -> Result<(), Fail> {
    let root = canvas(tmp, size)?;
    let areas = root.margin(5, 5, 5, 5).split_evenly((panels.len(), 1));
    let (xa, xb) = match extent(xs.iter().copied().filter(|v| v.is_finite())) {
        (a, b) if b > a => (a, b),
        (a, _) if a.is_finite() => (a - 0.5, a + 0.5),
        _ => (0.0, 1.0),
    };
    for (k, ((name, ys), area)) in panels.iter().zip(areas.iter()).enumerate() {
        let colour = PANEL_COLOURS[k % PANEL_COLOURS.len()];
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .zip(ys.iter())
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| (*x, *y))
            .collect();
        let is_last = k + 1 == panels.len();
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(8)
            .caption(*name, (FONT, 18))
            .x_label_area_size(if is_last { 40 } else { 25 })
            .y_label_area_size(80);
        if pts.is_empty() {
            let mut chart = builder.build_cartesian_2d(xa..xb, 0.0..1.0)?;
            chart.configure_mesh().disable_mesh().draw()?;
            chart.draw_series(std::iter::once(Text::new(
                "no data",
                ((xa + xb) / 2.0, 0.5),
                (FONT, 16).into_font(),
            )))?;
            continue;
        }
        let (ymin, ymax) = extent(pts.iter().map(|p| p.1));
        let x_desc = if is_last { "iteration" } else { "" };
        if ymin > 0.0 && ymax / ymin > 10.0 {
            let lo = 10f64.powf(ymin.log10().floor());
            let hi = 10f64.powf(ymax.log10().ceil());
            let chart = builder.build_cartesian_2d(xa..xb, (lo..hi).log_scale())?;
            draw_panel(chart, x_desc, &|v| format!("{v:.0e}"), &pts, colour)?;
        } else {
            let pad = if ymax > ymin {
                0.08 * (ymax - ymin)
            } else {
                0.5 * ymin.abs().max(1e-12)
            };
            let chart = builder.build_cartesian_2d(xa..xb, (ymin - pad)..(ymax + pad))?;
            draw_panel(chart, x_desc, &|v| tick_label(*v), &pts, colour)?;
        }
    }
    root.present()?;
    Ok(())
}

/// One panel's grid, tick labels (`y_label` formats the vertical ones) and curve, with a dot
/// at each point when there are at most 60; on a linear or a log vertical axis `Y`.
fn draw_panel<Y>(
    mut chart: ChartContext<'_, BitMapBackend<'_>, Cartesian2d<RangedCoordf64, Y>>,
    x_desc: &str,
    y_label: &dyn Fn(&f64) -> String,
    pts: &[(f64, f64)],
    colour: RGBColor,
) -> Result<(), Fail>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .light_line_style(BLACK.mix(0.05))
        .bold_line_style(BLACK.mix(0.12))
        .x_desc(x_desc)
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(y_label)
        .label_style((FONT, 14))
        .draw()?;
    chart.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?;
    if pts.len() <= 60 {
        chart.draw_series(pts.iter().map(|p| Circle::new(*p, 2, colour.filled())))?;
    }
    Ok(())
}
