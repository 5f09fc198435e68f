//! Contact with curved rigid obstacles (docs/theory.md §15, "Curved obstacles"): the law's
//! consistent tangent against a sphere and a cylinder by central differences, a plate pressed
//! onto a cylinder and onto a sphere that carries its load, the gap never below −tol, and a
//! small plate sliding on a frictionless sphere that stays on it and leaves it about where a
//! particle does.
//!
//! Plate 10 × 10 × 0.5 mm of 4 × 4 cells (25 nodes), E = 1 MPa, ρ = 1000 kg/m³,
//! g = 9.81 m/s², μ = 0.3; both penalties 10¹⁰ N/m³, tol = 10⁻¹⁰ m (gap and slip).

mod contact_support;

use contact_support::{plate, DENSITY, G, PENALTY, SIDE, THICKNESS, TOLERANCE};
use lce_fem::contact::{
    ContactSettings, ContactStatus, Friction, Multipliers, NodeLaw, Obstacle, ObstacleContact,
    RigidCylinder, RigidSphere, SurfaceFrame,
};
use lce_fem::dynamics::{Dynamics, DynamicsSettings, FixedLight, Inertia, Rayleigh, StepControl};
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{NodalLoad, ShellModel};
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// The largest difference between the law's tangent at `x` and central differences of its
/// force, relative to the tangent's largest entry.
fn tangent_error(
    law: &NodeLaw,
    frame: impl Fn(&Vector3<f64>) -> SurfaceFrame,
    x: &Vector3<f64>,
    start: &Vector3<f64>,
    m: &Multipliers,
) -> f64 {
    let k = law.respond_curved(&frame(x), x, start, m).stiffness;
    let delta = 1e-6;
    let mut fd = Matrix3::zeros();
    for j in 0..3 {
        let mut e = Vector3::zeros();
        e[j] = delta;
        let plus = law
            .respond_curved(&frame(&(x + e)), &(x + e), start, m)
            .force;
        let minus = law
            .respond_curved(&frame(&(x - e)), &(x - e), start, m)
            .force;
        fd.set_column(j, &((plus - minus) / (2.0 * delta)));
    }
    (k - fd).amax() / k.amax()
}

#[test]
fn the_curved_law_has_its_consistent_tangent() {
    let law = NodeLaw {
        normal_penalty: 1e3,
        tangential_penalty: 4e2,
        friction: 0.4,
    };
    let sphere = RigidSphere::new(Vector3::new(0.1, -0.2, 0.3), 1.5).unwrap();
    let cylinder = RigidCylinder::new(
        Vector3::new(0.0, 0.5, 0.0),
        Vector3::new(1.0, 2.0, 0.5),
        0.8,
    )
    .unwrap();
    let obstacles = [
        ("sphere", Obstacle::Sphere(sphere)),
        ("cylinder", Obstacle::Cylinder(cylinder)),
    ];
    for (name, obstacle) in &obstacles {
        let frame = |x: &Vector3<f64>| obstacle.curved_frame(x).expect("a curved obstacle");
        // a node slightly inside, moved over the step, with a traction in the plane of the
        // start and a slip direction there
        let probe = Vector3::new(0.9, 0.4, 1.3);
        let f0 = frame(&probe);
        let x = probe - (f0.gap + 1e-3) * f0.normal;
        let start = x - Vector3::new(0.02, -0.01, 0.015);
        let p = frame(&start).projector();
        let tangential = p * Vector3::new(0.3, 0.1, -0.2);
        let direction = (p * Vector3::new(-0.2, 0.5, 0.1)).normalize();
        for status in [ContactStatus::Stick, ContactStatus::Slip] {
            let m = Multipliers {
                normal: 2.0,
                tangential,
                status,
                direction: if status == ContactStatus::Slip {
                    direction
                } else {
                    Vector3::zeros()
                },
            };
            let error = tangent_error(&law, frame, &x, &start, &m);
            let r = law.respond_curved(&frame(&x), &x, &start, &m);
            println!("{name}, {status:?}: tangent against central differences {error:.1e}");
            assert!(error < 1e-8, "{name} {status:?}: {error}");
            // the traction stays in the tangent plane at x
            assert!(r.tangential.dot(&frame(&x).normal).abs() < 1e-14);
        }
        // on a sphere of radius R the gap is |x − c| − R, on a cylinder the radial distance
        assert!((frame(&x).gap + 1e-3).abs() < 1e-12, "{name}");
    }
}

/// A plate of 4 × 4 cells pressed by `press` N on its centre node onto `obstacle`, under
/// gravity, damped (α_R = 500/s) for 0.2 s: the total force of the obstacle against the
/// applied load, relative to the load, the smallest gap over the run and the nodes in
/// contact at the end.
fn pressed(obstacle: Obstacle, press: f64) -> (f64, f64, usize) {
    let probe = plate(4, &[]);
    let centre = probe
        .mesh
        .nearest_node([0.5 * SIDE, 0.5 * SIDE, 0.0], None)
        .unwrap()
        .node;
    let loads = [NodalLoad {
        node: centre,
        force: Vector3::new(0.0, 0.0, -press),
        moment: Vector3::zeros(),
    }];
    let model = plate(4, &loads);
    let weight: f64 = Inertia::nodal_areas(&model.mesh)
        .iter()
        .map(|a| DENSITY * THICKNESS * a * G)
        .sum();
    let h = 1e-3;
    let mut settings = DynamicsSettings::new(DENSITY, h);
    settings.gravity = Vector3::new(0.0, 0.0, -G);
    settings.damping = Rayleigh {
        mass: 500.0,
        stiffness: 0.0,
    };
    settings.steps = StepControl::new(h);
    settings.newton.tolerance = 1e-11;
    let contact = ObstacleContact {
        obstacle,
        friction: Friction::uniform(0.3),
        settings: ContactSettings::new(PENALTY, TOLERANCE),
    };
    let dark = FixedLight {
        illumination: vec![0.0; model.n_cells()],
        schedule: std::sync::Arc::new(|_: f64| 0.0),
    };
    let mut d = Dynamics::with_obstacle(
        &model,
        Box::new(dark),
        0.0,
        Box::new(|_: f64| 1.0),
        settings,
        &contact,
    )
    .unwrap();
    let mut min_gap = f64::INFINITY;
    d.advance_to(0.2, &mut |r| min_gap = min_gap.min(r.min_gap))
        .unwrap();
    let c = d.motion().contact.as_ref().unwrap();
    let load = weight + press;
    let error = (c.force - Vector3::new(0.0, 0.0, load)).norm() / load;
    let touching = model.mesh.n_nodes() - c.count(ContactStatus::Open);
    (error, min_gap, touching)
}

#[test]
fn a_plate_pressed_onto_a_cylinder_carries_the_load() {
    // radius 20 mm about the line x = 5 mm, z = −20 mm along y: the plate touches along its
    // middle line of 5 nodes
    let radius = 0.02;
    let cylinder =
        RigidCylinder::new(Vector3::new(0.5 * SIDE, 0.0, -radius), Vector3::y(), radius).unwrap();
    let (error, min_gap, touching) = pressed(Obstacle::Cylinder(cylinder), 1e-3);
    println!("cylinder: load carried to {error:.1e}, smallest gap {min_gap:.1e} m, {touching} nodes touching");
    assert!(error < 1e-8, "{error}");
    assert!(min_gap >= -TOLERANCE, "{min_gap}");
    assert_eq!(touching, 5);
}

#[test]
fn a_plate_pressed_onto_a_sphere_carries_the_load() {
    // radius 20 mm under the plate's centre: the plate touches at its centre node
    let radius = 0.02;
    let sphere = RigidSphere::new(Vector3::new(0.5 * SIDE, 0.5 * SIDE, -radius), radius).unwrap();
    let (error, min_gap, touching) = pressed(Obstacle::Sphere(sphere), 1e-3);
    println!("sphere: load carried to {error:.1e}, smallest gap {min_gap:.1e} m, {touching} nodes touching");
    assert!(error < 1e-8, "{error}");
    assert!(min_gap >= -TOLERANCE, "{min_gap}");
    assert!(touching >= 1);
}

#[test]
fn a_small_plate_slides_on_a_sphere_and_leaves_it_where_a_particle_does() {
    // a square plate ℓ × ℓ × 0.1 mm (ℓ = 2 mm) whose four corners lie on a frictionless
    // sphere of radius R = 40 mm, at the angle θ0 = 0.2 rad from the top, released from rest:
    // its nodes stay on the sphere (|g| ≤ tol = 10⁻¹² m) while it slides, and it leaves
    // about where a particle does, cos θ = (2/3) cos θ0 (its rotary inertia shifts that by
    // (ℓ/R)²/12 in the energy)
    let (side, radius, theta0) = (2e-3, 0.04, 0.2_f64);
    let centre = Vector3::zeros();
    let sphere = RigidSphere::new(centre, radius).unwrap();
    let turn = Rotation3::from_axis_angle(&Vector3::y_axis(), theta0);
    let normal = turn * Vector3::z();
    // the reference configuration is the plate in place, its corners (at ℓ/√2 from its
    // centre) on the sphere
    let depth = (radius * radius - 0.5 * side * side).sqrt();
    let mut mesh = Mesh::rectangle(side, side, 1, 1, CellKind::Tri);
    for x in &mut mesh.nodes {
        let local = Vector3::new(x[0] - 0.5 * side, x[1] - 0.5 * side, 0.0);
        *x = (centre + depth * normal + turn * local).into();
    }
    let model = ShellModel::new(
        mesh,
        1e-4,
        Material {
            young: 1e6,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel: 0.0,
            strain_perpendicular: 0.0,
            profile: PenetrationProfile::Uniform,
        },
        0.0,
        &[],
        &[],
    )
    .unwrap();
    for x in &model.mesh.nodes {
        assert!(sphere.frame(&Vector3::from(*x)).gap.abs() < 1e-15);
    }
    let h = 2e-4;
    let mut settings = DynamicsSettings::new(DENSITY, h);
    settings.gravity = Vector3::new(0.0, 0.0, -G);
    settings.steps = StepControl::new(h);
    let contact = ObstacleContact {
        obstacle: Obstacle::Sphere(sphere),
        friction: Friction::uniform(0.0),
        settings: ContactSettings::new(PENALTY, 1e-12),
    };
    let dark = FixedLight {
        illumination: vec![0.0; model.n_cells()],
        schedule: std::sync::Arc::new(|_: f64| 0.0),
    };
    let mut d = Dynamics::with_obstacle(
        &model,
        Box::new(dark),
        0.0,
        Box::new(|_: f64| 1.0),
        settings,
        &contact,
    )
    .unwrap();
    let angle = |d: &Dynamics| {
        let c: Vector3<f64> =
            d.motion().state.positions.iter().sum::<Vector3<f64>>() / 4.0 - centre;
        c.x.atan2(c.z)
    };
    let mut worst_gap: f64 = 0.0;
    let mut left = None;
    let mut first_open = None;
    let mut steps = 0;
    while left.is_none() && d.motion().time < 0.5 {
        let before = angle(&d);
        d.advance_to(d.motion().time + h, &mut |_| steps += 1)
            .unwrap();
        let c = d.motion().contact.as_ref().unwrap();
        if first_open.is_none() && c.count(ContactStatus::Open) > 0 {
            first_open = Some(before);
        }
        if c.count(ContactStatus::Open) == 4 {
            left = Some((before, angle(&d)));
        } else {
            for (g, s) in c.gap.iter().zip(&c.status) {
                if *s != ContactStatus::Open {
                    worst_gap = worst_gap.max(g.abs());
                }
            }
        }
    }
    let (before, after) = left.expect("the plate left the sphere");
    let expected = (2.0 / 3.0 * theta0.cos()).acos();
    println!(
        "a first corner left the sphere at θ = {:.5}, the last between θ = {before:.5} and {after:.5} rad (particle: {expected:.5}) after {steps} steps, t = {:.4} s; |gap| ≤ {worst_gap:.1e} m while in contact",
        first_open.unwrap(),
        d.motion().time
    );
    assert!(worst_gap <= 1e-12, "{worst_gap}");
    // the corners span ±ℓ/(2R) in angle about the plate's centre: the first leaves before
    // the particle's angle, the last after it, within ℓ/R of each other
    let first = first_open.unwrap();
    assert!(
        first <= expected && expected <= after && after - first <= side / radius,
        "{first} {before} {after} {expected}"
    );
}
