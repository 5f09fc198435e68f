//! The light of a dynamic run (docs/theory.md §14, "Light from a direction" and "Kinetics of
//! the strain"): the exposure max(0, −n·l) of a tilted plate, self-shadowing of a folded sheet
//! and of a closed band counted against their geometry, the lit sector of a rotated band, and
//! the first-order response of the strain.

use std::f64::consts::PI;
use std::sync::Arc;

use lce_fem::dynamics::shadow::{cell_geometry, visible_cells};
use lce_fem::dynamics::{
    DirectionalLight, Dynamics, DynamicsSettings, FixedLight, LightField, LightRegion,
    LoadSchedule, RampHoldRamp, RegionSchedules, StepControl,
};
use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState};
use lce_fem::section::{Actuation, Material, PenetrationProfile};
use nalgebra::{Rotation3, Vector3};

/// A model on `mesh`, unsupported, E = 1, Poisson ratio `poisson`, thickness `thickness`,
/// the light's strain ε∥ = `strain` along x with a uniform profile (no bending).
fn model(mesh: Mesh, thickness: f64, poisson: f64, strain: f64) -> ShellModel {
    ShellModel::new(
        mesh,
        thickness,
        Material {
            young: 1.0,
            poisson,
        },
        Actuation {
            strain_parallel: strain,
            strain_perpendicular: 0.0,
            profile: PenetrationProfile::Uniform,
        },
        0.0,
        &[],
        &[],
    )
    .unwrap()
}

fn state_at(model: &ShellModel, place: impl Fn(Vector3<f64>) -> Vector3<f64>) -> ShellState {
    let mut state = ShellState::reference(&model.mesh);
    for x in &mut state.positions {
        *x = place(*x);
    }
    state
}

fn levels(light: &dyn LightField, time: f64, model: &ShellModel, state: &ShellState) -> Vec<f64> {
    let mut out = vec![f64::NAN; model.n_cells()];
    light.levels(time, model, state, &mut out);
    out
}

#[test]
fn a_tilted_plate_has_the_cosine_exposure() {
    let plate = model(
        Mesh::rectangle(3.0, 2.0, 6, 4, CellKind::Quad),
        0.1,
        0.3,
        0.0,
    );
    // light from above, along −z (not normalised on input), intensity 0.5 + t
    let light =
        DirectionalLight::new(Vector3::new(0.0, 0.0, -2.0), Box::new(|t: f64| 0.5 + t)).unwrap();
    for degrees in [0.0_f64, 20.0, 55.0, 89.0, 91.0, 150.0] {
        let theta = degrees.to_radians();
        let tilt = Rotation3::from_axis_angle(&Vector3::y_axis(), theta);
        let state = state_at(&plate, |x| tilt * x + Vector3::new(1.0, -2.0, 0.5));
        let got = levels(&light, 0.25, &plate, &state);
        let expected = 0.75 * theta.cos().max(0.0);
        for l in &got {
            assert!(
                (l - expected).abs() <= 4.0 * f64::EPSILON,
                "tilt {degrees}°: level {l}, expected {expected}"
            );
        }
    }
    // the same light on a region only: the other cells are dark
    let region = DirectionalLight::on_regions(
        Vector3::new(0.0, 0.0, -1.0),
        vec![LightRegion {
            cells: vec![0, 5],
            intensity: Box::new(|_: f64| 1.0),
        }],
    )
    .unwrap();
    let flat = ShellState::reference(&plate.mesh);
    let got = levels(&region, 0.0, &plate, &flat);
    for (c, l) in got.iter().enumerate() {
        assert_eq!(*l, if c == 0 || c == 5 { 1.0 } else { 0.0 });
    }
    assert!(DirectionalLight::new(Vector3::zeros(), Box::new(|_: f64| 1.0)).is_err());
}

/// A strip of 14 × 2 unit quad cells folded into a hairpin: 6 cells on the floor (z = 0), 4
/// around a half circle of radius 4/π, 4 back on top at z = 8/π over x ∈ [2, 6].
#[test]
fn a_folded_sheet_shadows_the_layer_under_its_fold() {
    let (bottom, arc, top) = (6.0, 4.0, 4.0);
    let sheet = model(
        Mesh::rectangle(bottom + arc + top, 2.0, 14, 2, CellKind::Quad),
        0.1,
        0.3,
        0.0,
    );
    let r = arc / PI;
    let fold = |p: Vector3<f64>| {
        if p.x <= bottom {
            p
        } else if p.x < bottom + arc {
            let phi = -0.5 * PI + PI * (p.x - bottom) / arc;
            Vector3::new(bottom + r * phi.cos(), p.y, r + r * phi.sin())
        } else {
            Vector3::new(bottom - (p.x - bottom - arc), p.y, 2.0 * r)
        }
    };
    let state = state_at(&sheet, fold);
    let down = Vector3::new(0.0, 0.0, -1.0);
    let visible = visible_cells(&sheet.mesh, &state.positions, &down);
    let reference = sheet.mesh.cell_centroids();
    let mut shadowed = 0;
    for (c, seen) in visible.iter().enumerate() {
        let s = reference[c][0];
        // under the top layer, or on the lower half of the fold (seen from its upper half)
        let expected_dark =
            (s > bottom - top && s < bottom) || (s > bottom && s < bottom + 0.5 * arc);
        assert_eq!(!seen, expected_dark, "cell {c} at s = {s}");
        shadowed += usize::from(!seen);
    }
    assert_eq!(shadowed, 2 * (4 + 2));
    // the levels: the floor's lit face (+z) is lit where nothing covers it; the fold's lower
    // half faces the light but is shadowed; the top layer (turned over) faces away
    let light = DirectionalLight::new(down, Box::new(|_: f64| 1.0)).unwrap();
    let got = levels(&light, 0.0, &sheet, &state);
    for (c, l) in got.iter().enumerate() {
        let expected = if reference[c][0] < bottom - top {
            1.0
        } else {
            0.0
        };
        assert!((l - expected).abs() < 1e-15, "cell {c}: {l} ≠ {expected}");
    }
}

/// The reference angle of each cell's centroid about the band's axis z.
fn reference_angles(mesh: &Mesh) -> Vec<f64> {
    mesh.cell_centroids()
        .iter()
        .map(|c| c[1].atan2(c[0]))
        .collect()
}

#[test]
fn a_closed_band_lit_from_one_side_shadows_its_far_side() {
    // 24 cells around (centroids at 7.5° + 15° k, none edge-on to the light), 4 along
    let band = model(
        Mesh::cylinder(1.0, 2.0, 360.0, 4, 24, CellKind::Quad).unwrap(),
        0.05,
        0.3,
        0.0,
    );
    let state = ShellState::reference(&band.mesh);
    let from_plus_x = Vector3::new(-1.0, 0.0, 0.0);
    let visible = visible_cells(&band.mesh, &state.positions, &from_plus_x);
    let (centroids, _) = cell_geometry(&band.mesh, &state.positions);
    let mut dark = 0;
    for (c, seen) in visible.iter().enumerate() {
        assert_eq!(
            *seen,
            centroids[c].x > 0.0,
            "cell {c} at {:?}",
            centroids[c]
        );
        dark += usize::from(!seen);
    }
    assert_eq!(dark, 12 * 4);
}

#[test]
fn a_rotated_band_has_its_lit_sector_rotated() {
    // 36 cells around (10°, centroids at 5° + 10° k), 3 along; turned about its axis by 37°
    // (so that no cell is edge-on) and moved
    let band = model(
        Mesh::cylinder(1.0, 1.5, 360.0, 3, 36, CellKind::Quad).unwrap(),
        0.05,
        0.3,
        0.0,
    );
    let light =
        DirectionalLight::new(Vector3::new(-1.0, 0.0, 0.0), Box::new(|_: f64| 0.8)).unwrap();
    let angles = reference_angles(&band.mesh);
    for degrees in [0.0_f64, 37.0, -123.0] {
        let phi = degrees.to_radians();
        let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), phi);
        let state = state_at(&band, |x| turn * x + Vector3::new(0.3, -0.2, 0.5));
        let got = levels(&light, 0.0, &band, &state);
        let mut lit = 0;
        for (c, l) in got.iter().enumerate() {
            // the cell at reference angle θ faces θ + φ: lit iff cos(θ + φ) > 0, at
            // 0.8 cos(θ + φ) (its chord's normal is at its centre's angle)
            let facing = (angles[c] + phi).cos();
            let expected = 0.8 * facing.max(0.0);
            assert!(
                (l - expected).abs() < 1e-14,
                "turned {degrees}°: cell {c} at {:.1}°: {l} ≠ {expected}",
                angles[c].to_degrees()
            );
            lit += usize::from(*l > 0.0);
        }
        assert_eq!(lit, 18 * 3, "half the band is lit");
    }
}

/// A free strip 20 × 2 × 0.2 of 10 × 1 cells, ν = 0, ρ = 1, E = 1, the light's strain
/// ε∥ = 0.01 along x through the thickness (pure stretching).
fn free_strip() -> ShellModel {
    model(
        Mesh::rectangle(20.0, 2.0, 10, 1, CellKind::Tri),
        0.2,
        0.0,
        0.01,
    )
}

#[test]
fn without_kinetics_the_light_seam_is_the_fixed_pattern() {
    let strip = free_strip();
    let illumination: Vec<f64> = (0..strip.n_cells()).map(|c| c as f64 / 20.0).collect();
    let schedule = |t: f64| (t / 3.0).min(1.0);
    let settings = DynamicsSettings::new(1.0, 0.5);
    let mut fixed = Dynamics::new(&strip, &illumination, Box::new(schedule), settings).unwrap();
    let light = FixedLight {
        illumination: illumination.clone(),
        schedule: Arc::new(schedule),
    };
    let mut seam = Dynamics::with_light(
        &strip,
        Box::new(light),
        0.0,
        Box::new(schedule),
        settings,
        None,
    )
    .unwrap();
    fixed.advance_to(6.0, &mut |_| {}).unwrap();
    seam.advance_to(6.0, &mut |_| {}).unwrap();
    let (a, b) = (fixed.motion(), seam.motion());
    assert_eq!(a.state, b.state);
    assert_eq!(a.velocity, b.velocity);
    assert_eq!(a.energies, b.energies);
    assert_eq!(a.levels, b.levels);
    assert!(a.levels.iter().zip(&illumination).all(|(s, i)| *s == *i));
}

#[test]
fn the_strain_relaxes_exactly_under_a_step_and_a_ramp_of_light() {
    let strip = free_strip();
    let n = strip.n_cells();
    let tau = 2.0;
    let ramp = 3.0;
    for name in ["step", "ramp"] {
        let schedule: Arc<dyn LoadSchedule> = match name {
            "step" => Arc::new(|_: f64| 1.0),
            _ => Arc::new(move |t: f64| (t / ramp).min(1.0)),
        };
        let light = FixedLight {
            illumination: vec![1.0; n],
            schedule,
        };
        let mut settings = DynamicsSettings::new(1.0, 0.25);
        settings.steps = StepControl::fixed(0.25);
        let mut d = Dynamics::with_light(
            &strip,
            Box::new(light),
            tau,
            Box::new(|_: f64| 0.0),
            settings,
            None,
        )
        .unwrap();
        assert!(d.motion().levels.iter().all(|s| *s == 0.0));
        let mut worst: f64 = 0.0;
        for _ in 0..24 {
            d.step(0.25).unwrap().expect("converged step");
            let t = d.motion().time;
            // τ s' = I − s, s(0) = 0: 1 − e^{−t/τ} under the step; under the ramp I = t/T up
            // to T, (t − τ(1 − e^{−t/τ}))/T, and after it the decay toward 1 from s(T)
            let exact = match name {
                "step" => -(-t / tau).exp_m1(),
                _ if t <= ramp => (t + tau * (-t / tau).exp_m1()) / ramp,
                _ => {
                    let at_ramp = (ramp + tau * (-ramp / tau).exp_m1()) / ramp;
                    1.0 + (at_ramp - 1.0) * (-(t - ramp) / tau).exp()
                }
            };
            for s in &d.motion().levels {
                worst = worst.max((s - exact).abs());
            }
        }
        println!("{name}: largest |s − s_exact| over 24 steps {worst:.1e}");
        assert!(worst < 1e-14, "{name}: {worst}");
    }
}

/// The elongation (x̄_tip − x̄_root)/L − 1 of the free strip (x̄ the mean x of an end's nodes) at each step of a run
/// under a step of light with response time `tau`, steps of `h` up to `end`.
fn elongation_history(strip: &ShellModel, tau: f64, h: f64, end: f64) -> Vec<(f64, f64)> {
    let light = FixedLight {
        illumination: vec![1.0; strip.n_cells()],
        schedule: Arc::new(|_: f64| 1.0),
    };
    let mut settings = DynamicsSettings::new(1.0, h);
    settings.steps = StepControl::fixed(h);
    settings.newton.tolerance = 1e-12;
    let mut d = Dynamics::with_light(
        strip,
        Box::new(light),
        tau,
        Box::new(|_: f64| 0.0),
        settings,
        None,
    )
    .unwrap();
    let mean_x = |state: &ShellState, set: &str| {
        let nodes = &strip.mesh.node_sets[set];
        nodes.iter().map(|&n| state.positions[n].x).sum::<f64>() / nodes.len() as f64
    };
    let mut history = Vec::new();
    let steps = (end / h).round() as usize;
    for _ in 0..steps {
        d.step(h).unwrap().expect("converged step");
        let m = d.motion();
        let x = mean_x(&m.state, "x_max") - mean_x(&m.state, "x_min");
        history.push((m.time, x / 20.0 - 1.0));
    }
    history
}

/// The elongation of a free elastic bar (length L, wave speed c) under a uniform eigenstrain
/// ε0 (1 − e^{−t/τ}) from rest: e = ε0 s(t) + Σ_{k odd} 8/(k²π²) q_k(t), the odd axial modes
/// ω_k = kπc/L driven by −ε*'' from the velocity −ε*'(0⁺) x, q_k = ε0/(1 + ω_k²τ²)
/// (e^{−t/τ} − cos ω_k t − ω_k τ sin ω_k t).
fn bar_elongation(strain: f64, tau: f64, omega_1: f64, t: f64) -> f64 {
    let mut e = -strain * (-t / tau).exp_m1();
    for k in (1..400).step_by(2) {
        let k = k as f64;
        let w = k * omega_1;
        let q = strain / (1.0 + w * w * tau * tau)
            * ((-t / tau).exp() - (w * t).cos() - w * tau * (w * t).sin());
        e += 8.0 / (k * k * PI * PI) * q;
    }
    e
}

#[test]
fn a_free_strip_stretches_as_the_strain_relaxes() {
    let strip = free_strip();
    let strain = 0.01;
    // c = √(E/ρ) = 1, first axial mode ω₁ = π c / L; τ ω₁ = 10; steps ω₁ h = 0.2, 0.1, 0.05
    let omega_1 = PI / 20.0;
    let tau = 10.0 / omega_1;
    let end = tau;
    let runs: Vec<Vec<(f64, f64)>> = [0.04, 0.02, 0.01]
        .iter()
        .map(|wh| elongation_history(&strip, tau, wh / omega_1, end))
        .collect();
    // against the bar: the mean stretch follows ε0 (1 − e^{−t/τ}); the ringing of the axial
    // modes, of amplitude ≈ (8/π²) ε0/(τ ω₁), is the dynamics', and the discrete strip's
    // differs from the bar's by its modes' dispersion and the scheme's phase error
    let finest = runs.last().unwrap();
    let mut deviation: f64 = 0.0;
    let mut from_exponential: f64 = 0.0;
    for &(t, e) in finest {
        deviation = deviation.max((e - bar_elongation(strain, tau, omega_1, t)).abs());
        from_exponential = from_exponential.max((e + strain * (-t / tau).exp_m1()).abs());
    }
    let ringing = 8.0 / (PI * PI) * strain / (tau * omega_1);
    // the order in the step: the largest differences of the elongation, over the times of the
    // coarsest run, between runs of h and h/2 and of h/2 and h/4
    let at_coarse = |run: &[(f64, f64)], every: usize| -> Vec<(f64, f64)> {
        run.iter().skip(every - 1).step_by(every).copied().collect()
    };
    let difference = |a: &[(f64, f64)], b: &[(f64, f64)]| {
        a.iter()
            .zip(b)
            .map(|((ta, ea), (tb, eb))| {
                assert!((ta - tb).abs() < 1e-9 * ta);
                (ea - eb).abs()
            })
            .fold(0.0, f64::max)
    };
    let (coarse, middle, fine) = (&runs[0], at_coarse(&runs[1], 2), at_coarse(&runs[2], 4));
    let ratio = difference(coarse, &middle) / difference(&middle, &fine);
    println!(
        "ω₁h = 0.01: |e − bar| ≤ {deviation:.2e}, |e − ε0(1 − e^(−t/τ))| ≤ {from_exponential:.2e} \
         (ringing amplitude {ringing:.2e}); difference ratio {ratio:.3} (order {:.2})",
        ratio.log2()
    );
    assert!(from_exponential < 1.2 * ringing, "{from_exponential}");
    assert!(deviation < 0.2 * ringing, "{deviation}");
    assert!(ratio.log2() > 1.8 && ratio.log2() < 2.3, "{ratio}");
}

/// Whether the ray from `origin` toward the light (along −l) meets the triangle (a, b, c)
/// beyond `tolerance`: Möller–Trumbore, by every triangle, for comparison with the grid.
fn ray_meets(
    origin: &Vector3<f64>,
    l: &Vector3<f64>,
    [a, b, c]: [Vector3<f64>; 3],
    tolerance: f64,
) -> bool {
    let d = -l;
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(&e2);
    let det = e1.dot(&p);
    if det.abs() < 1e-14 {
        return false;
    }
    let s = origin - a;
    let u = s.dot(&p) / det;
    let q = s.cross(&e1);
    let v = d.dot(&q) / det;
    let t = e2.dot(&q) / det;
    u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > tolerance
}

#[test]
fn the_shadow_grid_agrees_with_testing_every_triangle() {
    // a wavy sheet of 24 × 16 cells that overlaps itself when seen along oblique directions
    let sheet = model(
        Mesh::rectangle(12.0, 8.0, 24, 16, CellKind::Tri),
        0.1,
        0.3,
        0.0,
    );
    let state = state_at(&sheet, |x| {
        Vector3::new(
            x.x + 0.6 * (0.9 * x.y).sin(),
            x.y,
            1.5 * (0.8 * x.x).sin() * (0.5 * x.y).cos(),
        )
    });
    let (centroids, _) = cell_geometry(&sheet.mesh, &state.positions);
    for l in [
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::new(0.8, 0.1, -0.3),
        Vector3::new(-0.5, 0.7, -0.2),
        Vector3::new(1.0, 0.0, 0.05),
    ] {
        let l = l.normalize();
        let grid = visible_cells(&sheet.mesh, &state.positions, &l);
        let mut dark = 0;
        for (c, x) in centroids.iter().enumerate() {
            let blocked = sheet
                .mesh
                .triangles
                .iter()
                .zip(&sheet.mesh.triangle_cell)
                .filter(|(_, owner)| **owner != c)
                .any(|(t, _)| ray_meets(x, &l, t.map(|n| state.positions[n]), 1e-9 * 13.0));
            assert_eq!(grid[c], !blocked, "light {l:?}, cell {c} at {x:?}");
            dark += usize::from(blocked);
        }
        println!("light {l:?}: {dark} of {} cells shadowed", centroids.len());
        // a graph over the plane casts no shadow on itself from straight above
        assert_eq!(dark > 0, l.z > -1.0, "{l:?}");
    }
}

#[test]
fn a_step_lights_the_cells_as_they_were_at_its_start() {
    // a clamped strip bending under light from above: the light of each step's end is the
    // directional light at t_{n+1} on the configuration at t_n
    // 4 × 1 × 0.2, E = 10⁴, ρ = 1: first bending period about 5; the light ramps up over 5
    let mesh = Mesh::rectangle(4.0, 1.0, 8, 1, CellKind::Tri);
    let clamp = lce_fem::model::Support {
        nodes: mesh.node_sets["x_min"].clone(),
        kind: lce_fem::model::SupportKind::Clamped,
    };
    let strip = ShellModel::new(
        mesh,
        0.2,
        Material {
            young: 1e4,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel: -0.02,
            strain_perpendicular: 0.0,
            profile: PenetrationProfile::Exponential {
                penetration_depth: 0.05,
            },
        },
        0.0,
        &[clamp],
        &[],
    )
    .unwrap();
    let direction = Vector3::new(0.3, 0.0, -1.0);
    let intensity = |t: f64| (t / 5.0).min(1.0);
    let probe = DirectionalLight::new(direction, Box::new(intensity)).unwrap();
    let light = DirectionalLight::new(direction, Box::new(intensity)).unwrap();
    let mut settings = DynamicsSettings::new(1.0, 0.1);
    settings.steps = StepControl::fixed(0.1);
    settings.damping.mass = 0.5;
    let mut d = Dynamics::with_light(
        &strip,
        Box::new(light),
        0.0,
        Box::new(|_: f64| 0.0),
        settings,
        None,
    )
    .unwrap();
    let mut tilted = false;
    for _ in 0..60 {
        let before = d.motion().state.clone();
        d.step(0.1).unwrap().expect("converged step");
        let m = d.motion();
        assert_eq!(m.light, levels(&probe, m.time, &strip, &before));
        assert_eq!(m.levels, m.light);
        let now = levels(&probe, m.time, &strip, &m.state);
        tilted |= now != m.light;
    }
    // the strip bent, so the light on its end configuration differs from the one it had
    let tip =
        d.motion().state.positions[strip.mesh.nearest_node([4.0, 0.0, 0.0], None).unwrap().node];
    println!("tip at {tip:?}");
    assert!(tilted && tip.z > 0.1, "{tip:?}");
}

/// Schedules per region: each cell is at its pattern level times its region's ramp-hold-ramp
/// factor, computed by hand at times on the ramps, the hold and the rest (1e-15); a region
/// index past the schedules or a pattern of the wrong length is refused.
#[test]
fn each_region_follows_its_own_schedule() {
    let plate = model(
        Mesh::rectangle(2.0, 1.0, 2, 1, CellKind::Quad),
        0.1,
        0.3,
        0.0,
    );
    let state = ShellState::reference(&plate.mesh);
    // region 0: up over 2, hold 1, down over 1, period 5; region 1: up over 0.5, period 1
    let slow = RampHoldRamp::new(2.0, 1.0, 1.0, 5.0).unwrap();
    let fast = RampHoldRamp::new(0.5, 0.0, 0.5, 1.0).unwrap();
    let light = RegionSchedules {
        illumination: vec![0.8, 0.5],
        region: vec![0, 1],
        schedules: vec![Arc::new(slow), Arc::new(fast)],
    };
    light.check(&plate).unwrap();
    let by_hand = [
        (0.5, [0.8 * 0.25, 0.5 * 1.0]),
        (1.25, [0.8 * 0.625, 0.5 * 0.5]),
        (2.5, [0.8, 0.5 * 1.0]),
        (3.75, [0.8 * 0.25, 0.5 * 0.5]),
        (4.5, [0.0, 0.5 * 1.0]),
        (5.5, [0.8 * 0.25, 0.5 * 1.0]),
    ];
    for (t, expected) in by_hand {
        let got = levels(&light, t, &plate, &state);
        for (g, e) in got.iter().zip(expected) {
            assert!(
                (g - e).abs() < 1e-15,
                "t = {t}: {got:?} against {expected:?}"
            );
        }
    }
    let past = RegionSchedules {
        illumination: vec![1.0, 1.0],
        region: vec![0, 2],
        schedules: vec![Arc::new(slow), Arc::new(fast)],
    };
    assert!(past.check(&plate).is_err());
    let short = RegionSchedules {
        illumination: vec![1.0],
        region: vec![0, 1],
        schedules: vec![Arc::new(slow), Arc::new(fast)],
    };
    assert!(short.check(&plate).is_err());
}
