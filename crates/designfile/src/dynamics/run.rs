//! A checked `dynamics` section and the design's model made into what the integrator takes
//! (docs/design-files.md, "dynamics"): the settings, the rigid floor with its friction per
//! node, the load schedule of the light and the loads, the initial velocity and the output
//! times.

use std::path::Path;

use lce_fem::contact::{ContactSettings, Friction, RigidContact, RigidPlane};
use lce_fem::dynamics::{
    DirectionalLight, Dynamics, DynamicsError, DynamicsSettings, FixedLight, LightField,
    LoadSchedule, RampHoldRamp, Rayleigh, StepControl,
};
use lce_fem::model::{ShellModel, ShellState, NODE_DOFS};
use lce_fem::solver::NewtonSettings;
use nalgebra::Vector3;

use super::light::SectorLight;
use super::{DynamicsSection, Floor};
use crate::error::DesignError;
use crate::format::num;
use crate::schema::Design;

/// What a dynamic run of a design needs besides its model and illumination.
#[derive(Debug, Clone)]
pub struct DynamicsRun {
    pub settings: DynamicsSettings,
    /// The floor (None without one).
    pub contact: Option<RigidContact>,
    /// The light's cycle and the number of cycles (None: the light stays off).
    pub light: Option<(RampHoldRamp, usize)>,
    /// The direction the light travels in and cos(θ/2) of its lit sector θ (None: the
    /// illumination as given, whatever the shape).
    pub direction: Option<(Vector3<f64>, f64)>,
    /// The factor of the illumination's levels.
    pub intensity: f64,
    /// τ of the strain's kinetics (0: none).
    pub response_time: f64,
    /// The velocity of every node at t = 0.
    pub initial_velocity: Vector3<f64>,
    /// The end time.
    pub duration: f64,
    /// The times of the output frames, ascending, the last one `duration`.
    pub output_times: Vec<f64>,
}

/// The run of the `dynamics` section of `d` (checked by the design's validation) on its
/// model `model`. A friction set the mesh does not have, or a floor the shell starts behind
/// (a node's gap below −gap_tolerance), is an error naming the field.
pub fn run(d: &Design, model: &ShellModel, file: &Path) -> Result<DynamicsRun, DesignError> {
    let invalid = |field: &str, msg: String| DesignError::Invalid {
        file: file.to_path_buf(),
        field: field.to_string(),
        msg,
    };
    let Some(s) = &d.dynamics else {
        return Err(invalid(
            "dynamics",
            "missing: the design has no dynamics section".into(),
        ));
    };
    let contact = s
        .floor
        .as_ref()
        .map(|f| floor(f, d.geometry.thickness(), model, file))
        .transpose()?;
    let light = s
        .light
        .map(|l| {
            RampHoldRamp::new(l.loading, l.hold, l.unloading, l.period())
                .map(|r| (r, l.cycles))
                .map_err(|e| invalid("dynamics.light", e.to_string()))
        })
        .transpose()?;
    let direction = s.light.and_then(|l| {
        l.direction.map(|v| {
            let theta = l.sector();
            let cos_half = if theta >= 180.0 {
                0.0
            } else {
                (0.5 * theta).to_radians().cos()
            };
            (Vector3::from(v), cos_half)
        })
    });
    Ok(DynamicsRun {
        settings: settings(s),
        contact,
        light,
        direction,
        intensity: s.light.map_or(1.0, |l| l.intensity),
        response_time: s.light.map_or(0.0, |l| l.response_time),
        initial_velocity: Vector3::from(s.initial_velocity.unwrap_or_default()),
        duration: s.duration,
        output_times: s.output_times(),
    })
}

/// The integrator's settings of the section.
fn settings(s: &DynamicsSection) -> DynamicsSettings {
    DynamicsSettings {
        density: s.density,
        gravity: Vector3::from(s.gravity),
        spectral_radius: s.spectral_radius,
        damping: s.rayleigh.map_or(Rayleigh::default(), |r| Rayleigh {
            mass: r.mass,
            stiffness: r.stiffness,
        }),
        steps: StepControl {
            min: s.min_step(),
            max: s.max_step(),
            ..StepControl::new(s.step)
        },
        newton: NewtonSettings {
            tolerance: s.newton_tolerance,
            max_iterations: s.max_newton_iterations,
            ..NewtonSettings::default()
        },
    }
}

/// The rigid floor of `f` for a shell of thickness `thickness`, checked against the model's
/// node sets and its reference configuration.
fn floor(
    f: &Floor,
    thickness: f64,
    model: &ShellModel,
    file: &Path,
) -> Result<RigidContact, DesignError> {
    let invalid = |field: &str, msg: String| DesignError::Invalid {
        file: file.to_path_buf(),
        field: field.to_string(),
        msg,
    };
    let plane = RigidPlane::new(Vector3::from(f.point), Vector3::from(f.normal))
        .map_err(|e| invalid("dynamics.floor.normal", e.to_string()))?;
    let mut friction = Friction::uniform(f.friction);
    for (i, set) in f.friction_sets.iter().enumerate() {
        if !model.mesh.node_sets.contains_key(&set.set) {
            let known: Vec<&str> = model.mesh.node_sets.keys().map(String::as_str).collect();
            return Err(invalid(
                &format!("dynamics.floor.friction_sets[{i}].set"),
                format!(
                    "the mesh has no node set '{}' (its node sets are {})",
                    set.set,
                    known.join(", ")
                ),
            ));
        }
        friction = friction.with_set(&set.set, set.friction);
    }
    let settings = ContactSettings {
        normal_penalty: f.penalty,
        tangential_penalty: f.tangential_penalty.unwrap_or(f.penalty),
        gap_tolerance: f.gap_tolerance,
        slip_tolerance: f.slip_tolerance.unwrap_or(f.gap_tolerance),
        max_updates: f.max_updates,
        offset: f.offset.unwrap_or(0.5 * thickness),
    };
    let surface = plane.shifted(settings.offset);
    let lowest = model
        .mesh
        .nodes
        .iter()
        .map(|x| surface.gap(&Vector3::from(*x)))
        .fold(f64::INFINITY, f64::min);
    if lowest < -f.gap_tolerance {
        return Err(invalid(
            "dynamics.floor.point",
            format!(
                "the shell starts behind the floor: a node's gap (from its contact surface, \
                 offset {} from the mid-surface) is {}, below -gap_tolerance = -{}",
                num(settings.offset),
                num(lowest),
                num(f.gap_tolerance)
            ),
        ));
    }
    Ok(RigidContact {
        plane,
        friction,
        settings,
    })
}

impl DynamicsRun {
    /// λ(t) of the design's illumination and loads: the ramp-hold-ramp cycle for its number
    /// of cycles, 0 after them; 0 throughout without a light.
    pub fn schedule(&self) -> Box<dyn LoadSchedule> {
        match self.light {
            Some((cycle, cycles)) => {
                let end = cycles as f64 * cycle.period;
                Box::new(move |t: f64| if t < end { cycle.factor(t) } else { 0.0 })
            }
            None => Box::new(|_: f64| 0.0),
        }
    }

    /// The light field of the illumination `level` scaled by the intensity and λ(t): from
    /// the direction on the lit sector (`SectorLight`) or, without one, fixed (`FixedLight`).
    fn light_field(&self, level: &[f64]) -> Result<Box<dyn LightField>, DynamicsError> {
        let levels: Vec<f64> = level.iter().map(|l| l * self.intensity).collect();
        Ok(match self.direction {
            Some((direction, cos_half)) => Box::new(SectorLight {
                light: DirectionalLight::new(direction, Box::new(|_: f64| 1.0))?,
                levels,
                schedule: self.schedule(),
                cos_half,
            }),
            None => Box::new(FixedLight {
                illumination: levels,
                schedule: self.schedule().into(),
            }),
        })
    }

    /// The integrator of `model` under the illumination `level` (with the light's
    /// direction, intensity and kinetics if the section gives them), with the floor if there is
    /// one, at t = 0 in the reference configuration with the initial velocity (translations
    /// of every node).
    pub fn dynamics<'m>(
        &self,
        model: &'m ShellModel,
        level: &[f64],
    ) -> Result<Dynamics<'m>, DynamicsError> {
        let plain = self.direction.is_none() && self.intensity == 1.0 && self.response_time == 0.0;
        let mut dynamics = match &self.contact {
            _ if !plain => Dynamics::with_light(
                model,
                self.light_field(level)?,
                self.response_time,
                self.schedule(),
                self.settings,
                self.contact.as_ref(),
            )?,
            Some(c) => Dynamics::with_contact(model, level, self.schedule(), self.settings, c)?,
            None => Dynamics::new(model, level, self.schedule(), self.settings)?,
        };
        if self.initial_velocity != Vector3::zeros() {
            let n = model.mesh.n_nodes();
            let mut velocity = vec![0.0; NODE_DOFS * n];
            for v in velocity.chunks_mut(NODE_DOFS) {
                v[..3].copy_from_slice(self.initial_velocity.as_slice());
            }
            dynamics.start(0.0, ShellState::reference(&model.mesh), velocity)?;
        }
        Ok(dynamics)
    }
}
