//! Element-independent corotational (EICR) kinematics for flat 3-node shell triangles
//! (Rankin & Nour-Omid 1988; Nour-Omid & Rankin 1991; Felippa & Haugen 2005), docs/theory.md §4.
//!
//! The element frame E = [e1 e2 e3] follows the rigid motion: origin at the centroid, e3 the
//! normal of the current triangle, and in the plane the rotation of the polar decomposition of
//! the in-plane deformation gradient (so that the local deformation is a pure stretch). The local deformational variables are the
//! translations ū_i = Eᵀ(x_i - c) - x̄0_i and rotations θ̄_i = log(Eᵀ R_i E0); a linear local
//! element gives f̄ = K̄ d̄ - s f̄* (s the actuation scale). Force and tangent follow by exact
//! variation, with the projector P = Pt - S G and the inverse tangent H of each θ̄_i.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::rotation::{inverse_tangent, inverse_tangent_derivative, log_so3, spin};

pub type Vec18 = SVector<f64, 18>;
pub type Mat18 = SMatrix<f64, 18, 18>;
type Mat3x18 = SMatrix<f64, 3, 18>;

/// Side-aligned frame of a triangle: rotation E (columns e1, e2, e3) and centroid c, with
/// e1 = (x1 - x0)/|x1 - x0|, e3 = (x1 - x0)×(x2 - x0)/|…|, e2 = e3 × e1. It is the reference
/// frame E0 and the provisional frame from which the polar frame is found.
pub fn element_frame(x: &[Vector3<f64>; 3]) -> (Matrix3<f64>, Vector3<f64>) {
    let a = x[1] - x[0];
    let b = x[2] - x[0];
    let e1 = a.normalize();
    let e3 = a.cross(&b).normalize();
    let e2 = e3.cross(&e1);
    (
        Matrix3::from_columns(&[e1, e2, e3]),
        (x[0] + x[1] + x[2]) / 3.0,
    )
}

/// A corotational shell triangle: its reference data and its local linear response.
#[derive(Debug, Clone)]
pub struct CorotationalTriangle {
    pub nodes: [usize; 3],
    /// Reference element frame E0.
    pub frame0: Matrix3<f64>,
    /// Reference local node coordinates relative to the centroid (z = 0).
    pub x0: [Vector3<f64>; 3],
    /// Local linear stiffness K̄ (local DOF order per node: u, v, w, θx, θy, θz).
    pub stiffness: Mat18,
    /// Local equivalent nodal eigen force f̄* at unit actuation.
    pub eigen_force: Vec18,
    /// Energy constant ∫ ½ ε*·Cε* dV at unit actuation.
    pub eigen_energy: f64,
    /// Reference shape-function gradients (N_j,X, N_j,Y) in the reference local axes.
    pub ref_grad: [[f64; 2]; 3],
}

/// Energy, internal force (global components) and optionally the consistent tangent.
#[derive(Debug, Clone)]
pub struct ElementResponse {
    pub energy: f64,
    pub force: Vec18,
    pub tangent: Option<Mat18>,
}

/// Current local kinematics of an element (shared by force, tangent and sensitivity).
struct Kinematics {
    frame: Matrix3<f64>,
    xbar: [Vector3<f64>; 3],
    d: Vec18,
    h: [Matrix3<f64>; 3],
    g: Mat3x18,
}

impl CorotationalTriangle {
    /// Build from reference positions and the local linear element's data.
    pub fn new(
        nodes: [usize; 3],
        reference: &[Vector3<f64>; 3],
        stiffness: Mat18,
        eigen_force: Vec18,
        eigen_energy: f64,
    ) -> Self {
        let (frame0, c0) = element_frame(reference);
        let mut x0 = [Vector3::zeros(); 3];
        for i in 0..3 {
            x0[i] = frame0.transpose() * (reference[i] - c0);
            x0[i][2] = 0.0;
        }
        let (b, c, two_a) = shape_gradients(&x0);
        let ref_grad = [
            [b[0] / two_a, c[0] / two_a],
            [b[1] / two_a, c[1] / two_a],
            [b[2] / two_a, c[2] / two_a],
        ];
        CorotationalTriangle {
            nodes,
            frame0,
            x0,
            stiffness,
            eigen_force,
            eigen_energy,
            ref_grad,
        }
    }

    /// Local reference coordinates (x̄0_i), for building the local element.
    pub fn local_reference_xy(&self) -> [[f64; 2]; 3] {
        [
            [self.x0[0][0], self.x0[0][1]],
            [self.x0[1][0], self.x0[1][1]],
            [self.x0[2][0], self.x0[2][1]],
        ]
    }

    /// Current corotational frame: e3 the normal; in the plane, the provisional side frame
    /// rotated by the polar angle α = atan2(f21 - f12, f11 + f22) of the in-plane deformation
    /// gradient f = Σ_j p_j ⊗ ∇N_j (p_j the current in-plane coordinates), so that f is
    /// symmetric in the returned frame.
    pub fn frame(&self, x: &[Vector3<f64>; 3]) -> (Matrix3<f64>, Vector3<f64>) {
        let (e, c) = element_frame(x);
        let mut f = [[0.0; 2]; 2];
        for j in 0..3 {
            let d = x[j] - c;
            let p = [e.column(0).dot(&d), e.column(1).dot(&d)];
            for a in 0..2 {
                for b in 0..2 {
                    f[a][b] += p[a] * self.ref_grad[j][b];
                }
            }
        }
        let alpha = (f[1][0] - f[0][1]).atan2(f[0][0] + f[1][1]);
        let (sa, ca) = alpha.sin_cos();
        let e1 = e.column(0) * ca + e.column(1) * sa;
        let e2 = e.column(1) * ca - e.column(0) * sa;
        (
            Matrix3::from_columns(&[e1, e2, e.column(2).into_owned()]),
            c,
        )
    }

    fn kinematics(&self, x: &[Vector3<f64>; 3], r: &[Matrix3<f64>; 3]) -> Kinematics {
        let (frame, c) = self.frame(x);
        let mut xbar = [Vector3::zeros(); 3];
        let mut d = Vec18::zeros();
        let mut h = [Matrix3::zeros(); 3];
        for i in 0..3 {
            xbar[i] = frame.transpose() * (x[i] - c);
            xbar[i][2] = 0.0;
            let u = xbar[i] - self.x0[i];
            let th = log_so3(&(frame.transpose() * r[i] * self.frame0));
            d.fixed_rows_mut::<3>(6 * i).copy_from(&u);
            d.fixed_rows_mut::<3>(6 * i + 3).copy_from(&th);
            h[i] = inverse_tangent(&th);
        }
        let g = spin_fitter(&xbar, &self.ref_grad);
        Kinematics {
            frame,
            xbar,
            d,
            h,
            g,
        }
    }

    /// Energy Π = ½ d̄ᵀK̄d̄ - s d̄ᵀf̄* + s² U*, force f = Tᵀ Pᵀ Hᵀ f̄ and, if asked, the
    /// consistent tangent K = Tᵀ [Pᵀ Hᵀ K̄ H P + Pᵀ L H P - F_nm G - Gᵀ F_nᵀ P - M_G P] T.
    ///
    /// `x`: current node positions, `r`: nodal rotation tensors (from the reference),
    /// `s`: actuation scale (load factor × illumination level).
    pub fn response(
        &self,
        x: &[Vector3<f64>; 3],
        r: &[Matrix3<f64>; 3],
        s: f64,
        want_tangent: bool,
    ) -> ElementResponse {
        let k = self.kinematics(x, r);
        let kd = self.stiffness * k.d;
        let fbar = kd - self.eigen_force * s;
        let energy =
            0.5 * k.d.dot(&kd) - s * k.d.dot(&self.eigen_force) + s * s * self.eigen_energy;
        // f' = Hᵀ f̄
        let mut fp = fbar;
        for i in 0..3 {
            let m = k.h[i].transpose() * fbar.fixed_rows::<3>(6 * i + 3);
            fp.fixed_rows_mut::<3>(6 * i + 3).copy_from(&m);
        }
        let fe = project_transpose(&k.xbar, &k.g, &fp);
        let mut force = Vec18::zeros();
        for b in 0..6 {
            force
                .fixed_rows_mut::<3>(3 * b)
                .copy_from(&(k.frame * fe.fixed_rows::<3>(3 * b)));
        }
        if !want_tangent {
            return ElementResponse {
                energy,
                force,
                tangent: None,
            };
        }
        let p = projector(&k.xbar, &k.g);
        // B = H P
        let mut bm = p;
        for i in 0..3 {
            let rows = k.h[i] * p.fixed_rows::<3>(6 * i + 3);
            bm.fixed_rows_mut::<3>(6 * i + 3).copy_from(&rows);
        }
        let mut kl = bm.transpose() * (self.stiffness * bm);
        // Pᵀ L H P
        let mut lb = Mat18::zeros();
        for i in 0..3 {
            let m = fbar.fixed_rows::<3>(6 * i + 3).into_owned();
            let l = inverse_tangent_derivative(&k.d.fixed_rows::<3>(6 * i + 3).into_owned(), &m);
            lb.fixed_rows_mut::<3>(6 * i + 3)
                .copy_from(&(l * bm.fixed_rows::<3>(6 * i + 3)));
        }
        kl += p.transpose() * lb;
        // - F_nm G, F_nm: spins of all six 3-blocks of fe
        let mut fnm = SMatrix::<f64, 18, 3>::zeros();
        let mut fn_ = SMatrix::<f64, 18, 3>::zeros();
        for b in 0..6 {
            fnm.fixed_rows_mut::<3>(3 * b)
                .copy_from(&spin(&fe.fixed_rows::<3>(3 * b).into_owned()));
        }
        for i in 0..3 {
            fn_.fixed_rows_mut::<3>(6 * i)
                .copy_from(&spin(&fp.fixed_rows::<3>(6 * i).into_owned()));
        }
        kl -= fnm * k.g;
        kl -= k.g.transpose() * (fn_.transpose() * p);
        // - M_G P with M_G = ∂(Gᵀ m)/∂x̄, m = Sᵀ f' the moment removed by the projector
        let mut mvec = Vector3::zeros();
        for i in 0..3 {
            mvec += k.xbar[i].cross(&fp.fixed_rows::<3>(6 * i).into_owned())
                + fp.fixed_rows::<3>(6 * i + 3);
        }
        kl -= spin_fitter_derivative(&k.xbar, &self.ref_grad, &mvec) * p;
        // rotate to global: K = Tᵀ K_local T
        let mut kg = Mat18::zeros();
        let e = k.frame;
        let et = e.transpose();
        for a in 0..6 {
            for b in 0..6 {
                let blk = e * kl.fixed_view::<3, 3>(3 * a, 3 * b) * et;
                kg.fixed_view_mut::<3, 3>(3 * a, 3 * b).copy_from(&blk);
            }
        }
        ElementResponse {
            energy,
            force,
            tangent: Some(kg),
        }
    }

    /// Derivative of the element's internal force with respect to the actuation scale s:
    /// ∂f/∂s = -Tᵀ Pᵀ Hᵀ f̄* (global components).
    pub fn actuation_derivative(&self, x: &[Vector3<f64>; 3], r: &[Matrix3<f64>; 3]) -> Vec18 {
        let k = self.kinematics(x, r);
        let mut fp = -self.eigen_force;
        for i in 0..3 {
            let m = k.h[i].transpose() * fp.fixed_rows::<3>(6 * i + 3);
            fp.fixed_rows_mut::<3>(6 * i + 3).copy_from(&m);
        }
        let fe = project_transpose(&k.xbar, &k.g, &fp);
        let mut out = Vec18::zeros();
        for b in 0..6 {
            out.fixed_rows_mut::<3>(3 * b)
                .copy_from(&(k.frame * fe.fixed_rows::<3>(3 * b)));
        }
        out
    }

    /// Local deformational displacements d̄ (for strains and output).
    pub fn local_deformation(&self, x: &[Vector3<f64>; 3], r: &[Matrix3<f64>; 3]) -> Vec18 {
        self.kinematics(x, r).d
    }
}

/// Spin fitter G = ∂ω̄/∂ū (3×18, local): the frame spin caused by local nodal translations.
/// ω̄x = Σ N_j,y w_j, ω̄y = -Σ N_j,x w_j (the plane's tilt, N_j linear shape functions at the
/// current local coordinates); ω̄z = δα = (δf21 - δf12)/tr f, the change of the polar angle
/// at symmetric f, with δf = Σ_j δp_j ⊗ ∇N_j (reference gradients).
fn spin_fitter(xb: &[Vector3<f64>; 3], ref_grad: &[[f64; 2]; 3]) -> Mat3x18 {
    let (b, c, two_a) = shape_gradients(xb);
    let mut g = Mat3x18::zeros();
    for j in 0..3 {
        g[(0, 6 * j + 2)] = c[j] / two_a;
        g[(1, 6 * j + 2)] = -b[j] / two_a;
    }
    let (_, sk) = polar_derivatives(ref_grad);
    let tr = trace_f(xb, ref_grad);
    for a in 0..6 {
        g[(2, 6 * (a / 2) + a % 2)] = sk[a] / tr;
    }
    g
}

/// tr f = Σ_j (x_j N_j,X + y_j N_j,Y).
fn trace_f(xb: &[Vector3<f64>; 3], ref_grad: &[[f64; 2]; 3]) -> f64 {
    (0..3)
        .map(|j| xb[j][0] * ref_grad[j][0] + xb[j][1] * ref_grad[j][1])
        .sum()
}

/// Derivatives of tr f (t) and of f21 - f12 (s) with respect to the in-plane translations,
/// ordered (u0, v0, u1, v1, u2, v2): ∂tr/∂u_j = N_j,X, ∂tr/∂v_j = N_j,Y,
/// ∂(f21 - f12)/∂u_j = -N_j,Y, ∂(f21 - f12)/∂v_j = N_j,X.
fn polar_derivatives(ref_grad: &[[f64; 2]; 3]) -> ([f64; 6], [f64; 6]) {
    let mut t = [0.0; 6];
    let mut s = [0.0; 6];
    for j in 0..3 {
        t[2 * j] = ref_grad[j][0];
        t[2 * j + 1] = ref_grad[j][1];
        s[2 * j] = -ref_grad[j][1];
        s[2 * j + 1] = ref_grad[j][0];
    }
    (t, s)
}

/// b_j = y_k - y_l, c_j = x_l - x_k (j, k, l cyclic) and 2A, so N_j,x = b_j/2A, N_j,y = c_j/2A.
fn shape_gradients(xb: &[Vector3<f64>; 3]) -> ([f64; 3], [f64; 3], f64) {
    let mut b = [0.0; 3];
    let mut c = [0.0; 3];
    for j in 0..3 {
        let (k, l) = ((j + 1) % 3, (j + 2) % 3);
        b[j] = xb[k][1] - xb[l][1];
        c[j] = xb[l][0] - xb[k][0];
    }
    let two_a = xb[0][0] * b[0] + xb[1][0] * b[1] + xb[2][0] * b[2];
    (b, c, two_a)
}

/// M_G = ∂(Gᵀ m)/∂x̄ for a fixed 3-vector m (18×18; columns: in-plane translations).
/// Tilt rows: derivatives of the current shape-function gradients b_j/2A, c_j/2A. Polar row:
/// at symmetric f, d(G_z δ)[δ'] = -(δ'tr (δf21 - δf12) + (δ'f21 - δ'f12) δtr)/tr².
fn spin_fitter_derivative(
    xb: &[Vector3<f64>; 3],
    ref_grad: &[[f64; 2]; 3],
    m: &Vector3<f64>,
) -> Mat18 {
    let (b, c, two_a) = shape_gradients(xb);
    let mut out = Mat18::zeros();
    for j in 0..3 {
        let (k, l) = ((j + 1) % 3, (j + 2) % 3);
        let phi = (m[0] * c[j] - m[1] * b[j]) / two_a;
        for mm in 0..3 {
            let dc_dx = if mm == l {
                1.0
            } else if mm == k {
                -1.0
            } else {
                0.0
            };
            let db_dy = if mm == k {
                1.0
            } else if mm == l {
                -1.0
            } else {
                0.0
            };
            out[(6 * j + 2, 6 * mm)] = (m[0] * dc_dx - phi * b[mm]) / two_a;
            out[(6 * j + 2, 6 * mm + 1)] = (-m[1] * db_dy - phi * c[mm]) / two_a;
        }
    }
    let (t, s) = polar_derivatives(ref_grad);
    let tr = trace_f(xb, ref_grad);
    let q = -m[2] / (tr * tr);
    for a in 0..6 {
        for bb in 0..6 {
            out[(6 * (a / 2) + a % 2, 6 * (bb / 2) + bb % 2)] += q * (t[bb] * s[a] + s[bb] * t[a]);
        }
    }
    out
}

/// Projector P = Pt - S G (18×18, local): Pt removes the mean translation, S_i = -[x̄_i]× for
/// translations and I for rotations, so that P annihilates rigid motions (P S = 0).
fn projector(xb: &[Vector3<f64>; 3], g: &Mat3x18) -> Mat18 {
    let mut p = Mat18::identity();
    for i in 0..3 {
        for j in 0..3 {
            for q in 0..3 {
                p[(6 * i + q, 6 * j + q)] -= 1.0 / 3.0;
            }
        }
        let sg = spin(&xb[i]) * g;
        for q in 0..3 {
            for col in 0..18 {
                p[(6 * i + q, col)] += sg[(q, col)];
                p[(6 * i + 3 + q, col)] -= g[(q, col)];
            }
        }
    }
    p
}

/// Pᵀ f without forming P (the force path): Pᵀ f = f − t̄ + Gᵀ w, with t̄ the mean of the
/// three nodal translation blocks of f (in every translation block) and
/// w = −Σ_i (x̄_i × f_t,i + f_θ,i), the moment about the centroid the projector removes.
fn project_transpose(xb: &[Vector3<f64>; 3], g: &Mat3x18, f: &Vec18) -> Vec18 {
    let mut mean = Vector3::zeros();
    let mut w = Vector3::zeros();
    for i in 0..3 {
        let ft = f.fixed_rows::<3>(6 * i).into_owned();
        mean += ft / 3.0;
        w -= xb[i].cross(&ft) + f.fixed_rows::<3>(6 * i + 3);
    }
    let mut out = f + g.transpose() * w;
    for i in 0..3 {
        let mut t = out.fixed_rows_mut::<3>(6 * i);
        t -= mean;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::exp_so3;
    use rand::{Rng, SeedableRng};

    /// A synthetic local element: random symmetric K̄ and f̄* orthogonal to the six rigid
    /// modes of the reference triangle, so that only the corotational algebra is tested.
    fn synthetic(x0w: [Vector3<f64>; 3], rng: &mut impl Rng) -> CorotationalTriangle {
        let (frame0, c0) = element_frame(&x0w);
        let mut x0 = [Vector3::zeros(); 3];
        for i in 0..3 {
            x0[i] = frame0.transpose() * (x0w[i] - c0);
            x0[i][2] = 0.0;
        }
        let mut v = SMatrix::<f64, 18, 6>::zeros();
        for i in 0..3 {
            for q in 0..3 {
                v[(6 * i + q, q)] = 1.0;
            }
            // rotations: translation x̄_i × ... : δu = ω × x̄_i, δθ = ω
            for q in 0..3 {
                let mut w = Vector3::zeros();
                w[q] = 1.0;
                let du = w.cross(&x0[i]);
                for p in 0..3 {
                    v[(6 * i + p, 3 + q)] = du[p];
                    v[(6 * i + 3 + p, 3 + q)] = w[p];
                }
            }
        }
        let q = Mat18::identity() - v * (v.transpose() * v).try_inverse().unwrap() * v.transpose();
        let a = Mat18::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let stiffness = q * (a * a.transpose() + Mat18::identity() * 2.0) * q;
        let eigen_force = q * Vec18::from_fn(|_, _| rng.random_range(-1.0..1.0));
        CorotationalTriangle::new([0, 1, 2], &x0w, stiffness, eigen_force, 0.7)
    }

    #[allow(clippy::type_complexity)]
    fn deformed_state(
        rng: &mut impl Rng,
    ) -> ([Vector3<f64>; 3], [Vector3<f64>; 3], [Matrix3<f64>; 3]) {
        let x0 = [
            Vector3::new(0.1, -0.2, 0.05),
            Vector3::new(1.3, 0.1, -0.1),
            Vector3::new(0.4, 0.9, 0.2),
        ];
        // large rigid rotation + translation + moderate deformation
        let big = exp_so3(&Vector3::new(0.9, -1.7, 2.3));
        let t = Vector3::new(3.0, -1.0, 2.0);
        let mut x = [Vector3::zeros(); 3];
        let mut r = [Matrix3::identity(); 3];
        for i in 0..3 {
            let pert = Vector3::from_fn(|_, _| rng.random_range(-0.08..0.08));
            x[i] = big * (x0[i] + pert) + t;
            let rot = Vector3::from_fn(|_, _| rng.random_range(-0.3..0.3));
            r[i] = big * exp_so3(&rot);
        }
        (x0, x, r)
    }

    #[test]
    fn projector_transpose_product_matches_the_matrix() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let (x0, x, r) = deformed_state(&mut rng);
        let el = synthetic(x0, &mut rng);
        let k = el.kinematics(&x, &r);
        let f = Vec18::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let by_matrix = projector(&k.xbar, &k.g).transpose() * f;
        let direct = project_transpose(&k.xbar, &k.g, &f);
        assert!(
            (by_matrix - direct).norm() <= 1e-14 * by_matrix.norm(),
            "{:e}",
            (by_matrix - direct).norm()
        );
    }

    #[test]
    fn objectivity_under_rigid_motion() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let (x0, x, r) = deformed_state(&mut rng);
        let el = synthetic(x0, &mut rng);
        let base = el.response(&x, &r, 0.8, true);
        for (axis, angle) in [
            (Vector3::new(0.3, 0.5, -0.2), 1.1),
            (Vector3::new(0.0, 0.0, 1.0), std::f64::consts::PI),
            (Vector3::new(1.0, 1.0, 0.0), std::f64::consts::PI),
        ] {
            let q = exp_so3(&(axis.normalize() * angle));
            let t = Vector3::new(-5.0, 2.0, 7.0);
            let x2 = [q * x[0] + t, q * x[1] + t, q * x[2] + t];
            let r2 = [q * r[0], q * r[1], q * r[2]];
            let moved = el.response(&x2, &r2, 0.8, true);
            assert!(
                (moved.energy - base.energy).abs() <= 1e-10 * base.energy.abs(),
                "energy {} vs {}",
                moved.energy,
                base.energy
            );
            let mut rotated = Vec18::zeros();
            for b in 0..6 {
                rotated
                    .fixed_rows_mut::<3>(3 * b)
                    .copy_from(&(q * base.force.fixed_rows::<3>(3 * b)));
            }
            assert!((moved.force - rotated).norm() <= 1e-10 * base.force.norm());
        }
    }

    #[test]
    fn force_is_energy_gradient_and_tangent_matches_finite_differences() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let (x0, x, r) = deformed_state(&mut rng);
        let el = synthetic(x0, &mut rng);
        let s = 0.6;
        let base = el.response(&x, &r, s, true);
        let k = base.tangent.unwrap();
        let h = 1e-6;
        let mut fd = Mat18::zeros();
        let mut grad = Vec18::zeros();
        for col in 0..18 {
            let (node, comp) = (col / 6, col % 6);
            let perturbed = |e: f64| {
                let mut xp = x;
                let mut rp = r;
                if comp < 3 {
                    xp[node][comp] += e;
                } else {
                    let mut w = Vector3::zeros();
                    w[comp - 3] = e;
                    rp[node] = exp_so3(&w) * r[node];
                }
                el.response(&xp, &rp, s, false)
            };
            let (p, m) = (perturbed(h), perturbed(-h));
            fd.set_column(col, &((p.force - m.force) / (2.0 * h)));
            grad[col] = (p.energy - m.energy) / (2.0 * h);
        }
        let rel = (grad - base.force).norm() / base.force.norm();
        assert!(rel < 1e-8, "force vs energy gradient: {rel:e}");
        let rel = (fd - k).norm() / k.norm();
        assert!(rel < 1e-7, "tangent vs FD: {rel:e}");
    }
}
