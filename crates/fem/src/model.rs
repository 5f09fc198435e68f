//! The shell model: mesh, section law, strain source, supports, loads and the corotational
//! elements built from them; the configuration state and its update.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};

use crate::corotational::{local_reference, CorotationalTriangle};
use crate::eigen::EigenLoad;
use crate::element::LocalShellTriangle;
use crate::error::FemError;
use crate::mesh::Mesh;
use crate::rotation::exp_so3;
use crate::section::{
    Actuation, ElementAxes, Material, PlaneStressSection, SectionLaw, StrainSource,
};
use crate::support::constraints;

pub use crate::support::{NodeFrame, Support, SupportKind, NODE_DOFS};

/// A nodal load at load factor 1 (force and moment, global components).
#[derive(Debug, Clone, Copy)]
pub struct NodalLoad {
    pub node: usize,
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

/// Spread a total force and moment over an edge (node list ordered along the edge) by
/// tributary length: each segment gives half of its share to each end node.
pub fn edge_loads(
    mesh: &Mesh,
    edge: &[usize],
    force: Vector3<f64>,
    moment: Vector3<f64>,
) -> Vec<NodalLoad> {
    let p = |n: usize| Vector3::from(mesh.nodes[n]);
    let seg: Vec<f64> = edge
        .windows(2)
        .map(|w| (p(w[1]) - p(w[0])).norm())
        .collect();
    let total: f64 = seg.iter().sum();
    let mut w = vec![0.0; edge.len()];
    for (k, l) in seg.iter().enumerate() {
        w[k] += 0.5 * l / total;
        w[k + 1] += 0.5 * l / total;
    }
    edge.iter()
        .zip(w)
        .map(|(&node, wi)| NodalLoad {
            node,
            force: force * wi,
            moment: moment * wi,
        })
        .collect()
}

/// The director of the elements in global components: one direction for all, or one per
/// design cell; each element takes its projection on its plane.
#[derive(Clone, Copy)]
enum Directors<'a> {
    Global(Vector3<f64>),
    PerCell(&'a [Vector3<f64>]),
}

/// Everything that defines the structural problem, with the elements built once.
///
/// The section law and the strain source are shared trait objects: the elements of a
/// nonlinear source keep them to evaluate their eigen load at each field value, and the
/// model's signature stays the same whatever the physics.
#[derive(Debug, Clone)]
pub struct ShellModel {
    pub mesh: Mesh,
    /// Stiffness of the section and resultants of a spontaneous strain.
    pub section: Arc<dyn SectionLaw>,
    /// The spontaneous strain of each element's field value (the light).
    pub source: Arc<dyn StrainSource>,
    /// In-plane director angle from the x axis (radians), in the reference configuration
    /// (NaN for a director given per cell).
    pub director: f64,
    pub elements: Vec<CorotationalTriangle>,
    /// Equation number of each DOF (None: fixed); a node with a frame numbers the
    /// components in its frame.
    pub equation: Vec<Option<usize>>,
    /// The nodal frame of each node whose supports are not a subset of the global DOFs (a
    /// symmetry plane of any orientation), None for the others: its DOFs in `equation`,
    /// `external` and the increments are the components in that frame.
    pub node_frames: Vec<Option<NodeFrame>>,
    pub n_equations: usize,
    /// External load vector at load factor 1 over all DOFs (in the frame of a node that has
    /// one).
    pub external: Vec<f64>,
}

impl ShellModel {
    /// A shell of a plane-stress material (`thickness`, `material`) actuated by light
    /// (`actuation`), with its director at `director_deg` from x.
    pub fn new(
        mesh: Mesh,
        thickness: f64,
        material: Material,
        actuation: Actuation,
        director_deg: f64,
        supports: &[Support],
        loads: &[NodalLoad],
    ) -> Result<Self, FemError> {
        let section = PlaneStressSection {
            material,
            thickness,
        };
        Self::with_physics(
            mesh,
            Arc::new(section),
            Arc::new(actuation),
            director_deg,
            supports,
            loads,
        )
    }

    /// A shell of any section law and strain source, with its director at `director_deg`
    /// from x: each element gets its stiffness from `section` and its eigen load from
    /// `source`, both in the element's axes (the director projected on its plane).
    pub fn with_physics(
        mesh: Mesh,
        section: Arc<dyn SectionLaw>,
        source: Arc<dyn StrainSource>,
        director_deg: f64,
        supports: &[Support],
        loads: &[NodalLoad],
    ) -> Result<Self, FemError> {
        let director = director_deg.to_radians();
        let n_global = Vector3::new(director.cos(), director.sin(), 0.0);
        Self::with_global_director(
            mesh,
            section,
            source,
            director,
            Directors::Global(n_global),
            supports,
            loads,
        )
    }

    /// A shell of a plane-stress material actuated by light whose director is the global
    /// direction `director` projected on each element's plane ([`ElementAxes::project`]),
    /// e.g. the axis of a cylinder; `ShellModel::director` is the angle of its projection on
    /// the xy plane.
    pub fn with_director(
        mesh: Mesh,
        thickness: f64,
        material: Material,
        actuation: Actuation,
        director: Vector3<f64>,
        supports: &[Support],
        loads: &[NodalLoad],
    ) -> Result<Self, FemError> {
        let section = PlaneStressSection {
            material,
            thickness,
        };
        Self::with_global_director(
            mesh,
            Arc::new(section),
            Arc::new(actuation),
            director[1].atan2(director[0]),
            Directors::Global(director),
            supports,
            loads,
        )
    }

    /// A shell of a plane-stress material actuated by light whose director is given per
    /// design cell: `directors[c]` (global components) projected on the plane of each
    /// triangle of cell c ([`ElementAxes::project`]); `ShellModel::director` is NaN. With the
    /// same vector for every cell its elements are those of [`ShellModel::with_director`].
    pub fn with_cell_directors(
        mesh: Mesh,
        thickness: f64,
        material: Material,
        actuation: Actuation,
        directors: &[Vector3<f64>],
        supports: &[Support],
        loads: &[NodalLoad],
    ) -> Result<Self, FemError> {
        if directors.len() != mesh.n_cells() {
            return Err(FemError::InvalidModel(format!(
                "{} directors for {} cells",
                directors.len(),
                mesh.n_cells()
            )));
        }
        let section = PlaneStressSection {
            material,
            thickness,
        };
        Self::with_global_director(
            mesh,
            Arc::new(section),
            Arc::new(actuation),
            f64::NAN,
            Directors::PerCell(directors),
            supports,
            loads,
        )
    }

    /// A shell of any section law and strain source (as [`ShellModel::with_physics`]) whose
    /// director is given per design cell as in [`ShellModel::with_cell_directors`]:
    /// `directors[c]` (global components) projected on the plane of each triangle of cell c;
    /// `ShellModel::director` is NaN.
    pub fn with_physics_cell_directors(
        mesh: Mesh,
        section: Arc<dyn SectionLaw>,
        source: Arc<dyn StrainSource>,
        directors: &[Vector3<f64>],
        supports: &[Support],
        loads: &[NodalLoad],
    ) -> Result<Self, FemError> {
        if directors.len() != mesh.n_cells() {
            return Err(FemError::InvalidModel(format!(
                "{} directors for {} cells",
                directors.len(),
                mesh.n_cells()
            )));
        }
        Self::with_global_director(
            mesh,
            section,
            source,
            f64::NAN,
            Directors::PerCell(directors),
            supports,
            loads,
        )
    }

    /// The shell of [`ShellModel::with_physics`] with the global directors `n_global` (its
    /// xy angle `director`, in radians).
    fn with_global_director(
        mesh: Mesh,
        section: Arc<dyn SectionLaw>,
        source: Arc<dyn StrainSource>,
        director: f64,
        n_global: Directors<'_>,
        supports: &[Support],
        loads: &[NodalLoad],
    ) -> Result<Self, FemError> {
        let thickness = section.thickness();
        if !(thickness > 0.0 && thickness.is_finite()) {
            return Err(FemError::InvalidModel(format!(
                "thickness must be > 0 (got {thickness})"
            )));
        }
        let usable = |n: &Vector3<f64>| n.norm() > 0.0 && n.iter().all(|v| v.is_finite());
        match n_global {
            Directors::Global(n) if !usable(&n) => {
                return Err(FemError::InvalidModel(format!(
                    "the director must be a finite non-zero vector (got {n:?})"
                )))
            }
            Directors::PerCell(ns) => {
                if let Some((c, n)) = ns.iter().enumerate().find(|(_, n)| !usable(n)) {
                    return Err(FemError::InvalidModel(format!(
                        "the director of cell {c} must be a finite non-zero vector (got {n:?})"
                    )));
                }
            }
            Directors::Global(_) => {}
        }
        let mut elements = Vec::with_capacity(mesh.triangles.len());
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let xw = [
                Vector3::from(mesh.nodes[tri[0]]),
                Vector3::from(mesh.nodes[tri[1]]),
                Vector3::from(mesh.nodes[tri[2]]),
            ];
            let (frame0, x0) = local_reference(&xw);
            let xy = [
                [x0[0][0], x0[0][1]],
                [x0[1][0], x0[1][1]],
                [x0[2][0], x0[2][1]],
            ];
            let n = match n_global {
                Directors::Global(n) => n,
                Directors::PerCell(ns) => ns[mesh.triangle_cell[t]],
            };
            let axes = ElementAxes::project(&frame0, &n);
            let k = section.stiffness(&axes);
            let local = LocalShellTriangle::new(xy, &k.membrane, &k.bending, k.drilling_shear)
                .map_err(|e| FemError::BadElement {
                    element: t,
                    reason: e.to_string(),
                })?;
            let eigen = EigenLoad::new(&local, axes, &section, &source);
            elements.push(CorotationalTriangle::new(*tri, &xw, local.stiffness, eigen));
        }
        let n_dofs = NODE_DOFS * mesh.n_nodes();
        let constraints = constraints(mesh.n_nodes(), supports)?;
        let fixed = constraints.fixed;
        let node_frames = constraints.frames;
        for el in elements.iter_mut() {
            if el.nodes.iter().any(|&n| node_frames[n].is_some()) {
                let block = |a: usize| {
                    let f = node_frames[el.nodes[a / 2]];
                    match (f, a % 2) {
                        (Some(f), 0) => f.translation,
                        (Some(f), _) => f.rotation,
                        (None, _) => Matrix3::identity(),
                    }
                };
                el.dof_frames = Some(std::array::from_fn(block));
            }
        }
        let mut equation = vec![None; n_dofs];
        let mut n_equations = 0;
        for (dof, eq) in equation.iter_mut().enumerate() {
            if !fixed[dof] {
                *eq = Some(n_equations);
                n_equations += 1;
            }
        }
        let mut external = vec![0.0; n_dofs];
        for l in loads {
            let (force, moment) = match node_frames[l.node] {
                Some(f) => (
                    f.translation.transpose() * l.force,
                    f.rotation.transpose() * l.moment,
                ),
                None => (l.force, l.moment),
            };
            for k in 0..3 {
                external[NODE_DOFS * l.node + k] += force[k];
                external[NODE_DOFS * l.node + 3 + k] += moment[k];
            }
        }
        Ok(ShellModel {
            mesh,
            section,
            source,
            director,
            elements,
            equation,
            node_frames,
            n_equations,
            external,
        })
    }

    pub fn n_cells(&self) -> usize {
        self.mesh.n_cells()
    }

    /// Whether the supports restrain all six rigid-body motions: the rigid modes
    /// (translations t, rotations ω: δu = ω × (x - c), δθ = ω, rotations scaled by a length)
    /// restricted to the fixed DOFs must have rank 6 (smallest eigenvalue of their Gram matrix
    /// above 1e-10 of the largest).
    pub fn restrains_rigid_motion(&self) -> bool {
        let nodes = &self.mesh.nodes;
        let n = nodes.len() as f64;
        let mut c = Vector3::zeros();
        for p in nodes {
            c += Vector3::from(*p) / n;
        }
        let scale = self.mesh.element_size.max(1e-300);
        let mut gram = nalgebra::Matrix6::<f64>::zeros();
        for (i, p) in nodes.iter().enumerate() {
            let r = (Vector3::from(*p) - c) / scale;
            for k in 0..NODE_DOFS {
                if self.equation[NODE_DOFS * i + k].is_some() {
                    continue;
                }
                // row of the 6 rigid modes at this fixed DOF
                let mut row = [0.0; 6];
                if let Some(f) = &self.node_frames[i] {
                    // the component along the frame's axis d of the mode's translation
                    // t + ω × r (δθ = ω for a rotation axis)
                    if k < 3 {
                        let d = f.translation.column(k);
                        for w in 0..3 {
                            let mut e = Vector3::zeros();
                            e[w] = 1.0;
                            row[w] = d[w];
                            row[3 + w] = e.cross(&r).dot(&d);
                        }
                    } else {
                        let d = f.rotation.column(k - 3);
                        for w in 0..3 {
                            row[3 + w] = d[w];
                        }
                    }
                } else if k < 3 {
                    row[k] = 1.0;
                    for w in 0..3 {
                        let mut e = Vector3::zeros();
                        e[w] = 1.0;
                        row[3 + w] = e.cross(&r)[k];
                    }
                } else {
                    row[k] = 1.0;
                }
                for a in 0..6 {
                    for b in 0..6 {
                        gram[(a, b)] += row[a] * row[b];
                    }
                }
            }
        }
        let eig = gram.symmetric_eigenvalues();
        let max = eig.iter().fold(0.0f64, |m, v| m.max(*v));
        let min = eig.iter().fold(f64::INFINITY, |m, v| m.min(*v));
        max > 0.0 && min > 1e-10 * max
    }

    /// Actuation scale s of each element: load factor × the field value (illumination) of
    /// its cell.
    pub fn element_scales(&self, illumination: &[f64], load_factor: f64) -> Vec<f64> {
        self.mesh
            .triangle_cell
            .iter()
            .map(|&c| load_factor * illumination[c])
            .collect()
    }
}

/// A configuration: node positions and nodal rotation tensors (from the reference).
#[derive(Debug, Clone, PartialEq)]
pub struct ShellState {
    pub positions: Vec<Vector3<f64>>,
    pub rotations: Vec<Matrix3<f64>>,
}

impl ShellState {
    /// The undeformed reference configuration.
    pub fn reference(mesh: &Mesh) -> Self {
        ShellState {
            positions: mesh.nodes.iter().map(|p| Vector3::from(*p)).collect(),
            rotations: vec![Matrix3::identity(); mesh.n_nodes()],
        }
    }

    /// Apply an increment over the equations: x ← x + α Δu, R ← exp(α Δθ) R (spatial spin),
    /// Δu = Q_u Δu_node and Δθ = Q_θ Δθ_node at a node with a frame.
    pub fn apply_increment(&mut self, model: &ShellModel, delta: &[f64], alpha: f64) {
        for n in 0..self.positions.len() {
            let mut du = Vector3::zeros();
            let mut dth = Vector3::zeros();
            for k in 0..3 {
                if let Some(eq) = model.equation[NODE_DOFS * n + k] {
                    du[k] = alpha * delta[eq];
                }
                if let Some(eq) = model.equation[NODE_DOFS * n + 3 + k] {
                    dth[k] = alpha * delta[eq];
                }
            }
            if let Some(f) = &model.node_frames[n] {
                du = f.translation * du;
                dth = f.rotation * dth;
            }
            self.positions[n] += du;
            if dth != Vector3::zeros() {
                self.rotations[n] = exp_so3(&dth) * self.rotations[n];
            }
        }
    }

    /// Displacement of node n from the reference.
    pub fn displacement(&self, mesh: &Mesh, n: usize) -> Vector3<f64> {
        self.positions[n] - Vector3::from(mesh.nodes[n])
    }
}
