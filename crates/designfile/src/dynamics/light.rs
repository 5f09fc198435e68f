//! The light of a design's dynamic run from a direction (docs/design-files.md, "dynamics";
//! docs/theory.md §14, "Light from a direction"): the design's illumination level of each
//! cell, scaled by the intensity and the schedule λ(t) (or its region's λ_r(t)), times the
//! cell's exposure
//! max(0, −n·l) v (`DirectionalLight::exposure`: its current normal n and its visibility v,
//! self-shadowing included), on the cells of the sector facing the light only.

use lce_fem::dynamics::{DirectionalLight, DynamicsError, LightField};
use lce_fem::model::{ShellModel, ShellState};

/// I_c(t) = F_c(t) e_c where e_c = max(0, −n_c·l) v_c ≥ cos(θ/2), else 0: F_c(t) = L_c λ(t)
/// the level of the fixed light `fixed` (L_c the design's level of cell c times the
/// intensity, λ its schedule or its region's), θ the lit sector (180°: every cell facing the
/// light).
pub(super) struct SectorLight {
    pub light: DirectionalLight,
    /// F_c(t), independent of the configuration.
    pub fixed: Box<dyn LightField>,
    /// cos(θ/2), 0 for θ = 180°.
    pub cos_half: f64,
}

impl LightField for SectorLight {
    fn levels(&self, time: f64, model: &ShellModel, state: &ShellState, levels: &mut [f64]) {
        self.fixed.levels(time, model, state, levels);
        let exposure = self.light.exposure(model, &state.positions);
        for (out, e) in levels.iter_mut().zip(exposure) {
            *out = if e > 0.0 && e >= self.cos_half {
                *out * e
            } else {
                0.0
            };
        }
    }

    fn check(&self, model: &ShellModel) -> Result<(), DynamicsError> {
        self.fixed.check(model)
    }
}
