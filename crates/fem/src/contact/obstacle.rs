//! Rigid obstacles other than the plane (docs/theory.md §15, "Curved obstacles"): a solid
//! sphere and a solid circular cylinder, each with the gap of a node, the outward normal at
//! its nearest point and the normal's derivative (the curvature the law's tangent needs).

use nalgebra::{Matrix3, Vector3};

use super::law::RigidPlane;
use super::ContactError;

/// A solid sphere of centre `centre` and radius `radius`; outside it is free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidSphere {
    pub centre: Vector3<f64>,
    pub radius: f64,
}

/// A solid circular cylinder of radius `radius` about the line through `point` along the unit
/// vector `axis`, infinitely long; outside it is free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidCylinder {
    pub point: Vector3<f64>,
    pub axis: Vector3<f64>,
    pub radius: f64,
}

/// A rigid obstacle the nodes meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstacle {
    Plane(RigidPlane),
    Sphere(RigidSphere),
    Cylinder(RigidCylinder),
}

/// The surface of a curved obstacle seen from a node at x: the gap g, the unit outward normal
/// n at the nearest surface point and its derivative ∂n/∂x (symmetric).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceFrame {
    pub gap: f64,
    pub normal: Vector3<f64>,
    pub curvature: Matrix3<f64>,
}

impl SurfaceFrame {
    /// The projector on the tangent plane, P = I − n nᵀ.
    pub fn projector(&self) -> Matrix3<f64> {
        Matrix3::identity() - self.normal * self.normal.transpose()
    }
}

fn check_radius(radius: f64, what: &str) -> Result<(), ContactError> {
    if radius > 0.0 && radius.is_finite() {
        Ok(())
    } else {
        Err(ContactError::InvalidSettings(format!(
            "the {what}'s radius must be > 0 and finite (got {radius})"
        )))
    }
}

impl RigidSphere {
    /// The sphere of centre `centre` and radius `radius` > 0.
    pub fn new(centre: Vector3<f64>, radius: f64) -> Result<Self, ContactError> {
        check_radius(radius, "sphere")?;
        if !centre.iter().all(|c| c.is_finite()) {
            return Err(ContactError::InvalidSettings(format!(
                "the sphere's centre must be finite (got {centre:?})"
            )));
        }
        Ok(RigidSphere { centre, radius })
    }

    /// g = |x − c| − R, n = (x − c)/|x − c|, ∂n/∂x = (I − n nᵀ)/|x − c| (at the centre, where
    /// no direction is nearest, n = z and no curvature).
    pub fn frame(&self, x: &Vector3<f64>) -> SurfaceFrame {
        radial_frame(x - self.centre, self.radius, Matrix3::identity())
    }
}

impl RigidCylinder {
    /// The cylinder of radius `radius` > 0 about the line through `point` along `axis` (any
    /// length > 0).
    pub fn new(point: Vector3<f64>, axis: Vector3<f64>, radius: f64) -> Result<Self, ContactError> {
        check_radius(radius, "cylinder")?;
        let length = axis.norm();
        if !(length > 0.0 && length.is_finite() && point.iter().all(|p| p.is_finite())) {
            return Err(ContactError::InvalidSettings(format!(
                "a cylinder needs a finite point and a finite non-zero axis (got {point:?}, {axis:?})"
            )));
        }
        Ok(RigidCylinder {
            point,
            axis: axis / length,
            radius,
        })
    }

    /// With d = (I − a aᵀ)(x − p) the radial vector: g = |d| − R, n = d/|d|,
    /// ∂n/∂x = (I − a aᵀ − n nᵀ)/|d| (on the axis n is any normal of a, no curvature).
    pub fn frame(&self, x: &Vector3<f64>) -> SurfaceFrame {
        let a = self.axis;
        let across = Matrix3::identity() - a * a.transpose();
        radial_frame(across * (x - self.point), self.radius, across)
    }
}

/// The frame of a node at the radial vector `d` from a sphere's centre or a cylinder's axis
/// of radius `radius`, `across` the projector on the directions d can take.
fn radial_frame(d: Vector3<f64>, radius: f64, across: Matrix3<f64>) -> SurfaceFrame {
    let r = d.norm();
    if r == 0.0 {
        let normal = (across * Vector3::z())
            .try_normalize(0.0)
            .unwrap_or(Vector3::x());
        return SurfaceFrame {
            gap: -radius,
            normal,
            curvature: Matrix3::zeros(),
        };
    }
    let n = d / r;
    SurfaceFrame {
        gap: r - radius,
        normal: n,
        curvature: (across - n * n.transpose()) / r,
    }
}

impl Obstacle {
    /// The obstacle whose surface is moved outward by `distance` (a plane along its normal,
    /// a sphere's or a cylinder's radius grown).
    pub fn shifted(&self, distance: f64) -> Self {
        match self {
            Obstacle::Plane(p) => Obstacle::Plane(p.shifted(distance)),
            Obstacle::Sphere(s) => Obstacle::Sphere(RigidSphere {
                radius: s.radius + distance,
                ..*s
            }),
            Obstacle::Cylinder(c) => Obstacle::Cylinder(RigidCylinder {
                radius: c.radius + distance,
                ..*c
            }),
        }
    }

    /// The gap of a node at `x`.
    pub fn gap(&self, x: &Vector3<f64>) -> f64 {
        match self {
            Obstacle::Plane(p) => p.gap(x),
            Obstacle::Sphere(s) => s.frame(x).gap,
            Obstacle::Cylinder(c) => c.frame(x).gap,
        }
    }

    /// The surface seen from `x`: None for the plane (whose law is that of a constant normal),
    /// else the curved surface's frame.
    pub fn curved_frame(&self, x: &Vector3<f64>) -> Option<SurfaceFrame> {
        match self {
            Obstacle::Plane(_) => None,
            Obstacle::Sphere(s) => Some(s.frame(x)),
            Obstacle::Cylinder(c) => Some(c.frame(x)),
        }
    }
}
