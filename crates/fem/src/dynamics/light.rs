//! The light of a dynamic run (docs/theory.md §14, "Light from a direction" and "Kinetics of
//! the strain"): the light level of each design cell at a time on a configuration (the
//! `LightField` seam: a fixed pattern scaled by a schedule, or a directional light with
//! self-shadowing), and the first-order response of the strain to it.

use std::sync::Arc;

use nalgebra::Vector3;

use super::schedule::LoadSchedule;
use super::shadow::{cell_geometry, ShadowGrid};
use super::DynamicsError;
use crate::error::FemError;
use crate::model::{ShellModel, ShellState};

/// The light level I_c of each design cell at a time, on the current configuration.
pub trait LightField {
    /// The levels at `time` on the configuration `state` of `model` into `levels` (one per
    /// design cell).
    fn levels(&self, time: f64, model: &ShellModel, state: &ShellState, levels: &mut [f64]);

    /// Whether the field fits `model` (its cells), checked once when the dynamics is built.
    fn check(&self, model: &ShellModel) -> Result<(), DynamicsError>;
}

/// A fixed pattern I_c scaled by a schedule λ(t): I_c(t) = λ(t) I_c, whatever the
/// configuration (the light of `Dynamics::new`).
pub struct FixedLight {
    pub illumination: Vec<f64>,
    pub schedule: Arc<dyn LoadSchedule>,
}

impl LightField for FixedLight {
    fn levels(&self, time: f64, _model: &ShellModel, _state: &ShellState, levels: &mut [f64]) {
        let factor = self.schedule.factor(time);
        for (l, i) in levels.iter_mut().zip(&self.illumination) {
            *l = factor * i;
        }
    }

    fn check(&self, model: &ShellModel) -> Result<(), DynamicsError> {
        if self.illumination.len() == model.n_cells() {
            Ok(())
        } else {
            Err(FemError::IlluminationLength {
                expected: model.n_cells(),
                got: self.illumination.len(),
            }
            .into())
        }
    }
}

/// A fixed pattern I_c with a schedule per region: cell c follows the schedule k(c) of its
/// region, I_c(t) = λ_{k(c)}(t) I_c, whatever the configuration (docs/theory.md §14, "Light
/// schedules per region").
pub struct RegionSchedules {
    pub illumination: Vec<f64>,
    /// k(c), the index into `schedules` of each design cell.
    pub region: Vec<usize>,
    pub schedules: Vec<Arc<dyn LoadSchedule>>,
}

impl LightField for RegionSchedules {
    fn levels(&self, time: f64, _model: &ShellModel, _state: &ShellState, levels: &mut [f64]) {
        let factors: Vec<f64> = self.schedules.iter().map(|s| s.factor(time)).collect();
        for ((l, i), k) in levels.iter_mut().zip(&self.illumination).zip(&self.region) {
            *l = factors[*k] * i;
        }
    }

    fn check(&self, model: &ShellModel) -> Result<(), DynamicsError> {
        let n = model.n_cells();
        if self.illumination.len() != n {
            return Err(FemError::IlluminationLength {
                expected: n,
                got: self.illumination.len(),
            }
            .into());
        }
        if self.region.len() != n {
            return Err(DynamicsError::InvalidSettings(format!(
                "the light's schedules name the region of {} cells, but the mesh has {n} cells",
                self.region.len()
            )));
        }
        match self.region.iter().find(|&&k| k >= self.schedules.len()) {
            Some(k) => Err(DynamicsError::InvalidSettings(format!(
                "a cell follows schedule {k}, but there are {} schedules",
                self.schedules.len()
            ))),
            None => Ok(()),
        }
    }
}

/// Design cells lit by a directional light with their own intensity in time.
pub struct LightRegion {
    pub cells: Vec<usize>,
    pub intensity: Box<dyn LoadSchedule>,
}

/// Light travelling along a fixed direction l: a cell c of a region is at
///
///   I_c(t) = max(0, −n_c·l) · v_c · i_r(t),
///
/// n_c its current lit-face normal, v_c ∈ {0, 1} its visibility (0 when the ray from its
/// centroid toward the light meets another cell: self-shadowing, `ShadowGrid`) and i_r(t) the
/// intensity of its region (a later region overrides an earlier one where they share cells);
/// a cell in no region is dark.
pub struct DirectionalLight {
    direction: Vector3<f64>,
    regions: Vec<LightRegion>,
    /// Every cell is lit, with the intensity of the one region (whose cell list is empty).
    everywhere: bool,
}

impl DirectionalLight {
    /// The light travelling along `direction` (normalised; it must not be zero) onto every
    /// cell, with the intensity `intensity`(t).
    pub fn new(
        direction: Vector3<f64>,
        intensity: Box<dyn LoadSchedule>,
    ) -> Result<Self, DynamicsError> {
        Ok(DirectionalLight {
            direction: unit(direction)?,
            regions: vec![LightRegion {
                cells: Vec::new(),
                intensity,
            }],
            everywhere: true,
        })
    }

    /// The light travelling along `direction` onto the cells of `regions` only, each region
    /// with its intensity.
    pub fn on_regions(
        direction: Vector3<f64>,
        regions: Vec<LightRegion>,
    ) -> Result<Self, DynamicsError> {
        Ok(DirectionalLight {
            direction: unit(direction)?,
            regions,
            everywhere: false,
        })
    }

    /// l, the unit direction the light travels in.
    pub fn direction(&self) -> Vector3<f64> {
        self.direction
    }

    /// max(0, −n_c·l) v_c of every cell at the positions `positions`: the level at unit
    /// intensity. The ray test runs only for cells that face the light.
    pub fn exposure(&self, model: &ShellModel, positions: &[Vector3<f64>]) -> Vec<f64> {
        let mesh = &model.mesh;
        let (centroids, normals) = cell_geometry(mesh, positions);
        let mut grid = None;
        normals
            .iter()
            .zip(&centroids)
            .enumerate()
            .map(|(c, (n, x))| {
                let facing = (-n.dot(&self.direction)).max(0.0);
                if facing == 0.0 {
                    return 0.0;
                }
                let grid =
                    grid.get_or_insert_with(|| ShadowGrid::new(mesh, positions, &self.direction));
                if grid.shadowed(x, c) {
                    0.0
                } else {
                    facing
                }
            })
            .collect()
    }
}

fn unit(direction: Vector3<f64>) -> Result<Vector3<f64>, DynamicsError> {
    let n = direction.norm();
    if n > 0.0 && n.is_finite() {
        Ok(direction / n)
    } else {
        Err(DynamicsError::InvalidSettings(format!(
            "the light's direction must be a non-zero finite vector (got {direction:?})"
        )))
    }
}

impl LightField for DirectionalLight {
    fn levels(&self, time: f64, model: &ShellModel, state: &ShellState, levels: &mut [f64]) {
        let exposure = self.exposure(model, &state.positions);
        if self.everywhere {
            let i = self.regions[0].intensity.factor(time);
            for (l, e) in levels.iter_mut().zip(&exposure) {
                *l = i * e;
            }
            return;
        }
        levels.fill(0.0);
        for region in &self.regions {
            let i = region.intensity.factor(time);
            for &c in &region.cells {
                levels[c] = i * exposure[c];
            }
        }
    }

    fn check(&self, model: &ShellModel) -> Result<(), DynamicsError> {
        let n = model.n_cells();
        match self
            .regions
            .iter()
            .flat_map(|r| &r.cells)
            .find(|&&c| c >= n)
        {
            Some(c) => Err(DynamicsError::InvalidSettings(format!(
                "a lit region names cell {c}, but the mesh has {n} cells"
            ))),
            None => Ok(()),
        }
    }
}

/// The effective levels s_{n+1} of the strain after a step of length `h` from the levels
/// `levels` (s_n) under the light rising linearly from `light_start` (I_n) to `light_end`
/// (I_{n+1}), with the response time `response_time` τ (docs/theory.md §14, the exact
/// solution of τ ds/dt = I − s over the step):
///
///   s_{n+1} = E s_n + (1 − E) I_n + (1 − φ)(I_{n+1} − I_n),  E = e^{−h/τ},  φ = τ(1 − E)/h,
///
/// with 1 − E = −expm1(−h/τ); τ = 0 gives s_{n+1} = I_{n+1}.
pub(super) fn relax(
    levels: &[f64],
    light_start: &[f64],
    light_end: &[f64],
    h: f64,
    response_time: f64,
) -> Vec<f64> {
    if response_time == 0.0 {
        return light_end.to_vec();
    }
    let x = h / response_time;
    let decayed = -(-x).exp_m1();
    let e = (-x).exp();
    let phi = decayed / x;
    levels
        .iter()
        .zip(light_start.iter().zip(light_end))
        .map(|(s, (i0, i1))| e * s + decayed * i0 + (1.0 - phi) * (i1 - i0))
        .collect()
}
