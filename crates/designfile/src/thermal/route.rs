//! The thermal route of a design (docs/theory.md §10–12, docs/design-files.md "thermal"):
//! the lit cells' absorbed power → the steady temperature (one factorisation for any number
//! of powers: the problem is linear in the power) → the cell temperatures → the shell whose
//! strain source is the thermal strain of the cell temperature excess T_c − T_ref.

use std::path::Path;
use std::sync::Arc;

use lce_fem::heat::{Absorption, Conduction, FixedTemperature, HeatBalance, HeatError};
use lce_fem::heat::{HeatModel, SteadyHeat};
use lce_fem::mesh::Mesh;
use lce_fem::model::{NodalLoad, ShellModel, Support, SupportKind};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::section::{Material, PlaneStressSection};
use lce_fem::solver::{Equilibrium, Start, StepLog};
use lce_fem::thermal::ThermalSource;
use lce_fem::FemError;
use lce_nematic::ThermalStrain;
use lce_nematic::{LandauDeGennes, NematicError, OrderLaw, SmoothedLandau, StretchLaw};
use nalgebra::Vector3;

use crate::build::{self, Built};
use crate::error::DesignError;
use crate::schema::Design;

use super::{Heat, Order, Stretch, Thermal, ThermalDirector, ThicknessProfile};

/// Why the thermal route of a design cannot be built or its temperature solved.
#[derive(Debug, thiserror::Error)]
pub enum RouteError {
    /// A value of the design that the route cannot take (bad input).
    #[error(transparent)]
    Design(#[from] DesignError),
    /// The shell model cannot be built (bad input or not, by `FemError::is_bad_input`).
    #[error(transparent)]
    Fem(#[from] FemError),
    /// The heat problem's linear solve failed (a failure on valid input).
    #[error("the heat problem: {0}")]
    Heat(HeatError),
}

/// The temperature of one absorbed power.
#[derive(Debug, Clone, PartialEq)]
pub struct Temperatures {
    /// Per node (K).
    pub nodal: Vec<f64>,
    /// Per design cell, the area-weighted mean of its triangles' nodal means (K).
    pub cell: Vec<f64>,
    /// Where the absorbed power goes (W).
    pub balance: HeatBalance,
}

/// The smallest, largest and area-weighted mean temperature (K).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemperatureRange {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
}

impl Temperatures {
    /// min and max over the nodes, and the mean ∫T dA / A (exact for the linear field:
    /// Σ_c A_c T_c / Σ_c A_c).
    pub fn range(&self, cell_areas: &[f64]) -> TemperatureRange {
        let (min, max) = self
            .nodal
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
                (a.min(t), b.max(t))
            });
        let area: f64 = cell_areas.iter().sum();
        let weighted: f64 = cell_areas.iter().zip(&self.cell).map(|(a, t)| a * t).sum();
        TemperatureRange {
            min,
            max,
            mean: weighted / area,
        }
    }
}

/// The source of a heat solve: the design's incident power (W) or intensity (W/m²), whichever
/// it gives, at the value `incident`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    Power,
    Intensity,
}

/// The heat problem and the shell of a thermal design, factorised once.
pub struct Route {
    /// The shell with the thermal strain source, and the probes.
    pub built: Built,
    pub heat: HeatModel,
    steady: SteadyHeat,
    /// The shell's equilibrium solver (the design's `solver` settings; no coarse-mesh start,
    /// which assumes a source linear in the field).
    pub solver: EquilibriumSolver,
    /// The illumination level of each design cell (the lit cells).
    pub levels: Vec<f64>,
    /// The design's incident power (W) or intensity (W/m²).
    pub incident: f64,
    source: Source,
    absorptance: f64,
    /// The design's length unit in metres.
    metres: f64,
    pub reference_temperature: f64,
}

fn invalid(design: &Design, field: &str, msg: impl std::fmt::Display) -> DesignError {
    DesignError::Invalid {
        file: design.source.clone().unwrap_or_default(),
        field: field.to_string(),
        msg: msg.to_string(),
    }
}

/// The shell of a thermal design with the thermal source, its heat problem (not yet
/// factorised) and the shell's equilibrium solver: what a route and an optimisation share.
pub struct ThermalShell {
    /// The shell with the thermal strain source, and the probes.
    pub built: Built,
    pub heat: HeatModel,
    /// The design's `solver` settings; no coarse-mesh start, which assumes a source linear
    /// in the field.
    pub solver: EquilibriumSolver,
}

/// The `thermal` section of `design` (an error naming it if there is none).
fn thermal_section(design: &Design) -> Result<&Thermal, DesignError> {
    design
        .thermal
        .as_ref()
        .ok_or_else(|| invalid(design, "thermal", "the design has no thermal section"))
}

/// The thermal shell of `design`: the supports, loads and probes as the light's model has
/// them (its zero strain), then the same shell with the thermal source, and the heat problem
/// on its mesh.
pub fn thermal_shell(design: &Design) -> Result<ThermalShell, RouteError> {
    let t = thermal_section(design)?;
    let light = build::build(design)?;
    let strain = thermal_strain(design, t)?;
    let section = PlaneStressSection {
        material: Material {
            young: design.material.young,
            poisson: design.material.poisson,
        },
        thickness: design.geometry.thickness(),
    };
    let (supports, loads) = supports_and_loads(&light.model);
    let source = Arc::new(thermal_source(design, t, strain)?);
    let model = match (t.director, &design.actuation.cell_directors.0) {
        (None, Some(directors)) => ShellModel::with_physics_cell_directors(
            light.model.mesh.clone(),
            Arc::new(section),
            source,
            &directors
                .iter()
                .map(|d| Vector3::from(*d))
                .collect::<Vec<_>>(),
            &supports,
            &loads,
        )?,
        (None, None) => ShellModel::with_physics(
            light.model.mesh.clone(),
            Arc::new(section),
            source,
            t.director_deg,
            &supports,
            &loads,
        )?,
        (Some(ThermalDirector::AlongWalls), _) => ShellModel::with_physics_cell_directors(
            light.model.mesh.clone(),
            Arc::new(section),
            source,
            &wall_directors(design, t, &light.model.mesh)?,
            &supports,
            &loads,
        )?,
    };
    let heat = heat_model(design, t, &model)?;
    let solver = EquilibriumSolver::new(&model, build::newton_settings(design))?;
    Ok(ThermalShell {
        built: Built {
            model,
            probes: light.probes,
        },
        heat,
        solver,
    })
}

/// The power (W) each cell of `heat` absorbs fully lit under the intensity of the thermal
/// design `design`, a_c = α I s² A_c (docs/design-files.md, "thermal"); a design that gives
/// a total power instead has none.
pub fn power_per_level(design: &Design, heat: &HeatModel) -> Result<Vec<f64>, RouteError> {
    let t = thermal_section(design)?;
    let Some(intensity) = t.heat.intensity else {
        return Err(invalid(
            design,
            "thermal.heat.intensity",
            "missing: the absorbed power per level needs an intensity",
        )
        .into());
    };
    let s = t.length_unit.metres();
    let ones = vec![1.0; heat.n_cells()];
    heat.absorbed_power(&Absorption::Intensity {
        intensity: intensity * s * s,
        absorptance: t.heat.absorptance,
        levels: &ones,
    })
    .map_err(RouteError::Heat)
}

impl Route {
    /// The route of the thermal design `design` under its illumination (or that of the
    /// pattern file `pattern`).
    pub fn new(design: &Design, pattern: Option<&Path>) -> Result<Route, RouteError> {
        let t = thermal_section(design)?;
        let ThermalShell {
            built,
            heat,
            solver,
        } = thermal_shell(design)?;
        let levels = build::illumination(design, &built.model.mesh, pattern)?;
        let steady = SteadyHeat::new(&heat).map_err(RouteError::Heat)?;
        let (source, incident) = match (t.heat.power, t.heat.intensity) {
            (Some(p), _) => (Source::Power, p),
            (None, Some(i)) => (Source::Intensity, i),
            (None, None) => {
                return Err(invalid(design, "thermal.heat.power", "missing").into());
            }
        };
        let route = Route {
            built,
            heat,
            steady,
            solver,
            levels,
            incident,
            source,
            absorptance: t.heat.absorptance,
            metres: t.length_unit.metres(),
            reference_temperature: t.reference_temperature,
        };
        // a power on no lit cell is bad input, found before anything is solved
        route
            .cell_powers(route.incident)
            .map_err(|e| RouteError::Design(invalid(design, route.source_field(), e)))?;
        Ok(route)
    }

    /// `thermal.heat.power` or `thermal.heat.intensity`, whichever the design gives.
    pub fn source_field(&self) -> &'static str {
        match self.source {
            Source::Power => "thermal.heat.power",
            Source::Intensity => "thermal.heat.intensity",
        }
    }

    /// The absorbed power of each cell (W) at the incident power or intensity `incident`:
    /// α P A_c ℓ_c / Σ A_e ℓ_e, or α I s² ℓ_c A_c (A_c in design lengths, s the unit in m).
    pub fn cell_powers(&self, incident: f64) -> Result<Vec<f64>, HeatError> {
        let absorption = match self.source {
            Source::Power => Absorption::TotalPower {
                power: self.absorptance * incident,
                levels: &self.levels,
            },
            Source::Intensity => Absorption::Intensity {
                intensity: incident * self.metres * self.metres,
                absorptance: self.absorptance,
                levels: &self.levels,
            },
        };
        self.heat.absorbed_power(&absorption)
    }

    /// The steady temperature at the incident power or intensity `incident`, by the
    /// factorisation made once.
    pub fn temperatures(&mut self, incident: f64) -> Result<Temperatures, RouteError> {
        let power = self.cell_powers(incident).map_err(RouteError::Heat)?;
        let nodal = self
            .steady
            .solve(&self.heat, &power)
            .map_err(RouteError::Heat)?;
        Ok(self.temperatures_of(nodal, &power))
    }

    /// The cell temperatures and the heat balance of the nodal temperature `nodal` under the
    /// cell powers `power`.
    pub fn temperatures_of(&self, nodal: Vec<f64>, power: &[f64]) -> Temperatures {
        let cell = self.heat.cell_temperatures(&nodal);
        let balance = self.heat.balance(&nodal, power);
        Temperatures {
            nodal,
            cell,
            balance,
        }
    }

    /// The design's length unit in metres.
    pub fn length_unit_metres(&self) -> f64 {
        self.metres
    }

    /// The temperature at `incident` and the shell's equilibrium under it, load-stepped from
    /// the flat state (`on_step` sees each increment).
    pub fn solve(
        &mut self,
        incident: f64,
        on_step: &mut dyn FnMut(&StepLog),
    ) -> Result<(Temperatures, Equilibrium), RouteError> {
        let t = self.temperatures(incident)?;
        let field = self.field(&t);
        let eq = self
            .solver
            .solve(&self.built.model, &field, Start::Cold, on_step)?;
        Ok((t, eq))
    }

    /// The shell's field: the cell temperature excess T_c − T_ref (docs/theory.md §11).
    pub fn field(&self, t: &Temperatures) -> Vec<f64> {
        t.cell
            .iter()
            .map(|tc| tc - self.reference_temperature)
            .collect()
    }
}

/// Per node, the supports (its fixed DOFs) and the loads (its load vector at load factor 1)
/// of `model`: the same model is built again from them with another strain source.
fn supports_and_loads(model: &ShellModel) -> (Vec<Support>, Vec<NodalLoad>) {
    let mut supports = Vec::new();
    let mut loads = Vec::new();
    for n in 0..model.mesh.n_nodes() {
        let dofs = 6 * n..6 * n + 6;
        let mut fixed = [false; 6];
        for (k, f) in fixed.iter_mut().enumerate() {
            *f = model.equation[6 * n + k].is_none();
        }
        if fixed.iter().any(|f| *f) {
            supports.push(Support {
                nodes: vec![n],
                kind: SupportKind::Fixed(fixed),
            });
        }
        let e = &model.external[dofs];
        if e.iter().any(|v| *v != 0.0) {
            loads.push(NodalLoad {
                node: n,
                force: Vector3::new(e[0], e[1], e[2]),
                moment: Vector3::new(e[3], e[4], e[5]),
            });
        }
    }
    (supports, loads)
}

/// The director of each cell of a honeycomb for `thermal.director = along_walls`
/// (docs/design-files.md, "thermal"): a wall triangle's along its wall
/// (`Mesh::honeycomb_with_directors`), a solid cell's at `director_deg` from x.
fn wall_directors(
    design: &Design,
    t: &Thermal,
    mesh: &Mesh,
) -> Result<Vec<Vector3<f64>>, DesignError> {
    let field = "thermal.director";
    let spec = design
        .geometry
        .honeycomb_spec()
        .ok_or_else(|| invalid(design, field, "'along_walls' needs a honeycomb geometry"))?;
    let (walls, directions) =
        Mesh::honeycomb_with_directors(&spec).map_err(|e| invalid(design, "geometry", e))?;
    if walls.n_cells() != mesh.n_cells() {
        return Err(invalid(
            design,
            field,
            "the honeycomb's walls do not match the design's mesh",
        ));
    }
    let (sin, cos) = t.director_deg.to_radians().sin_cos();
    Ok(directions
        .iter()
        .map(|d| match d {
            Some([x, y]) => Vector3::new(*x, *y, 0.0),
            None => Vector3::new(cos, sin, 0.0),
        })
        .collect())
}

/// The order law, stretch law and T_ref of the section (docs/theory.md §10–11).
fn thermal_strain(design: &Design, t: &Thermal) -> Result<ThermalStrain, DesignError> {
    let bad = |field: &str, e: NematicError| invalid(design, field, e);
    let sharp = match t.order {
        Order::Landau { a0, b, c, t_s, .. } => LandauDeGennes::new(a0, b, c, t_s),
        Order::Transition {
            t_ni, t_s, q_ni, ..
        } => LandauDeGennes::from_transition(t_ni, t_s, q_ni),
        Order::SecondOrder { a0, c, t_s } => LandauDeGennes::second_order(a0, c, t_s),
    }
    .map_err(|e| bad("thermal.order", e))?;
    let order: Arc<dyn OrderLaw> = match t.order.smoothing() {
        Some(w) => {
            Arc::new(SmoothedLandau::new(sharp, w).map_err(|e| bad("thermal.order.smoothing", e))?)
        }
        None => Arc::new(sharp),
    };
    let stretch = match t.stretch {
        Stretch::QPlusOne {} => StretchLaw::q_plus_one(),
        Stretch::Linear { slope, offset } => {
            StretchLaw::linear(slope, offset).map_err(|e| bad("thermal.stretch", e))?
        }
        Stretch::FreelyJointedChain {} => StretchLaw::freely_jointed_chain(),
    };
    ThermalStrain::new(order, stretch, t.reference_temperature)
        .map_err(|e| bad("thermal.stretch", e))
}

/// The thermal strain source of the section's thickness profile: uniform, or linear with
/// the lit face g (T_c − T_ref) hotter than the dark face (docs/theory.md §11).
fn thermal_source(
    design: &Design,
    t: &Thermal,
    strain: ThermalStrain,
) -> Result<ThermalSource, DesignError> {
    match t.profile {
        None | Some(ThicknessProfile::Uniform {}) => Ok(ThermalSource::uniform(strain)),
        Some(ThicknessProfile::Linear {
            face_difference,
            points,
        }) => ThermalSource::linear_through_thickness(strain, face_difference, points)
            .map_err(|e| invalid(design, "thermal.profile", e)),
    }
}

/// The nodes of the node set `name`, or else of the cells of the element set `name` (each
/// node once, in increasing order); None if the mesh has neither.
fn set_nodes(mesh: &Mesh, name: &str) -> Option<Vec<usize>> {
    if let Some(nodes) = mesh.node_sets.get(name) {
        return Some(nodes.clone());
    }
    let cells = mesh.element_sets.get(name)?;
    let mut nodes: Vec<usize> = cells
        .iter()
        .flat_map(|&c| mesh.cells[c].iter().copied())
        .collect();
    nodes.sort_unstable();
    nodes.dedup();
    Some(nodes)
}

/// The heat problem in design lengths (k s, h_c s² with s the unit in metres) with the
/// fixed temperatures on the named node sets of the mesh.
fn heat_model(design: &Design, t: &Thermal, model: &ShellModel) -> Result<HeatModel, RouteError> {
    let Heat {
        conductivity,
        film_coefficient,
        ambient,
        ref fixed,
        ..
    } = t.heat;
    let s = t.length_unit.metres();
    let mesh = &model.mesh;
    let mut held = Vec::with_capacity(fixed.len());
    for (i, f) in fixed.iter().enumerate() {
        let nodes = set_nodes(mesh, &f.set).ok_or_else(|| {
            let names: Vec<&str> = mesh.node_sets.keys().map(String::as_str).collect();
            invalid(
                design,
                &format!("thermal.heat.fixed[{i}].set"),
                format!(
                    "the mesh has no node set '{}' (its node sets are {})",
                    f.set,
                    names.join(", ")
                ),
            )
        })?;
        held.push(FixedTemperature {
            nodes,
            temperature: f.temperature,
        });
    }
    let conduction = Conduction {
        conductivity: conductivity * s,
        thickness: design.geometry.thickness(),
        film_coefficient: film_coefficient * s * s,
        ambient,
    };
    HeatModel::new(mesh, conduction, &held).map_err(|e| match e {
        HeatError::ConflictingTemperature { .. } => invalid(design, "thermal.heat.fixed", e).into(),
        HeatError::NothingFree | HeatError::Unconstrained => {
            invalid(design, "thermal.heat", e).into()
        }
        HeatError::DegenerateTriangle { .. } => invalid(design, "geometry", e).into(),
        other => RouteError::Heat(other),
    })
}
