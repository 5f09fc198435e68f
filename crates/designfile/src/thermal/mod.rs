//! The `thermal` section of a design file (docs/design-files.md, "thermal"): the thermal
//! route light → heat → nematic order → strain (docs/theory.md §10–12) in place of the
//! light's own strain (`actuation`).
//!
//! - [`Thermal`] and its parts are the serde types of the section;
//! - `check` validates them (pure, like `validate`);
//! - [`route`] builds the heat problem and the shell of a thermal design and solves the
//!   temperature of an absorbed power, one factorisation for any number of powers;
//! - [`field`] sets one scalar field of a design's JSON by its dotted path (a sweep's
//!   variable).
//!
//! **Units.** The section is in SI: kelvin, watts, metres (W/(m K), W/(m² K), W/m²). The
//! geometry stays in the design's length unit, named by `length_unit` (its size in metres
//! s); the heat problem is solved in design lengths with k s, h_c s², I s² (W per design
//! length and K), so that temperatures and powers are the SI ones.

mod check;
mod describe;
pub mod field;
pub mod history;
pub mod route;

pub(crate) use check::check;
pub(crate) use describe::describe;

use serde::{Deserialize, Deserializer, Serialize};

use crate::schema::{absent_angle, Actuation, Design, Profile};

/// A thermal design as read: its absent `actuation` becomes the zero strain with the thermal
/// director (`thermal.director_deg`), so that everything that reads a design's director,
/// supports and probes reads a thermal design alike. Any other design is returned as it is.
pub(crate) fn with_director(mut design: Design) -> Design {
    if let (Some(t), false) = (&design.thermal, design.actuation.given) {
        design.actuation.director_deg = t.director_deg;
    }
    design
}

/// `actuation` is absent from a thermal design (docs/design-files.md, "thermal").
impl Default for Actuation {
    /// The actuation of a design that gives none (a thermal design): no strain, no director.
    fn default() -> Self {
        Actuation {
            strain_parallel: 0.0,
            strain_perpendicular: 0.0,
            director_deg: absent_angle(),
            director: None,
            director_file: None,
            profile: Profile::Uniform {},
            given: false,
            cell_directors: Default::default(),
        }
    }
}

impl Actuation {
    pub fn is_absent(&self) -> bool {
        !self.given
    }
}

/// The `actuation` of a design file that gives one.
pub(crate) fn given_actuation<'de, D: Deserializer<'de>>(d: D) -> Result<Actuation, D::Error> {
    let mut a = Actuation::deserialize(d)?;
    a.given = true;
    Ok(a)
}

/// The `thermal` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thermal {
    /// The length unit of the design's geometry.
    pub length_unit: LengthUnit,
    /// The director's (print direction's) angle from x in the xy plane, degrees.
    pub director_deg: f64,
    /// The director per cell instead, where the mesh has one (absent: `director_deg`
    /// everywhere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub director: Option<ThermalDirector>,
    /// The director per element from a file instead, relative to the design's folder: the
    /// CSV of `actuation.director_file` (`element,dx,dy,dz`, each direction projected on its
    /// element's plane), read into the design's cell directors by the resolution stage.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub director_file: Option<std::path::PathBuf>,
    /// T_ref (K): the temperature at which the sheet is stress free.
    pub reference_temperature: f64,
    pub order: Order,
    pub stretch: Stretch,
    pub heat: Heat,
    /// The heat history from T∞ after the light is switched on, instead of the steady state
    /// (absent: steady).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transient: Option<Transient>,
    /// The temperature through the thickness (absent: uniform).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<ThicknessProfile>,
}

impl Thermal {
    /// The transient part and the volumetric heat capacity ρc (J/(m³ K)) it needs, if the
    /// section has one (validation requires the density and specific heat with it).
    pub fn transient_heat(&self) -> Option<(&Transient, f64)> {
        let tr = self.transient.as_ref()?;
        Some((tr, self.heat.density? * self.heat.specific_heat?))
    }
}

/// The transient heat problem ρc h ∂T/∂t + K T = f (docs/theory.md §12): the light switched
/// on at t = 0 at the incident power, the sheet at the ambient temperature then, and the
/// shell's quasi-static equilibrium at the output times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transient {
    /// The time span (s).
    pub duration: f64,
    /// Equal time steps over the span.
    pub steps: usize,
    /// The time scheme.
    #[serde(default)]
    pub scheme: TransientScheme,
    /// Output times, equally spaced over the span (the last at `duration`), each with an
    /// equilibrium of the shell.
    pub outputs: usize,
}

/// The one-step θ scheme of the transient heat problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TransientScheme {
    /// θ = 1.
    #[default]
    BackwardEuler,
    /// θ = ½.
    CrankNicolson,
}

impl TransientScheme {
    /// The scheme's name in the design file.
    pub fn name(self) -> &'static str {
        match self {
            TransientScheme::BackwardEuler => "backward_euler",
            TransientScheme::CrankNicolson => "crank_nicolson",
        }
    }
}

/// The temperature through the thickness about the cell's mid-surface temperature T_c
/// (docs/theory.md §11, `lce_fem::thermal::ThermalSource`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ThicknessProfile {
    /// T(ζ) = T_c through the thickness.
    Uniform {},
    /// T(ζ) = T_ref + (T_c − T_ref)(1 + g ζ/h): the lit face ζ = +h/2 runs g (T_c − T_ref)
    /// hotter than the dark face, integrated over `points` Gauss–Legendre layers.
    Linear {
        face_difference: f64,
        #[serde(default = "default_thickness_points")]
        points: usize,
    },
}

/// The Gauss–Legendre layers of a linear profile when the file gives none.
pub const DEFAULT_THICKNESS_POINTS: usize = 8;

fn default_thickness_points() -> usize {
    DEFAULT_THICKNESS_POINTS
}

/// A director field of the mesh (docs/design-files.md, "thermal", `director`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThermalDirector {
    /// Each wall triangle of a honeycomb along its wall
    /// (`lce_fem::mesh::Mesh::honeycomb_with_directors`), the solid cells at `director_deg`.
    AlongWalls,
}

/// The design's length unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LengthUnit {
    M,
    Cm,
    Mm,
    Um,
    In,
}

impl LengthUnit {
    /// The unit's name in the design file.
    pub fn name(self) -> &'static str {
        match self {
            LengthUnit::M => "m",
            LengthUnit::Cm => "cm",
            LengthUnit::Mm => "mm",
            LengthUnit::Um => "um",
            LengthUnit::In => "in",
        }
    }

    /// The unit's length in metres.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Cm => 1e-2,
            LengthUnit::Mm => 1e-3,
            LengthUnit::Um => 1e-6,
            LengthUnit::In => 0.0254,
        }
    }
}

/// The order law Q(T) (docs/theory.md §10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Order {
    /// Landau–de Gennes of its coefficients A₀, B, C and the supercooling limit T_s.
    Landau {
        a0: f64,
        b: f64,
        c: f64,
        t_s: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        smoothing: Option<f64>,
    },
    /// Landau–de Gennes from the clearing temperature T_ni, the supercooling limit T_s and
    /// the order Q_ni at the jump.
    Transition {
        t_ni: f64,
        t_s: f64,
        q_ni: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        smoothing: Option<f64>,
    },
    /// The second-order law (B = 0): Q = √(A₀(T_s − T)/C) below T_s.
    SecondOrder { a0: f64, c: f64, t_s: f64 },
}

impl Order {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Order::Landau { .. } => "landau",
            Order::Transition { .. } => "transition",
            Order::SecondOrder { .. } => "second_order",
        }
    }

    /// The smoothing width w (K) of the jump, if any.
    pub fn smoothing(&self) -> Option<f64> {
        match self {
            Order::Landau { smoothing, .. } | Order::Transition { smoothing, .. } => *smoothing,
            Order::SecondOrder { .. } => None,
        }
    }
}

/// The stretch law λ(Q) (docs/theory.md §11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Stretch {
    /// λ = Q + 1.
    QPlusOne {},
    /// λ = slope Q + offset.
    Linear { slope: f64, offset: f64 },
    /// λ = ((1 + 2Q)/(1 − Q))^{1/3}.
    FreelyJointedChain {},
}

impl Stretch {
    pub fn kind_name(&self) -> &'static str {
        match self {
            Stretch::QPlusOne {} => "q_plus_one",
            Stretch::Linear { .. } => "linear",
            Stretch::FreelyJointedChain {} => "freely_jointed_chain",
        }
    }
}

/// The steady heat problem on the mid-surface (docs/theory.md §12), SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Heat {
    /// k, W/(m K).
    pub conductivity: f64,
    /// h_c of each face, W/(m² K).
    pub film_coefficient: f64,
    /// T∞, K.
    pub ambient: f64,
    /// The fraction of the incident light absorbed, in [0, 1].
    pub absorptance: f64,
    /// The incident power P (W), spread over the lit cells by area × level.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power: Option<f64>,
    /// The incident intensity I (W/m²) on the lit cells, times their level.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intensity: Option<f64>,
    /// Temperatures held on named node sets (default none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fixed: Vec<FixedTemperature>,
    /// ρ, kg/m³ (the transient problem's heat capacity ρc).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// c, J/(kg K).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specific_heat: Option<f64>,
}

/// A temperature (K) held on the nodes of a named node set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedTemperature {
    pub set: String,
    pub temperature: f64,
}
