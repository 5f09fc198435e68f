//! The human summary of a design that `lce-design check` prints.

use std::fmt::Write as _;

use crate::format::{num, sig, vec_str};
use crate::schema::{
    Design, Edge, ElementKind, Geometry, Illumination, Load, Normal, Objective, OptimizerMethod,
    Probe, Profile, SupportKind,
};

fn edge_nodes(d: &Design, e: &Edge) -> usize {
    if !d.geometry.is_structured() {
        return d
            .shell_mesh()
            .ok()
            .and_then(|m| m.node_sets.get(e.as_str()).map(|s| s.len()))
            .unwrap_or(0);
    }
    match e {
        Edge::XMin | Edge::XMax | Edge::RMin | Edge::RMax => d.mesh.ny + 1,
        _ => d.mesh.nx + 1,
    }
}

/// The geometry line of the curved, honeycomb and Gmsh kinds, with their named sets.
fn describe_shell(d: &Design) -> String {
    let sets = |names: Option<Vec<String>>| match names {
        Some(n) if !n.is_empty() => n.join(", "),
        _ => "none".to_string(),
    };
    let named = format!(
        "\n              node sets (edges): {}; element sets (regions): {}",
        sets(d.geometry.node_set_names()),
        sets(d.geometry.element_set_names())
    );
    let body = match &d.geometry {
        Geometry::Cylinder {
            radius,
            length,
            angle_deg,
            thickness,
        } => format!(
            "cylinder about z, radius {}, z in [0, {}], angle 0 to {} deg{}; thickness {}",
            num(*radius),
            num(*length),
            num(*angle_deg),
            if *angle_deg == 360.0 {
                ": a closed band with one seam"
            } else {
                ""
            },
            num(*thickness)
        ),
        Geometry::Hemisphere {
            radius,
            hole_deg,
            angle_deg,
            thickness,
        } => format!(
            "hemisphere, radius {}, pole on +z, polar hole to colatitude {} deg, longitude 0 to {} deg{}; thickness {}",
            num(*radius),
            num(*hole_deg),
            num(*angle_deg),
            if *angle_deg == 360.0 { " (whole)" } else { "" },
            num(*thickness)
        ),
        Geometry::Honeycomb {
            length,
            width,
            wall,
            pitch,
            along,
            across,
            layers,
            thickness,
        } => format!(
            "honeycomb {} x {} (x in [0, {}], y in [0, {}], z = 0) of hexagonal holes, walls {} wide, {}, {layers} layer(s) of triangles per half wall; thickness {}",
            num(*length),
            num(*width),
            num(*length),
            num(*width),
            num(*wall),
            match (pitch, along, across) {
                (Some(p), _, _) => format!("pitch {}", num(*p)),
                (None, a, b) => format!(
                    "{} holes along and {} rows across",
                    a.unwrap_or(0),
                    b.unwrap_or(0)
                ),
            },
            num(*thickness)
        ),
        Geometry::Gmsh {
            path, thickness, ..
        } => format!(
            "Gmsh mesh {}, thickness {}",
            d.resolve(path).display(),
            num(*thickness)
        ),
        Geometry::Rectangle { .. } | Geometry::Annulus { .. } => String::new(),
    };
    body + &named
}

/// The actuation lines: the light's strain, director and profile, and what they do to a
/// free strip.
fn describe_actuation(w: &mut String, d: &Design, h: f64) {
    let a = &d.actuation;
    let profile = match a.profile {
        Profile::Exponential { penetration_depth } => format!(
            "exponential, penetration depth {} (= {} h)",
            num(penetration_depth),
            sig(penetration_depth / h)
        ),
        Profile::Linear {} => "linear (0 on the dark face, 1 on the lit face)".to_string(),
        Profile::Uniform {} => "uniform (in-plane strain only, no bending)".to_string(),
        Profile::Gradient {} => "gradient (-1 dark face, +1 lit face: pure bending)".to_string(),
    };
    let _ = writeln!(
        w,
        "actuation:    strain along the director {}, across {}; director {}; profile {}",
        num(a.strain_parallel),
        num(a.strain_perpendicular),
        match (&a.director_file, &a.director) {
            (Some(p), _) => format!(
                "per element from {}, projected on each element's plane",
                p.display()
            ),
            (None, Some(v)) => format!("{} projected on each element's plane", vec_str(v)),
            (None, None) => format!("at {} deg from x", num(a.director_deg)),
        },
        profile
    );
    let act = lce_fem::section::Actuation {
        strain_parallel: a.strain_parallel,
        strain_perpendicular: a.strain_perpendicular,
        profile: a.profile.to_fem(),
    };
    let kappa = act.strip_curvature(h);
    let mean = act.strip_mean_strain(h);
    let radius = if kappa != 0.0 {
        format!(", radius {}", sig(1.0 / kappa.abs()))
    } else {
        String::new()
    };
    let _ = writeln!(
        w,
        "              at full light (nu = 0, free strip): mean strain {} and curvature {}{radius} \
         along the director",
        sig(mean),
        sig(kappa)
    );
}

fn describe(d: &Design) -> String {
    let mut s = String::new();
    let w = &mut s;
    let src = d
        .source
        .as_ref()
        .map(|p| format!(" ({})", p.display()))
        .unwrap_or_default();
    let _ = writeln!(w, "design '{}'{src}", d.name);
    if let Some(desc) = &d.description {
        let _ = writeln!(w, "  {desc}");
    }
    let h = d.geometry.thickness();
    match &d.geometry {
        Geometry::Rectangle {
            length,
            width,
            thickness,
        } => {
            let _ = writeln!(
                w,
                "geometry:     rectangle {} x {}, thickness {} (x in [0, {}], y in [0, {}], z = 0)",
                num(*length),
                num(*width),
                num(*thickness),
                num(*length),
                num(*width)
            );
        }
        Geometry::Annulus {
            inner_radius,
            outer_radius,
            angle_deg,
            thickness,
        } => {
            let slit = if *angle_deg == 360.0 {
                ": a slit ring, edges theta_min and theta_max coincide"
            } else {
                ""
            };
            let _ = writeln!(
                w,
                "geometry:     annulus r in [{}, {}], angle 0 to {} deg{slit}; thickness {}",
                num(*inner_radius),
                num(*outer_radius),
                num(*angle_deg),
                num(*thickness)
            );
        }
        _ => {
            let _ = writeln!(w, "geometry:     {}", describe_shell(d));
        }
    }
    let cells = match d.geometry {
        Geometry::Rectangle { .. } => format!("{} x {} cells", d.mesh.nx, d.mesh.ny),
        Geometry::Annulus { .. } => {
            format!("{} radial x {} circumferential cells", d.mesh.nx, d.mesh.ny)
        }
        Geometry::Cylinder { .. } => {
            format!("{} axial x {} circumferential cells", d.mesh.nx, d.mesh.ny)
        }
        Geometry::Hemisphere { .. } => {
            format!(
                "{} meridional x {} circumferential cells",
                d.mesh.nx, d.mesh.ny
            )
        }
        Geometry::Honeycomb { .. } => "the honeycomb's walls".to_string(),
        Geometry::Gmsh { .. } => "from the Gmsh file".to_string(),
    };
    let _ = writeln!(
        w,
        "mesh:         {cells}, {}: {} elements, {} nodes, {} dofs; element size {}",
        match (d.geometry.takes_mesh(), d.mesh.element) {
            (false, _) => "3-node triangles and quadrilaterals as given",
            (true, ElementKind::Tri) => "3-node triangles (2 per cell)",
            (true, ElementKind::Quad) => "4-node quadrilaterals",
        },
        d.n_elements(),
        d.n_nodes(),
        6 * d.n_nodes(),
        sig(d.element_size())
    );
    let _ = writeln!(
        w,
        "material:     linear elastic, E = {}, nu = {}",
        num(d.material.young),
        num(d.material.poisson)
    );
    match &d.thermal {
        Some(t) => w.push_str(&crate::thermal::describe(t)),
        None => describe_actuation(w, d, h),
    }
    for (i, sup) in d.supports.iter().enumerate() {
        let label = if i == 0 {
            "supports:    "
        } else {
            "             "
        };
        let kind = match (sup.kind, sup.normal) {
            (SupportKind::Symmetric, Some(Normal::Axis(n))) => {
                format!("symmetric (plane normal {n:?})").to_lowercase()
            }
            (SupportKind::Symmetric, Some(Normal::Vector(n))) => {
                format!("symmetric (plane normal {})", vec_str(&n))
            }
            (SupportKind::Fixed, _) => {
                let dofs: Vec<String> = sup
                    .dofs
                    .iter()
                    .flatten()
                    .map(|x| format!("{x:?}").to_lowercase())
                    .collect();
                format!("fixed ({})", dofs.join(", "))
            }
            (k, _) => format!("{k:?}").to_lowercase(),
        };
        let at = match (&sup.edge, &sup.node) {
            (Some(e), _) => format!("edge {e} ({} nodes)", edge_nodes(d, e)),
            (None, Some(p)) => format!("the node nearest to {}", vec_str(p)),
            _ => "?".to_string(),
        };
        let _ = writeln!(w, "{label} {kind} on {at}");
    }
    if d.loads.is_empty() {
        let _ = writeln!(w, "loads:        none");
    }
    for (i, l) in d.loads.iter().enumerate() {
        let label = if i == 0 {
            "loads:       "
        } else {
            "             "
        };
        let t = match l {
            Load::EdgeMoment { edge, moment } => {
                format!(
                    "moment {} on edge {edge} (total, spread over the edge)",
                    vec_str(moment)
                )
            }
            Load::EdgeForce { edge, force } => {
                format!(
                    "force {} on edge {edge} (total, spread over the edge)",
                    vec_str(force)
                )
            }
            Load::PointForce { at, force } => {
                format!(
                    "force {} at the node nearest to {}",
                    vec_str(force),
                    vec_str(at)
                )
            }
            Load::Gravity {
                density,
                acceleration,
            } => format!(
                "self-weight of density {} under the acceleration {} (lumped to the nodes)",
                num(*density),
                vec_str(acceleration)
            ),
        };
        let _ = writeln!(w, "{label} {t}");
    }
    if d.probes.is_empty() {
        let _ = writeln!(w, "probes:       none");
    }
    for (i, (name, p)) in d.probes.iter().enumerate() {
        let label = if i == 0 {
            "probes:      "
        } else {
            "             "
        };
        let t = match p {
            Probe::Point(pt) => format!("{name} at {}", vec_str(pt)),
            Probe::OnEdge { at, edge } => {
                format!("{name} at {} (nearest node of edge {edge})", vec_str(at))
            }
        };
        let _ = writeln!(w, "{label} {t}");
    }
    let illum = match &d.illumination {
        Illumination::Optimise {} => match &d.domain {
            None => format!(
                "optimised: one design variable per element ({} variables)",
                d.n_elements()
            ),
            Some(domain) => format!(
                "optimised on the design domain {} (one design variable per element of it), \
                 level {} elsewhere",
                domain.regions.join(", "),
                num(domain.outside_level)
            ),
        },
        Illumination::Uniform { level } => format!("uniform, level {}", num(*level)),
        Illumination::Rects { rects } => {
            let list: Vec<String> = rects
                .iter()
                .map(|r| {
                    format!(
                        "[{}, {}, {}, {}]",
                        num(r[0]),
                        num(r[1]),
                        num(r[2]),
                        num(r[3])
                    )
                })
                .collect();
            format!(
                "level 1 in {} rectangle(s) {} (by element centroid), 0 elsewhere",
                rects.len(),
                list.join(", ")
            )
        }
        Illumination::File { path } => {
            format!("from the pattern file {}", d.resolve(path).display())
        }
        Illumination::Regions { regions, level } => format!(
            "level {} on the element set(s) {}, 0 elsewhere",
            num(*level),
            regions
                .iter()
                .map(|r| match r.x_range() {
                    None => r.name().to_string(),
                    Some([x0, x1]) => format!("{} at {} <= x <= {}", r.name(), num(x0), num(x1)),
                })
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let _ = writeln!(w, "illumination: {illum}");
    if let Some(s) = &d.dynamics {
        w.push_str(&crate::dynamics::describe(s));
    }
    if let Some(o) = &d.objective {
        let l = d.geometry.length_scale();
        let t = match o {
            Objective::Position { probe, target } => {
                let dist = d
                    .probes
                    .get(probe)
                    .map(|p| {
                        let r = p.point();
                        let dd = ((target[0] - r[0]).powi(2)
                            + (target[1] - r[1]).powi(2)
                            + (target[2] - r[2]).powi(2))
                        .sqrt();
                        format!(" ({} from its reference position)", sig(dd))
                    })
                    .unwrap_or_default();
                format!(
                    "position: minimise |x_{probe} - {}|^2 / L^2, L = {}{dist}",
                    vec_str(target),
                    num(l)
                )
            }
            Objective::TipDisplacement { edge, direction } => format!(
                "tip_displacement: maximise the mean displacement of edge {edge} along {}",
                vec_str(direction)
            ),
            Objective::Path {
                probe,
                targets,
                transition_penalty,
            } => format!(
                "path: probe {probe} through {} targets (first {}, last {}), transition penalty {}",
                targets.len(),
                targets.first().map(vec_str).unwrap_or_default(),
                targets.last().map(vec_str).unwrap_or_default(),
                num(*transition_penalty)
            ),
        };
        let _ = writeln!(w, "objective:    {t}");
    }
    if let Some(k) = &d.constraints {
        if let Some(s) = k.illuminated_fraction_max {
            let _ = writeln!(w, "constraint:   illuminated area fraction <= {}", num(s));
        }
        if let Some(p) = k.absorbed_power_max {
            let _ = writeln!(w, "constraint:   absorbed power <= {} W", num(p));
        }
        if let Some(nd) = k.non_discreteness_max {
            let _ = writeln!(
                w,
                "constraint:   non-discreteness <= {} at the final beta",
                num(nd)
            );
        }
    }
    if let Some(f) = &d.filter {
        let _ = writeln!(
            w,
            "filter:       radius {} ({} element sizes), projection eta {}, beta up to {}",
            num(f.radius),
            sig(f.radius / d.element_size()),
            num(f.projection.eta),
            num(f.projection.beta_max)
        );
    }
    if let Some(o) = &d.optimizer {
        let _ = writeln!(
            w,
            "optimizer:    {}, at most {} iterations, tolerance {}, move limit {}",
            match o.method {
                OptimizerMethod::Mma => "MMA",
                OptimizerMethod::Oc => "OC",
            },
            o.max_iterations,
            num(o.tolerance),
            num(o.move_limit)
        );
    }
    let sv = &d.solver;
    let _ = writeln!(
        w,
        "solver:       {} load steps, Newton tolerance {}, at most {} iterations per step, \
         line search {}, smallest step {}, secant steps {} (window {}), coarse-mesh start {}",
        sv.load_steps,
        num(sv.newton_tolerance),
        sv.max_newton_iterations,
        if sv.line_search { "on" } else { "off" },
        num(sv.min_step),
        sv.secant_steps,
        num(sv.secant_window),
        match (sv.coarse_start, d.geometry.is_structured()) {
            (true, true) if d.actuation.director_file.is_some() => {
                "off (the director file is for this mesh's elements)"
            }
            (true, true) => "on",
            (true, false) => "off (it applies to the structured rectangle and annulus only)",
            (false, _) => "off",
        }
    );
    s
}

impl Design {
    /// A human summary for `lce-design check`.
    pub fn describe(&self) -> String {
        describe(self)
    }
}
