//! A rectangle x ∈ [0, length], y ∈ [0, width] in z = 0 perforated by a honeycomb of regular
//! hexagonal holes, the walls between them meshed with triangles.
//!
//! The holes sit on a triangular lattice of pitch p (the distance between neighbouring
//! centres): rows along x, p apart in the row and (√3/2) p apart across, alternate rows
//! shifted by p/2 and one hole shorter, so that each hole has up to six neighbours at 0°,
//! ±60°, ±120° and 180°. A hole is the regular hexagon of apothem a = (p − t)/2 with two sides
//! parallel to y (vertices at 30° + k 60°, circumradius ρ = 2a/√3), so that the wall between
//! neighbours has the width t everywhere; the pattern is centred in the rectangle and leaves
//! a border at least t wide.
//!
//! The plane is split among the lattice's points inside the rectangle (at least p/4 from its
//! edges), those of the pattern with their hole and the others solid, by their Voronoi cells
//! (the points nearer to that lattice point than to any other) clipped to the rectangle:
//! regular hexagons of apothem p/2 inside, reaching out to the rectangle's edges at the
//! border, so that no cell is more than about a pitch across. Every cell is cut along rays
//! from its lattice point: through its polygon's vertices, its hole's vertices and the six
//! directions 30° + k 60° (so that two neighbours' cuts meet on the side they share, whose
//! mirror maps the one's directions onto the other's), and each side between two cuts into
//! pieces of about 2h, h = t / (2 layers), so that neighbours put the same nodes on the
//! sides they share. A holed cell's ring, between its hole and its polygon, is meshed by
//! columns across from the hole outwards at those pieces, each in layers about h thick,
//! neighbouring columns zipped into triangles; a solid cell by copies of its outline shrunk
//! towards the lattice point about 2h apart, zipped likewise, the innermost a fan.

use super::planar::{clip, cross, lerp, ray_exit, sub, zip, Nodes};
use super::{longest_cell_side, require, Mesh, MeshError, NamedSets};

/// How many honeycomb cells there are, or how big they are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HoneycombCells {
    /// `along` holes in each long row and `across` rows (the rows between two long ones
    /// have `along − 1`); the pitch is the largest with which they fit.
    Counts { along: usize, across: usize },
    /// The pitch, the distance between neighbouring holes' centres (a cell's width across
    /// flats, one wall included); as many rows and holes as fit.
    Pitch(f64),
}

/// The honeycomb: its planform, walls and cells, and how finely the walls are meshed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoneycombSpec {
    pub length: f64,
    pub width: f64,
    /// Width of the walls between neighbouring holes, and the least width of the border
    /// between the outer holes and the rectangle's edges.
    pub wall: f64,
    pub cells: HoneycombCells,
    /// Layers of triangles across each half of a wall (the half on one hole's side).
    pub layers: usize,
}

/// The lattice: its pitch and points, each with whether it holds a hole.
struct Layout {
    pitch: f64,
    points: Vec<([f64; 2], bool)>,
}

const SQRT3: f64 = 1.732_050_807_568_877_2;

/// The holes' span across y of `across` rows at pitch p with walls t:
/// (across − 1)(√3/2) p + 2ρ, ρ = (p − t)/√3.
fn span_across(across: usize, p: f64, t: f64) -> f64 {
    (across - 1) as f64 * 0.5 * SQRT3 * p + 2.0 * (p - t) / SQRT3
}

impl HoneycombSpec {
    fn check(&self) -> Result<(), MeshError> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        require(
            positive(self.length),
            "the honeycomb's length",
            "> 0",
            self.length,
        )?;
        require(
            positive(self.width),
            "the honeycomb's width",
            "> 0",
            self.width,
        )?;
        require(
            positive(self.wall),
            "the honeycomb's wall width",
            "> 0",
            self.wall,
        )?;
        require(
            self.layers >= 1,
            "the honeycomb's layers",
            ">= 1",
            self.layers,
        )?;
        require(
            self.width > 2.0 * self.wall && self.length > 2.0 * self.wall,
            "the honeycomb's length and width",
            "more than two walls",
            format!("{} x {}", self.length, self.width),
        )
    }

    /// The centres of the holes and their circumradius (for the tests of the directors).
    #[cfg(test)]
    pub(super) fn holes(&self) -> Result<(Vec<[f64; 2]>, f64), MeshError> {
        let layout = self.layout()?;
        let rho = (layout.pitch - self.wall) / SQRT3;
        let centres = layout.points.iter().filter(|p| p.1).map(|p| p.0);
        Ok((centres.collect(), rho))
    }

    /// The lattice, its pattern of holes centred in the rectangle.
    fn layout(&self) -> Result<Layout, MeshError> {
        self.check()?;
        let (l, w, t) = (self.length, self.width, self.wall);
        // along: the long row spans along · p − t of the length less two borders
        let (along, across, pitch) = match self.cells {
            HoneycombCells::Counts { along, across } => {
                require(along >= 1, "the honeycomb's cells along", ">= 1", along)?;
                require(across >= 1, "the honeycomb's rows", ">= 1", across)?;
                let p_along = (l - t) / along as f64;
                // span_across(across, p, t) = w − 2t, linear in p
                let slope = span_across(across, 1.0, 0.0);
                let p_across = (w - 2.0 * t + 2.0 * t / SQRT3) / slope;
                let p = p_along.min(p_across);
                require(
                    p > t,
                    "the honeycomb's pitch for these counts",
                    "more than the wall width",
                    p,
                )?;
                (along, across, p)
            }
            HoneycombCells::Pitch(p) => {
                require(
                    p > t && p.is_finite(),
                    "the honeycomb's pitch",
                    "more than the wall width",
                    p,
                )?;
                let along = ((l - t) / p + 1e-9).floor() as usize;
                let room = w - 2.0 * t - 2.0 * (p - t) / SQRT3;
                let across = if room >= -1e-9 * w {
                    (room / (0.5 * SQRT3 * p) + 1e-9).floor() as usize + 1
                } else {
                    0
                };
                require(
                    along >= 1 && across >= 1,
                    "the honeycomb's pitch",
                    "small enough for one hole and its borders",
                    p,
                )?;
                (along, across, p)
            }
        };
        let apothem = 0.5 * (pitch - t);
        let rho = 2.0 * apothem / SQRT3;
        let x0 = 0.5 * (l - (along as f64 * pitch - t)) + apothem;
        let y0 = 0.5 * (w - span_across(across, pitch, t)) + rho;
        let row_step = 0.5 * SQRT3 * pitch;
        let margin = 0.25 * pitch;
        let inside = |v: f64, size: f64| v >= margin && v <= size - margin;
        let mut points = Vec::new();
        let rows = (w / row_step).ceil() as i64 + 1;
        let columns = (l / pitch).ceil() as i64 + 1;
        for row in -rows..=rows {
            let y = y0 + row as f64 * row_step;
            if !inside(y, w) {
                continue;
            }
            let shifted = row.rem_euclid(2) == 1;
            let offset = if shifted { 0.5 } else { 0.0 };
            let holes = if shifted { along - 1 } else { along };
            let in_pattern = (0..across as i64).contains(&row);
            for i in -columns..=columns {
                let x = x0 + (i as f64 + offset) * pitch;
                if inside(x, l) {
                    let hole = in_pattern && (0..holes as i64).contains(&i);
                    points.push(([x, y], hole));
                }
            }
        }
        Ok(Layout { pitch, points })
    }
}

/// A segment cutting a cell along a ray from its lattice point: its ends on the hole (none in
/// a solid cell) and on the cell's polygon.
struct Cut {
    inner: Option<[f64; 2]>,
    outer: [f64; 2],
}

/// A ray from a lattice point: its angle, and the hole's and the polygon's vertex on it if
/// there is one.
type Ray = (f64, Option<[f64; 2]>, Option<[f64; 2]>);

/// The segments cutting the cell's polygon `poly` with its hole `hole` (both convex,
/// counter-clockwise, about the lattice point `c`; `hole` empty for a solid cell), in
/// counter-clockwise order: along the rays through the hole's vertices, the polygon's vertices
/// and the lattice's six vertex directions 30° + k 60°, one where several of them fall on one
/// ray. Every cell cuts along the six directions, so that two neighbours' cuts meet on the
/// wall mid-line they share (that line's mirror maps the one cell's directions onto the
/// other's) and both put the same nodes on it.
fn cuts(c: [f64; 2], hole: &[[f64; 2]], poly: &[[f64; 2]]) -> Vec<Cut> {
    let tau = std::f64::consts::TAU;
    let angle = |p: [f64; 2]| (p[1] - c[1]).atan2(p[0] - c[0]).rem_euclid(tau);
    let mut rays: Vec<Ray> = Vec::new();
    rays.extend(hole.iter().map(|&v| (angle(v), Some(v), None)));
    rays.extend(poly.iter().map(|&v| (angle(v), None, Some(v))));
    rays.extend((0..6).map(|k| ((30.0 + 60.0 * k as f64).to_radians(), None, None)));
    rays.sort_by(|x, y| x.0.total_cmp(&y.0));
    // rays round-off apart are one ray
    let mut merged: Vec<Ray> = Vec::new();
    for ray in rays {
        match merged.last_mut() {
            Some(last) if ray.0 - last.0 < 1e-6 => {
                last.1 = last.1.or(ray.1);
                last.2 = last.2.or(ray.2);
            }
            _ => merged.push(ray),
        }
    }
    if merged.len() > 1 {
        let (first, last) = (merged[0], merged[merged.len() - 1]);
        if first.0 + tau - last.0 < 1e-6 {
            merged[0].1 = first.1.or(last.1);
            merged[0].2 = first.2.or(last.2);
            merged.pop();
        }
    }
    merged
        .into_iter()
        .map(|(a, i, o)| {
            let u = [a.cos(), a.sin()];
            Cut {
                inner: (!hole.is_empty()).then(|| i.unwrap_or_else(|| ray_exit(hole, c, u))),
                outer: o.unwrap_or_else(|| ray_exit(poly, c, u)),
            }
        })
        .collect()
}

/// The number of pieces of about `size` the segment from a to b is cut into.
fn count(a: [f64; 2], b: [f64; 2], size: f64) -> usize {
    let d = sub(b, a);
    ((d[0].hypot(d[1]) / size) - 1e-6).ceil().max(1.0) as usize
}

/// Triangles of a holed cell's ring: each quadrilateral between two cuts in columns about 2h
/// apart (as many as its outer side, shared with the neighbour, is cut into), each column in
/// layers about h thick, neighbouring columns zipped. Each triangle's wall direction goes to
/// `along` (one entry per triangle so far): the unit vector of the piece of the hole's side its quadrilateral rests on (the
/// cuts pass through the hole's corners, so that piece lies on one side).
fn ring(
    cuts: &[Cut],
    h: f64,
    nodes: &mut Nodes,
    triangles: &mut Vec<[usize; 3]>,
    along: &mut Vec<Option<[f64; 2]>>,
) {
    for q in 0..cuts.len() {
        let (a, b) = (&cuts[q], &cuts[(q + 1) % cuts.len()]);
        let (ai, bi) = (a.inner.expect("a hole"), b.inner.expect("a hole"));
        let side = sub(bi, ai);
        let length = side[0].hypot(side[1]);
        let direction = [side[0] / length, side[1] / length];
        let pieces = count(a.outer, b.outer, 2.0 * h);
        let column = |i: usize| -> Vec<[f64; 2]> {
            let s = i as f64 / pieces as f64;
            let (bottom, top) = (lerp(ai, bi, s), lerp(a.outer, b.outer, s));
            let n = count(bottom, top, h);
            (0..=n)
                .map(|k| lerp(bottom, top, k as f64 / n as f64))
                .collect()
        };
        let mut left: Vec<usize> = column(0).into_iter().map(|p| nodes.index(p)).collect();
        for i in 1..=pieces {
            let right: Vec<usize> = column(i).into_iter().map(|p| nodes.index(p)).collect();
            zip(&nodes.points, &left, &right, triangles);
            left = right;
        }
        along.resize(triangles.len(), Some(direction));
    }
}

/// Triangles of a solid cell: rings between copies of its outline (cut as the ring of a
/// holed neighbour cuts the side they share) shrunk towards the lattice point `c`, K of them
/// about 2h apart where the polygon is nearest to c, each side of a copy cut into pieces of
/// about 2h, neighbouring copies zipped, the innermost a fan from c.
fn solid(c: [f64; 2], cuts: &[Cut], h: f64, nodes: &mut Nodes, triangles: &mut Vec<[usize; 3]>) {
    let reach = cuts
        .iter()
        .map(|cut| sub(cut.outer, c))
        .map(|d| d[0].hypot(d[1]))
        .fold(f64::INFINITY, f64::min);
    let rings = ((reach / (2.0 * h)).round() as usize).max(1);
    // the copy at scale σ of the outline between cuts q and q + 1, as nodes
    let side = |nodes: &mut Nodes, q: usize, sigma: f64| -> Vec<usize> {
        let a = lerp(c, cuts[q].outer, sigma);
        let b = lerp(c, cuts[(q + 1) % cuts.len()].outer, sigma);
        let pieces = count(a, b, 2.0 * h);
        (0..=pieces)
            .map(|i| nodes.index(lerp(a, b, i as f64 / pieces as f64)))
            .collect()
    };
    let centre = nodes.index(c);
    for q in 0..cuts.len() {
        let mut outer = side(nodes, q, 1.0);
        for k in 1..rings {
            let inner = side(nodes, q, 1.0 - k as f64 / rings as f64);
            zip(&nodes.points, &inner, &outer, triangles);
            outer = inner;
        }
        for w in outer.windows(2) {
            triangles.push([centre, w[0], w[1]]);
        }
    }
}

impl Mesh {
    /// The honeycomb-perforated rectangle of `spec` (see the module documentation), every
    /// triangle its own design cell, counter-clockwise seen from +z (normals +z). Node sets:
    /// the nodes on the rectangle's edges `x_min`, `x_max` (ordered by y), `y_min` and
    /// `y_max` (ordered by x). Element sets: `walls`, the rings around the holes (each the
    /// half of the walls on its hole's side, out to the border), and `solid`, the lattice
    /// cells without a hole (the border's wider parts); of `walls`, `walls_top` and
    /// `walls_bottom` are the rings of the row of holes nearest y = width and y = 0, and
    /// `walls_x_min` and `walls_x_max` those of the holes at each end (within three quarters
    /// of a pitch of the first or last hole along x, so one hole of each row).
    pub fn honeycomb(spec: &HoneycombSpec) -> Result<Mesh, MeshError> {
        Self::honeycomb_with_directors(spec).map(|(mesh, _)| mesh)
    }

    /// The mesh of [`Mesh::honeycomb`] and the print direction of each of its triangles
    /// (design cells): for a triangle of `walls`, the unit vector along the side of its hole
    /// that its piece of the ring rests on, which is the axis of its wall (the wall's
    /// mid-line between its two hexagon corners is parallel to that side; the ring is cut
    /// radially through the hole's corners, so each triangle of a junction takes the wall
    /// of its own sector); None for a triangle of `solid`. See docs/design-files.md,
    /// "thermal", `director`.
    #[allow(clippy::type_complexity)]
    pub fn honeycomb_with_directors(
        spec: &HoneycombSpec,
    ) -> Result<(Mesh, Vec<Option<[f64; 2]>>), MeshError> {
        let layout = spec.layout()?;
        let (l, w, t) = (spec.length, spec.width, spec.wall);
        let scale = l.max(w);
        let rho = (layout.pitch - t) / SQRT3;
        let mut nodes = Nodes::new(1e-9 * scale, [l, w]);
        let mut triangles: Vec<[usize; 3]> = Vec::new();
        let mut directions: Vec<Option<[f64; 2]>> = Vec::new();
        let rectangle = [[0.0, 0.0], [l, 0.0], [l, w], [0.0, w]];
        // triangles about h across and 2h along
        let h = 0.5 * t / spec.layers as f64;
        // the triangles (cells) of the holed cells' rings and of the solid cells
        let (mut walls, mut solids) = (Vec::new(), Vec::new());
        // each hole's lattice point and the range of its ring's cells
        let mut rings: Vec<([f64; 2], std::ops::Range<usize>)> = Vec::new();
        for (k, &(c, holed)) in layout.points.iter().enumerate() {
            // the Voronoi cell of c among the lattice points, clipped to the rectangle
            let mut poly = rectangle.to_vec();
            for (m, &(d, _)) in layout.points.iter().enumerate() {
                if m != k {
                    poly = clip(&poly, lerp(c, d, 0.5), sub(d, c), 1e-12 * scale);
                }
            }
            let close = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) < nodes.tol;
            poly.dedup_by(|a, b| close(a, b));
            while poly.len() > 1 && close(&poly[0], &poly[poly.len() - 1]) {
                poly.pop();
            }
            let hole: Vec<[f64; 2]> = if holed {
                (0..6)
                    .map(|v| {
                        let a = (30.0 + 60.0 * v as f64).to_radians();
                        [c[0] + rho * a.cos(), c[1] + rho * a.sin()]
                    })
                    .collect()
            } else {
                Vec::new()
            };
            let cuts = cuts(c, &hole, &poly);
            let first = triangles.len();
            if holed {
                ring(&cuts, h, &mut nodes, &mut triangles, &mut directions);
                walls.extend(first..triangles.len());
                rings.push((c, first..triangles.len()));
            } else {
                solid(c, &cuts, h, &mut nodes, &mut triangles);
                directions.resize(triangles.len(), None);
                solids.extend(first..triangles.len());
            }
        }
        let points = nodes.points;
        for tri in triangles.iter_mut() {
            let [a, b, c] = tri.map(|n| points[n]);
            if cross(sub(b, a), sub(c, a)) < 0.0 {
                tri.swap(1, 2);
            }
        }
        let on = |axis: usize, value: f64, along: usize| {
            let mut set: Vec<usize> = (0..points.len())
                .filter(|&n| (points[n][axis] - value).abs() < 1e-9 * scale)
                .collect();
            set.sort_by(|&a, &b| points[a][along].total_cmp(&points[b][along]));
            set
        };
        let node_sets = NamedSets::from([
            ("x_min".to_string(), on(0, 0.0, 1)),
            ("x_max".to_string(), on(0, l, 1)),
            ("y_min".to_string(), on(1, 0.0, 0)),
            ("y_max".to_string(), on(1, w, 0)),
        ]);
        let nodes: Vec<[f64; 3]> = points.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let cells: Vec<Vec<usize>> = triangles.iter().map(|t| t.to_vec()).collect();
        let element_size = longest_cell_side(&nodes, &cells);
        let mesh = Mesh {
            nodes,
            triangle_cell: (0..triangles.len()).collect(),
            triangles,
            cells,
            node_sets,
            element_sets: {
                let mut sets = wall_sets(&rings, layout.pitch);
                sets.insert("walls".to_string(), walls);
                sets.insert("solid".to_string(), solids);
                sets
            },
            element_size,
        };
        Ok((mesh, directions))
    }
}

/// The rings of the holes on the top and bottom rows and at each end (see
/// [`Mesh::honeycomb`]): the holes whose lattice point is extreme in y, or within three
/// quarters of a pitch of the extreme in x.
fn wall_sets(rings: &[([f64; 2], std::ops::Range<usize>)], pitch: f64) -> NamedSets {
    let extreme = |axis: usize, top: bool| {
        let key = |c: &[f64; 2]| if top { c[axis] } else { -c[axis] };
        rings
            .iter()
            .map(|(c, _)| key(c))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let select = |axis: usize, top: bool, within: f64| -> Vec<usize> {
        let edge = extreme(axis, top);
        rings
            .iter()
            .filter(|(c, _)| {
                let v = if top { c[axis] } else { -c[axis] };
                edge - v < within
            })
            .flat_map(|(_, cells)| cells.clone())
            .collect()
    };
    // the rows are pitch·√3/2 apart, the holes of a row one pitch, and neighbouring rows
    // are offset by half a pitch along x
    let row = 0.25 * pitch;
    NamedSets::from([
        ("walls_top".to_string(), select(1, true, row)),
        ("walls_bottom".to_string(), select(1, false, row)),
        ("walls_x_min".to_string(), select(0, false, 0.75 * pitch)),
        ("walls_x_max".to_string(), select(0, true, 0.75 * pitch)),
    ])
}
