//! The light of a design's dynamic run from a direction (docs/design-files.md, "dynamics";
//! docs/theory.md §14, "Light from a direction"): the design's illumination level of each
//! cell, scaled by the intensity and the schedule λ(t), times the cell's exposure
//! max(0, −n·l) v (`DirectionalLight::exposure`: its current normal n and its visibility v,
//! self-shadowing included), on the cells of the sector facing the light only.

use lce_fem::dynamics::{DirectionalLight, DynamicsError, LightField, LoadSchedule};
use lce_fem::model::{ShellModel, ShellState};
use lce_fem::FemError;

/// I_c(t) = L_c λ(t) e_c where e_c = max(0, −n_c·l) v_c ≥ cos(θ/2), else 0: L_c the design's
/// level of cell c times the intensity, θ the lit sector (180°: every cell facing the light).
pub(super) struct SectorLight {
    pub light: DirectionalLight,
    /// L_c, one per design cell.
    pub levels: Vec<f64>,
    pub schedule: Box<dyn LoadSchedule>,
    /// cos(θ/2), 0 for θ = 180°.
    pub cos_half: f64,
}

impl LightField for SectorLight {
    fn levels(&self, time: f64, model: &ShellModel, state: &ShellState, levels: &mut [f64]) {
        let factor = self.schedule.factor(time);
        let exposure = self.light.exposure(model, &state.positions);
        for ((out, e), l) in levels.iter_mut().zip(exposure).zip(&self.levels) {
            *out = if e > 0.0 && e >= self.cos_half {
                factor * l * e
            } else {
                0.0
            };
        }
    }

    fn check(&self, model: &ShellModel) -> Result<(), DynamicsError> {
        if self.levels.len() == model.n_cells() {
            Ok(())
        } else {
            Err(FemError::IlluminationLength {
                expected: model.n_cells(),
                got: self.levels.len(),
            }
            .into())
        }
    }
}
