//! The contact of a whole mesh with a rigid plane (docs/theory.md §15): each node's law, the
//! multipliers of the step under way and of the last accepted state, their Uzawa update, the
//! tractions of a consistent start, and what an accepted step reports (forces, gaps, slip,
//! frictional work).

use nalgebra::Vector3;

use super::law::{ContactStatus, Multipliers, NodeLaw, NodeResponse};
use super::obstacle::Obstacle;
use super::{ContactError, ContactSettings, Friction, ObstacleContact, RigidContact};
use crate::mesh::Mesh;

/// What the contact did at the last accepted state: per node the status, the gap, the normal
/// and tangential tractions (forces on the node) and the tangential displacement over the
/// last step; their sums; and the works since the start.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ContactOutput {
    pub status: Vec<ContactStatus>,
    pub gap: Vec<f64>,
    pub normal: Vec<f64>,
    pub tangential: Vec<Vector3<f64>>,
    /// Δu_T of the last step.
    pub slip: Vec<Vector3<f64>>,
    /// Σ |Δu_T| over the steps in which the node slipped, since the start.
    pub slip_distance: Vec<f64>,
    /// The total force of the plane on the shell, Σ_a (t_N,a n + t_T,a).
    pub force: Vector3<f64>,
    /// The work dissipated by friction since the start, −Σ_steps Σ_a t_T,a·Δu_T,a.
    pub frictional_work: f64,
    /// The work of the contact forces on the shell since the start, Σ_steps Σ_a f_a·Δx_a.
    pub work: f64,
    /// Newton solves (Uzawa iterations) of the last step.
    pub updates: usize,
    /// Nodes whose status changed over the last step.
    pub changes: usize,
}

impl ContactOutput {
    /// The smallest gap of any node.
    pub fn min_gap(&self) -> f64 {
        self.gap.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// The number of nodes with status `status`.
    pub fn count(&self, status: ContactStatus) -> usize {
        self.status.iter().filter(|s| **s == status).count()
    }
}

/// One Uzawa iteration at a state: the forces there under the held multipliers and statuses
/// (those of the balance Newton solved), the return map's multipliers and statuses, and the
/// largest change relative to the tolerances (`Contact::uzawa`).
#[derive(Debug, Clone)]
pub struct UzawaStep {
    pub responses: Vec<NodeResponse>,
    pub next: Vec<Multipliers>,
    pub violation: f64,
}

/// The contact of the nodes of a mesh with a rigid obstacle: the law of each node, the
/// multipliers of the last accepted state and of the current Uzawa iteration, and the output
/// of the last accepted state.
#[derive(Debug, Clone)]
pub struct Contact {
    /// The obstacle moved by the offset: the gap is measured from the mid-surface nodes.
    obstacle: Obstacle,
    gap_tolerance: f64,
    slip_tolerance: f64,
    max_updates: usize,
    laws: Vec<NodeLaw>,
    committed: Vec<Multipliers>,
    iterate: Vec<Multipliers>,
    output: ContactOutput,
}

impl Contact {
    /// The contact `spec` of the nodes of `mesh`, whose lumped areas A_a are `areas`
    /// (ε_a = penalty A_a), open and without multipliers.
    pub fn new(mesh: &Mesh, spec: &RigidContact, areas: &[f64]) -> Result<Self, ContactError> {
        let obstacle = Obstacle::Plane(spec.plane);
        Self::build(mesh, obstacle, &spec.friction, spec.settings, areas)
    }

    /// The same with any obstacle (docs/theory.md §15, "Curved obstacles").
    pub fn with_obstacle(
        mesh: &Mesh,
        spec: &ObstacleContact,
        areas: &[f64],
    ) -> Result<Self, ContactError> {
        Self::build(mesh, spec.obstacle, &spec.friction, spec.settings, areas)
    }

    fn build(
        mesh: &Mesh,
        obstacle: Obstacle,
        friction: &Friction,
        s: ContactSettings,
        areas: &[f64],
    ) -> Result<Self, ContactError> {
        s.validate()?;
        if areas.len() != mesh.n_nodes() {
            return Err(ContactError::InvalidSettings(format!(
                "{} nodal areas given for {} nodes",
                areas.len(),
                mesh.n_nodes()
            )));
        }
        let friction = friction.per_node(mesh)?;
        let laws = areas
            .iter()
            .zip(friction)
            .map(|(a, mu)| NodeLaw {
                normal_penalty: s.normal_penalty * a,
                tangential_penalty: s.tangential_penalty * a,
                friction: mu,
            })
            .collect();
        let n = mesh.n_nodes();
        Ok(Contact {
            obstacle: obstacle.shifted(s.offset),
            gap_tolerance: s.gap_tolerance,
            slip_tolerance: s.slip_tolerance,
            max_updates: s.max_updates,
            laws,
            committed: vec![Multipliers::default(); n],
            iterate: vec![Multipliers::default(); n],
            output: ContactOutput {
                status: vec![ContactStatus::Open; n],
                gap: vec![f64::INFINITY; n],
                normal: vec![0.0; n],
                tangential: vec![Vector3::zeros(); n],
                slip: vec![Vector3::zeros(); n],
                slip_distance: vec![0.0; n],
                ..ContactOutput::default()
            },
        })
    }

    /// The obstacle the mid-surface nodes meet (the given one moved by the offset).
    pub fn obstacle(&self) -> &Obstacle {
        &self.obstacle
    }

    /// The force of the obstacle on a node of law `law` at `x` (from `start`) under `m`.
    fn respond_with(
        &self,
        law: &NodeLaw,
        x: &Vector3<f64>,
        start: &Vector3<f64>,
        m: &Multipliers,
    ) -> NodeResponse {
        match &self.obstacle {
            Obstacle::Plane(plane) => law.respond(plane, x, start, m),
            curved => {
                let frame = curved.curved_frame(x).expect("a curved obstacle");
                law.respond_curved(&frame, x, start, m)
            }
        }
    }

    /// The return map of a node of law `law` at `x` (from `start`) under `m`.
    fn return_map_with(
        &self,
        law: &NodeLaw,
        x: &Vector3<f64>,
        start: &Vector3<f64>,
        m: &Multipliers,
    ) -> Multipliers {
        match &self.obstacle {
            Obstacle::Plane(plane) => law.return_map(plane, x, start, m),
            curved => {
                let frame = curved.curved_frame(x).expect("a curved obstacle");
                law.return_map_curved(&frame, x, start, m)
            }
        }
    }

    /// The law of each node.
    pub fn laws(&self) -> &[NodeLaw] {
        &self.laws
    }

    /// The multipliers of the current Uzawa iteration.
    pub fn multipliers(&self) -> &[Multipliers] {
        &self.iterate
    }

    /// The multipliers and statuses of the last accepted state, which the next step starts
    /// from.
    pub fn accepted(&self) -> &[Multipliers] {
        &self.committed
    }

    /// Put back the multipliers and statuses of an accepted state and its output (a
    /// snapshot of the integrator, `dynamics::DynamicsSnapshot`).
    pub(crate) fn restore(&mut self, accepted: Vec<Multipliers>, output: ContactOutput) {
        self.committed = accepted;
        self.iterate.clone_from(&self.committed);
        self.output = output;
    }

    /// Newton solves allowed per step.
    pub fn max_updates(&self) -> usize {
        self.max_updates
    }

    /// The output of the last accepted state.
    pub fn output(&self) -> &ContactOutput {
        &self.output
    }

    /// The force on node `node` at `x` (at `start` when the step began) under the current
    /// multipliers and status.
    pub fn respond(&self, node: usize, x: &Vector3<f64>, start: &Vector3<f64>) -> NodeResponse {
        self.respond_with(&self.laws[node], x, start, &self.iterate[node])
    }

    /// A new step starts from the multipliers and statuses of the last accepted state.
    pub(crate) fn begin_step(&mut self) {
        self.iterate.clone_from(&self.committed);
    }

    /// The Uzawa iteration at the state `positions` (from `starts`) that Newton converged to
    /// under the current multipliers and statuses: the forces there, the return map's
    /// multipliers and statuses for the next solve, and the largest change relative to the
    /// tolerances, max_a max(|t_N − λ_N|, |t̂_N − t_N|)/(ε_N,a tol_g) and
    /// max_a max(|t_T − λ_T|, |t̂_T − t_T|)/(ε_T,a tol_s), with t the forces under the held
    /// status and t̂ the return map's, and for a slipping node max(0, Δu_T·ê)/tol_s (it must
    /// not move along its friction force): at most 1 when the step has converged.
    pub fn uzawa(&self, positions: &[Vector3<f64>], starts: &[Vector3<f64>]) -> UzawaStep {
        let mut step = UzawaStep {
            responses: Vec::with_capacity(self.laws.len()),
            next: Vec::with_capacity(self.laws.len()),
            violation: 0.0,
        };
        for (a, (law, m)) in self.laws.iter().zip(&self.iterate).enumerate() {
            let (x, x0) = (&positions[a], &starts[a]);
            let r = self.respond_with(law, x, x0, m);
            let next = self.return_map_with(law, x, x0, m);
            if law.normal_penalty > 0.0 {
                let normal = (r.normal - m.normal)
                    .abs()
                    .max((next.normal - r.normal).abs())
                    / (law.normal_penalty * self.gap_tolerance);
                let tangential = (r.tangential - m.tangential)
                    .norm()
                    .max((next.tangential - r.tangential).norm())
                    / (law.tangential_penalty * self.slip_tolerance);
                // a slipping node moves against its friction force: Δu_T·ê ≤ 0
                let reversed = match m.status {
                    ContactStatus::Slip => r.slip.dot(&m.direction).max(0.0) / self.slip_tolerance,
                    _ => 0.0,
                };
                step.violation = step.violation.max(normal).max(tangential).max(reversed);
            }
            step.responses.push(r);
            step.next.push(next);
        }
        step
    }

    /// The Uzawa update: the next solve holds the return map's multipliers and statuses.
    pub(crate) fn update(&mut self, step: UzawaStep) {
        self.iterate = step.next;
    }

    /// Accept a step whose last Newton solve ended in `step` (after `updates` solves), the
    /// nodes having moved by `displacement` over it: the forces of that solve are the output,
    /// the return map's multipliers and statuses those the next step starts from, and the
    /// works of the step are added. Returns the step's work of the contact forces on the
    /// shell.
    pub(crate) fn accept(
        &mut self,
        step: UzawaStep,
        displacement: &[Vector3<f64>],
        updates: usize,
    ) -> f64 {
        let o = &mut self.output;
        let (mut work, mut friction) = (0.0, 0.0);
        o.force = Vector3::zeros();
        o.changes = 0;
        for (a, (r, dx)) in step.responses.iter().zip(displacement).enumerate() {
            work += r.force.dot(dx);
            friction -= r.tangential.dot(&r.slip);
            o.force += r.force;
            if o.status[a] != r.status {
                o.changes += 1;
            }
            if r.status == ContactStatus::Slip {
                o.slip_distance[a] += r.slip.norm();
            }
            o.status[a] = r.status;
            o.gap[a] = r.gap;
            o.normal[a] = r.normal;
            o.tangential[a] = r.tangential;
            o.slip[a] = r.slip;
        }
        o.work += work;
        o.frictional_work += friction;
        o.updates = updates;
        self.committed = step.next;
        self.iterate.clone_from(&self.committed);
        work
    }

    /// The tractions of a start at `positions` with the nodal velocities `velocity` under the
    /// nodal forces `force` without contact (for lumped masses, the accelerations are then
    /// force/mass): a node within the gap tolerance of the plane that is not moving away and is
    /// pushed into it carries t_N = −n·f; its tangential traction opposes the tangential
    /// velocity with μ t_N when it moves, and otherwise cancels the tangential force if that
    /// is at most μ t_N (stick), else opposes it with μ t_N. These become the multipliers of
    /// the first step, the works and slip distances restart from zero, and the forces
    /// t_N n + t_T are returned.
    pub(crate) fn start(
        &mut self,
        positions: &[Vector3<f64>],
        velocity: &[Vector3<f64>],
        force: &[Vector3<f64>],
    ) -> Vec<Vector3<f64>> {
        let mut forces = vec![Vector3::zeros(); self.laws.len()];
        let o = &mut self.output;
        for (a, law) in self.laws.iter().enumerate() {
            let (gap, n, projector) = match &self.obstacle {
                Obstacle::Plane(plane) => {
                    (plane.gap(&positions[a]), plane.normal, plane.projector())
                }
                curved => {
                    let f = curved
                        .curved_frame(&positions[a])
                        .expect("a curved obstacle");
                    (f.gap, f.normal, f.projector())
                }
            };
            let pushed = -n.dot(&force[a]);
            let touching = law.normal_penalty > 0.0
                && gap <= self.gap_tolerance
                && n.dot(&velocity[a]) <= 0.0
                && pushed > 0.0;
            let (status, normal, tangential, direction) = if touching {
                let limit = law.friction * pushed;
                let moving = projector * velocity[a];
                let loaded = projector * force[a];
                if limit > 0.0 && moving.norm() > 0.0 {
                    let e = -moving / moving.norm();
                    (ContactStatus::Slip, pushed, limit * e, e)
                } else if limit > 0.0 && loaded.norm() <= limit {
                    (ContactStatus::Stick, pushed, -loaded, Vector3::zeros())
                } else if limit > 0.0 {
                    let e = -loaded / loaded.norm();
                    (ContactStatus::Slip, pushed, limit * e, e)
                } else {
                    (
                        ContactStatus::Slip,
                        pushed,
                        Vector3::zeros(),
                        Vector3::zeros(),
                    )
                }
            } else {
                (ContactStatus::Open, 0.0, Vector3::zeros(), Vector3::zeros())
            };
            forces[a] = normal * n + tangential;
            self.committed[a] = Multipliers {
                normal,
                tangential,
                status,
                direction,
            };
            o.status[a] = status;
            o.gap[a] = gap;
            o.normal[a] = normal;
            o.tangential[a] = tangential;
            o.slip[a] = Vector3::zeros();
            o.slip_distance[a] = 0.0;
        }
        o.force = forces.iter().sum();
        o.work = 0.0;
        o.frictional_work = 0.0;
        o.updates = 0;
        o.changes = 0;
        self.iterate.clone_from(&self.committed);
        forces
    }
}
