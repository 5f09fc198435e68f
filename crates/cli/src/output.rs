//! Result files of the commands: result.json (SPEC §4), deformed.png, shape.vtu, design.json
//! (a copy of the design file), and for optimisation pattern.csv, pattern.png, history.csv,
//! history.png. All written atomically.

use std::path::Path;

use lce_fem::model::ShellState;
use lce_fem::rotation::log_so3;
use lce_fem::solver::{Equilibrium, SolveStatus};
use serde_json::{json, Value};

use crate::{atomic, vtu};
use lce_designfile::{self as design, build};

/// design.json: a copy of the design file (its text as read), so that the output folder is
/// self-contained (`render DIR` takes the mesh from it).
pub fn write_design_copy(dir: &Path, design_text: &str) -> std::io::Result<()> {
    atomic::write_atomic(&dir.join("design.json"), design_text.as_bytes())
}

pub fn probes_json(built: &build::Built, state: &ShellState) -> Value {
    let mut m = serde_json::Map::new();
    for p in &built.probes {
        let x = state.positions[p.node];
        let mut v = json!({
            "reference": p.reference,
            "position": [x[0], x[1], x[2]],
            "displacement": [x[0] - p.reference[0], x[1] - p.reference[1], x[2] - p.reference[2]],
            "node": p.node,
        });
        if let Some(w) = &p.warning {
            v["warning"] = json!(w);
        }
        m.insert(p.name.clone(), v);
    }
    Value::Object(m)
}

#[allow(clippy::too_many_arguments)]
pub fn write_outputs(
    d: &design::Design,
    built: &build::Built,
    level: &[f64],
    eq: &Equilibrium,
    element_energy: &[f64],
    dir: &Path,
    command: &str,
    timing: Value,
    extra: Option<Value>,
) -> anyhow::Result<()> {
    let model = &built.model;
    let mesh = &model.mesh;
    let stats = build::pattern_stats(mesh, level);
    let (status, last) = match &eq.status {
        SolveStatus::Converged => ("converged", None),
        SolveStatus::Failed {
            last_load_factor, ..
        } => ("solve_failed", Some(*last_load_factor)),
    };
    let mut result = json!({
        "design": d.name,
        "command": command,
        "status": status,
        "mesh": {"nodes": mesh.n_nodes(), "elements": mesh.n_cells(), "triangles": mesh.triangles.len(), "dofs": 6 * mesh.n_nodes(), "equations": model.n_equations},
        "probes": probes_json(built, &eq.state),
        "illuminated_fraction": stats.illuminated_fraction,
        "pattern_center": if stats.center[0].is_finite() { json!(stats.center) } else { Value::Null },
        "non_discreteness": stats.non_discreteness,
        "newton": {"load_steps": eq.load_steps, "iterations": eq.iterations, "secant_steps": eq.secant_steps, "coarse_iterations": eq.coarse_iterations, "final_residual": eq.final_residual},
        "load_factor": eq.load_factor,
        "strain_energy": eq.energy,
        "timing": timing,
    });
    if let Some(l) = last {
        result["last_load_factor"] = json!(l);
        if let SolveStatus::Failed { reason, .. } = &eq.status {
            result["message"] = json!(reason);
        }
    }
    if let Some(Value::Object(m)) = extra {
        for (k, v) in m {
            result[k] = v;
        }
    }
    atomic::write_atomic(
        &dir.join("result.json"),
        serde_json::to_string_pretty(&result)?.as_bytes(),
    )?;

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
        &format!("{}: deformed shape ({status})", d.name),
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
