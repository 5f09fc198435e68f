//! The checks of a design's supports (docs/design-files.md, supports): an edge or a node
//! each, the normal of a symmetric support, the DOFs of a fixed one, and at least one
//! support against rigid motion (or three symmetry planes of independent normals) unless the
//! design has a `dynamics` section.

use super::{Check, Checker};
use crate::schema::{Design, Normal, SupportKind};

pub(super) fn supports(c: &Checker, d: &Design, h_e: f64) -> Check {
    for (i, s) in d.supports.iter().enumerate() {
        let f = format!("supports[{i}]");
        match (&s.edge, &s.node) {
            (Some(_), Some(_)) => {
                return c.fail(&f, "give either 'edge' or 'node', not both");
            }
            (None, None) => {
                return c.fail(&f, "needs 'edge' (an edge name) or 'node' ([x, y, z])");
            }
            (Some(e), None) => c.edge(&format!("{f}.edge"), &d.geometry, e)?,
            (None, Some(p)) => c.on_shell(&format!("{f}.node"), "the node", &d.geometry, h_e, p)?,
        }
        match (s.kind, s.normal) {
            (SupportKind::Symmetric, None) => {
                return c.fail(
                    format!("{f}.normal"),
                    "a symmetric support needs the normal of its symmetry plane: \"x\", \"y\", \"z\" or [nx, ny, nz]",
                );
            }
            (SupportKind::Symmetric, Some(Normal::Vector(v)))
                if !(v.iter().all(|c| c.is_finite()) && v.iter().any(|&c| c != 0.0)) =>
            {
                return c.fail(
                    format!("{f}.normal"),
                    format!("the normal must be finite and non-zero (got {v:?})"),
                );
            }
            (SupportKind::Symmetric, Some(_)) | (_, None) => {}
            (SupportKind::Fixed, Some(_)) => {
                return c.fail(
                    format!("{f}.normal"),
                    "only a symmetric support has a normal (this one is fixed: list its 'dofs')",
                );
            }
            (k, Some(_)) => {
                return c.fail(
                    format!("{f}.normal"),
                    format!("only a symmetric support has a normal (this one is {k:?})")
                        .to_lowercase(),
                );
            }
        }
    }
    for (i, s) in d.supports.iter().enumerate() {
        let f = format!("supports[{i}].dofs");
        match (s.kind, &s.dofs) {
            (SupportKind::Fixed, None) => {
                return c.fail(
                    f,
                    "a fixed support lists its fixed DOFs: some of \"ux\", \"uy\", \"uz\", \"rx\", \"ry\", \"rz\"",
                )
            }
            (SupportKind::Fixed, Some(dofs)) if dofs.is_empty() => {
                return c.fail(f, "must list at least one DOF (ux, uy, uz, rx, ry, rz)")
            }
            (SupportKind::Fixed, _) | (_, None) => {}
            (k, Some(_)) => {
                return c.fail(
                    f,
                    format!("only a fixed support lists DOFs (this one is {k:?})").to_lowercase(),
                )
            }
        }
    }
    // a moving shell needs no support: its inertia holds every rigid motion
    if d.dynamics.is_none()
        && !d.supports.iter().any(|s| {
            matches!(
                s.kind,
                SupportKind::Clamped | SupportKind::Pinned | SupportKind::Fixed
            )
        })
        && !symmetry_planes_span(d)
    {
        return c.fail(
            "supports",
            "the shell is not supported against rigid motion: add a clamped or pinned support",
        );
    }
    Ok(())
}

/// Whether the normals of the symmetric supports span space: three symmetry planes of
/// independent normals restrain every rigid motion (each fixes a translation and two
/// rotation axes), e.g. the eighth of a cylinder between three planes.
fn symmetry_planes_span(d: &Design) -> bool {
    let normals: Vec<[f64; 3]> = d
        .supports
        .iter()
        .filter(|s| s.kind == SupportKind::Symmetric)
        .filter_map(|s| s.normal.map(Normal::vector))
        .map(|v| {
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|c| c / l)
        })
        .collect();
    let det = |a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]| {
        a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0])
    };
    normals.iter().enumerate().any(|(i, a)| {
        normals[i + 1..].iter().enumerate().any(|(j, b)| {
            normals[i + j + 2..]
                .iter()
                .any(|c| det(a, b, c).abs() > 1e-6)
        })
    })
}
