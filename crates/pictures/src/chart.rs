//! The frame the 2D plots share (probe path, inverse-design curve and lookup): a white
//! canvas, a captioned x–y chart with its axes named, a legend box; and the extents of the
//! data they draw (in the data's units, design lengths for positions).

use std::ops::Range;
use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::file::Fail;
use crate::style::FONT;

/// A drawing area of a bitmap image.
pub(crate) type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;

/// A chart with linear axes on a bitmap image.
pub(crate) type Chart2d<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The whole image file `tmp` of `size` pixels, filled white.
pub(crate) fn canvas(tmp: &Path, size: (u32, u32)) -> Result<Area<'_>, Fail> {
    let root = BitMapBackend::new(tmp, size).into_drawing_area();
    root.fill(&WHITE)?;
    Ok(root)
}

/// The frame of an x–y chart: its caption, the room for the tick labels below and to the
/// left (pixels), the axis names, and their font size (`None`: the tick labels' font).
pub(crate) struct Axes<'t> {
    pub caption: &'t str,
    pub caption_size: i32,
    pub x_label_area: i32,
    pub y_label_area: i32,
    pub x_desc: &'t str,
    pub y_desc: &'t str,
    pub desc_size: Option<i32>,
}

/// An x–y chart on `area` over `x` × `y` with a 20-pixel margin, its axes, grid and names
/// drawn.
pub(crate) fn xy_chart<'a, 'b>(
    area: &'a Area<'b>,
    axes: &Axes,
    x: Range<f64>,
    y: Range<f64>,
) -> Result<Chart2d<'a, 'b>, Fail> {
    let mut chart = ChartBuilder::on(area)
        .caption(axes.caption, (FONT, axes.caption_size))
        .margin(20)
        .x_label_area_size(axes.x_label_area)
        .y_label_area_size(axes.y_label_area)
        .build_cartesian_2d(x, y)?;
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(axes.x_desc).y_desc(axes.y_desc);
    if let Some(size) = axes.desc_size {
        mesh.axis_desc_style((FONT, size));
    }
    mesh.draw()?;
    Ok(chart)
}

/// The legend of the labelled series at `position`, on a translucent white box with a black
/// border.
pub(crate) fn legend<'a, 'b: 'a>(
    chart: &mut Chart2d<'a, 'b>,
    position: SeriesLabelPosition,
) -> Result<(), Fail> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The smallest and the largest of `values` ((∞, −∞) when there are none).
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// The lower and upper corners of the axis-aligned box around `points` (∞ and −∞ when there
/// are none).
pub(crate) fn bounding_box<const N: usize>(
    points: impl IntoIterator<Item = [f64; N]>,
) -> ([f64; N], [f64; N]) {
    let mut lo = [f64::INFINITY; N];
    let mut hi = [f64::NEG_INFINITY; N];
    for p in points {
        for k in 0..N {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// The x and y ranges of a plot of `points`: their box widened on every side by a tenth of
/// its larger side (at least 1e-9, so that a single point gets a box too).
pub(crate) fn padded_ranges(
    points: impl IntoIterator<Item = [f64; 2]>,
) -> (Range<f64>, Range<f64>) {
    let (lo, hi) = bounding_box(points);
    let pad = 0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    ((lo[0] - pad)..(hi[0] + pad), (lo[1] - pad)..(hi[1] + pad))
}
