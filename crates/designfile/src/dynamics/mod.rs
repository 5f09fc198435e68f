//! The `dynamics` section of a design file (docs/design-files.md, "dynamics"): a motion in
//! time (docs/theory.md §14) under gravity and a light switched on and off by a
//! ramp-hold-ramp schedule, optionally on a rigid floor with Coulomb friction
//! (docs/theory.md §15).
//!
//! - [`DynamicsSection`] and its parts are the serde types of the section;
//! - `check` validates them (pure, like `validate`), `describe` gives their lines of
//!   `lce-design check`;
//! - `light` is the light from a direction on a lit sector;
//! - [`run`] turns a checked section and the design's model into the integrator's settings,
//!   the contact, the load schedule and the output times ([`DynamicsRun`]).
//!
//! **Units.** The design's consistent units: with lengths in mm, forces in N and moduli in
//! MPa, masses are in tonnes (t), densities in t/mm³ (1000 kg/m³ = 1e-9 t/mm³), times in
//! seconds and accelerations in mm/s² (g = 9810 mm/s²).

mod check;
mod describe;
mod light;
mod run;

pub(crate) use check::check;
pub(crate) use describe::describe;
pub use run::{run, DynamicsRun, RegionCycle};

use serde::{Deserialize, Serialize};

use crate::schema::Vec3;

/// The largest number of output times (VTU frames) of a run.
pub const MAX_FRAMES: usize = 10_000;

/// The `dynamics` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsSection {
    /// ρ, mass per unit volume.
    pub density: f64,
    /// The gravitational acceleration, fixed in space (absent: none).
    #[serde(default)]
    pub gravity: Vec3,
    /// The end time of the run (it starts at t = 0).
    pub duration: f64,
    /// The first step size.
    pub step: f64,
    /// The smallest step size step cutting may reach (absent: step / 1024).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_step: Option<f64>,
    /// The largest step size growth may reach (absent: step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_step: Option<f64>,
    /// ρ∞ of the generalised-α scheme.
    #[serde(default = "default_spectral_radius")]
    pub spectral_radius: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rayleigh: Option<RayleighSpec>,
    /// The time between two output frames (VTU files, GIF frames).
    pub output_interval: f64,
    /// The velocity of every node at t = 0 (absent: at rest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_velocity: Option<Vec3>,
    /// Newton's relative residual tolerance on each step.
    #[serde(default = "default_tolerance")]
    pub newton_tolerance: f64,
    /// Newton iterations per step before the step is cut.
    #[serde(default = "default_iterations")]
    pub max_newton_iterations: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<Floor>,
    /// The schedule of the design's illumination and loads (absent: the light stays off and
    /// the loads are not applied).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub light: Option<LightSchedule>,
}

fn default_spectral_radius() -> f64 {
    0.8
}

fn default_tolerance() -> f64 {
    1e-8
}

fn default_iterations() -> usize {
    12
}

fn default_updates() -> usize {
    30
}

fn default_cycles() -> usize {
    1
}

/// Rayleigh damping C = α_R M + β_R K.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RayleighSpec {
    /// α_R (1/time).
    #[serde(default)]
    pub mass: f64,
    /// β_R (time).
    #[serde(default)]
    pub stiffness: f64,
}

/// A rigid floor: the plane through `point` whose free side is towards `normal`, the
/// augmented Lagrangian's penalties and tolerances, and the friction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Floor {
    pub point: Vec3,
    pub normal: Vec3,
    /// ε_N per unit area (force / length³).
    pub penalty: f64,
    /// ε_T per unit area (absent: `penalty`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tangential_penalty: Option<f64>,
    /// The gap tolerance (a length).
    pub gap_tolerance: f64,
    /// The slip tolerance (absent: `gap_tolerance`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slip_tolerance: Option<f64>,
    /// Newton solves (Uzawa iterations) per step.
    #[serde(default = "default_updates")]
    pub max_updates: usize,
    /// The distance of the contact surface from the mid-surface (absent: half the
    /// thickness, the lower face).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<f64>,
    /// μ of every node not in one of `friction_sets`.
    #[serde(default)]
    pub friction: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub friction_sets: Vec<FrictionSet>,
}

/// μ on the nodes of a named node set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSet {
    pub set: String,
    pub friction: f64,
}

/// The light's ramp-hold-ramp cycle, repeated `cycles` times with the period `period`; with
/// a `direction`, light travelling along it onto the design's lit cells (docs/theory.md §14,
/// "Light from a direction"), and with a `response_time`, the strain's first-order kinetics
/// ("Kinetics of the strain"); with `regions`, a cycle of its own on the cells of each of
/// them ("Light schedules per region").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSchedule {
    pub loading: f64,
    #[serde(default)]
    pub hold: f64,
    pub unloading: f64,
    /// Absent: loading + hold + unloading.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    #[serde(default = "default_cycles")]
    pub cycles: usize,
    /// The direction l the light travels in (absent: the design's illumination as given,
    /// whatever the shape). With it a cell is at max(0, −n·l) v × its illumination level ×
    /// `intensity` × λ(t), n its current normal and v = 0 where another part of the shell
    /// shades it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Vec3>,
    /// The intensity the illumination's levels are scaled by.
    #[serde(default = "default_intensity")]
    pub intensity: f64,
    /// With a direction: only the cells whose normal is within sector_deg / 2 of −l (the
    /// sector facing the light) are lit (absent: 180, every cell facing the light).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sector_deg: Option<f64>,
    /// τ of the strain's kinetics, τ ds/dt = I − s (0: the strain follows the light).
    #[serde(default)]
    pub response_time: f64,
    /// The regions lit on schedules of their own; a cell in none of them follows this
    /// section's cycle.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<RegionSchedule>,
}

/// The cells of the element sets `regions` lit on their own ramp-hold-ramp cycle, from the
/// time `delay` on, repeated `cycles` times with the period `period`:
/// λ_r(t) = 0 for t < delay or t − delay ≥ cycles × period, else the cycle's factor at
/// t − delay.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSchedule {
    pub regions: Vec<String>,
    pub loading: f64,
    #[serde(default)]
    pub hold: f64,
    pub unloading: f64,
    /// Absent: loading + hold + unloading.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    #[serde(default = "default_cycles")]
    pub cycles: usize,
    /// The start of the first cycle (absent: 0).
    #[serde(default)]
    pub delay: f64,
}

impl RegionSchedule {
    /// The period, given or loading + hold + unloading.
    pub fn period(&self) -> f64 {
        self.period
            .unwrap_or(self.loading + self.hold + self.unloading)
    }
}

fn default_intensity() -> f64 {
    1.0
}

impl LightSchedule {
    /// The period, given or loading + hold + unloading.
    pub fn period(&self) -> f64 {
        self.period
            .unwrap_or(self.loading + self.hold + self.unloading)
    }

    /// The lit sector θ (degrees) of a directional light.
    pub fn sector(&self) -> f64 {
        self.sector_deg.unwrap_or(180.0)
    }
}

impl DynamicsSection {
    /// The smallest step size.
    pub fn min_step(&self) -> f64 {
        self.min_step.unwrap_or(self.step / 1024.0)
    }

    /// The largest step size.
    pub fn max_step(&self) -> f64 {
        self.max_step.unwrap_or(self.step)
    }

    /// The output times: every `output_interval` from it on, the last one the end time
    /// (a last interval shorter than the others where the duration is no multiple of it).
    pub fn output_times(&self) -> Vec<f64> {
        let count = self.frame_count();
        (1..=count)
            .map(|k| {
                if k == count {
                    self.duration
                } else {
                    k as f64 * self.output_interval
                }
            })
            .collect()
    }

    /// The number of output times: ⌈duration / interval⌉, a remainder below 10⁻⁹ of the
    /// interval not counted.
    pub fn frame_count(&self) -> usize {
        let ratio = self.duration / self.output_interval;
        let whole = ratio.round();
        if (ratio - whole).abs() <= 1e-9 * ratio.max(1.0) {
            whole.max(1.0) as usize
        } else {
            ratio.ceil() as usize
        }
    }
}
