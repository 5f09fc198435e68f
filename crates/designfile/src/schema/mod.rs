//! The structure of a design file (docs/design-files.md): serde types that mirror it field
//! for field, with the defaults of the optional fields and the names of their kinds.
//!
//! Every struct rejects unknown fields. Defaults (documented in docs/design-files.md):
//! - `loads`: none;
//! - `solver`: `load_steps` 10, `newton_tolerance` 1e-8, `max_newton_iterations` 25,
//!   `line_search` true, `min_step` 1e-4 (the smallest load-factor increment that automatic
//!   step cutting may reach, as a fraction of the full load), `secant_steps` 6 and
//!   `secant_window` 1e-4 (the secant-accelerated chord steps of docs/theory.md §6),
//!   `coarse_start` true (the coarse-mesh start of cold solves, same section);
//! - `filter.projection`: `eta` 0.5, `beta_max` 16;
//! - `objective.transition_penalty` (path objective): 0;
//! - `thermal.heat.fixed`: none; `thermal.order.smoothing`: none (the sharp jump);
//! - `actuation`: required unless the design has a `thermal` section, absent then (its
//!   types in `crate::thermal`).
//!
//! `objective`, `constraints`, `filter` and `optimizer` are required only when
//! `illumination.kind` is `optimise` (or `optimize`).

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

pub use crate::normal::{Axis, Normal};

mod optimisation;
mod path_following;
pub use optimisation::*;
pub use path_following::PathFollowing;

/// A point or vector in the design's units.
pub type Vec3 = [f64; 3];

/// A design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Names the default output folder `out/<name>/`.
    pub name: String,
    /// Free text, ignored by the tool.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub geometry: Geometry,
    /// Required for the structured kinds, not given for `gmsh` and `honeycomb` (whose
    /// meshes come from the file or the honeycomb's own fields); absent, it is
    /// [`MeshSpec::default`] with `given` false.
    #[serde(
        default,
        deserialize_with = "given_mesh",
        skip_serializing_if = "MeshSpec::is_absent"
    )]
    pub mesh: MeshSpec,
    pub material: Material,
    /// The light's strain; required unless the design has a `thermal` section (and not
    /// given then). Absent, it is [`Actuation::default`] with `given` false.
    #[serde(
        default,
        deserialize_with = "crate::thermal::given_actuation",
        skip_serializing_if = "Actuation::is_absent"
    )]
    pub actuation: Actuation,
    pub supports: Vec<Support>,
    #[serde(default)]
    pub loads: Vec<Load>,
    pub probes: BTreeMap<String, Probe>,
    pub illumination: Illumination,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<Objective>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constraints: Option<Constraints>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub filter: Option<Filter>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimizer: Option<Optimizer>,
    /// The design domain of an optimisation (absent: every cell is a design variable).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<Domain>,
    #[serde(default)]
    pub solver: Solver,
    /// The thermal route (docs/design-files.md, "thermal"): the strain from the temperature
    /// of the absorbed light instead of `actuation`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal: Option<crate::thermal::Thermal>,
    /// A motion in time (docs/design-files.md, "dynamics"): inertia, gravity, a light
    /// schedule and a rigid floor, run by `lce-design dynamics`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<crate::dynamics::DynamicsSection>,
    /// The file this design was read from (not part of the JSON); relative paths in the
    /// design (`illumination.path`) are resolved against its folder.
    #[serde(skip)]
    pub source: Option<PathBuf>,
    /// The generated mesh of a curved or honeycomb geometry, built on first use (not part
    /// of the JSON).
    #[serde(skip)]
    pub shell: crate::shell::ShellCache,
}

/// The undeformed mid-surface: flat in z = 0 (rectangle, annulus, honeycomb), curved
/// (cylinder, hemisphere) or read from a Gmsh file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Geometry {
    /// x from 0 to `length`, y from 0 to `width`.
    Rectangle {
        length: f64,
        width: f64,
        thickness: f64,
    },
    /// Centred at the origin, r from `inner_radius` to `outer_radius`, angle from 0 to
    /// `angle_deg` (360: a slit ring with two coincident slit edges).
    Annulus {
        inner_radius: f64,
        outer_radius: f64,
        angle_deg: f64,
        thickness: f64,
    },
    /// A cylindrical band about z of `radius`, z from 0 to `length`, angle from 0 to
    /// `angle_deg` (360: a closed band with one seam).
    Cylinder {
        radius: f64,
        length: f64,
        angle_deg: f64,
        thickness: f64,
    },
    /// A hemisphere of `radius` centred at the origin, pole on +z, with a polar hole of
    /// colatitude `hole_deg`, longitude from 0 to `angle_deg` (360: whole).
    Hemisphere {
        radius: f64,
        hole_deg: f64,
        angle_deg: f64,
        thickness: f64,
    },
    /// The rectangle x in [0, `length`], y in [0, `width`] perforated by regular hexagonal
    /// holes with walls `wall` wide: either `pitch` or the counts `along` and `across`.
    Honeycomb {
        length: f64,
        width: f64,
        wall: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pitch: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        along: Option<usize>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        across: Option<usize>,
        /// Layers of triangles across each half wall (default 2).
        #[serde(default = "default_layers")]
        layers: usize,
        thickness: f64,
    },
    /// A Gmsh MSH 4.1 file, relative to the design file's folder; its physical groups are
    /// the named sets.
    Gmsh {
        path: PathBuf,
        thickness: f64,
        /// The mesh read from `path` by the resolution stage (not part of the JSON).
        #[serde(skip)]
        imported: ImportedShell,
    },
}

fn default_layers() -> usize {
    2
}

/// The mesh a `gmsh` geometry read (shared by the clones of the design); designs compare
/// equal whatever their imported meshes.
#[derive(Debug, Clone, Default)]
pub struct ImportedShell(pub Option<std::sync::Arc<lce_fem::mesh::Mesh>>);

impl PartialEq for ImportedShell {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

fn given_mesh<'de, D: Deserializer<'de>>(d: D) -> Result<MeshSpec, D::Error> {
    let mut m = MeshSpec::deserialize(d)?;
    m.given = true;
    Ok(m)
}

/// Structured mesh. Rectangle: `nx` cells along x, `ny` along y. Annulus: `nx` radial,
/// `ny` circumferential cells. Cylinder: `nx` axial, `ny` circumferential. Hemisphere: `nx`
/// meridional, `ny` circumferential.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    pub nx: usize,
    pub ny: usize,
    pub element: ElementKind,
    /// Whether the design file gives the mesh (not part of the JSON).
    #[serde(skip)]
    pub given: bool,
}

impl Default for MeshSpec {
    /// The mesh of a design that gives none: no cells.
    fn default() -> Self {
        MeshSpec {
            nx: 0,
            ny: 0,
            element: ElementKind::Tri,
            given: false,
        }
    }
}

impl MeshSpec {
    pub fn is_absent(&self) -> bool {
        !self.given
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    /// 3-node triangles, each cell split in two.
    Tri,
    /// 4-node quadrilaterals.
    Quad,
}

/// Linear elastic, isotropic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub young: f64,
    pub poisson: f64,
}

/// Illumination-to-strain model (docs/theory.md §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Actuation {
    pub strain_parallel: f64,
    pub strain_perpendicular: f64,
    /// The director's angle from x in the xy plane; NaN when the file gives `director`
    /// instead (JSON has no NaN, so NaN means absent).
    #[serde(default = "absent_angle", skip_serializing_if = "is_absent_angle")]
    pub director_deg: f64,
    /// A global direction [dx, dy, dz], projected on each element's plane, instead of
    /// `director_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub director: Option<Vec3>,
    /// A CSV file of one direction per element (relative to the design file's folder),
    /// instead of `director_deg` or `director`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub director_file: Option<PathBuf>,
    pub profile: Profile,
    /// Whether the design file gives the actuation (not part of the JSON).
    #[serde(skip)]
    pub given: bool,
    /// The directions `director_file` gives, read by the resolution stage (not JSON).
    #[serde(skip)]
    pub cell_directors: crate::director::CellDirectors,
}

pub(crate) fn absent_angle() -> f64 {
    f64::NAN
}

fn is_absent_angle(v: &f64) -> bool {
    v.is_nan()
}

/// Through-thickness profile f(zeta) of the spontaneous strain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Profile {
    /// f = exp(-(h/2 - zeta)/d).
    Exponential { penetration_depth: f64 },
    /// f = 1/2 + zeta/h.
    Linear {},
    /// f = 1.
    Uniform {},
    /// f = 2 zeta/h.
    Gradient {},
}

/// Shell edges. Rectangle: `x_min`, `x_max`, `y_min`, `y_max`; annulus: `r_min`, `r_max`,
/// `theta_min`, `theta_max`; any other name is a node set of the mesh (`Named`: the
/// cylinder's `z_min`, the hemisphere's `hole`, a Gmsh physical group, ...).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Edge {
    XMin,
    XMax,
    YMin,
    YMax,
    RMin,
    RMax,
    ThetaMin,
    ThetaMax,
    Named(String),
}

impl Edge {
    /// The edge of a name: one of the structured edges, else a named node set.
    pub fn from_name(name: &str) -> Edge {
        match name {
            "x_min" => Edge::XMin,
            "x_max" => Edge::XMax,
            "y_min" => Edge::YMin,
            "y_max" => Edge::YMax,
            "r_min" => Edge::RMin,
            "r_max" => Edge::RMax,
            "theta_min" => Edge::ThetaMin,
            "theta_max" => Edge::ThetaMax,
            other => Edge::Named(other.to_string()),
        }
    }
}

impl Serialize for Edge {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for Edge {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Ok(Edge::from_name(&name))
    }
}

/// A support on an edge (`edge`) or at the node nearest to a point (`node`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<Edge>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<Vec3>,
    pub kind: SupportKind,
    /// The normal of the symmetry plane, for `kind: symmetric` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<Normal>,
    /// The fixed degrees of freedom, for `kind: fixed` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dofs: Option<Vec<Dof>>,
}

/// A nodal degree of freedom: a translation or a rotation about a global axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    Ux,
    Uy,
    Uz,
    Rx,
    Ry,
    Rz,
}

impl Dof {
    /// Its place among a node's DOFs (ux, uy, uz, θx, θy, θz).
    pub fn index(self) -> usize {
        self as usize
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SupportKind {
    /// All six degrees of freedom fixed.
    Clamped,
    /// The three translations fixed.
    Pinned,
    /// Nothing fixed (documents an edge, changes nothing).
    Free,
    /// Symmetry plane with normal `normal`: the translation along the normal and the two
    /// rotations about the in-plane axes fixed.
    #[serde(alias = "symmetry")]
    Symmetric,
    /// The DOFs listed in `dofs` fixed.
    Fixed,
}

impl Support {
    /// The solver's support kind (its `fixed_dofs` says which DOFs are fixed). For
    /// `symmetric` the normal defaults to z; a normal along a global axis gives the support
    /// of that axis, any other a symmetry plane in a nodal frame (docs/theory.md §6).
    pub fn fem_kind(&self) -> lce_fem::model::SupportKind {
        use lce_fem::model::SupportKind as K;
        match self.kind {
            SupportKind::Clamped => K::Clamped,
            SupportKind::Pinned => K::Pinned,
            SupportKind::Free => K::Free,
            SupportKind::Symmetric => {
                let normal = self.normal.unwrap_or(Normal::Axis(Axis::Z));
                match normal.axis() {
                    Some(a) => K::Symmetric { normal: a.index() },
                    None => K::SymmetryPlane {
                        normal: normal.vector(),
                    },
                }
            }
            SupportKind::Fixed => {
                let mut f = [false; 6];
                for d in self.dofs.iter().flatten() {
                    f[d.index()] = true;
                }
                K::Fixed(f)
            }
        }
    }
}

/// Structural loads; they scale with the load factor together with the illumination.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Load {
    /// Total moment, spread over the edge.
    EdgeMoment { edge: Edge, moment: Vec3 },
    /// Total force, spread over the edge.
    EdgeForce { edge: Edge, force: Vec3 },
    /// A force at the node nearest to `at`.
    PointForce { at: Vec3, force: Vec3 },
    /// The self-weight: density ρ (mass per volume) under the acceleration g (global
    /// components), in the design's consistent units, lumped to the nodes.
    Gravity { density: f64, acceleration: Vec3 },
}

/// A named point of the undeformed mid-surface: `[x, y, z]` (nearest node) or
/// `{"at": [x, y, z], "edge": "theta_max"}` (nearest node among that edge's nodes).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Probe {
    Point(Vec3),
    OnEdge { at: Vec3, edge: Edge },
}

impl Probe {
    pub fn point(&self) -> Vec3 {
        match self {
            Probe::Point(p) => *p,
            Probe::OnEdge { at, .. } => *at,
        }
    }
    pub fn edge(&self) -> Option<Edge> {
        match self {
            Probe::Point(_) => None,
            Probe::OnEdge { edge, .. } => Some(edge.clone()),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProbeOnEdge {
    at: Vec3,
    edge: Edge,
}

impl<'de> Deserialize<'de> for Probe {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct ProbeVisitor;
        impl<'de> Visitor<'de> for ProbeVisitor {
            type Value = Probe;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a point [x, y, z] or {\"at\": [x, y, z], \"edge\": EDGE}")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Probe, A::Error> {
                let p = Vec3::deserialize(de::value::SeqAccessDeserializer::new(seq))?;
                Ok(Probe::Point(p))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Probe, A::Error> {
                let p = ProbeOnEdge::deserialize(de::value::MapAccessDeserializer::new(map))?;
                Ok(Probe::OnEdge {
                    at: p.at,
                    edge: p.edge,
                })
            }
        }
        d.deserialize_any(ProbeVisitor)
    }
}

/// Where the light falls.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Illumination {
    /// The design variables decide (`optimize` is accepted too).
    #[serde(alias = "optimize")]
    Optimise {},
    /// The same level on every element.
    Uniform { level: f64 },
    /// Level 1 for elements whose centroid lies in one of the rectangles [x0, y0, x1, y1].
    Rects { rects: Vec<[f64; 4]> },
    /// A pattern.csv, relative to the design file's folder.
    File { path: PathBuf },
    /// `level` on the cells of the named element sets (a Gmsh physical surface, the
    /// honeycomb's `walls` or `solid`), each whole or restricted to an x-range, 0 elsewhere.
    Regions {
        regions: Vec<Region>,
        #[serde(default = "full_level")]
        level: f64,
    },
}

/// An element set of `regions` illumination: its name (all its cells), or
/// `{"set": NAME, "x": [x0, x1]}`, its cells whose centroid has x0 ≤ x ≤ x1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    deny_unknown_fields,
    expecting = "an element set's name, or {\"set\": NAME, \"x\": [x0, x1]}"
)]
pub enum Region {
    Set(String),
    Within { set: String, x: [f64; 2] },
}

impl Region {
    /// The element set's name.
    pub fn name(&self) -> &str {
        match self {
            Region::Set(name) | Region::Within { set: name, .. } => name,
        }
    }

    /// The x-range its cells' centroids are restricted to, if any.
    pub fn x_range(&self) -> Option<[f64; 2]> {
        match self {
            Region::Set(_) => None,
            Region::Within { x, .. } => Some(*x),
        }
    }
}

fn full_level() -> f64 {
    1.0
}

/// Newton-Raphson settings, all optional.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Solver {
    /// Number of equal load-factor increments from 0 to 1 (default 10).
    pub load_steps: usize,
    /// Relative residual tolerance (default 1e-8).
    pub newton_tolerance: f64,
    /// Per load step, before the step is cut (default 25).
    pub max_newton_iterations: usize,
    /// Backtracking line search on the residual norm (default true).
    pub line_search: bool,
    /// Smallest load-factor increment that step cutting may reach (default 1e-4).
    pub min_step: f64,
    /// Secant-accelerated chord steps allowed after a Newton step, 0 to 50 (default 6; 0
    /// turns them off).
    pub secant_steps: usize,
    /// Relative residual below which those steps are tried, in (0, 1) (default 1e-4).
    pub secant_window: f64,
    /// Start cold solves from the equilibrium on a mesh with half the cells in each
    /// direction (docs/theory.md §6), where the mesh halves (default true).
    pub coarse_start: bool,
    /// The path following of `simulate` (docs/design-files.md): absent, load stepping.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path_following: Option<PathFollowing>,
}

impl Default for Solver {
    fn default() -> Self {
        Solver {
            load_steps: 10,
            newton_tolerance: 1e-8,
            max_newton_iterations: 25,
            line_search: true,
            min_step: 1e-4,
            secant_steps: 6,
            secant_window: 1e-4,
            coarse_start: true,
            path_following: None,
        }
    }
}
