//! Photothermal heat conduction in the shell's mid-surface (docs/theory.md §12): absorbed
//! light heats the sheet, heat conducts in the surface and convects from both faces.
//!
//! ```text
//! ρc h ∂T/∂t − ∇·(k h ∇T) + 2h_c (T − T∞) = q   on the mid-surface S,
//! T = T_p on the fixed node sets,   k h ∂T/∂ν = 0 on the rest of the boundary,
//! ```
//!
//! with q the absorbed power per unit area, uniform over each design cell: a total power
//! spread over the lit cells by area × illumination level, or an intensity × absorptance ×
//! level ([`Absorption`]). The temperature is taken uniform through the thickness (a thin
//! sheet; the side edges do not convect). Linear P1 triangles on the mesh's triangles, each
//! with its own geometry in 3D ([`element`]), so curved meshes need no chart.
//!
//! [`SteadyHeat`] factorises K T = f once (LDLᵀ through `crate::linear`) and solves any
//! number of absorbed-power fields with it, and gives the exact adjoint of J(T(P)) with
//! respect to the cell powers by the transpose solve. [`TransientHeat`] steps ρc h ∂T/∂t by
//! backward Euler or Crank–Nicolson ([`TimeScheme`]) with one factorisation per time step
//! size.
//!
//! **Units.** Any consistent set. SI as the honeycomb report: W, m, K, s, so k in W/(m K),
//! h_c in W/(m² K), ρc in J/(m³ K), q in W/m². With the shipped designs' mm and N (energy mJ,
//! power mW): k in mW/(mm K) (numerically the same as W/(m K)), h_c in mW/(mm² K)
//! (10⁻³ × the value in W/(m² K)), ρc in mJ/(mm³ K) (10⁻⁶ × the value in J/(m³ K)),
//! intensity in mW/mm² (10⁻³ × W/m²).

use thiserror::Error;

use crate::error::{FemError, LinearError};

pub mod element;
mod model;
mod steady;
mod transient;

pub use element::HeatTriangle;
pub use model::HeatModel;
pub use steady::SteadyHeat;
pub use transient::{TimeScheme, TransientHeat};

/// Why a heat problem cannot be built or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HeatError {
    #[error("{parameter} must be {allowed} (got {value})")]
    OutOfRange {
        parameter: &'static str,
        allowed: &'static str,
        value: f64,
    },
    #[error("fixed temperature {set}: node {node} is not in the mesh ({count} nodes)")]
    NodeOutOfRange {
        set: usize,
        node: usize,
        count: usize,
    },
    #[error("node {node} is given two fixed temperatures, {first} and {second}")]
    ConflictingTemperature {
        node: usize,
        first: f64,
        second: f64,
    },
    #[error("triangle {triangle} has no area")]
    DegenerateTriangle { triangle: usize },
    #[error("with no convection (h_c = 0) and no fixed temperature the steady temperature is not determined")]
    Unconstrained,
    #[error("every node has a fixed temperature: there is nothing to solve")]
    NothingFree,
    #[error("{what} has {got} entries but the heat model has {expected}")]
    Length {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("with no illumination anywhere the total power {power} cannot be absorbed")]
    NothingLit { power: f64 },
    #[error("linear solver: {0}")]
    Linear(#[from] LinearError),
}

/// A heat solve inside a shell computation: a failed linear solve is a failed solve
/// (`FemError::LinearSolver`), anything else a value the heat problem cannot take
/// (`FemError::InvalidModel`, bad input).
impl From<HeatError> for FemError {
    fn from(e: HeatError) -> Self {
        match e {
            HeatError::Linear(l) => FemError::from(l),
            other => FemError::InvalidModel(format!("heat problem: {other}")),
        }
    }
}

/// The sheet's conduction and convection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conduction {
    /// Thermal conductivity k (> 0).
    pub conductivity: f64,
    /// Sheet thickness h (> 0).
    pub thickness: f64,
    /// Film coefficient h_c of each face (≥ 0): 2h_c per unit mid-surface area.
    pub film_coefficient: f64,
    /// Ambient temperature T∞.
    pub ambient: f64,
}

impl Conduction {
    fn validate(&self) -> Result<(), HeatError> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        check(
            "conductivity k",
            "> 0 and finite",
            self.conductivity,
            positive,
        )?;
        check("thickness h", "> 0 and finite", self.thickness, positive)?;
        check(
            "film coefficient h_c",
            ">= 0 and finite",
            self.film_coefficient,
            |v| v >= 0.0 && v.is_finite(),
        )?;
        check(
            "ambient temperature",
            "finite",
            self.ambient,
            f64::is_finite,
        )
    }
}

fn check(
    parameter: &'static str,
    allowed: &'static str,
    value: f64,
    ok: impl Fn(f64) -> bool,
) -> Result<(), HeatError> {
    if ok(value) {
        Ok(())
    } else {
        Err(HeatError::OutOfRange {
            parameter,
            allowed,
            value,
        })
    }
}

/// A temperature held on a set of nodes (a node set of the mesh).
#[derive(Debug, Clone, PartialEq)]
pub struct FixedTemperature {
    pub nodes: Vec<usize>,
    pub temperature: f64,
}

/// How much light each design cell absorbs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Absorption<'a> {
    /// A total power P spread by area × level: P_c = P A_c ℓ_c / Σ_e A_e ℓ_e.
    TotalPower { power: f64, levels: &'a [f64] },
    /// An intensity I (power per area) of which the fraction α (the absorptance) is absorbed:
    /// P_c = I α ℓ_c A_c.
    Intensity {
        intensity: f64,
        absorptance: f64,
        levels: &'a [f64],
    },
}

/// Where the absorbed power goes: absorbed = convected + through_fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatBalance {
    /// Σ_c P_c.
    pub absorbed: f64,
    /// ∫ 2h_c (T − T∞) dA from both faces.
    pub convected: f64,
    /// Σ_p (f − K T)_p over the fixed nodes: the heat conducted out through them (negative
    /// where they feed heat in).
    pub through_fixed: f64,
}
