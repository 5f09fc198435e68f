//! The heat history of a transient thermal design (docs/design-files.md, "thermal",
//! `transient`): ρc h ∂T/∂t + K T = f stepped by the one-step θ scheme (docs/theory.md §12,
//! `lce_fem::heat::TransientHeat`) from the ambient temperature, the light switched on at
//! t = 0 at the design's incident power and held.

use lce_fem::heat::{TimeScheme, TransientHeat};

use super::route::{Route, RouteError, Temperatures};
use super::{Transient, TransientScheme};

/// The temperature at the current time and the factorised step matrix.
pub struct HeatHistory {
    stepper: TransientHeat,
    /// The absorbed power of each cell (W), the same at every time.
    power: Vec<f64>,
    /// The nodal temperature at `time` (K).
    nodal: Vec<f64>,
    /// Δt (s).
    pub step: f64,
    /// Steps taken from t = 0.
    taken: usize,
}

impl HeatHistory {
    /// The history of `route`'s design under `transient` with the volumetric heat capacity
    /// `heat_capacity` = ρc (J/(m³ K); `Thermal::transient_heat`), at t = 0: every node at
    /// the ambient temperature `ambient` (the fixed ones at theirs from the first step on).
    pub fn new(
        route: &Route,
        transient: &Transient,
        heat_capacity: f64,
        ambient: f64,
    ) -> Result<HeatHistory, RouteError> {
        // ρc in J/(m³ K) is ρc s³ per cubic design length, s the unit in metres, as the
        // conductivity enters as k s and the film coefficient as h_c s²
        let s = route.length_unit_metres();
        let scheme = match transient.scheme {
            TransientScheme::BackwardEuler => TimeScheme::BackwardEuler,
            TransientScheme::CrankNicolson => TimeScheme::CrankNicolson,
        };
        let step = transient.duration / transient.steps as f64;
        let stepper = TransientHeat::new(&route.heat, heat_capacity * s.powi(3), step, scheme)
            .map_err(RouteError::Heat)?;
        let power = route
            .cell_powers(route.incident)
            .map_err(RouteError::Heat)?;
        Ok(HeatHistory {
            stepper,
            power,
            nodal: vec![ambient; route.heat.n_nodes()],
            step,
            taken: 0,
        })
    }

    /// The time reached (s).
    pub fn time(&self) -> f64 {
        self.taken as f64 * self.step
    }

    /// Steps taken from t = 0.
    pub fn steps_taken(&self) -> usize {
        self.taken
    }

    /// Take `steps` steps and return the temperature then.
    pub fn advance(&mut self, route: &Route, steps: usize) -> Result<Temperatures, RouteError> {
        for _ in 0..steps {
            self.stepper
                .step(&route.heat, &mut self.nodal, &self.power, &self.power)
                .map_err(RouteError::Heat)?;
            self.taken += 1;
        }
        Ok(route.temperatures_of(self.nodal.clone(), &self.power))
    }
}
