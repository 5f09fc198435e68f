//! Result files of the commands: result.json (docs/design-files.md, "Output (`simulate`)"),
//! deformed.png, shape.vtu, design.json (a copy of the design file), and for optimisation
//! pattern.csv, pattern.png, history.csv, history.png. All written atomically.

use std::collections::BTreeMap;
use std::path::Path;

use lce_fem::model::ShellState;
use lce_fem::rotation::log_so3;
use lce_fem::solver::Equilibrium;
use lce_output::result::{
    self, MeshSummary, NewtonSummary, ProbeResult, ShapeResult, SolveFailure, Status, Timing,
};
use lce_output::vtu;
use serde::Serialize;

use crate::atomic;
use lce_designfile::{self as design, build};

/// design.json: a copy of the design file (its text as read), so that the output folder is
/// self-contained (`render DIR` takes the mesh from it).
pub fn write_design_copy(dir: &Path, design_text: &str) -> std::io::Result<()> {
    atomic::write_atomic(&dir.join("design.json"), design_text.as_bytes())
}

/// `probes` of result.json: each probe's node at the state.
fn probes(built: &build::Built, state: &ShellState) -> BTreeMap<String, ProbeResult> {
    built
        .probes
        .iter()
        .map(|p| {
            let x = state.positions[p.node];
            let probe = ProbeResult {
                reference: p.reference,
                position: [x[0], x[1], x[2]],
                displacement: [
                    x[0] - p.reference[0],
                    x[1] - p.reference[1],
                    x[2] - p.reference[2],
                ],
                node: p.node,
                warning: p.warning.clone(),
            };
            (p.name.clone(), probe)
        })
        .collect()
}

/// result.json of the equilibrium `eq` under the illumination `level`, with the command's
/// own fields `run`; its status and failure are the solve's (an optimisation sets its own).
pub fn shape_result<X>(
    d: &design::Design,
    built: &build::Built,
    level: &[f64],
    eq: &Equilibrium,
    command: &str,
    timing: Timing,
    run: X,
) -> ShapeResult<X> {
    let model = &built.model;
    let stats = build::pattern_stats(&model.mesh, level);
    ShapeResult {
        design: d.name.clone(),
        command: command.to_string(),
        status: Status::of(&eq.status),
        mesh: MeshSummary::of(&model.mesh, Some(model.n_equations)),
        probes: probes(built, &eq.state),
        illuminated_fraction: stats.illuminated_fraction,
        pattern_center: stats.center[0].is_finite().then_some(stats.center),
        non_discreteness: stats.non_discreteness,
        newton: NewtonSummary::of(eq),
        load_factor: eq.load_factor,
        strain_energy: eq.energy,
        timing,
        failure: SolveFailure::of(&eq.status),
        run,
    }
}

/// result.json, deformed.png and shape.vtu of the equilibrium `eq` (the one `result`
/// describes) under the illumination `level`, into `dir`.
pub fn write_outputs<X: Serialize>(
    result: &ShapeResult<X>,
    built: &build::Built,
    level: &[f64],
    eq: &Equilibrium,
    element_energy: &[f64],
    dir: &Path,
) -> anyhow::Result<()> {
    let mesh = &built.model.mesh;
    let status = Status::of(&eq.status);
    result::write(&dir.join("result.json"), result)?;

    // per-node and per-cell fields
    let deformed: Vec<[f64; 3]> = eq
        .state
        .positions
        .iter()
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let displacement: Vec<[f64; 3]> = (0..mesh.n_nodes())
        .map(|n| {
            let u = eq.state.displacement(mesh, n);
            [u[0], u[1], u[2]]
        })
        .collect();
    let rotation: Vec<[f64; 3]> = eq
        .state
        .rotations
        .iter()
        .map(|r| {
            let t = log_so3(r);
            [t[0], t[1], t[2]]
        })
        .collect();
    let mut cell_energy = vec![0.0; mesh.n_cells()];
    for (t, e) in element_energy.iter().enumerate() {
        cell_energy[mesh.triangle_cell[t]] += e;
    }
    let tri_level: Vec<f64> = mesh.triangle_cell.iter().map(|&c| level[c]).collect();
    lce_pictures::deformed_png(
        &dir.join("deformed.png"),
        &format!("{}: deformed shape ({status})", result.design),
        &deformed,
        &mesh.nodes,
        &mesh.triangles,
        &tri_level,
        &mesh.boundary_edges(),
        (1200, 900),
    )?;
    vtu::write_vtu(
        &dir.join("shape.vtu"),
        &deformed,
        &mesh.cells,
        &[
            ("displacement", &displacement),
            ("rotation_vector", &rotation),
        ],
        &[("illumination", level), ("strain_energy", &cell_energy)],
    )?;
    Ok(())
}
