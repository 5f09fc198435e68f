//! The illumination design problem: design variables ρ → filter → projection → illumination
//! I → equilibrium → objective and area constraint, with exact gradients by the adjoint
//! method and the chain rule through projection and filter (docs/theory.md §8). With a
//! [`ThermalChain`] the shell reads the temperature excess of the absorbed light instead of
//! I, and the constraint may be a power budget in place of the area limit.

use lce_fem::model::{ShellModel, ShellState};
use lce_fem::multilevel::EquilibriumSolver;
use lce_fem::sensitivity::illumination_gradient;
use lce_fem::solver::{Equilibrium, SolveStatus, Start};
use lce_fem::FemError;

use crate::filter::DensityFilter;
use crate::objective::Objective;
use crate::projection::HeavisideProjection;
use crate::thermal::ThermalChain;
use crate::OptError;

/// Everything an optimiser iteration needs from one design.
#[derive(Debug, Clone)]
pub struct DesignEvaluation {
    pub objective: f64,
    /// dJ/dρ
    pub objective_gradient: Vec<f64>,
    /// g = Σ I_e A_e / Σ A_e - S over the design variables' cells, or with a power budget
    /// g = Σ_c P_c − P_max over every cell (feasible when ≤ 0)
    pub constraint: f64,
    /// dg/dρ
    pub constraint_gradient: Vec<f64>,
    /// The level I_e of every cell of the mesh.
    pub illumination: Vec<f64>,
    /// Non-discreteness ND = 4/n Σ_e I_e (1 − I_e) over the n design variables' cells, and
    /// dND/dρ.
    pub non_discreteness: f64,
    pub non_discreteness_gradient: Vec<f64>,
    pub equilibrium: Equilibrium,
    /// Wall time of the adjoint solve and gradient assembly, seconds.
    pub adjoint_s: f64,
    /// With a thermal chain: the temperature of every cell (K) and the total absorbed power.
    pub heat: Option<HeatEvaluation>,
}

/// The heat side of an evaluation through a [`ThermalChain`].
#[derive(Debug, Clone, PartialEq)]
pub struct HeatEvaluation {
    /// T_c per cell.
    pub cell_temperatures: Vec<f64>,
    /// Σ_c P_c.
    pub absorbed_power: f64,
}

/// Non-discreteness of an illumination field, ND = 4/n Σ_e I_e (1 − I_e): 0 for a
/// 0/1 pattern, 1 for I ≡ 1/2.
pub fn non_discreteness(level: &[f64]) -> f64 {
    4.0 / level.len().max(1) as f64 * level.iter().map(|l| l * (1.0 - l)).sum::<f64>()
}

/// ρ → I = P(F(ρ)) with its filter, the projection's threshold and the area weights. The
/// projection's sharpness β is not the problem's: every evaluation is given its projection,
/// whose β the caller owns (the driver's continuation state, `DriverState::beta`).
pub struct IlluminationProblem {
    pub model: ShellModel,
    pub objective: Objective,
    pub filter: DensityFilter,
    /// Threshold η of the Heaviside projection (docs/theory.md §8).
    pub threshold: f64,
    /// Upper bound S of the illuminated area fraction.
    pub fraction_max: f64,
    /// The equilibrium solver of `model` (built for it, with its coarse levels).
    pub solver: EquilibriumSolver,
    /// Start warm-started solves with the last factorisation (the previous design's
    /// equilibrium tangent: `Start::Warm` with `reuse_factorisation`). Off for
    /// finite-difference checks, whose perturbed solves must converge as tightly as the
    /// reference solve (a predictor step with a stale tangent ends the iterations nearer the
    /// tolerance).
    pub warm_predictor: bool,
    /// Transition penalty γ Σ_e (ρ_e − ρ̂_e)² towards the previous pattern ρ̂ of a path
    /// (docs/theory.md §9), added to the objective with its gradient 2γ(ρ − ρ̂).
    pub transition: Option<(Vec<f64>, f64)>,
    /// Upper bound of the non-discreteness ND, a second constraint ND − bound ≤ 0 that the
    /// driver switches on at the final β (None: no such constraint).
    pub non_discreteness_max: Option<f64>,
    area_weight: Vec<f64>,
    domain: Option<DesignDomain>,
    thermal: Option<ThermalChain>,
}

/// The design domain of a problem (docs/design-files.md, the optimisation problem): the
/// cells whose illumination the design variables decide, one variable each in this order,
/// and the fixed level of every other cell.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignDomain {
    /// The domain's cells, ascending and without repeats.
    pub cells: Vec<usize>,
    /// The illumination level of the cells outside the domain (0 dark, 1 lit).
    pub outside_level: f64,
}

/// The cells' area weights w_e = A_e / Σ_j A_j of the area fraction.
pub fn area_weights(areas: &[f64]) -> Vec<f64> {
    let total: f64 = areas.iter().sum();
    areas.iter().map(|a| a / total).collect()
}

/// Illuminated area fraction Σ_e I_e w_e with the area weights w_e = A_e / Σ_j A_j
/// ([`area_weights`]; docs/theory.md §8).
pub fn illuminated_fraction(level: &[f64], area_weight: &[f64]) -> f64 {
    level.iter().zip(area_weight).map(|(l, w)| l * w).sum()
}

impl IlluminationProblem {
    pub fn new(
        model: ShellModel,
        objective: Objective,
        filter: DensityFilter,
        threshold: f64,
        fraction_max: f64,
        solver: EquilibriumSolver,
    ) -> Self {
        let area_weight = area_weights(&model.mesh.cell_areas());
        IlluminationProblem {
            model,
            objective,
            filter,
            threshold,
            fraction_max,
            solver,
            warm_predictor: true,
            transition: None,
            non_discreteness_max: None,
            area_weight,
            domain: None,
            thermal: None,
        }
    }

    /// The problem with only the cells of `domain` as design variables, whose filter (the
    /// problem's) is over the domain's cells in its order: the area fraction and the
    /// non-discreteness count the domain's cells alone, and the other cells keep the
    /// domain's outside level.
    ///
    /// # Errors
    /// [`OptError::DimensionMismatch`] if the filter does not have one row per domain cell,
    /// [`OptError::InvalidParameter`] if the cells are not ascending, distinct and on the
    /// mesh, or the outside level is not in [0, 1].
    pub fn on_domain(mut self, domain: DesignDomain) -> Result<Self, OptError> {
        if self.filter.len() != domain.cells.len() {
            return Err(OptError::DimensionMismatch {
                what: "filter vs domain cells",
                expected: domain.cells.len(),
                got: self.filter.len(),
            });
        }
        let n = self.model.n_cells();
        let ordered = domain.cells.windows(2).all(|w| w[0] < w[1]);
        if domain.cells.is_empty() || !ordered || domain.cells.iter().any(|&c| c >= n) {
            return Err(OptError::InvalidParameter {
                name: "domain.cells",
                value: domain.cells.len() as f64,
                reason: "the domain's cells must be ascending, distinct and cells of the mesh",
            });
        }
        if !(0.0..=1.0).contains(&domain.outside_level) {
            return Err(OptError::InvalidParameter {
                name: "domain.outside_level",
                value: domain.outside_level,
                reason: "the level outside the domain must be in [0, 1]",
            });
        }
        let areas = self.model.mesh.cell_areas();
        let domain_areas: Vec<f64> = domain.cells.iter().map(|&c| areas[c]).collect();
        self.area_weight = area_weights(&domain_areas);
        self.domain = Some(domain);
        Ok(self)
    }

    /// The problem whose shell reads the temperature excess of `chain` (its heat problem on
    /// the model's cells) in place of the light level; with the chain's power budget the
    /// constraint is Σ P_c ≤ P_max instead of the area limit.
    ///
    /// # Errors
    /// [`OptError::DimensionMismatch`] if the heat problem's cells are not the model's.
    pub fn with_thermal(mut self, chain: ThermalChain) -> Result<Self, OptError> {
        let cells = chain.power_per_level().len();
        if cells != self.model.n_cells() {
            return Err(OptError::DimensionMismatch {
                what: "thermal chain cells vs model cells",
                expected: self.model.n_cells(),
                got: cells,
            });
        }
        self.thermal = Some(chain);
        Ok(self)
    }

    /// The thermal chain (None: the light's strain).
    pub fn thermal(&self) -> Option<&ThermalChain> {
        self.thermal.as_ref()
    }

    /// The power budget P_max of a thermal chain that has one.
    pub fn power_max(&self) -> Option<f64> {
        self.thermal.as_ref().and_then(|t| t.power_max)
    }

    /// The scale of the first constraint, g / scale as the update sees it: P_max with a
    /// power budget, else S.
    pub fn constraint_scale(&self) -> f64 {
        self.power_max().unwrap_or(self.fraction_max)
    }

    /// The uniform start ρ₀ of a run: S, or with a power budget the level at which the
    /// domain's cells absorb P_max beside the fixed cells (at most 1).
    pub fn start_level(&self) -> f64 {
        let (Some(t), Some(p_max)) = (&self.thermal, self.power_max()) else {
            return self.fraction_max;
        };
        let a = t.power_per_level();
        let own: f64 = self.domain_levels(a).iter().sum();
        let fixed = match &self.domain {
            Some(d) => t.absorbed(&vec![d.outside_level; a.len()]) - d.outside_level * own,
            None => 0.0,
        };
        ((p_max - fixed) / own).clamp(0.0, 1.0)
    }

    /// The field the shell reads under the levels of all cells `level`: the levels
    /// themselves, or through a thermal chain the cell temperature excess.
    pub fn shell_field<'a>(
        &mut self,
        level: &'a [f64],
    ) -> Result<std::borrow::Cow<'a, [f64]>, FemError> {
        match &mut self.thermal {
            Some(t) => Ok(std::borrow::Cow::Owned(t.temperatures(level)?.excess)),
            None => Ok(std::borrow::Cow::Borrowed(level)),
        }
    }

    /// The design domain (None: every cell is a design variable).
    pub fn domain(&self) -> Option<&DesignDomain> {
        self.domain.as_ref()
    }

    /// Number of design variables: the domain's cells, or every cell of the mesh.
    pub fn n_variables(&self) -> usize {
        match &self.domain {
            Some(d) => d.cells.len(),
            None => self.model.n_cells(),
        }
    }

    /// The levels of the design variables' cells, from the levels of all cells.
    pub fn domain_levels<'a>(&self, level: &'a [f64]) -> std::borrow::Cow<'a, [f64]> {
        match &self.domain {
            Some(d) => d.cells.iter().map(|&c| level[c]).collect(),
            None => std::borrow::Cow::Borrowed(level),
        }
    }

    /// The projection with the problem's threshold η and sharpness `beta` (an error for a β
    /// that is not finite and positive).
    pub fn projection(&self, beta: f64) -> Result<HeavisideProjection, OptError> {
        HeavisideProjection::new(self.threshold, beta)
    }

    /// Physical illumination I = P(F(ρ)) of every cell (the outside level off the design
    /// domain) and the filtered field F(ρ) of the design variables.
    pub fn illumination(
        &self,
        projection: &HeavisideProjection,
        rho: &[f64],
    ) -> (Vec<f64>, Vec<f64>) {
        let mut filtered = vec![0.0; rho.len()];
        self.filter.apply(rho, &mut filtered);
        let mut level = vec![0.0; rho.len()];
        projection.project(&filtered, &mut level);
        let level = match &self.domain {
            Some(d) => {
                let mut all = vec![d.outside_level; self.model.n_cells()];
                for (&c, l) in d.cells.iter().zip(level) {
                    all[c] = l;
                }
                all
            }
            None => level,
        };
        (level, filtered)
    }

    /// Illuminated area fraction Σ I_e A_e / Σ A_e of the design variables' cells (the
    /// domain's, or every cell) from the levels of all cells.
    pub fn fraction(&self, level: &[f64]) -> f64 {
        illuminated_fraction(&self.domain_levels(level), &self.area_weight)
    }

    /// Chain rule back to ρ: dJ/dρ = Fᵀ (P'(F ρ) ⊙ dJ/dI), with dJ/dI of the design
    /// variables' cells.
    pub fn pull_back(
        &self,
        projection: &HeavisideProjection,
        filtered: &[f64],
        d_di: &[f64],
    ) -> Vec<f64> {
        let mut slope = vec![0.0; filtered.len()];
        projection.derivative(filtered, &mut slope);
        let through: Vec<f64> = d_di.iter().zip(&slope).map(|(g, s)| g * s).collect();
        let mut out = vec![0.0; filtered.len()];
        self.filter.apply_transpose(&through, &mut out);
        out
    }

    /// Evaluate objective, constraint and both gradients at ρ under `projection`, starting
    /// Newton from `start` (load stepping from the flat state if None or if the warm start
    /// fails).
    pub fn evaluate(
        &mut self,
        rho: &[f64],
        projection: &HeavisideProjection,
        start: Option<&ShellState>,
    ) -> Result<DesignEvaluation, FemError> {
        let (level, filtered) = self.illumination(projection, rho);
        let heat = match &mut self.thermal {
            Some(t) => Some(t.temperatures(&level)?),
            None => None,
        };
        let field: &[f64] = heat.as_ref().map_or(&level, |h| &h.excess);
        let start = match start {
            Some(state) => Start::Warm {
                state: state.clone(),
                reuse_factorisation: self.warm_predictor,
            },
            None => Start::Cold,
        };
        let equilibrium = self.solver.solve(&self.model, field, start, &mut |_| {})?;
        let t_adj = std::time::Instant::now();
        let (objective, objective_gradient) = if equilibrium.status == SolveStatus::Converged {
            let (mut j, dj_du) = self.objective.evaluate(&self.model, &equilibrium.state);
            let linear = &mut self.solver.newton.linear;
            let dj_di = match &mut self.thermal {
                Some(t) => {
                    t.level_gradient(&self.model, &equilibrium.state, linear, field, &dj_du)?
                }
                None => illumination_gradient(
                    &self.model,
                    &equilibrium.state,
                    linear,
                    field,
                    1.0,
                    &dj_du,
                )?,
            };
            let mut g = self.pull_back(projection, &filtered, &self.domain_levels(&dj_di));
            if let Some((anchor, gamma)) = &self.transition {
                for ((ge, r), a) in g.iter_mut().zip(rho).zip(anchor) {
                    j += gamma * (r - a) * (r - a);
                    *ge += 2.0 * gamma * (r - a);
                }
            }
            (j, g)
        } else {
            (f64::NAN, vec![f64::NAN; rho.len()])
        };
        let (constraint, constraint_gradient) = match (&self.thermal, self.power_max()) {
            (Some(t), Some(p_max)) => {
                let a = self.domain_levels(t.power_per_level());
                let g = self.pull_back(projection, &filtered, &a);
                (t.absorbed(&level) - p_max, g)
            }
            _ => {
                let g = self.pull_back(projection, &filtered, &self.area_weight);
                (self.fraction(&level) - self.fraction_max, g)
            }
        };
        let heat = match (heat, &self.thermal) {
            (Some(h), Some(t)) => Some(HeatEvaluation {
                cell_temperatures: h.cell,
                absorbed_power: t.absorbed(&level),
            }),
            _ => None,
        };
        let own = self.domain_levels(&level);
        let d_nd: Vec<f64> = own
            .iter()
            .map(|l| 4.0 / own.len() as f64 * (1.0 - 2.0 * l))
            .collect();
        let non_discreteness_gradient = self.pull_back(projection, &filtered, &d_nd);
        let adjoint_s = t_adj.elapsed().as_secs_f64();
        let non_discreteness = non_discreteness(&own);
        Ok(DesignEvaluation {
            non_discreteness,
            non_discreteness_gradient,
            adjoint_s,
            objective,
            objective_gradient,
            constraint,
            constraint_gradient,
            illumination: level,
            equilibrium,
            heat,
        })
    }
}
