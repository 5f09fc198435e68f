//! Self-shadowing of the shell under a directional light (docs/theory.md §14, "Light from a
//! direction"): whether the ray from a cell's centroid toward the light meets another cell.
//!
//! The triangles are projected on the plane normal to the light direction l and binned in a
//! uniform grid of that plane; a ray along −l is a point of the plane, so the triangles that
//! can meet it are those of its bin, and a triangle meets it when the point lies in its
//! projection (barycentric coordinates) at a height toward the light, interpolated linearly
//! over the flat triangle, above the ray's origin. Binning is O(n), each query O(triangles in
//! a bin), independent of n for a surface of bounded overlap in the projection.

use nalgebra::Vector3;

use crate::mesh::Mesh;

/// The current centroid and lit-face normal of each design cell: the area-weighted centroid
/// of its triangles and the unit vector of Σ (x₁ − x₀) × (x₂ − x₀) over them (the side of the
/// lit face ζ = +h/2, docs/theory.md §4). A cell of zero area has a zero normal.
pub fn cell_geometry(
    mesh: &Mesh,
    positions: &[Vector3<f64>],
) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let mut centroid = vec![Vector3::zeros(); mesh.n_cells()];
    let mut normal = vec![Vector3::zeros(); mesh.n_cells()];
    let mut area = vec![0.0; mesh.n_cells()];
    for (t, &c) in mesh.triangles.iter().zip(&mesh.triangle_cell) {
        let [a, b, d] = t.map(|n| positions[n]);
        let cross = (b - a).cross(&(d - a));
        let w = 0.5 * cross.norm();
        centroid[c] += w * (a + b + d) / 3.0;
        area[c] += w;
        normal[c] += cross;
    }
    for ((x, n), w) in centroid.iter_mut().zip(&mut normal).zip(&area) {
        if *w > 0.0 {
            *x /= *w;
            *n = n.normalize();
        }
    }
    (centroid, normal)
}

/// A projected triangle: its corners in the plane normal to the light, their heights toward
/// the light, and its cell.
struct Projected {
    corners: [[f64; 2]; 3],
    heights: [f64; 3],
    /// Twice the signed area in the plane.
    area2: f64,
    cell: usize,
}

impl Projected {
    /// The height toward the light of the triangle at the plane point `p`, if `p` lies in
    /// it (edges included, to a relative 1e-12 of the barycentric coordinates).
    fn height_at(&self, p: [f64; 2]) -> Option<f64> {
        let [a, b, c] = self.corners;
        let w = |u: [f64; 2], v: [f64; 2]| {
            ((v[0] - u[0]) * (p[1] - u[1]) - (v[1] - u[1]) * (p[0] - u[0])) / self.area2
        };
        let (wa, wb, wc) = (w(b, c), w(c, a), w(a, b));
        let tol = -1e-12;
        (wa >= tol && wb >= tol && wc >= tol)
            .then(|| wa * self.heights[0] + wb * self.heights[1] + wc * self.heights[2])
    }
}

/// The triangles of a configuration binned in a uniform grid of the plane normal to the
/// light, for ray queries toward the light.
pub struct ShadowGrid {
    /// Unit vectors spanning the plane normal to l.
    axes: [Vector3<f64>; 2],
    /// l, the direction the light travels in (unit).
    direction: Vector3<f64>,
    triangles: Vec<Projected>,
    origin: [f64; 2],
    bin: f64,
    bins: [usize; 2],
    /// Triangles of bin k: `members[starts[k]..starts[k + 1]]`.
    starts: Vec<usize>,
    members: Vec<usize>,
    /// Heights below which a meeting is the ray's own origin (round-off).
    tolerance: f64,
}

impl ShadowGrid {
    /// The grid of the triangles of `mesh` at `positions` for the light travelling along
    /// the unit vector `direction`. The bins are squares of about the mean projected size of
    /// a triangle's bounding box, at most ⌈√n⌉ + 1 along each side of the projected extent
    /// (n triangles), and a triangle whose projection has no area (seen edge-on) is left out:
    /// no ray of non-zero measure meets it.
    pub fn new(mesh: &Mesh, positions: &[Vector3<f64>], direction: &Vector3<f64>) -> Self {
        let l = *direction;
        let helper = if l.x.abs() <= l.y.abs() && l.x.abs() <= l.z.abs() {
            Vector3::x()
        } else if l.y.abs() <= l.z.abs() {
            Vector3::y()
        } else {
            Vector3::z()
        };
        let e1 = (helper - helper.dot(&l) * l).normalize();
        let e2 = l.cross(&e1);
        let project = |x: &Vector3<f64>| [x.dot(&e1), x.dot(&e2)];
        let plane: Vec<[f64; 2]> = positions.iter().map(project).collect();
        let height: Vec<f64> = positions.iter().map(|x| -x.dot(&l)).collect();
        let scale = positions
            .iter()
            .fold(mesh.element_size, |m, x| m.max(x.amax()));
        let mut triangles = Vec::with_capacity(mesh.triangles.len());
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut extent_sum = 0.0;
        for (t, &cell) in mesh.triangles.iter().zip(&mesh.triangle_cell) {
            let corners = t.map(|n| plane[n]);
            let [a, b, c] = corners;
            let area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            if area2.abs() <= 1e-14 * scale * scale {
                continue;
            }
            for k in 0..2 {
                let (tl, th) = corners
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                        (l.min(p[k]), h.max(p[k]))
                    });
                lo[k] = lo[k].min(tl);
                hi[k] = hi[k].max(th);
                extent_sum += th - tl;
            }
            triangles.push(Projected {
                corners,
                heights: t.map(|n| height[n]),
                area2,
                cell,
            });
        }
        let n = triangles.len().max(1);
        let span = if triangles.is_empty() {
            1.0
        } else {
            (hi[0] - lo[0]).max(hi[1] - lo[1])
        };
        let root = (n as f64).sqrt().ceil();
        let bin = (extent_sum / (2.0 * n as f64))
            .max(span / root)
            .max(1e-12 * scale);
        let count = |k: usize| {
            if triangles.is_empty() {
                1
            } else {
                ((hi[k] - lo[k]) / bin).floor() as usize + 1
            }
        };
        let bins = [count(0), count(1)];
        let origin = if triangles.is_empty() { [0.0; 2] } else { lo };
        let mut grid = ShadowGrid {
            axes: [e1, e2],
            direction: l,
            triangles,
            origin,
            bin,
            bins,
            starts: vec![0; bins[0] * bins[1] + 1],
            members: Vec::new(),
            tolerance: 1e-9 * scale,
        };
        grid.fill();
        grid
    }

    /// The range of bins along axis `k` that the interval [lo, hi] covers.
    fn bin_range(&self, k: usize, lo: f64, hi: f64) -> (usize, usize) {
        let index = |v: f64| {
            let i = ((v - self.origin[k]) / self.bin).floor();
            (i.max(0.0) as usize).min(self.bins[k] - 1)
        };
        (index(lo), index(hi))
    }

    /// Lists each triangle in every bin its bounding box covers (counted, then placed).
    fn fill(&mut self) {
        let ranges: Vec<[(usize, usize); 2]> = self
            .triangles
            .iter()
            .map(|t| {
                [0, 1].map(|k| {
                    let lo = t.corners.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
                    let hi = t
                        .corners
                        .iter()
                        .map(|p| p[k])
                        .fold(f64::NEG_INFINITY, f64::max);
                    self.bin_range(k, lo, hi)
                })
            })
            .collect();
        let width = self.bins[0];
        let mut counts = vec![0usize; self.starts.len()];
        for [(i0, i1), (j0, j1)] in &ranges {
            for j in *j0..=*j1 {
                for i in *i0..=*i1 {
                    counts[j * width + i + 1] += 1;
                }
            }
        }
        for k in 1..counts.len() {
            counts[k] += counts[k - 1];
        }
        self.starts.clone_from(&counts);
        self.members = vec![0; counts[counts.len() - 1]];
        for (t, [(i0, i1), (j0, j1)]) in ranges.iter().enumerate() {
            for j in *j0..=*j1 {
                for i in *i0..=*i1 {
                    let k = j * width + i;
                    self.members[counts[k]] = t;
                    counts[k] += 1;
                }
            }
        }
    }

    /// Whether the ray from `point` toward the light (along −l) meets a triangle of a cell
    /// other than `cell` farther than the tolerance (10⁻⁹ of the coordinates' size) from its
    /// origin.
    pub fn shadowed(&self, point: &Vector3<f64>, cell: usize) -> bool {
        let p = [point.dot(&self.axes[0]), point.dot(&self.axes[1])];
        let (i, _) = self.bin_range(0, p[0], p[0]);
        let (j, _) = self.bin_range(1, p[1], p[1]);
        let inside = (0..2).all(|k| {
            let v = (p[k] - self.origin[k]) / self.bin;
            v >= -1e-9 && v <= self.bins[k] as f64 + 1e-9
        });
        if !inside {
            return false;
        }
        let k = j * self.bins[0] + i;
        let origin = -point.dot(&self.direction);
        self.members[self.starts[k]..self.starts[k + 1]]
            .iter()
            .map(|&t| &self.triangles[t])
            .filter(|t| t.cell != cell)
            .any(|t| t.height_at(p).is_some_and(|h| h > origin + self.tolerance))
    }
}

/// Whether each design cell of `mesh` at `positions` sees the light travelling along the
/// unit vector `direction`: the ray from its centroid toward the light meets no other cell
/// (`ShadowGrid::shadowed`). Its orientation does not enter (the exposure does).
pub fn visible_cells(
    mesh: &Mesh,
    positions: &[Vector3<f64>],
    direction: &Vector3<f64>,
) -> Vec<bool> {
    let grid = ShadowGrid::new(mesh, positions, direction);
    let (centroids, _) = cell_geometry(mesh, positions);
    centroids
        .iter()
        .enumerate()
        .map(|(c, x)| !grid.shadowed(x, c))
        .collect()
}
