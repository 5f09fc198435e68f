//! Shell meshes: structured rectangles and annuli of triangles or quadrilaterals, curved
//! structured meshes (a cylindrical band, a hemisphere with a polar hole), a honeycomb-
//! perforated rectangle, meshes assembled from given parts (an imported mesh), named node and
//! element sets and probe lookup.
//!
//! Every cell (the design element, one illumination level each) is made of flat 3-node shell
//! triangles for the finite-element model: a `tri` cell *is* one triangle (the structured
//! grid's cells are split in two by alternating diagonals), a `quad` cell is modelled as two
//! triangles that share its illumination level (docs/theory.md §1).
//!
//! - `structured`: the rectangle and the annulus, and the grid of nodes all structured
//!   meshes are triangulated on;
//! - `cylinder`: a cylindrical band about z, open or closed;
//! - `hemisphere`: a hemisphere or a sector of it, with a hole at the pole;
//! - `honeycomb`: a rectangle perforated by a honeycomb of hexagonal holes.

mod cylinder;
mod hemisphere;
mod honeycomb;
mod planar;
mod structured;

pub use honeycomb::{HoneycombCells, HoneycombSpec};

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
    /// Finite-element triangles (counter-clockwise seen from +z for flat meshes, seen from
    /// outside for the cylinder and the hemisphere: their normals point outwards).
    pub triangles: Vec<[usize; 3]>,
    /// Design cell that owns each triangle.
    pub triangle_cell: Vec<usize>,
    /// Node lists of the design cells (polygons: 3 or 4 nodes on the structured meshes), for
    /// output.
    pub cells: Vec<Vec<usize>>,
    /// Named node sets: the generated meshes' edges (ordered along the edge), or an imported
    /// mesh's node and line groups. Supports, edge loads and probes name them.
    pub node_sets: NamedSets,
    /// Named element sets, as lists of design cells: an imported mesh's surface groups, or
    /// the honeycomb's wall groups (the structured meshes have none).
    pub element_sets: NamedSets,
    /// A characteristic element size (largest cell side), used for probe tolerances.
    pub element_size: f64,
}

/// Why the parts given to [`Mesh::new`] do not form a mesh, or a generator's parameters none.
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
    /// A generator's parameter out of its range.
    #[error("{what} must be {requirement} (got {value})")]
    Parameter {
        what: &'static str,
        requirement: &'static str,
        value: String,
    },
}

/// Result of looking up a probe point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeNode {
    pub node: usize,
    /// Distance from the requested point to the chosen node.
    pub distance: f64,
}

impl Mesh {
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
        let element_size = longest_cell_side(&nodes, &cells);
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

    /// The lumped area A_a = Σ_{e∋a} A_e/3 of each node (A_e the reference areas of the
    /// triangles around it): what lumped masses, self-weight and contact penalties are per
    /// unit of.
    pub fn lumped_areas(&self) -> Vec<f64> {
        let mut area = vec![0.0; self.n_nodes()];
        for (tri, a) in self.triangles.iter().zip(self.triangle_areas()) {
            for &n in tri {
                area[n] += a / 3.0;
            }
        }
        area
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

/// The longest side of the cells' polygons.
fn longest_cell_side(nodes: &[[f64; 3]], cells: &[Vec<usize>]) -> f64 {
    cells
        .iter()
        .flat_map(|cell| {
            (0..cell.len()).map(|k| dist(&nodes[cell[k]], &nodes[cell[(k + 1) % cell.len()]]))
        })
        .fold(0.0, f64::max)
}

/// (cos, sin) of an angle in degrees, exact at multiples of 90° (so that nodes on the
/// coordinate planes lie on them).
fn cos_sin_deg(deg: f64) -> (f64, f64) {
    let quarter = deg / 90.0;
    if quarter.fract() == 0.0 {
        match (quarter as i64).rem_euclid(4) {
            0 => (1.0, 0.0),
            1 => (0.0, 1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, -1.0),
        }
    } else {
        let (s, c) = deg.to_radians().sin_cos();
        (c, s)
    }
}

/// A parameter check: `Ok` if `ok`, else the parameter error.
fn require(
    ok: bool,
    what: &'static str,
    requirement: &'static str,
    value: impl ToString,
) -> Result<(), MeshError> {
    if ok {
        Ok(())
    } else {
        Err(MeshError::Parameter {
            what,
            requirement,
            value: value.to_string(),
        })
    }
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Area of the triangle (a, b, c): ½ |(b - a) × (c - a)|.
pub fn triangle_area(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> f64 {
    let w = triangle_cross(a, b, c);
    0.5 * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt()
}

/// (b - a) × (c - a): normal to the triangle (a, b, c), right-handed about the node order,
/// of length twice its area.
pub fn triangle_cross(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> [f64; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

#[cfg(test)]
mod tests;
