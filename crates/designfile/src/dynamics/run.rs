//! A checked `dynamics` section and the design's model made into what the integrator takes
//! (docs/design-files.md, "dynamics"): the settings, the rigid floor with its friction per
//! node, the load schedule of the light and the loads, the initial velocity and the output
//! times.

use std::path::Path;

use lce_fem::contact::{ContactSettings, Friction, RigidContact, RigidPlane};
use lce_fem::dynamics::{
    DirectionalLight, Dynamics, DynamicsError, DynamicsSettings, FixedLight, LightField,
    LoadSchedule, RampHoldRamp, Rayleigh, RegionSchedules, StepControl,
};
use lce_fem::model::{ShellModel, ShellState, NODE_DOFS};
use lce_fem::solver::NewtonSettings;
use nalgebra::Vector3;

use super::light::SectorLight;
use super::{DynamicsSection, Floor, RegionSchedule};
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
    /// The schedules per region: k(c) of each design cell (0: the light's cycle, k ≥ 1: the
    /// region schedule k − 1) and the regions' cycles (None: every cell on the light's cycle).
    pub regions: Option<(Vec<usize>, Vec<RegionCycle>)>,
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

/// The cycle of a region's light: the ramp-hold-ramp, the number of cycles and the delay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionCycle {
    pub cycle: RampHoldRamp,
    pub cycles: usize,
    pub delay: f64,
}

impl RegionCycle {
    /// λ(t) = 0 for t < delay or t − delay ≥ cycles × period, else the cycle's factor at
    /// t − delay.
    pub fn schedule(self) -> Box<dyn LoadSchedule> {
        let end = self.cycles as f64 * self.cycle.period;
        Box::new(move |t: f64| {
            let tau = t - self.delay;
            if tau >= 0.0 && tau < end {
                self.cycle.factor(tau)
            } else {
                0.0
            }
        })
    }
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
        .as_ref()
        .map(|l| {
            RampHoldRamp::new(l.loading, l.hold, l.unloading, l.period())
                .map(|r| (r, l.cycles))
                .map_err(|e| invalid("dynamics.light", e.to_string()))
        })
        .transpose()?;
    let regions = match &s.light {
        Some(l) if !l.regions.is_empty() => Some(region_cycles(&l.regions, model, file)?),
        _ => None,
    };
    let direction = s.light.as_ref().and_then(|l| {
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
        regions,
        direction,
        intensity: s.light.as_ref().map_or(1.0, |l| l.intensity),
        response_time: s.light.as_ref().map_or(0.0, |l| l.response_time),
        initial_velocity: Vector3::from(s.initial_velocity.unwrap_or_default()),
        duration: s.duration,
        output_times: s.output_times(),
    })
}

/// k(c) of every design cell (0: in no region, k: in `regions[k − 1]`) and the regions'
/// cycles. A set the mesh does not have, or a cell in two regions, is an error naming the
/// field.
fn region_cycles(
    regions: &[RegionSchedule],
    model: &ShellModel,
    file: &Path,
) -> Result<(Vec<usize>, Vec<RegionCycle>), DesignError> {
    let invalid = |field: String, msg: String| DesignError::Invalid {
        file: file.to_path_buf(),
        field,
        msg,
    };
    let sets = &model.mesh.element_sets;
    let mut region = vec![0; model.n_cells()];
    let mut cycles = Vec::with_capacity(regions.len());
    for (i, r) in regions.iter().enumerate() {
        let field = format!("dynamics.light.regions[{i}]");
        let cycle = RampHoldRamp::new(r.loading, r.hold, r.unloading, r.period())
            .map_err(|e| invalid(field.clone(), e.to_string()))?;
        for (j, name) in r.regions.iter().enumerate() {
            let Some(cells) = sets.get(name) else {
                let known: Vec<&str> = sets.keys().map(String::as_str).collect();
                return Err(invalid(
                    format!("{field}.regions[{j}]"),
                    format!(
                        "the mesh has no element set '{name}' (its element sets are {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                ));
            };
            for &c in cells {
                let k = region[c];
                if k != 0 && k != i + 1 {
                    return Err(invalid(
                        format!("{field}.regions[{j}]"),
                        format!(
                            "element {c} of the set '{name}' is also in \
                             dynamics.light.regions[{}]: a cell may follow one schedule only",
                            k - 1
                        ),
                    ));
                }
                region[c] = i + 1;
            }
        }
        cycles.push(RegionCycle {
            cycle,
            cycles: r.cycles,
            delay: r.delay,
        });
    }
    Ok((region, cycles))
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

    /// The light field of the illumination `level` scaled by the intensity and λ(t), or by
    /// each region's λ_r(t) on its cells (`RegionSchedules`): from the direction on the lit
    /// sector (`SectorLight`) or, without one, fixed.
    fn light_field(&self, level: &[f64]) -> Result<Box<dyn LightField>, DynamicsError> {
        let levels: Vec<f64> = level.iter().map(|l| l * self.intensity).collect();
        let fixed: Box<dyn LightField> = match &self.regions {
            Some((region, cycles)) => Box::new(RegionSchedules {
                illumination: levels,
                region: region.clone(),
                schedules: std::iter::once(self.schedule().into())
                    .chain(cycles.iter().map(|c| c.schedule().into()))
                    .collect(),
            }),
            None => Box::new(FixedLight {
                illumination: levels,
                schedule: self.schedule().into(),
            }),
        };
        Ok(match self.direction {
            Some((direction, cos_half)) => Box::new(SectorLight {
                light: DirectionalLight::new(direction, Box::new(|_: f64| 1.0))?,
                fixed,
                cos_half,
            }),
            None => fixed,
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
        let plain = self.direction.is_none()
            && self.regions.is_none()
            && self.intensity == 1.0
            && self.response_time == 0.0;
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
