//! The checks of the curved, honeycomb and Gmsh geometries (docs/design-files.md,
//! geometry), and of the set names a design refers to: node sets (supports, edge loads,
//! probes on an edge, the tip objective) and element sets (`regions` illumination).

use std::path::Path;

use super::{Check, Checker};
use crate::format::num;
use crate::schema::{Design, Edge, Geometry, Illumination, Load, Objective, Probe};

impl Checker<'_> {
    fn angle(&self, field: &str, v: f64) -> Check {
        self.finite(field, v)?;
        if v > 0.0 && v <= 360.0 {
            Ok(())
        } else {
            self.fail(field, format!("must be in (0, 360] (got {})", num(v)))
        }
    }
}

/// The ranges of the new kinds' fields; the honeycomb is generated, so that a pattern its
/// rectangle cannot hold is reported here.
pub(super) fn geometry(c: &Checker, d: &Design) -> Check {
    match &d.geometry {
        Geometry::Rectangle { .. } | Geometry::Annulus { .. } => Ok(()),
        Geometry::Cylinder {
            radius,
            length,
            angle_deg,
            thickness,
        } => {
            c.positive("geometry.radius", *radius)?;
            c.positive("geometry.length", *length)?;
            c.angle("geometry.angle_deg", *angle_deg)?;
            c.positive("geometry.thickness", *thickness)?;
            closed_band(c, d, *angle_deg, "a closed band (angle_deg 360)")
        }
        Geometry::Hemisphere {
            radius,
            hole_deg,
            angle_deg,
            thickness,
        } => {
            c.positive("geometry.radius", *radius)?;
            c.finite("geometry.hole_deg", *hole_deg)?;
            if !(*hole_deg > 0.0 && *hole_deg < 90.0) {
                return c.fail(
                    "geometry.hole_deg",
                    format!(
                        "must be in (0, 90) (the colatitude of the polar hole; got {})",
                        num(*hole_deg)
                    ),
                );
            }
            c.angle("geometry.angle_deg", *angle_deg)?;
            c.positive("geometry.thickness", *thickness)?;
            closed_band(c, d, *angle_deg, "a whole hemisphere (angle_deg 360)")
        }
        Geometry::Honeycomb {
            length,
            width,
            wall,
            pitch,
            along,
            across,
            layers,
            thickness,
        } => {
            c.positive("geometry.length", *length)?;
            c.positive("geometry.width", *width)?;
            c.positive("geometry.wall", *wall)?;
            c.positive("geometry.thickness", *thickness)?;
            c.count("geometry.layers", *layers, 1)?;
            match (pitch, along, across) {
                (Some(p), None, None) => c.positive("geometry.pitch", *p)?,
                (None, Some(a), Some(b)) => {
                    c.count("geometry.along", *a, 1)?;
                    c.count("geometry.across", *b, 1)?;
                }
                _ => {
                    return c.fail(
                        "geometry",
                        "a honeycomb needs either 'pitch' or both 'along' and 'across'",
                    )
                }
            }
            match d.geometry.generate(&d.mesh) {
                Some(Err(e)) => c.fail("geometry", format!("no honeycomb: {e}")),
                _ => Ok(()),
            }
        }
        Geometry::Gmsh {
            path, thickness, ..
        } => {
            if path.as_os_str().is_empty() {
                return c.fail("geometry.path", "must name a Gmsh .msh file");
            }
            c.positive("geometry.thickness", *thickness)
        }
    }
}

/// A closed band or whole hemisphere needs 3 cells around.
fn closed_band(c: &Checker, d: &Design, angle_deg: f64, what: &str) -> Check {
    if angle_deg == 360.0 && d.mesh.given && d.mesh.ny < 3 {
        return c.fail(
            "mesh.ny",
            format!("must be >= 3 for {what} (got {})", d.mesh.ny),
        );
    }
    Ok(())
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

/// Every set name the design refers to exists on its mesh, whose node sets are `nodes` and
/// element sets `elements`: the edges (when `edges`; the rectangle's and the annulus's are
/// checked with the edge fields), the illumination's regions and the design domain's.
pub(crate) fn set_names(
    d: &Design,
    file: &Path,
    nodes: &[String],
    elements: &[String],
    edges: bool,
) -> Check {
    let c = Checker { file };
    let on = d.geometry.a_kind();
    let edge = |field: &str, e: &Edge| -> Check {
        let name = e.as_str();
        if nodes.iter().any(|n| n == name) {
            Ok(())
        } else if elements.iter().any(|n| n == name) {
            c.fail(
                field,
                format!(
                    "'{name}' is an element set (a surface group) of {on}, not an edge: name a \
                     node set (its node sets are {})",
                    list(nodes)
                ),
            )
        } else {
            c.fail(
                field,
                format!(
                    "edge '{name}' does not exist on {on} (its node sets are {})",
                    list(nodes)
                ),
            )
        }
    };
    if edges {
        for (i, s) in d.supports.iter().enumerate() {
            if let Some(e) = &s.edge {
                edge(&format!("supports[{i}].edge"), e)?;
            }
        }
        for (i, l) in d.loads.iter().enumerate() {
            if let Load::EdgeMoment { edge: e, .. } | Load::EdgeForce { edge: e, .. } = l {
                edge(&format!("loads[{i}].edge"), e)?;
            }
        }
        for (name, p) in &d.probes {
            if let Probe::OnEdge { edge: e, .. } = p {
                edge(&format!("probes.{name}.edge"), e)?;
            }
        }
        if let Some(Objective::TipDisplacement { edge: e, .. }) = &d.objective {
            edge("objective.edge", e)?;
        }
    }
    let region = |field: String, name: &str| -> Check {
        if elements.iter().any(|n| n == name) {
            return Ok(());
        }
        let msg = if nodes.iter().any(|n| n == name) {
            format!(
                "'{name}' is a node set (a point or line group) of {on}, not a region: name an \
                 element set (its element sets are {})",
                list(elements)
            )
        } else {
            format!(
                "region '{name}' does not exist on {on} (its element sets are {})",
                list(elements)
            )
        };
        c.fail(field, msg)
    };
    if let Illumination::Regions { regions, .. } = &d.illumination {
        for (i, r) in regions.iter().enumerate() {
            region(format!("illumination.regions[{i}]"), r.name())?;
        }
    }
    if let Some(domain) = &d.domain {
        for (i, name) in domain.regions.iter().enumerate() {
            region(format!("domain.regions[{i}]"), name)?;
        }
    }
    Ok(())
}
