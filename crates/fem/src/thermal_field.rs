//! The temperature field of a thermal shell and its sensitivity (docs/theory.md §11–12):
//! absorbed cell powers P → steady nodal temperatures T (one factorisation) → cell
//! temperatures T_c → the thermal source's field θ_c = T_c − T_ref, and the exact gradient
//! of a function J of the shell's equilibrium under θ with respect to the cell powers.
//!
//! The chain back runs the other way: the shell adjoint gives ∂J/∂θ_c through the strain
//! source's derivative at the field value (`sensitivity::illumination_gradient` with θ as
//! the field, docs/theory.md §8), the transpose of the cell means carries it to the nodes
//! (`HeatModel::cell_temperatures_transpose`), and the heat adjoint K_ffᵀ μ = (∂J/∂T)_f
//! gives dJ/dP_c = μᵀ ∂f/∂P_c (`SteadyHeat::adjoint`, docs/theory.md §12).

use crate::error::FemError;
use crate::heat::{HeatError, HeatModel, SteadyHeat};
use crate::linear::LinearSolver;
use crate::model::{ShellModel, ShellState};
use crate::sensitivity::illumination_gradient;

/// A heat problem factorised once, and the reference temperature of the thermal source it
/// feeds.
pub struct TemperatureField {
    heat: HeatModel,
    steady: SteadyHeat,
    reference_temperature: f64,
}

/// The temperatures of one set of cell powers.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldSolution {
    /// Per node.
    pub nodal: Vec<f64>,
    /// Per cell, the area-weighted mean of its triangles' nodal means.
    pub cell: Vec<f64>,
    /// The source's field per cell, θ_c = T_c − T_ref.
    pub excess: Vec<f64>,
}

impl TemperatureField {
    /// Factorise the steady problem of `heat`; the field is measured from
    /// `reference_temperature`.
    pub fn new(heat: HeatModel, reference_temperature: f64) -> Result<Self, HeatError> {
        if !reference_temperature.is_finite() {
            return Err(HeatError::OutOfRange {
                parameter: "reference temperature",
                allowed: "finite",
                value: reference_temperature,
            });
        }
        let steady = SteadyHeat::new(&heat)?;
        Ok(TemperatureField {
            heat,
            steady,
            reference_temperature,
        })
    }

    pub fn heat(&self) -> &HeatModel {
        &self.heat
    }

    pub fn reference_temperature(&self) -> f64 {
        self.reference_temperature
    }

    /// The temperatures under the cell powers `power`.
    pub fn solve(&mut self, power: &[f64]) -> Result<FieldSolution, HeatError> {
        let nodal = self.steady.solve(&self.heat, power)?;
        let cell = self.heat.cell_temperatures(&nodal);
        let excess = cell
            .iter()
            .map(|t| t - self.reference_temperature)
            .collect();
        Ok(FieldSolution {
            nodal,
            cell,
            excess,
        })
    }

    /// dJ/dP_c from ∂J/∂θ_c (one entry per cell): the transpose of the cell means, then the
    /// heat adjoint.
    pub fn power_gradient(&mut self, excess_gradient: &[f64]) -> Result<Vec<f64>, HeatError> {
        if excess_gradient.len() != self.heat.n_cells() {
            return Err(HeatError::Length {
                what: "field gradient",
                expected: self.heat.n_cells(),
                got: excess_gradient.len(),
            });
        }
        let nodal = self.heat.cell_temperatures_transpose(excess_gradient);
        self.steady.adjoint(&self.heat, &nodal)
    }
}

/// The gradient dJ/dP_c (one entry per cell) of a function J of the equilibrium `state` of
/// `model`, whose strain source reads the field `excess` of `field` at load factor 1, given
/// ∂J/∂u over the equations. `linear` must hold the factorisation of the tangent at `state`.
pub fn power_gradient(
    model: &ShellModel,
    state: &ShellState,
    linear: &mut LinearSolver,
    field: &mut TemperatureField,
    excess: &[f64],
    dj_du: &[f64],
) -> Result<Vec<f64>, FemError> {
    let dj_dexcess = illumination_gradient(model, state, linear, excess, 1.0, dj_du)?;
    Ok(field.power_gradient(&dj_dexcess)?)
}
