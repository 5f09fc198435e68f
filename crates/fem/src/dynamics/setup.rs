//! What stays fixed over a dynamic run (docs/theory.md §14): the light and its kinetics, the
//! load schedule, the inertia, the scheme, the damping, the gravity load and the scales of the
//! round-off floor; and the loads of a time from them.

use super::alpha::GeneralisedAlpha;
use super::inertia::Inertia;
use super::light::{relax, LightField};
use super::schedule::LoadSchedule;
use super::{Motion, Rayleigh};
use crate::model::{ShellModel, ShellState};

pub(super) struct Setup {
    pub light: Box<dyn LightField>,
    /// τ of the strain's kinetics (0: the strain follows the light).
    pub response_time: f64,
    /// λ(t) of the external loads.
    pub schedule: Box<dyn LoadSchedule>,
    pub inertia: Inertia,
    pub scheme: GeneralisedAlpha,
    pub damping: Rayleigh,
    /// m_a g over the equations.
    pub gravity_force: Vec<f64>,
    /// The global DOF of each equation.
    pub dof_of: Vec<usize>,
    /// max(|X|max, element size), the size of the coordinates whose round-off enters r.
    pub position_scale: f64,
    /// √(Σ_e |K̄_e|²).
    pub stiffness_scale: f64,
    /// √(Σ m²) of the mass matrix's diagonal over the equations.
    pub inertia_norm: f64,
}

/// The light and loads at one time.
#[derive(Debug, Clone)]
pub(super) struct Loads {
    /// I_c, the light field's level of each cell.
    pub light: Vec<f64>,
    /// s_c, the effective level of each cell after the kinetics (I_c without).
    pub levels: Vec<f64>,
    /// The actuation scale of each triangle, its cell's s_c.
    pub scales: Vec<f64>,
    /// λ(t) f_ext over the equations.
    pub external: Vec<f64>,
}

impl Setup {
    /// The loads at the start of a motion at `time` in `state`: the light there, and the
    /// levels `held` (the strain of an earlier motion; zero when None), or the light itself
    /// when τ = 0.
    pub fn start_loads(
        &self,
        model: &ShellModel,
        time: f64,
        state: &ShellState,
        held: Option<&[f64]>,
    ) -> Loads {
        let light = self.light_at(model, time, state);
        let levels = match held {
            _ if self.response_time == 0.0 => light.clone(),
            Some(levels) => levels.to_vec(),
            None => vec![0.0; model.n_cells()],
        };
        self.loads(model, time, light, levels)
    }

    /// The loads at the end of a step of length `h` from `start`: the light at t_n + h on
    /// the configuration at t_n (the explicit coupling of docs/theory.md §14), and the levels
    /// relaxed toward it over the step from those of `start`.
    pub fn step_loads(&self, model: &ShellModel, start: &Motion, h: f64) -> Loads {
        let time = start.time + h;
        let light = self.light_at(model, time, &start.state);
        let levels = relax(&start.levels, &start.light, &light, h, self.response_time);
        self.loads(model, time, light, levels)
    }

    fn light_at(&self, model: &ShellModel, time: f64, state: &ShellState) -> Vec<f64> {
        let mut light = vec![0.0; model.n_cells()];
        self.light.levels(time, model, state, &mut light);
        light
    }

    /// The triangles' scales s_c and the external load λ(t) f_ext over the equations.
    fn loads(&self, model: &ShellModel, time: f64, light: Vec<f64>, levels: Vec<f64>) -> Loads {
        let scales = model
            .mesh
            .triangle_cell
            .iter()
            .map(|&c| levels[c])
            .collect();
        let factor = self.schedule.factor(time);
        let mut external = vec![0.0; model.n_equations];
        for (eq, &dof) in external.iter_mut().zip(&self.dof_of) {
            *eq = factor * model.external[dof];
        }
        Loads {
            light,
            levels,
            scales,
            external,
        }
    }
}
