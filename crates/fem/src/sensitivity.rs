//! Adjoint sensitivities of functions of the equilibrium state with respect to the
//! illumination levels, or whatever field the model's strain source reads (docs/theory.md §8).
//!
//! At equilibrium R(u(I), I) = 0, so for J(u): dJ/dI_e = -μᵀ ∂R/∂I_e with Kᵀ μ = ∂J/∂u. The
//! adjoint solve reuses the factorisation of the converged Newton iteration; with the
//! symmetric tangent the transpose solve is the same solve (the tangent is symmetric at
//! equilibrium under conservative loading).

use rayon::prelude::*;

use crate::assembly::gather_nodes;
use crate::corotational::Vec18;
use crate::error::FemError;
use crate::linear::{LinearSolver, SparseSolver};
use crate::model::{ShellModel, ShellState, NODE_DOFS};

/// ∂R/∂s_t for every triangle t at `state` and actuation scales `scales`: R depends on the
/// actuation scale s_t = λ I_cell of each element only through its own internal force,
/// ∂f_t/∂s_t = -Tᵀ Pᵀ Hᵀ ∂f̄*/∂s (∂f̄*/∂s from the model's strain source).
pub fn actuation_derivatives(model: &ShellModel, state: &ShellState, scales: &[f64]) -> Vec<Vec18> {
    model
        .elements
        .par_iter()
        .zip(scales)
        .map(|(el, &s)| {
            let (x, r) = gather_nodes(state, &el.nodes);
            el.actuation_derivative(&x, &r, s)
        })
        .collect()
}

/// Gradient dJ/dI (one entry per design cell) of a function J of the equilibrium state
/// under the levels `illumination` at load factor `load_factor`, given ∂J/∂u over the
/// equations. `linear` must hold the factorisation of the tangent at `state` (the last
/// Newton iteration).
pub fn illumination_gradient(
    model: &ShellModel,
    state: &ShellState,
    linear: &mut LinearSolver,
    illumination: &[f64],
    load_factor: f64,
    dj_du: &[f64],
) -> Result<Vec<f64>, FemError> {
    if illumination.len() != model.n_cells() {
        return Err(FemError::IlluminationLength {
            expected: model.n_cells(),
            got: illumination.len(),
        });
    }
    if !linear.is_factorized() {
        return Err(FemError::LinearSolver(
            "no tangent factorisation for the adjoint solve".into(),
        ));
    }
    let mut mu = dj_du.to_vec();
    linear.solve_transpose(&mut mu)?;
    let scales = model.element_scales(illumination, load_factor);
    let dfds = actuation_derivatives(model, state, &scales);
    let mut grad = vec![0.0; model.n_cells()];
    for (t, (el, d)) in model.elements.iter().zip(&dfds).enumerate() {
        let mut s = 0.0;
        for a in 0..18 {
            if let Some(eq) = model.equation[NODE_DOFS * el.nodes[a / 6] + a % 6] {
                s += mu[eq] * d[a];
            }
        }
        grad[model.mesh.triangle_cell[t]] -= load_factor * s;
    }
    Ok(grad)
}

/// Scatter ∂J/∂x_n (a 3-vector on the translations of node n) into an equation vector.
pub fn add_node_translation_gradient(
    model: &ShellModel,
    node: usize,
    g: [f64; 3],
    out: &mut [f64],
) {
    for k in 0..3 {
        if let Some(eq) = model.equation[NODE_DOFS * node + k] {
            out[eq] += g[k];
        }
    }
}
