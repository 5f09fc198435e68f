//! Figures, drawn with plotters' bitmap backend and written atomically:
//! - [`deformed_png`]: an oblique 3D view of the deformed mid-surface coloured by
//!   illumination, with the undeformed outline, on an equal-aspect (cube) box;
//! - [`pattern_png`]: the illumination pattern, lit white and dark black, element-exact, with
//!   the domain outline and a scale bar (at a given size or at a physical scale);
//! - [`history_png`]: optimisation history, one panel per column.

use std::path::Path;

use plotters::coord::ranged3d::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The data cannot be drawn (lengths disagree, an index is out of range, ...).
    #[error("{path}: {msg}")]
    Input { path: String, msg: String },
    /// Drawing or writing the image failed.
    #[error("{path}: cannot draw the image: {msg}")]
    Draw { path: String, msg: String },
}

/// Internal failure while drawing into the temporary file.
struct Fail(String);

impl From<std::io::Error> for Fail {
    fn from(e: std::io::Error) -> Self {
        Fail(e.to_string())
    }
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for Fail {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Fail(e.to_string())
    }
}

fn input_err(path: &Path, msg: impl Into<String>) -> RenderError {
    RenderError::Input {
        path: path.display().to_string(),
        msg: msg.into(),
    }
}

/// Runs `draw` on a temporary PNG next to `path`, then renames it into place.
fn write_png(path: &Path, draw: impl FnOnce(&Path) -> Result<(), Fail>) -> Result<(), RenderError> {
    crate::file::write_atomic_with(path, draw).map_err(|Fail(msg)| RenderError::Draw {
        path: path.display().to_string(),
        msg,
    })
}

const FONT: &str = "sans-serif";

// ---------------------------------------------------------------------------------------------
// Colour map
// ---------------------------------------------------------------------------------------------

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

fn scale_colour(c: RGBColor, s: f64) -> RGBColor {
    let f = |v: u8| ((v as f64) * s).round().clamp(0.0, 255.0) as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

// ---------------------------------------------------------------------------------------------
// Number formatting for labels
// ---------------------------------------------------------------------------------------------

fn tick_label(v: f64) -> String {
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
fn nice_length(target: f64) -> f64 {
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

// ---------------------------------------------------------------------------------------------
// Deformed shape
// ---------------------------------------------------------------------------------------------

/// The 3D view of the deformed shell: each triangle filled with the colour map of its
/// `level` (in [0, 1]; lightly shaded by its orientation), thin element edges, the deformed
/// boundary in black and the undeformed boundary (`outline`: node pairs) in grey, on an
/// equal-aspect box spanning both shapes, with a colour bar "illumination".
#[allow(clippy::too_many_arguments)]
pub fn deformed_png(
    path: &Path,
    title: &str,
    deformed: &[[f64; 3]],
    reference: &[[f64; 3]],
    triangles: &[[usize; 3]],
    level: &[f64],
    outline: &[[usize; 2]],
    size: (u32, u32),
) -> Result<(), RenderError> {
    let cells: Vec<Vec<usize>> = triangles.iter().map(|t| t.to_vec()).collect();
    deformed_cells_png(
        path, title, deformed, reference, &cells, level, outline, size,
    )
}

/// As [`deformed_png`] for cells with any number of nodes (triangles, quadrilaterals), so
/// that quads are drawn without their diagonals.
#[allow(clippy::too_many_arguments)]
pub fn deformed_cells_png(
    path: &Path,
    title: &str,
    deformed: &[[f64; 3]],
    reference: &[[f64; 3]],
    cells: &[Vec<usize>],
    level: &[f64],
    outline: &[[usize; 2]],
    size: (u32, u32),
) -> Result<(), RenderError> {
    validate_shape(path, deformed, reference, cells, level, outline)?;
    if size.0 < 200 || size.1 < 150 {
        return Err(input_err(
            path,
            format!("image size {size:?} too small (at least 200 x 150)"),
        ));
    }
    write_png(path, |tmp| {
        draw_deformed(tmp, title, deformed, reference, cells, level, outline, size)
    })
}

/// The checks every deformed-shape picture makes of its data.
fn validate_shape(
    path: &Path,
    deformed: &[[f64; 3]],
    reference: &[[f64; 3]],
    cells: &[Vec<usize>],
    level: &[f64],
    outline: &[[usize; 2]],
) -> Result<(), RenderError> {
    let n = deformed.len();
    if reference.len() != n {
        return Err(input_err(
            path,
            format!("{} deformed but {} reference points", n, reference.len()),
        ));
    }
    if level.len() != cells.len() {
        return Err(input_err(
            path,
            format!("{} levels for {} elements", level.len(), cells.len()),
        ));
    }
    for (e, c) in cells.iter().enumerate() {
        if c.len() < 3 || c.iter().any(|&i| i >= n) {
            return Err(input_err(
                path,
                format!("element {e} has bad nodes {c:?} ({n} points)"),
            ));
        }
    }
    if let Some(o) = outline.iter().find(|o| o[0] >= n || o[1] >= n) {
        return Err(input_err(
            path,
            format!("outline edge {o:?} refers to a missing point"),
        ));
    }
    if deformed
        .iter()
        .chain(reference)
        .flatten()
        .any(|v| !v.is_finite())
    {
        return Err(input_err(path, "a point coordinate is not finite"));
    }
    Ok(())
}

/// Projection of the view, in plotters' terms.
const YAW: f64 = 0.62;
const PITCH: f64 = 0.42;

type Chart3d<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>,
>;

#[allow(clippy::too_many_arguments)]
fn draw_deformed(
    tmp: &Path,
    title: &str,
    deformed: &[[f64; 3]],
    reference: &[[f64; 3]],
    cells: &[Vec<usize>],
    level: &[f64],
    outline: &[[usize; 2]],
    size: (u32, u32),
) -> Result<(), Fail> {
    let root = BitMapBackend::new(tmp, size).into_drawing_area();
    draw_deformed_frame(
        &root,
        title,
        deformed,
        reference,
        &[],
        cells,
        level,
        outline,
        size,
    )
}

/// One deformed-shape picture on `root` (a PNG or one GIF frame); `extra_bounds` widens the
/// cube (an animation keeps one cube for all its frames).
#[allow(clippy::too_many_arguments)]
fn draw_deformed_frame(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    title: &str,
    deformed: &[[f64; 3]],
    reference: &[[f64; 3]],
    extra_bounds: &[[f64; 3]],
    cells: &[Vec<usize>],
    level: &[f64],
    outline: &[[usize; 2]],
    size: (u32, u32),
) -> Result<(), Fail> {
    let (w, h) = size;
    let unit = (w.min(h) as f64 / 800.0).max(0.5); // text and line scale
    let px = |v: f64| (v * unit).round() as i32;
    let root = root.clone();
    root.fill(&WHITE)?;
    let title_style = TextStyle::from((FONT, px(26.0)).into_font()).color(&BLACK);
    let body = if title.is_empty() {
        root.clone()
    } else {
        root.titled(title, title_style)?
    };
    let cb_width = px(120.0).max(90) as u32;
    let (main, cbar) = body.split_horizontally(body.dim_in_pixel().0.saturating_sub(cb_width));

    // The cube: the union of both bounding boxes, centred, with equal sides.
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in deformed.iter().chain(reference).chain(extra_bounds) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if deformed.is_empty() {
        lo = [0.0; 3];
        hi = [1.0; 3];
    }
    let span = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let half = if span > 0.0 { 0.5 * span * 1.04 } else { 1.0 };
    let c = [
        (lo[0] + hi[0]) / 2.0,
        (lo[1] + hi[1]) / 2.0,
        (lo[2] + hi[2]) / 2.0,
    ];
    // plotters' vertical axis is its y: plot (x, z, -y) so the view is right-handed, z up.
    let xr = (c[0] - half)..(c[0] + half);
    let yr = (c[2] - half)..(c[2] + half);
    let zr = (-c[1] - half)..(-c[1] + half);
    let map = |p: &[f64; 3]| (p[0], p[2], -p[1]);

    let mut chart: Chart3d = ChartBuilder::on(&main)
        .margin(px(10.0))
        .build_cartesian_3d(xr.clone(), yr.clone(), zr.clone())?;
    chart.with_projection(|mut pb| {
        pb.yaw = YAW;
        pb.pitch = PITCH;
        pb.scale = 0.78;
        pb.into_matrix()
    });
    let fmt_x = |v: &f64| tick_label(*v);
    // (No label at the box corner where the x and y labels would collide.)
    let z_hide = zr.end - 0.06 * (zr.end - zr.start);
    let fmt_neg = move |v: &f64| {
        if *v > z_hide {
            String::new()
        } else {
            tick_label(-*v)
        }
    };
    chart
        .configure_axes()
        .light_grid_style(BLACK.mix(0.06))
        .bold_grid_style(BLACK.mix(0.15))
        .axis_panel_style(RGBColor(245, 246, 250).filled())
        .max_light_lines(1)
        .label_style((FONT, px(15.0)).into_font().color(&RGBColor(60, 60, 60)))
        .tick_size(px(5.0))
        .x_labels(5)
        .y_labels(5)
        .z_labels(5)
        .x_formatter(&fmt_x)
        .y_formatter(&fmt_x)
        .z_formatter(&fmt_neg)
        .draw()?;

    let coord = chart.as_coord_spec().clone();
    let depth = |p: &[f64; 3]| -> f64 {
        let (a, b, cz) = map(p);
        coord.projected_depth(&a, &b, &cz) as f64
    };
    // The direction toward the viewer in data space (depth grows away from the viewer).
    let d0 = depth(&c);
    let grad = [
        depth(&[c[0] + half, c[1], c[2]]) - d0,
        depth(&[c[0], c[1] + half, c[2]]) - d0,
        depth(&[c[0], c[1], c[2] + half]) - d0,
    ];
    let toward = normalise([-grad[0], -grad[1], -grad[2]]);
    let light = normalise([toward[0] + 0.2, toward[1] - 0.3, toward[2] + 0.9]);

    // Painter's algorithm over faces and outline segments.
    enum Item {
        Face(usize),
        Segment([f64; 3], [f64; 3], bool), // reference (grey) or deformed (black) boundary
    }
    let mut items: Vec<(f64, Item)> = Vec::with_capacity(cells.len() + 2 * outline.len());
    for (e, cell) in cells.iter().enumerate() {
        let mut cen = [0.0; 3];
        for &i in cell {
            for k in 0..3 {
                cen[k] += deformed[i][k] / cell.len() as f64;
            }
        }
        items.push((depth(&cen), Item::Face(e)));
    }
    for o in outline {
        let (a, b) = (reference[o[0]], reference[o[1]]);
        let mid = [
            (a[0] + b[0]) / 2.0,
            (a[1] + b[1]) / 2.0,
            (a[2] + b[2]) / 2.0,
        ];
        items.push((depth(&mid), Item::Segment(a, b, true)));
        let (a, b) = (deformed[o[0]], deformed[o[1]]);
        let mid = [
            (a[0] + b[0]) / 2.0,
            (a[1] + b[1]) / 2.0,
            (a[2] + b[2]) / 2.0,
        ];
        // A hair in front of the faces it bounds.
        items.push((depth(&mid) - 0.5, Item::Segment(a, b, false)));
    }
    // Far first.
    items.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));

    // Element edges only when elements are big enough on screen.
    let mut edge_px = 0.0;
    let mut edge_count = 0usize;
    for cell in cells.iter().take(2000) {
        let a = coord.translate(&map(&deformed[cell[0]]));
        let b = coord.translate(&map(&deformed[cell[1]]));
        edge_px += (((a.0 - b.0).pow(2) + (a.1 - b.1).pow(2)) as f64).sqrt();
        edge_count += 1;
    }
    let draw_edges = edge_count > 0 && edge_px / edge_count as f64 >= 6.0;

    let area = chart.plotting_area();
    let grey = RGBColor(150, 150, 150);
    for (_, item) in &items {
        match item {
            Item::Face(e) => {
                let cell = &cells[*e];
                let pts: Vec<(f64, f64, f64)> = cell.iter().map(|&i| map(&deformed[i])).collect();
                let nrm = face_normal(cell.iter().map(|&i| deformed[i]));
                let shade = 0.72 + 0.28 * dot(nrm, light).abs();
                let colour = scale_colour(colour_map(level[*e]), shade);
                area.draw(&Polygon::new(pts.clone(), colour.filled()))?;
                if draw_edges {
                    let mut ring = pts;
                    ring.push(ring[0]);
                    area.draw(&PathElement::new(
                        ring,
                        scale_colour(colour, 0.7).stroke_width(1),
                    ))?;
                }
            }
            Item::Segment(a, b, is_ref) => {
                let style = if *is_ref {
                    grey.stroke_width(px(2.0).max(1) as u32)
                } else {
                    BLACK.mix(0.85).stroke_width(px(1.6).max(1) as u32)
                };
                area.draw(&PathElement::new(vec![map(a), map(b)], style))?;
            }
        }
    }

    // Axis names next to the tick labels plotters drew.
    let axis_font = TextStyle::from((FONT, px(20.0)).into_font().style(FontStyle::Italic))
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let ranges = [xr, yr, zr];
    let centre2d = coord.translate(&(
        (ranges[0].start + ranges[0].end) / 2.0,
        (ranges[1].start + ranges[1].end) / 2.0,
        (ranges[2].start + ranges[2].end) / 2.0,
    ));
    for (idx, name) in [(0usize, "x"), (1, "z"), (2, "y")] {
        let (s, e) = axis_edge(&coord, &ranges, idx);
        let mid = [
            (s[0] + e[0]) / 2.0,
            (s[1] + e[1]) / 2.0,
            (s[2] + e[2]) / 2.0,
        ];
        let m = coord.translate(&(mid[0], mid[1], mid[2]));
        let (dx, dy) = ((m.0 - centre2d.0) as f64, (m.1 - centre2d.1) as f64);
        let len = dx.hypot(dy).max(1.0);
        let off = px(52.0) as f64;
        let pos = (m.0 + (dx / len * off) as i32, m.1 + (dy / len * off) as i32);
        root.draw(&Text::new(name.to_string(), pos, axis_font.clone()))?;
    }

    // Legend for the outlines, bottom left of the 3D view.
    let (mx, my) = main.get_base_pixel();
    let (_, mh) = main.dim_in_pixel();
    let ly = my + mh as i32 - px(18.0);
    let lx = mx + px(16.0);
    let legend_font = TextStyle::from((FONT, px(15.0)).into_font())
        .color(&RGBColor(50, 50, 50))
        .pos(Pos::new(HPos::Left, VPos::Center));
    root.draw(&PathElement::new(
        vec![(lx, ly), (lx + px(28.0), ly)],
        grey.stroke_width(px(2.0).max(1) as u32),
    ))?;
    root.draw(&Text::new(
        "undeformed",
        (lx + px(36.0), ly),
        legend_font.clone(),
    ))?;
    let lx2 = lx + px(140.0);
    root.draw(&PathElement::new(
        vec![(lx2, ly), (lx2 + px(28.0), ly)],
        BLACK.stroke_width(px(1.6).max(1) as u32),
    ))?;
    root.draw(&Text::new("deformed", (lx2 + px(36.0), ly), legend_font))?;

    draw_colour_bar(&cbar, unit)?;
    root.present()?;
    Ok(())
}

/// The box edge along plotters' axis `idx` on which plotters draws the tick labels (the same
/// rule as plotters' own axis drawing: on the back panels, the edge nearest to the viewer).
fn axis_edge(
    coord: &Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>,
    ranges: &[std::ops::Range<f64>; 3],
    idx: usize,
) -> ([f64; 3], [f64; 3]) {
    let lo = [ranges[0].start, ranges[1].start, ranges[2].start];
    let hi = [ranges[0].end, ranges[1].end, ranges[2].end];
    let d = |p: &[f64; 3]| coord.projected_depth(&p[0], &p[1], &p[2]);
    // The back panel perpendicular to each axis.
    let far: Vec<f64> = (0..3)
        .map(|i| {
            let mut c = lo;
            c[i] = hi[i];
            if d(&lo) >= d(&c) {
                lo[i]
            } else {
                hi[i]
            }
        })
        .collect();
    type Edge3 = ([f64; 3], [f64; 3]);
    let mut best: Option<((i32, i32), Edge3)> = None;
    for i in 0..3 {
        if i == idx {
            continue;
        }
        let j = 3 - i - idx;
        for v in [lo[j], hi[j]] {
            let mut s = lo;
            let mut e = hi;
            s[i] = far[i];
            e[i] = far[i];
            s[j] = v;
            e[j] = v;
            s[idx] = lo[idx];
            e[idx] = hi[idx];
            let key = (
                d(&s) + d(&e),
                coord.translate(&(s[0], s[1], s[2])).1 + coord.translate(&(e[0], e[1], e[2])).1,
            );
            if best.as_ref().is_none_or(|(k, _)| key < *k) {
                best = Some((key, (s, e)));
            }
        }
    }
    best.map(|(_, se)| se).unwrap_or((lo, hi))
}

fn draw_colour_bar(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    unit: f64,
) -> Result<(), Fail> {
    let px = |v: f64| (v * unit).round() as i32;
    let (w, h) = area.dim_in_pixel();
    let bar_h = (h as f64 * 0.55) as i32;
    let top = (h as i32 - bar_h) / 2;
    let left = px(14.0);
    let bar_w = px(22.0).max(8);
    let font = TextStyle::from((FONT, px(15.0)).into_font())
        .color(&RGBColor(40, 40, 40))
        .pos(Pos::new(HPos::Left, VPos::Center));
    let steps = bar_h.max(1);
    for k in 0..steps {
        let t = 1.0 - (k as f64 + 0.5) / steps as f64;
        area.draw(&Rectangle::new(
            [(left, top + k), (left + bar_w, top + k + 1)],
            colour_map(t).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(left, top), (left + bar_w, top + bar_h)],
        BLACK.mix(0.6).stroke_width(1),
    ))?;
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let y = top + ((1.0 - t) * bar_h as f64).round() as i32;
        area.draw(&PathElement::new(
            vec![(left + bar_w, y), (left + bar_w + px(5.0), y)],
            BLACK.stroke_width(1),
        ))?;
        area.draw(&Text::new(
            tick_label(t),
            (left + bar_w + px(8.0), y),
            font.clone(),
        ))?;
    }
    let title = TextStyle::from((FONT, px(17.0)).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    let cx = (left + bar_w / 2).min(w as i32 - 1);
    area.draw(&Text::new(
        "illumination",
        (cx + px(18.0), top - px(12.0)),
        title,
    ))?;
    Ok(())
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalise(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    if n > 0.0 {
        [a[0] / n, a[1] / n, a[2] / n]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// Unit normal of a (possibly non-planar) polygon by Newell's method.
fn face_normal(pts: impl Iterator<Item = [f64; 3]>) -> [f64; 3] {
    let p: Vec<[f64; 3]> = pts.collect();
    let mut n = [0.0; 3];
    for i in 0..p.len() {
        let a = p[i];
        let b = p[(i + 1) % p.len()];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    normalise(n)
}

// ---------------------------------------------------------------------------------------------
// Pattern
// ---------------------------------------------------------------------------------------------

/// How large to draw a pattern.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PatternScale {
    /// Fit the domain into an image of this size (pixels).
    Size(u32, u32),
    /// Exactly this many pixels per design unit (a printable mask: dpi / 25.4 for mm).
    PixelsPerUnit(f64),
}

/// A mesh's cells as polygons in the reference x–y plane, and their bounding box
/// [x0, y0, x1, y1]: what the element-exact pattern pictures draw.
pub fn plan_polygons(mesh: &lce_fem::mesh::Mesh) -> (Vec<Vec<[f64; 2]>>, [f64; 4]) {
    let polygons = mesh
        .cells
        .iter()
        .map(|cell| {
            cell.iter()
                .map(|&n| [mesh.nodes[n][0], mesh.nodes[n][1]])
                .collect()
        })
        .collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &mesh.nodes {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (polygons, [lo[0], lo[1], hi[0], hi[1]])
}

/// The illumination pattern in the xy plane: each element polygon (`polygons[e]`, its
/// corners in order) filled with grey level `level[e]` (1 white = lit, 0 black = dark),
/// pixel-exact (every pixel centre belongs to exactly one element; no seams), the outline of
/// the domain in grey, and a scale bar of `scale_bar_length` (0: a round length chosen
/// automatically) labelled with `units`. `bounds` = [x0, y0, x1, y1] of the drawn region.
pub fn pattern_png(
    path: &Path,
    polygons: &[Vec<[f64; 2]>],
    level: &[f64],
    bounds: [f64; 4],
    scale_bar_length: f64,
    units: &str,
    scale: PatternScale,
) -> Result<(), RenderError> {
    pattern_png_dpi(
        path,
        polygons,
        level,
        bounds,
        scale_bar_length,
        units,
        scale,
        None,
    )
}

/// As [`pattern_png`], and with `dpi` the print resolution recorded in the PNG (its pHYs
/// chunk, in pixels per metre), so that viewers and printers reproduce the intended size.
#[allow(clippy::too_many_arguments)]
pub fn pattern_png_dpi(
    path: &Path,
    polygons: &[Vec<[f64; 2]>],
    level: &[f64],
    bounds: [f64; 4],
    scale_bar_length: f64,
    units: &str,
    scale: PatternScale,
    dpi: Option<f64>,
) -> Result<(), RenderError> {
    validate_pattern(path, polygons, level, bounds, dpi)?;
    let [x0, y0, x1, y1] = bounds;
    let (lx, ly) = (x1 - x0, y1 - y0);
    // Layout: margin, domain, gap, scale bar and its label, margin.
    let (ppu, w, h, unit) = match scale {
        PatternScale::Size(w, h) => {
            if w < 100 || h < 80 {
                return Err(input_err(path, format!("image size {w} x {h} too small")));
            }
            let unit = pattern_unit(w as f64, h as f64);
            let m = 20.0 * unit;
            let bar = 60.0 * unit;
            let ppu = ((w as f64 - 2.0 * m) / lx).min((h as f64 - 2.0 * m - bar) / ly);
            if ppu <= 0.0 {
                return Err(input_err(path, format!("image size {w} x {h} too small")));
            }
            if w as f64 * h as f64 > MAX_PATTERN_PIXELS {
                return Err(input_err(
                    path,
                    format!("the image would be {w} x {h} pixels: choose a lower resolution"),
                ));
            }
            (ppu, w, h, unit)
        }
        PatternScale::PixelsPerUnit(ppu) => {
            if !(ppu.is_finite() && ppu > 0.0) {
                return Err(input_err(path, format!("bad scale {ppu} pixels per unit")));
            }
            let dw = (lx * ppu).ceil();
            let dh = (ly * ppu).ceil();
            let unit = pattern_unit(dw, dh);
            let m = (20.0 * unit).round();
            let bar = (60.0 * unit).round();
            let w = (dw + 2.0 * m).max(300.0);
            let h = dh + 2.0 * m + bar;
            if w * h > 400e6 {
                return Err(input_err(
                    path,
                    format!("the image would be {w} x {h} pixels: choose a lower resolution"),
                ));
            }
            (ppu, w as u32, h as u32, unit)
        }
    };
    write_png(path, |tmp| {
        let rgb = draw_pattern(
            polygons,
            level,
            bounds,
            ppu,
            unit,
            (w, h),
            scale_bar_length,
            units,
        )?;
        encode_png(tmp, (w, h), png::ColorType::Rgb, &rgb, dpi)
    })
}

/// The checks of every pattern picture: one level per polygon, a non-empty box, finite
/// corners, a sensible resolution.
fn validate_pattern(
    path: &Path,
    polygons: &[Vec<[f64; 2]>],
    level: &[f64],
    bounds: [f64; 4],
    dpi: Option<f64>,
) -> Result<(), RenderError> {
    if polygons.len() != level.len() {
        return Err(input_err(
            path,
            format!("{} levels for {} elements", level.len(), polygons.len()),
        ));
    }
    let [x0, y0, x1, y1] = bounds;
    if !(bounds.iter().all(|v| v.is_finite()) && x1 > x0 && y1 > y0) {
        return Err(input_err(
            path,
            format!("bad bounds {bounds:?}: need x0 < x1 and y0 < y1"),
        ));
    }
    if polygons
        .iter()
        .any(|p| p.len() < 3 || p.iter().flatten().any(|v| !v.is_finite()))
    {
        return Err(input_err(
            path,
            "an element polygon has fewer than 3 finite corners",
        ));
    }
    if let Some(d) = dpi {
        if !(d.is_finite() && d > 0.0) {
            return Err(input_err(path, format!("bad resolution {d} dpi")));
        }
    }
    Ok(())
}

/// The largest pattern image drawn (pixels): about 0.7 GB of working memory.
pub const MAX_PATTERN_PIXELS: f64 = 1e8;

/// Print width of a report-quality pattern image (mm): a page's text width.
pub const REPORT_WIDTH_MM: f64 = 160.0;
/// Largest print height of a report-quality pattern image (mm).
pub const REPORT_MAX_HEIGHT_MM: f64 = 220.0;

/// The pixel size of a report-quality pattern image at `dpi`: `REPORT_WIDTH_MM` wide when
/// printed at that resolution, round(dpi × 160 / 25.4) pixels, and as high as the layout of
/// [`pattern_png`] (margins, the domain at the full width, the scale bar) needs, at most
/// `REPORT_MAX_HEIGHT_MM` (a tall domain is then fitted to the height).
pub fn report_size(bounds: [f64; 4], dpi: f64) -> (u32, u32) {
    let w = (dpi * REPORT_WIDTH_MM / 25.4).round().max(100.0);
    let h_max = (dpi * REPORT_MAX_HEIGHT_MM / 25.4).round().max(80.0);
    let (lx, ly) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
    let aspect = if lx > 0.0 && ly.is_finite() {
        ly / lx
    } else {
        1.0
    };
    let mut h = h_max;
    for _ in 0..8 {
        let unit = pattern_unit(w, h);
        let (m, bar) = (20.0 * unit, 60.0 * unit);
        h = (2.0 * m + bar + (w - 2.0 * m) * aspect)
            .ceil()
            .clamp(80.0, h_max);
    }
    (w as u32, h as u32)
}

/// A printable mask of the pattern at physical scale: `ppu` pixels per design length unit
/// (dpi / 25.4 for millimetres), the image exactly the box `bounds` (round(length × ppu)
/// pixels each way, no margin, no outline, no scale bar), each pixel the grey level of the
/// element containing its centre (1 white = lit, 0 black = dark) and black outside the
/// shell (no light there), 8-bit greyscale, with `dpi` in its pHYs chunk. Returns the pixel
/// size.
pub fn mask_png(
    path: &Path,
    polygons: &[Vec<[f64; 2]>],
    level: &[f64],
    bounds: [f64; 4],
    ppu: f64,
    dpi: f64,
) -> Result<(u32, u32), RenderError> {
    validate_pattern(path, polygons, level, bounds, Some(dpi))?;
    if !(ppu.is_finite() && ppu > 0.0) {
        return Err(input_err(path, format!("bad scale {ppu} pixels per unit")));
    }
    let [x0, y0, x1, y1] = bounds;
    let w = ((x1 - x0) * ppu).round().max(1.0);
    let h = ((y1 - y0) * ppu).round().max(1.0);
    if w * h > MAX_PATTERN_PIXELS {
        return Err(input_err(
            path,
            format!("the mask would be {w} x {h} pixels: choose a lower resolution"),
        ));
    }
    let (w, h) = (w as u32, h as u32);
    let pix_polys: Vec<Vec<(f64, f64)>> = polygons
        .iter()
        .map(|poly| {
            poly.iter()
                .map(|p| ((p[0] - x0) * ppu, (y1 - p[1]) * ppu))
                .collect()
        })
        .collect();
    let grey: Vec<u8> = rasterise(&pix_polys, level, w, h)
        .into_iter()
        .map(|v| v.unwrap_or(0))
        .collect();
    write_png(path, |tmp| {
        encode_png(tmp, (w, h), png::ColorType::Grayscale, &grey, Some(dpi))
    })?;
    Ok((w, h))
}

/// Writes 8-bit pixels as a PNG; with `dpi`, a pHYs chunk of that resolution (pixels per
/// metre, the unit PNG knows).
fn encode_png(
    tmp: &Path,
    (w, h): (u32, u32),
    colour: png::ColorType,
    data: &[u8],
    dpi: Option<f64>,
) -> Result<(), Fail> {
    let file = std::fs::File::create(tmp)?;
    let mut out = std::io::BufWriter::new(file);
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(colour);
        enc.set_depth(png::BitDepth::Eight);
        if let Some(d) = dpi {
            let ppm = pixels_per_metre(d);
            enc.set_pixel_dims(Some(png::PixelDimensions {
                xppu: ppm,
                yppu: ppm,
                unit: png::Unit::Meter,
            }));
        }
        let mut writer = enc.write_header().map_err(|e| Fail(e.to_string()))?;
        writer
            .write_image_data(data)
            .map_err(|e| Fail(e.to_string()))?;
        writer.finish().map_err(|e| Fail(e.to_string()))?;
    }
    let file = out.into_inner().map_err(|e| Fail(e.to_string()))?;
    file.sync_all()?;
    Ok(())
}

/// A resolution in dots per inch as PNG's pixels per metre (254 dpi = 10 000 /m).
pub fn pixels_per_metre(dpi: f64) -> u32 {
    (dpi / 0.0254).round().clamp(1.0, u32::MAX as f64) as u32
}

/// Text and line scale of pattern images: proportional to the image size (a report image
/// looks the same printed at any dpi), within [0.8, 16].
fn pattern_unit(w: f64, h: f64) -> f64 {
    (w.max(h) / 1000.0).clamp(0.8, 16.0)
}

/// Draws the pattern picture and returns its RGB pixels (row by row from the top).
#[allow(clippy::too_many_arguments)]
fn draw_pattern(
    polygons: &[Vec<[f64; 2]>],
    level: &[f64],
    bounds: [f64; 4],
    ppu: f64,
    unit: f64,
    (w, h): (u32, u32),
    scale_bar_length: f64,
    units: &str,
) -> Result<Vec<u8>, Fail> {
    let [x0, y0, x1, y1] = bounds;
    let m = (20.0 * unit).round();
    let bar_space = (60.0 * unit).round();
    // Centre the domain in the space above the scale bar.
    let dw = (x1 - x0) * ppu;
    let dh = (y1 - y0) * ppu;
    let ox = ((w as f64 - dw) / 2.0).round();
    let oy = m
        + ((h as f64 - 2.0 * m - bar_space - dh) / 2.0)
            .max(0.0)
            .round();
    // pixel (column, row) of a world point, and back (pixel centres)
    let to_px = |x: f64, y: f64| (ox + (x - x0) * ppu, oy + (y1 - y) * ppu);

    // White background; each pixel centre in an element takes the element's grey level.
    let mut rgb = vec![255u8; 3 * (w as usize) * (h as usize)];
    let pix_polys: Vec<Vec<(f64, f64)>> = polygons
        .iter()
        .map(|poly| poly.iter().map(|p| to_px(p[0], p[1])).collect())
        .collect();
    let raster = rasterise(&pix_polys, level, w, h);
    for (i, v) in raster.iter().enumerate() {
        if let Some(g) = v {
            rgb[3 * i..3 * i + 3].fill(*g);
        }
    }

    // Outline: a grey band of pixels just outside the domain (the pattern's own pixels stay
    // untouched, which matters for a printed mask).
    let thickness = (1.5 * unit).round().max(1.0) as usize;
    let outline = outline_pixels(&raster, w as usize, h as usize, thickness);
    for (i, on) in outline.iter().enumerate() {
        if *on {
            rgb[3 * i..3 * i + 3].fill(128);
        }
    }
    drop(raster);
    drop(outline);

    let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();

    // Scale bar under the domain, left-aligned with it.
    let len = if scale_bar_length > 0.0 && scale_bar_length.is_finite() {
        scale_bar_length
    } else {
        nice_length((x1 - x0) / 5.0)
    };
    let bar_px = (len * ppu).round() as i32;
    let bx = ox as i32;
    let by = (oy + dh + bar_space * 0.35).round() as i32;
    let thick = (4.0 * unit).round().max(2.0) as i32;
    root.draw(&Rectangle::new(
        [(bx, by), (bx + bar_px, by + thick)],
        BLACK.filled(),
    ))?;
    for x in [bx, bx + bar_px] {
        root.draw(&Rectangle::new(
            [
                (x - thick / 4, by - thick),
                (x + thick - thick / 4, by + 2 * thick),
            ],
            BLACK.filled(),
        ))?;
    }
    let label = format!("{} {}", tick_label(len), units).trim().to_string();
    let font = TextStyle::from((FONT, (16.0 * unit).round() as i32).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    root.draw(&Text::new(
        label,
        (bx + bar_px + (10.0 * unit) as i32, by + thick / 2),
        font,
    ))?;
    root.present()?;
    drop(root);
    Ok(rgb)
}

/// Grey levels (0..=255) of the pixels whose centres lie in an element (None elsewhere);
/// `polys` in pixel coordinates. The crossing rule with half-open spans is consistent on
/// shared edges, so adjacent elements leave neither gaps nor overlaps.
fn outline_pixels(raster: &[Option<u8>], w: usize, h: usize, thickness: usize) -> Vec<bool> {
    let mut inside: Vec<bool> = raster.iter().map(|v| v.is_some()).collect();
    let mut out = vec![false; w * h];
    for _ in 0..thickness {
        let mut grow = Vec::new();
        for r in 0..h {
            for c in 0..w {
                if inside[r * w + c] {
                    continue;
                }
                let mut near = false;
                for dr in -1i64..=1 {
                    for dc in -1i64..=1 {
                        let (rr, cc) = (r as i64 + dr, c as i64 + dc);
                        if rr >= 0
                            && cc >= 0
                            && (rr as usize) < h
                            && (cc as usize) < w
                            && inside[rr as usize * w + cc as usize]
                        {
                            near = true;
                        }
                    }
                }
                if near {
                    grow.push(r * w + c);
                }
            }
        }
        for i in grow {
            inside[i] = true;
            out[i] = true;
        }
    }
    out
}

fn rasterise(polys: &[Vec<(f64, f64)>], level: &[f64], w: u32, h: u32) -> Vec<Option<u8>> {
    let mut raster: Vec<Option<u8>> = vec![None; (w as usize) * (h as usize)];
    for (e, pix) in polys.iter().enumerate() {
        let (mut cmin, mut cmax, mut rmin, mut rmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(c, r) in pix {
            cmin = cmin.min(c);
            cmax = cmax.max(c);
            rmin = rmin.min(r);
            rmax = rmax.max(r);
        }
        let c0 = (cmin - 0.5).ceil().max(0.0) as i64;
        let c1 = ((cmax - 0.5).floor() as i64).min(w as i64 - 1);
        let r0 = (rmin - 0.5).ceil().max(0.0) as i64;
        let r1 = ((rmax - 0.5).floor() as i64).min(h as i64 - 1);
        let grey = (level[e].clamp(0.0, 1.0) * 255.0).round() as u8;
        let mut xs: Vec<f64> = Vec::new();
        for r in r0..=r1 {
            let yc = r as f64 + 0.5;
            xs.clear();
            for i in 0..pix.len() {
                let (mut xa, mut ya) = pix[i];
                let (mut xb, mut yb) = pix[(i + 1) % pix.len()];
                if (ya > yc) != (yb > yc) {
                    // The same arithmetic whichever way round the edge is walked, so that
                    // the two elements sharing it agree exactly on the crossing.
                    if (ya, xa) > (yb, xb) {
                        std::mem::swap(&mut xa, &mut xb);
                        std::mem::swap(&mut ya, &mut yb);
                    }
                    xs.push(xa + (yc - ya) / (yb - ya) * (xb - xa));
                }
            }
            xs.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
            for pair in xs.chunks(2) {
                if pair.len() < 2 {
                    break;
                }
                // Pixel centres c + 0.5 in [pair[0], pair[1]).
                let ca = ((pair[0] - 0.5).ceil() as i64).max(c0);
                let cb = (((pair[1] - 0.5).ceil() as i64) - 1).min(c1);
                for c in ca..=cb {
                    raster[(r as usize) * (w as usize) + c as usize] = Some(grey);
                }
            }
        }
    }
    raster
}

// ---------------------------------------------------------------------------------------------
// History
// ---------------------------------------------------------------------------------------------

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
    write_png(path, |tmp| draw_history(tmp, &xs, &panels, (w, h)))
}

const PANEL_COLOURS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

fn draw_history(
    tmp: &Path,
    xs: &[f64],
    panels: &[(&str, &[f64])],
    size: (u32, u32),
) -> Result<(), Fail> {
    let root = BitMapBackend::new(tmp, size).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.margin(5, 5, 5, 5).split_evenly((panels.len(), 1));
    let finite_x: Vec<f64> = xs.iter().copied().filter(|v| v.is_finite()).collect();
    let (xa, xb) = if finite_x.is_empty() {
        (0.0, 1.0)
    } else {
        let a = finite_x.iter().copied().fold(f64::INFINITY, f64::min);
        let b = finite_x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if b > a {
            (a, b)
        } else {
            (a - 0.5, a + 0.5)
        }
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
        let ymin = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let ymax = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let log = ymin > 0.0 && ymax / ymin > 10.0;
        let x_desc = if is_last { "iteration" } else { "" };
        if log {
            let lo = 10f64.powf(ymin.log10().floor());
            let hi = 10f64.powf(ymax.log10().ceil());
            let mut chart = builder.build_cartesian_2d(xa..xb, (lo..hi).log_scale())?;
            chart
                .configure_mesh()
                .light_line_style(BLACK.mix(0.05))
                .bold_line_style(BLACK.mix(0.12))
                .x_desc(x_desc)
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .label_style((FONT, 14))
                .draw()?;
            chart.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?;
            if pts.len() <= 60 {
                chart.draw_series(pts.iter().map(|p| Circle::new(*p, 2, colour.filled())))?;
            }
        } else {
            let pad = if ymax > ymin {
                0.08 * (ymax - ymin)
            } else {
                0.5 * ymin.abs().max(1e-12)
            };
            let mut chart = builder.build_cartesian_2d(xa..xb, (ymin - pad)..(ymax + pad))?;
            chart
                .configure_mesh()
                .light_line_style(BLACK.mix(0.05))
                .bold_line_style(BLACK.mix(0.12))
                .x_desc(x_desc)
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .label_style((FONT, 14))
                .draw()?;
            chart.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?;
            if pts.len() <= 60 {
                chart.draw_series(pts.iter().map(|p| Circle::new(*p, 2, colour.filled())))?;
            }
        }
    }
    root.present()?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

/// One frame of an animation of deformed shapes.
pub struct ShapeFrame {
    pub title: String,
    pub deformed: Vec<[f64; 3]>,
    /// One level per cell.
    pub level: Vec<f64>,
}

/// An animated GIF of deformed shapes (e.g. the patterns of a path, in order), all frames in
/// one cube; `delay_ms` per frame.
pub fn deformed_gif(
    path: &Path,
    frames: &[ShapeFrame],
    reference: &[[f64; 3]],
    cells: &[Vec<usize>],
    outline: &[[usize; 2]],
    size: (u32, u32),
    delay_ms: u32,
) -> Result<(), RenderError> {
    if frames.is_empty() {
        return Err(input_err(path, "no frames"));
    }
    for f in frames {
        validate_shape(path, &f.deformed, reference, cells, &f.level, outline)?;
    }
    let all: Vec<[f64; 3]> = frames
        .iter()
        .flat_map(|f| f.deformed.iter().copied())
        .collect();
    crate::file::write_atomic_with(path, |tmp| -> Result<(), Fail> {
        let root = BitMapBackend::gif(tmp, size, delay_ms)
            .map_err(|e| Fail(e.to_string()))?
            .into_drawing_area();
        for f in frames {
            draw_deformed_frame(
                &root,
                &f.title,
                &f.deformed,
                reference,
                &all,
                cells,
                &f.level,
                outline,
                size,
            )?;
        }
        Ok(())
    })
    .map_err(|Fail(msg)| RenderError::Draw {
        path: path.display().to_string(),
        msg,
    })
}

/// Wanted versus reached probe path in the x–z plane (path objective): wanted targets as
/// crosses joined by a dashed-like thin line, reached positions as filled circles joined by
/// a line, both numbered in order.
pub fn path_png(
    path: &Path,
    wanted: &[[f64; 2]],
    reached: &[[f64; 2]],
    size: (u32, u32),
) -> Result<(), RenderError> {
    if wanted.is_empty() || wanted.len() != reached.len() {
        return Err(input_err(
            path,
            format!(
                "{} wanted and {} reached points",
                wanted.len(),
                reached.len()
            ),
        ));
    }
    if wanted
        .iter()
        .chain(reached)
        .flatten()
        .any(|v| !v.is_finite())
    {
        return Err(input_err(path, "a point coordinate is not finite"));
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in wanted.iter().chain(reached) {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let pad = 0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    write_png(path, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| Fail(e.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption("probe path: wanted (x) and reached (o)", ("sans-serif", 24))
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((lo[0] - pad)..(hi[0] + pad), (lo[1] - pad)..(hi[1] + pad))
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("x")
            .y_desc("z")
            .draw()
            .map_err(|e| Fail(e.to_string()))?;
        let blue = RGBColor(40, 80, 200);
        let red = RGBColor(200, 40, 40);
        chart
            .draw_series(LineSeries::new(
                wanted.iter().map(|p| (p[0], p[1])),
                blue.stroke_width(1),
            ))
            .map_err(|e| Fail(e.to_string()))?
            .label("wanted")
            .legend(move |(x, y)| Cross::new((x + 10, y), 5, blue.stroke_width(2)));
        chart
            .draw_series(
                wanted
                    .iter()
                    .map(|p| Cross::new((p[0], p[1]), 7, blue.stroke_width(2))),
            )
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(LineSeries::new(
                reached.iter().map(|p| (p[0], p[1])),
                red.stroke_width(2),
            ))
            .map_err(|e| Fail(e.to_string()))?
            .label("reached")
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, red.filled()));
        chart
            .draw_series(
                reached
                    .iter()
                    .map(|p| Circle::new((p[0], p[1]), 5, red.filled())),
            )
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(reached.iter().enumerate().map(|(k, p)| {
                Text::new(
                    format!("{}", k + 1),
                    (p[0], p[1]),
                    ("sans-serif", 16).into_font(),
                )
            }))
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| Fail(e.to_string()))?;
        root.present().map_err(|e| Fail(e.to_string()))?;
        Ok(())
    })
}

/// Fitted inverse-design curve: the swept points (pattern centre against target ratio) and
/// the least-squares polynomial (coefficients highest degree first), like thesis Fig. 2.9.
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
    let (x0, x1) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let pad_x = 0.05 * (x1 - x0).max(1e-9);
    let samples: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let t = x0 - pad_x + (x1 - x0 + 2.0 * pad_x) * i as f64 / 200.0;
            (t, poly(t))
        })
        .collect();
    let (y0, y1) = y
        .iter()
        .copied()
        .chain(samples.iter().map(|s| s.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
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
    write_png(path, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| Fail(e.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 22))
            .margin(20)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d((x0 - pad_x)..(x1 + pad_x), (y0 - pad_y)..(y1 + pad_y))
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("target ratio r")
            .y_desc("pattern centre x")
            .draw()
            .map_err(|e| Fail(e.to_string()))?;
        let red = RGBColor(200, 40, 40);
        chart
            .draw_series(LineSeries::new(
                samples.iter().copied(),
                BLUE.stroke_width(2),
            ))
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(
                x.iter()
                    .zip(y)
                    .map(|(a, b)| Circle::new((*a, *b), 6, red.filled())),
            )
            .map_err(|e| Fail(e.to_string()))?;
        root.present().map_err(|e| Fail(e.to_string()))?;
        Ok(())
    })
}

/// One target of an inverse lookup, for [`lookup_png`]: x–z positions and errors in % of L.
#[derive(Debug, Clone, Copy)]
pub struct LookupPoint {
    pub ratio: f64,
    pub wanted: [f64; 2],
    pub reached: [f64; 2],
    pub error_percent: f64,
    /// Reached position and error after `--refine`.
    pub refined: Option<([f64; 2], f64)>,
}

/// Inverse lookup (like thesis Fig. 2.11): on the left the wanted (x) and reached (o)
/// positions in the x–z plane, with the refined ones (triangles) when refined; on the right
/// the error in % of L against the target ratio, looked up and refined.
pub fn lookup_png(
    path: &Path,
    points: &[LookupPoint],
    size: (u32, u32),
) -> Result<(), RenderError> {
    if points.is_empty() {
        return Err(input_err(path, "no lookup points"));
    }
    let finite = points.iter().all(|p| {
        let mut v = vec![p.ratio, p.error_percent];
        v.extend(p.wanted.iter().chain(&p.reached));
        if let Some((x, e)) = p.refined {
            v.extend(x);
            v.push(e);
        }
        v.iter().all(|a| a.is_finite())
    });
    if !finite {
        return Err(input_err(path, "a lookup point is not finite"));
    }
    let refined: Vec<([f64; 2], f64, f64)> = points
        .iter()
        .filter_map(|p| p.refined.map(|(x, e)| (x, e, p.ratio)))
        .collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in points
        .iter()
        .flat_map(|p| [p.wanted, p.reached])
        .chain(refined.iter().map(|r| r.0))
    {
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    let pad = 0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    let (r0, r1) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.ratio), b.max(p.ratio))
        });
    let pad_r = 0.1 * (r1 - r0).max(0.5);
    let e_max = points
        .iter()
        .map(|p| p.error_percent)
        .chain(refined.iter().map(|r| r.1))
        .fold(0.0f64, f64::max)
        .max(1e-6);
    let blue = RGBColor(40, 80, 200);
    let red = RGBColor(200, 40, 40);
    let green = RGBColor(20, 150, 60);
    write_png(path, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        root.fill(&WHITE)?;
        let (left, right) = root.split_horizontally(size.0 * 11 / 20);
        let mut chart = ChartBuilder::on(&left)
            .caption("wanted (x), looked up (o), refined (triangle)", (FONT, 22))
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((lo[0] - pad)..(hi[0] + pad), (lo[1] - pad)..(hi[1] + pad))
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("x")
            .y_desc("z")
            .axis_desc_style((FONT, 18))
            .draw()
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(
                points
                    .iter()
                    .map(|p| Cross::new((p.wanted[0], p.wanted[1]), 9, blue.stroke_width(2))),
            )
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(
                points
                    .iter()
                    .map(|p| Circle::new((p.reached[0], p.reached[1]), 6, red.stroke_width(2))),
            )
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(
                refined
                    .iter()
                    .map(|r| TriangleMarker::new((r.0[0], r.0[1]), 6, green.filled())),
            )
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(points.iter().map(|p| {
                Text::new(
                    format!("  {}", p.ratio),
                    (p.wanted[0], p.wanted[1]),
                    (FONT, 16).into_font(),
                )
            }))
            .map_err(|e| Fail(e.to_string()))?;
        let mut chart = ChartBuilder::on(&right)
            .caption("error, % of L", (FONT, 22))
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((r0 - pad_r)..(r1 + pad_r), 0.0..(1.2 * e_max))
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("target ratio r")
            .y_desc("|reached - wanted| / L, %")
            .axis_desc_style((FONT, 18))
            .draw()
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|p| (p.ratio, p.error_percent)),
                red.stroke_width(1),
            ))
            .map_err(|e| Fail(e.to_string()))?;
        chart
            .draw_series(
                points
                    .iter()
                    .map(|p| Circle::new((p.ratio, p.error_percent), 6, red.stroke_width(2))),
            )
            .map_err(|e| Fail(e.to_string()))?
            .label("looked up")
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, red.stroke_width(2)));
        if !refined.is_empty() {
            chart
                .draw_series(LineSeries::new(
                    refined.iter().map(|r| (r.2, r.1)),
                    green.stroke_width(1),
                ))
                .map_err(|e| Fail(e.to_string()))?;
            chart
                .draw_series(
                    refined
                        .iter()
                        .map(|r| TriangleMarker::new((r.2, r.1), 7, green.filled())),
                )
                .map_err(|e| Fail(e.to_string()))?
                .label("refined")
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, green.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| Fail(e.to_string()))?;
        root.present()?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("lce-render-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Width and height from a PNG's IHDR chunk.
    fn png_size(path: &Path) -> (u32, u32) {
        let b = std::fs::read(path).unwrap();
        assert!(b.len() > 33, "file too short");
        assert_eq!(
            &b[..8],
            &[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a],
            "not a PNG"
        );
        assert_eq!(&b[12..16], b"IHDR");
        let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
        let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
        (w, h)
    }

    /// The triangles of `mesh()` as plan-view polygons.
    fn mesh_polygons() -> Vec<Vec<[f64; 2]>> {
        let (nodes, tris, _) = mesh();
        tris.iter()
            .map(|t| t.iter().map(|&i| [nodes[i][0], nodes[i][1]]).collect())
            .collect()
    }

    /// 2 x 2 cells of a 2 x 1 rectangle, split into triangles: nodes, triangles, outline.
    #[allow(clippy::type_complexity)]
    fn mesh() -> (Vec<[f64; 3]>, Vec<[usize; 3]>, Vec<[usize; 2]>) {
        let mut nodes = Vec::new();
        for j in 0..3 {
            for i in 0..3 {
                nodes.push([i as f64, 0.5 * j as f64, 0.0]);
            }
        }
        let id = |i: usize, j: usize| j * 3 + i;
        let mut tris = Vec::new();
        for j in 0..2 {
            for i in 0..2 {
                tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let mut outline = Vec::new();
        for i in 0..2 {
            outline.push([id(i, 0), id(i + 1, 0)]);
            outline.push([id(i, 2), id(i + 1, 2)]);
            outline.push([id(0, i), id(0, i + 1)]);
            outline.push([id(2, i), id(2, i + 1)]);
        }
        (nodes, tris, outline)
    }

    #[test]
    fn deformed_png_has_requested_size() {
        let dir = temp_dir("deformed");
        let (reference, tris, outline) = mesh();
        let deformed: Vec<[f64; 3]> = reference
            .iter()
            .map(|p| [p[0] * 0.9, p[1], 0.3 * p[0] * p[0]])
            .collect();
        let level: Vec<f64> = (0..tris.len()).map(|e| e as f64 / 7.0).collect();
        let path = dir.join("deformed.png");
        deformed_png(
            &path,
            "2 x 2 test",
            &deformed,
            &reference,
            &tris,
            &level,
            &outline,
            (640, 480),
        )
        .unwrap();
        assert_eq!(png_size(&path), (640, 480));
        // quads too
        let quads: Vec<Vec<usize>> = vec![
            vec![0, 1, 4, 3],
            vec![1, 2, 5, 4],
            vec![3, 4, 7, 6],
            vec![4, 5, 8, 7],
        ];
        deformed_cells_png(
            &path,
            "",
            &deformed,
            &reference,
            &quads,
            &[0.0, 1.0, 0.5, 0.2],
            &outline,
            (500, 400),
        )
        .unwrap();
        assert_eq!(png_size(&path), (500, 400));
        // bad input is an error, and leaves no file behind
        let bad = dir.join("bad.png");
        assert!(deformed_png(
            &bad,
            "",
            &deformed,
            &reference,
            &tris,
            &level[..3],
            &outline,
            (640, 480)
        )
        .is_err());
        assert!(deformed_png(
            &bad,
            "",
            &deformed,
            &reference,
            &[[0, 1, 99]],
            &[0.0],
            &outline,
            (640, 480)
        )
        .is_err());
        assert!(!bad.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn pattern_png_sizes() {
        let dir = temp_dir("pattern");
        let polys = mesh_polygons();
        let level = vec![1.0, 1.0, 0.0, 0.5, 0.0, 0.0, 1.0, 0.25];
        let path = dir.join("pattern.png");
        pattern_png(
            &path,
            &polys,
            &level,
            [0.0, 0.0, 2.0, 1.0],
            0.5,
            "mm",
            PatternScale::Size(800, 500),
        )
        .unwrap();
        assert_eq!(png_size(&path), (800, 500));
        // Physical scale: 2 x 1 mm at 100 px/mm is 200 x 100 px plus margins and the bar.
        pattern_png(
            &path,
            &polys,
            &level,
            [0.0, 0.0, 2.0, 1.0],
            0.0,
            "mm",
            PatternScale::PixelsPerUnit(100.0),
        )
        .unwrap();
        let (w, h) = png_size(&path);
        assert!(w >= 200 && h > 100, "{w} x {h}");
        assert!(pattern_png(
            &path,
            &polys,
            &level[..2],
            [0.0, 0.0, 2.0, 1.0],
            1.0,
            "mm",
            PatternScale::Size(800, 500)
        )
        .is_err());
        assert!(pattern_png(
            &path,
            &polys,
            &level,
            [0.0, 0.0, 0.0, 1.0],
            1.0,
            "mm",
            PatternScale::Size(800, 500)
        )
        .is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn report_and_mask_sizes_and_resolution() {
        let dir = temp_dir("print");
        let polys = mesh_polygons();
        let level = vec![1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0];
        let bounds = [0.0, 0.0, 2.0, 1.0];
        // report: 160 mm at the dpi, the height from the layout, the dpi in pHYs
        for dpi in [50.0, 300.0, 1200.0] {
            let (w, h) = report_size(bounds, dpi);
            assert_eq!(w, (dpi * 160.0 / 25.4).round() as u32);
            assert!(h > w / 2 && h < w, "{w} x {h}");
            let path = dir.join("report.png");
            pattern_png_dpi(
                &path,
                &polys,
                &level,
                bounds,
                0.0,
                "mm",
                PatternScale::Size(w, h),
                Some(dpi),
            )
            .unwrap();
            assert_eq!(png_size(&path), (w, h));
            let b = std::fs::read(&path).unwrap();
            let at = b
                .windows(4)
                .position(|c| c == b"pHYs")
                .expect("a pHYs chunk");
            let ppm = u32::from_be_bytes([b[at + 4], b[at + 5], b[at + 6], b[at + 7]]);
            assert_eq!(ppm, pixels_per_metre(dpi));
            assert_eq!(b[at + 12], 1, "unit: metre");
        }
        // a tall domain is fitted to the height limit
        let (w, h) = report_size([0.0, 0.0, 1.0, 10.0], 100.0);
        assert_eq!((w, h), (630, (100.0f64 * 220.0 / 25.4).round() as u32));
        // mask: exactly the box at the scale, no margin; left half of the bottom row lit
        let path = dir.join("mask.png");
        assert_eq!(
            mask_png(&path, &polys, &level, bounds, 100.0, 254.0).unwrap(),
            (200, 100)
        );
        assert_eq!(png_size(&path), (200, 100));
        assert_eq!(pixels_per_metre(254.0), 10000);
        assert!(mask_png(&path, &polys, &level[..3], bounds, 100.0, 254.0).is_err());
        assert!(mask_png(&path, &polys, &level, bounds, f64::NAN, 254.0).is_err());
        assert!(mask_png(&path, &polys, &level, bounds, 1e6, 254.0).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn history_png_sizes() {
        let dir = temp_dir("history");
        let obj: Vec<f64> = (0..40).map(|i| 0.5 * (0.8f64).powi(i)).collect();
        let con: Vec<f64> = (0..40)
            .map(|i| 0.5 - 0.3 * (-(i as f64) / 5.0).exp())
            .collect();
        let mut chg: Vec<f64> = (0..40).map(|i| 0.2 / (1.0 + i as f64)).collect();
        chg[0] = f64::NAN;
        let path = dir.join("history.png");
        history_png(
            &path,
            &[
                ("objective", &obj),
                ("illuminated fraction", &con),
                ("change", &chg),
            ],
        )
        .unwrap();
        assert_eq!(png_size(&path), (900, 3 * 230 + 10));
        let it: Vec<f64> = (0..40).map(|i| i as f64).collect();
        history_png(&path, &[("iteration", &it), ("objective", &obj)]).unwrap();
        assert_eq!(png_size(&path), (900, 240));
        assert!(history_png(&path, &[("objective", &obj), ("change", &chg[..3])]).is_err());
        assert!(history_png(&path, &[]).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn lookup_png_sizes() {
        let dir = temp_dir("lookup");
        let path = dir.join("lookup.png");
        let mut pts: Vec<LookupPoint> = [0.65, 0.75, 0.85]
            .iter()
            .map(|&r| LookupPoint {
                ratio: r,
                wanted: [90.0 - 65.0 * r, 74.0 * r - 27.0],
                reached: [90.2 - 65.0 * r, 74.0 * r - 27.1],
                error_percent: 0.4,
                refined: Some(([90.05 - 65.0 * r, 74.0 * r - 27.02], 0.1)),
            })
            .collect();
        lookup_png(&path, &pts, (1400, 700)).unwrap();
        assert_eq!(png_size(&path), (1400, 700));
        for p in &mut pts {
            p.refined = None;
        }
        lookup_png(&path, &pts[..1], (900, 500)).unwrap();
        assert_eq!(png_size(&path), (900, 500));
        pts[0].error_percent = f64::NAN;
        assert!(lookup_png(&path, &pts, (900, 500)).is_err());
        assert!(lookup_png(&path, &[], (900, 500)).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn raster_has_no_seams_or_overlaps() {
        // A 10 x 10 grid of squares, each split into two triangles, at an awkward scale and
        // offset: every pixel centre inside the domain belongs to exactly one triangle.
        let (ox, oy, sx, sy) = (3.3, 7.7, 13.7, 11.3);
        let mut polys = Vec::new();
        for j in 0..10 {
            for i in 0..10 {
                let p = |a: f64, b: f64| (ox + a * sx, oy + b * sy);
                let (a, b) = (i as f64, j as f64);
                polys.push(vec![p(a, b), p(a + 1.0, b), p(a + 1.0, b + 1.0)]);
                polys.push(vec![p(a, b), p(a + 1.0, b + 1.0), p(a, b + 1.0)]);
            }
        }
        let (w, h) = (150u32, 130u32);
        // Count the owners of every pixel: one element at a time.
        let mut owners = vec![0u32; (w * h) as usize];
        for poly in &polys {
            let r = rasterise(std::slice::from_ref(poly), &[1.0], w, h);
            for (o, v) in owners.iter_mut().zip(r) {
                *o += v.is_some() as u32;
            }
        }
        for r in 0..h {
            for c in 0..w {
                let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
                let inside = x > ox && x < ox + 10.0 * sx && y > oy && y < oy + 10.0 * sy;
                let n = owners[(r * w + c) as usize];
                if inside {
                    assert_eq!(n, 1, "pixel ({c}, {r}) owned {n} times");
                } else {
                    assert!(n <= 1);
                }
            }
        }
        // And the whole pattern at once, as a file.
        let dir = temp_dir("seams");
        let path = dir.join("p.png");
        let polys2: Vec<Vec<[f64; 2]>> = polys
            .iter()
            .map(|p| p.iter().map(|q| [q.0, q.1]).collect())
            .collect();
        let level: Vec<f64> = (0..polys2.len()).map(|e| ((e / 2) % 2) as f64).collect();
        pattern_png(
            &path,
            &polys2,
            &level,
            [ox, oy, ox + 10.0 * sx, oy + 10.0 * sy],
            20.0,
            "mm",
            PatternScale::Size(433, 377),
        )
        .unwrap();
        assert_eq!(png_size(&path), (433, 377));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn raster_of_a_ring_has_no_holes() {
        // Triangles of an annulus mesh at an arbitrary scale: every pixel centre well inside
        // the ring is owned by exactly one element.
        // (The layout pattern_png gives a ring of outer radius 10 in an 800 x 800 image;
        // vertices land exactly on pixel-centre lines there.)
        let (nr, nt) = (6usize, 72usize);
        let (ri, ro, cx, cy, sc) = (5.0f64, 10.0f64, 400.0f64, 376.0f64, 36.0f64);
        let node = |i: usize, j: usize| {
            let t = j as f64 / nt as f64 * std::f64::consts::TAU;
            let r = ri + (ro - ri) * i as f64 / nr as f64;
            (cx + sc * r * t.cos(), cy - sc * r * t.sin())
        };
        let mut polys = Vec::new();
        for j in 0..nt {
            for i in 0..nr {
                polys.push(vec![node(i, j), node(i + 1, j), node(i + 1, j + 1)]);
                polys.push(vec![node(i, j), node(i + 1, j + 1), node(i, j + 1)]);
            }
        }
        let (w, h) = (800u32, 800u32);
        let mut owners = vec![0u32; (w * h) as usize];
        for poly in &polys {
            for (o, v) in owners
                .iter_mut()
                .zip(rasterise(std::slice::from_ref(poly), &[0.5], w, h))
            {
                *o += v.is_some() as u32;
            }
        }
        // Inside the inscribed polygon of the outer circle and outside the circumscribed one
        // of the inner circle, with a pixel of slack.
        let half = std::f64::consts::PI / nt as f64;
        for r in 0..h {
            for col in 0..w {
                let (x, y) = (col as f64 + 0.5 - cx, r as f64 + 0.5 - cy);
                let rad = x.hypot(y) / sc;
                let n = owners[(r * w + col) as usize];
                assert!(n <= 1, "pixel ({col}, {r}) owned {n} times");
                if rad > ri / half.cos() + 0.1 && rad < ro * half.cos() - 0.1 {
                    assert_eq!(n, 1, "pixel ({col}, {r}) at r = {rad} not owned");
                }
            }
        }
    }

    #[test]
    fn helpers() {
        assert_eq!(nice_length(12.0), 10.0);
        assert_eq!(nice_length(3.0), 2.0);
        assert_eq!(nice_length(0.06), 0.05);
        assert_eq!(tick_label(2.5), "2.5");
        assert_eq!(tick_label(-0.0), "0");
        let c0 = colour_map(0.0);
        let c1 = colour_map(1.0);
        assert!(c0.2 > c0.0 && c1.0 > 200 && c1.1 > 200 && c1.2 < 100);
    }
}
