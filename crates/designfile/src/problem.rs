//! From a design to its optimisation problem (objective, filter, projection threshold, area
//! constraint, Newton settings; docs/design-files.md, the optimisation problem) and the
//! settings of the loop that optimises it, shared by `optimise`, `gradcheck`, the
//! inverse-design sweeps and the refinement of looked-up patterns.

use std::path::{Path, PathBuf};

use lce_fem::thermal_field::TemperatureField;
use lce_fem::FemError;
use lce_opt::driver::{DriverSettings, Method};
use lce_opt::filter::DensityFilter;
use lce_opt::inverse::Refiner;
use lce_opt::objective::Objective;
use lce_opt::problem::{DesignDomain, IlluminationProblem};
use lce_opt::projection::Continuation;
use lce_opt::thermal::ThermalChain;
use lce_opt::OptError;

use crate::build;
use crate::error::DesignError;
use crate::schema::{self, Design, Optimizer, OptimizerMethod};
use crate::thermal::route::{power_per_level, thermal_shell, RouteError};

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

/// The optimisation problem of the design read from `path` (objective, filter, projection
/// threshold; the projection's sharpness is the caller's).
pub fn problem(path: &Path, d: &Design) -> Result<IlluminationProblem, ProblemError> {
    let invalid = |source: FemError| ProblemError::Model {
        file: path.to_path_buf(),
        source,
    };
    // a thermal design's shell reads the temperature excess (its own source and solver)
    let (built, thermal) = match &d.thermal {
        Some(_) => {
            let shell = thermal_shell(d).map_err(|e| route_error(path, e))?;
            (shell.built, Some((shell.heat, shell.solver)))
        }
        None => (build::build(d).map_err(invalid)?, None),
    };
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
    let constraints = d.constraints.as_ref().ok_or_else(|| {
        missing(
            path,
            "constraints",
            "the optimisation problem needs constraints.illuminated_fraction_max (or, in a \
             thermal design, constraints.absorbed_power_max)",
        )
    })?;
    // under a power budget the area limit S is not a constraint; it stays 1 (the whole
    // domain may be lit)
    let fraction_max = constraints.illuminated_fraction_max.unwrap_or(1.0);
    // the filter over every cell, or over the design domain's cells alone: distances are
    // measured in 3D between the cells' centroids (docs/design-files.md, the optimisation
    // problem), so a curved or closed shell needs no flat parametrisation
    let (centroids, areas) = (model.mesh.cell_centroids(), model.mesh.cell_areas());
    let domain = design_domain(path, d, &model.mesh)?;
    let filter = match &domain {
        None => DensityFilter::new(&centroids, &areas, radius),
        Some(dm) => DensityFilter::new(
            &dm.cells.iter().map(|&c| centroids[c]).collect::<Vec<_>>(),
            &dm.cells.iter().map(|&c| areas[c]).collect::<Vec<_>>(),
            radius,
        ),
    }
    .map_err(ProblemError::Filter)?;
    let (solver, chain) = match thermal {
        Some((heat, solver)) => {
            let a = power_per_level(d, &heat).map_err(|e| route_error(path, e))?;
            let reference = d.thermal.as_ref().map_or(0.0, |t| t.reference_temperature);
            let field = TemperatureField::new(heat, reference)
                .map_err(|e| route_error(path, RouteError::Heat(e)))?;
            let chain = ThermalChain::new(field, a, constraints.absorbed_power_max)
                .map_err(ProblemError::Filter)?;
            (solver, Some(chain))
        }
        None => (build::newton(d, &model).map_err(invalid)?, None),
    };
    let mut pb = IlluminationProblem::new(model, objective, filter, eta, fraction_max, solver);
    if let Some(dm) = domain {
        pb = pb.on_domain(dm).map_err(ProblemError::Filter)?;
    }
    if let Some(chain) = chain {
        pb = pb.with_thermal(chain).map_err(ProblemError::Filter)?;
    }
    pb.non_discreteness_max = d.constraints.as_ref().and_then(|c| c.non_discreteness_max);
    Ok(pb)
}

/// A thermal route's error as a problem error: the design's values as they are, the heat
/// problem's as the model's.
fn route_error(path: &Path, e: RouteError) -> ProblemError {
    let source = match e {
        RouteError::Design(d) => return ProblemError::Design(d),
        RouteError::Fem(f) => f,
        RouteError::Heat(h) => FemError::from(h),
    };
    ProblemError::Model {
        file: path.to_path_buf(),
        source,
    }
}

/// The design domain of `d` on its `mesh`: the cells of the element sets `domain.regions`
/// names, ascending, and the level of the others (None without a `domain`).
fn design_domain(
    path: &Path,
    d: &Design,
    mesh: &lce_fem::mesh::Mesh,
) -> Result<Option<DesignDomain>, ProblemError> {
    let Some(domain) = &d.domain else {
        return Ok(None);
    };
    let mut cells = Vec::new();
    for (i, name) in domain.regions.iter().enumerate() {
        let set = mesh.element_sets.get(name).ok_or_else(|| {
            let known: Vec<&str> = mesh.element_sets.keys().map(|k| k.as_str()).collect();
            let known = if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            };
            missing(
                path,
                &format!("domain.regions[{i}]"),
                &format!("the mesh has no element set '{name}' (its element sets are {known})"),
            )
        })?;
        cells.extend_from_slice(set);
    }
    cells.sort_unstable();
    cells.dedup();
    Ok(Some(DesignDomain {
        cells,
        outside_level: domain.outside_level,
    }))
}

/// The largest projection sharpness of the design's β continuation (16 without a filter).
pub fn beta_max(d: &Design) -> f64 {
    d.filter
        .as_ref()
        .map(|f| f.projection.beta_max)
        .unwrap_or(16.0)
}

/// The driver settings `optimise` runs a design's `optimizer` block with (β continuation
/// from 1 up to `beta_max`, Svanberg's initial asymptotes).
pub fn driver_settings(opt: &Optimizer, beta_max: f64) -> DriverSettings {
    DriverSettings {
        method: match opt.method {
            OptimizerMethod::Mma => Method::Mma,
            OptimizerMethod::Oc => Method::Oc,
        },
        max_iterations: opt.max_iterations,
        tolerance: opt.tolerance,
        move_limit: opt.move_limit,
        asy_init: 0.5,
        continuation: Continuation::doubling(beta_max, opt.max_iterations),
    }
}

/// What `optimise` runs for the design read from `path`: its problem and the settings of
/// its `optimizer` block. The design must have illumination kind 'optimise' and an
/// optimizer.
pub fn optimisation(
    path: &Path,
    d: &Design,
) -> Result<(IlluminationProblem, DriverSettings), ProblemError> {
    if !d.illumination.is_optimise() {
        return Err(missing(
            path,
            "illumination.kind",
            &format!(
                "optimise needs kind 'optimise' (got '{}'); use simulate for a fixed pattern",
                d.illumination.kind_name()
            ),
        ));
    }
    let opt = d
        .optimizer
        .as_ref()
        .ok_or_else(|| missing(path, "optimizer", "required for optimise"))?;
    let pb = problem(path, d)?;
    Ok((pb, driver_settings(opt, beta_max(d))))
}

/// The refinement of looked-up patterns (`inverse lookup --refine`, at most `iterations`
/// iterations) for the base design `d` read from `path`, whose probe is `node`: its problem
/// at β = beta_max with its optimizer's tolerance and move limit.
pub fn refiner(
    path: &Path,
    d: &Design,
    node: usize,
    iterations: usize,
) -> Result<Refiner, ProblemError> {
    let opt = d.optimizer.as_ref().ok_or_else(|| {
        missing(
            path,
            "optimizer",
            "--refine needs the base design's optimizer settings",
        )
    })?;
    if d.domain.is_some() {
        return Err(missing(
            path,
            "domain",
            "--refine refines patterns of every cell: give a base design without a domain",
        ));
    }
    let pb = problem(path, d)?;
    let length = d.geometry.length_scale();
    let values = [opt.tolerance, opt.move_limit, beta_max(d)];
    Ok(Refiner::new(pb, node, length, iterations, values))
}
