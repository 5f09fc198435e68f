//! The integrator's full state at an accepted time, taken and put back (docs/theory.md §14):
//! the motion (configuration, velocities, accelerations, energies and the forces the next
//! step starts from, the light and the strain's levels of its kinetics), the step size the next step tries with the count of easy steps behind
//! it, and with contact the multipliers and statuses of the last accepted state and its
//! output (docs/theory.md §15). A run restored from a snapshot takes the same steps with the
//! same numbers as the run it was taken from.

use super::{Dynamics, Motion};
use crate::contact::{ContactOutput, Multipliers};
use crate::dynamics::{DynamicsError, Energies};
use crate::model::{ShellState, NODE_DOFS};

/// The contact's part of a [`DynamicsSnapshot`].
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSnapshot {
    /// Each node's multipliers and status, those the next step starts from.
    pub multipliers: Vec<Multipliers>,
    pub output: ContactOutput,
}

/// Everything a [`Dynamics`] carries from one step to the next.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsSnapshot {
    pub time: f64,
    pub state: ShellState,
    /// Six per node, as in [`Motion`].
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    pub energies: Energies,
    /// f_int(q, s(t)) over the equations.
    pub internal: Vec<f64>,
    /// λ(t) f_ext over the equations.
    pub external: Vec<f64>,
    /// The tangent stiffness values at q, kept when the damping is proportional to it.
    pub stiffness: Option<Vec<f64>>,
    /// The light field's level I_c of each design cell (the start of the next step's
    /// kinetics).
    pub light: Vec<f64>,
    /// The effective level s_c of each design cell (the strain's state with kinetics).
    pub levels: Vec<f64>,
    /// The step size the next step tries.
    pub step: f64,
    /// Consecutive easy steps since the last growth or failure.
    pub easy_steps: usize,
    pub contact: Option<ContactSnapshot>,
}

impl Dynamics<'_> {
    /// The full state of the integrator now.
    pub fn snapshot(&self) -> DynamicsSnapshot {
        let m = &self.motion;
        DynamicsSnapshot {
            time: m.time,
            state: m.state.clone(),
            velocity: m.velocity.clone(),
            acceleration: m.acceleration.clone(),
            energies: m.energies,
            internal: m.internal.clone(),
            external: m.external.clone(),
            stiffness: m.stiffness.clone(),
            light: m.light.clone(),
            levels: m.levels.clone(),
            step: self.step,
            easy_steps: self.easy,
            contact: self.contact.as_ref().map(|c| ContactSnapshot {
                multipliers: c.accepted().to_vec(),
                output: c.output().clone(),
            }),
        }
    }

    /// Put back a state taken by [`Dynamics::snapshot`] of the same model and settings. A
    /// snapshot whose sizes do not fit the model, whose contact does not match this run's
    /// (given without contact or missing with it) or whose step size is outside the step
    /// control's range is refused and the integrator left as it was.
    pub fn restore(&mut self, s: DynamicsSnapshot) -> Result<(), DynamicsError> {
        let n = self.model.mesh.n_nodes();
        let eqs = self.model.n_equations;
        let pattern = self.assembler.matrix().val().len();
        let fits = s.state.positions.len() == n
            && s.state.rotations.len() == n
            && s.velocity.len() == NODE_DOFS * n
            && s.acceleration.len() == NODE_DOFS * n
            && s.internal.len() == eqs
            && s.external.len() == eqs
            && s.stiffness.as_ref().is_none_or(|k| k.len() == pattern)
            && s.stiffness.is_some() == self.motion.stiffness.is_some()
            && s.light.len() == self.model.n_cells()
            && s.levels.len() == self.model.n_cells();
        if !fits {
            return Err(DynamicsError::InvalidSettings(format!(
                "the snapshot does not fit the model of {n} nodes and {eqs} equations"
            )));
        }
        let c = self.control;
        if !(s.step >= c.min && s.step <= c.max) {
            return Err(DynamicsError::InvalidSettings(format!(
                "the snapshot's step size {} is outside [{}, {}]",
                s.step, c.min, c.max
            )));
        }
        match (self.contact.as_mut(), s.contact) {
            (None, None) => {}
            (Some(contact), Some(cs)) => {
                if cs.multipliers.len() != n || cs.output.status.len() != n {
                    return Err(DynamicsError::InvalidSettings(format!(
                        "the snapshot's contact does not cover the {n} nodes"
                    )));
                }
                contact.restore(cs.multipliers, cs.output);
            }
            _ => {
                return Err(DynamicsError::InvalidSettings(
                    "the snapshot and the dynamics differ in having contact".into(),
                ))
            }
        }
        let contact = self.contact.as_ref().map(|c| c.output().clone());
        self.motion = Motion {
            time: s.time,
            state: s.state,
            velocity: s.velocity,
            acceleration: s.acceleration,
            energies: s.energies,
            internal: s.internal,
            external: s.external,
            stiffness: s.stiffness,
            contact,
            light: s.light,
            levels: s.levels,
        };
        self.step = s.step;
        self.easy = s.easy_steps;
        Ok(())
    }
}
