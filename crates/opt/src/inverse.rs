//! The computations of inverse design from a sweep of optimised designs (thesis Fig. 2.9):
//! the least-squares fit of the pattern centre against the target ratio and its value, the
//! translation of a swept optimum to a predicted centre, the bound on what any pattern can
//! reach (docs/design-files.md, "Unreachable targets") and the interval of ratios on which a
//! test holds.

use lce_fem::mesh::Mesh;
use lce_fem::model::ShellModel;
use nalgebra::{DMatrix, DVector};

use crate::objective::distance;

/// Least-squares polynomial fit y ≈ Σ_k c_k x^k, coefficients returned highest degree first,
/// solved by a QR factorisation of the Vandermonde matrix; with R² = 1 − SS_res/SS_tot and
/// the residuals y − ŷ.
pub fn polyfit(x: &[f64], y: &[f64], degree: usize) -> (Vec<f64>, f64, Vec<f64>) {
    let n = x.len();
    let a = DMatrix::from_fn(n, degree + 1, |i, j| x[i].powi((degree - j) as i32));
    let b = DVector::from_column_slice(y);
    let qr = a.clone().qr();
    let qtb = qr.q().transpose() * &b;
    let c = qr
        .r()
        .solve_upper_triangular(&qtb)
        .unwrap_or_else(|| DVector::from_element(degree + 1, f64::NAN));
    let fitted = &a * &c;
    let residuals: Vec<f64> = (0..n).map(|i| y[i] - fitted[i]).collect();
    let mean = y.iter().sum::<f64>() / n as f64;
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = residuals.iter().map(|r| r * r).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    (c.iter().copied().collect(), r2, residuals)
}

/// Value of a polynomial with coefficients highest degree first (Horner).
pub fn polyval(coefficients: &[f64], x: f64) -> f64 {
    coefficients.iter().fold(0.0, |acc, c| acc * x + c)
}

/// Translate a pattern along x by `shift`: each cell takes the level of the source cell whose
/// centroid is nearest to its own centroid moved back by `shift`; cells that would come from
/// outside the shell are dark. Returns the levels and whether anything was clipped.
pub fn translate_pattern(
    centroids: &[[f64; 3]],
    level: &[f64],
    shift: f64,
    x_range: [f64; 2],
) -> (Vec<f64>, bool) {
    // clipped: some lit source cell would be moved off the shell
    let clipped = centroids
        .iter()
        .zip(level)
        .any(|(c, l)| *l > 0.5 && (c[0] + shift < x_range[0] || c[0] + shift > x_range[1]));
    let out = centroids
        .iter()
        .map(|c| {
            let x = c[0] - shift;
            if x < x_range[0] || x > x_range[1] {
                return 0.0;
            }
            let j = (0..centroids.len())
                .min_by(|&a, &b| {
                    let da = (centroids[a][0] - x).powi(2) + (centroids[a][1] - c[1]).powi(2);
                    let db = (centroids[b][0] - x).powi(2) + (centroids[b][1] - c[1]).powi(2);
                    da.total_cmp(&db)
                })
                .expect("cells");
            level[j]
        })
        .collect();
    (out, clipped)
}

/// What any pattern can reach (docs/design-files.md, "Unreachable targets"). Every fixed point
/// X_s (a node whose three translations are supported) stays where it is, and a material path
/// of undeformed length ℓ from it to the probe ends at most ℓ (1 + ε_max) away, ε_max =
/// max(|ε∥|, |ε⊥|): light contracts (or expands) a fibre by at most that strain, and the
/// elastic stretch it forces on dark neighbours is smaller (around a contracting disc in a
/// plate, (1 + ν)/2 of its strain). So the probe stays within
/// ℓ_s (1 + ε_max) of every X_s, with ℓ_s the shortest path from the probe to X_s along the
/// mesh edges of the undeformed shell (never shorter than the path within the shell). A
/// target outside one of these balls cannot be reached by any pattern. Not defined when the
/// design has loads, which can stretch the shell, or no fixed point.
pub struct Reach {
    pub probe: String,
    pub strain: f64,
    /// Fixed point, path length from the probe, radius ℓ (1 + ε_max).
    fixed: Vec<([f64; 3], f64, f64)>,
}

/// A target outside the reach of a fixed point.
pub struct Unreachable {
    pub point: [f64; 3],
    pub distance: f64,
    pub path: f64,
    pub radius: f64,
}

/// Shortest path lengths from `from` to every node along the edges of the triangles
/// (Dijkstra; unreached nodes get infinity).
fn edge_path_lengths(mesh: &Mesh, from: usize) -> Vec<f64> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let n = mesh.n_nodes();
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            adj[a].push(b);
            adj[b].push(a);
        }
    }
    let mut dist = vec![f64::INFINITY; n];
    dist[from] = 0.0;
    // non-negative floats order like their bit patterns
    let mut heap = BinaryHeap::from([Reverse((0.0f64.to_bits(), from))]);
    while let Some(Reverse((bits, a))) = heap.pop() {
        let da = f64::from_bits(bits);
        if da > dist[a] {
            continue;
        }
        for &b in &adj[a] {
            let db = da + distance(mesh.nodes[a], mesh.nodes[b]);
            if db < dist[b] {
                dist[b] = db;
                heap.push(Reverse((db.to_bits(), b)));
            }
        }
    }
    dist
}

impl Reach {
    /// The reach of the probe `probe` at `node` of an unloaded model whose largest actuation
    /// strain is `strain` = max(|ε∥|, |ε⊥|) (None without a fixed point, see above).
    pub fn new(model: &ShellModel, node: usize, probe: &str, strain: f64) -> Option<Reach> {
        let mesh = &model.mesh;
        let nd = lce_fem::model::NODE_DOFS;
        let paths = edge_path_lengths(mesh, node);
        let fixed: Vec<([f64; 3], f64, f64)> = (0..mesh.n_nodes())
            .filter(|&n| (0..3).all(|k| model.equation[nd * n + k].is_none()))
            .filter(|&n| paths[n].is_finite())
            .map(|n| (mesh.nodes[n], paths[n], paths[n] * (1.0 + strain)))
            .collect();
        (!fixed.is_empty()).then(|| Reach {
            probe: probe.to_string(),
            strain,
            fixed,
        })
    }

    /// Err with the fixed point whose ball the target leaves by the most, if it leaves any.
    pub fn check(&self, target: [f64; 3]) -> Result<(), Unreachable> {
        let tol = 1e-9;
        let worst = self
            .fixed
            .iter()
            .map(|&(p, path, radius)| (p, path, radius, distance(p, target)))
            .filter(|&(_, _, radius, dist)| dist > radius * (1.0 + tol) + tol)
            .max_by(|a, b| (a.3 - a.2).total_cmp(&(b.3 - b.2)));
        match worst {
            None => Ok(()),
            Some((point, path, radius, distance)) => Err(Unreachable {
                point,
                distance,
                path,
                radius,
            }),
        }
    }

    /// The ratios r whose target origin + r · span passes [`check`](Self::check): the
    /// intersection of the intervals |origin + r span − X_s| ≤ radius_s; None if empty.
    pub fn ratios(&self, origin: [f64; 3], span: [f64; 3]) -> Option<[f64; 2]> {
        let mut lo = f64::NEG_INFINITY;
        let mut hi = f64::INFINITY;
        let a: f64 = span.iter().map(|v| v * v).sum();
        for &(p, _, radius) in &self.fixed {
            let o = [0, 1, 2].map(|k| origin[k] - p[k]);
            let b = 2.0 * (0..3).map(|k| o[k] * span[k]).sum::<f64>();
            let c = o.iter().map(|v| v * v).sum::<f64>() - radius * radius;
            if a == 0.0 {
                if c > 0.0 {
                    return None;
                }
                continue;
            }
            let disc = b * b - 4.0 * a * c;
            if disc < 0.0 {
                return None;
            }
            let s = disc.sqrt();
            lo = lo.max((-b - s) / (2.0 * a));
            hi = hi.min((-b + s) / (2.0 * a));
        }
        (lo <= hi).then_some([lo, hi])
    }

    /// Why `target` is out of reach, in words.
    pub fn explain(&self, target: [f64; 3], u: &Unreachable) -> String {
        format!(
            "the target ({:.3}, {:.3}, {:.3}) cannot be reached by any pattern: it is {:.3} from the fixed point ({:.3}, {:.3}, {:.3}) of the supports, and the probe '{}' stays within {:.3} of that point ({:.3} along the shell times 1 + {} for the largest actuation strain)",
            target[0], target[1], target[2], u.distance, u.point[0], u.point[1], u.point[2],
            self.probe, u.radius, u.path, self.strain
        )
    }
}

/// The interval around `r0` on which `inside` holds, found by stepping outward by `step` (at
/// most `max_steps` steps each way) and bisecting the crossing. None if `inside(r0)` fails;
/// an end stays None where `inside` still holds at the last step.
pub fn interval_around(
    inside: impl Fn(f64) -> bool,
    r0: f64,
    step: f64,
    max_steps: usize,
) -> Option<[Option<f64>; 2]> {
    if !inside(r0) {
        return None;
    }
    let side = |dir: f64| {
        let mut a = r0;
        for k in 1..=max_steps {
            let b = r0 + dir * step * k as f64;
            if !inside(b) {
                let (mut i, mut o) = (a, b);
                for _ in 0..60 {
                    let m = 0.5 * (i + o);
                    if inside(m) {
                        i = m;
                    } else {
                        o = m;
                    }
                }
                return Some(i);
            }
            a = b;
        }
        None
    };
    Some([side(-1.0), side(1.0)])
}
