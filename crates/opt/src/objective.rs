//! Objectives of the illumination design problem as functions of the equilibrium state
//! (docs/theory.md §8), each with its exact gradient over the equations for the adjoint.

use lce_fem::model::{ShellModel, ShellState};
use lce_fem::sensitivity::add_node_translation_gradient;

/// A function J(u) of the equilibrium state, to be minimised.
#[derive(Debug, Clone, PartialEq)]
pub enum Objective {
    /// J = |x_p - x_target|² / L² for the probe node p (position control).
    Position {
        node: usize,
        target: [f64; 3],
        length: f64,
    },
    /// J = -(1/n) Σ_n d·(x_n - X_n) / L: maximise the mean displacement of an edge along the
    /// unit direction d (tip displacement), scaled by the length L.
    TipDisplacement {
        nodes: Vec<usize>,
        direction: [f64; 3],
        length: f64,
    },
}

impl Objective {
    /// Value J and ∂J/∂u over the model's equations.
    pub fn evaluate(&self, model: &ShellModel, state: &ShellState) -> (f64, Vec<f64>) {
        let mut g = vec![0.0; model.n_equations];
        match self {
            Objective::Position {
                node,
                target,
                length,
            } => {
                let x = state.positions[*node];
                let d = [x[0] - target[0], x[1] - target[1], x[2] - target[2]];
                let l2 = length * length;
                let j = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / l2;
                add_node_translation_gradient(
                    model,
                    *node,
                    [2.0 * d[0] / l2, 2.0 * d[1] / l2, 2.0 * d[2] / l2],
                    &mut g,
                );
                (j, g)
            }
            Objective::TipDisplacement {
                nodes,
                direction,
                length,
            } => {
                let n = nodes.len() as f64;
                let norm =
                    (direction[0].powi(2) + direction[1].powi(2) + direction[2].powi(2)).sqrt();
                let d = direction.map(|v| v / norm);
                let mut j = 0.0;
                for &node in nodes {
                    let u = state.displacement(&model.mesh, node);
                    j -= (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / (n * length);
                    add_node_translation_gradient(
                        model,
                        node,
                        d.map(|v| -v / (n * length)),
                        &mut g,
                    );
                }
                (j, g)
            }
        }
    }

    /// For a position objective, the distance to the target relative to L,
    /// |x_p − x*| / L = √J (its minimum 0 is known, so reaching it is a stopping criterion);
    /// None for objectives without a known minimum.
    pub fn relative_distance(&self, value: f64) -> Option<f64> {
        match self {
            Objective::Position { .. } => Some(value.max(0.0).sqrt()),
            Objective::TipDisplacement { .. } => None,
        }
    }

    /// The quantity a user reads: the distance |x_p - target| = L √J or the mean
    /// displacement.
    pub fn reported(&self, value: f64) -> f64 {
        match self.relative_distance(value) {
            Some(d) => d * self.length(),
            None => -value * self.length(),
        }
    }

    /// The length scale L the objective is made dimensionless with.
    pub fn length(&self) -> f64 {
        match self {
            Objective::Position { length, .. } | Objective::TipDisplacement { length, .. } => {
                *length
            }
        }
    }
}

/// The distance |a − b| between two points, e.g. a probe's position and its target.
pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
