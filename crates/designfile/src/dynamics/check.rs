//! Validation of the `dynamics` section (docs/design-files.md, "dynamics"), without file
//! access: every value's range, the step sizes in order, the number of output frames, the
//! friction sets of the generated kinds, and which other parts of the design a dynamic run
//! takes (the light's own strain, a given illumination). Messages name the file, the dotted
//! field and the allowed range.

use std::path::Path;

use crate::fields::{Check, Fields};
use crate::format::num;
use crate::schema::{Design, Illumination};

use super::{DynamicsSection, Floor, LightSchedule, RegionSchedule, MAX_FRAMES};

/// The `dynamics` section of `d`, if it has one, is in range and fits the rest of the design.
pub(crate) fn check(d: &Design, file: &Path) -> Check {
    let Some(s) = &d.dynamics else {
        return Ok(());
    };
    let f = Fields { file };
    if d.thermal.is_some() {
        return f.fail(
            "dynamics",
            "is not offered for a thermal design: the motion is driven by the light's own \
             strain (actuation)",
        );
    }
    if matches!(d.illumination, Illumination::Optimise {}) {
        return f.fail(
            "illumination.kind",
            "'optimise' is not offered for a design with a dynamics section: give the lit \
             cells (uniform, rects, regions or file)",
        );
    }
    f.positive("dynamics.density", s.density)?;
    f.vector("dynamics.gravity", &s.gravity)?;
    f.positive("dynamics.duration", s.duration)?;
    steps(&f, s)?;
    f.range(
        "dynamics.spectral_radius",
        s.spectral_radius,
        "in [0, 1]",
        |v| (0.0..=1.0).contains(&v),
    )?;
    if let Some(r) = &s.rayleigh {
        f.nonnegative("dynamics.rayleigh.mass", r.mass)?;
        f.nonnegative("dynamics.rayleigh.stiffness", r.stiffness)?;
    }
    if let Some(v) = &s.initial_velocity {
        f.vector("dynamics.initial_velocity", v)?;
    }
    f.range(
        "dynamics.newton_tolerance",
        s.newton_tolerance,
        "in (0, 1)",
        |v| v > 0.0 && v < 1.0,
    )?;
    if s.max_newton_iterations < 1 {
        return f.fail("dynamics.max_newton_iterations", "must be >= 1 (got 0)");
    }
    if let Some(floor) = &s.floor {
        check_floor(&f, d, floor)?;
    }
    if let Some(light) = &s.light {
        check_light(&f, light)?;
        let names = d.geometry.element_set_names();
        for (i, r) in light.regions.iter().enumerate() {
            check_region(
                &f,
                &format!("dynamics.light.regions[{i}]"),
                r,
                names.as_deref(),
            )?;
        }
    }
    Ok(())
}

/// The step sizes (0 < min ≤ step ≤ max ≤ duration) and the output interval, which gives at
/// most MAX_FRAMES frames.
fn steps(f: &Fields, s: &DynamicsSection) -> Check {
    let duration = s.duration;
    f.range(
        "dynamics.step",
        s.step,
        &format!("in (0, duration = {}]", num(duration)),
        |v| v > 0.0 && v <= duration,
    )?;
    f.range(
        "dynamics.min_step",
        s.min_step(),
        &format!("in (0, step = {}]", num(s.step)),
        |v| v > 0.0 && v <= s.step,
    )?;
    f.range(
        "dynamics.max_step",
        s.max_step(),
        &format!("in [step = {}, duration = {}]", num(s.step), num(duration)),
        |v| v >= s.step && v <= duration,
    )?;
    let smallest = duration / MAX_FRAMES as f64;
    f.range(
        "dynamics.output_interval",
        s.output_interval,
        &format!(
            "in [duration / {MAX_FRAMES} = {}, duration = {}] (at most {MAX_FRAMES} frames)",
            num(smallest),
            num(duration)
        ),
        |v| v >= smallest && v <= duration,
    )
}

fn check_floor(f: &Fields, d: &Design, floor: &Floor) -> Check {
    f.vector("dynamics.floor.point", &floor.point)?;
    f.vector("dynamics.floor.normal", &floor.normal)?;
    let n = floor.normal;
    if n[0] * n[0] + n[1] * n[1] + n[2] * n[2] == 0.0 {
        return f.fail(
            "dynamics.floor.normal",
            "must be a non-zero vector (got [0, 0, 0])",
        );
    }
    f.positive("dynamics.floor.penalty", floor.penalty)?;
    if let Some(p) = floor.tangential_penalty {
        f.positive("dynamics.floor.tangential_penalty", p)?;
    }
    f.positive("dynamics.floor.gap_tolerance", floor.gap_tolerance)?;
    if let Some(t) = floor.slip_tolerance {
        f.positive("dynamics.floor.slip_tolerance", t)?;
    }
    if floor.max_updates < 1 {
        return f.fail("dynamics.floor.max_updates", "must be >= 1 (got 0)");
    }
    if let Some(o) = floor.offset {
        f.range("dynamics.floor.offset", o, "finite", |_| true)?;
    }
    f.nonnegative("dynamics.floor.friction", floor.friction)?;
    let names = d.geometry.node_set_names();
    for (i, s) in floor.friction_sets.iter().enumerate() {
        let field = format!("dynamics.floor.friction_sets[{i}]");
        f.nonnegative(&format!("{field}.friction"), s.friction)?;
        if let Some(names) = &names {
            if !names.contains(&s.set) {
                return f.fail(
                    &format!("{field}.set"),
                    format!(
                        "the mesh has no node set '{}' (its node sets are {})",
                        s.set,
                        names.join(", ")
                    ),
                );
            }
        }
    }
    Ok(())
}

/// A ramp-hold-ramp cycle under `field`: its times >= 0, its period > 0 and at least
/// loading + hold + unloading, at least one cycle.
fn check_cycle(f: &Fields, field: &str, times: [f64; 4], cycles: usize) -> Check {
    let [loading, hold, unloading, period] = times;
    f.nonnegative(&format!("{field}.loading"), loading)?;
    f.nonnegative(&format!("{field}.hold"), hold)?;
    f.nonnegative(&format!("{field}.unloading"), unloading)?;
    let busy = loading + hold + unloading;
    f.range(
        &format!("{field}.period"),
        period,
        &format!("> 0 and >= loading + hold + unloading = {}", num(busy)),
        |v| v > 0.0 && v >= busy,
    )?;
    if cycles < 1 {
        return f.fail(&format!("{field}.cycles"), "must be >= 1 (got 0)");
    }
    Ok(())
}

/// A region's schedule: its cycle, its delay >= 0 and at least one element set, each one the
/// mesh has (`names`; None while a Gmsh mesh is unread, checked when the run is built).
fn check_region(f: &Fields, field: &str, r: &RegionSchedule, names: Option<&[String]>) -> Check {
    check_cycle(
        f,
        field,
        [r.loading, r.hold, r.unloading, r.period()],
        r.cycles,
    )?;
    f.nonnegative(&format!("{field}.delay"), r.delay)?;
    if r.regions.is_empty() {
        return f.fail(
            &format!("{field}.regions"),
            "must name at least one element set",
        );
    }
    if let Some(names) = names {
        for (j, name) in r.regions.iter().enumerate() {
            if !names.contains(name) {
                return f.fail(
                    &format!("{field}.regions[{j}]"),
                    format!(
                        "the mesh has no element set '{name}' (its element sets are {})",
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    ),
                );
            }
        }
    }
    Ok(())
}

fn check_light(f: &Fields, l: &LightSchedule) -> Check {
    check_cycle(
        f,
        "dynamics.light",
        [l.loading, l.hold, l.unloading, l.period()],
        l.cycles,
    )?;
    f.nonnegative("dynamics.light.intensity", l.intensity)?;
    f.nonnegative("dynamics.light.response_time", l.response_time)?;
    match &l.direction {
        Some(v) => {
            f.vector("dynamics.light.direction", v)?;
            if v.iter().all(|c| *c == 0.0) {
                return f.fail(
                    "dynamics.light.direction",
                    "must be a non-zero vector (got [0, 0, 0])",
                );
            }
            f.range(
                "dynamics.light.sector_deg",
                l.sector(),
                "in (0, 180]",
                |v| v > 0.0 && v <= 180.0,
            )?;
        }
        None if l.sector_deg.is_some() => {
            return f.fail(
                "dynamics.light.sector_deg",
                "is given only with a light direction (dynamics.light.direction)",
            );
        }
        None => {}
    }
    Ok(())
}
