//! Shell meshes: structured rectangles and annuli of triangles or quadrilaterals, meshes
//! assembled from given parts (an imported mesh), named node and element sets and probe
//! lookup.
//!
//! Every cell (the design element, one illumination level each) is made of flat 3-node shell
//! triangles for the finite-element model: a `tri` cell *is* one triangle (the structured
//! grid's cells are split in two by alternating diagonals), a `quad` cell is modelled as two
//! triangles that share its illumination level (docs/theory.md §1).

use std::collections::BTreeMap;

use thiserror::Error;

/// Named sets of indices (nodes or cells), by name.
pub type NamedSets = BTreeMap<String, Vec<usize>>;

/// Kind of design cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellKind {
    Tri,
    Quad,
}

/// A shell mesh: nodes, finite-element triangles, design cells and named node and element
/// sets.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Reference (undeformed) mid-surface node positions.
    pub nodes: Vec<[f64; 3]>,
    /// Finite-element triangles (counter-clockwise seen from +z for flat meshes).
    pub triangles: Vec<[usize; 3]>,
    /// Design cell that owns each triangle.
    pub triangle_cell: Vec<usize>,
    /// Node lists of the design cells (polygons: 3 or 4 nodes on the structured meshes), for
    /// output.
    pub cells: Vec<Vec<usize>>,
    /// Named node sets: the structured meshes' edges (ordered along the edge), or an imported
    /// mesh's node and line groups. Supports, edge loads and probes name them.
    pub node_sets: NamedSets,
    /// Named element sets, as lists of design cells: an imported mesh's surface groups (the
    /// structured meshes have none).
    pub element_sets: NamedSets,
    /// A characteristic element size (largest cell side), used for probe tolerances.
    pub element_size: f64,
}

/// Why the parts given to [`Mesh::new`] do not form a mesh.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MeshError {
    #[error("the mesh has no triangles")]
    NoTriangles,
    #[error("{triangles} triangles but {owners} owning cells given")]
    OwnerCount { triangles: usize, owners: usize },
    #[error("{what} refers to node {node}, but the mesh has {count} nodes")]
    NodeOutOfRange {
        what: String,
        node: usize,
        count: usize,
    },
    #[error("{what} refers to cell {cell}, but the mesh has {count} cells")]
    CellOutOfRange {
        what: String,
        cell: usize,
        count: usize,
    },
    #[error("cell {cell} has no triangle")]
    EmptyCell { cell: usize },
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
        let h = (length / nx as f64).max(width / ny as f64);
        let edges = ["x_min", "x_max", "y_min", "y_max"];
        Self::from_grid(nodes, (nx, ny), edges, kind, h)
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
        let angle = angle_deg.to_radians();
        let mut nodes = Vec::with_capacity((nr + 1) * (nt + 1));
        for j in 0..=nt {
            let t = angle * j as f64 / nt as f64;
            for i in 0..=nr {
                let r = inner + (outer - inner) * i as f64 / nr as f64;
                nodes.push([r * t.cos(), r * t.sin(), 0.0]);
            }
        }
        let h = ((outer - inner) / nr as f64).max(outer * angle / nt as f64);
        let edges = ["r_min", "r_max", "theta_min", "theta_max"];
        Self::from_grid(nodes, (nr, nt), edges, kind, h)
    }

    /// The mesh of an (ni + 1) × (nj + 1) grid of nodes, node (i, j) at index j (ni + 1) + i.
    /// Each grid cell [a, b, c, d] (counter-clockwise) is split into two triangles along the
    /// diagonal a–c where i + j is even and b–d where it is odd, so that neighbouring cells
    /// alternate. `edges` names the node sets i = 0, i = ni, j = 0 and j = nj, in that order.
    fn from_grid(
        nodes: Vec<[f64; 3]>,
        (ni, nj): (usize, usize),
        edges: [&str; 4],
        kind: CellKind,
        element_size: f64,
    ) -> Mesh {
        let id = |i: usize, j: usize| j * (ni + 1) + i;
        let node_sets = NamedSets::from([
            (edges[0].into(), (0..=nj).map(|j| id(0, j)).collect()),
            (edges[1].into(), (0..=nj).map(|j| id(ni, j)).collect()),
            (edges[2].into(), (0..=ni).map(|i| id(i, 0)).collect()),
            (edges[3].into(), (0..=ni).map(|i| id(i, nj)).collect()),
        ]);
        let n_grid = ni * nj;
        let mut triangles = Vec::with_capacity(2 * n_grid);
        let mut triangle_cell = Vec::with_capacity(2 * n_grid);
        let mut cells = Vec::new();
        let grid = (0..nj).flat_map(|j| (0..ni).map(move |i| (i, j)));
        for (i, j) in grid {
            let [a, b, c, d] = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            let even = (i + j) % 2 == 0;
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
            node_sets,
            element_sets: NamedSets::new(),
            element_size,
        }
    }

    /// A mesh from its parts (an imported mesh): node positions, triangles, the cell owning
    /// each triangle, the cells' node lists (polygons, for output) and named node and element
    /// sets. Every index must be in range and every cell must own a triangle; the element
    /// size is the longest cell side.
    pub fn new(
        nodes: Vec<[f64; 3]>,
        triangles: Vec<[usize; 3]>,
        triangle_cell: Vec<usize>,
        cells: Vec<Vec<usize>>,
        node_sets: NamedSets,
        element_sets: NamedSets,
    ) -> Result<Mesh, MeshError> {
        if triangles.is_empty() {
            return Err(MeshError::NoTriangles);
        }
        if triangle_cell.len() != triangles.len() {
            return Err(MeshError::OwnerCount {
                triangles: triangles.len(),
                owners: triangle_cell.len(),
            });
        }
        let node_in_range = |what: &dyn Fn() -> String, node: usize| {
            if node < nodes.len() {
                Ok(())
            } else {
                Err(MeshError::NodeOutOfRange {
                    what: what(),
                    node,
                    count: nodes.len(),
                })
            }
        };
        let cell_in_range = |what: &dyn Fn() -> String, cell: usize| {
            if cell < cells.len() {
                Ok(())
            } else {
                Err(MeshError::CellOutOfRange {
                    what: what(),
                    cell,
                    count: cells.len(),
                })
            }
        };
        let mut owns = vec![false; cells.len()];
        for (t, (tri, &cell)) in triangles.iter().zip(&triangle_cell).enumerate() {
            for &n in tri {
                node_in_range(&|| format!("triangle {t}"), n)?;
            }
            cell_in_range(&|| format!("triangle {t}"), cell)?;
            owns[cell] = true;
        }
        for (c, cell) in cells.iter().enumerate() {
            for &n in cell {
                node_in_range(&|| format!("cell {c}"), n)?;
            }
        }
        if let Some(cell) = owns.iter().position(|o| !o) {
            return Err(MeshError::EmptyCell { cell });
        }
        for (name, set) in &node_sets {
            for &n in set {
                node_in_range(&|| format!("node set '{name}'"), n)?;
            }
        }
        for (name, set) in &element_sets {
            for &c in set {
                cell_in_range(&|| format!("element set '{name}'"), c)?;
            }
        }
        let element_size = cells
            .iter()
            .flat_map(|cell| {
                (0..cell.len()).map(|k| dist(&nodes[cell[k]], &nodes[cell[(k + 1) % cell.len()]]))
            })
            .fold(0.0, f64::max);
        Ok(Mesh {
            nodes,
            triangles,
            triangle_cell,
            cells,
            node_sets,
            element_sets,
            element_size,
        })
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

    /// Nearest node to `point`, among all nodes or among the nodes of the node set `set`.
    pub fn nearest_node(&self, point: [f64; 3], set: Option<&str>) -> Option<ProbeNode> {
        let candidates: Box<dyn Iterator<Item = usize>> = match set {
            Some(s) => Box::new(self.node_sets.get(s)?.iter().copied()),
            None => Box::new(0..self.nodes.len()),
        };
        candidates
            .map(|n| ProbeNode {
                node: n,
                distance: dist(&self.nodes[n], &point),
            })
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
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
        assert_eq!(m.node_sets["x_max"], vec![6, 13, 20]);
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
        let a = &m.node_sets["theta_min"];
        let b = &m.node_sets["theta_max"];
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

    #[test]
    fn mesh_from_parts_with_sets() {
        // a unit square as one quad cell of two triangles, and a triangle cell beside it
        let nodes = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.0, 0.0],
        ];
        let triangles = vec![[0, 1, 2], [0, 2, 3], [1, 4, 2]];
        let cells = vec![vec![0, 1, 2, 3], vec![1, 4, 2]];
        let node_sets = NamedSets::from([("left".to_string(), vec![0, 3])]);
        let element_sets = NamedSets::from([("wing".to_string(), vec![1])]);
        let parts = |owners: Vec<usize>, sets: NamedSets| {
            Mesh::new(
                nodes.clone(),
                triangles.clone(),
                owners,
                cells.clone(),
                node_sets.clone(),
                sets,
            )
        };
        let m = parts(vec![0, 0, 1], element_sets.clone()).unwrap();
        assert_eq!(m.n_cells(), 2);
        assert_eq!(m.node_sets["left"], vec![0, 3]);
        assert_eq!(m.element_sets["wing"], vec![1]);
        assert!((m.element_size - 2f64.sqrt()).abs() < 1e-15);
        assert!((m.cell_areas()[0] - 1.0).abs() < 1e-15);
        assert_eq!(
            m.nearest_node([0.1, 0.9, 0.0], Some("left")).unwrap().node,
            3
        );
        assert_eq!(
            parts(vec![0, 0], element_sets.clone()).unwrap_err(),
            MeshError::OwnerCount {
                triangles: 3,
                owners: 2
            }
        );
        assert_eq!(
            parts(vec![0, 0, 0], element_sets.clone()).unwrap_err(),
            MeshError::EmptyCell { cell: 1 }
        );
        let bad_set = NamedSets::from([("wing".to_string(), vec![2])]);
        let err = parts(vec![0, 0, 1], bad_set).unwrap_err();
        assert_eq!(
            err.to_string(),
            "element set 'wing' refers to cell 2, but the mesh has 2 cells"
        );
        let err = Mesh::new(
            nodes.clone(),
            vec![[0, 1, 5]],
            vec![0],
            vec![vec![0, 1, 2]],
            NamedSets::new(),
            NamedSets::new(),
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "triangle 0 refers to node 5, but the mesh has 5 nodes"
        );
    }
}
