//! Section laws: the stiffness of an element's section and the resultants of a spontaneous
//! strain (docs/theory.md §2).

use std::fmt;

use nalgebra::{Matrix3, Vector3};

use super::{EigenResultants, ElementAxes, ProfileMoments};

/// Section stiffness of one element in its local axes (Voigt [xx, yy, xy], engineering shear).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionStiffness {
    /// Membrane stiffness A (N = A e).
    pub membrane: Matrix3<f64>,
    /// Bending stiffness D (M = D κ); membrane and bending are uncoupled.
    pub bending: Matrix3<f64>,
    /// Shear modulus times thickness, the scale of the drilling penalty γ (docs/theory.md §5).
    pub drilling_shear: f64,
}

/// The constitutive law of a shell section, as the local linear element uses it
/// (docs/theory.md §5): U = ∫ ½eᵀAe + ½κᵀDκ − eᵀN* − κᵀM* dA.
///
/// Implementations: [`PlaneStressSection`]. A law whose stiffness depends on the director
/// (a nematic section) reads it from `axes`.
pub trait SectionLaw: fmt::Debug + Send + Sync {
    /// Section thickness h (> 0); the lit face is at ζ = +h/2.
    fn thickness(&self) -> f64;

    /// Membrane, bending and drilling stiffness of the element with local axes `axes`.
    fn stiffness(&self, axes: &ElementAxes) -> SectionStiffness;

    /// Eigen resultants of the spontaneous strain ε*(ζ) = ε̂ f(ζ), given ε̂ in Voigt form in
    /// the element's local axes and the thickness integrals F0, F1, F2 of f:
    /// N* = ∫ C ε* dζ, M* = ∫ C ε* ζ dζ and ½ ∫ ε*·C ε* dζ.
    fn eigen_resultants(
        &self,
        axes: &ElementAxes,
        strain: &Vector3<f64>,
        moments: &ProfileMoments,
    ) -> EigenResultants;
}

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

    /// G = E / (2(1 + ν)).
    pub fn shear_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
}

/// A homogeneous section of an isotropic plane-stress material: A = hC, D = h³C/12, no
/// coupling, and resultants N* = C ε̂ F0, M* = C ε̂ F1, energy ½ ε̂·C ε̂ F2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneStressSection {
    pub material: Material,
    pub thickness: f64,
}

impl SectionLaw for PlaneStressSection {
    fn thickness(&self) -> f64 {
        self.thickness
    }

    /// A = hC, D = h³C/12 and G h, whatever the director (isotropic material).
    fn stiffness(&self, _axes: &ElementAxes) -> SectionStiffness {
        let c = self.material.plane_stress();
        let h = self.thickness;
        SectionStiffness {
            membrane: c * h,
            bending: c * (h.powi(3) / 12.0),
            drilling_shear: self.material.shear_modulus() * h,
        }
    }

    /// N* = C ε̂ F0, M* = C ε̂ F1, energy ½ ε̂·C ε̂ F2 (closed form, C constant through the
    /// thickness).
    fn eigen_resultants(
        &self,
        _axes: &ElementAxes,
        strain: &Vector3<f64>,
        moments: &ProfileMoments,
    ) -> EigenResultants {
        let c = self.material.plane_stress();
        let ce = c * strain;
        EigenResultants {
            membrane: ce * moments.f0,
            bending: ce * moments.f1,
            energy_density: 0.5 * strain.dot(&ce) * moments.f2,
        }
    }
}
