//! The light-driven devices of docs/results-dynamics.md, shared by their reduced-model tests
//! (`device_jump.rs`, `device_crawl.rs`) and the examples that run the full studies
//! (`examples/device_jump.rs`, `examples/device_crawl.rs`).
//!
//! Units: the consistent set mm, N, MPa, s, and so tonne (t = N s²/mm) for masses: ρ = 1000
//! kg/m³ is 1e-9 t/mm³ and g = 9.81 m/s² is 9810 mm/s². The film: E = 1 MPa, ν = 0.3,
//! ρ = 1000 kg/m³, thickness 0.5 mm; light strain ε∥ = −0.1 along the director with the
//! exponential profile of depth 0.1 h (the shipped designs' ε∥ and d/h). The floor is the
//! plane z = −h/2 that the lower face meets (offset h/2 from the mid-surface), with penalties
//! 10 N/mm³ (1e10 N/m³) and gap and slip tolerances 1e-7 mm (1e-10 m), as in the contact
//! tests, and at most MAX_UPDATES Newton solves a step; ρ∞ = 0.8.

// each test file is its own crate and uses a part of these
#![allow(dead_code)]

use lce_fem::contact::{ContactSettings, Friction, RigidContact, RigidPlane};
use lce_fem::dynamics::{
    Dynamics, DynamicsSettings, LoadSchedule, RampHoldRamp, Rayleigh, StepControl,
};
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::ShellModel;
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use nalgebra::Vector3;

/// Young's modulus (MPa), Poisson ratio, density (t/mm³), gravity (mm/s²), thickness (mm).
pub const YOUNG: f64 = 1.0;
pub const POISSON: f64 = 0.3;
pub const DENSITY: f64 = 1e-9;
pub const G: f64 = 9810.0;
pub const THICKNESS: f64 = 0.5;
/// The light strain along the director and the penetration depth relative to the thickness.
pub const STRAIN: f64 = -0.1;
pub const DEPTH: f64 = 0.1;
/// The contact penalty per unit area (N/mm³) and the gap and slip tolerance (mm).
pub const PENALTY: f64 = 10.0;
pub const TOLERANCE: f64 = 1e-7;

/// A flat film `length` × `width` × THICKNESS of `nx` × `ny` tri cells in the plane z = 0,
/// unsupported, lit with ε∥ = `strength` STRAIN along the director at `director_deg` from x
/// and ε⊥ = −½ε∥ across it (`perpendicular`: the in-plane part of a volume-preserving
/// contraction) or 0.
pub fn film(
    (length, width): (f64, f64),
    (nx, ny): (usize, usize),
    strength: f64,
    director_deg: f64,
    perpendicular: bool,
) -> ShellModel {
    let mesh = Mesh::rectangle(length, width, nx, ny, CellKind::Tri);
    let parallel = strength * STRAIN;
    ShellModel::new(
        mesh,
        THICKNESS,
        Material {
            young: YOUNG,
            poisson: POISSON,
        },
        Actuation {
            strain_parallel: parallel,
            strain_perpendicular: if perpendicular { -0.5 * parallel } else { 0.0 },
            profile: PenetrationProfile::Exponential {
                penetration_depth: DEPTH * THICKNESS,
            },
        },
        director_deg,
        &[],
        &[],
    )
    .unwrap()
}

/// Newton solves (Uzawa iterations) allowed per step: a film landing flat changes the status
/// of most of its nodes within a step, and such steps take up to about 35.
pub const MAX_UPDATES: usize = 100;

/// The floor z = −THICKNESS/2 met by the lower face, with the friction `friction`, PENALTY,
/// TOLERANCE and MAX_UPDATES.
pub fn floor(friction: Friction) -> RigidContact {
    let mut settings = ContactSettings::new(PENALTY, TOLERANCE);
    settings.offset = 0.5 * THICKNESS;
    settings.max_updates = MAX_UPDATES;
    RigidContact {
        plane: RigidPlane::new(Vector3::new(0.0, 0.0, -0.5 * THICKNESS), Vector3::z()).unwrap(),
        friction,
        settings,
    }
}

/// Dynamics of `model` fully lit under `schedule` on `contact` under gravity, density DENSITY,
/// ρ∞ = 0.8, stiffness-proportional Rayleigh damping β_R = `damping` (s), steps from `step`
/// (cut down to 2⁻¹⁰ of it when Newton or the contact iterations fail) growing up to
/// `max_step`.
pub fn on_floor<'m>(
    model: &'m ShellModel,
    contact: &RigidContact,
    schedule: Box<dyn LoadSchedule>,
    damping: f64,
    (step, max_step): (f64, f64),
) -> Dynamics<'m> {
    let mut settings = DynamicsSettings::new(DENSITY, step);
    settings.gravity = Vector3::new(0.0, 0.0, -G);
    settings.damping = Rayleigh {
        mass: 0.0,
        stiffness: damping,
    };
    settings.steps = StepControl {
        max: max_step,
        ..StepControl::new(step)
    };
    let illumination = vec![1.0; model.n_cells()];
    Dynamics::with_contact(model, &illumination, schedule, settings, contact).unwrap()
}

/// The centre of mass of the motion's state.
pub fn centre_of_mass(d: &Dynamics) -> Vector3<f64> {
    let m = &d.inertia().mass;
    let total: f64 = m.iter().sum();
    d.motion()
        .state
        .positions
        .iter()
        .zip(m)
        .map(|(x, m)| x * *m)
        .sum::<Vector3<f64>>()
        / total
}

/// β_R of the crawling film: 10 % of critical damping, ζ = β_R ω/2, on its first free-free
/// bending mode as a beam, ω₁ = 4.730² √(E h²/(12ρ))/L² = 255 rad/s for L = 20 mm (s).
pub const DAMPING: f64 = 0.2 / 255.0;

/// The light cycle of the crawling film (s) and its size: the film `length` × `width` mm on
/// `cells` cells, its feet the nodes within `foot` mm of either end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrawlCycle {
    pub loading: f64,
    pub hold: f64,
    pub unloading: f64,
    pub period: f64,
    pub length: f64,
    pub width: f64,
    pub cells: (usize, usize),
    pub foot: f64,
    /// β_R (s) of stiffness-proportional Rayleigh damping.
    pub damping: f64,
}

impl Default for CrawlCycle {
    /// Loading 80 ms, hold 10 ms, unloading 10 ms (8× faster than the loading), period
    /// 140 ms; the film 20 × 2 mm on 20 × 2 cells, feet 1 mm long.
    fn default() -> Self {
        CrawlCycle {
            loading: 0.08,
            hold: 0.01,
            unloading: 0.01,
            period: 0.14,
            length: 20.0,
            width: 2.0,
            cells: (20, 2),
            foot: 1.0,
            damping: DAMPING,
        }
    }
}

/// What the crawling film did over its cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct Crawl {
    /// x of the centre of mass at the start and at the end of each cycle.
    pub positions: Vec<f64>,
    /// The frictional work since the start (N mm).
    pub frictional_work: f64,
    /// The slip distance summed over the nodes of the tip and of the tail (mm).
    pub slip: (f64, f64),
    /// The smallest gap of any node over the run (mm).
    pub min_gap: f64,
    pub steps: usize,
    pub iterations: usize,
}

/// The crawling film lit with ε∥ = `strength` STRAIN across it (director at 90°, ε⊥ = −½ε∥
/// along it, so that the lit face expands along the film and it arches away from the light),
/// its tip (x = length) and tail (x = 0) feet with the friction coefficients `mu` =
/// (tip, tail), the rest with the tail's, under `cycles` cycles of `cycle`.
pub fn crawl(strength: f64, mu: (f64, f64), cycle: &CrawlCycle, cycles: usize) -> Crawl {
    let mut model = film(
        (cycle.length, cycle.width),
        cycle.cells,
        strength,
        90.0,
        true,
    );
    let mesh = &mut model.mesh;
    let feet = |near: f64| -> Vec<usize> {
        (0..mesh.n_nodes())
            .filter(|&a| (mesh.nodes[a][0] - near).abs() <= cycle.foot + 1e-9)
            .collect()
    };
    let (tip, tail) = (feet(cycle.length), feet(0.0));
    mesh.node_sets.insert("tip".into(), tip.clone());
    mesh.node_sets.insert("tail".into(), tail.clone());
    let friction = Friction::uniform(mu.1).with_set("tip", mu.0);
    let schedule = RampHoldRamp::new(cycle.loading, cycle.hold, cycle.unloading, cycle.period)
        .expect("a valid light cycle");
    let step = cycle.unloading / 20.0;
    let mut dynamics = on_floor(
        &model,
        &floor(friction),
        Box::new(schedule),
        cycle.damping,
        (step, step),
    );
    let mut positions = vec![centre_of_mass(&dynamics).x];
    let (mut steps, mut iterations, mut min_gap) = (0, 0, f64::INFINITY);
    for k in 1..=cycles {
        dynamics
            .advance_to(k as f64 * cycle.period, &mut |r| {
                steps += 1;
                iterations += r.iterations;
                min_gap = min_gap.min(r.min_gap);
            })
            .expect("the crawling film's steps converge");
        positions.push(centre_of_mass(&dynamics).x);
    }
    let c = dynamics.motion().contact.as_ref().expect("contact");
    let slip = |nodes: &[usize]| nodes.iter().map(|&a| c.slip_distance[a]).sum::<f64>();
    Crawl {
        positions,
        frictional_work: c.frictional_work,
        slip: (slip(&tip), slip(&tail)),
        min_gap,
        steps,
        iterations,
    }
}

/// The velocity of the centre of mass of the motion.
pub fn centre_of_mass_velocity(d: &Dynamics) -> Vector3<f64> {
    let m = &d.inertia().mass;
    let total: f64 = m.iter().sum();
    d.motion()
        .velocity
        .chunks(6)
        .zip(m)
        .map(|(v, m)| Vector3::new(v[0], v[1], v[2]) * *m)
        .sum::<Vector3<f64>>()
        / total
}

/// What one run of the jumping strip did.
#[derive(Debug, Clone, PartialEq)]
pub struct Jump {
    /// The end of the first step after which every node was off the floor (its gap above
    /// TOLERANCE), if any.
    pub lifted_at: Option<f64>,
    /// The largest over the steps of the smallest gap of any node (mm): the jump height of the
    /// lowest point; at most TOLERANCE if some node stayed on the floor throughout.
    pub clearance: f64,
    /// The smallest gap of any node over the run (mm).
    pub min_gap: f64,
    /// The largest rise of the centre of mass (mm), the curl's own included.
    pub rise: f64,
    /// The time the run ended (s).
    pub end: f64,
    /// The integrator's error, if the run stopped on one.
    pub failed: Option<String>,
    pub steps: usize,
    pub iterations: usize,
}

/// The jumping strip: a strip `length` × 2 mm of `cells`, μ = 0.5, lit over its whole top face
/// (ε∥ = STRAIN along it) with the light ramped up over `loading` (s) and then held, followed
/// until `loading` + `after` (s) or until a node touches the floor again after a lift-off while
/// the centre of mass falls (the landing). The steps start at a 40th of the loading time and
/// grow up to a 25th of the first free-free bending period of the strip as a beam,
/// ω₁ = 4.730² √(E h²/(12ρ))/L².
pub fn jump(length: f64, cells: (usize, usize), loading: f64, after: f64) -> Jump {
    let model = film((length, 2.0), cells, 1.0, 0.0, false);
    let schedule =
        RampHoldRamp::new(loading, after, 0.0, loading + after).expect("a valid light schedule");
    let omega = 4.730f64.powi(2) * (YOUNG * THICKNESS * THICKNESS / (12.0 * DENSITY)).sqrt()
        / (length * length);
    let max_step = 2.0 * std::f64::consts::PI / omega / 25.0;
    let step = (loading / 40.0).min(max_step);
    let mut dynamics = on_floor(
        &model,
        &floor(Friction::uniform(0.5)),
        Box::new(schedule),
        0.0,
        (step, max_step),
    );
    let z0 = centre_of_mass(&dynamics).z;
    let mut j = Jump {
        lifted_at: None,
        clearance: f64::NEG_INFINITY,
        min_gap: f64::INFINITY,
        rise: 0.0,
        end: 0.0,
        failed: None,
        steps: 0,
        iterations: 0,
    };
    let end = loading + after;
    while dynamics.motion().time < end - 1e-12 {
        let target = (dynamics.motion().time + max_step).min(end);
        let result = dynamics.advance_to(target, &mut |r| {
            j.steps += 1;
            j.iterations += r.iterations;
            j.clearance = j.clearance.max(r.min_gap);
            j.min_gap = j.min_gap.min(r.min_gap);
            if r.min_gap > TOLERANCE && j.lifted_at.is_none() {
                j.lifted_at = Some(r.time);
            }
        });
        if let Err(e) = result {
            j.failed = Some(e.to_string());
            break;
        }
        j.rise = j.rise.max(centre_of_mass(&dynamics).z - z0);
        let touching = dynamics
            .motion()
            .contact
            .as_ref()
            .expect("contact")
            .min_gap()
            <= TOLERANCE;
        if j.lifted_at.is_some() && touching && centre_of_mass_velocity(&dynamics).z < 0.0 {
            break;
        }
    }
    j.end = dynamics.motion().time;
    j
}
