//! Path tracing (docs/design-files.md, "The optimisation problem"): one pattern per target
//! of a path, pattern k warm-started from pattern k−1 (its design and its equilibrium; the β
//! continuation restarts), with the transition penalty γ Σ_e (ρ_e − ρ_{k−1,e})² added to the
//! position objective of target k.

use lce_fem::model::ShellState;

use crate::driver::DriverState;
use crate::objective::Objective;
use crate::problem::IlluminationProblem;
use crate::projection::Continuation;

/// A finished target as the next one starts from it.
pub struct Previous<'a> {
    pub rho: &'a [f64],
    pub illumination: &'a [f64],
    pub equilibrium: ShellState,
}

/// The driver state a target starts from: the previous target's design and equilibrium
/// (the β continuation restarts at its start: at the final β a discrete pattern has
/// vanishing projection slopes and could not move), or the uniform design ρ = S for the
/// first target.
pub fn start_of_target(
    previous: Option<Previous<'_>>,
    n: usize,
    fraction_max: f64,
    continuation: &Continuation,
) -> DriverState {
    match previous {
        None => DriverState::at_start(vec![fraction_max; n], continuation),
        Some(p) => {
            let mut s = DriverState::at_start(p.rho.to_vec(), continuation);
            s.warm_start = Some(p.equilibrium);
            s.prev_illumination = Some(p.illumination.to_vec());
            s
        }
    }
}

/// Aim the problem at `target` for the probe `node` (position objective with length L) and,
/// after the first target, penalise the change from the previous pattern `anchor` with
/// weight `gamma` (none when γ = 0).
pub fn aim_at_target(
    problem: &mut IlluminationProblem,
    node: usize,
    target: [f64; 3],
    length: f64,
    anchor: Option<&[f64]>,
    gamma: f64,
) {
    problem.objective = Objective::Position {
        node,
        target,
        length,
    };
    problem.transition = match (anchor, gamma > 0.0) {
        (Some(rho), true) => Some((rho.to_vec(), gamma)),
        _ => None,
    };
}

/// The mean change of the design from the previous pattern, Σ_e |ρ_e − ρ̂_e| / n.
pub fn pattern_change(rho: &[f64], anchor: &[f64]) -> f64 {
    rho.iter()
        .zip(anchor)
        .map(|(a, b)| (a - b).abs())
        .sum::<f64>()
        / rho.len() as f64
}
