//! The checks of a design's optimisation sections (docs/design-files.md, "The optimisation
//! problem"): the objective and its probe, the constraints, the design domain, the filter
//! and projection, and the optimizer.

use super::{Check, Checker};
use crate::format::num;
use crate::schema::{Design, Objective, OptimizerMethod};

/// `optimise`: whether the illumination is optimised (a domain is given only then).
pub(super) fn optimisation(c: &Checker, d: &Design, optimise: bool) -> Check {
    // objective
    if let Some(o) = &d.objective {
        let probe_exists = |field: &str, name: &str| -> Check {
            if d.probes.contains_key(name) {
                Ok(())
            } else {
                let names: Vec<&str> = d.probes.keys().map(|s| s.as_str()).collect();
                c.fail(
                    field,
                    format!(
                        "unknown probe '{name}' (defined probes: {})",
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    ),
                )
            }
        };
        match o {
            Objective::Position { probe, target } => {
                probe_exists("objective.probe", probe)?;
                c.vec3("objective.target", target)?;
            }
            Objective::TipDisplacement { edge, direction } => {
                c.edge("objective.edge", &d.geometry, edge)?;
                c.vec3("objective.direction", direction)?;
                if direction.iter().all(|v| *v == 0.0) {
                    return c.fail("objective.direction", "must not be the zero vector");
                }
            }
            Objective::Path {
                probe,
                targets,
                transition_penalty,
            } => {
                probe_exists("objective.probe", probe)?;
                if targets.is_empty() {
                    return c.fail("objective.targets", "must list at least one target point");
                }
                for (i, t) in targets.iter().enumerate() {
                    c.vec3(&format!("objective.targets[{i}]"), t)?;
                }
                c.finite("objective.transition_penalty", *transition_penalty)?;
                if *transition_penalty < 0.0 {
                    return c.fail(
                        "objective.transition_penalty",
                        format!("must be >= 0 (got {})", num(*transition_penalty)),
                    );
                }
            }
        }
    }

    // constraints
    if let Some(k) = &d.constraints {
        match (k.illuminated_fraction_max, k.absorbed_power_max) {
            (Some(s), None) => c.fraction("constraints.illuminated_fraction_max", s, false)?,
            (None, Some(p)) => {
                if d.thermal.is_none() {
                    return c.fail(
                        "constraints.absorbed_power_max",
                        "is a power budget of a thermal design (a `thermal` section); give \
                         constraints.illuminated_fraction_max instead",
                    );
                }
                c.finite("constraints.absorbed_power_max", p)?;
                if p <= 0.0 {
                    return c.fail(
                        "constraints.absorbed_power_max",
                        format!("must be > 0 W (got {})", num(p)),
                    );
                }
            }
            (None, None) => {
                return c.fail(
                    "constraints",
                    "give illuminated_fraction_max (the area limit, in (0, 1]) or, in a \
                     thermal design, absorbed_power_max (the power budget, W)",
                )
            }
            (Some(_), Some(_)) => {
                return c.fail(
                    "constraints.absorbed_power_max",
                    "replaces the area limit: give either illuminated_fraction_max or \
                     absorbed_power_max, not both",
                )
            }
        }
        if let Some(nd) = k.non_discreteness_max {
            c.fraction("constraints.non_discreteness_max", nd, false)?;
            if d.optimizer.as_ref().map(|o| o.method) == Some(OptimizerMethod::Oc) {
                return c.fail(
                    "constraints.non_discreteness_max",
                    "needs optimizer.method \"mma\" (OC handles the area constraint only)",
                );
            }
        }
    }

    // the design domain
    if let Some(dm) = &d.domain {
        if !optimise {
            return c.fail(
                "domain",
                "is only given when illumination.kind is 'optimise'",
            );
        }
        if dm.regions.is_empty() {
            return c.fail("domain.regions", "must name at least one element set");
        }
        c.finite("domain.outside_level", dm.outside_level)?;
        if !(0.0..=1.0).contains(&dm.outside_level) {
            return c.fail(
                "domain.outside_level",
                format!("must be in [0, 1] (got {})", num(dm.outside_level)),
            );
        }
    }

    // filter
    if let Some(f) = &d.filter {
        c.positive("filter.radius", f.radius)?;
        let eta = f.projection.eta;
        c.fraction("filter.projection.eta", eta, true)?;
        let b = f.projection.beta_max;
        c.finite("filter.projection.beta_max", b)?;
        if b < 1.0 {
            return c.fail(
                "filter.projection.beta_max",
                format!("must be >= 1 (got {})", num(b)),
            );
        }
    }

    // optimizer
    if let Some(o) = &d.optimizer {
        c.count("optimizer.max_iterations", o.max_iterations, 1)?;
        c.positive("optimizer.tolerance", o.tolerance)?;
        c.fraction("optimizer.move_limit", o.move_limit, false)?;
    }
    Ok(())
}
