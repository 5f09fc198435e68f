//! Finite rotations: exponential and logarithm maps, the inverse tangent operator H and its
//! derivative contracted with a moment (docs/theory.md §3).

use nalgebra::{Matrix3, Vector3};

/// Skew matrix [a]× with [a]× b = a × b.
#[inline]
pub fn spin(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// Rodrigues' formula R = exp([θ]×) = I + sin θ/θ [θ]× + (1 - cos θ)/θ² [θ]×².
pub fn exp_so3(theta: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = theta.norm_squared();
    let t = t2.sqrt();
    let (a, b) = if t < 1e-4 {
        (
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
        )
    } else {
        (t.sin() / t, (1.0 - t.cos()) / t2)
    };
    let s = spin(theta);
    Matrix3::identity() + s * a + s * s * b
}

/// Rotation vector θ = log(R), robust at all angles: Shepperd's quaternion extraction, then
/// θ = 2 atan2(|v|, w) v/|v| (angles in [0, π]).
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let (w, x, y, z);
    if tr >= r[(0, 0)] && tr >= r[(1, 1)] && tr >= r[(2, 2)] {
        let s = 2.0 * (1.0 + tr).sqrt();
        w = 0.25 * s;
        x = (r[(2, 1)] - r[(1, 2)]) / s;
        y = (r[(0, 2)] - r[(2, 0)]) / s;
        z = (r[(1, 0)] - r[(0, 1)]) / s;
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = 2.0 * (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt();
        w = (r[(2, 1)] - r[(1, 2)]) / s;
        x = 0.25 * s;
        y = (r[(0, 1)] + r[(1, 0)]) / s;
        z = (r[(0, 2)] + r[(2, 0)]) / s;
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = 2.0 * (1.0 - r[(0, 0)] + r[(1, 1)] - r[(2, 2)]).sqrt();
        w = (r[(0, 2)] - r[(2, 0)]) / s;
        x = (r[(0, 1)] + r[(1, 0)]) / s;
        y = 0.25 * s;
        z = (r[(1, 2)] + r[(2, 1)]) / s;
    } else {
        let s = 2.0 * (1.0 - r[(0, 0)] - r[(1, 1)] + r[(2, 2)]).sqrt();
        w = (r[(1, 0)] - r[(0, 1)]) / s;
        x = (r[(0, 2)] + r[(2, 0)]) / s;
        y = (r[(1, 2)] + r[(2, 1)]) / s;
        z = 0.25 * s;
    }
    let (w, v) = if w < 0.0 {
        (-w, Vector3::new(-x, -y, -z))
    } else {
        (w, Vector3::new(x, y, z))
    };
    let vn = v.norm();
    if vn < 1e-300 {
        return Vector3::zeros();
    }
    let angle = 2.0 * vn.atan2(w);
    // angle / vn: for small angles use the series of 2 atan(v/w)/v
    let f = if vn < 1e-6 {
        2.0 / w * (1.0 - vn * vn / (3.0 * w * w))
    } else {
        angle / vn
    };
    v * f
}

/// η(θ) = (1 - (θ/2) cot(θ/2)) / θ² and μ(θ) = η'(θ)/θ, with series below θ = 0.05.
fn eta_mu(t: f64) -> (f64, f64) {
    let t2 = t * t;
    if t < 0.05 {
        (
            1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0,
            1.0 / 360.0 + t2 / 7560.0 + t2 * t2 / 201600.0,
        )
    } else {
        let half = 0.5 * t;
        let cot = half.cos() / half.sin();
        let eta = (1.0 - half * cot) / t2;
        let csc2 = 1.0 / (half.sin() * half.sin());
        let deta = -2.0 / (t2 * t) + cot / (2.0 * t2) + csc2 / (4.0 * t);
        (eta, deta / t)
    }
}

/// Inverse left Jacobian H(θ) = I - ½[θ]× + η(θ)[θ]×²: the variation of θ = log(R) under a
/// spatial spin δω of R (δR = [δω]× R) is δθ = H(θ) δω (Felippa & Haugen 2005, eq. 4.x;
/// Nour-Omid & Rankin 1991).
pub fn inverse_tangent(theta: &Vector3<f64>) -> Matrix3<f64> {
    let (eta, _) = eta_mu(theta.norm());
    let s = spin(theta);
    Matrix3::identity() - s * 0.5 + s * s * eta
}

/// L(θ, m) = ∂(H(θ)ᵀ m)/∂θ, the derivative of the transposed inverse tangent contracted with
/// a moment: with Hᵀm = m + ½ θ×m + η (θ(θ·m) - |θ|² m),
/// L = -½[m]× + η((θ·m) I + θ mᵀ - 2 m θᵀ) + μ (θ(θ·m) - |θ|² m) θᵀ.
pub fn inverse_tangent_derivative(theta: &Vector3<f64>, m: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = theta.norm_squared();
    let (eta, mu) = eta_mu(t2.sqrt());
    let tm = theta.dot(m);
    let a = theta * tm - m * t2;
    spin(m) * -0.5
        + (Matrix3::identity() * tm + theta * m.transpose() - m * theta.transpose() * 2.0) * eta
        + a * theta.transpose() * mu
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_log_roundtrip() {
        for th in [
            Vector3::new(1e-9, -2e-9, 3e-10),
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(2.0, 1.0, -0.5),
            Vector3::new(0.0, std::f64::consts::PI - 1e-7, 0.0),
        ] {
            let r = exp_so3(&th);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
            let back = log_so3(&r);
            assert!(
                (back - th).norm() < 1e-12 * (1.0 + th.norm()),
                "{th:?} {back:?}"
            );
        }
    }

    #[test]
    fn inverse_tangent_matches_finite_differences() {
        let th = Vector3::new(0.4, -0.7, 0.25);
        let h_an = inverse_tangent(&th);
        let r = exp_so3(&th);
        let e = 1e-6;
        for k in 0..3 {
            let mut d = Vector3::zeros();
            d[k] = e;
            let tp = log_so3(&(exp_so3(&d) * r));
            let tm = log_so3(&(exp_so3(&-d) * r));
            let col = (tp - tm) / (2.0 * e);
            assert!(
                (col - h_an.column(k)).norm() < 1e-9,
                "{col} vs {}",
                h_an.column(k)
            );
        }
    }

    #[test]
    fn inverse_tangent_derivative_matches_finite_differences() {
        let m = Vector3::new(0.3, 1.1, -0.6);
        for th in [
            Vector3::new(0.4, -0.7, 0.25),
            Vector3::new(0.01, 0.02, -0.015),
        ] {
            let l = inverse_tangent_derivative(&th, &m);
            let e = 1e-6;
            for k in 0..3 {
                let mut d = Vector3::zeros();
                d[k] = e;
                let fp = inverse_tangent(&(th + d)).transpose() * m;
                let fm = inverse_tangent(&(th - d)).transpose() * m;
                let col = (fp - fm) / (2.0 * e);
                assert!(
                    (col - l.column(k)).norm() < 1e-9,
                    "{col} vs {}",
                    l.column(k)
                );
            }
        }
    }
}
