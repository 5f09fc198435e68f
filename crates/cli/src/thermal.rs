//! `lce-design simulate` of a thermal design (docs/design-files.md, "thermal"): the heat
//! solve, the shell under the temperature it gives, and the files: result.json with its
//! `thermal` object, deformed.png, shape.vtu with the cell `temperature`, temperature.png,
//! pattern.csv and pattern.png (the lit cells).

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use lce_designfile::thermal::route::{Route, RouteError, Temperatures};
use lce_designfile::Design;
use lce_fem::solver::{Equilibrium, StepLog};
use lce_output::result::{self, ShapeResult, Status, Timing};
use lce_output::thermal::ThermalFields;
use lce_output::vtu;

use crate::error::CommandError;
use crate::output;
use crate::render::plan_view;

/// The command's error of a route error of the design file `path`.
pub fn route_error(e: RouteError, path: &Path) -> CommandError {
    match e {
        RouteError::Design(e) => e.into(),
        RouteError::Fem(e) => CommandError::from(e).in_file(path),
        RouteError::Heat(e) => {
            CommandError::failed(format!("{}: the heat problem: {e}", path.display()))
        }
    }
}

/// Simulate the thermal design `d` (read from `path`, whose text is `text`) into `dir`, the
/// lit cells from `pattern` if given.
pub fn simulate(
    path: &Path,
    d: &Design,
    text: &str,
    pattern: Option<&Path>,
    dir: &Path,
    print_step: &mut dyn FnMut(&StepLog),
) -> Result<(), CommandError> {
    let t0 = Instant::now();
    let mut route = Route::new(d, pattern).map_err(|e| route_error(e, path))?;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    output::write_design_copy(dir, text).context("writing design.json")?;
    for p in &route.built.probes {
        if let Some(w) = &p.warning {
            eprintln!("warning: {w}");
        }
    }
    let model = &route.built.model;
    eprintln!(
        "{}: {} nodes, {} cells, {} equations; heat: {} free temperatures",
        d.name,
        model.mesh.n_nodes(),
        model.n_cells(),
        model.n_equations,
        route.heat.n_equations()
    );
    if let Some((transient, heat_capacity)) = d.thermal.as_ref().and_then(|t| t.transient_heat()) {
        return crate::transient::simulate(path, d, &mut route, transient, heat_capacity, dir);
    }
    let t_fem = Instant::now();
    let incident = route.incident;
    let (temperatures, eq) = route
        .solve(incident, print_step)
        .map_err(|e| route_error(e, path))?;
    let fem_s = t_fem.elapsed().as_secs_f64();
    let fields = ThermalFields::new(&route, incident, &temperatures);
    let th = &fields.thermal;
    eprintln!(
        "  heat: absorbed {:.6} W, T from {:.2} K to {:.2} K (mean {:.2} K)",
        th.absorbed_power, th.temperature.min, th.temperature.max, th.temperature.mean
    );
    let timing = Timing {
        total_s: Some(t0.elapsed().as_secs_f64()),
        fem_s: Some(fem_s),
        ..Timing::default()
    };
    finish_simulate(d, &route, &temperatures, &eq, timing, fields, dir)
}

/// The files of a thermal `simulate` at the equilibrium `eq` (result.json, shape.vtu,
/// temperature.png, the pattern) and its outcome: exit 1 for a failed solve.
pub(crate) fn finish_simulate(
    d: &Design,
    route: &Route,
    temperatures: &Temperatures,
    eq: &Equilibrium,
    timing: Timing,
    fields: ThermalFields,
    dir: &Path,
) -> Result<(), CommandError> {
    let result = ShapeResult::new(
        d,
        &route.built,
        &route.levels,
        eq,
        "simulate",
        timing,
        fields,
    );
    write_thermal_outputs(&result, route, temperatures, eq, dir).context("writing results")?;
    output::write_pattern(
        &route.built.model.mesh,
        &route.levels,
        plan_view(&d.geometry),
        dir,
    )
    .context("writing the pattern")?;
    crate::simulate::report_status(&eq.status, dir)
}

/// result.json, deformed.png, shape.vtu (with the cell temperatures) and temperature.png.
pub(crate) fn write_thermal_outputs(
    result: &ShapeResult<ThermalFields>,
    route: &Route,
    temperatures: &Temperatures,
    eq: &Equilibrium,
    dir: &Path,
) -> anyhow::Result<()> {
    let mesh = &route.built.model.mesh;
    result::write(&dir.join("result.json"), result)?;
    let status = Status::of(&eq.status);
    let title = format!("{}: deformed shape ({status})", result.design);
    lce_pictures::shape_png(
        &dir.join("deformed.png"),
        &title,
        mesh,
        &eq.state,
        &route.levels,
    )?;
    let energies = route.solver.shell.assembler.element_energies();
    vtu::write_shape_with(
        &dir.join("shape.vtu"),
        mesh,
        &eq.state,
        &route.levels,
        energies,
        &[("temperature", &temperatures.cell)],
    )?;
    let th = &result.run.thermal;
    let title = format!(
        "{}: temperature, {:.4} W absorbed",
        result.design, th.absorbed_power
    );
    lce_pictures::temperature_png(
        &dir.join("temperature.png"),
        &title,
        mesh,
        &temperatures.nodal,
    )?;
    Ok(())
}
