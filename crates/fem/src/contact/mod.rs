//! Frictional contact of the shell's nodes with a rigid plane, sphere or cylinder
//! (docs/theory.md §15): the
//! node-to-surface gap, an augmented Lagrangian with a penalty whose normal and tangential
//! multipliers, and the nodes' status (open, stick, slip), are updated by Uzawa iterations
//! with Coulomb's stick/slip return map between Newton solves, the consistent tangent of the
//! law under the status a solve holds, a friction coefficient per named node set, and the
//! contact forces, slip and frictional work of a step. The law of one node is in
//! `law`; the curved obstacles in `obstacle`; the contact of a whole mesh (the laws, the
//! multipliers and the outputs) in `state`.
//! The time integrator couples it (`dynamics::Dynamics::with_contact`).

mod law;
mod obstacle;
mod state;

use thiserror::Error;

pub use law::{ContactStatus, Multipliers, NodeLaw, NodeResponse, RigidPlane};
pub use obstacle::{Obstacle, RigidCylinder, RigidSphere, SurfaceFrame};
pub use state::{Contact, ContactOutput, UzawaStep};

use crate::mesh::Mesh;

/// Errors of the contact data.
#[derive(Debug, Error)]
pub enum ContactError {
    #[error("invalid contact settings: {0}")]
    InvalidSettings(String),
    #[error("friction is given for the node set {name:?}, which the mesh does not have (it has {known:?})")]
    UnknownSet { name: String, known: Vec<String> },
}

/// The friction coefficient of every node: `coefficient`, except on the named node sets of
/// `sets`, each of which sets its own (a later set overrides an earlier one where they share
/// nodes).
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    pub coefficient: f64,
    pub sets: Vec<(String, f64)>,
}

impl Friction {
    /// μ on every node.
    pub fn uniform(coefficient: f64) -> Self {
        Friction {
            coefficient,
            sets: Vec::new(),
        }
    }

    /// The same, with μ = `coefficient` on the node set `name`.
    pub fn with_set(mut self, name: &str, coefficient: f64) -> Self {
        self.sets.push((name.to_string(), coefficient));
        self
    }

    /// μ of each node of `mesh`. Every coefficient must be finite and ≥ 0, every set one of
    /// the mesh's node sets.
    pub fn per_node(&self, mesh: &Mesh) -> Result<Vec<f64>, ContactError> {
        let check = |mu: f64, what: &str| {
            if mu >= 0.0 && mu.is_finite() {
                Ok(())
            } else {
                Err(ContactError::InvalidSettings(format!(
                    "the friction coefficient {what} must be finite and ≥ 0 (got {mu})"
                )))
            }
        };
        check(self.coefficient, "of the floor")?;
        let mut mu = vec![self.coefficient; mesh.n_nodes()];
        for (name, coefficient) in &self.sets {
            check(*coefficient, &format!("of the node set {name:?}"))?;
            let nodes = mesh
                .node_sets
                .get(name)
                .ok_or_else(|| ContactError::UnknownSet {
                    name: name.clone(),
                    known: mesh.node_sets.keys().cloned().collect(),
                })?;
            for &n in nodes {
                mu[n] = *coefficient;
            }
        }
        Ok(mu)
    }
}

/// The augmented Lagrangian's settings. Node a has the penalties ε_N,a = `normal_penalty` A_a
/// and ε_T,a = `tangential_penalty` A_a, A_a its lumped area Σ_{e∋a} A_e/3 (so the penalties
/// are per unit area: force per length³). A step's Uzawa iterations stop when every node's
/// multipliers change by at most ε_N,a `gap_tolerance` (normal) and ε_T,a `slip_tolerance`
/// (tangential): then |g| ≤ `gap_tolerance` on every node in contact, so no gap is below
/// −`gap_tolerance`, and a sticking node drifts by at most `slip_tolerance` in a step. A step
/// that needs more than `max_updates` solves fails (and the integrator halves it). The gap is
/// measured from the mid-surface to the plane moved by `offset` along its normal (half the
/// thickness for the shell's lower face, the fibre's tilt neglected).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSettings {
    pub normal_penalty: f64,
    pub tangential_penalty: f64,
    pub gap_tolerance: f64,
    pub slip_tolerance: f64,
    pub max_updates: usize,
    pub offset: f64,
}

impl ContactSettings {
    /// Both penalties `penalty` (per unit area), both tolerances `tolerance` (a length), at
    /// most 30 Newton solves per step, no offset.
    pub fn new(penalty: f64, tolerance: f64) -> Self {
        ContactSettings {
            normal_penalty: penalty,
            tangential_penalty: penalty,
            gap_tolerance: tolerance,
            slip_tolerance: tolerance,
            max_updates: 30,
            offset: 0.0,
        }
    }

    fn validate(&self) -> Result<(), ContactError> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        if positive(self.normal_penalty)
            && positive(self.tangential_penalty)
            && positive(self.gap_tolerance)
            && positive(self.slip_tolerance)
            && self.max_updates >= 1
            && self.offset.is_finite()
        {
            Ok(())
        } else {
            Err(ContactError::InvalidSettings(format!(
                "the penalties and tolerances must be > 0, max_updates ≥ 1 and the offset finite (got {self:?})"
            )))
        }
    }
}

/// Contact with a rigid plane: the plane, the friction of the nodes and the settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidContact {
    pub plane: RigidPlane,
    pub friction: Friction,
    pub settings: ContactSettings,
}

/// Contact with any rigid obstacle (a plane, a sphere or a cylinder): the obstacle, the
/// friction of the nodes and the settings (the offset moves the obstacle's surface outward).
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleContact {
    pub obstacle: Obstacle,
    pub friction: Friction,
    pub settings: ContactSettings,
}
