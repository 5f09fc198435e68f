//! Validation of the `thermal` section (docs/design-files.md, "thermal"), without file
//! access: every value's range, the order law's transition, the heat source given once, the
//! fixed-temperature sets of the generated kinds, and which other parts of the design a
//! thermal design takes (no `actuation`; an optimised illumination by an intensity, with a
//! smoothed order law and a single target). Messages name the file,
//! the dotted field and the allowed range.

use std::path::Path;

use crate::fields::{Check, Fields};
use crate::format::num;
use crate::schema::{Design, Illumination, Objective};

use super::{Order, Stretch, Thermal, ThermalDirector, ThicknessProfile};
use lce_fem::thermal::MAX_THICKNESS_POINTS;

/// The `actuation` and `thermal` sections of `d` agree (exactly one of them), and the
/// `thermal` section's values lie in their ranges.
pub(crate) fn check(d: &Design, file: &Path) -> Check {
    let f = Fields { file };
    let Some(t) = &d.thermal else {
        if !d.actuation.given {
            return f.fail(
                "actuation",
                "missing field `actuation` (the light's strain; a design with a `thermal` \
                 section takes its strain from there instead)",
            );
        }
        return Ok(());
    };
    if d.actuation.given {
        return f.fail(
            "actuation",
            "is not given in a thermal design: the strain comes from thermal.order and \
             thermal.stretch, the director from thermal.director_deg",
        );
    }
    thermal(&f, d, t)?;
    if matches!(d.illumination, Illumination::Optimise {}) {
        optimised(&f, d, t)?;
    }
    Ok(())
}

/// An optimised illumination through the thermal route (docs/design-files.md, "thermal"):
/// the absorbed power must follow the pattern (an intensity, not a total power spread over
/// whatever is lit), the order law must have a gradient (a first-order jump smoothed), and
/// the objective must be a single target.
fn optimised(f: &Fields, d: &Design, t: &Thermal) -> Check {
    if t.heat.power.is_some() {
        return f.fail(
            "thermal.heat.power",
            "is not offered with an optimised illumination: give thermal.heat.intensity \
             (W/m²), so that each cell absorbs in proportion to its level, and bound the \
             total with constraints.absorbed_power_max",
        );
    }
    let jump = match t.order {
        Order::Landau { b, .. } => b > 0.0,
        Order::Transition { .. } => true,
        Order::SecondOrder { .. } => false,
    };
    if jump && t.order.smoothing().is_none() {
        return f.fail(
            "thermal.order.smoothing",
            "is needed with an optimised illumination: the sharp first-order jump of Q(T) \
             has no gradient (give the smoothing width in K, > 0)",
        );
    }
    if t.transient.is_some() {
        return f.fail(
            "thermal.transient",
            "is not offered with an optimised illumination: the optimisation uses the steady \
             temperature (remove thermal.transient, or give the lit cells)",
        );
    }
    if matches!(d.objective, Some(Objective::Path { .. })) {
        return f.fail(
            "objective.kind",
            "'path' is not offered for a thermal design: give one target (position or \
             tip_displacement)",
        );
    }
    Ok(())
}

fn thermal(f: &Fields, d: &Design, t: &Thermal) -> Check {
    f.range("thermal.director_deg", t.director_deg, "finite", |_| true)?;
    if t.director.is_some() && t.director_file.is_some() {
        return f.fail(
            "thermal.director_file",
            "is given together with thermal.director: give the director per element by one \
             of them, not both",
        );
    }
    if t.director == Some(ThermalDirector::AlongWalls) && d.geometry.honeycomb_spec().is_none() {
        return f.fail(
            "thermal.director",
            format!(
                "'along_walls' needs a mesh with walls (geometry kind honeycomb; this geometry \
                 is '{}'): use director_deg",
                d.geometry.kind_name()
            ),
        );
    }
    f.temperature("thermal.reference_temperature", t.reference_temperature)?;
    order(f, &t.order)?;
    if let Stretch::Linear { slope, offset } = t.stretch {
        f.range("thermal.stretch.slope", slope, "finite", |_| true)?;
        f.positive("thermal.stretch.offset", offset)?;
    }
    let h = &t.heat;
    f.positive("thermal.heat.conductivity", h.conductivity)?;
    f.nonnegative("thermal.heat.film_coefficient", h.film_coefficient)?;
    f.temperature("thermal.heat.ambient", h.ambient)?;
    f.range(
        "thermal.heat.absorptance",
        h.absorptance,
        "in [0, 1]",
        |v| (0.0..=1.0).contains(&v),
    )?;
    match (h.power, h.intensity) {
        (Some(p), None) => f.nonnegative("thermal.heat.power", p)?,
        (None, Some(i)) => f.nonnegative("thermal.heat.intensity", i)?,
        (None, None) => {
            return f.fail(
                "thermal.heat.power",
                "missing: give the incident power `power` (W) or the intensity `intensity` \
                 (W/m²)",
            )
        }
        (Some(_), Some(_)) => {
            return f.fail(
                "thermal.heat.intensity",
                "give either power (W) or intensity (W/m²), not both",
            )
        }
    }
    let names = d.geometry.node_set_names();
    let elements = d.geometry.element_set_names().unwrap_or_default();
    for (i, fixed) in h.fixed.iter().enumerate() {
        let field = format!("thermal.heat.fixed[{i}]");
        f.temperature(&format!("{field}.temperature"), fixed.temperature)?;
        if let Some(names) = &names {
            if !names.contains(&fixed.set) && !elements.contains(&fixed.set) {
                let sets = if elements.is_empty() {
                    String::new()
                } else {
                    format!(", its element sets {}", elements.join(", "))
                };
                return f.fail(
                    &format!("{field}.set"),
                    format!(
                        "the mesh has no node set '{}' (its node sets are {}{sets})",
                        fixed.set,
                        names.join(", ")
                    ),
                );
            }
        }
    }
    if let Some(ThicknessProfile::Linear {
        face_difference,
        points,
    }) = t.profile
    {
        // |g| ≤ 2 keeps both faces at or above T_ref while the mid-surface heats
        f.range(
            "thermal.profile.face_difference",
            face_difference,
            "in [-2, 2] (the faces at T_ref + (T_c - T_ref)(1 +- g/2))",
            |g| g.abs() <= 2.0,
        )?;
        if !(1..=MAX_THICKNESS_POINTS).contains(&points) {
            return f.fail(
                "thermal.profile.points",
                format!("must be from 1 to {MAX_THICKNESS_POINTS} (got {points})"),
            );
        }
    }
    if h.film_coefficient == 0.0 && h.fixed.is_empty() {
        return f.fail(
            "thermal.heat.film_coefficient",
            "must be > 0 when no temperature is fixed (thermal.heat.fixed): otherwise the \
             steady temperature is not determined",
        );
    }
    transient(f, t)
}

/// The transient history's span, steps and outputs, and the heat capacity it needs.
fn transient(f: &Fields, t: &Thermal) -> Check {
    let h = &t.heat;
    for (field, v) in [
        ("thermal.heat.density", h.density),
        ("thermal.heat.specific_heat", h.specific_heat),
    ] {
        match (v, &t.transient) {
            (Some(v), _) => f.positive(field, v)?,
            (None, Some(_)) => {
                return f.fail(
                    field,
                    "missing: the transient heat problem (thermal.transient) needs the heat                      capacity ρc, from thermal.heat.density (kg/m³) and                      thermal.heat.specific_heat (J/(kg K))",
                )
            }
            (None, None) => {}
        }
    }
    let Some(tr) = &t.transient else {
        return Ok(());
    };
    f.positive("thermal.transient.duration", tr.duration)?;
    if tr.steps == 0 {
        return f.fail("thermal.transient.steps", "must be >= 1 (got 0)");
    }
    if tr.outputs == 0 || tr.outputs > tr.steps {
        return f.fail(
            "thermal.transient.outputs",
            format!(
                "must be in [1, thermal.transient.steps = {}] (got {})",
                tr.steps, tr.outputs
            ),
        );
    }
    Ok(())
}

fn order(f: &Fields, o: &Order) -> Check {
    match *o {
        Order::Landau { a0, b, c, t_s, .. } => {
            f.positive("thermal.order.a0", a0)?;
            f.nonnegative("thermal.order.b", b)?;
            f.positive("thermal.order.c", c)?;
            f.temperature("thermal.order.t_s", t_s)?;
            if b == 0.0 && o.smoothing().is_some() {
                return f.fail(
                    "thermal.order.smoothing",
                    "smooths a first-order jump: it needs b > 0 (b = 0 is the second-order \
                     law, which has no jump)",
                );
            }
        }
        Order::Transition {
            t_ni, t_s, q_ni, ..
        } => {
            f.temperature("thermal.order.t_s", t_s)?;
            f.temperature("thermal.order.t_ni", t_ni)?;
            if t_ni <= t_s {
                return f.fail(
                    "thermal.order.t_ni",
                    format!(
                        "must be above thermal.order.t_s = {} K (the clearing temperature lies \
                         above the supercooling limit; got {})",
                        num(t_s),
                        num(t_ni)
                    ),
                );
            }
            f.range("thermal.order.q_ni", q_ni, "in (0, 1)", |q| {
                q > 0.0 && q < 1.0
            })?;
        }
        Order::SecondOrder { a0, c, t_s } => {
            f.positive("thermal.order.a0", a0)?;
            f.positive("thermal.order.c", c)?;
            f.temperature("thermal.order.t_s", t_s)?;
        }
    }
    if let Some(w) = o.smoothing() {
        f.positive("thermal.order.smoothing", w)?;
    }
    Ok(())
}
