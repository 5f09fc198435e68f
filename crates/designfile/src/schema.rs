//! The design file (SPEC §3): serde structures that mirror it field for field, its loading
//! with messages that name the file, the dotted field path and the allowed range, its
//! validation, a human summary for `lce-design check`, and the `pattern.csv` format.
//!
//! Every struct rejects unknown fields. Defaults (documented in `docs/`):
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
use std::collections::{BTreeMap, HashSet};
use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};

/// A point or vector in the design's units.
pub type Vec3 = [f64; 3];

/// The largest mesh accepted (elements), to keep a typo from exhausting memory.
pub const MAX_ELEMENTS: u64 = 4_000_000;

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// Everything that can be wrong with a design file or a pattern file. The messages always
/// start with the file; field errors name the dotted field path.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// The file cannot be read.
    #[error("{}: cannot read the file: {source}", file.display())]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Not valid JSON (or a number JSON cannot hold).
    #[error("{}:{line}:{column}: invalid JSON{}: {msg}", file.display(), near(path))]
    Syntax {
        file: PathBuf,
        line: usize,
        column: usize,
        /// Dotted path of the value being read when the error happened ("" at the top).
        path: String,
        msg: String,
    },
    /// Valid JSON that does not fit the design structure: unknown or missing field, wrong
    /// type, unknown `kind`.
    #[error("{}:{line}:{column}: {}: {msg}", file.display(), at(path))]
    Schema {
        file: PathBuf,
        line: usize,
        column: usize,
        /// Dotted path of the enclosing object or the offending field ("" at the top).
        path: String,
        msg: String,
    },
    /// A value outside its allowed range, or an inconsistency between fields.
    #[error("{}: field '{field}': {msg}", file.display())]
    Invalid {
        file: PathBuf,
        field: String,
        msg: String,
    },
    /// A problem in a `pattern.csv` file (line numbers from 1).
    #[error("{}{}: {msg}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Pattern {
        file: PathBuf,
        line: Option<usize>,
        msg: String,
    },
}

fn near(path: &str) -> String {
    if path.is_empty() {
        String::new()
    } else {
        format!(" in field '{path}'")
    }
}

fn at(path: &str) -> String {
    if path.is_empty() {
        "top level".to_string()
    } else {
        format!("field '{path}'")
    }
}

impl DesignError {
    /// The file the error is about.
    pub fn file(&self) -> &Path {
        match self {
            DesignError::Io { file, .. }
            | DesignError::Syntax { file, .. }
            | DesignError::Schema { file, .. }
            | DesignError::Invalid { file, .. }
            | DesignError::Pattern { file, .. } => file,
        }
    }

    /// The dotted field path, when the error is about a field.
    pub fn field(&self) -> Option<&str> {
        match self {
            DesignError::Syntax { path, .. } | DesignError::Schema { path, .. } => {
                Some(path.as_str())
            }
            DesignError::Invalid { field, .. } => Some(field.as_str()),
            _ => None,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The design structures
// ---------------------------------------------------------------------------------------------

/// A design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Names the default output folder `out/<name>/`.
    pub name: String,
    /// Free text, ignored by the tool (an extension of SPEC §3).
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

/// Illumination-to-strain model (SPEC §1).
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

// ---------------------------------------------------------------------------------------------
// Geometry helpers
// ---------------------------------------------------------------------------------------------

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

    /// Bounding box of the undeformed shell in the xy plane: [x0, y0, x1, y1].
    pub fn bounds(&self) -> [f64; 4] {
        match self {
            Geometry::Rectangle { length, width, .. } => [0.0, 0.0, *length, *width],
            Geometry::Annulus {
                inner_radius,
                outer_radius,
                angle_deg,
                ..
            } => {
                let a = angle_deg.to_radians();
                let mut pts = vec![
                    [*inner_radius, 0.0],
                    [*outer_radius, 0.0],
                    [inner_radius * a.cos(), inner_radius * a.sin()],
                    [outer_radius * a.cos(), outer_radius * a.sin()],
                ];
                for k in 1..4 {
                    let t = k as f64 * std::f64::consts::FRAC_PI_2;
                    if t <= a {
                        pts.push([outer_radius * t.cos(), outer_radius * t.sin()]);
                    }
                }
                let mut b = [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ];
                for p in pts {
                    b[0] = b[0].min(p[0]);
                    b[1] = b[1].min(p[1]);
                    b[2] = b[2].max(p[0]);
                    b[3] = b[3].max(p[1]);
                }
                b
            }
        }
    }

    /// Area of the undeformed mid-surface.
    pub fn area(&self) -> f64 {
        match self {
            Geometry::Rectangle { length, width, .. } => length * width,
            Geometry::Annulus {
                inner_radius,
                outer_radius,
                angle_deg,
                ..
            } => 0.5 * angle_deg.to_radians() * (outer_radius.powi(2) - inner_radius.powi(2)),
        }
    }

    /// Distance in the xy plane from (x, y) to the shell (0 inside).
    pub fn distance_in_plane(&self, x: f64, y: f64) -> f64 {
        match self {
            Geometry::Rectangle { length, width, .. } => {
                let dx = (-x).max(x - length).max(0.0);
                let dy = (-y).max(y - width).max(0.0);
                dx.hypot(dy)
            }
            Geometry::Annulus {
                inner_radius: ri,
                outer_radius: ro,
                angle_deg,
                ..
            } => {
                let a = angle_deg.to_radians();
                let r = x.hypot(y);
                let t = polar_angle(x, y);
                if t <= a + 1e-12 || r == 0.0 {
                    if r == 0.0 {
                        return *ri;
                    }
                    (ri - r).max(r - ro).max(0.0)
                } else {
                    let d0 = dist_to_segment([x, y], [*ri, 0.0], [*ro, 0.0]);
                    let d1 = dist_to_segment(
                        [x, y],
                        [ri * a.cos(), ri * a.sin()],
                        [ro * a.cos(), ro * a.sin()],
                    );
                    d0.min(d1)
                }
            }
        }
    }

    /// Distance in the xy plane from (x, y) to an edge of this geometry (None if the
    /// geometry has no such edge).
    pub fn distance_to_edge(&self, edge: Edge, x: f64, y: f64) -> Option<f64> {
        if !self.has_edge(edge) {
            return None;
        }
        let p = [x, y];
        Some(match self {
            Geometry::Rectangle {
                length: l,
                width: w,
                ..
            } => match edge {
                Edge::XMin => dist_to_segment(p, [0.0, 0.0], [0.0, *w]),
                Edge::XMax => dist_to_segment(p, [*l, 0.0], [*l, *w]),
                Edge::YMin => dist_to_segment(p, [0.0, 0.0], [*l, 0.0]),
                _ => dist_to_segment(p, [0.0, *w], [*l, *w]),
            },
            Geometry::Annulus {
                inner_radius: ri,
                outer_radius: ro,
                angle_deg,
                ..
            } => {
                let a = angle_deg.to_radians();
                match edge {
                    Edge::ThetaMin => dist_to_segment(p, [*ri, 0.0], [*ro, 0.0]),
                    Edge::ThetaMax => dist_to_segment(
                        p,
                        [ri * a.cos(), ri * a.sin()],
                        [ro * a.cos(), ro * a.sin()],
                    ),
                    _ => {
                        let rad = if edge == Edge::RMin { *ri } else { *ro };
                        let t = polar_angle(x, y);
                        if t <= a + 1e-12 {
                            (x.hypot(y) - rad).abs()
                        } else {
                            let e0 = (x - rad).hypot(y);
                            let e1 = (x - rad * a.cos()).hypot(y - rad * a.sin());
                            e0.min(e1)
                        }
                    }
                }
            }
        })
    }
}

/// Angle of (x, y) in [0, 2 pi).
fn polar_angle(x: f64, y: f64) -> f64 {
    let t = y.atan2(x);
    if t < 0.0 {
        t + std::f64::consts::TAU
    } else {
        t
    }
}

fn dist_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - s * dx).hypot(p[1] - a[1] - s * dy)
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

    /// The larger side of a mesh cell (annulus: radial size or outer arc length).
    pub fn element_size(&self) -> f64 {
        element_size(&self.geometry, &self.mesh)
    }

    /// The folder relative paths of the design are resolved against.
    pub fn base_dir(&self) -> PathBuf {
        match self.source.as_ref().and_then(|s| s.parent()) {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    /// `p` resolved against the design file's folder (absolute paths stay as they are).
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base_dir().join(p)
        }
    }

    /// The resolved path of a `file` illumination.
    pub fn illumination_file(&self) -> Option<PathBuf> {
        match &self.illumination {
            Illumination::File { path } => Some(self.resolve(path)),
            _ => None,
        }
    }

    /// Checks every range and cross-reference; `file` names the design in messages and
    /// is the base for relative paths (a `file` illumination is read and checked).
    pub fn validate(&self, file: &Path) -> Result<(), DesignError> {
        validate(self, file)
    }

    /// A human summary for `lce-design check`.
    pub fn describe(&self) -> String {
        describe(self)
    }
}

fn element_size(g: &Geometry, m: &MeshSpec) -> f64 {
    let nx = m.nx.max(1) as f64;
    let ny = m.ny.max(1) as f64;
    match g {
        Geometry::Rectangle { length, width, .. } => (length / nx).max(width / ny),
        Geometry::Annulus {
            inner_radius,
            outer_radius,
            angle_deg,
            ..
        } => ((outer_radius - inner_radius) / nx).max(outer_radius * angle_deg.to_radians() / ny),
    }
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

/// Reads, parses and validates a design file.
pub fn load_design(path: &Path) -> Result<Design, DesignError> {
    let text = std::fs::read_to_string(path).map_err(|e| DesignError::Io {
        file: path.to_path_buf(),
        source: e,
    })?;
    parse_design(&text, path)
}

/// Parses and validates design text; `file` is used in messages and to resolve relative
/// paths (it need not exist unless the design refers to a pattern file).
pub fn parse_design(text: &str, file: &Path) -> Result<Design, DesignError> {
    let mut design = parse_json(text, file)?;
    design.source = Some(file.to_path_buf());
    validate(&design, file)?;
    Ok(design)
}

fn parse_json(text: &str, file: &Path) -> Result<Design, DesignError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let result: Result<Design, _> = serde_path_to_error::deserialize(&mut de);
    let design = match result {
        Ok(d) => d,
        Err(e) => {
            let mut segments: Vec<String> = e.path().iter().map(segment_string).collect();
            while segments.last().map(|s| s.as_str()) == Some("?") {
                segments.pop();
            }
            // For an unknown field the path ends at the unknown field itself: name the
            // enclosing object instead (the message names the field).
            // (Objects read through a tagged enum are buffered first; their path already ends
            // at the enclosing object.)
            let msg = e.inner().to_string();
            if let Some(rest) = msg.strip_prefix("unknown field `") {
                let name = rest.split('`').next().unwrap_or("");
                if segments.last().map(|s| s.as_str()) == Some(name) {
                    segments.pop();
                }
            }
            return Err(json_error(e.inner(), join_path(&segments), text, file));
        }
    };
    de.end()
        .map_err(|e| json_error(&e, String::new(), text, file))?;
    Ok(design)
}

fn segment_string(s: &serde_path_to_error::Segment) -> String {
    use serde_path_to_error::Segment;
    match s {
        Segment::Seq { index } => format!("[{index}]"),
        Segment::Map { key } => key.clone(),
        Segment::Enum { variant } => variant.clone(),
        Segment::Unknown => "?".to_string(),
    }
}

fn join_path(segments: &[String]) -> String {
    let mut out = String::new();
    for s in segments {
        if !out.is_empty() && !s.starts_with('[') {
            out.push('.');
        }
        out.push_str(s);
    }
    out
}

fn json_error(e: &serde_json::Error, path: String, text: &str, file: &Path) -> DesignError {
    use serde_json::error::Category;
    let full = e.to_string();
    // serde_json appends " at line L column C"; we print the position ourselves.
    let mut msg = match full.rfind(" at line ") {
        Some(i) if e.line() > 0 => full[..i].to_string(),
        _ => full.clone(),
    };
    let line_text = text.lines().nth(e.line().saturating_sub(1)).unwrap_or("");
    let non_finite_word = ["NaN", "Infinity", "inf"]
        .iter()
        .any(|w| line_text.contains(w));
    match e.classify() {
        Category::Syntax | Category::Eof | Category::Io => {
            if msg.contains("number out of range") {
                msg.push_str(" (numbers must be finite, at most about 1.8e308 in magnitude)");
            } else if non_finite_word && msg.starts_with("expected value") {
                msg.push_str(
                    " (NaN and Infinity are not JSON numbers: every number must be finite)",
                );
            }
            DesignError::Syntax {
                file: file.to_path_buf(),
                line: e.line(),
                column: e.column(),
                path,
                msg,
            }
        }
        Category::Data => {
            msg = msg
                .replace("expected usize", "expected a whole number >= 0")
                .replace("expected f64", "expected a number");
            if msg.starts_with("invalid type: string") && non_finite_word {
                msg.push_str(" (NaN and infinities are not allowed: every number must be finite)");
            }
            DesignError::Schema {
                file: file.to_path_buf(),
                line: e.line(),
                column: e.column(),
                path,
                msg,
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

struct Checker<'a> {
    file: &'a Path,
}

type Check = Result<(), DesignError>;

impl Checker<'_> {
    fn err(&self, field: impl Into<String>, msg: impl Into<String>) -> DesignError {
        DesignError::Invalid {
            file: self.file.to_path_buf(),
            field: field.into(),
            msg: msg.into(),
        }
    }
    fn fail(&self, field: impl Into<String>, msg: impl Into<String>) -> Check {
        Err(self.err(field, msg))
    }
    fn finite(&self, field: &str, v: f64) -> Check {
        if v.is_finite() {
            Ok(())
        } else {
            self.fail(field, format!("must be a finite number (got {v})"))
        }
    }
    fn positive(&self, field: &str, v: f64) -> Check {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(())
        } else {
            self.fail(field, format!("must be > 0 (got {v})"))
        }
    }
    /// A finite fraction in (0, 1], or in (0, 1) when `open` (1 excluded).
    fn fraction(&self, field: &str, v: f64, open: bool) -> Check {
        self.finite(field, v)?;
        let (ok, range) = if open {
            (v > 0.0 && v < 1.0, "(0, 1)")
        } else {
            (v > 0.0 && v <= 1.0, "(0, 1]")
        };
        if ok {
            Ok(())
        } else {
            self.fail(field, format!("must be in {range} (got {})", num(v)))
        }
    }
    fn vec3(&self, field: &str, v: &Vec3) -> Check {
        for (i, c) in v.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *c)?;
        }
        Ok(())
    }
    fn count(&self, field: &str, v: usize, min: usize) -> Check {
        if v >= min {
            Ok(())
        } else {
            self.fail(field, format!("must be >= {min} (got {v})"))
        }
    }
    fn edge(&self, field: &str, g: &Geometry, e: Edge) -> Check {
        if g.has_edge(e) {
            Ok(())
        } else {
            let names: Vec<&str> = g.edges().iter().map(|e| e.as_str()).collect();
            self.fail(
                field,
                format!(
                    "edge '{e}' does not exist on {} (its edges are {})",
                    match g {
                        Geometry::Rectangle { .. } => "a rectangle",
                        Geometry::Annulus { .. } => "an annulus",
                    },
                    names.join(", ")
                ),
            )
        }
    }
    /// A point of the undeformed mid-surface: within one element size of the shell in the
    /// plane, and |z| <= max(element size, thickness).
    fn on_shell(&self, field: &str, what: &str, g: &Geometry, h_e: f64, p: &Vec3) -> Check {
        self.vec3(field, p)?;
        let d = g.distance_in_plane(p[0], p[1]);
        let zmax = h_e.max(g.thickness());
        if d > h_e {
            return self.fail(
                field,
                format!(
                    "{what} [{}, {}, {}] lies {} outside the {} in the xy plane, more than one \
                     element size ({}): it must lie on the undeformed shell",
                    num(p[0]),
                    num(p[1]),
                    num(p[2]),
                    sig(d),
                    g.kind_name(),
                    sig(h_e)
                ),
            );
        }
        if p[2].abs() > zmax {
            return self.fail(
                field,
                format!(
                    "{what} [{}, {}, {}] lies {} off the mid-surface z = 0 (at most {} \
                     allowed): it must lie on the undeformed shell",
                    num(p[0]),
                    num(p[1]),
                    num(p[2]),
                    sig(p[2].abs()),
                    sig(zmax)
                ),
            );
        }
        Ok(())
    }
}

fn validate(d: &Design, file: &Path) -> Check {
    let c = Checker { file };

    // name: it names the output folder out/<name>/.
    if d.name.trim().is_empty() {
        return c.fail(
            "name",
            "must not be empty (it names the output folder out/<name>/)",
        );
    }
    if d.name.contains(['/', '\\'])
        || d.name == "."
        || d.name == ".."
        || d.name.chars().any(char::is_control)
    {
        return c.fail(
            "name",
            format!(
                "'{}' cannot name a folder: no '/', '\\', control characters, '.' or '..'",
                d.name
            ),
        );
    }

    // geometry
    match &d.geometry {
        Geometry::Rectangle {
            length,
            width,
            thickness,
        } => {
            c.positive("geometry.length", *length)?;
            c.positive("geometry.width", *width)?;
            c.positive("geometry.thickness", *thickness)?;
        }
        Geometry::Annulus {
            inner_radius,
            outer_radius,
            angle_deg,
            thickness,
        } => {
            c.positive("geometry.inner_radius", *inner_radius)?;
            c.positive("geometry.outer_radius", *outer_radius)?;
            if inner_radius >= outer_radius {
                return c.fail(
                    "geometry.inner_radius",
                    format!(
                        "must be < geometry.outer_radius (got inner {} >= outer {})",
                        num(*inner_radius),
                        num(*outer_radius)
                    ),
                );
            }
            c.finite("geometry.angle_deg", *angle_deg)?;
            if !(*angle_deg > 0.0 && *angle_deg <= 360.0) {
                return c.fail(
                    "geometry.angle_deg",
                    format!("must be in (0, 360] (got {})", num(*angle_deg)),
                );
            }
            c.positive("geometry.thickness", *thickness)?;
        }
    }

    // mesh
    c.count("mesh.nx", d.mesh.nx, 1)?;
    c.count("mesh.ny", d.mesh.ny, 1)?;
    let per_cell: u64 = if d.mesh.element == ElementKind::Tri {
        2
    } else {
        1
    };
    let total = (d.mesh.nx as u128) * (d.mesh.ny as u128) * per_cell as u128;
    if total > MAX_ELEMENTS as u128 {
        return c.fail(
            "mesh",
            format!(
                "too many elements: {} x {} cells{} = {} elements (at most {})",
                d.mesh.nx,
                d.mesh.ny,
                if per_cell == 2 { " x 2 triangles" } else { "" },
                total,
                MAX_ELEMENTS
            ),
        );
    }
    let h_e = d.element_size();

    // material
    c.positive("material.young", d.material.young)?;
    let nu = d.material.poisson;
    c.finite("material.poisson", nu)?;
    if !(nu > -1.0 && nu < 0.5) {
        return c.fail(
            "material.poisson",
            format!("must be in (-1, 0.5) (got {})", num(nu)),
        );
    }

    // actuation
    let a = &d.actuation;
    for (field, v) in [
        ("actuation.strain_parallel", a.strain_parallel),
        ("actuation.strain_perpendicular", a.strain_perpendicular),
    ] {
        c.finite(field, v)?;
        if v.abs() > 0.5 {
            return c.fail(
                field,
                format!(
                    "must be in [-0.5, 0.5] (got {}): the model is a small-strain model",
                    num(v)
                ),
            );
        }
    }
    c.finite("actuation.director_deg", a.director_deg)?;
    if let Profile::Exponential { penetration_depth } = a.profile {
        c.positive("actuation.profile.penetration_depth", penetration_depth)?;
    }

    // supports
    for (i, s) in d.supports.iter().enumerate() {
        let f = format!("supports[{i}]");
        match (&s.edge, &s.node) {
            (Some(_), Some(_)) => {
                return c.fail(&f, "give either 'edge' or 'node', not both");
            }
            (None, None) => {
                return c.fail(&f, "needs 'edge' (an edge name) or 'node' ([x, y, z])");
            }
            (Some(e), None) => c.edge(&format!("{f}.edge"), &d.geometry, *e)?,
            (None, Some(p)) => c.on_shell(&format!("{f}.node"), "the node", &d.geometry, h_e, p)?,
        }
        match (s.kind, s.normal) {
            (SupportKind::Symmetric, None) => {
                return c.fail(
                    format!("{f}.normal"),
                    "a symmetric support needs the normal of its symmetry plane: \"x\", \"y\" or \"z\"",
                );
            }
            (SupportKind::Symmetric, Some(_)) | (_, None) => {}
            (k, Some(_)) => {
                return c.fail(
                    format!("{f}.normal"),
                    format!("only a symmetric support has a normal (this one is {k:?})")
                        .to_lowercase(),
                );
            }
        }
    }
    if !d
        .supports
        .iter()
        .any(|s| matches!(s.kind, SupportKind::Clamped | SupportKind::Pinned))
    {
        return c.fail(
            "supports",
            "the shell is not supported against rigid motion: add a clamped or pinned support",
        );
    }

    // loads
    for (i, l) in d.loads.iter().enumerate() {
        let f = format!("loads[{i}]");
        match l {
            Load::EdgeMoment { edge, moment } => {
                c.edge(&format!("{f}.edge"), &d.geometry, *edge)?;
                c.vec3(&format!("{f}.moment"), moment)?;
            }
            Load::EdgeForce { edge, force } => {
                c.edge(&format!("{f}.edge"), &d.geometry, *edge)?;
                c.vec3(&format!("{f}.force"), force)?;
            }
            Load::PointForce { at, force } => {
                c.on_shell(&format!("{f}.at"), "the point", &d.geometry, h_e, at)?;
                c.vec3(&format!("{f}.force"), force)?;
            }
        }
    }

    // probes
    for (name, p) in &d.probes {
        let f = format!("probes.{name}");
        if name.trim().is_empty() {
            return c.fail("probes", "a probe name must not be empty");
        }
        c.on_shell(
            &f,
            &format!("probe '{name}' at"),
            &d.geometry,
            h_e,
            &p.point(),
        )?;
        if let Probe::OnEdge { at, edge } = p {
            c.edge(&format!("{f}.edge"), &d.geometry, *edge)?;
            let de = d
                .geometry
                .distance_to_edge(*edge, at[0], at[1])
                .unwrap_or(0.0);
            if de > h_e {
                return c.fail(
                    &f,
                    format!(
                        "probe '{name}' lies {} from edge {edge}, more than one element size ({})",
                        sig(de),
                        sig(h_e)
                    ),
                );
            }
        }
    }

    // illumination
    match &d.illumination {
        Illumination::Optimise {} => {}
        Illumination::Uniform { level } => {
            c.finite("illumination.level", *level)?;
            if !(0.0..=1.0).contains(level) {
                return c.fail(
                    "illumination.level",
                    format!("must be in [0, 1] (got {})", num(*level)),
                );
            }
        }
        Illumination::Rects { rects } => {
            for (i, r) in rects.iter().enumerate() {
                let f = format!("illumination.rects[{i}]");
                for (j, v) in r.iter().enumerate() {
                    c.finite(&format!("{f}[{j}]"), *v)?;
                }
                if !(r[0] < r[2] && r[1] < r[3]) {
                    return c.fail(
                        &f,
                        format!(
                            "must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1 (got [{}, {}, {}, {}])",
                            num(r[0]),
                            num(r[1]),
                            num(r[2]),
                            num(r[3])
                        ),
                    );
                }
            }
        }
        Illumination::File { path } => {
            if path.as_os_str().is_empty() {
                return c.fail("illumination.path", "must name a pattern.csv file");
            }
            let resolved = if path.is_absolute() {
                path.clone()
            } else {
                match file.parent() {
                    Some(p) if !p.as_os_str().is_empty() => p.join(path),
                    _ => path.clone(),
                }
            };
            if let Err(e) = read_pattern_csv(&resolved, d.n_elements()) {
                return c.fail(
                    "illumination.path",
                    format!("cannot use the pattern file (paths are relative to the design's folder): {e}"),
                );
            }
        }
    }
    let optimise = d.illumination.is_optimise();
    if optimise {
        for (present, field) in [
            (d.objective.is_some(), "objective"),
            (d.constraints.is_some(), "constraints"),
            (d.filter.is_some(), "filter"),
            (d.optimizer.is_some(), "optimizer"),
        ] {
            if !present {
                return c.fail(field, "is required when illumination.kind is 'optimise'");
            }
        }
    }

    // objective
    if let Some(o) = &d.objective {
        let probe_exists = |field: &str, name: &str| -> Check {
            if d.probes.contains_key(name) {
                Ok(())
            } else {
                let names: Vec<&str> = d.probes.keys().map(|s| s.as_str()).collect();
                c.fail(
                    field,
                    format!(
                        "unknown probe '{name}' (defined probes: {})",
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    ),
                )
            }
        };
        match o {
            Objective::Position { probe, target } => {
                probe_exists("objective.probe", probe)?;
                c.vec3("objective.target", target)?;
            }
            Objective::TipDisplacement { edge, direction } => {
                c.edge("objective.edge", &d.geometry, *edge)?;
                c.vec3("objective.direction", direction)?;
                if direction.iter().all(|v| *v == 0.0) {
                    return c.fail("objective.direction", "must not be the zero vector");
                }
            }
            Objective::Path {
                probe,
                targets,
                transition_penalty,
            } => {
                probe_exists("objective.probe", probe)?;
                if targets.is_empty() {
                    return c.fail("objective.targets", "must list at least one target point");
                }
                for (i, t) in targets.iter().enumerate() {
                    c.vec3(&format!("objective.targets[{i}]"), t)?;
                }
                c.finite("objective.transition_penalty", *transition_penalty)?;
                if *transition_penalty < 0.0 {
                    return c.fail(
                        "objective.transition_penalty",
                        format!("must be >= 0 (got {})", num(*transition_penalty)),
                    );
                }
            }
        }
    }

    // constraints
    if let Some(k) = &d.constraints {
        let s = k.illuminated_fraction_max;
        c.fraction("constraints.illuminated_fraction_max", s, false)?;
        if let Some(nd) = k.non_discreteness_max {
            c.fraction("constraints.non_discreteness_max", nd, false)?;
            if d.optimizer.as_ref().map(|o| o.method) == Some(OptimizerMethod::Oc) {
                return c.fail(
                    "constraints.non_discreteness_max",
                    "needs optimizer.method \"mma\" (OC handles the area constraint only)",
                );
            }
        }
    }

    // filter
    if let Some(f) = &d.filter {
        c.positive("filter.radius", f.radius)?;
        let eta = f.projection.eta;
        c.fraction("filter.projection.eta", eta, true)?;
        let b = f.projection.beta_max;
        c.finite("filter.projection.beta_max", b)?;
        if b < 1.0 {
            return c.fail(
                "filter.projection.beta_max",
                format!("must be >= 1 (got {})", num(b)),
            );
        }
    }

    // optimizer
    if let Some(o) = &d.optimizer {
        c.count("optimizer.max_iterations", o.max_iterations, 1)?;
        c.positive("optimizer.tolerance", o.tolerance)?;
        c.fraction("optimizer.move_limit", o.move_limit, false)?;
    }

    // solver
    let s = &d.solver;
    c.count("solver.load_steps", s.load_steps, 1)?;
    c.fraction("solver.newton_tolerance", s.newton_tolerance, true)?;
    c.count("solver.max_newton_iterations", s.max_newton_iterations, 1)?;
    c.fraction("solver.min_step", s.min_step, false)?;
    if s.secant_steps > 50 {
        return c.fail(
            "solver.secant_steps",
            format!("must be in 0..=50 (got {})", s.secant_steps),
        );
    }
    c.fraction("solver.secant_window", s.secant_window, true)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Number formatting
// ---------------------------------------------------------------------------------------------

/// A number as the user would write it (shortest round-trip form; exponent for very small
/// or large magnitudes).
fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() < 1e-4 || v.abs() >= 1e7) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A computed number to 4 significant digits.
fn sig(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..7).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn vec_str(v: &Vec3) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

// ---------------------------------------------------------------------------------------------
// describe()
// ---------------------------------------------------------------------------------------------

fn edge_nodes(d: &Design, e: Edge) -> usize {
    match e {
        Edge::XMin | Edge::XMax | Edge::RMin | Edge::RMax => d.mesh.ny + 1,
        _ => d.mesh.nx + 1,
    }
}

fn describe(d: &Design) -> String {
    let mut s = String::new();
    let w = &mut s;
    let src = d
        .source
        .as_ref()
        .map(|p| format!(" ({})", p.display()))
        .unwrap_or_default();
    let _ = writeln!(w, "design '{}'{src}", d.name);
    if let Some(desc) = &d.description {
        let _ = writeln!(w, "  {desc}");
    }
    let h = d.geometry.thickness();
    match &d.geometry {
        Geometry::Rectangle {
            length,
            width,
            thickness,
        } => {
            let _ = writeln!(
                w,
                "geometry:     rectangle {} x {}, thickness {} (x in [0, {}], y in [0, {}], z = 0)",
                num(*length),
                num(*width),
                num(*thickness),
                num(*length),
                num(*width)
            );
        }
        Geometry::Annulus {
            inner_radius,
            outer_radius,
            angle_deg,
            thickness,
        } => {
            let slit = if *angle_deg == 360.0 {
                ": a slit ring, edges theta_min and theta_max coincide"
            } else {
                ""
            };
            let _ = writeln!(
                w,
                "geometry:     annulus r in [{}, {}], angle 0 to {} deg{slit}; thickness {}",
                num(*inner_radius),
                num(*outer_radius),
                num(*angle_deg),
                num(*thickness)
            );
        }
    }
    let cells = match d.geometry {
        Geometry::Rectangle { .. } => format!("{} x {} cells", d.mesh.nx, d.mesh.ny),
        Geometry::Annulus { .. } => {
            format!("{} radial x {} circumferential cells", d.mesh.nx, d.mesh.ny)
        }
    };
    let _ = writeln!(
        w,
        "mesh:         {cells}, {}: {} elements, {} nodes, {} dofs; element size {}",
        match d.mesh.element {
            ElementKind::Tri => "3-node triangles (2 per cell)",
            ElementKind::Quad => "4-node quadrilaterals",
        },
        d.n_elements(),
        d.n_nodes(),
        6 * d.n_nodes(),
        sig(d.element_size())
    );
    let _ = writeln!(
        w,
        "material:     linear elastic, E = {}, nu = {}",
        num(d.material.young),
        num(d.material.poisson)
    );
    let a = &d.actuation;
    let profile = match a.profile {
        Profile::Exponential { penetration_depth } => format!(
            "exponential, penetration depth {} (= {} h)",
            num(penetration_depth),
            sig(penetration_depth / h)
        ),
        Profile::Linear {} => "linear (0 on the dark face, 1 on the lit face)".to_string(),
        Profile::Uniform {} => "uniform (in-plane strain only, no bending)".to_string(),
        Profile::Gradient {} => "gradient (-1 dark face, +1 lit face: pure bending)".to_string(),
    };
    let _ = writeln!(
        w,
        "actuation:    strain along the director {}, across {}; director at {} deg from x; profile {}",
        num(a.strain_parallel),
        num(a.strain_perpendicular),
        num(a.director_deg),
        profile
    );
    let act = lce_fem::section::Actuation {
        strain_parallel: a.strain_parallel,
        strain_perpendicular: a.strain_perpendicular,
        profile: a.profile.to_fem(),
    };
    let kappa = act.strip_curvature(h);
    let mean = act.strip_mean_strain(h);
    let radius = if kappa != 0.0 {
        format!(", radius {}", sig(1.0 / kappa.abs()))
    } else {
        String::new()
    };
    let _ = writeln!(
        w,
        "              at full light (nu = 0, free strip): mean strain {} and curvature {}{radius} \
         along the director",
        sig(mean),
        sig(kappa)
    );
    for (i, sup) in d.supports.iter().enumerate() {
        let label = if i == 0 {
            "supports:    "
        } else {
            "             "
        };
        let kind = match (sup.kind, sup.normal) {
            (SupportKind::Symmetric, Some(n)) => {
                format!("symmetric (plane normal {n:?})").to_lowercase()
            }
            (k, _) => format!("{k:?}").to_lowercase(),
        };
        let at = match (&sup.edge, &sup.node) {
            (Some(e), _) => format!("edge {e} ({} nodes)", edge_nodes(d, *e)),
            (None, Some(p)) => format!("the node nearest to {}", vec_str(p)),
            _ => "?".to_string(),
        };
        let _ = writeln!(w, "{label} {kind} on {at}");
    }
    if d.loads.is_empty() {
        let _ = writeln!(w, "loads:        none");
    }
    for (i, l) in d.loads.iter().enumerate() {
        let label = if i == 0 {
            "loads:       "
        } else {
            "             "
        };
        let t = match l {
            Load::EdgeMoment { edge, moment } => {
                format!(
                    "moment {} on edge {edge} (total, spread over the edge)",
                    vec_str(moment)
                )
            }
            Load::EdgeForce { edge, force } => {
                format!(
                    "force {} on edge {edge} (total, spread over the edge)",
                    vec_str(force)
                )
            }
            Load::PointForce { at, force } => {
                format!(
                    "force {} at the node nearest to {}",
                    vec_str(force),
                    vec_str(at)
                )
            }
        };
        let _ = writeln!(w, "{label} {t}");
    }
    if d.probes.is_empty() {
        let _ = writeln!(w, "probes:       none");
    }
    for (i, (name, p)) in d.probes.iter().enumerate() {
        let label = if i == 0 {
            "probes:      "
        } else {
            "             "
        };
        let t = match p {
            Probe::Point(pt) => format!("{name} at {}", vec_str(pt)),
            Probe::OnEdge { at, edge } => {
                format!("{name} at {} (nearest node of edge {edge})", vec_str(at))
            }
        };
        let _ = writeln!(w, "{label} {t}");
    }
    let illum = match &d.illumination {
        Illumination::Optimise {} => format!(
            "optimised: one design variable per element ({} variables)",
            d.n_elements()
        ),
        Illumination::Uniform { level } => format!("uniform, level {}", num(*level)),
        Illumination::Rects { rects } => {
            let list: Vec<String> = rects
                .iter()
                .map(|r| {
                    format!(
                        "[{}, {}, {}, {}]",
                        num(r[0]),
                        num(r[1]),
                        num(r[2]),
                        num(r[3])
                    )
                })
                .collect();
            format!(
                "level 1 in {} rectangle(s) {} (by element centroid), 0 elsewhere",
                rects.len(),
                list.join(", ")
            )
        }
        Illumination::File { path } => {
            format!("from the pattern file {}", d.resolve(path).display())
        }
    };
    let _ = writeln!(w, "illumination: {illum}");
    if let Some(o) = &d.objective {
        let l = d.geometry.length_scale();
        let t = match o {
            Objective::Position { probe, target } => {
                let dist = d
                    .probes
                    .get(probe)
                    .map(|p| {
                        let r = p.point();
                        let dd = ((target[0] - r[0]).powi(2)
                            + (target[1] - r[1]).powi(2)
                            + (target[2] - r[2]).powi(2))
                        .sqrt();
                        format!(" ({} from its reference position)", sig(dd))
                    })
                    .unwrap_or_default();
                format!(
                    "position: minimise |x_{probe} - {}|^2 / L^2, L = {}{dist}",
                    vec_str(target),
                    num(l)
                )
            }
            Objective::TipDisplacement { edge, direction } => format!(
                "tip_displacement: maximise the mean displacement of edge {edge} along {}",
                vec_str(direction)
            ),
            Objective::Path {
                probe,
                targets,
                transition_penalty,
            } => format!(
                "path: probe {probe} through {} targets (first {}, last {}), transition penalty {}",
                targets.len(),
                targets.first().map(vec_str).unwrap_or_default(),
                targets.last().map(vec_str).unwrap_or_default(),
                num(*transition_penalty)
            ),
        };
        let _ = writeln!(w, "objective:    {t}");
    }
    if let Some(k) = &d.constraints {
        let _ = writeln!(
            w,
            "constraint:   illuminated area fraction <= {}",
            num(k.illuminated_fraction_max)
        );
        if let Some(nd) = k.non_discreteness_max {
            let _ = writeln!(
                w,
                "constraint:   non-discreteness <= {} at the final beta",
                num(nd)
            );
        }
    }
    if let Some(f) = &d.filter {
        let _ = writeln!(
            w,
            "filter:       radius {} ({} element sizes), projection eta {}, beta up to {}",
            num(f.radius),
            sig(f.radius / d.element_size()),
            num(f.projection.eta),
            num(f.projection.beta_max)
        );
    }
    if let Some(o) = &d.optimizer {
        let _ = writeln!(
            w,
            "optimizer:    {}, at most {} iterations, tolerance {}, move limit {}",
            match o.method {
                OptimizerMethod::Mma => "MMA",
                OptimizerMethod::Oc => "OC",
            },
            o.max_iterations,
            num(o.tolerance),
            num(o.move_limit)
        );
    }
    let sv = &d.solver;
    let _ = writeln!(
        w,
        "solver:       {} load steps, Newton tolerance {}, at most {} iterations per step, \
         line search {}, smallest step {}, secant steps {} (window {}), coarse-mesh start {}",
        sv.load_steps,
        num(sv.newton_tolerance),
        sv.max_newton_iterations,
        if sv.line_search { "on" } else { "off" },
        num(sv.min_step),
        sv.secant_steps,
        num(sv.secant_window),
        if sv.coarse_start { "on" } else { "off" }
    );
    s
}

// ---------------------------------------------------------------------------------------------
// pattern.csv
// ---------------------------------------------------------------------------------------------

/// The header of pattern.csv.
pub const PATTERN_HEADER: &str = "element,x,y,level";

/// Reads a pattern.csv (header `element,x,y,level`, one row per element, elements numbered
/// from 0 in any order, levels in [0, 1]) and returns the levels by element number.
pub fn read_pattern_csv(path: &Path, n_elements: usize) -> Result<Vec<f64>, DesignError> {
    let text = std::fs::read_to_string(path).map_err(|e| DesignError::Io {
        file: path.to_path_buf(),
        source: e,
    })?;
    parse_pattern_csv(&text, path, n_elements)
}

/// As [`read_pattern_csv`], from text; `file` names it in messages.
pub fn parse_pattern_csv(
    text: &str,
    file: &Path,
    n_elements: usize,
) -> Result<Vec<f64>, DesignError> {
    let err = |line: Option<usize>, msg: String| DesignError::Pattern {
        file: file.to_path_buf(),
        line,
        msg,
    };
    let mut rows: Vec<(usize, usize, f64)> = Vec::new(); // (line, element, level)
    let mut header_seen = false;
    for (i, raw) in text.lines().enumerate() {
        let ln = i + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(|f| f.trim()).collect();
        if !header_seen {
            let ok = fields.len() == 4
                && fields
                    .iter()
                    .zip(["element", "x", "y", "level"])
                    .all(|(a, b)| a.trim_start_matches('\u{feff}').eq_ignore_ascii_case(b));
            if !ok {
                return Err(err(
                    Some(ln),
                    format!("expected the header '{PATTERN_HEADER}' (got '{line}')"),
                ));
            }
            header_seen = true;
            continue;
        }
        if fields.len() != 4 {
            return Err(err(
                Some(ln),
                format!(
                    "expected 4 comma-separated values (element,x,y,level), got {}",
                    fields.len()
                ),
            ));
        }
        let element: usize = fields[0]
            .parse()
            .map_err(|_| err(Some(ln), format!("bad element number '{}'", fields[0])))?;
        for (k, name) in [(1, "x"), (2, "y")] {
            match fields[k].parse::<f64>() {
                Ok(v) if v.is_finite() => {}
                _ => {
                    return Err(err(
                        Some(ln),
                        format!("bad number '{}' for {name}", fields[k]),
                    ))
                }
            }
        }
        let level: f64 = match fields[3].parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => {
                return Err(err(
                    Some(ln),
                    format!("bad number '{}' for level", fields[3]),
                ))
            }
        };
        if !(0.0..=1.0).contains(&level) {
            return Err(err(
                Some(ln),
                format!(
                    "level {} of element {element} is outside [0, 1]",
                    num(level)
                ),
            ));
        }
        rows.push((ln, element, level));
    }
    if !header_seen {
        return Err(err(
            None,
            format!("empty file: expected the header '{PATTERN_HEADER}'"),
        ));
    }
    if rows.len() != n_elements {
        return Err(err(
            None,
            format!(
                "wrong length: expected {n_elements} rows (one per element of the mesh), got {}",
                rows.len()
            ),
        ));
    }
    let mut levels = vec![f64::NAN; n_elements];
    let mut seen = HashSet::new();
    for (ln, e, level) in rows {
        if e >= n_elements {
            return Err(err(
                Some(ln),
                format!(
                    "element {e} does not exist (the mesh has {n_elements} elements, numbered from 0)"
                ),
            ));
        }
        if !seen.insert(e) {
            return Err(err(Some(ln), format!("element {e} is listed twice")));
        }
        levels[e] = level;
    }
    Ok(levels)
}

/// The text of a pattern.csv: header `element,x,y,level`, one row per element with its
/// centroid and level (numbers in shortest round-trip form, so reading back is exact). The
/// caller writes it (atomically, next to the other results).
pub fn pattern_csv(centroids: &[[f64; 2]], levels: &[f64]) -> Result<String, PatternLengthError> {
    if centroids.len() != levels.len() {
        return Err(PatternLengthError {
            centroids: centroids.len(),
            levels: levels.len(),
        });
    }
    let mut s = String::with_capacity(32 * levels.len() + 32);
    s.push_str(PATTERN_HEADER);
    s.push('\n');
    for (e, (c, l)) in centroids.iter().zip(levels).enumerate() {
        let _ = writeln!(s, "{e},{},{},{}", c[0], c[1], l);
    }
    Ok(s)
}

/// A pattern to write whose centroids and levels differ in number.
#[derive(Debug, thiserror::Error)]
#[error("pattern: {centroids} centroids but {levels} levels")]
pub struct PatternLengthError {
    pub centroids: usize,
    pub levels: usize,
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"{
  "name": "pinch",
  "geometry": {"kind": "rectangle", "length": 60.0, "width": 10.0, "thickness": 1.0},
  "mesh": {"nx": 60, "ny": 10, "element": "tri"},
  "material": {"young": 1.0, "poisson": 0.3},
  "actuation": {"strain_parallel": -0.05, "strain_perpendicular": 0.0, "director_deg": 0.0,
                "profile": {"kind": "exponential", "penetration_depth": 0.1}},
  "supports": [{"edge": "x_min", "kind": "clamped"}],
  "loads": [],
  "probes": {"tip": [60.0, 5.0, 0.0]},
  "illumination": {"kind": "optimise"},
  "objective": {"kind": "position", "probe": "tip", "target": [40.0, 5.0, 30.0]},
  "constraints": {"illuminated_fraction_max": 0.5},
  "filter": {"radius": 1.5, "projection": {"eta": 0.5, "beta_max": 16.0}},
  "optimizer": {"method": "mma", "max_iterations": 200, "tolerance": 1e-4, "move_limit": 0.2},
  "solver": {"load_steps": 10, "newton_tolerance": 1e-8, "max_newton_iterations": 25}
}"#;

    const FILE: &str = "designs/x.json";

    fn parse(text: &str) -> Result<Design, DesignError> {
        parse_design(text, Path::new(FILE))
    }

    /// The example with one JSON value replaced: `edit(path, value)` on a serde_json Value.
    fn with(edits: &[(&str, serde_json::Value)]) -> String {
        let mut v: serde_json::Value = serde_json::from_str(EXAMPLE).unwrap();
        for (path, val) in edits {
            let mut cur = &mut v;
            let parts: Vec<&str> = path.split('.').collect();
            for p in &parts[..parts.len() - 1] {
                cur = cur
                    .get_mut(*p)
                    .unwrap_or_else(|| panic!("no {p} in {path}"));
            }
            let last = parts[parts.len() - 1];
            if val.is_null() {
                cur.as_object_mut().unwrap().remove(last);
            } else {
                cur.as_object_mut()
                    .unwrap()
                    .insert(last.to_string(), val.clone());
            }
        }
        serde_json::to_string_pretty(&v).unwrap()
    }

    fn annulus() -> Vec<(&'static str, serde_json::Value)> {
        vec![
            (
                "geometry",
                serde_json::json!({"kind": "annulus", "inner_radius": 5.0, "outer_radius": 10.0,
                                   "angle_deg": 360.0, "thickness": 0.5}),
            ),
            (
                "supports",
                serde_json::json!([{"edge": "theta_min", "kind": "clamped"}]),
            ),
            (
                "probes",
                serde_json::json!({"tip": {"at": [10.0, 0.0, 0.0], "edge": "theta_max"}}),
            ),
        ]
    }

    /// Asserts the error message names the file and contains every `needle`.
    fn expect_err(text: &str, needles: &[&str]) -> String {
        let e = parse(text).expect_err("the design should be rejected");
        let m = e.to_string();
        assert!(m.contains(FILE), "message does not name the file: {m}");
        for n in needles {
            assert!(m.contains(n), "message does not contain {n:?}: {m}");
        }
        m
    }

    #[test]
    fn example_parses_and_round_trips() {
        let d = parse(EXAMPLE).unwrap();
        assert_eq!(d.name, "pinch");
        assert_eq!(d.n_elements(), 1200);
        assert_eq!(d.n_nodes(), 671);
        assert_eq!(d.geometry.length_scale(), 60.0);
        assert!(d.illumination.is_optimise());
        assert!(d.solver.line_search);
        assert_eq!(d.solver.min_step, 1e-4);
        assert_eq!((d.solver.secant_steps, d.solver.secant_window), (6, 1e-4));
        assert!(d.solver.coarse_start);
        let json = serde_json::to_string_pretty(&d).unwrap();
        let d2 = parse(&json).unwrap();
        assert_eq!(d, d2);
        // and once more through serde_json::Value, to be sure nothing is lost
        let v1: serde_json::Value = serde_json::to_value(&d).unwrap();
        let v2: serde_json::Value = serde_json::to_value(&d2).unwrap();
        assert_eq!(v1, v2);
    }

    #[test]
    fn defaults_and_aliases() {
        let text = with(&[
            ("solver", serde_json::Value::Null),
            ("loads", serde_json::Value::Null),
            ("filter", serde_json::json!({"radius": 2.0})),
            ("illumination", serde_json::json!({"kind": "optimize"})),
        ]);
        let d = parse(&text).unwrap();
        assert_eq!(d.solver, Solver::default());
        assert!(d.loads.is_empty());
        assert_eq!(d.filter.as_ref().unwrap().projection, Projection::default());
        assert_eq!(d.illumination, Illumination::Optimise {});
        let text = with(&[(
            "filter",
            serde_json::json!({"radius": 2.0, "projection": {"beta_max": 8}}),
        )]);
        let d = parse(&text).unwrap();
        assert_eq!(
            d.filter.unwrap().projection,
            Projection {
                eta: 0.5,
                beta_max: 8.0
            }
        );
    }

    #[test]
    fn other_kinds_parse() {
        let text = with(&[
            (
                "illumination",
                serde_json::json!({"kind": "uniform", "level": 1.0}),
            ),
            ("objective", serde_json::Value::Null),
            ("constraints", serde_json::Value::Null),
            ("filter", serde_json::Value::Null),
            ("optimizer", serde_json::Value::Null),
            ("actuation.profile", serde_json::json!({"kind": "gradient"})),
            (
                "supports",
                serde_json::json!([
                    {"edge": "x_min", "kind": "pinned"},
                    {"edge": "y_min", "kind": "symmetric", "normal": "y"},
                    {"node": [60.0, 0.0, 0.0], "kind": "free"}
                ]),
            ),
            (
                "loads",
                serde_json::json!([
                    {"kind": "edge_moment", "edge": "x_max", "moment": [0, 1, 0]},
                    {"kind": "edge_force", "edge": "x_max", "force": [0, 0, 1]},
                    {"kind": "point_force", "at": [30, 5, 0], "force": [0, 0, -1]}
                ]),
            ),
        ]);
        let d = parse(&text).unwrap();
        assert_eq!(
            d.supports[1].fem_kind().fixed_dofs(),
            [false, true, false, true, false, true]
        );
        assert_eq!(
            d.supports[0].fem_kind().fixed_dofs(),
            [true, true, true, false, false, false]
        );
        assert_eq!(d.loads.len(), 3);
        let s = d.describe();
        assert!(s.contains("symmetric (plane normal y)"), "{s}");
        assert!(s.contains("uniform, level 1"), "{s}");

        let mut a = annulus();
        a.push((
            "objective",
            serde_json::json!({"kind": "path", "probe": "tip",
                 "targets": [[9, 0, 1], [8, 0, 2]]}),
        ));
        let d = parse(&with(&a)).unwrap();
        assert_eq!(d.geometry.length_scale(), 10.0);
        assert_eq!(d.probes["tip"].edge(), Some(Edge::ThetaMax));
        match d.objective.unwrap() {
            Objective::Path {
                transition_penalty,
                targets,
                ..
            } => {
                assert_eq!(transition_penalty, 0.0);
                assert_eq!(targets.len(), 2);
            }
            o => panic!("{o:?}"),
        }
        let mut a = annulus();
        a.push((
            "objective",
            serde_json::json!({"kind": "tip_displacement", "edge": "r_max",
                 "direction": [0, 0, 1]}),
        ));
        a.push((
            "illumination",
            serde_json::json!({"kind": "rects", "rects": [[0, 0, 5, 5]]}),
        ));
        parse(&with(&a)).unwrap();
    }

    #[test]
    fn describe_mentions_everything() {
        let d = parse(EXAMPLE).unwrap();
        let s = d.describe();
        for needle in [
            "pinch",
            "rectangle 60 x 10",
            "1200 elements",
            "671 nodes",
            "E = 1",
            "nu = 0.3",
            "exponential",
            "clamped on edge x_min (11 nodes)",
            "loads:        none",
            "tip at [60, 5, 0]",
            "optimised",
            "position",
            "<= 0.5",
            "MMA",
            "10 load steps",
        ] {
            assert!(s.contains(needle), "describe() lacks {needle:?}:\n{s}");
        }
    }

    #[test]
    fn broken_designs_name_file_and_field() {
        use serde_json::json;
        let null = serde_json::Value::Null;
        let mut msgs = Vec::new();
        // 1. malformed JSON: file, line and column
        let bad = EXAMPLE.replacen("\"width\": 10.0,", "\"width\": 10.0", 1);
        msgs.push(expect_err(
            &bad,
            &["designs/x.json:3:", "invalid JSON", "geometry"],
        ));
        // 2. unknown field at the top level: its name and the allowed ones
        msgs.push(expect_err(
            &with(&[("colour", json!("red"))]),
            &["top level", "colour", "expected one of", "geometry"],
        ));
        // 3. unknown field in a nested object
        msgs.push(expect_err(
            &with(&[("geometry.radius", json!(1.0))]),
            &["field 'geometry'", "radius", "thickness"],
        ));
        msgs.push(expect_err(
            &with(&[("solver.tolerance", json!(1.0))]),
            &["field 'solver", "tolerance", "newton_tolerance"],
        ));
        // 4. negative thickness
        msgs.push(expect_err(
            &with(&[("geometry.thickness", json!(-1.0))]),
            &["field 'geometry.thickness': must be > 0 (got -1)"],
        ));
        // 5. nu = 0.5
        msgs.push(expect_err(
            &with(&[("material.poisson", json!(0.5))]),
            &["field 'material.poisson'", "(-1, 0.5)", "got 0.5"],
        ));
        // 6. nx = 0
        msgs.push(expect_err(
            &with(&[("mesh.nx", json!(0))]),
            &["field 'mesh.nx'", ">= 1", "got 0"],
        ));
        // 7. no supports, and only free supports
        msgs.push(expect_err(
            &with(&[("supports", json!([]))]),
            &["field 'supports'", "rigid motion"],
        ));
        msgs.push(expect_err(
            &with(&[("supports", json!([{"edge": "x_min", "kind": "free"}]))]),
            &["field 'supports'", "clamped or pinned"],
        ));
        // 8. probe outside the shell (in the plane and off the plane)
        msgs.push(expect_err(
            &with(&[("probes", json!({"tip": [100.0, 5.0, 0.0]}))]),
            &["field 'probes.tip'", "probe 'tip'", "outside"],
        ));
        msgs.push(expect_err(
            &with(&[("probes", json!({"tip": [60.0, 5.0, 7.0]}))]),
            &["field 'probes.tip'", "off the mid-surface"],
        ));
        // 9. NaN as a string, NaN as a bare word, and 1e400
        msgs.push(expect_err(
            &with(&[("material.young", json!("NaN"))]),
            &["field 'material.young'", "finite"],
        ));
        let bare = EXAMPLE.replacen("\"young\": 1.0", "\"young\": NaN", 1);
        msgs.push(expect_err(
            &bare,
            &["designs/x.json:5:", "material.young", "finite"],
        ));
        let huge = EXAMPLE.replacen("\"young\": 1.0", "\"young\": 1e400", 1);
        msgs.push(expect_err(
            &huge,
            &[
                "designs/x.json:5:",
                "material.young",
                "out of range",
                "finite",
            ],
        ));
        // 10. inner >= outer radius, and angle 400
        let mut a = annulus();
        a[0].1["inner_radius"] = json!(10.0);
        msgs.push(expect_err(
            &with(&a),
            &["field 'geometry.inner_radius'", "outer_radius"],
        ));
        let mut a = annulus();
        a[0].1["angle_deg"] = json!(400.0);
        msgs.push(expect_err(
            &with(&a),
            &["field 'geometry.angle_deg'", "(0, 360]", "got 400"],
        ));
        // 11. edge of the other geometry
        msgs.push(expect_err(
            &with(&[("supports", json!([{"edge": "r_min", "kind": "clamped"}]))]),
            &[
                "field 'supports[0].edge'",
                "r_min",
                "x_min, x_max, y_min, y_max",
            ],
        ));
        let mut a = annulus();
        a.push((
            "objective",
            json!({"kind": "tip_displacement", "edge": "x_max", "direction": [0, 0, 1]}),
        ));
        msgs.push(expect_err(
            &with(&a),
            &["field 'objective.edge'", "x_max", "annulus"],
        ));
        // 12. illumination level 2
        msgs.push(expect_err(
            &with(&[("illumination", json!({"kind": "uniform", "level": 2.0}))]),
            &["field 'illumination.level'", "[0, 1]", "got 2"],
        ));
        // 13. optimise without an objective
        msgs.push(expect_err(
            &with(&[("objective", null.clone())]),
            &["field 'objective'", "optimise"],
        ));
        // 14. unknown probe in the objective
        msgs.push(expect_err(
            &with(&[("objective.probe", json!("nose"))]),
            &["field 'objective.probe'", "nose", "tip"],
        ));
        // 15. unknown kinds and edge names
        msgs.push(expect_err(
            &with(&[("geometry.kind", json!("circle"))]),
            &["field 'geometry.kind'", "circle", "rectangle", "annulus"],
        ));
        msgs.push(expect_err(
            &with(&[("supports", json!([{"edge": "left", "kind": "clamped"}]))]),
            &["supports[0].edge", "left", "x_min"],
        ));
        // 16. strain beyond the small-strain model
        msgs.push(expect_err(
            &with(&[("actuation.strain_parallel", json!(-0.7))]),
            &["field 'actuation.strain_parallel'", "small-strain"],
        ));
        // 17. wrong types and missing fields
        msgs.push(expect_err(
            &with(&[("mesh.nx", json!(1.5))]),
            &["field 'mesh.nx'", "invalid type"],
        ));
        msgs.push(expect_err(
            &with(&[("material", json!({"young": 1.0}))]),
            &["field 'material'", "missing field `poisson`"],
        ));
        // 18. other ranges
        msgs.push(expect_err(
            &with(&[("constraints.non_discreteness_max", json!(1.5))]),
            &["field 'constraints.non_discreteness_max'", "(0, 1]"],
        ));
        msgs.push(expect_err(
            &with(&[
                ("constraints.non_discreteness_max", json!(0.02)),
                ("optimizer.method", json!("oc")),
            ]),
            &["field 'constraints.non_discreteness_max'", "mma"],
        ));
        msgs.push(expect_err(
            &with(&[("constraints.illuminated_fraction_max", json!(0.0))]),
            &["field 'constraints.illuminated_fraction_max'", "(0, 1]"],
        ));
        msgs.push(expect_err(
            &with(&[("filter.projection", json!({"eta": 1.0}))]),
            &["field 'filter.projection.eta'", "(0, 1)"],
        ));
        msgs.push(expect_err(
            &with(&[("optimizer.move_limit", json!(1.5))]),
            &["field 'optimizer.move_limit'", "(0, 1]"],
        ));
        msgs.push(expect_err(
            &with(&[("solver.newton_tolerance", json!(1.0))]),
            &["field 'solver.newton_tolerance'", "(0, 1)"],
        ));
        msgs.push(expect_err(
            &with(&[("solver.secant_window", json!(0.0))]),
            &["field 'solver.secant_window'", "(0, 1)"],
        ));
        msgs.push(expect_err(
            &with(&[("solver.secant_steps", json!(51))]),
            &["field 'solver.secant_steps'", "0..=50"],
        ));
        msgs.push(expect_err(
            &with(&[("solver.coarse_start", json!(1))]),
            &["solver.coarse_start", "boolean"],
        ));
        msgs.push(expect_err(
            &with(&[("mesh.nx", json!(100000)), ("mesh.ny", json!(100))]),
            &["field 'mesh'", "too many elements", "4000000"],
        ));
        msgs.push(expect_err(
            &with(&[(
                "illumination",
                json!({"kind": "rects", "rects": [[5, 0, 1, 10]]}),
            )]),
            &["field 'illumination.rects[0]'", "x0 < x1"],
        ));
        msgs.push(expect_err(
            &with(&[(
                "objective",
                json!({"kind": "path", "probe": "tip", "targets": []}),
            )]),
            &["field 'objective.targets'", "at least one"],
        ));
        msgs.push(expect_err(
            &with(&[("supports", json!([{"edge": "x_min", "kind": "symmetric"}]))]),
            &["field 'supports[0].normal'", "symmetry plane"],
        ));
        msgs.push(expect_err(
            &with(&[(
                "probes.tip",
                json!({"at": [60.0, 5.0, 0.0], "edge": "x_max", "side": 1}),
            )]),
            &["probes.tip", "side"],
        ));
        msgs.push(expect_err(
            &with(&[("name", json!("a/b"))]),
            &["field 'name'"],
        ));
        msgs.push(expect_err(
            &with(&[(
                "actuation.profile",
                json!({"kind": "linear", "penetration_depth": 0.1}),
            )]),
            &["field 'actuation.profile'", "penetration_depth"],
        ));
        // Print them all for the record (cargo test -- --nocapture).
        for m in &msgs {
            println!("{m}");
        }
        assert!(msgs.len() >= 15);
    }

    fn write_pattern(path: &Path, centroids: &[[f64; 2]], levels: &[f64]) {
        std::fs::write(path, pattern_csv(centroids, levels).unwrap()).unwrap();
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("lce-design-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn load_design_from_disk_and_pattern_file() {
        let dir = temp_dir("load");
        std::fs::create_dir_all(dir.join("designs")).unwrap();
        // A 2 x 1 quad mesh has 2 elements.
        let design = with(&[
            (
                "mesh",
                serde_json::json!({"nx": 2, "ny": 1, "element": "quad"}),
            ),
            ("probes", serde_json::json!({"tip": [60.0, 5.0, 0.0]})),
            (
                "illumination",
                serde_json::json!({"kind": "file", "path": "p.csv"}),
            ),
        ]);
        let dpath = dir.join("designs/d.json");
        std::fs::write(&dpath, &design).unwrap();
        // Missing pattern file
        let e = load_design(&dpath).unwrap_err().to_string();
        assert!(
            e.contains("d.json") && e.contains("illumination.path") && e.contains("p.csv"),
            "{e}"
        );
        // Pattern of the wrong length
        let p = dir.join("designs/p.csv");
        write_pattern(&p, &[[15.0, 5.0]], &[1.0]);
        let e = load_design(&dpath).unwrap_err().to_string();
        assert!(
            e.contains("d.json")
                && e.contains("illumination.path")
                && e.contains("expected 2 rows")
                && e.contains("got 1"),
            "{e}"
        );
        println!("{e}");
        // A good one
        write_pattern(&p, &[[15.0, 5.0], [45.0, 5.0]], &[1.0, 0.25]);
        let d = load_design(&dpath).unwrap();
        let levels = read_pattern_csv(&d.illumination_file().unwrap(), d.n_elements()).unwrap();
        assert_eq!(levels, vec![1.0, 0.25]);
        // A missing design file
        let e = load_design(&dir.join("nope.json")).unwrap_err().to_string();
        assert!(e.contains("nope.json") && e.contains("cannot read"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn pattern_csv_errors() {
        let f = Path::new("out/p/pattern.csv");
        let ok = "element,x,y,level\n1,0.5,0,0.25\n0,0.1,0,1\n";
        assert_eq!(parse_pattern_csv(ok, f, 2).unwrap(), vec![1.0, 0.25]);
        let cases: &[(&str, usize, &[&str])] = &[
            (
                "element,x,y,level\n0,0,0,1\n",
                2,
                &["wrong length", "expected 2", "got 1"],
            ),
            (
                "element,x,y,level\n0,0,0,1\n1,0,abc,0\n",
                2,
                &["pattern.csv:3:", "bad number 'abc'"],
            ),
            (
                "element,x,y,level\n0,0,0,1\n1,0,0,1.5\n",
                2,
                &["pattern.csv:3:", "outside [0, 1]"],
            ),
            (
                "element,x,y,level\n0,0,0,1\n1,0,0,NaN\n",
                2,
                &["pattern.csv:3:", "bad number"],
            ),
            ("elem,x,y\n0,0,0\n", 1, &["pattern.csv:1:", "header"]),
            (
                "element,x,y,level\n0,0,0,1\n0,0,0,1\n",
                2,
                &["pattern.csv:3:", "twice"],
            ),
            (
                "element,x,y,level\n0,0,0,1\n5,0,0,1\n",
                2,
                &["pattern.csv:3:", "element 5 does not exist"],
            ),
            (
                "element,x,y,level\n0,0,0\n",
                1,
                &["pattern.csv:2:", "4 comma-separated"],
            ),
            ("", 1, &["pattern.csv", "empty"]),
        ];
        for (text, n, needles) in cases {
            let m = parse_pattern_csv(text, f, *n).unwrap_err().to_string();
            for nd in *needles {
                assert!(m.contains(nd), "{m:?} lacks {nd:?}");
            }
        }
    }

    #[test]
    fn write_then_read_pattern_is_exact() {
        let dir = temp_dir("pattern");
        let p = dir.join("pattern.csv");
        let levels: Vec<f64> = (0..50).map(|i| (i as f64 / 49.0).powf(1.7)).collect();
        let cents: Vec<[f64; 2]> = (0..50).map(|i| [i as f64 * 0.1 + 1e-9, 0.3]).collect();
        write_pattern(&p, &cents, &levels);
        assert_eq!(read_pattern_csv(&p, 50).unwrap(), levels);
        assert!(pattern_csv(&cents[..3], &levels).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn geometry_distances() {
        let g = Geometry::Annulus {
            inner_radius: 1.0,
            outer_radius: 2.0,
            angle_deg: 90.0,
            thickness: 0.1,
        };
        assert_eq!(g.distance_in_plane(1.5, 0.0), 0.0);
        assert!((g.distance_in_plane(3.0, 0.0) - 1.0).abs() < 1e-12);
        assert!((g.distance_in_plane(1.5, -0.5) - 0.5).abs() < 1e-12);
        assert!((g.distance_in_plane(0.0, 0.0) - 1.0).abs() < 1e-12);
        assert!((g.distance_to_edge(Edge::RMax, 0.0, 2.5).unwrap() - 0.5).abs() < 1e-12);
        assert!((g.distance_to_edge(Edge::ThetaMax, 0.0, 1.5).unwrap()).abs() < 1e-12);
        assert!(g.distance_to_edge(Edge::XMin, 0.0, 0.0).is_none());
        let b = g.bounds();
        assert!((b[2] - 2.0).abs() < 1e-12 && (b[3] - 2.0).abs() < 1e-12 && b[0].abs() < 1e-12);
        let r = Geometry::Rectangle {
            length: 4.0,
            width: 1.0,
            thickness: 0.1,
        };
        assert!((r.distance_in_plane(5.0, 2.0) - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(r.distance_to_edge(Edge::XMax, 4.0, 0.5), Some(0.0));
    }
}
