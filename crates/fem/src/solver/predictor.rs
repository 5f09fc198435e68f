//! The second-order predictor of warm starts (docs/theory.md §6) and the memory it carries
//! from one warm start to the next.

use crate::linear::SparseSolver;
use crate::nonlinear::{norm, NonlinearProblem};

use super::Newton;

/// What the last warm start learned about its predictor's error, for the next one
/// (docs/theory.md §6): the part of the converged state that the first-order predictor
/// missed, Σ of the Newton corrections after it (plus the part of this memory that was
/// applied), and the norm of the predictor step that missed it.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictorMemory {
    pub correction: Vec<f64>,
    pub step_norm: f64,
}

impl PredictorMemory {
    /// Add a correction made after the predictor (a Newton step or secant steps).
    pub(super) fn add(&mut self, v: &[f64]) {
        for (a, d) in self.correction.iter_mut().zip(v) {
            *a += d;
        }
    }
}

/// Residual norms after the last warm start's predictor, relative to the reference force:
/// the first-order step alone, and with the remembered second-order correction added.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictorCheck {
    pub first_order: f64,
    pub corrected: f64,
}

impl<L: SparseSolver> Newton<L> {
    /// The second-order predictor of a warm start (docs/theory.md §6). The first-order
    /// predictor u₀ + d (d = −K₀⁻¹ r(u₀), K₀ the previous design's tangent) misses the
    /// equilibrium by a term quadratic in the design change. The last warm start measured
    /// that term as the sum e of its Newton corrections; with a step of similar direction or
    /// its reverse (MMA steps either continue or oscillate) the new term is about
    /// c e, c = (|d|/|d_prev|)². Both u₀ + d and u₀ + d + c e are evaluated (two
    /// residual-only assemblies) and the one with the smaller residual is kept. Returns
    /// the chosen state and the part of the memory it applied (zero or c e).
    pub(super) fn second_order_predictor<P: NonlinearProblem>(
        &mut self,
        problem: &mut P,
        first_order: P::State,
        delta: &[f64],
        lambda: f64,
        reference: f64,
    ) -> (P::State, Vec<f64>) {
        self.last_predictor = None;
        let zero = vec![0.0; delta.len()];
        let Some(m) = self.predictor_memory.take() else {
            return (first_order, zero);
        };
        if m.correction.len() != delta.len() || m.step_norm.is_nan() || m.step_norm <= 0.0 {
            return (first_order, zero);
        }
        let c = (norm(delta) / m.step_norm).powi(2);
        let mut corrected = first_order.clone();
        problem.update(&mut corrected, &m.correction, c);
        let ra = norm(&problem.evaluate(&first_order, lambda, false).residual);
        let rb = norm(&problem.evaluate(&corrected, lambda, false).residual);
        self.last_predictor = Some(PredictorCheck {
            first_order: ra / reference,
            corrected: rb / reference,
        });
        if rb < ra {
            (corrected, m.correction.iter().map(|v| c * v).collect())
        } else {
            (first_order, zero)
        }
    }
}
