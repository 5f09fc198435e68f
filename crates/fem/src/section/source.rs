//! Strain sources: the spontaneous strain of a per-element field value and its eigen stress
//! resultants (docs/theory.md §2).

use std::fmt;

use nalgebra::Vector3;

use super::{EigenResultants, ElementAxes, SectionLaw};

/// The source of an element's spontaneous strain: it turns the element's field value s (the
/// illumination level times the load factor today; a temperature next) into its eigen
/// resultants N*, M* and energy constant, in the element's local axes.
///
/// Implementations: [`Actuation`] (light). The element response and the adjoint
/// sensitivity (`lce_fem::sensitivity`) reach the source only through this trait.
pub trait StrainSource: fmt::Debug + Send + Sync {
    /// N*(s), M*(s) and the energy constant at field value `value`, through `section`.
    fn resultants(
        &self,
        section: &dyn SectionLaw,
        axes: &ElementAxes,
        value: f64,
    ) -> EigenResultants;

    /// Their derivatives with respect to the field value at `value`: ∂N*/∂s, ∂M*/∂s and
    /// the derivative of the energy constant.
    fn resultants_derivative(
        &self,
        section: &dyn SectionLaw,
        axes: &ElementAxes,
        value: f64,
    ) -> EigenResultants;

    /// Whether N* and M* are proportional to the field value and the energy constant to its
    /// square. The elements of a linear source evaluate the resultants once at s = 1 and
    /// scale their equivalent nodal force (`lce_fem::eigen::EigenLoad`); those of any other
    /// source evaluate them at every s.
    fn is_linear(&self) -> bool;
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

/// Light-to-strain response: ε*(ζ) = I f(ζ) (ε∥ n⊗n + ε⊥ (1 - n⊗n)), I the field value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    pub strain_parallel: f64,
    pub strain_perpendicular: f64,
    pub profile: PenetrationProfile,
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

    /// Resultants at unit illumination: those of ε̂ with the profile's moments F0, F1, F2.
    fn unit_resultants(&self, section: &dyn SectionLaw, axes: &ElementAxes) -> EigenResultants {
        let e = self.strain_voigt(axes.director);
        let m = self.profile.moments(section.thickness());
        section.eigen_resultants(axes, &e, &m)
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

/// The light route is linear in the illumination I: N*(I) = I N*(1), M*(I) = I M*(1), and
/// the energy constant I² U*(1).
impl StrainSource for Actuation {
    fn resultants(
        &self,
        section: &dyn SectionLaw,
        axes: &ElementAxes,
        value: f64,
    ) -> EigenResultants {
        let unit = self.unit_resultants(section, axes);
        EigenResultants {
            membrane: unit.membrane * value,
            bending: unit.bending * value,
            energy_density: unit.energy_density * (value * value),
        }
    }

    fn resultants_derivative(
        &self,
        section: &dyn SectionLaw,
        axes: &ElementAxes,
        value: f64,
    ) -> EigenResultants {
        let unit = self.unit_resultants(section, axes);
        EigenResultants {
            membrane: unit.membrane,
            bending: unit.bending,
            energy_density: 2.0 * value * unit.energy_density,
        }
    }

    fn is_linear(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::section::{Material, PlaneStressSection};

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

    #[test]
    fn light_resultants_are_linear_in_the_level() {
        let a = Actuation {
            strain_parallel: -0.1,
            strain_perpendicular: 0.03,
            profile: PenetrationProfile::Exponential {
                penetration_depth: 0.3,
            },
        };
        let section = PlaneStressSection {
            material: Material {
                young: 2.0,
                poisson: 0.3,
            },
            thickness: 1.3,
        };
        let axes = ElementAxes {
            director: [0.6, 0.8],
        };
        // at unit level: N* = C ε̂ F0, M* = C ε̂ F1, ½ ε̂·C ε̂ F2
        let unit = a.resultants(&section, &axes, 1.0);
        let e = a.strain_voigt(axes.director);
        let m = a.profile.moments(1.3);
        let ce = section.material.plane_stress() * e;
        assert_eq!(unit.membrane, ce * m.f0);
        assert_eq!(unit.bending, ce * m.f1);
        assert_eq!(unit.energy_density, 0.5 * e.dot(&ce) * m.f2);
        assert!(a.is_linear());
        // the derivative matches central differences of the resultants
        let (s, h) = (0.4, 1e-6);
        let d = a.resultants_derivative(&section, &axes, s);
        let (p, q) = (
            a.resultants(&section, &axes, s + h),
            a.resultants(&section, &axes, s - h),
        );
        assert!(((p.membrane - q.membrane) / (2.0 * h) - d.membrane).norm() < 1e-9);
        assert!(((p.bending - q.bending) / (2.0 * h) - d.bending).norm() < 1e-9);
        let de = (p.energy_density - q.energy_density) / (2.0 * h);
        assert!((de - d.energy_density).abs() < 1e-9);
    }
}
