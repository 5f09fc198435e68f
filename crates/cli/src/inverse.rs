//! `lce-design inverse fit SWEEP.json`: optimise one design per target ratio, take each
//! optimum's `pattern_center`, and fit the centre's coordinate along the length as a
//! polynomial of the ratio by least squares (thesis Fig. 2.9).
//!
//! Sweep file (unknown fields are errors):
//! `{"base": "pinch.json", "ratios": [0.6, 0.7, ...], "origin": [x, y, z], "span": [dx, dy, dz],
//!   "degree": 2}`: the base design (relative to the sweep file), whose objective must be
//! `position`; target(r) = origin + r · span; `degree` defaults to 2.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use lce_output::result::{LookupShape, Optimised, RefinedShape, Status, Timing};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::atomic;
use crate::optimise::{self, OptimiseArgs};
use crate::problem::{bad, failed, CommandError};
use lce_designfile::{self as design, build};
use lce_opt::objective::distance;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    pub base: PathBuf,
    pub ratios: Vec<f64>,
    pub origin: [f64; 3],
    pub span: [f64; 3],
    #[serde(default = "default_degree")]
    pub degree: usize,
}

fn default_degree() -> usize {
    2
}

/// Read and check a sweep file; returns it and the base design's text.
pub fn load_sweep(path: &Path) -> Result<(Sweep, String, PathBuf), CommandError> {
    let text = std::fs::read_to_string(path).map_err(|e| CommandError {
        code: 2,
        error: anyhow!("{}: cannot read the file: {e}", path.display()),
    })?;
    let sweep: Sweep = serde_json::from_str(&text).map_err(|e| CommandError {
        code: 2,
        error: anyhow!("{}: {e}", path.display()),
    })?;
    if sweep.ratios.len() < sweep.degree + 1 {
        return Err(bad(
            path,
            "ratios",
            format!(
                "a degree-{} fit needs at least {} ratios (got {})",
                sweep.degree,
                sweep.degree + 1,
                sweep.ratios.len()
            ),
        ));
    }
    if sweep
        .ratios
        .iter()
        .chain(&sweep.origin)
        .chain(&sweep.span)
        .any(|v| !v.is_finite())
    {
        return Err(bad(path, "ratios", "every number must be finite"));
    }
    if sweep.degree > 6 {
        return Err(bad(path, "degree", "must be in [0, 6]"));
    }
    let base = path.parent().unwrap_or(Path::new(".")).join(&sweep.base);
    let base_text = std::fs::read_to_string(&base)
        .map_err(|e| bad(path, "base", format!("cannot read {}: {e}", base.display())))?;
    // absolute, so that curve.json can be used from any folder
    let base = std::fs::canonicalize(&base).unwrap_or(base);
    let d = design::parse_design(&base_text, &base)?;
    if !matches!(d.objective, Some(design::Objective::Position { .. })) {
        return Err(bad(
            path,
            "base",
            "the base design's objective must be 'position'",
        ));
    }
    Ok((sweep, base_text, base))
}

/// Least-squares polynomial fit y ≈ Σ_k c_k x^k, coefficients returned highest degree first,
/// solved by a QR factorisation of the Vandermonde matrix; with R² = 1 − SS_res/SS_tot and
/// the residuals y − ŷ.
pub fn polyfit(x: &[f64], y: &[f64], degree: usize) -> (Vec<f64>, f64, Vec<f64>) {
    let n = x.len();
    let a = DMatrix::from_fn(n, degree + 1, |i, j| x[i].powi((degree - j) as i32));
    let b = DVector::from_column_slice(y);
    let qr = a.clone().qr();
    let qtb = qr.q().transpose() * &b;
    let c = qr
        .r()
        .solve_upper_triangular(&qtb)
        .unwrap_or_else(|| DVector::from_element(degree + 1, f64::NAN));
    let fitted = &a * &c;
    let residuals: Vec<f64> = (0..n).map(|i| y[i] - fitted[i]).collect();
    let mean = y.iter().sum::<f64>() / n as f64;
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = residuals.iter().map(|r| r * r).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    (c.iter().copied().collect(), r2, residuals)
}

pub fn fit(path: &Path, out: Option<PathBuf>) -> Result<u8, CommandError> {
    let t0 = Instant::now();
    let (sweep, base_text, base_path) = load_sweep(path)?;
    let base_design = design::parse_design(&base_text, &base_path)?;
    let built = build::build(&base_design).map_err(|e| CommandError {
        code: 2,
        error: anyhow!("{}: {e}", base_path.display()),
    })?;
    check_sweep_reach(path, &sweep, &base_design, &built)?;
    let dir =
        out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-sweep", base_design.name)));
    std::fs::create_dir_all(&dir)
        .map_err(|e| failed(format!("cannot create {}: {e}", dir.display())))?;
    let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
    let mut base_json: Value = serde_json::from_str(&base_text).map_err(|e| CommandError {
        code: 2,
        error: e.into(),
    })?;
    let runs: Vec<(f64, PathBuf, [f64; 3])> = sweep
        .ratios
        .iter()
        .map(|&r| {
            let target = [0, 1, 2].map(|k| sweep.origin[k] + r * sweep.span[k]);
            (r, dir.join(format!("ratio-{r:.4}")), target)
        })
        .collect();
    let mut designs = Vec::new();
    for (r, sub, target) in &runs {
        std::fs::create_dir_all(sub).map_err(failed)?;
        base_json["objective"]["target"] = json!(target);
        base_json["name"] = json!(format!("{}-r{r:.4}", base_design.name));
        let f = sub.join("design.json");
        atomic::write_atomic(
            &f,
            serde_json::to_string_pretty(&base_json).unwrap().as_bytes(),
        )
        .map_err(|e| CommandError {
            code: 1,
            error: e.into(),
        })?;
        designs.push(f);
    }
    // relative pattern file paths of the base stay valid only next to it; the sweep copies
    // the design, so a 'file' illumination is not supported here (the base optimises anyway)
    let outcomes: Vec<Result<(f64, Value), CommandError>> = runs
        .par_iter()
        .zip(&designs)
        .map(|((r, sub, _), f)| {
            let code = optimise::run(OptimiseArgs {
                design: Some(f.clone()),
                out: Some(sub.clone()),
                resume: None,
                checkpoint_every: 0,
                stop_after: None,
                quiet: true,
            })?;
            let res: Value = serde_json::from_str(
                &std::fs::read_to_string(sub.join("result.json")).map_err(|e| CommandError {
                    code: 1,
                    error: e.into(),
                })?,
            )
            .map_err(|e| CommandError {
                code: 1,
                error: e.into(),
            })?;
            eprintln!(
                "ratio {r}: {} after {} iterations, pattern centre x = {}",
                res["status"], res["iterations"], res["pattern_center"][0]
            );
            if code != 0 {
                return Err(failed(format!("the optimisation for ratio {r} failed")));
            }
            Ok((*r, res))
        })
        .collect();
    let mut points = Vec::new();
    for o in outcomes {
        points.push(o?);
    }
    let x: Vec<f64> = points.iter().map(|(r, _)| *r).collect();
    let y: Vec<f64> = points
        .iter()
        .map(|(_, res)| res["pattern_center"][0].as_f64().unwrap_or(f64::NAN))
        .collect();
    if y.iter().any(|v| !v.is_finite()) {
        return Err(failed("an optimum has no lit region (no pattern centre)"));
    }
    let (coefficients, r2, residuals) = polyfit(&x, &y, sweep.degree);
    let curve = json!({
        "design": base_design.name,
        "base": base_path.display().to_string(),
        "sweep": path.display().to_string(),
        "degree": sweep.degree,
        "coefficients": coefficients,
        "r_squared": r2,
        "residuals": residuals,
        "origin": sweep.origin,
        "span": sweep.span,
        "points": runs.iter().zip(&points).map(|((r, sub, target), (_, res))| json!({
            "ratio": r, "center": res["pattern_center"][0], "target": target,
            "reached": res["probes"][probe_name(&base_design)]["position"], "folder": sub.display().to_string(),
        })).collect::<Vec<_>>(),
        "timing": {"total_s": t0.elapsed().as_secs_f64()},
    });
    atomic::write_atomic(
        &dir.join("curve.json"),
        serde_json::to_string_pretty(&curve).unwrap().as_bytes(),
    )
    .map_err(|e| CommandError {
        code: 1,
        error: e.into(),
    })?;
    lce_pictures::curve_png(
        &dir.join("curve.png"),
        &x,
        &y,
        &coefficients,
        r2,
        (1000, 750),
    )
    .map_err(|e| CommandError {
        code: 1,
        error: e.into(),
    })?;
    eprintln!(
        "fit: coefficients {coefficients:?} (highest degree first), R² = {r2:.5}; {}",
        dir.join("curve.json").display()
    );
    Ok(0)
}

fn probe_name(d: &design::Design) -> String {
    match &d.objective {
        Some(design::Objective::Position { probe, .. }) => probe.clone(),
        _ => String::new(),
    }
}

/// Value of a polynomial with coefficients highest degree first (Horner).
pub fn polyval(coefficients: &[f64], x: f64) -> f64 {
    coefficients.iter().fold(0.0, |acc, c| acc * x + c)
}

/// Translate a pattern along x by `shift`: each cell takes the level of the source cell whose
/// centroid is nearest to its own centroid moved back by `shift`; cells that would come from
/// outside the shell are dark. Returns the levels and whether anything was clipped.
pub fn translate_pattern(
    centroids: &[[f64; 3]],
    level: &[f64],
    shift: f64,
    x_range: [f64; 2],
) -> (Vec<f64>, bool) {
    // clipped: some lit source cell would be moved off the shell
    let clipped = centroids
        .iter()
        .zip(level)
        .any(|(c, l)| *l > 0.5 && (c[0] + shift < x_range[0] || c[0] + shift > x_range[1]));
    let out = centroids
        .iter()
        .map(|c| {
            let x = c[0] - shift;
            if x < x_range[0] || x > x_range[1] {
                return 0.0;
            }
            let j = (0..centroids.len())
                .min_by(|&a, &b| {
                    let da = (centroids[a][0] - x).powi(2) + (centroids[a][1] - c[1]).powi(2);
                    let db = (centroids[b][0] - x).powi(2) + (centroids[b][1] - c[1]).powi(2);
                    da.total_cmp(&db)
                })
                .expect("cells");
            level[j]
        })
        .collect();
    (out, clipped)
}

// ---------------------------------------------------------------------------------------------
// Unreachable targets
// ---------------------------------------------------------------------------------------------

/// What any pattern can reach (docs/design-files.md, "Unreachable targets"). Every fixed point
/// X_s (a node whose three translations are supported) stays where it is, and a material path
/// of undeformed length ℓ from it to the probe ends at most ℓ (1 + ε_max) away, ε_max =
/// max(|ε∥|, |ε⊥|): light contracts (or expands) a fibre by at most that strain, and the
/// elastic stretch it forces on dark neighbours is smaller (around a contracting disc in a
/// plate, (1 + ν)/2 of its strain). So the probe stays within
/// ℓ_s (1 + ε_max) of every X_s, with ℓ_s the shortest path from the probe to X_s along the
/// mesh edges of the undeformed shell (never shorter than the path within the shell). A
/// target outside one of these balls cannot be reached by any pattern. Not defined (None)
/// when the design has loads, which can stretch the shell, or no fixed point.
pub struct Reach {
    pub probe: String,
    pub strain: f64,
    /// Fixed point, path length from the probe, radius ℓ (1 + ε_max).
    fixed: Vec<([f64; 3], f64, f64)>,
}

/// A target outside the reach of a fixed point.
pub struct Unreachable {
    pub point: [f64; 3],
    pub distance: f64,
    pub path: f64,
    pub radius: f64,
}

/// Shortest path lengths from `from` to every node along the edges of the triangles
/// (Dijkstra; unreached nodes get infinity).
fn edge_path_lengths(mesh: &lce_fem::mesh::Mesh, from: usize) -> Vec<f64> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let n = mesh.n_nodes();
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            adj[a].push(b);
            adj[b].push(a);
        }
    }
    let mut dist = vec![f64::INFINITY; n];
    dist[from] = 0.0;
    // non-negative floats order like their bit patterns
    let mut heap = BinaryHeap::from([Reverse((0.0f64.to_bits(), from))]);
    while let Some(Reverse((bits, a))) = heap.pop() {
        let da = f64::from_bits(bits);
        if da > dist[a] {
            continue;
        }
        for &b in &adj[a] {
            let db = da + distance(mesh.nodes[a], mesh.nodes[b]);
            if db < dist[b] {
                dist[b] = db;
                heap.push(Reverse((db.to_bits(), b)));
            }
        }
    }
    dist
}

impl Reach {
    /// The reach of `probe` in a design (None without a bound, see above).
    pub fn of(d: &design::Design, built: &build::Built, probe: &str) -> Option<Reach> {
        if !d.loads.is_empty() {
            return None;
        }
        let node = built.probes.iter().find(|p| p.name == probe)?.node;
        let model = &built.model;
        let mesh = &model.mesh;
        let nd = lce_fem::model::NODE_DOFS;
        let paths = edge_path_lengths(mesh, node);
        let strain = d
            .actuation
            .strain_parallel
            .abs()
            .max(d.actuation.strain_perpendicular.abs());
        let fixed: Vec<([f64; 3], f64, f64)> = (0..mesh.n_nodes())
            .filter(|&n| (0..3).all(|k| model.equation[nd * n + k].is_none()))
            .filter(|&n| paths[n].is_finite())
            .map(|n| (mesh.nodes[n], paths[n], paths[n] * (1.0 + strain)))
            .collect();
        (!fixed.is_empty()).then(|| Reach {
            probe: probe.to_string(),
            strain,
            fixed,
        })
    }

    /// Err with the fixed point whose ball the target leaves by the most, if it leaves any.
    pub fn check(&self, target: [f64; 3]) -> Result<(), Unreachable> {
        let tol = 1e-9;
        let worst = self
            .fixed
            .iter()
            .map(|&(p, path, radius)| (p, path, radius, distance(p, target)))
            .filter(|&(_, _, radius, dist)| dist > radius * (1.0 + tol) + tol)
            .max_by(|a, b| (a.3 - a.2).total_cmp(&(b.3 - b.2)));
        match worst {
            None => Ok(()),
            Some((point, path, radius, distance)) => Err(Unreachable {
                point,
                distance,
                path,
                radius,
            }),
        }
    }

    /// The ratios r whose target origin + r · span passes [`check`](Self::check): the
    /// intersection of the intervals |origin + r span − X_s| ≤ radius_s; None if empty.
    pub fn ratios(&self, origin: [f64; 3], span: [f64; 3]) -> Option<[f64; 2]> {
        let mut lo = f64::NEG_INFINITY;
        let mut hi = f64::INFINITY;
        let a: f64 = span.iter().map(|v| v * v).sum();
        for &(p, _, radius) in &self.fixed {
            let o = [0, 1, 2].map(|k| origin[k] - p[k]);
            let b = 2.0 * (0..3).map(|k| o[k] * span[k]).sum::<f64>();
            let c = o.iter().map(|v| v * v).sum::<f64>() - radius * radius;
            if a == 0.0 {
                if c > 0.0 {
                    return None;
                }
                continue;
            }
            let disc = b * b - 4.0 * a * c;
            if disc < 0.0 {
                return None;
            }
            let s = disc.sqrt();
            lo = lo.max((-b - s) / (2.0 * a));
            hi = hi.min((-b + s) / (2.0 * a));
        }
        (lo <= hi).then_some([lo, hi])
    }

    /// Why `target` is out of reach, in words.
    pub fn explain(&self, target: [f64; 3], u: &Unreachable) -> String {
        format!(
            "the target ({:.3}, {:.3}, {:.3}) cannot be reached by any pattern: it is {:.3} from the fixed point ({:.3}, {:.3}, {:.3}) of the supports, and the probe '{}' stays within {:.3} of that point ({:.3} along the shell times 1 + {} for the largest actuation strain)",
            target[0], target[1], target[2], u.distance, u.point[0], u.point[1], u.point[2],
            self.probe, u.radius, u.path, self.strain
        )
    }
}

fn range_text(r: Option<[f64; 2]>) -> String {
    match r {
        Some([a, b]) => format!("[{a:.4}, {b:.4}]"),
        None => "none".to_string(),
    }
}

/// Reject, before any optimisation, a sweep ratio whose target no pattern can reach.
pub fn check_sweep_reach(
    path: &Path,
    sweep: &Sweep,
    d: &design::Design,
    built: &build::Built,
) -> Result<(), CommandError> {
    let Some(reach) = Reach::of(d, built, &probe_name(d)) else {
        return Ok(());
    };
    for &r in &sweep.ratios {
        let target = [0, 1, 2].map(|k| sweep.origin[k] + r * sweep.span[k]);
        if let Err(u) = reach.check(target) {
            return Err(bad(
                path,
                "ratios",
                format!(
                    "ratio {r}: {}; the reachable ratios of this sweep's target line lie in {}",
                    reach.explain(target, &u),
                    range_text(reach.ratios(sweep.origin, sweep.span))
                ),
            ));
        }
    }
    Ok(())
}

/// The interval around `r0` on which `inside` holds, found by stepping outward by `step` (at
/// most `max_steps` steps each way) and bisecting the crossing. None if `inside(r0)` fails;
/// an end stays None where `inside` still holds at the last step.
fn interval_around(
    inside: impl Fn(f64) -> bool,
    r0: f64,
    step: f64,
    max_steps: usize,
) -> Option<[Option<f64>; 2]> {
    if !inside(r0) {
        return None;
    }
    let side = |dir: f64| {
        let mut a = r0;
        for k in 1..=max_steps {
            let b = r0 + dir * step * k as f64;
            if !inside(b) {
                let (mut i, mut o) = (a, b);
                for _ in 0..60 {
                    let m = 0.5 * (i + o);
                    if inside(m) {
                        i = m;
                    } else {
                        o = m;
                    }
                }
                return Some(i);
            }
            a = b;
        }
        None
    };
    Some([side(-1.0), side(1.0)])
}

// ---------------------------------------------------------------------------------------------
// Lookup
// ---------------------------------------------------------------------------------------------

/// A target ratio, checked and with its looked-up pattern, before any analysis.
struct Planned {
    r: f64,
    c: f64,
    wanted: [f64; 3],
    source_ratio: f64,
    level: Vec<f64>,
    notes: Vec<String>,
}

/// `lce-design inverse lookup curve.json --target R [--refine N]`: the pattern the curve
/// predicts (the nearest swept optimum translated so that its centre lies at c(R)), verified by
/// a forward analysis, and with `refine` > 0 improved by that many optimisation iterations
/// started from it. Every target is checked (reachable, a predicted centre on the shell, lit
/// cells left) before anything is solved.
pub fn lookup(
    curve_path: &Path,
    targets: &[f64],
    out: Option<PathBuf>,
    refine: usize,
) -> Result<u8, CommandError> {
    let text = std::fs::read_to_string(curve_path).map_err(|e| CommandError {
        code: 2,
        error: anyhow!("{}: cannot read the file: {e}", curve_path.display()),
    })?;
    let curve: Value = serde_json::from_str(&text).map_err(|e| bad(curve_path, "", e))?;
    let coefficients: Vec<f64> = curve["coefficients"]
        .as_array()
        .ok_or_else(|| bad(curve_path, "coefficients", "missing"))?
        .iter()
        .map(|v| v.as_f64().unwrap_or(f64::NAN))
        .collect();
    if coefficients.is_empty() || coefficients.iter().any(|c| !c.is_finite()) {
        return Err(bad(
            curve_path,
            "coefficients",
            "must be a non-empty list of finite numbers",
        ));
    }
    let num3 = |k: &str| -> Result<[f64; 3], CommandError> {
        let a = curve[k]
            .as_array()
            .ok_or_else(|| bad(curve_path, k, "missing"))?;
        if a.len() != 3 {
            return Err(bad(curve_path, k, "must have 3 components"));
        }
        let v = [0, 1, 2].map(|i| a[i].as_f64().unwrap_or(f64::NAN));
        if v.iter().any(|x| !x.is_finite()) {
            return Err(bad(curve_path, k, "must be 3 finite numbers"));
        }
        Ok(v)
    };
    let (origin, span) = (num3("origin")?, num3("span")?);
    let base = PathBuf::from(
        curve["base"]
            .as_str()
            .ok_or_else(|| bad(curve_path, "base", "missing"))?,
    );
    let d = design::load_design(&base)?;
    if curve["design"].as_str() != Some(d.name.as_str()) {
        return Err(bad(
            curve_path,
            "design",
            format!(
                "the curve was fitted for design '{}', but its base file {} now holds design '{}'",
                curve["design"],
                base.display(),
                d.name
            ),
        ));
    }
    let points: Vec<(f64, f64, PathBuf)> = curve["points"]
        .as_array()
        .ok_or_else(|| bad(curve_path, "points", "missing"))?
        .iter()
        .map(|p| {
            (
                p["ratio"].as_f64().unwrap_or(f64::NAN),
                p["center"].as_f64().unwrap_or(f64::NAN),
                PathBuf::from(p["folder"].as_str().unwrap_or("")),
            )
        })
        .collect();
    if points.is_empty() || points.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
        return Err(bad(
            curve_path,
            "points",
            "must list the swept points, each with a finite ratio and center",
        ));
    }
    let (rmin, rmax) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let built = build::build(&d).map_err(|e| CommandError {
        code: 2,
        error: anyhow!("{}: {e}", base.display()),
    })?;
    let model = &built.model;
    let probe = probe_name(&d);
    let node = built
        .probes
        .iter()
        .find(|p| p.name == probe)
        .map(|p| p.node)
        .ok_or_else(|| bad(curve_path, "base", "the base design has no position probe"))?;
    let centroids = model.mesh.cell_centroids();
    let xs = model
        .mesh
        .nodes
        .iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |m, p| {
            [m[0].min(p[0]), m[1].max(p[0])]
        });
    let length = d.geometry.length_scale();

    // every target checked, and its pattern built, before anything is solved or written
    let reach = Reach::of(&d, &built, &probe);
    let on_shell = |r: f64| {
        let c = polyval(&coefficients, r);
        c >= xs[0] && c <= xs[1]
    };
    let width = (rmax - rmin).max(1e-3);
    let centre_ratios = interval_around(on_shell, 0.5 * (rmin + rmax), width / 1000.0, 100_000);
    for &r in targets {
        if !r.is_finite() {
            return Err(bad(curve_path, "--target", "must be a finite number"));
        }
        let wanted = [0, 1, 2].map(|k| origin[k] + r * span[k]);
        if let Some(q) = &reach {
            if let Err(u) = q.check(wanted) {
                return Err(bad(
                    curve_path,
                    "--target",
                    format!(
                        "ratio {r}: {}; the reachable ratios of the curve's target line lie in {}",
                        q.explain(wanted, &u),
                        range_text(q.ratios(origin, span))
                    ),
                ));
            }
        }
        let c = polyval(&coefficients, r);
        if !on_shell(r) {
            let allowed = match centre_ratios {
                None => "none".to_string(),
                Some([a, b]) => format!(
                    "[{}, {}]",
                    a.map_or("-inf".into(), |v| format!("{v:.4}")),
                    b.map_or("+inf".into(), |v| format!("{v:.4}"))
                ),
            };
            return Err(bad(
                curve_path,
                "--target",
                format!(
                    "ratio {r}: the curve predicts the pattern centre x = {c:.3}, outside the shell (x from {:.3} to {:.3}): no lit cell would remain on the shell, so this target cannot be designed from the curve; the ratios whose predicted centre lies on the shell are {allowed}",
                    xs[0], xs[1]
                ),
            ));
        }
    }
    // then the patterns (reading the swept optima)
    let mut plans = Vec::new();
    for &r in targets {
        let wanted = [0, 1, 2].map(|k| origin[k] + r * span[k]);
        let c = polyval(&coefficients, r);
        let mut notes = Vec::new();
        if r < rmin || r > rmax {
            notes.push(format!(
                "extrapolated: the curve was fitted on [{rmin}, {rmax}]"
            ));
            eprintln!(
                "warning: ratio {r} is outside the fitted range [{rmin}, {rmax}]: extrapolating"
            );
        }
        let nearest = points
            .iter()
            .min_by(|a, b| (a.0 - r).abs().total_cmp(&(b.0 - r).abs()))
            .expect("points checked non-empty");
        let source = design::read_pattern_csv(&nearest.2.join("pattern.csv"), model.n_cells())?;
        let (level, clipped) = translate_pattern(&centroids, &source, c - nearest.1, xs);
        if !level.iter().any(|l| *l > 0.5) {
            return Err(bad(
                curve_path,
                "--target",
                format!(
                    "ratio {r}: moving the optimum of ratio {} to the predicted centre x = {c:.3} leaves no lit cell on the shell (x from {:.3} to {:.3}), so this target cannot be designed from the curve",
                    nearest.0, xs[0], xs[1]
                ),
            ));
        }
        if clipped {
            notes.push("clipped at the shell's ends".into());
            eprintln!(
                "warning: the translated pattern for ratio {r} was clipped at the shell's ends"
            );
        }
        plans.push(Planned {
            r,
            c,
            wanted,
            source_ratio: nearest.0,
            level,
            notes,
        });
    }

    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-lookup", d.name)));
    std::fs::create_dir_all(&dir)
        .map_err(|e| failed(format!("cannot create {}: {e}", dir.display())))?;
    let mut refiner = if refine > 0 {
        Some(Refiner::new(&base, &d, node, refine)?)
    } else {
        None
    };
    let mut csv = String::from("ratio,wanted_x,wanted_y,wanted_z,reached_x,reached_y,reached_z,error,error_percent_of_length");
    let mut table =
        String::from("| ratio | wanted (x, z) | reached (x, z) | error | % of L | notes |");
    let mut rule = String::from("|---|---|---|---|---|---|");
    if refine > 0 {
        csv.push_str(",refined_x,refined_y,refined_z,refined_error,refined_error_percent_of_length,refine_iterations");
        table.push_str(" refined (x, z) | refined error | refined % of L | iterations |");
        rule.push_str("---|---|---|---|");
    }
    csv.push('\n');
    table.push('\n');
    table.push_str(&rule);
    table.push('\n');
    let mut picture = Vec::new();
    let mut rows = Vec::new();
    let mut code = 0u8;
    for p in &plans {
        let r = p.r;
        let mut solver = build::newton(&d, model).map_err(failed)?;
        let eq = solver
            .solve(model, &p.level, lce_fem::solver::Start::Cold, &mut |_| {})
            .map_err(failed)?;
        let wanted = p.wanted;
        let x = eq.state.positions[node];
        let err = distance([x[0], x[1], x[2]], wanted);
        let sub = dir.join(format!("lookup-{r:.4}"));
        std::fs::create_dir_all(&sub).map_err(failed)?;
        let energies = solver.shell.assembler.element_energies().to_vec();
        let extra = LookupShape {
            ratio: r,
            wanted,
            error: err,
            error_percent_of_length: 100.0 * err / length,
            predicted_center: p.c,
            source_ratio: p.source_ratio,
            notes: p.notes.clone(),
        };
        let result = crate::output::shape_result(
            &d,
            &built,
            &p.level,
            &eq,
            "inverse lookup",
            Timing::default(),
            extra,
        );
        crate::output::write_outputs(&result, &built, &p.level, &eq, &energies, &sub)
            .map_err(|e| CommandError { code: 1, error: e })?;
        optimise::write_pattern(&model.mesh, &p.level, &sub)
            .map_err(|e| CommandError { code: 1, error: e })?;
        if eq.status != lce_fem::solver::SolveStatus::Converged {
            code = 1;
        }
        eprintln!("ratio {r}: wanted ({:.3}, {:.3}, {:.3}), reached ({:.3}, {:.3}, {:.3}), error {err:.4} ({:.3}% of L)", wanted[0], wanted[1], wanted[2], x[0], x[1], x[2], 100.0 * err / length);
        csv.push_str(&format!(
            "{r},{},{},{},{},{},{},{err},{}",
            wanted[0],
            wanted[1],
            wanted[2],
            x[0],
            x[1],
            x[2],
            100.0 * err / length
        ));
        table.push_str(&format!(
            "| {r} | ({:.2}, {:.2}) | ({:.2}, {:.2}) | {err:.3} | {:.2} | {} |",
            wanted[0],
            wanted[2],
            x[0],
            x[2],
            100.0 * err / length,
            p.notes.join("; ")
        ));
        let mut row = json!({"ratio": r, "wanted": wanted, "reached": [x[0], x[1], x[2]], "error": err, "error_percent_of_length": 100.0 * err / length, "folder": sub.display().to_string(), "notes": p.notes});
        let mut point = lce_pictures::LookupPoint {
            ratio: r,
            wanted: [wanted[0], wanted[2]],
            reached: [x[0], x[2]],
            error_percent: 100.0 * err / length,
            refined: None,
        };
        if let Some(rf) = refiner.as_mut() {
            let o = rf.run(&d, &built, wanted, &p.level, &eq, &sub.join("refined"))?;
            code = code.max(o.code);
            let y = o.reached;
            let pct = 100.0 * o.error / length;
            eprintln!(
                "ratio {r}: refined by {} iterations ({}, best design of iteration {}): reached ({:.3}, {:.3}, {:.3}), error {:.4} ({pct:.3}% of L); looked up: error {err:.4} ({:.3}% of L)",
                o.iterations, o.status, o.best_iteration, y[0], y[1], y[2], o.error, 100.0 * err / length
            );
            csv.push_str(&format!(
                ",{},{},{},{},{pct},{}",
                y[0], y[1], y[2], o.error, o.iterations
            ));
            table.push_str(&format!(
                " ({:.2}, {:.2}) | {:.3} | {pct:.2} | {} |",
                y[0], y[2], o.error, o.iterations
            ));
            row["refined"] = json!({
                "reached": y, "error": o.error, "error_percent_of_length": pct,
                "iterations": o.iterations, "best_iteration": o.best_iteration, "status": o.status, "stop": o.stop,
                "start_error": o.start_error, "illuminated_fraction": o.fraction,
                "folder": o.folder.display().to_string(),
            });
            point.refined = Some(([y[0], y[2]], pct));
        }
        csv.push('\n');
        table.push('\n');
        rows.push(row);
        picture.push(point);
    }
    let io = |e: std::io::Error| CommandError {
        code: 1,
        error: e.into(),
    };
    atomic::write_atomic(&dir.join("lookup.csv"), csv.as_bytes()).map_err(io)?;
    atomic::write_atomic(&dir.join("lookup.md"), table.as_bytes()).map_err(io)?;
    atomic::write_atomic(
        &dir.join("lookup.json"),
        serde_json::to_string_pretty(&json!({
            "curve": curve_path.display().to_string(),
            "refine_iterations": refine,
            "targets": rows,
        }))
        .unwrap()
        .as_bytes(),
    )
    .map_err(io)?;
    lce_pictures::lookup_png(&dir.join("lookup.png"), &picture, (1500, 700)).map_err(|e| {
        CommandError {
            code: 1,
            error: e.into(),
        }
    })?;
    Ok(code)
}

// ---------------------------------------------------------------------------------------------
// Refinement
// ---------------------------------------------------------------------------------------------

/// What a refinement reached.
struct Refined {
    reached: [f64; 3],
    error: f64,
    /// Error of the first iterate, P(F(ρ0)) of the looked-up pattern ρ0.
    start_error: f64,
    fraction: f64,
    iterations: usize,
    /// The iteration whose design is reported (iterations + 1: the design after the last
    /// update).
    best_iteration: usize,
    status: Status,
    stop: String,
    code: u8,
    folder: PathBuf,
}

/// `--refine N`: the base design's optimisation problem (its filter, projection, area limit
/// and optimizer tolerance), aimed at the lookup's wanted position, run for at most N MMA
/// iterations from the looked-up pattern. The start is a 0/1 pattern, so the projection starts
/// at β = beta_max (from β = 1 the pattern would be smeared grey before it could improve),
/// and MMA's first steps are kept small (see `REFINE_ASY_INIT`).
struct Refiner {
    pb: lce_opt::problem::IlluminationProblem,
    settings: lce_opt::driver::DriverSettings,
    node: usize,
    length: f64,
}

/// MMA's initial asymptote distance for a refinement. At β = beta_max only the cells at the
/// pattern's edges have a projection slope, and there it is large (β/2 at the threshold), so
/// a full move limit of these cells shifts the edges by a whole cell and overshoots a target
/// that is already within a fraction of a cell. Close asymptotes bound the first steps to
/// 0.9 × this value; they widen by 1.2 per iteration while the steps keep their direction and
/// narrow by 0.7 when they oscillate.
const REFINE_ASY_INIT: f64 = 0.05;

impl Refiner {
    fn new(
        base: &Path,
        d: &design::Design,
        node: usize,
        iterations: usize,
    ) -> Result<Self, CommandError> {
        let opt = d.optimizer.clone().ok_or_else(|| {
            bad(
                base,
                "optimizer",
                "--refine needs the base design's optimizer settings",
            )
        })?;
        let beta = d
            .filter
            .as_ref()
            .map(|f| f.projection.beta_max)
            .unwrap_or(16.0);
        let pb = design::problem(base, d, beta)?;
        let settings = lce_opt::driver::DriverSettings {
            method: lce_opt::driver::Method::Mma,
            max_iterations: iterations,
            tolerance: opt.tolerance,
            move_limit: opt.move_limit,
            asy_init: REFINE_ASY_INIT,
            continuation: lce_opt::projection::Continuation {
                beta_start: beta,
                ..lce_opt::projection::Continuation::doubling(beta, iterations)
            },
        };
        Ok(Refiner {
            pb,
            settings,
            node,
            length: d.geometry.length_scale(),
        })
    }

    fn run(
        &mut self,
        d: &design::Design,
        built: &build::Built,
        wanted: [f64; 3],
        start: &[f64],
        start_eq: &lce_fem::solver::Equilibrium,
        dir: &Path,
    ) -> Result<Refined, CommandError> {
        use lce_opt::driver::{self, DriverState};
        let t0 = Instant::now();
        let failed = |e: &dyn std::fmt::Display| failed(format!("refinement: {e}"));
        self.pb.objective = lce_opt::objective::Objective::Position {
            node: self.node,
            target: wanted,
            length: self.length,
        };
        let mut state = DriverState::at_start(start.to_vec(), &self.settings.continuation);
        if start_eq.status == lce_fem::solver::SolveStatus::Converged {
            state.warm_start = Some(start_eq.state.clone());
            state.prev_illumination = Some(start.to_vec());
            driver::restore_factorisation(&mut self.pb, &state).map_err(|e| failed(&e))?;
        }
        // MMA is not monotone here: near the target it overshoots and the asymptotes narrow
        // again, so the refined design is the best one evaluated (`DriverState::best`: the
        // lowest objective within the constraints), unless the last update improved on it
        let mut history = Vec::new();
        let stop = driver::optimise(&mut self.pb, &self.settings, &mut state, &mut |log, _| {
            history.push(log.clone());
            true
        })
        .map_err(|e| failed(&e))?;
        let (ev, _, best) =
            optimise::reported_design(&mut self.pb, &state).map_err(|e| failed(&e.error))?;
        // the reported design is the kept best one, or else the last design: after the last
        // update (iteration + 1), unless the run stopped on the target distance, which stops
        // before updating, so that its last design is the one iteration `state.iteration`
        // evaluated
        let stopped_before_update = matches!(
            stop,
            lce_opt::driver::StopReason::Converged {
                criterion: lce_opt::driver::Criterion::TargetDistance
            }
        );
        let best_iteration = best.unwrap_or(state.iteration + usize::from(!stopped_before_update));
        let energies = self.pb.solver.shell.assembler.element_energies().to_vec();
        let (status, code) = optimise::status_of(&stop);
        let stop_text = match &stop {
            lce_opt::driver::StopReason::Converged { criterion } => {
                format!("{criterion} below optimizer.tolerance")
            }
            lce_opt::driver::StopReason::SolveFailed { message, .. } => {
                format!("equilibrium solve failed: {message}")
            }
            _ => "iteration limit (--refine)".to_string(),
        };
        let x = ev.equilibrium.state.positions[self.node];
        let reached = [x[0], x[1], x[2]];
        let error = distance(reached, wanted);
        let start_error = history
            .first()
            .map(|l| self.pb.objective.reported(l.objective))
            .unwrap_or(f64::NAN);
        let fraction = self.pb.fraction(&ev.illumination);
        std::fs::create_dir_all(dir).map_err(|e| failed(&e))?;
        let sum = |f: fn(&lce_opt::driver::IterationLog) -> f64| history.iter().map(f).sum::<f64>();
        let timing = Timing {
            total_s: Some(t0.elapsed().as_secs_f64()),
            fem_s: Some(sum(|l| l.fem_s)),
            adjoint_s: Some(sum(|l| l.adjoint_s)),
            update_s: Some(sum(|l| l.update_s)),
        };
        let extra = RefinedShape {
            optimised: Optimised {
                objective: ev.objective,
                objective_reported: Some(error),
                iterations: state.iteration,
                best_iteration: Some(best_iteration),
                beta: state.beta,
                stop: Some(stop_text.clone()),
            },
            target: wanted,
            error,
            error_percent_of_length: 100.0 * error / self.length,
            start_error,
        };
        let (level, eq) = (&ev.illumination, &ev.equilibrium);
        let command = "inverse lookup --refine";
        let mut result = crate::output::shape_result(d, built, level, eq, command, timing, extra);
        result.status = status;
        crate::output::write_outputs(&result, built, level, eq, &energies, dir)
            .map_err(|e| failed(&e))?;
        optimise::write_pattern(&self.pb.model.mesh, &ev.illumination, dir)
            .map_err(|e| failed(&e))?;
        optimise::write_history(&history, dir).map_err(|e| failed(&e))?;
        Ok(Refined {
            reached,
            error,
            start_error,
            fraction,
            iterations: state.iteration,
            best_iteration,
            status,
            stop: stop_text,
            code,
            folder: dir.to_path_buf(),
        })
    }
}
