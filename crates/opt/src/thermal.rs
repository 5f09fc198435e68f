//! The thermal chain of an illumination problem (docs/theory.md §8, §11–12): the light level
//! ℓ_c of each cell → its absorbed power P_c = a_c ℓ_c (a_c the power the cell absorbs fully
//! lit) → the steady temperature → the thermal source's field θ_c = T_c − T_ref, which the
//! shell reads in place of the light level; and the power budget Σ_c P_c ≤ P_max.
//!
//! The gradient back to the levels is dJ/dℓ_c = a_c dJ/dP_c, with dJ/dP_c by
//! `lce_fem::thermal_field::power_gradient` (the shell adjoint, then the heat adjoint).

use lce_fem::linear::LinearSolver;
use lce_fem::model::{ShellModel, ShellState};
use lce_fem::thermal_field::{self, FieldSolution, TemperatureField};
use lce_fem::FemError;

use crate::OptError;

/// The heat problem between the light and the shell.
pub struct ThermalChain {
    /// The factorised heat problem and T_ref.
    pub field: TemperatureField,
    /// a_c, the power (W) each cell absorbs at level 1.
    power_per_level: Vec<f64>,
    /// P_max of the power budget Σ_c P_c ≤ P_max (None: the problem keeps its area limit).
    pub power_max: Option<f64>,
}

impl ThermalChain {
    /// The chain of `field` with the fully lit powers `power_per_level` (one per cell of
    /// the heat problem, each ≥ 0) and an optional budget `power_max` (> 0).
    ///
    /// # Errors
    /// [`OptError::DimensionMismatch`] or [`OptError::InvalidParameter`] for powers or a
    /// budget out of range.
    pub fn new(
        field: TemperatureField,
        power_per_level: Vec<f64>,
        power_max: Option<f64>,
    ) -> Result<Self, OptError> {
        if power_per_level.len() != field.heat().n_cells() {
            return Err(OptError::DimensionMismatch {
                what: "absorbed power per level vs heat cells",
                expected: field.heat().n_cells(),
                got: power_per_level.len(),
            });
        }
        if let Some(&bad) = power_per_level
            .iter()
            .find(|a| !(a.is_finite() && **a >= 0.0))
        {
            return Err(OptError::InvalidParameter {
                name: "power_per_level",
                value: bad,
                reason: "a cell's absorbed power must be finite and >= 0",
            });
        }
        if let Some(p) = power_max.filter(|p| !(p.is_finite() && *p > 0.0)) {
            return Err(OptError::InvalidParameter {
                name: "power_max",
                value: p,
                reason: "the power budget must be finite and > 0",
            });
        }
        Ok(ThermalChain {
            field,
            power_per_level,
            power_max,
        })
    }

    /// a_c of every cell.
    pub fn power_per_level(&self) -> &[f64] {
        &self.power_per_level
    }

    /// The absorbed power of every cell, P_c = a_c ℓ_c.
    pub fn powers(&self, level: &[f64]) -> Vec<f64> {
        level
            .iter()
            .zip(&self.power_per_level)
            .map(|(l, a)| a * l)
            .collect()
    }

    /// The total absorbed power Σ_c a_c ℓ_c.
    pub fn absorbed(&self, level: &[f64]) -> f64 {
        self.powers(level).iter().sum()
    }

    /// The temperatures under the levels `level`.
    pub fn temperatures(&mut self, level: &[f64]) -> Result<FieldSolution, FemError> {
        let power = self.powers(level);
        Ok(self.field.solve(&power)?)
    }

    /// dJ/dℓ_c = a_c dJ/dP_c of a function of the shell's equilibrium `state` under the
    /// field `excess`, given ∂J/∂u; `linear` holds the tangent's factorisation at `state`.
    pub fn level_gradient(
        &mut self,
        model: &ShellModel,
        state: &ShellState,
        linear: &mut LinearSolver,
        excess: &[f64],
        dj_du: &[f64],
    ) -> Result<Vec<f64>, FemError> {
        let dj_dp =
            thermal_field::power_gradient(model, state, linear, &mut self.field, excess, dj_du)?;
        Ok(dj_dp
            .iter()
            .zip(&self.power_per_level)
            .map(|(g, a)| g * a)
            .collect())
    }
}
