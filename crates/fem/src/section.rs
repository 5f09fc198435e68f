//! Shell section: plane-stress material, through-thickness actuation profiles and the
//! eigen stress resultants N*, M* of SPEC §1 (docs/theory.md §2).

use nalgebra::{Matrix3, Vector3};

/// Linear elastic isotropic material (plane stress).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    pub young: f64,
    pub poisson: f64,
}

impl Material {
    /// Plane-stress constitutive matrix in Voigt form [xx, yy, xy] with engineering shear:
    /// C = E/(1-ν²) [[1, ν, 0], [ν, 1, 0], [0, 0, (1-ν)/2]].
    pub fn plane_stress(&self) -> Matrix3<f64> {
        let e = self.young;
        let nu = self.poisson;
        let c = e / (1.0 - nu * nu);
        Matrix3::new(
            c,
            c * nu,
            0.0,
            c * nu,
            c,
            0.0,
            0.0,
            0.0,
            c * (1.0 - nu) / 2.0,
        )
    }

    pub fn shear_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
}

/// Through-thickness profile f(ζ) of the light-induced strain, ζ ∈ [-h/2, h/2], lit face at +h/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PenetrationProfile {
    /// Beer–Lambert decay f = exp(-(h/2 - ζ)/d).
    Exponential { penetration_depth: f64 },
    /// f = 1/2 + ζ/h: 0 on the dark face, 1 on the lit face.
    Linear,
    /// f = 1: pure in-plane strain.
    Uniform,
    /// f = 2ζ/h: pure bending, no mean strain.
    Gradient,
}

/// The three thickness integrals of a profile that the shell model needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileMoments {
    /// F0 = ∫ f dζ
    pub f0: f64,
    /// F1 = ∫ f ζ dζ
    pub f1: f64,
    /// F2 = ∫ f² dζ (for the stored-energy constant ½∫ε*·Cε*)
    pub f2: f64,
}

impl PenetrationProfile {
    /// Closed-form thickness integrals F0, F1, F2 of f(ζ) over ζ ∈ [-h/2, h/2].
    ///
    /// Exponential (s = h/2 - ζ, q = e^{-h/d}):
    /// F0 = d(1 - q), F1 = (h/2) d (1 - q) - d²(1 - q) + d h q, F2 = (d/2)(1 - q²).
    /// Linear: F0 = h/2, F1 = h²/12, F2 = h/3. Uniform: h, 0, h. Gradient: 0, h²/6, h/3.
    pub fn moments(&self, h: f64) -> ProfileMoments {
        match *self {
            PenetrationProfile::Exponential {
                penetration_depth: d,
            } => {
                let q = (-h / d).exp();
                let omq = -(-h / d).exp_m1(); // 1 - q without cancellation
                ProfileMoments {
                    f0: d * omq,
                    f1: 0.5 * h * d * omq - d * d * omq + d * h * q,
                    f2: 0.5 * d * (1.0 - q * q),
                }
            }
            PenetrationProfile::Linear => ProfileMoments {
                f0: h / 2.0,
                f1: h * h / 12.0,
                f2: h / 3.0,
            },
            PenetrationProfile::Uniform => ProfileMoments {
                f0: h,
                f1: 0.0,
                f2: h,
            },
            PenetrationProfile::Gradient => ProfileMoments {
                f0: 0.0,
                f1: h * h / 6.0,
                f2: h / 3.0,
            },
        }
    }
}

/// Light-to-strain response: eps*(ζ) = I f(ζ) (ε∥ n⊗n + ε⊥ (1 - n⊗n)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    pub strain_parallel: f64,
    pub strain_perpendicular: f64,
    pub profile: PenetrationProfile,
}

/// Eigen stress resultants of one element at unit illumination, in the element's local axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EigenResultants {
    /// N* = ∫ C ε* dζ (Voigt)
    pub membrane: Vector3<f64>,
    /// M* = ∫ C ε* ζ dζ (Voigt)
    pub bending: Vector3<f64>,
    /// ½ ∫ ε*·C ε* dζ per unit area (energy constant)
    pub energy_density: f64,
}

impl Actuation {
    /// In-plane strain tensor ε̂ = ε∥ n⊗n + ε⊥ (I - n⊗n) in Voigt form (engineering shear),
    /// for a director n = (cos φ, sin φ) given in the element's local axes.
    pub fn strain_voigt(&self, director_local: [f64; 2]) -> Vector3<f64> {
        let [c, s] = director_local;
        let (ep, eq) = (self.strain_parallel, self.strain_perpendicular);
        let exx = ep * c * c + eq * (1.0 - c * c);
        let eyy = ep * s * s + eq * (1.0 - s * s);
        let exy = (ep - eq) * c * s;
        Vector3::new(exx, eyy, 2.0 * exy)
    }

    /// N* = C ε̂ F0, M* = C ε̂ F1, energy ½ ε̂·C ε̂ F2 (SPEC §1 resultants, closed form).
    pub fn resultants(
        &self,
        material: &Material,
        thickness: f64,
        director_local: [f64; 2],
    ) -> EigenResultants {
        let c = material.plane_stress();
        let e = self.strain_voigt(director_local);
        let m = self.profile.moments(thickness);
        let ce = c * e;
        EigenResultants {
            membrane: ce * m.f0,
            bending: ce * m.f1,
            energy_density: 0.5 * e.dot(&ce) * m.f2,
        }
    }

    /// Exact free curvature of a ν = 0 strip lit along its director with ε⊥ = 0:
    /// κ = -(12/h³) ∫ ε* ζ dζ = -(12/h³) ε∥ F1 (positive: bends toward the lit face).
    pub fn strip_curvature(&self, thickness: f64) -> f64 {
        -12.0 / thickness.powi(3) * self.strain_parallel * self.profile.moments(thickness).f1
    }

    /// Mean membrane strain of such a strip: ε0 = ε∥ F0 / h.
    pub fn strip_mean_strain(&self, thickness: f64) -> f64 {
        self.strain_parallel * self.profile.moments(thickness).f0 / thickness
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(f: impl Fn(f64) -> f64, h: f64) -> f64 {
        // composite Simpson, 20000 panels
        let n = 20000;
        let dz = h / n as f64;
        let mut s = 0.0;
        for i in 0..=n {
            let z = -h / 2.0 + i as f64 * dz;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += w * f(z);
        }
        s * dz / 3.0
    }

    #[test]
    fn closed_form_moments_match_quadrature() {
        let h = 1.3;
        for (p, f) in [
            (
                PenetrationProfile::Exponential {
                    penetration_depth: 0.1,
                },
                Box::new(move |z: f64| (-(h / 2.0 - z) / 0.1).exp()) as Box<dyn Fn(f64) -> f64>,
            ),
            (
                PenetrationProfile::Exponential {
                    penetration_depth: 2.0,
                },
                Box::new(move |z: f64| (-(h / 2.0 - z) / 2.0).exp()),
            ),
            (PenetrationProfile::Linear, Box::new(move |z| 0.5 + z / h)),
            (PenetrationProfile::Uniform, Box::new(|_| 1.0)),
            (PenetrationProfile::Gradient, Box::new(move |z| 2.0 * z / h)),
        ] {
            let m = p.moments(h);
            let f0 = quad(&f, h);
            let f1 = quad(|z| f(z) * z, h);
            let f2 = quad(|z| f(z) * f(z), h);
            assert!((m.f0 - f0).abs() < 1e-10, "{p:?} F0 {} vs {f0}", m.f0);
            assert!((m.f1 - f1).abs() < 1e-10, "{p:?} F1 {} vs {f1}", m.f1);
            assert!((m.f2 - f2).abs() < 1e-10, "{p:?} F2 {} vs {f2}", m.f2);
        }
    }

    #[test]
    fn director_rotation_of_strain() {
        let a = Actuation {
            strain_parallel: -0.1,
            strain_perpendicular: 0.05,
            profile: PenetrationProfile::Uniform,
        };
        let e = a.strain_voigt([1.0, 0.0]);
        assert_eq!(e, Vector3::new(-0.1, 0.05, 0.0));
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let e = a.strain_voigt([s, s]);
        // tensor: mean -0.025 on the diagonal, off-diagonal (ε∥-ε⊥)/2 = -0.075 -> γ = -0.15
        assert!((e[0] + 0.025).abs() < 1e-15 && (e[1] + 0.025).abs() < 1e-15);
        assert!((e[2] + 0.15).abs() < 1e-15);
    }
}
