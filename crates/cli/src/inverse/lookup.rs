//! `lce-design inverse lookup`: the pattern a fitted curve predicts for a target ratio,
//! verified by a forward analysis and optionally refined.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use lce_output::result::{LookupShape, Timing};
use serde_json::{json, Value};

use super::refine::Refiner;
use super::{probe_name, range_text, reach_of};
use crate::atomic;
use crate::optimise;
use crate::problem::{bad, failed, CommandError};
use lce_designfile::{self as design, build};
use lce_opt::inverse::{interval_around, polyval, translate_pattern};
use lce_opt::objective::distance;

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
    let reach = reach_of(&d, &built, &probe);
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
