//! The result files of the thermal route (docs/design-files.md, "thermal" and "Output
//! (`sweep`)"): the `thermal` object that simulate adds to result.json for a thermal design,
//! and sweep.csv, one row per value of a swept field.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use lce_designfile::build::Built;
use lce_designfile::thermal::route::{Route, TemperatureRange, Temperatures};
use lce_fem::model::ShellState;
use serde::Serialize;

/// The fields a thermal design adds to simulate's result.json: `{"thermal": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThermalFields {
    pub thermal: ThermalSummary,
    /// The heat history of a transient design (absent for the steady state).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transient: Option<TransientSummary>,
}

/// `transient` of result.json: the heat history that ends at the written state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientSummary {
    /// The time reached (s): the last output time whose equilibrium converged.
    pub time: f64,
    /// The design's span (s).
    pub duration: f64,
    /// Δt (s) and the steps taken.
    pub step: f64,
    pub steps: usize,
    /// `backward_euler` or `crank_nicolson`.
    pub scheme: &'static str,
    /// The output times written to transient.csv.
    pub outputs: usize,
}

/// `thermal` of result.json: the heat solve's source, balance and temperatures (SI: W, K).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThermalSummary {
    /// `thermal.heat.power` (W) or `thermal.heat.intensity` (W/m²): which one the design gives.
    pub source: &'static str,
    /// Its value.
    pub incident: f64,
    /// Σ of the lit cells' absorbed power (W).
    pub absorbed_power: f64,
    /// ∫ 2h_c (T − T∞) dA (W).
    pub convected_power: f64,
    /// The heat conducted out through the fixed temperatures (W).
    pub fixed_power: f64,
    pub reference_temperature: f64,
    /// min and max over the nodes, the area-weighted mean (K).
    pub temperature: TemperatureStats,
    /// The temperature at each probe's node (K).
    pub probe_temperatures: BTreeMap<String, f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TemperatureStats {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
}

impl From<TemperatureRange> for TemperatureStats {
    fn from(r: TemperatureRange) -> Self {
        TemperatureStats {
            min: r.min,
            max: r.max,
            mean: r.mean,
        }
    }
}

impl ThermalFields {
    /// The fields of `route` at the incident power or intensity `incident`, whose heat solve
    /// gave `t`.
    pub fn new(route: &Route, incident: f64, t: &Temperatures) -> ThermalFields {
        let areas = route.built.model.mesh.cell_areas();
        ThermalFields {
            thermal: ThermalSummary {
                source: route.source_field(),
                incident,
                absorbed_power: t.balance.absorbed,
                convected_power: t.balance.convected,
                fixed_power: t.balance.through_fixed,
                reference_temperature: route.reference_temperature,
                temperature: t.range(&areas).into(),
                probe_temperatures: route
                    .built
                    .probes
                    .iter()
                    .map(|p| (p.name.clone(), t.nodal[p.node]))
                    .collect(),
            },
            transient: None,
        }
    }
}

/// The in-plane angle (degrees, counter-clockwise about z) by which the segment from one probe
/// to another has turned at `state` from the reference.
pub fn turn_angle_deg(built: &Built, state: &ShellState, from: usize, to: usize) -> f64 {
    let (a, b) = (&built.probes[from], &built.probes[to]);
    let r = [
        b.reference[0] - a.reference[0],
        b.reference[1] - a.reference[1],
    ];
    let (pa, pb) = (state.positions[a.node], state.positions[b.node]);
    let d = [pb[0] - pa[0], pb[1] - pa[1]];
    let turn = (r[0] * d[1] - r[1] * d[0]).atan2(r[0] * d[0] + r[1] * d[1]);
    turn.to_degrees()
}

/// One converged point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    pub value: f64,
    /// Each probe's deformed position, in the order of [`SweepTable::probes`].
    pub positions: Vec<[f64; 3]>,
    /// Each probe's displacement.
    pub displacements: Vec<[f64; 3]>,
    /// The turn of the angle segment (degrees), when the sweep has one.
    pub angle_deg: Option<f64>,
    /// The temperatures and absorbed power (W) of a thermal design.
    pub thermal: Option<(TemperatureStats, f64)>,
    pub newton_iterations: usize,
}

impl SweepRow {
    /// The row of `value` at `state`: the probes of `built`, the turn of the probes
    /// `angle` = (from, to) if any, and the temperatures of a thermal design.
    pub fn new(
        value: f64,
        built: &Built,
        state: &ShellState,
        angle: Option<(usize, usize)>,
        thermal: Option<&ThermalFields>,
        newton_iterations: usize,
    ) -> SweepRow {
        let positions: Vec<[f64; 3]> = built
            .probes
            .iter()
            .map(|p| {
                let x = state.positions[p.node];
                [x[0], x[1], x[2]]
            })
            .collect();
        let displacements = built
            .probes
            .iter()
            .zip(&positions)
            .map(|(p, x)| [0, 1, 2].map(|k| x[k] - p.reference[k]))
            .collect();
        SweepRow {
            value,
            positions,
            displacements,
            angle_deg: angle.map(|(a, b)| turn_angle_deg(built, state, a, b)),
            thermal: thermal.map(|f| (f.thermal.temperature, f.thermal.absorbed_power)),
            newton_iterations,
        }
    }
}

/// sweep.csv: the swept field, the probes' names and the converged points in order.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    pub field: String,
    pub probes: Vec<String>,
    /// The names of the angle segment's probes, when the sweep has one.
    pub angle: Option<(String, String)>,
    pub thermal: bool,
    pub rows: Vec<SweepRow>,
}

impl SweepTable {
    /// The header and one line per row: `value`, then per probe P `P_x, P_y, P_z, P_ux,
    /// P_uy, P_uz`, then `angle_deg` (with an angle), `t_min, t_max, t_mean,
    /// absorbed_power` (a thermal design), and `newton_iterations`. Numbers in the shortest
    /// form that reads back to the same value.
    pub fn csv(&self) -> String {
        self.csv_named("value")
    }

    /// The same table with `first` as the first column's name (`time` for a transient
    /// history).
    pub fn csv_named(&self, first: &str) -> String {
        let mut s = String::from(first);
        for p in &self.probes {
            for c in ["x", "y", "z", "ux", "uy", "uz"] {
                let _ = write!(s, ",{p}_{c}");
            }
        }
        if self.angle.is_some() {
            s.push_str(",angle_deg");
        }
        if self.thermal {
            s.push_str(",t_min,t_max,t_mean,absorbed_power");
        }
        s.push_str(",newton_iterations\n");
        for r in &self.rows {
            let _ = write!(s, "{}", r.value);
            for (x, u) in r.positions.iter().zip(&r.displacements) {
                for v in x.iter().chain(u) {
                    let _ = write!(s, ",{v}");
                }
            }
            if let Some(a) = r.angle_deg {
                let _ = write!(s, ",{a}");
            }
            if let Some((t, p)) = &r.thermal {
                let _ = write!(s, ",{},{},{},{p}", t.min, t.max, t.mean);
            }
            let _ = writeln!(s, ",{}", r.newton_iterations);
        }
        s
    }
}
