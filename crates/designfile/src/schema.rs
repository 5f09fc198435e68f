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
//! - `objective.transition_penalty` (path objective): 0.
//!
//! `objective`, `constraints`, `filter` and `optimizer` are required only when
//! `illumination.kind` is `optimise` (or `optimize`).

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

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
    pub mesh: MeshSpec,
    pub material: Material,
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
    #[serde(default)]
    pub solver: Solver,
    /// The file this design was read from (not part of the JSON); relative paths in the
    /// design (`illumination.path`) are resolved against its folder.
    #[serde(skip)]
    pub source: Option<PathBuf>,
}

/// The undeformed mid-surface, in z = 0.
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
}

/// Structured mesh. Rectangle: `nx` cells along x, `ny` along y. Annulus: `nx` radial,
/// `ny` circumferential cells.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    pub nx: usize,
    pub ny: usize,
    pub element: ElementKind,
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
    pub director_deg: f64,
    pub profile: Profile,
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
/// `theta_min`, `theta_max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Edge {
    XMin,
    XMax,
    YMin,
    YMax,
    RMin,
    RMax,
    ThetaMin,
    ThetaMax,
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
    pub normal: Option<Axis>,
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
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

impl Support {
    /// The solver's support kind (its `fixed_dofs` says which DOFs are fixed). For
    /// `symmetric` the normal defaults to z.
    pub fn fem_kind(&self) -> lce_fem::model::SupportKind {
        use lce_fem::model::SupportKind as K;
        match self.kind {
            SupportKind::Clamped => K::Clamped,
            SupportKind::Pinned => K::Pinned,
            SupportKind::Free => K::Free,
            SupportKind::Symmetric => K::Symmetric {
                normal: self.normal.unwrap_or(Axis::Z).index(),
            },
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
            Probe::OnEdge { edge, .. } => Some(*edge),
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
}

/// What the optimisation aims at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Objective {
    /// Minimise |x_probe - target|^2 / L^2.
    Position { probe: String, target: Vec3 },
    /// Maximise the mean displacement of an edge along `direction`.
    TipDisplacement { edge: Edge, direction: Vec3 },
    /// A sequence of targets, one pattern each, warm-started.
    Path {
        probe: String,
        targets: Vec<Vec3>,
        #[serde(default)]
        transition_penalty: f64,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraints {
    /// S in sum(I_e A_e)/sum(A_e) <= S.
    pub illuminated_fraction_max: f64,
    /// Optional bound on the non-discreteness 4/n sum I_e (1 - I_e) of the final pattern,
    /// imposed by MMA at the final beta (absent: no bound).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub non_discreteness_max: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Filter {
    /// Radius of the linear hat density filter.
    pub radius: f64,
    #[serde(default)]
    pub projection: Projection,
}

/// Smoothed Heaviside projection; beta is raised by continuation up to `beta_max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Projection {
    pub eta: f64,
    pub beta_max: f64,
}

impl Default for Projection {
    fn default() -> Self {
        Projection {
            eta: 0.5,
            beta_max: 16.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Optimizer {
    pub method: OptimizerMethod,
    pub max_iterations: usize,
    pub tolerance: f64,
    pub move_limit: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimizerMethod {
    Mma,
    Oc,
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
        }
    }
}

impl Edge {
    pub fn as_str(self) -> &'static str {
        match self {
            Edge::XMin => "x_min",
            Edge::XMax => "x_max",
            Edge::YMin => "y_min",
            Edge::YMax => "y_max",
            Edge::RMin => "r_min",
            Edge::RMax => "r_max",
            Edge::ThetaMin => "theta_min",
            Edge::ThetaMax => "theta_max",
        }
    }
}

impl fmt::Display for Edge {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Geometry {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Geometry::Rectangle { .. } => "rectangle",
            Geometry::Annulus { .. } => "annulus",
        }
    }

    pub fn thickness(&self) -> f64 {
        match self {
            Geometry::Rectangle { thickness, .. } | Geometry::Annulus { thickness, .. } => {
                *thickness
            }
        }
    }

    /// The edges this geometry has.
    pub fn edges(&self) -> &'static [Edge] {
        match self {
            Geometry::Rectangle { .. } => &[Edge::XMin, Edge::XMax, Edge::YMin, Edge::YMax],
            Geometry::Annulus { .. } => &[Edge::RMin, Edge::RMax, Edge::ThetaMin, Edge::ThetaMax],
        }
    }

    pub fn has_edge(&self, e: Edge) -> bool {
        self.edges().contains(&e)
    }

    /// L of the position objective: `length` (rectangle) or `outer_radius` (annulus).
    pub fn length_scale(&self) -> f64 {
        match self {
            Geometry::Rectangle { length, .. } => *length,
            Geometry::Annulus { outer_radius, .. } => *outer_radius,
        }
    }
}

impl Profile {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Profile::Exponential { .. } => "exponential",
            Profile::Linear {} => "linear",
            Profile::Uniform {} => "uniform",
            Profile::Gradient {} => "gradient",
        }
    }

    /// The solver's profile (its `moments` are the closed-form thickness integrals).
    pub fn to_fem(&self) -> lce_fem::section::PenetrationProfile {
        use lce_fem::section::PenetrationProfile as P;
        match *self {
            Profile::Exponential { penetration_depth } => P::Exponential { penetration_depth },
            Profile::Linear {} => P::Linear,
            Profile::Uniform {} => P::Uniform,
            Profile::Gradient {} => P::Gradient,
        }
    }
}

impl Illumination {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Illumination::Optimise {} => "optimise",
            Illumination::Uniform { .. } => "uniform",
            Illumination::Rects { .. } => "rects",
            Illumination::File { .. } => "file",
        }
    }
    pub fn is_optimise(&self) -> bool {
        matches!(self, Illumination::Optimise {})
    }
}

impl Objective {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Objective::Position { .. } => "position",
            Objective::TipDisplacement { .. } => "tip_displacement",
            Objective::Path { .. } => "path",
        }
    }
}

impl Design {
    /// Number of elements of the structured mesh.
    pub fn n_elements(&self) -> usize {
        let cells = self.mesh.nx * self.mesh.ny;
        match self.mesh.element {
            ElementKind::Tri => 2 * cells,
            ElementKind::Quad => cells,
        }
    }

    /// Number of nodes of the structured mesh (a 360-degree annulus keeps both slit edges).
    pub fn n_nodes(&self) -> usize {
        (self.mesh.nx + 1) * (self.mesh.ny + 1)
    }
}
