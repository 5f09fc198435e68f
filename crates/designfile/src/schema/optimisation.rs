//! The optimisation sections of a design file (docs/design-files.md, "The optimisation
//! problem"): objective, design domain, constraints, filter and projection, optimizer.

use serde::{Deserialize, Serialize};

use super::{Edge, Vec3};

/// What the optimisation aims at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Objective {
    /// Minimise |x_probe - target|^2 / L^2.
    Position { probe: String, target: Vec3 },
    /// Maximise the mean displacement of an edge along `direction`.
    TipDisplacement { edge: Edge, direction: Vec3 },
    /// A sequence of targets, one pattern each, warm-started.
    Path {
        probe: String,
        targets: Vec<Vec3>,
        #[serde(default)]
        transition_penalty: f64,
    },
}

/// The cells an optimisation decides: those of the named element sets (Gmsh physical
/// surfaces, the honeycomb's `walls` or `solid`); every other cell keeps `outside_level`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    pub regions: Vec<String>,
    /// The fixed level of the cells outside the domain (default 0: dark).
    #[serde(default)]
    pub outside_level: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraints {
    /// S in sum(I_e A_e)/sum(A_e) <= S (the area limit; exactly one of this and
    /// `absorbed_power_max` is given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub illuminated_fraction_max: Option<f64>,
    /// P_max (W) in sum_c P_c <= P_max: the power budget of a thermal design, in place of
    /// the area limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub absorbed_power_max: Option<f64>,
    /// Optional bound on the non-discreteness 4/n sum I_e (1 - I_e) of the final pattern,
    /// imposed by MMA at the final beta (absent: no bound).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub non_discreteness_max: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Filter {
    /// Radius of the linear hat density filter.
    pub radius: f64,
    #[serde(default)]
    pub projection: Projection,
}

/// Smoothed Heaviside projection; beta is raised by continuation up to `beta_max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Projection {
    pub eta: f64,
    pub beta_max: f64,
}

impl Default for Projection {
    fn default() -> Self {
        Projection {
            eta: 0.5,
            beta_max: 16.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Optimizer {
    pub method: OptimizerMethod,
    pub max_iterations: usize,
    pub tolerance: f64,
    pub move_limit: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimizerMethod {
    Mma,
    Oc,
}
