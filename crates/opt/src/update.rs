//! The design update of one optimiser iteration behind one trait: the responses of a design
//! (objective and constraints with their gradients) in, the new design variables out.
//! Implemented by MMA ([`Mma`], Svanberg 1987) and optimality criteria ([`Oc`], for a single
//! linear resource constraint); both keep ρ in [0, 1].

use crate::mma::{MmaSettings, MmaState};
use crate::oc::{oc_update, OcSettings};
use crate::OptError;

/// Objective f0 and constraints g_i ≤ 0 of a design, each with its gradient over ρ, as the
/// update rule sees them (already scaled).
#[derive(Debug, Clone, PartialEq)]
pub struct Responses {
    pub objective: f64,
    pub objective_gradient: Vec<f64>,
    /// g_i, feasible when ≤ 0.
    pub constraints: Vec<f64>,
    /// ∂g_i/∂ρ_e, m × n row-major.
    pub constraint_gradients: Vec<f64>,
}

/// What one update reports besides the new design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateStep {
    /// The KKT residual of the original problem at the design before the update (NaN for a
    /// rule that does not compute one).
    pub kkt_residual: f64,
}

/// One design update: overwrite `rho` with the next iterate.
pub trait DesignUpdate {
    fn update(&mut self, rho: &mut [f64], responses: &Responses) -> Result<UpdateStep, OptError>;
}

/// MMA with its asymptotes and multipliers in `state` (kept by the caller, e.g. in a
/// checkpoint).
pub struct Mma<'a> {
    pub state: &'a mut MmaState,
    pub settings: &'a MmaSettings,
}

impl DesignUpdate for Mma<'_> {
    fn update(&mut self, rho: &mut [f64], r: &Responses) -> Result<UpdateStep, OptError> {
        let n = rho.len();
        let (xmin, xmax) = (vec![0.0; n], vec![1.0; n]);
        let step = self.state.update(
            self.settings,
            rho,
            &xmin,
            &xmax,
            r.objective,
            &r.objective_gradient,
            &r.constraints,
            &r.constraint_gradients,
        )?;
        Ok(UpdateStep {
            kkt_residual: step.kkt_residual,
        })
    }
}

/// Optimality criteria for the first constraint only, linearised at the current design:
/// Σ_e dg_e ρ_e ≤ Σ_e dg_e ρ_e,k − g_k.
pub struct Oc {
    pub settings: OcSettings,
}

impl DesignUpdate for Oc {
    fn update(&mut self, rho: &mut [f64], r: &Responses) -> Result<UpdateStep, OptError> {
        let n = rho.len();
        let (xmin, xmax) = (vec![0.0; n], vec![1.0; n]);
        let v = &r.constraint_gradients[..n];
        let limit = v.iter().zip(rho.iter()).map(|(a, b)| a * b).sum::<f64>() - r.constraints[0];
        oc_update(
            &self.settings,
            rho,
            &xmin,
            &xmax,
            &r.objective_gradient,
            v,
            limit,
        )?;
        Ok(UpdateStep {
            kkt_residual: f64::NAN,
        })
    }
}
