//! Structured shell meshes: rectangles and annuli of triangles or quadrilaterals, named edge
//! node sets and probe lookup.
//!
//! Every cell (the design element, one illumination level each) is split into two flat
//! 3-node shell triangles for the finite-element model: a `tri` cell *is* one triangle (the
//! rectangle's cells are split in two by alternating diagonals), a `quad` cell is modelled as
//! two triangles that share its illumination level (docs/theory.md §1).

use std::collections::BTreeMap;

/// Kind of design cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellKind {
    Tri,
    Quad,
}

/// A shell mesh: nodes, finite-element triangles, design cells and named edges.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Reference (undeformed) mid-surface node positions.
    pub nodes: Vec<[f64; 3]>,
    /// Finite-element triangles (counter-clockwise seen from +z for flat meshes).
    pub triangles: Vec<[usize; 3]>,
    /// Design cell that owns each triangle.
    pub triangle_cell: Vec<usize>,
    /// Node lists of the design cells (3 or 4 nodes), for output.
    pub cells: Vec<Vec<usize>>,
    /// Named edge node sets, ordered along the edge.
    pub edges: BTreeMap<String, Vec<usize>>,
    /// A characteristic element size (largest cell side), used for probe tolerances.
    pub element_size: f64,
}

/// Result of looking up a probe point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeNode {
    pub node: usize,
    /// Distance from the requested point to the chosen node.
    pub distance: f64,
}

impl Mesh {
    /// Rectangle x ∈ [0, length], y ∈ [0, width], z = 0, with nx × ny cells.
    /// Edges: `x_min`, `x_max`, `y_min`, `y_max`.
    pub fn rectangle(length: f64, width: f64, nx: usize, ny: usize, kind: CellKind) -> Mesh {
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1));
        for j in 0..=ny {
            for i in 0..=nx {
                nodes.push([
                    length * i as f64 / nx as f64,
                    width * j as f64 / ny as f64,
                    0.0,
                ]);
            }
        }
        let grid: Vec<[usize; 4]> = (0..ny)
            .flat_map(|j| {
                (0..nx).map(move |i| [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)])
            })
            .collect();
        let parity: Vec<bool> = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i + j) % 2 == 0))
            .collect();
        let mut edges = BTreeMap::new();
        edges.insert("x_min".into(), (0..=ny).map(|j| id(0, j)).collect());
        edges.insert("x_max".into(), (0..=ny).map(|j| id(nx, j)).collect());
        edges.insert("y_min".into(), (0..=nx).map(|i| id(i, 0)).collect());
        edges.insert("y_max".into(), (0..=nx).map(|i| id(i, ny)).collect());
        let h = (length / nx as f64).max(width / ny as f64);
        Self::from_grid(nodes, &grid, &parity, kind, edges, h)
    }

    /// Annular sector centred at the origin in z = 0: radii [inner, outer], angle from 0 to
    /// `angle_deg` (≤ 360; at 360 the two slit edges have coincident but distinct nodes).
    /// `nr` radial and `nt` circumferential cells. Edges: `r_min`, `r_max`, `theta_min`,
    /// `theta_max`.
    pub fn annulus(
        inner: f64,
        outer: f64,
        angle_deg: f64,
        nr: usize,
        nt: usize,
        kind: CellKind,
    ) -> Mesh {
        let id = |i: usize, j: usize| j * (nr + 1) + i;
        let angle = angle_deg.to_radians();
        let mut nodes = Vec::with_capacity((nr + 1) * (nt + 1));
        for j in 0..=nt {
            let t = angle * j as f64 / nt as f64;
            for i in 0..=nr {
                let r = inner + (outer - inner) * i as f64 / nr as f64;
                nodes.push([r * t.cos(), r * t.sin(), 0.0]);
            }
        }
        let grid: Vec<[usize; 4]> = (0..nt)
            .flat_map(|j| {
                (0..nr).map(move |i| [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)])
            })
            .collect();
        let parity: Vec<bool> = (0..nt)
            .flat_map(|j| (0..nr).map(move |i| (i + j) % 2 == 0))
            .collect();
        let mut edges = BTreeMap::new();
        edges.insert("r_min".into(), (0..=nt).map(|j| id(0, j)).collect());
        edges.insert("r_max".into(), (0..=nt).map(|j| id(nr, j)).collect());
        edges.insert("theta_min".into(), (0..=nr).map(|i| id(i, 0)).collect());
        edges.insert("theta_max".into(), (0..=nr).map(|i| id(i, nt)).collect());
        let h = ((outer - inner) / nr as f64).max(outer * angle / nt as f64);
        Self::from_grid(nodes, &grid, &parity, kind, edges, h)
    }

    /// Split each grid cell [a, b, c, d] (counter-clockwise) into two triangles; `parity`
    /// chooses the diagonal (a–c or b–d) so that neighbouring cells alternate.
    fn from_grid(
        nodes: Vec<[f64; 3]>,
        grid: &[[usize; 4]],
        parity: &[bool],
        kind: CellKind,
        edges: BTreeMap<String, Vec<usize>>,
        element_size: f64,
    ) -> Mesh {
        let mut triangles = Vec::with_capacity(2 * grid.len());
        let mut triangle_cell = Vec::with_capacity(2 * grid.len());
        let mut cells = Vec::new();
        for (&[a, b, c, d], &even) in grid.iter().zip(parity) {
            let pair = if even {
                [[a, b, c], [a, c, d]]
            } else {
                [[a, b, d], [b, c, d]]
            };
            match kind {
                CellKind::Tri => {
                    for t in pair {
                        triangle_cell.push(cells.len());
                        cells.push(t.to_vec());
                        triangles.push(t);
                    }
                }
                CellKind::Quad => {
                    for t in pair {
                        triangle_cell.push(cells.len());
                        triangles.push(t);
                    }
                    cells.push(vec![a, b, c, d]);
                }
            }
        }
        Mesh {
            nodes,
            triangles,
            triangle_cell,
            cells,
            edges,
            element_size,
        }
    }

    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    pub fn n_cells(&self) -> usize {
        self.cells.len()
    }

    /// Area of each finite-element triangle in the reference configuration.
    pub fn triangle_areas(&self) -> Vec<f64> {
        self.triangles
            .iter()
            .map(|t| triangle_area(&self.nodes[t[0]], &self.nodes[t[1]], &self.nodes[t[2]]))
            .collect()
    }

    /// Area of each design cell (sum of its triangles).
    pub fn cell_areas(&self) -> Vec<f64> {
        let mut a = vec![0.0; self.cells.len()];
        for (t, area) in self.triangle_areas().into_iter().enumerate() {
            a[self.triangle_cell[t]] += area;
        }
        a
    }

    /// Area-weighted centroid of each design cell in the reference configuration.
    pub fn cell_centroids(&self) -> Vec<[f64; 3]> {
        let mut c = vec![[0.0; 3]; self.cells.len()];
        let mut a = vec![0.0; self.cells.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            let p: Vec<&[f64; 3]> = tri.iter().map(|&n| &self.nodes[n]).collect();
            let area = triangle_area(p[0], p[1], p[2]);
            let cell = self.triangle_cell[t];
            for k in 0..3 {
                c[cell][k] += area * (p[0][k] + p[1][k] + p[2][k]) / 3.0;
            }
            a[cell] += area;
        }
        for (ci, ai) in c.iter_mut().zip(&a) {
            for v in ci.iter_mut() {
                *v /= ai;
            }
        }
        c
    }

    /// Boundary edges of the reference mesh (node pairs used by exactly one triangle).
    pub fn boundary_edges(&self) -> Vec<[usize; 2]> {
        let mut count: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *count.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
        count
            .into_iter()
            .filter(|&(_, n)| n == 1)
            .map(|((a, b), _)| [a, b])
            .collect()
    }

    /// Nearest node to `point`, among all nodes or among the nodes of `edge`.
    pub fn nearest_node(&self, point: [f64; 3], edge: Option<&str>) -> Option<ProbeNode> {
        let candidates: Box<dyn Iterator<Item = usize>> = match edge {
            Some(e) => Box::new(self.edges.get(e)?.iter().copied()),
            None => Box::new(0..self.nodes.len()),
        };
        candidates
            .map(|n| ProbeNode {
                node: n,
                distance: dist(&self.nodes[n], &point),
            })
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
    }

    /// Nodes within `tol` of a point (for node supports).
    pub fn nodes_near(&self, point: [f64; 3], tol: f64) -> Vec<usize> {
        (0..self.nodes.len())
            .filter(|&n| dist(&self.nodes[n], &point) <= tol)
            .collect()
    }
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Area of the triangle (a, b, c): ½ |(b - a) × (c - a)|.
pub fn triangle_area(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let w = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    0.5 * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_counts_and_area() {
        let m = Mesh::rectangle(6.0, 2.0, 6, 2, CellKind::Tri);
        assert_eq!(m.n_nodes(), 21);
        assert_eq!(m.triangles.len(), 24);
        assert_eq!(m.n_cells(), 24);
        let a: f64 = m.cell_areas().iter().sum();
        assert!((a - 12.0).abs() < 1e-12);
        let q = Mesh::rectangle(6.0, 2.0, 6, 2, CellKind::Quad);
        assert_eq!(q.n_cells(), 12);
        assert_eq!(q.triangles.len(), 24);
        let c = q.cell_centroids();
        assert!((c[0][0] - 0.5).abs() < 1e-14 && (c[0][1] - 0.5).abs() < 1e-14);
        assert_eq!(m.edges["x_max"], vec![6, 13, 20]);
        assert_eq!(m.boundary_edges().len(), 16);
        // counter-clockwise: positive signed area
        for t in &m.triangles {
            let (a, b, c) = (m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
            let s = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
            assert!(s > 0.0);
        }
    }

    #[test]
    fn slit_annulus_has_coincident_distinct_edges() {
        let m = Mesh::annulus(6.0, 10.0, 360.0, 2, 8, CellKind::Tri);
        let a = &m.edges["theta_min"];
        let b = &m.edges["theta_max"];
        for (&i, &j) in a.iter().zip(b) {
            assert_ne!(i, j);
            assert!(dist(&m.nodes[i], &m.nodes[j]) < 1e-12);
        }
        let p = m.nearest_node([10.0, 0.0, 0.0], Some("theta_max")).unwrap();
        assert_eq!(p.node, *b.last().unwrap());
        let area: f64 = m.cell_areas().iter().sum();
        // polygonal approximation of the annulus area π(Ro² - Ri²), 8 sides
        let exact = 0.5 * 8.0 * (std::f64::consts::PI / 4.0).sin() * (100.0 - 36.0);
        assert!((area - exact).abs() < 1e-10);
    }
}
