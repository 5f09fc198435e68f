//! Validation of a parsed design: every range and cross-reference, without file access.
//! Messages name the file, the dotted field path and the allowed range.

mod optimisation;
mod path_following;
mod shells;
mod supports;

use std::path::Path;

pub(crate) use shells::set_names;

use crate::error::DesignError;
use crate::format::{num, sig};
use crate::schema::{
    Design, Edge, ElementKind, Geometry, Illumination, Load, Probe, Profile, Vec3,
};

/// The largest mesh accepted (elements), to keep a typo from exhausting memory.
pub const MAX_ELEMENTS: u64 = 4_000_000;

struct Checker<'a> {
    file: &'a Path,
}

type Check = Result<(), DesignError>;

impl Checker<'_> {
    fn err(&self, field: impl Into<String>, msg: impl Into<String>) -> DesignError {
        DesignError::Invalid {
            file: self.file.to_path_buf(),
            field: field.into(),
            msg: msg.into(),
        }
    }
    fn fail(&self, field: impl Into<String>, msg: impl Into<String>) -> Check {
        Err(self.err(field, msg))
    }
    fn finite(&self, field: &str, v: f64) -> Check {
        if v.is_finite() {
            Ok(())
        } else {
            self.fail(field, format!("must be a finite number (got {v})"))
        }
    }
    fn positive(&self, field: &str, v: f64) -> Check {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(())
        } else {
            self.fail(field, format!("must be > 0 (got {v})"))
        }
    }
    /// A finite fraction in (0, 1], or in (0, 1) when `open` (1 excluded).
    fn fraction(&self, field: &str, v: f64, open: bool) -> Check {
        self.finite(field, v)?;
        let (ok, range) = if open {
            (v > 0.0 && v < 1.0, "(0, 1)")
        } else {
            (v > 0.0 && v <= 1.0, "(0, 1]")
        };
        if ok {
            Ok(())
        } else {
            self.fail(field, format!("must be in {range} (got {})", num(v)))
        }
    }
    fn vec3(&self, field: &str, v: &Vec3) -> Check {
        for (i, c) in v.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *c)?;
        }
        Ok(())
    }
    fn count(&self, field: &str, v: usize, min: usize) -> Check {
        if v >= min {
            Ok(())
        } else {
            self.fail(field, format!("must be >= {min} (got {v})"))
        }
    }
    /// An edge of a rectangle or annulus (the other kinds' names are checked by
    /// `shells::set_names`).
    fn edge(&self, field: &str, g: &Geometry, e: &Edge) -> Check {
        if !g.is_structured() || g.has_edge(e.clone()) {
            Ok(())
        } else {
            let names: Vec<&str> = g.edges().iter().map(|e| e.as_str()).collect();
            self.fail(
                field,
                format!(
                    "edge '{e}' does not exist on {} (its edges are {})",
                    g.a_kind(),
                    names.join(", ")
                ),
            )
        }
    }
    /// A point of the undeformed mid-surface of a rectangle or annulus: within one element
    /// size of the shell in the plane, and |z| <= max(element size, thickness). The other
    /// kinds' points are measured in 3D against the mesh in the resolution stage.
    fn on_shell(&self, field: &str, what: &str, g: &Geometry, h_e: f64, p: &Vec3) -> Check {
        self.vec3(field, p)?;
        if !g.is_structured() {
            return Ok(());
        }
        let d = g.distance_in_plane(p[0], p[1]);
        let zmax = h_e.max(g.thickness());
        if d > h_e {
            return self.fail(
                field,
                format!(
                    "{what} [{}, {}, {}] lies {} outside the {} in the xy plane, more than one \
                     element size ({}): it must lie on the undeformed shell",
                    num(p[0]),
                    num(p[1]),
                    num(p[2]),
                    sig(d),
                    g.kind_name(),
                    sig(h_e)
                ),
            );
        }
        if p[2].abs() > zmax {
            return self.fail(
                field,
                format!(
                    "{what} [{}, {}, {}] lies {} off the mid-surface z = 0 (at most {} \
                     allowed): it must lie on the undeformed shell",
                    num(p[0]),
                    num(p[1]),
                    num(p[2]),
                    sig(p[2].abs()),
                    sig(zmax)
                ),
            );
        }
        Ok(())
    }
}

pub(crate) fn validate(d: &Design, file: &Path) -> Check {
    let c = Checker { file };

    // name: it names the output folder out/<name>/.
    if d.name.trim().is_empty() {
        return c.fail(
            "name",
            "must not be empty (it names the output folder out/<name>/)",
        );
    }
    if d.name.contains(['/', '\\'])
        || d.name == "."
        || d.name == ".."
        || d.name.chars().any(char::is_control)
    {
        return c.fail(
            "name",
            format!(
                "'{}' cannot name a folder: no '/', '\\', control characters, '.' or '..'",
                d.name
            ),
        );
    }

    // geometry
    match &d.geometry {
        Geometry::Rectangle {
            length,
            width,
            thickness,
        } => {
            c.positive("geometry.length", *length)?;
            c.positive("geometry.width", *width)?;
            c.positive("geometry.thickness", *thickness)?;
        }
        Geometry::Annulus {
            inner_radius,
            outer_radius,
            angle_deg,
            thickness,
        } => {
            c.positive("geometry.inner_radius", *inner_radius)?;
            c.positive("geometry.outer_radius", *outer_radius)?;
            if inner_radius >= outer_radius {
                return c.fail(
                    "geometry.inner_radius",
                    format!(
                        "must be < geometry.outer_radius (got inner {} >= outer {})",
                        num(*inner_radius),
                        num(*outer_radius)
                    ),
                );
            }
            c.finite("geometry.angle_deg", *angle_deg)?;
            if !(*angle_deg > 0.0 && *angle_deg <= 360.0) {
                return c.fail(
                    "geometry.angle_deg",
                    format!("must be in (0, 360] (got {})", num(*angle_deg)),
                );
            }
            c.positive("geometry.thickness", *thickness)?;
        }
        _ => shells::geometry(&c, d)?,
    }

    // mesh
    match (d.geometry.takes_mesh(), d.mesh.given) {
        (true, false) => {
            return c.fail(
                "mesh",
                format!(
                    "is required for geometry kind '{}' ({{\"nx\": .., \"ny\": .., \"element\": \"tri\" or \"quad\"}})",
                    d.geometry.kind_name()
                ),
            )
        }
        (false, true) => {
            return c.fail(
                "mesh",
                format!(
                    "is not given for geometry kind '{}': {}",
                    d.geometry.kind_name(),
                    if d.geometry.kind_name() == "gmsh" {
                        "the mesh is the one in the file geometry.path"
                    } else {
                        "the honeycomb is meshed from its wall, pitch (or along and across) and layers"
                    }
                ),
            )
        }
        _ => {}
    }
    if d.geometry.takes_mesh() {
        check_mesh(&c, d)?;
    }
    if !d.geometry.is_structured() && d.geometry.kind_name() != "gmsh" {
        let nodes = d.geometry.node_set_names().unwrap_or_default();
        let elements = d.geometry.element_set_names().unwrap_or_default();
        set_names(d, file, &nodes, &elements, true)?;
    } else if d.geometry.is_structured() {
        set_names(d, file, &[], &[], false)?;
    }
    let h_e = d.element_size();
    validate_rest(&c, d, h_e)
}

/// The cell counts of a structured or curved mesh.
fn check_mesh(c: &Checker, d: &Design) -> Check {
    c.count("mesh.nx", d.mesh.nx, 1)?;
    c.count("mesh.ny", d.mesh.ny, 1)?;
    let per_cell: u64 = if d.mesh.element == ElementKind::Tri {
        2
    } else {
        1
    };
    let total = (d.mesh.nx as u128) * (d.mesh.ny as u128) * per_cell as u128;
    if total > MAX_ELEMENTS as u128 {
        return c.fail(
            "mesh",
            format!(
                "too many elements: {} x {} cells{} = {} elements (at most {})",
                d.mesh.nx,
                d.mesh.ny,
                if per_cell == 2 { " x 2 triangles" } else { "" },
                total,
                MAX_ELEMENTS
            ),
        );
    }
    Ok(())
}

/// The material, actuation, supports, loads, probes, illumination, objective, constraints,
/// filter, optimizer and solver.
fn validate_rest(c: &Checker, d: &Design, h_e: f64) -> Check {
    // material
    c.positive("material.young", d.material.young)?;
    let nu = d.material.poisson;
    c.finite("material.poisson", nu)?;
    if !(nu > -1.0 && nu < 0.5) {
        return c.fail(
            "material.poisson",
            format!("must be in (-1, 0.5) (got {})", num(nu)),
        );
    }

    // actuation (in a thermal design the zero strain with the thermal director), and the
    // thermal section (docs/design-files.md, "thermal")
    crate::thermal::check(d, c.file)?;
    crate::dynamics::check(d, c.file)?;
    let a = &d.actuation;
    for (field, v) in [
        ("actuation.strain_parallel", a.strain_parallel),
        ("actuation.strain_perpendicular", a.strain_perpendicular),
    ] {
        c.finite(field, v)?;
        if v.abs() > 0.5 {
            return c.fail(
                field,
                format!(
                    "must be in [-0.5, 0.5] (got {}): the model is a small-strain model",
                    num(v)
                ),
            );
        }
    }
    let given = [
        !a.director_deg.is_nan(),
        a.director.is_some(),
        a.director_file.is_some(),
    ];
    match given {
        [false, false, false] => {
            return c.fail(
                "actuation.director_deg",
                "is required (or actuation.director, a global direction [dx, dy, dz], or \
                 actuation.director_file, a file of one direction per element)",
            )
        }
        [true, true, false] => {
            return c.fail(
                "actuation.director",
                "give either director_deg (an angle from x in the xy plane) or director (a \
                 global direction), not both",
            )
        }
        [_, _, true] if given.iter().filter(|g| **g).count() > 1 => {
            return c.fail(
                "actuation.director_file",
                "give one of director_deg (an angle from x in the xy plane), director (a \
                 global direction) and director_file (one direction per element), not two",
            )
        }
        _ => {}
    }
    if given[0] {
        c.finite("actuation.director_deg", a.director_deg)?;
    }
    if let Some(v) = &a.director {
        c.vec3("actuation.director", v)?;
        if v.iter().all(|x| *x == 0.0) {
            return c.fail("actuation.director", "must not be the zero vector");
        }
    }
    if a.director_file
        .as_ref()
        .is_some_and(|p| p.as_os_str().is_empty())
    {
        return c.fail(
            "actuation.director_file",
            "must name a file (relative to the design's folder)",
        );
    }
    if let Profile::Exponential { penetration_depth } = a.profile {
        c.positive("actuation.profile.penetration_depth", penetration_depth)?;
    }

    supports::supports(c, d, h_e)?;

    // loads
    for (i, l) in d.loads.iter().enumerate() {
        let f = format!("loads[{i}]");
        match l {
            Load::EdgeMoment { edge, moment } => {
                c.edge(&format!("{f}.edge"), &d.geometry, edge)?;
                c.vec3(&format!("{f}.moment"), moment)?;
            }
            Load::EdgeForce { edge, force } => {
                c.edge(&format!("{f}.edge"), &d.geometry, edge)?;
                c.vec3(&format!("{f}.force"), force)?;
            }
            Load::PointForce { at, force } => {
                c.on_shell(&format!("{f}.at"), "the point", &d.geometry, h_e, at)?;
                c.vec3(&format!("{f}.force"), force)?;
            }
            Load::Gravity {
                density,
                acceleration,
            } => {
                c.positive(&format!("{f}.density"), *density)?;
                c.vec3(&format!("{f}.acceleration"), acceleration)?;
            }
        }
    }

    // probes
    for (name, p) in &d.probes {
        let f = format!("probes.{name}");
        if name.trim().is_empty() {
            return c.fail("probes", "a probe name must not be empty");
        }
        c.on_shell(
            &f,
            &format!("probe '{name}' at"),
            &d.geometry,
            h_e,
            &p.point(),
        )?;
        if let Probe::OnEdge { at, edge } = p {
            c.edge(&format!("{f}.edge"), &d.geometry, edge)?;
            let de = d
                .geometry
                .distance_to_edge(edge.clone(), at[0], at[1])
                .unwrap_or(0.0);
            if de > h_e {
                return c.fail(
                    &f,
                    format!(
                        "probe '{name}' lies {} from edge {edge}, more than one element size ({})",
                        sig(de),
                        sig(h_e)
                    ),
                );
            }
        }
    }

    // illumination
    match &d.illumination {
        Illumination::Optimise {} => {}
        Illumination::Uniform { level } => {
            c.finite("illumination.level", *level)?;
            if !(0.0..=1.0).contains(level) {
                return c.fail(
                    "illumination.level",
                    format!("must be in [0, 1] (got {})", num(*level)),
                );
            }
        }
        Illumination::Rects { rects } => {
            for (i, r) in rects.iter().enumerate() {
                let f = format!("illumination.rects[{i}]");
                for (j, v) in r.iter().enumerate() {
                    c.finite(&format!("{f}[{j}]"), *v)?;
                }
                if !(r[0] < r[2] && r[1] < r[3]) {
                    return c.fail(
                        &f,
                        format!(
                            "must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1 (got [{}, {}, {}, {}])",
                            num(r[0]),
                            num(r[1]),
                            num(r[2]),
                            num(r[3])
                        ),
                    );
                }
            }
        }
        Illumination::File { path } => {
            if path.as_os_str().is_empty() {
                return c.fail("illumination.path", "must name a pattern.csv file");
            }
        }
        Illumination::Regions { regions, level } => {
            c.finite("illumination.level", *level)?;
            if !(0.0..=1.0).contains(level) {
                return c.fail(
                    "illumination.level",
                    format!("must be in [0, 1] (got {})", num(*level)),
                );
            }
            for (i, r) in regions.iter().enumerate() {
                if let Some([x0, x1]) = r.x_range() {
                    if !(x0.is_finite() && x1.is_finite() && x0 < x1) {
                        return c.fail(
                            format!("illumination.regions[{i}].x"),
                            format!(
                                "must be [x0, x1] with finite x0 < x1 (got [{}, {}])",
                                num(x0),
                                num(x1)
                            ),
                        );
                    }
                }
            }
            if regions.is_empty() {
                return c.fail("illumination.regions", "must name at least one element set");
            }
        }
    }
    let optimise = d.illumination.is_optimise();
    if optimise {
        for (present, field) in [
            (d.objective.is_some(), "objective"),
            (d.constraints.is_some(), "constraints"),
            (d.filter.is_some(), "filter"),
            (d.optimizer.is_some(), "optimizer"),
        ] {
            if !present {
                return c.fail(field, "is required when illumination.kind is 'optimise'");
            }
        }
    }

    // objective, constraints, design domain, filter and optimizer
    optimisation::optimisation(c, d, optimise)?;

    // solver
    let s = &d.solver;
    c.count("solver.load_steps", s.load_steps, 1)?;
    c.fraction("solver.newton_tolerance", s.newton_tolerance, true)?;
    c.count("solver.max_newton_iterations", s.max_newton_iterations, 1)?;
    c.fraction("solver.min_step", s.min_step, false)?;
    if s.secant_steps > 50 {
        return c.fail(
            "solver.secant_steps",
            format!("must be in 0..=50 (got {})", s.secant_steps),
        );
    }
    c.fraction("solver.secant_window", s.secant_window, true)?;
    path_following::path_following(c, s)?;
    path_following::path_following_applies(c, d, optimise)
}

impl Design {
    /// Checks every range and cross-reference, without reading any file; `file` names the
    /// design in messages.
    pub fn validate(&self, file: &Path) -> Result<(), DesignError> {
        validate(self, file)
    }
}
