//! A closed band recognised in a mesh whose cell normals cancel (docs/design-files.md,
//! "Output (`render`)"): the normals all perpendicular to one axis, which is the direction of
//! least variance of the normals; the axis line and the radius fitted to the nodes, so that
//! the band can be unrolled like the `cylinder` kind.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use lce_fem::mesh::Mesh;

/// The tolerance of the three tests of a band, relative to the scale of what they measure:
/// the facets of a faceted cylinder have normals perpendicular to its axis (up to the warp
/// of a non-planar quad), their area vectors cancel around the axis, and its nodes lie on
/// the circle; a flat or open mesh (normals all one way: their mean is their size, 2/π of it
/// for a half cylinder) and a closed shell of another shape (a sphere: one third of the
/// normals' second moment along any axis) fail them by far.
const BAND_TOLERANCE: f64 = 1e-2;

/// A cylindrical band: its axis through `centre` along `axis`, the in-plane axes `e1`
/// (θ = 0) and `e2` = axis × e1, and its radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    pub centre: [f64; 3],
    pub axis: [f64; 3],
    pub e1: [f64; 3],
    pub e2: [f64; 3],
    pub radius: f64,
}

impl Band {
    /// The band's cylindrical coordinates of a point: the angle θ ∈ [0, 2π) about the axis
    /// from e1 towards e2, and the height along the axis from the centre (at the height of
    /// the band's lowest node).
    pub fn angle_and_height(&self, p: [f64; 3]) -> (f64, f64) {
        let d = [
            p[0] - self.centre[0],
            p[1] - self.centre[1],
            p[2] - self.centre[2],
        ];
        let t = dot(d, self.e2).atan2(dot(d, self.e1));
        let t = if t < 0.0 {
            t + std::f64::consts::TAU
        } else {
            t
        };
        (t, dot(d, self.axis))
    }
}

/// The band of `mesh` if it is one (docs/design-files.md, "Output (`render`)"), None
/// otherwise.
/// - Closed: |Σ_c A_c n_c| ≤ 10⁻² Σ_c A_c (n_c the unit normal and A_c the area of cell c).
/// - Axis: the eigenvector a of the smallest eigenvalue of M = Σ_c A_c n_c n_cᵀ; a band when
///   that eigenvalue is at most 10⁻² of the trace. Its sign: the largest component positive.
/// - Centre and radius: the circle fitted to the nodes projected on the plane normal to a,
///   by least squares on x² + y² + D x + E y + F = 0 (Kåsa 1976) in coordinates about the
///   nodes' mean, centre (−D/2, −E/2) from that mean,
///   R = √(D²/4 + E²/4 − F); the centre's height is the lowest node's, so that heights start at 0. A band when
///   every node lies within 10⁻² R of that circle.
/// - e1: the global x projected on that plane (y if x is along a). Seen from the side the
///   normals point to: for outward normals e2 = a × e1, so that θ grows to the right with a
///   up, as the `cylinder` kind is unrolled; for inward ones e2 = e1 × a (the view from
///   inside, mirrored).
pub fn closed_band(mesh: &Mesh) -> Option<Band> {
    let mut m = Matrix3::<f64>::zeros();
    let mut sum = Vector3::zeros();
    let mut total = 0.0;
    let mut normals = Vec::with_capacity(mesh.cells.len());
    for cell in &mesh.cells {
        let mut a = Vector3::zeros();
        for (i, &n) in cell.iter().enumerate() {
            let p = Vector3::from(mesh.nodes[n]);
            let q = Vector3::from(mesh.nodes[cell[(i + 1) % cell.len()]]);
            a += 0.5 * p.cross(&q);
        }
        let area = a.norm();
        sum += a;
        total += area;
        if area > 0.0 {
            let n = a / area;
            m += area * n * n.transpose();
            normals.push((cell, n));
        }
    }
    if total.is_nan() || total <= 0.0 || sum.norm() > BAND_TOLERANCE * total {
        return None;
    }
    let eig = SymmetricEigen::new(m);
    let k = (0..3).min_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]))?;
    let trace = m.trace();
    if trace.is_nan() || trace <= 0.0 || eig.eigenvalues[k] > BAND_TOLERANCE * trace {
        return None;
    }
    let mut axis: Vector3<f64> = eig.eigenvectors.column(k).into_owned().normalize();
    let largest = (0..3).max_by(|&i, &j| axis[i].abs().total_cmp(&axis[j].abs()))?;
    if axis[largest] < 0.0 {
        axis = -axis;
    }
    let x = Vector3::x();
    let e1 = if axis.dot(&x).abs() < 0.999 {
        x - axis.dot(&x) * axis
    } else {
        Vector3::y() - axis.y * axis
    }
    .normalize();
    let e2 = axis.cross(&e1);
    // the circle of the nodes in the plane (e1, e2), fitted about their mean (mu, mv) so that
    // the normal equations stay well conditioned
    let count = mesh.nodes.len() as f64;
    let planar: Vec<(f64, f64)> = mesh
        .nodes
        .iter()
        .map(|p| {
            let p = Vector3::from(*p);
            (p.dot(&e1), p.dot(&e2))
        })
        .collect();
    let mu = planar.iter().map(|p| p.0).sum::<f64>() / count;
    let mv = planar.iter().map(|p| p.1).sum::<f64>() / count;
    let height = mesh
        .nodes
        .iter()
        .map(|p| Vector3::from(*p).dot(&axis))
        .fold(f64::INFINITY, f64::min);
    let mut normal_eq = Matrix3::<f64>::zeros();
    let mut rhs = Vector3::zeros();
    for (u, v) in &planar {
        let (u, v) = (u - mu, v - mv);
        let row = Vector3::new(u, v, 1.0);
        normal_eq += row * row.transpose();
        rhs -= (u * u + v * v) * row;
    }
    let sol = normal_eq.lu().solve(&rhs)?;
    let (du, dv) = (-0.5 * sol[0], -0.5 * sol[1]);
    let radius = (du * du + dv * dv - sol[2]).sqrt();
    let (cu, cv) = (mu + du, mv + dv);
    if !(radius > 0.0 && radius.is_finite()) {
        return None;
    }
    let off_circle = mesh.nodes.iter().any(|p| {
        let p = Vector3::from(*p);
        let (u, v) = (p.dot(&e1) - cu, p.dot(&e2) - cv);
        (u.hypot(v) - radius).abs() > BAND_TOLERANCE * radius
    });
    if off_circle {
        return None;
    }
    let centre = cu * e1 + cv * e2 + height * axis;
    // outward normals: the area-weighted radial component of the normals is positive
    let outward: f64 = normals
        .iter()
        .map(|(cell, n)| {
            let c = cell
                .iter()
                .map(|&i| Vector3::from(mesh.nodes[i]))
                .sum::<Vector3<f64>>()
                / cell.len() as f64;
            let d = c - centre;
            n.dot(&(d - d.dot(&axis) * axis))
        })
        .sum();
    let e2 = if outward >= 0.0 { e2 } else { -e2 };
    Some(Band {
        centre: centre.into(),
        axis: axis.into(),
        e1: e1.into(),
        e2: e2.into(),
        radius,
    })
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
