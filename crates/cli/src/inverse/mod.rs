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
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::{json, Value};

mod lookup;
mod refine;

pub use lookup::lookup;

use crate::atomic;
use crate::optimise::{self, OptimiseArgs};
use crate::problem::{bad, failed, CommandError};
use lce_designfile::{self as design, build};
use lce_opt::inverse::{polyfit, Reach};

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

pub(super) fn probe_name(d: &design::Design) -> String {
    match &d.objective {
        Some(design::Objective::Position { probe, .. }) => probe.clone(),
        _ => String::new(),
    }
}

// ---------------------------------------------------------------------------------------------
// Unreachable targets
// ---------------------------------------------------------------------------------------------

/// The reach of `probe` in a design ([`Reach`]; None when the design has loads, which can
/// stretch the shell, or no fixed point).
pub(super) fn reach_of(d: &design::Design, built: &build::Built, probe: &str) -> Option<Reach> {
    if !d.loads.is_empty() {
        return None;
    }
    let node = built.probes.iter().find(|p| p.name == probe)?.node;
    let strain = d
        .actuation
        .strain_parallel
        .abs()
        .max(d.actuation.strain_perpendicular.abs());
    Reach::new(&built.model, node, probe, strain)
}

pub(super) fn range_text(r: Option<[f64; 2]>) -> String {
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
    let Some(reach) = reach_of(d, built, &probe_name(d)) else {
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
