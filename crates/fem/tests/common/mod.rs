//! Test models shared by the integration tests of `lce-fem`.

// each test file is its own crate and uses a part of these
#![allow(dead_code)]

use lce_fem::mesh::{CellKind, Mesh};
use lce_fem::model::{ShellModel, ShellState, Support, SupportKind};
use lce_fem::section::{Actuation, Material, PenetrationProfile};

/// A strip `length` × `width` of triangles (`nx` × `ny` cells), clamped at x = 0: thickness 1,
/// E = 1, ν = 0.3, exponential light profile with penetration depth 0.1, spontaneous strains
/// (`strain_parallel`, `strain_perpendicular`) about a director at `director_deg` from x.
pub fn clamped_strip(
    (length, width): (f64, f64),
    (nx, ny): (usize, usize),
    (strain_parallel, strain_perpendicular): (f64, f64),
    director_deg: f64,
) -> ShellModel {
    let mesh = Mesh::rectangle(length, width, nx, ny, CellKind::Tri);
    let clamp = Support {
        nodes: mesh.node_sets["x_min"].clone(),
        kind: SupportKind::Clamped,
    };
    shell(
        mesh,
        (strain_parallel, strain_perpendicular),
        director_deg,
        &[clamp],
    )
}

/// The shell of `clamped_strip` on any mesh and supports: thickness 1, E = 1, ν = 0.3,
/// exponential light profile with penetration depth 0.1.
pub fn shell(
    mesh: Mesh,
    (strain_parallel, strain_perpendicular): (f64, f64),
    director_deg: f64,
    supports: &[Support],
) -> ShellModel {
    ShellModel::new(
        mesh,
        1.0,
        Material {
            young: 1.0,
            poisson: 0.3,
        },
        Actuation {
            strain_parallel,
            strain_perpendicular,
            profile: PenetrationProfile::Exponential {
                penetration_depth: 0.1,
            },
        },
        director_deg,
        supports,
        &[],
    )
    .unwrap()
}

/// The largest distance between corresponding nodes of two states.
pub fn max_distance(a: &ShellState, b: &ShellState) -> f64 {
    a.positions
        .iter()
        .zip(&b.positions)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}
