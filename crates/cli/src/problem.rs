//! From a design to its optimisation problem (objective, filter, projection, area
//! constraint, Newton settings), shared by `optimise`, `gradcheck` and the inverse-design
//! sweeps; and the commands' error type.

use std::path::Path;

use anyhow::anyhow;
use lce_opt::filter::DensityFilter;
use lce_opt::objective::Objective;
use lce_opt::problem::IlluminationProblem;
use lce_opt::projection::HeavisideProjection;

use lce_designfile::{self as design, build, Design, DesignError};

/// A failure with its exit status (2 bad input, 1 computation).
pub struct CommandError {
    pub code: u8,
    pub error: anyhow::Error,
}

impl From<DesignError> for CommandError {
    fn from(e: DesignError) -> Self {
        CommandError {
            code: 2,
            error: e.into(),
        }
    }
}

pub(crate) fn bad(path: &Path, field: &str, msg: impl std::fmt::Display) -> CommandError {
    CommandError {
        code: 2,
        error: anyhow!("{}: field '{field}': {msg}", path.display()),
    }
}

pub(crate) fn failed(e: impl std::fmt::Display) -> CommandError {
    CommandError {
        code: 1,
        error: anyhow!("{e}"),
    }
}

/// The optimisation problem of a design (objective, filter, projection at `beta`).
pub fn problem(path: &Path, d: &Design, beta: f64) -> Result<IlluminationProblem, CommandError> {
    // a model the design file cannot be built into (or coarsened): exit 2, naming the file
    let invalid = |e: lce_fem::FemError| CommandError {
        code: 2,
        error: anyhow!("{}: {e}", path.display()),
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
            .ok_or_else(|| bad(path, "objective.probe", "unknown probe"))
    };
    let objective = match &d.objective {
        Some(design::Objective::Position { probe, target }) => Objective::Position {
            node: probe_node(probe)?,
            target: *target,
            length,
        },
        Some(design::Objective::TipDisplacement { edge, direction }) => {
            Objective::TipDisplacement {
                nodes: model
                    .mesh
                    .edges
                    .get(edge.as_str())
                    .cloned()
                    .unwrap_or_default(),
                direction: *direction,
                length,
            }
        }
        // the gradient of a path objective is that of its first target's position objective
        Some(design::Objective::Path { probe, targets, .. }) => Objective::Position {
            node: probe_node(probe)?,
            target: targets[0],
            length,
        },
        None => {
            return Err(bad(
                path,
                "objective",
                "the optimisation problem needs an objective",
            ))
        }
    };
    let radius = d.filter.as_ref().map(|f| f.radius).ok_or_else(|| {
        bad(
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
            bad(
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
    .map_err(failed)?;
    let projection = HeavisideProjection::new(eta, beta).map_err(|e| bad(path, "--beta", e))?;
    let mut pb = IlluminationProblem::new(
        model,
        objective,
        filter,
        projection,
        fraction_max,
        build::newton_settings(d),
    );
    pb.non_discreteness_max = d.constraints.as_ref().and_then(|c| c.non_discreteness_max);
    pb.newton.coarse = build::coarse_start(d, &pb.model)
        .map_err(invalid)?
        .map(Box::new);
    Ok(pb)
}
