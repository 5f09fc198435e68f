//! The contact law of one node against a rigid plane (docs/theory.md §15): the gap, the
//! force of the augmented Lagrangian under a status held over a Newton solve with its
//! consistent tangent, and Coulomb's stick/slip return map, which updates the multipliers and
//! the status between solves.

use nalgebra::{Matrix3, Vector3};

use super::obstacle::SurfaceFrame;
use super::ContactError;

/// A rigid plane through `point` with unit outward normal `normal`: the half-space
/// n·(x − p) ≥ 0 is free, the other side is the obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidPlane {
    pub point: Vector3<f64>,
    pub normal: Vector3<f64>,
}

impl RigidPlane {
    /// The plane through `point` whose free side is towards `normal` (any length > 0).
    pub fn new(point: Vector3<f64>, normal: Vector3<f64>) -> Result<Self, ContactError> {
        let length = normal.norm();
        if !(length > 0.0 && length.is_finite() && point.iter().all(|p| p.is_finite())) {
            return Err(ContactError::InvalidSettings(format!(
                "a plane needs a finite point and a finite non-zero normal (got {point:?}, {normal:?})"
            )));
        }
        Ok(RigidPlane {
            point,
            normal: normal / length,
        })
    }

    /// The same plane moved by `distance` along its normal.
    pub fn shifted(&self, distance: f64) -> Self {
        RigidPlane {
            point: self.point + distance * self.normal,
            normal: self.normal,
        }
    }

    /// The gap g = n·(x − p): positive on the free side, negative inside the obstacle.
    pub fn gap(&self, x: &Vector3<f64>) -> f64 {
        self.normal.dot(&(x - self.point))
    }

    /// The projector on the plane, P = I − n nᵀ.
    pub fn projector(&self) -> Matrix3<f64> {
        Matrix3::identity() - self.normal * self.normal.transpose()
    }
}

/// What one node carries through a Newton solve: the multipliers, the normal traction
/// λ_N ≥ 0 and the tangential traction λ_T (a vector in the plane), both forces on the node,
/// and the status with the slip direction ê, which are held fixed over the solve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Multipliers {
    pub normal: f64,
    pub tangential: Vector3<f64>,
    pub status: ContactStatus,
    /// ê of a slipping node (zero otherwise, and without friction).
    pub direction: Vector3<f64>,
}

/// Whether a node touches the obstacle, and if so whether it sticks or slips.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactStatus {
    #[default]
    Open,
    Stick,
    Slip,
}

/// The contact law of one node: the normal and tangential penalties ε_N, ε_T (force per
/// length) and the friction coefficient μ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeLaw {
    pub normal_penalty: f64,
    pub tangential_penalty: f64,
    pub friction: f64,
}

/// The force on one node at one position under its multipliers and status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeResponse {
    pub status: ContactStatus,
    /// g = n·(x − p).
    pub gap: f64,
    /// The tangential displacement over the step, Δu_T = P(x − x_n).
    pub slip: Vector3<f64>,
    /// t_N.
    pub normal: f64,
    /// t_T, in the plane.
    pub tangential: Vector3<f64>,
    /// The force of the obstacle on the node, f = t_N n + t_T.
    pub force: Vector3<f64>,
    /// Its derivative ∂f/∂x (not symmetric when the node slips).
    pub stiffness: Matrix3<f64>,
}

impl NodeLaw {
    /// The force on a node at `x` that was at `start` at the beginning of the step, under the
    /// multipliers and the status of `m`: open f = 0; in contact t_N = λ_N − ε_N g, sticking
    /// t_T = λ_T − ε_T Δu_T, slipping t_T = μ t_N ê; and its consistent tangent
    ///
    ///   open: 0;  stick: −ε_N n nᵀ − ε_T P;  slip: −ε_N n nᵀ − μ ε_N ê nᵀ.
    pub fn respond(
        &self,
        plane: &RigidPlane,
        x: &Vector3<f64>,
        start: &Vector3<f64>,
        m: &Multipliers,
    ) -> NodeResponse {
        let gap = plane.gap(x);
        let projector = plane.projector();
        let slip = projector * (x - start);
        let n = plane.normal;
        let (normal, tangential, stiffness) = match m.status {
            ContactStatus::Open => (0.0, Vector3::zeros(), Matrix3::zeros()),
            ContactStatus::Stick => (
                m.normal - self.normal_penalty * gap,
                m.tangential - self.tangential_penalty * slip,
                -self.normal_penalty * n * n.transpose() - self.tangential_penalty * projector,
            ),
            ContactStatus::Slip => {
                let normal = m.normal - self.normal_penalty * gap;
                (
                    normal,
                    self.friction * normal * m.direction,
                    -self.normal_penalty * (n + self.friction * m.direction) * n.transpose(),
                )
            }
        };
        NodeResponse {
            status: m.status,
            gap,
            slip,
            normal,
            tangential,
            force: normal * n + tangential,
            stiffness,
        }
    }

    /// The return map at `x` (from `start`) under the multipliers `m`, which gives the
    /// multipliers and status of the next Uzawa iteration: t_N = ⟨λ_N − ε_N g⟩ (open where
    /// it is 0); the trial τ = λ_T − ε_T Δu_T; stick t_T = τ if |τ| ≤ μ t_N, else slip
    /// t_T = μ t_N ê with ê = τ/|τ| (a frictionless node slips with t_T = 0). A node that
    /// slipped under the held ê and whose trial now points against it (τ·ê < 0: the slip
    /// reversed) sticks instead, from λ_T scaled into the cone: a slip cannot reverse without
    /// passing through stick, and jumping from one slip direction to the other would miss
    /// the stick solution between them.
    pub fn return_map(
        &self,
        plane: &RigidPlane,
        x: &Vector3<f64>,
        start: &Vector3<f64>,
        m: &Multipliers,
    ) -> Multipliers {
        let normal = m.normal - self.normal_penalty * plane.gap(x);
        if normal <= 0.0 {
            return Multipliers::default();
        }
        let trial = m.tangential - self.tangential_penalty * (plane.projector() * (x - start));
        self.cone(normal, trial, &m.tangential, m)
    }

    /// The force on a node at `x` (from `start`) against a curved surface whose frame there is
    /// `frame` (g, n, ∂n/∂x = N), under the multipliers and status of `m`: with
    /// v = λ_T − ε_T (x − x_n), open f = 0; in contact t_N = λ_N − ε_N g, sticking t_T = P v,
    /// slipping t_T = μ t_N P ê (the held traction and direction carried into the current
    /// tangent plane); f = t_N n + t_T, and its consistent tangent
    ///
    ///   stick: −ε_N n nᵀ + t_N N − ε_T P − (n·v) N − n (N v)ᵀ,
    ///   slip:  −ε_N (n + μ P ê) nᵀ + t_N N − μ t_N ((n·ê) N + n (N ê)ᵀ)
    ///
    /// (docs/theory.md §15, "Curved obstacles"; for a plane N = 0 and it is `respond`).
    pub fn respond_curved(
        &self,
        frame: &SurfaceFrame,
        x: &Vector3<f64>,
        start: &Vector3<f64>,
        m: &Multipliers,
    ) -> NodeResponse {
        let (n, curvature) = (frame.normal, frame.curvature);
        let projector = frame.projector();
        let step = x - start;
        let slip = projector * step;
        let normal = m.normal - self.normal_penalty * frame.gap;
        let normal_part = -self.normal_penalty * n * n.transpose() + normal * curvature;
        // ∂(P w)/∂x for a fixed w: −(n·w) N − n (N w)ᵀ
        let turned = |w: &Vector3<f64>| -(n.dot(w)) * curvature - n * (curvature * w).transpose();
        let (normal, tangential, stiffness) = match m.status {
            ContactStatus::Open => (0.0, Vector3::zeros(), Matrix3::zeros()),
            ContactStatus::Stick => {
                let v = m.tangential - self.tangential_penalty * step;
                (
                    normal,
                    projector * v,
                    normal_part - self.tangential_penalty * projector + turned(&v),
                )
            }
            ContactStatus::Slip => {
                let e = projector * m.direction;
                (
                    normal,
                    self.friction * normal * e,
                    normal_part - self.friction * self.normal_penalty * e * n.transpose()
                        + self.friction * normal * turned(&m.direction),
                )
            }
        };
        NodeResponse {
            status: m.status,
            gap: frame.gap,
            slip,
            normal,
            tangential,
            force: normal * n + tangential,
            stiffness,
        }
    }

    /// The return map against a curved surface (`return_map` with the trial
    /// τ = P(λ_T − ε_T (x − x_n)) in the tangent plane at x).
    pub fn return_map_curved(
        &self,
        frame: &SurfaceFrame,
        x: &Vector3<f64>,
        start: &Vector3<f64>,
        m: &Multipliers,
    ) -> Multipliers {
        let normal = m.normal - self.normal_penalty * frame.gap;
        if normal <= 0.0 {
            return Multipliers::default();
        }
        let projector = frame.projector();
        let trial = projector * (m.tangential - self.tangential_penalty * (x - start));
        self.cone(normal, trial, &(projector * m.tangential), m)
    }

    /// Coulomb's cone for the normal traction `normal` and the trial `trial`: stick inside,
    /// slip on it, and a reversed slip of `m` through stick from `held` (its traction) scaled
    /// into the cone.
    fn cone(
        &self,
        normal: f64,
        trial: Vector3<f64>,
        held: &Vector3<f64>,
        m: &Multipliers,
    ) -> Multipliers {
        let limit = self.friction * normal;
        let size = trial.norm();
        let (status, tangential, direction) =
            if m.status == ContactStatus::Slip && limit > 0.0 && trial.dot(&m.direction) < 0.0 {
                let h = held.norm();
                let tangential = if h > limit { held * (limit / h) } else { *held };
                (ContactStatus::Stick, tangential, Vector3::zeros())
            } else if limit > 0.0 && size <= limit {
                (ContactStatus::Stick, trial, Vector3::zeros())
            } else if limit > 0.0 {
                let e = trial / size;
                (ContactStatus::Slip, limit * e, e)
            } else {
                (ContactStatus::Slip, Vector3::zeros(), Vector3::zeros())
            };
        Multipliers {
            normal,
            tangential,
            status,
            direction,
        }
    }
}
