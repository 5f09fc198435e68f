//! From a design to its optimisation problem (objective, filter, projection, area
//! constraint, Newton settings; docs/design-files.md, the optimisation problem), shared by
//! `optimise`, `gradcheck` and the inverse-design sweeps.

use std::path::{Path, PathBuf};

use lce_fem::FemError;
use lce_opt::filter::DensityFilter;
use lce_opt::objective::Objective;
use lce_opt::problem::IlluminationProblem;
use lce_opt::projection::HeavisideProjection;
use lce_opt::OptError;

use crate::build;
use crate::error::DesignError;
use crate::schema::{self, Design};

/// Why a design gives no optimisation problem.
#[derive(Debug, thiserror::Error)]
pub enum ProblemError {
    /// The design lacks a part of the problem, or its objective names a probe it does not
    /// define (the file and the field are named).
    #[error(transparent)]
    Design(#[from] DesignError),
    /// The design's model cannot be built, or its coarse-mesh start not formed.
    #[error("{}: {source}", file.display())]
    Model {
        file: PathBuf,
        #[source]
        source: FemError,
    },
    /// The projection does not accept the sharpness it was asked for.
    #[error("{}: projection sharpness: {source}", file.display())]
    Beta {
        file: PathBuf,
        #[source]
        source: OptError,
    },
    /// The density filter cannot be formed on the design's mesh.
    #[error(transparent)]
    Filter(OptError),
}

fn missing(path: &Path, field: &str, msg: &str) -> ProblemError {
    ProblemError::Design(DesignError::Invalid {
        file: path.to_path_buf(),
        field: field.into(),
        msg: msg.into(),
    })
}

/// The optimisation problem of the design read from `path` (objective, filter, projection at
/// `beta`).
pub fn problem(path: &Path, d: &Design, beta: f64) -> Result<IlluminationProblem, ProblemError> {
    let invalid = |source: FemError| ProblemError::Model {
        file: path.to_path_buf(),
        source,
    };
    let built = build::build(d).map_err(invalid)?;
    let model = built.model;
    let length = d.geometry.length_scale();
    let probe_node = |name: &str| {
        built
            .probes
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.node)
            .ok_or_else(|| missing(path, "objective.probe", "unknown probe"))
    };
    let objective = match &d.objective {
        Some(schema::Objective::Position { probe, target }) => Objective::Position {
            node: probe_node(probe)?,
            target: *target,
            length,
        },
        Some(schema::Objective::TipDisplacement { edge, direction }) => {
            Objective::TipDisplacement {
                nodes: model
                    .mesh
                    .node_sets
                    .get(edge.as_str())
                    .cloned()
                    .unwrap_or_default(),
                direction: *direction,
                length,
            }
        }
        // the gradient of a path objective is that of its first target's position objective
        Some(schema::Objective::Path { probe, targets, .. }) => Objective::Position {
            node: probe_node(probe)?,
            target: targets[0],
            length,
        },
        None => {
            return Err(missing(
                path,
                "objective",
                "the optimisation problem needs an objective",
            ))
        }
    };
    let radius = d.filter.as_ref().map(|f| f.radius).ok_or_else(|| {
        missing(
            path,
            "filter",
            "the optimisation problem needs a filter (filter.radius)",
        )
    })?;
    let eta = d.filter.as_ref().map(|f| f.projection.eta).unwrap_or(0.5);
    let fraction_max = d
        .constraints
        .as_ref()
        .map(|c| c.illuminated_fraction_max)
        .ok_or_else(|| {
            missing(
                path,
                "constraints",
                "the optimisation problem needs constraints.illuminated_fraction_max",
            )
        })?;
    let filter = DensityFilter::new(
        &model.mesh.cell_centroids(),
        &model.mesh.cell_areas(),
        radius,
    )
    .map_err(ProblemError::Filter)?;
    let projection = HeavisideProjection::new(eta, beta).map_err(|source| ProblemError::Beta {
        file: path.to_path_buf(),
        source,
    })?;
    let solver = build::newton(d, &model).map_err(invalid)?;
    let mut pb =
        IlluminationProblem::new(model, objective, filter, projection, fraction_max, solver);
    pb.non_discreteness_max = d.constraints.as_ref().and_then(|c| c.non_discreteness_max);
    Ok(pb)
}
