//! result.json: the summary every command writes into its output folder (docs/design-files.md,
//! "Output (`simulate`)" and "The optimisation problem"). Its field names, nesting and values
//! are a contract with the tools that read it.
//!
//! [`ShapeResult`] is the file of a command that ends with one equilibrium (simulate,
//! optimise, one target of a path, inverse lookup and its refinement), with the command's own
//! fields in its type parameter; [`PathResult`] is the top-level file of a path run.
//!
//! A file is written through `serde_json::Value`, whose map (serde_json without its
//! `preserve_order` feature) keeps its keys sorted: result.json lists its fields
//! alphabetically at every level, whatever the order they are declared in. Non-finite floats
//! are written as `null` (JSON has no NaN).

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use lce_designfile::{build, Design};
use lce_fem::mesh::Mesh;
use lce_fem::model::ShellState;
use lce_fem::solver::{Equilibrium, SolveStatus};
use serde::{Deserialize, Serialize};

use crate::{atomic, nullable};

/// `status`: how the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Converged,
    /// An optimisation that used its iterations, or was stopped to be resumed.
    MaxIterations,
    SolveFailed,
}

impl Status {
    /// The equilibrium solve's status: converged or solve_failed.
    pub fn of(status: &SolveStatus) -> Status {
        match status {
            SolveStatus::Converged => Status::Converged,
            SolveStatus::Failed { .. } => Status::SolveFailed,
        }
    }

    /// The name written to result.json.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::MaxIterations => "max_iterations",
            Status::SolveFailed => "solve_failed",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `mesh`: the sizes of the model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshSummary {
    pub nodes: usize,
    /// Design cells.
    pub elements: usize,
    pub triangles: usize,
    /// 6 per node.
    pub dofs: usize,
    /// Free degrees of freedom (the files of single equilibria only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub equations: Option<usize>,
}

impl MeshSummary {
    /// The sizes of `mesh`; `equations` for the file of one equilibrium.
    pub fn of(mesh: &Mesh, equations: Option<usize>) -> MeshSummary {
        MeshSummary {
            nodes: mesh.n_nodes(),
            elements: mesh.n_cells(),
            triangles: mesh.triangles.len(),
            dofs: 6 * mesh.n_nodes(),
            equations,
        }
    }
}

/// One entry of `probes`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeResult {
    /// The point the design file asked for.
    pub reference: [f64; 3],
    /// Deformed position of its node.
    pub position: [f64; 3],
    /// `position − reference`.
    pub displacement: [f64; 3],
    pub node: usize,
    /// Set when the node lies far from the requested point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warning: Option<String>,
}

/// `newton`: what the equilibrium solve took.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NewtonSummary {
    pub load_steps: usize,
    pub iterations: usize,
    pub secant_steps: usize,
    pub coarse_iterations: usize,
    pub final_residual: f64,
}

impl NewtonSummary {
    pub fn of(eq: &Equilibrium) -> NewtonSummary {
        NewtonSummary {
            load_steps: eq.load_steps,
            iterations: eq.iterations,
            secant_steps: eq.secant_steps,
            coarse_iterations: eq.coarse_iterations,
            final_residual: eq.final_residual,
        }
    }
}

/// `timing` in seconds; each command lists the parts it measures.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Timing {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fem_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adjoint_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub update_s: Option<f64>,
}

/// `last_load_factor` and `message` of a failed solve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolveFailure {
    pub last_load_factor: f64,
    pub message: String,
}

impl SolveFailure {
    /// The failure of the equilibrium's solve, if it failed.
    pub fn of(status: &SolveStatus) -> Option<SolveFailure> {
        match status {
            SolveStatus::Converged => None,
            SolveStatus::Failed {
                last_load_factor,
                reason,
            } => Some(SolveFailure {
                last_load_factor: *last_load_factor,
                message: reason.clone(),
            }),
        }
    }
}

/// result.json of a command that ends with one equilibrium; `X` holds the command's own
/// fields (`()` for simulate), written beside the common ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShapeResult<X> {
    pub design: String,
    pub command: String,
    pub status: Status,
    pub mesh: MeshSummary,
    pub probes: BTreeMap<String, ProbeResult>,
    pub illuminated_fraction: f64,
    /// None when the pattern has no lit cell.
    pub pattern_center: Option<[f64; 2]>,
    pub non_discreteness: f64,
    pub newton: NewtonSummary,
    pub load_factor: f64,
    pub strain_energy: f64,
    pub timing: Timing,
    #[serde(flatten)]
    pub failure: Option<SolveFailure>,
    #[serde(flatten)]
    pub run: X,
}

impl<X> ShapeResult<X> {
    /// result.json of the design `d` (built into `built`) at the equilibrium `eq` under the
    /// illumination `level`, with the command's own fields `run`; its status and failure are
    /// the solve's (an optimisation sets its own).
    pub fn new(
        d: &Design,
        built: &build::Built,
        level: &[f64],
        eq: &Equilibrium,
        command: &str,
        timing: Timing,
        run: X,
    ) -> ShapeResult<X> {
        let model = &built.model;
        let stats = build::pattern_stats(&model.mesh, level);
        ShapeResult {
            design: d.name.clone(),
            command: command.to_string(),
            status: Status::of(&eq.status),
            mesh: MeshSummary::of(&model.mesh, Some(model.n_equations)),
            probes: probes(built, &eq.state),
            illuminated_fraction: stats.illuminated_fraction,
            pattern_center: stats.center[0].is_finite().then_some(stats.center),
            non_discreteness: stats.non_discreteness,
            newton: NewtonSummary::of(eq),
            load_factor: eq.load_factor,
            strain_energy: eq.energy,
            timing,
            failure: SolveFailure::of(&eq.status),
            run,
        }
    }
}

/// `probes`: each probe's node at the state.
pub(crate) fn probes(built: &build::Built, state: &ShellState) -> BTreeMap<String, ProbeResult> {
    built
        .probes
        .iter()
        .map(|p| {
            let x = state.positions[p.node];
            let probe = ProbeResult {
                reference: p.reference,
                position: [x[0], x[1], x[2]],
                displacement: [
                    x[0] - p.reference[0],
                    x[1] - p.reference[1],
                    x[2] - p.reference[2],
                ],
                node: p.node,
                warning: p.warning.clone(),
            };
            (p.name.clone(), probe)
        })
        .collect()
}

/// The fields an optimisation adds to its [`ShapeResult`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Optimised {
    pub objective: f64,
    /// The objective in the design's units (a distance for a position objective).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective_reported: Option<f64>,
    pub iterations: usize,
    /// The iteration whose design is reported; null for the design after the last update.
    pub best_iteration: Option<usize>,
    pub beta: f64,
    /// Why the run stopped.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop: Option<String>,
}

/// The fields of one target's [`ShapeResult`] in a path run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathTargetShape {
    #[serde(flatten)]
    pub optimised: Optimised,
    pub target: [f64; 3],
    /// Distance of the probe from the target.
    pub error: f64,
    /// Mean |ρ_k − ρ_{k−1}| against the previous target's design (None for the first).
    pub pattern_change: Option<f64>,
}

/// The fields of a looked-up pattern's [`ShapeResult`] (`inverse lookup`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LookupShape {
    pub ratio: f64,
    pub wanted: [f64; 3],
    pub error: f64,
    pub error_percent_of_length: f64,
    pub predicted_center: f64,
    pub source_ratio: f64,
    pub notes: Vec<String>,
}

/// The fields of a refined pattern's [`ShapeResult`] (`inverse lookup --refine`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedShape {
    #[serde(flatten)]
    pub optimised: Optimised,
    pub target: [f64; 3],
    pub error: f64,
    pub error_percent_of_length: f64,
    /// The error of the first iterate.
    pub start_error: f64,
}

/// One row of a path run's `targets` (kept in checkpoint.json too, so it is read back).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetRow {
    /// Its output folder, `target-NN`.
    pub folder: String,
    #[serde(deserialize_with = "nullable::point")]
    pub target: [f64; 3],
    /// Where the probe went.
    #[serde(deserialize_with = "nullable::point")]
    pub position: [f64; 3],
    #[serde(deserialize_with = "nullable::f64")]
    pub error: f64,
    #[serde(deserialize_with = "nullable::f64")]
    pub error_percent_of_length: f64,
    pub status: Status,
    pub iterations: usize,
    pub pattern_change: Option<f64>,
    /// The target a stopped run was in the middle of (written only when true).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub stopped: bool,
}

/// The top-level result.json of a path run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathResult {
    pub design: String,
    pub command: String,
    pub status: Status,
    /// `path`.
    pub objective_kind: String,
    pub transition_penalty: f64,
    pub mesh: MeshSummary,
    pub targets: Vec<TargetRow>,
    pub timing: Timing,
    /// Why a stopped run ended early.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop: Option<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum ResultError {
    #[error("cannot encode {path}")]
    Encode {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

/// Pretty-printed JSON with sorted keys (see the module docs).
pub fn to_json<T: Serialize>(value: &T) -> Result<String, serde_json::Error> {
    serde_json::to_string_pretty(&serde_json::to_value(value)?)
}

/// Writes `path` (a result.json) atomically.
pub fn write<T: Serialize>(path: &Path, value: &T) -> Result<(), ResultError> {
    let text = to_json(value).map_err(|source| ResultError::Encode {
        path: path.to_path_buf(),
        source,
    })?;
    atomic::write_atomic(path, text.as_bytes())?;
    Ok(())
}
