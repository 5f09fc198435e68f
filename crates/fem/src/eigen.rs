//! The eigen load of one element as a function of its field value s (docs/theory.md §4–5):
//! the local equivalent nodal force f̄*(s) = ∫B_mᵀ dA N*(s) + ∫B_bᵀ dA M*(s) and the energy
//! constant U*(s) = A u*(s), from the element's strain source and section law.

use std::sync::Arc;

use crate::element::{EigenOperators, LocalShellTriangle, Vec18};
use crate::section::{EigenResultants, ElementAxes, SectionLaw, StrainSource};

/// How an element evaluates f̄*(s) and U*(s).
#[derive(Debug, Clone)]
pub enum EigenLoad {
    /// A source linear in its field value ([`StrainSource::is_linear`]):
    /// f̄*(s) = s f̄*(1), U*(s) = s² U*(1), with `force` = f̄*(1) and `energy` = U*(1).
    Linear { force: Vec18, energy: f64 },
    /// Any other source, whose resultants are evaluated at each s.
    Evaluated(Box<EvaluatedLoad>),
}

/// What an element of a nonlinear source keeps to evaluate its resultants at any s.
#[derive(Debug, Clone)]
pub struct EvaluatedLoad {
    source: Arc<dyn StrainSource>,
    section: Arc<dyn SectionLaw>,
    axes: ElementAxes,
    operators: EigenOperators,
    area: f64,
}

impl EvaluatedLoad {
    fn at(&self, s: f64) -> (Vec18, f64) {
        let r = self.source.resultants(&*self.section, &self.axes, s);
        element_load(&self.operators, self.area, &r)
    }
}

/// f̄* = ∫B_mᵀ dA N* + ∫B_bᵀ dA M* and U* = A u* of constant resultants on an element.
fn element_load(operators: &EigenOperators, area: f64, r: &EigenResultants) -> (Vec18, f64) {
    (
        operators.force(&r.membrane, &r.bending),
        r.energy_density * area,
    )
}

impl EigenLoad {
    /// The eigen load of `source` on the local element `local` with axes `axes`: for a
    /// linear source f̄*(1) and U*(1), evaluated once here.
    pub fn new(
        local: &LocalShellTriangle,
        axes: ElementAxes,
        section: &Arc<dyn SectionLaw>,
        source: &Arc<dyn StrainSource>,
    ) -> Self {
        if source.is_linear() {
            let unit = source.resultants(&**section, &axes, 1.0);
            let (force, energy) = element_load(&local.eigen, local.area, &unit);
            EigenLoad::Linear { force, energy }
        } else {
            EigenLoad::Evaluated(Box::new(EvaluatedLoad {
                source: Arc::clone(source),
                section: Arc::clone(section),
                axes,
                operators: local.eigen.clone(),
                area: local.area,
            }))
        }
    }

    /// No eigen load (f̄* = 0, U* = 0).
    pub fn none() -> Self {
        EigenLoad::Linear {
            force: Vec18::zeros(),
            energy: 0.0,
        }
    }

    /// The local force f̄ = K̄d̄ − f̄*(s) and energy Π = ½ d̄ᵀK̄d̄ − d̄ᵀf̄*(s) + U*(s), given the
    /// local deformation `d` and `kd` = K̄d̄.
    pub fn local_response(&self, d: &Vec18, kd: &Vec18, s: f64) -> (Vec18, f64) {
        match self {
            EigenLoad::Linear { force, energy } => (
                kd - force * s,
                0.5 * d.dot(kd) - s * d.dot(force) + s * s * energy,
            ),
            EigenLoad::Evaluated(load) => {
                let (force, energy) = load.at(s);
                (kd - force, 0.5 * d.dot(kd) - d.dot(&force) + energy)
            }
        }
    }

    /// ∂f̄*/∂s at field value s.
    pub fn force_derivative(&self, s: f64) -> Vec18 {
        match self {
            EigenLoad::Linear { force, .. } => *force,
            EigenLoad::Evaluated(load) => {
                let r = load
                    .source
                    .resultants_derivative(&*load.section, &load.axes, s);
                element_load(&load.operators, load.area, &r).0
            }
        }
    }
}
