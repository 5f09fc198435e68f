//! From a validated design file to the FEM model: mesh, section, supports, loads, probes and
//! the illumination levels.

use std::path::Path;

use lce_fem::mesh::Mesh;
use lce_fem::model::{edge_loads, NodalLoad, ShellModel, Support as FemSupport};
use lce_fem::section::{Actuation, Material};
use lce_fem::statics::gravity_loads;
use nalgebra::Vector3;

use crate::error::DesignError;
use crate::pattern::read_pattern_csv;
use crate::schema::{Design, Edge, Illumination, Load};

/// A probe resolved to a node.
#[derive(Debug, Clone)]
pub struct ResolvedProbe {
    pub name: String,
    pub reference: [f64; 3],
    pub node: usize,
    pub distance: f64,
    /// Set when the node is farther than half an element from the requested point.
    pub warning: Option<String>,
}

/// The model and everything the commands need beside it.
pub struct Built {
    pub model: ShellModel,
    pub probes: Vec<ResolvedProbe>,
}

/// The mesh of a design read by [`load_design`](crate::load_design) (generated from its
/// geometry, or the Gmsh mesh it read).
pub fn mesh_of(design: &Design) -> Result<Mesh, DesignError> {
    design
        .shell_mesh()
        .map(std::sync::Arc::unwrap_or_clone)
        .map_err(|msg| DesignError::Invalid {
            file: design.source.clone().unwrap_or_default(),
            field: "geometry".into(),
            msg,
        })
}

pub fn build(design: &Design) -> Result<Built, lce_fem::FemError> {
    let mesh = design
        .shell_mesh()
        .map(std::sync::Arc::unwrap_or_clone)
        .map_err(lce_fem::FemError::InvalidModel)?;
    let edge_nodes = |e: &Edge| mesh.node_sets.get(e.as_str()).cloned().unwrap_or_default();
    let mut supports = Vec::new();
    for s in &design.supports {
        let kind = s.fem_kind();
        let nodes = match (&s.edge, s.node) {
            (Some(e), _) => edge_nodes(e),
            (None, Some(p)) => mesh
                .nearest_node(p, None)
                .map(|n| vec![n.node])
                .unwrap_or_default(),
            (None, None) => Vec::new(),
        };
        supports.push(FemSupport { nodes, kind });
    }
    let mut loads: Vec<NodalLoad> = Vec::new();
    for l in &design.loads {
        match l {
            Load::EdgeMoment { edge, moment } => loads.extend(edge_loads(
                &mesh,
                &edge_nodes(edge),
                Vector3::zeros(),
                Vector3::from(*moment),
            )),
            Load::EdgeForce { edge, force } => loads.extend(edge_loads(
                &mesh,
                &edge_nodes(edge),
                Vector3::from(*force),
                Vector3::zeros(),
            )),
            Load::PointForce { at, force } => {
                if let Some(n) = mesh.nearest_node(*at, None) {
                    loads.push(NodalLoad {
                        node: n.node,
                        force: Vector3::from(*force),
                        moment: Vector3::zeros(),
                    });
                }
            }
            Load::Gravity {
                density,
                acceleration,
            } => loads.extend(gravity_loads(
                &mesh,
                design.geometry.thickness(),
                *density,
                Vector3::from(*acceleration),
            )),
        }
    }
    let h = mesh.element_size;
    let probes = design
        .probes
        .iter()
        .map(|(name, p)| {
            let at = p.point();
            let edge = p.edge();
            let found = mesh
                .nearest_node(at, edge.as_ref().map(|e| e.as_str()))
                .ok_or_else(|| {
                    lce_fem::FemError::InvalidModel(format!(
                        "probe '{name}': the mesh has no node set '{}'",
                        edge.as_ref().map(|e| e.as_str()).unwrap_or_default()
                    ))
                })?;
            let warning = (found.distance > 0.5 * h).then(|| {
                format!(
                    "probe '{name}': nearest node is {:.3} away, more than half an element ({:.3})",
                    found.distance,
                    0.5 * h
                )
            });
            Ok(ResolvedProbe {
                name: name.clone(),
                reference: mesh.nodes[found.node],
                node: found.node,
                distance: found.distance,
                warning,
            })
        })
        .collect::<Result<Vec<_>, lce_fem::FemError>>()?;
    let profile = design.actuation.profile.to_fem();
    let material = Material {
        young: design.material.young,
        poisson: design.material.poisson,
    };
    let actuation = Actuation {
        strain_parallel: design.actuation.strain_parallel,
        strain_perpendicular: design.actuation.strain_perpendicular,
        profile,
    };
    let thickness = design.geometry.thickness();
    let model = match (
        &design.actuation.cell_directors.0,
        design.actuation.director,
    ) {
        (Some(directors), _) => ShellModel::with_cell_directors(
            mesh,
            thickness,
            material,
            actuation,
            &directors
                .iter()
                .map(|d| Vector3::from(*d))
                .collect::<Vec<_>>(),
            &supports,
            &loads,
        )?,
        (None, Some(v)) => ShellModel::with_director(
            mesh,
            thickness,
            material,
            actuation,
            Vector3::from(v),
            &supports,
            &loads,
        )?,
        (None, None) => ShellModel::new(
            mesh,
            thickness,
            material,
            actuation,
            design.actuation.director_deg,
            &supports,
            &loads,
        )?,
    };
    Ok(Built { model, probes })
}

/// Illumination level per design cell from the design (or an explicit pattern file).
pub fn illumination(
    design: &Design,
    mesh: &Mesh,
    pattern: Option<&Path>,
) -> Result<Vec<f64>, DesignError> {
    let n = mesh.n_cells();
    if let Some(p) = pattern {
        return read_pattern_csv(p, n);
    }
    match &design.illumination {
        Illumination::Uniform { level } => Ok(vec![*level; n]),
        Illumination::Rects { rects } => Ok(mesh
            .cell_centroids()
            .iter()
            .map(|c| {
                let inside = rects.iter().any(|r| c[0] >= r[0] && c[0] <= r[2] && c[1] >= r[1] && c[1] <= r[3]);
                if inside {
                    1.0
                } else {
                    0.0
                }
            })
            .collect()),
        Illumination::File { .. } => {
            let p = design.illumination_file().expect("file illumination has a path");
            read_pattern_csv(&p, n)
        }
        Illumination::Regions { regions, level } => {
            let mut levels = vec![0.0; n];
            let centroids = mesh.cell_centroids();
            for (i, region) in regions.iter().enumerate() {
                let name = region.name();
                let bad = |field: String, msg: String| DesignError::Invalid {
                    file: design.source.clone().unwrap_or_default(),
                    field,
                    msg,
                };
                let cells = mesh.element_sets.get(name).ok_or_else(|| {
                    bad(
                        "illumination.regions".into(),
                        format!("the mesh has no element set '{name}'"),
                    )
                })?;
                let within = |c: &usize| match region.x_range() {
                    None => true,
                    Some([x0, x1]) => (x0..=x1).contains(&centroids[*c][0]),
                };
                let lit: Vec<usize> = cells.iter().copied().filter(within).collect();
                if let (true, Some([x0, x1])) = (lit.is_empty(), region.x_range()) {
                    let (lo, hi) = cells.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, &c| {
                        (m.0.min(centroids[c][0]), m.1.max(centroids[c][0]))
                    });
                    return Err(bad(
                        format!("illumination.regions[{i}].x"),
                        format!(
                            "[{x0}, {x1}] holds no cell of '{name}' (its cells' centroids lie \
                             at {lo:.6} <= x <= {hi:.6})"
                        ),
                    ));
                }
                for c in lit {
                    levels[c] = *level;
                }
            }
            Ok(levels)
        }
        Illumination::Optimise {} => Err(DesignError::Invalid {
            file: design.source.clone().unwrap_or_default(),
            field: "illumination.kind".into(),
            msg: "'optimise' has no fixed pattern to simulate: give one with --pattern pattern.csv, or use kind uniform, rects or file".into(),
        }),
    }
}

/// The pattern statistics of result.json (docs/design-files.md, Output): illuminated area
/// fraction, centre of the illumination and non-discreteness.
pub struct PatternStats {
    pub illuminated_fraction: f64,
    pub center: [f64; 2],
    pub non_discreteness: f64,
}

pub fn pattern_stats(mesh: &Mesh, level: &[f64]) -> PatternStats {
    let areas = mesh.cell_areas();
    let cent = mesh.cell_centroids();
    let lit: f64 = areas.iter().zip(level).map(|(a, l)| a * l).sum();
    let mut c = [0.0; 2];
    for ((a, l), p) in areas.iter().zip(level).zip(&cent) {
        c[0] += a * l * p[0];
        c[1] += a * l * p[1];
    }
    if lit > 0.0 {
        c = [c[0] / lit, c[1] / lit];
    } else {
        c = [f64::NAN, f64::NAN];
    }
    PatternStats {
        illuminated_fraction: lce_opt::problem::illuminated_fraction(
            level,
            &lce_opt::problem::area_weights(&areas),
        ),
        center: c,
        non_discreteness: lce_opt::problem::non_discreteness(level),
    }
}

/// Newton settings of a design's `solver` block.
pub fn newton_settings(d: &Design) -> lce_fem::solver::NewtonSettings {
    lce_fem::solver::NewtonSettings {
        load_steps: d.solver.load_steps,
        tolerance: d.solver.newton_tolerance,
        max_iterations: d.solver.max_newton_iterations,
        line_search: d.solver.line_search,
        min_step: d.solver.min_step,
        symmetric_tangent: None,
        secant_steps: d.solver.secant_steps,
        secant_window: d.solver.secant_window,
    }
}

/// The arc-length settings of a design's `solver.path_following`, None without it (load
/// stepping).
pub fn arc_length_settings(d: &Design) -> Option<lce_fem::solver::ArcLengthSettings> {
    match d.solver.path_following.as_ref()? {
        crate::schema::PathFollowing::ArcLength {
            initial_increment,
            max_steps,
            desired_iterations,
            max_length,
            min_length,
        } => Some(lce_fem::solver::ArcLengthSettings {
            initial_increment: *initial_increment,
            max_steps: *max_steps,
            desired_iterations: *desired_iterations,
            max_length: *max_length,
            min_length: *min_length,
        }),
    }
}

/// The coarse levels of a design's cold solves (docs/theory.md §6), finest first: the same
/// design on meshes with half the cells in each direction, as long as both cell counts are
/// even and the halved ones at least 4. No levels (no coarse start) for a geometry other
/// than the structured rectangle and annulus, for a director given per element (a file
/// for the fine mesh's cells), if the mesh does not halve, if a halved model is no coarsening of the finer one (`CoarseLevel::new`), or if the
/// design's `solver.coarse_start` is off.
pub fn coarse_levels(
    design: &Design,
    model: &ShellModel,
) -> Result<Vec<lce_fem::coarse::CoarseLevel>, lce_fem::FemError> {
    if !design.solver.coarse_start
        || !design.geometry.is_structured()
        || design.actuation.director_file.is_some()
    {
        return Ok(Vec::new());
    }
    let (nx, ny) = (design.mesh.nx, design.mesh.ny);
    if nx % 2 != 0 || ny % 2 != 0 || nx / 2 < 4 || ny / 2 < 4 {
        return Ok(Vec::new());
    }
    let mut coarse = design.clone();
    coarse.mesh.nx /= 2;
    coarse.mesh.ny /= 2;
    let coarse_model = build(&coarse)?.model;
    let inner = coarse_levels(&coarse, &coarse_model)?;
    Ok(
        match lce_fem::coarse::CoarseLevel::new(model, coarse_model) {
            Some(level) => std::iter::once(level).chain(inner).collect(),
            None => Vec::new(),
        },
    )
}

/// The equilibrium solver of a design's model: its `solver` settings and coarse levels.
pub fn newton(
    design: &Design,
    model: &ShellModel,
) -> Result<lce_fem::multilevel::EquilibriumSolver, lce_fem::FemError> {
    lce_fem::multilevel::EquilibriumSolver::new(model, newton_settings(design))?
        .with_coarse_levels(coarse_levels(design, model)?)
}
