//! How a shell's cells are laid flat for the pattern pictures and masks
//! (docs/design-files.md, "Output (`render`)"): the reference x–y plane for the flat shells,
//! the cylinder unrolled, the hemisphere in its azimuthal equidistant map, and any other
//! shell seen along its mean normal, or unrolled if it is a closed band (`band`). Each view looks at the shell from the side its normals
//! point to (the lit face), so that a flat shell in z = 0 with normals along +z gives the
//! x–y plane itself.

mod band;

pub use band::{closed_band, Band};

use lce_fem::mesh::Mesh;

use crate::chart::bounding_box;
use crate::pattern::plan_polygons;

/// How a shell's cells are laid flat for the pattern pictures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlanView {
    /// The reference x–y plane: each node's (x, y).
    Plan,
    /// A cylinder of radius R about the z axis unrolled: a node at angle θ ∈ [0, 2π) from
    /// the x axis and height z is drawn at (R θ, z), arc length against height, true to
    /// scale. A cell across the seam of a closed band is drawn whole at the end near 2πR.
    UnrolledCylinder { radius: f64 },
    /// A sphere of radius R about the origin with its pole on +z in the azimuthal
    /// equidistant map: a node at colatitude ψ and longitude φ is drawn at
    /// R ψ (cos φ, sin φ), the meridians true to scale, seen from above the pole.
    Azimuthal { radius: f64 },
    /// The projection on the plane normal to the cells' area-weighted mean normal n, with
    /// the in-plane axes e1 = the global x (or y, if x is along n) projected on the plane
    /// and e2 = n × e1; a closed band ([`closed_band`]) is unrolled about its fitted axis as
    /// `UnrolledCylinder` is, and another shell whose normals cancel is projected along +z.
    MeanNormal,
}

/// The cells of `mesh` as polygons in the view `view`, and their bounding box
/// [x0, y0, x1, y1].
pub fn view_polygons(mesh: &Mesh, view: PlanView) -> (Vec<Vec<[f64; 2]>>, [f64; 4]) {
    let polygons: Vec<Vec<[f64; 2]>> = match view {
        PlanView::Plan => return plan_polygons(mesh),
        PlanView::UnrolledCylinder { radius } => {
            unrolled(mesh, radius, |p| (angle_from_x(p[1], p[0]), p[2]))
        }
        PlanView::Azimuthal { radius } => cells_mapped(mesh, |p| {
            let psi = p[0].hypot(p[1]).atan2(p[2]);
            let phi = p[1].atan2(p[0]);
            [radius * psi * phi.cos(), radius * psi * phi.sin()]
        }),
        PlanView::MeanNormal => match (closed_band(mesh), mean_normal_axes(mesh)) {
            (Some(band), _) => unrolled(mesh, band.radius, |p| band.angle_and_height(p)),
            (None, Some((e1, e2))) => cells_mapped(mesh, |p| [dot(p, e1), dot(p, e2)]),
            (None, None) => cells_mapped(mesh, |p| [p[0], p[1]]),
        },
    };
    let (lo, hi) = bounding_box(polygons.iter().flatten().copied());
    (polygons, [lo[0], lo[1], hi[0], hi[1]])
}

/// The cells of a band of radius R unrolled: a node at angle θ ∈ [0, 2π) and height h
/// (`coordinates`) drawn at (R θ, h); the angle of a cell's centroid decides on which side of
/// the seam θ = 0 the cell is drawn, so that no cell is drawn across it.
fn unrolled(
    mesh: &Mesh,
    radius: f64,
    coordinates: impl Fn([f64; 3]) -> (f64, f64),
) -> Vec<Vec<[f64; 2]>> {
    mesh.cells
        .iter()
        .map(|cell| {
            let (tc, _) = coordinates(centroid(mesh, cell));
            cell.iter()
                .map(|&n| {
                    let (mut t, h) = coordinates(mesh.nodes[n]);
                    if t - tc > std::f64::consts::PI {
                        t -= std::f64::consts::TAU;
                    } else if tc - t > std::f64::consts::PI {
                        t += std::f64::consts::TAU;
                    }
                    [radius * t, h]
                })
                .collect()
        })
        .collect()
}

fn cells_mapped(mesh: &Mesh, f: impl Fn([f64; 3]) -> [f64; 2]) -> Vec<Vec<[f64; 2]>> {
    mesh.cells
        .iter()
        .map(|cell| cell.iter().map(|&n| f(mesh.nodes[n])).collect())
        .collect()
}

/// The angle of (x, y) from the x axis in [0, 2π).
fn angle_from_x(y: f64, x: f64) -> f64 {
    let t = y.atan2(x);
    if t < 0.0 {
        t + std::f64::consts::TAU
    } else {
        t
    }
}

fn centroid(mesh: &Mesh, cell: &[usize]) -> [f64; 3] {
    let mut c = [0.0; 3];
    for &n in cell {
        for (ck, pk) in c.iter_mut().zip(mesh.nodes[n]) {
            *ck += pk / cell.len() as f64;
        }
    }
    c
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let l = dot(a, a).sqrt();
    (l > 0.0 && l.is_finite()).then(|| a.map(|v| v / l))
}

/// The in-plane axes (e1, e2) of [`PlanView::MeanNormal`]: n = Σ_cells ½ Σ_i p_i × p_{i+1}
/// (each cell's area vector, the sum over its polygon's edges), normalised; None when it is
/// below 10⁻⁹ of the summed cell areas (the normals cancel).
fn mean_normal_axes(mesh: &Mesh) -> Option<([f64; 3], [f64; 3])> {
    let mut sum = [0.0; 3];
    let mut total = 0.0;
    for cell in &mesh.cells {
        let mut a = [0.0; 3];
        for (i, &n) in cell.iter().enumerate() {
            let q = cross(mesh.nodes[n], mesh.nodes[cell[(i + 1) % cell.len()]]);
            for (ak, qk) in a.iter_mut().zip(q) {
                *ak += 0.5 * qk;
            }
        }
        total += dot(a, a).sqrt();
        for (sk, ak) in sum.iter_mut().zip(a) {
            *sk += ak;
        }
    }
    let n = match unit(sum) {
        Some(n) if dot(sum, sum).sqrt() > 1e-9 * total => n,
        _ => return None,
    };
    let in_plane = |g: [f64; 3]| {
        let s = dot(g, n);
        unit([g[0] - s * n[0], g[1] - s * n[1], g[2] - s * n[2]])
    };
    let e1 = match in_plane([1.0, 0.0, 0.0]) {
        Some(e) if dot(n, [1.0, 0.0, 0.0]).abs() < 0.999 => e,
        _ => in_plane([0.0, 1.0, 0.0]).unwrap_or([1.0, 0.0, 0.0]),
    };
    Some((e1, cross(n, e1)))
}
