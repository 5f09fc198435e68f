//! Design files for the tests, built as JSON values (docs/design-files.md): a constructor for
//! the clamped cantilever strip most tests run, a method per part of the file, and dotted-path
//! edits (`set("geometry.thickness", -1.0)`) for everything else.

use std::path::PathBuf;

use serde_json::{json, Value};

/// A design file's contents.
#[derive(Clone, Debug)]
pub struct Design(Value);

/// The path of a file in the shipped `designs/` folder.
pub fn shipped(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../designs")).join(name)
}

impl Design {
    /// A flat rectangle `length` × `width` of thickness 1 and material E = 1, ν = 0.3; no
    /// mesh, actuation, supports, probes or illumination yet.
    pub fn strip(name: &str, length: f64, width: f64) -> Design {
        Design(json!({
            "name": name,
            "geometry": {"kind": "rectangle", "length": length, "width": width, "thickness": 1.0},
            "material": {"young": 1.0, "poisson": 0.3},
        }))
    }

    /// The strip of [`Design::strip`] on `cells` = (nx, ny) cells, contracting by
    /// `strain_parallel` where lit ([`Design::contraction`]), clamped at x = 0, with the probe
    /// `tip` at the middle of the free end (length, width / 2, 0).
    pub fn cantilever(
        name: &str,
        [length, width]: [f64; 2],
        [nx, ny]: [usize; 2],
        strain_parallel: f64,
    ) -> Design {
        Design::strip(name, length, width)
            .mesh(nx, ny)
            .contraction(strain_parallel)
            .clamped("x_min")
            .probe("tip", [length, width / 2.0, 0.0])
    }

    /// A shipped design of `designs/`, read as it is.
    pub fn shipped(name: &str) -> Design {
        let path = shipped(name);
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        Design(serde_json::from_str(&text).unwrap())
    }

    /// `nx` × `ny` cells, each split into triangles.
    pub fn mesh(self, nx: usize, ny: usize) -> Design {
        self.set("mesh", json!({"nx": nx, "ny": ny, "element": "tri"}))
    }

    /// Light contracts the lit face by `strain_parallel` along a director at 0°, nothing
    /// across it, with the exponential profile of penetration depth 0.1.
    pub fn contraction(self, strain_parallel: f64) -> Design {
        self.set(
            "actuation",
            json!({
                "strain_parallel": strain_parallel,
                "strain_perpendicular": 0.0,
                "director_deg": 0.0,
                "profile": {"kind": "exponential", "penetration_depth": 0.1},
            }),
        )
    }

    /// One more support: the edge `edge` clamped.
    pub fn clamped(mut self, edge: &str) -> Design {
        let supports = self.slot("supports");
        if supports.is_null() {
            *supports = json!([]);
        }
        supports
            .as_array_mut()
            .unwrap()
            .push(json!({"edge": edge, "kind": "clamped"}));
        self
    }

    /// One more probe, `name` at the reference point `at`.
    pub fn probe(self, name: &str, at: [f64; 3]) -> Design {
        self.set(&format!("probes.{name}"), json!(at))
    }

    /// Uniform light of level `level`.
    pub fn uniform_light(self, level: f64) -> Design {
        self.set("illumination", json!({"kind": "uniform", "level": level}))
    }

    /// Light on the rectangles `[x0, y0, x1, y1]`, dark elsewhere.
    pub fn lit_rects(self, rects: &[[f64; 4]]) -> Design {
        self.set("illumination", json!({"kind": "rects", "rects": rects}))
    }

    /// The illumination is to be optimised (docs/design-files.md, the optimisation problem).
    pub fn optimised(self) -> Design {
        self.set("illumination", json!({"kind": "optimise"}))
    }

    /// Objective: bring the probe `probe` to `target`.
    pub fn position(self, probe: &str, target: [f64; 3]) -> Design {
        self.set(
            "objective",
            json!({"kind": "position", "probe": probe, "target": target}),
        )
    }

    /// Objective: move the edge `edge` as far as possible along `direction`.
    pub fn tip_displacement(self, edge: &str, direction: [f64; 3]) -> Design {
        self.set(
            "objective",
            json!({"kind": "tip_displacement", "edge": edge, "direction": direction}),
        )
    }

    /// Objective: bring the probe `probe` to each of `targets` in turn, one pattern each.
    pub fn path(self, probe: &str, targets: &[[f64; 3]]) -> Design {
        self.set(
            "objective",
            json!({"kind": "path", "probe": probe, "targets": targets}),
        )
    }

    /// The weight of the change between successive patterns of a path objective.
    pub fn transition_penalty(self, gamma: f64) -> Design {
        self.set("objective.transition_penalty", gamma)
    }

    /// At most the fraction `fraction` of the area lit.
    pub fn area_limit(self, fraction: f64) -> Design {
        self.set("constraints.illuminated_fraction_max", fraction)
    }

    /// At most `limit` of non-discreteness (grey cells) in the final pattern.
    pub fn non_discreteness_limit(self, limit: f64) -> Design {
        self.set("constraints.non_discreteness_max", limit)
    }

    /// The density filter of radius `radius`.
    pub fn filter(self, radius: f64) -> Design {
        self.set("filter.radius", radius)
    }

    /// The Heaviside projection after the filter: threshold `eta`, continuation up to
    /// `beta_max`.
    pub fn projection(self, eta: f64, beta_max: f64) -> Design {
        self.set(
            "filter.projection",
            json!({"eta": eta, "beta_max": beta_max}),
        )
    }

    /// MMA with at most `max_iterations` iterations, stopping at a relative change of
    /// `tolerance`, each variable moving at most `move_limit` per iteration.
    pub fn mma(self, max_iterations: usize, tolerance: f64, move_limit: f64) -> Design {
        self.set(
            "optimizer",
            json!({
                "method": "mma",
                "max_iterations": max_iterations,
                "tolerance": tolerance,
                "move_limit": move_limit,
            }),
        )
    }

    /// The value at the dotted path `path` ("geometry.length", "supports.0.kind") set to
    /// `value`; objects on the way are created.
    pub fn set(mut self, path: &str, value: impl Into<Value>) -> Design {
        *self.slot(path) = value.into();
        self
    }

    /// The field at the dotted path `path` removed (it must be there).
    pub fn remove(mut self, path: &str) -> Design {
        let (parent, key) = match path.rsplit_once('.') {
            Some((parent, key)) => (self.slot(parent), key),
            None => (&mut self.0, path),
        };
        let gone = parent.as_object_mut().and_then(|o| o.remove(key));
        assert!(gone.is_some(), "the design has no '{path}' to remove");
        self
    }

    /// The value at the dotted path `path`, if the design has it.
    pub fn get(&self, path: &str) -> Option<&Value> {
        self.0.pointer(&format!("/{}", path.replace('.', "/")))
    }

    /// The file's text: pretty-printed JSON.
    pub fn text(&self) -> String {
        serde_json::to_string_pretty(&self.0).unwrap()
    }

    /// The value at `path`, created (as null, inside new objects) if missing.
    fn slot(&mut self, path: &str) -> &mut Value {
        path.split('.')
            .fold(&mut self.0, |v, key| match key.parse::<usize>() {
                Ok(i) => &mut v[i],
                Err(_) => &mut v[key],
            })
    }
}
