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
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::gradcheck::CommandError;
use crate::optimise::{self, OptimiseArgs};
use crate::{atomic, design};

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

fn bad(path: &Path, field: &str, msg: impl std::fmt::Display) -> CommandError {
    CommandError {
        code: 2,
        error: anyhow!("{}: field '{field}': {msg}", path.display()),
    }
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
    let dir =
        out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-sweep", base_design.name)));
    std::fs::create_dir_all(&dir).map_err(|e| CommandError {
        code: 1,
        error: anyhow!("cannot create {}: {e}", dir.display()),
    })?;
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
        std::fs::create_dir_all(sub).map_err(|e| CommandError {
            code: 1,
            error: anyhow!("{e}"),
        })?;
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
                return Err(CommandError {
                    code: 1,
                    error: anyhow!("the optimisation for ratio {r} failed"),
                });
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
        return Err(CommandError {
            code: 1,
            error: anyhow!("an optimum has no lit region (no pattern centre)"),
        });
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
    crate::render::curve_png(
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

/// `lce-design inverse lookup curve.json --target R`: the pattern the curve predicts (the
/// nearest swept optimum translated so that its centre lies at c(R)), verified by a forward
/// analysis.
pub fn lookup(
    curve_path: &Path,
    targets: &[f64],
    out: Option<PathBuf>,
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
    let num3 = |k: &str| -> Result<[f64; 3], CommandError> {
        let a = curve[k]
            .as_array()
            .ok_or_else(|| bad(curve_path, k, "missing"))?;
        if a.len() != 3 {
            return Err(bad(curve_path, k, "must have 3 components"));
        }
        Ok([0, 1, 2].map(|i| a[i].as_f64().unwrap_or(f64::NAN)))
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
    let (rmin, rmax) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let built = crate::build::build(&d).map_err(|e| CommandError {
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
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-lookup", d.name)));
    std::fs::create_dir_all(&dir).map_err(|e| CommandError {
        code: 1,
        error: anyhow!("{e}"),
    })?;
    let mut csv = String::from("ratio,wanted_x,wanted_y,wanted_z,reached_x,reached_y,reached_z,error,error_percent_of_length\n");
    let mut table = String::from("| ratio | wanted (x, z) | reached (x, z) | error | % of L | notes |\n|---|---|---|---|---|---|\n");
    let (mut wanted_xz, mut reached_xz) = (Vec::new(), Vec::new());
    let mut rows = Vec::new();
    for &r in targets {
        if !r.is_finite() {
            return Err(bad(curve_path, "--target", "must be a finite number"));
        }
        let mut notes = Vec::new();
        if r < rmin || r > rmax {
            notes.push(format!(
                "extrapolated: the curve was fitted on [{rmin}, {rmax}]"
            ));
            eprintln!(
                "warning: ratio {r} is outside the fitted range [{rmin}, {rmax}]: extrapolating"
            );
        }
        let c = polyval(&coefficients, r);
        let nearest = points
            .iter()
            .min_by(|a, b| (a.0 - r).abs().total_cmp(&(b.0 - r).abs()))
            .ok_or_else(|| bad(curve_path, "points", "empty"))?;
        let level = design::read_pattern_csv(&nearest.2.join("pattern.csv"), model.n_cells())?;
        let (translated, clipped) = translate_pattern(&centroids, &level, c - nearest.1, xs);
        if clipped {
            notes.push("clipped at the shell's ends".into());
            eprintln!(
                "warning: the translated pattern for ratio {r} was clipped at the shell's ends"
            );
        }
        let mut newton = lce_fem::solver::Newton::new(model, crate::build::newton_settings(&d));
        let eq = newton
            .solve(model, &translated, None, &mut |_| {})
            .map_err(|e| CommandError {
                code: 1,
                error: anyhow!("{e}"),
            })?;
        let wanted = [0, 1, 2].map(|k| origin[k] + r * span[k]);
        let x = eq.state.positions[node];
        let err =
            ((x[0] - wanted[0]).powi(2) + (x[1] - wanted[1]).powi(2) + (x[2] - wanted[2]).powi(2))
                .sqrt();
        let sub = dir.join(format!("lookup-{r:.4}"));
        std::fs::create_dir_all(&sub).map_err(|e| CommandError {
            code: 1,
            error: anyhow!("{e}"),
        })?;
        let energies = newton.assembler.element_energies().to_vec();
        let extra = json!({"ratio": r, "wanted": wanted, "error": err, "error_percent_of_length": 100.0 * err / length,
                           "predicted_center": c, "source_ratio": nearest.0, "notes": notes});
        crate::output::write_outputs(
            &d,
            &built,
            &translated,
            &eq,
            &energies,
            &sub,
            "inverse lookup",
            json!({}),
            Some(extra),
        )
        .map_err(|e| CommandError { code: 1, error: e })?;
        optimise::write_pattern(&model.mesh, &translated, &sub)
            .map_err(|e| CommandError { code: 1, error: e })?;
        csv.push_str(&format!(
            "{r},{},{},{},{},{},{},{err},{}\n",
            wanted[0],
            wanted[1],
            wanted[2],
            x[0],
            x[1],
            x[2],
            100.0 * err / length
        ));
        table.push_str(&format!(
            "| {r} | ({:.2}, {:.2}) | ({:.2}, {:.2}) | {err:.3} | {:.2} | {} |\n",
            wanted[0],
            wanted[2],
            x[0],
            x[2],
            100.0 * err / length,
            notes.join("; ")
        ));
        eprintln!("ratio {r}: wanted ({:.3}, {:.3}, {:.3}), reached ({:.3}, {:.3}, {:.3}), error {err:.4} ({:.3}% of L)", wanted[0], wanted[1], wanted[2], x[0], x[1], x[2], 100.0 * err / length);
        wanted_xz.push([wanted[0], wanted[2]]);
        reached_xz.push([x[0], x[2]]);
        rows.push(json!({"ratio": r, "wanted": wanted, "reached": [x[0], x[1], x[2]], "error": err, "error_percent_of_length": 100.0 * err / length, "folder": sub.display().to_string(), "notes": notes}));
    }
    let io = |e: std::io::Error| CommandError {
        code: 1,
        error: e.into(),
    };
    atomic::write_atomic(&dir.join("lookup.csv"), csv.as_bytes()).map_err(io)?;
    atomic::write_atomic(&dir.join("lookup.md"), table.as_bytes()).map_err(io)?;
    atomic::write_atomic(
        &dir.join("lookup.json"),
        serde_json::to_string_pretty(
            &json!({"curve": curve_path.display().to_string(), "targets": rows}),
        )
        .unwrap()
        .as_bytes(),
    )
    .map_err(io)?;
    crate::render::path_png(
        &dir.join("lookup.png"),
        &wanted_xz,
        &reached_xz,
        (1000, 800),
    )
    .map_err(|e| CommandError {
        code: 1,
        error: e.into(),
    })?;
    Ok(0)
}
