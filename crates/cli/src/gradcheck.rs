//! `lce-design gradcheck`: the adjoint gradient of a design's objective and area constraint
//! against central finite differences at random elements of a random design (SPEC §5).

use std::path::Path;

use lce_fem::solver::SolveStatus;
use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use serde_json::json;

use crate::problem::{bad, failed, CommandError};
use lce_designfile::{self as design, problem};

pub fn run(
    path: &Path,
    samples: usize,
    seed: u64,
    step: f64,
    beta: f64,
) -> Result<u8, CommandError> {
    let d = design::load_design(path)?;
    if samples == 0 {
        return Err(bad(path, "--samples", "must be >= 1"));
    }
    if !(step > 0.0 && step < 0.1) {
        return Err(bad(path, "--step", "must be in (0, 0.1)"));
    }
    let mut pb = problem(path, &d, beta)?;
    // finite differences of the discrete objective need equilibria far tighter than the
    // optimisation does (docs/theory.md §8): every solve converges to the noise floor
    pb.warm_predictor = false;
    pb.solver.newton.settings.tolerance = pb.solver.newton.settings.tolerance.min(1e-12);
    let n = pb.model.n_cells();
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let rho: Vec<f64> = (0..n).map(|_| rng.random_range(0.3..0.7)).collect();
    let base = pb.evaluate(&rho, None).map_err(failed)?;
    if base.equilibrium.status != SolveStatus::Converged {
        return Err(failed(
            "the equilibrium of the random design did not converge",
        ));
    }
    let state = base.equilibrium.state.clone();
    let gmax = base
        .objective_gradient
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let cmax = base
        .constraint_gradient
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let ndmax = base
        .non_discreteness_gradient
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let picks = sample(&mut rng, n, samples.min(n)).into_vec();
    let (mut obj_err, mut con_err, mut nd_err) = (0.0f64, 0.0f64, 0.0f64);
    let mut rows = Vec::new();
    for &e in &picks {
        let mut vals = [(0.0, 0.0, 0.0); 2];
        for (k, sgn) in [1.0, -1.0].into_iter().enumerate() {
            let mut r = rho.clone();
            r[e] += sgn * step;
            let ev = pb.evaluate(&r, Some(&state)).map_err(failed)?;
            if ev.equilibrium.status != SolveStatus::Converged {
                return Err(failed(format!(
                    "the perturbed equilibrium at element {e} did not converge"
                )));
            }
            vals[k] = (ev.objective, ev.constraint, ev.non_discreteness);
        }
        let fd_obj = (vals[0].0 - vals[1].0) / (2.0 * step);
        let fd_con = (vals[0].1 - vals[1].1) / (2.0 * step);
        let fd_nd = (vals[0].2 - vals[1].2) / (2.0 * step);
        let (ga, gc) = (base.objective_gradient[e], base.constraint_gradient[e]);
        let gn = base.non_discreteness_gradient[e];
        if gn.abs() > 1e-3 * ndmax {
            nd_err = nd_err.max((fd_nd - gn).abs() / gn.abs());
        }
        if ga.abs() > 1e-3 * gmax {
            obj_err = obj_err.max((fd_obj - ga).abs() / ga.abs());
        }
        if gc.abs() > 1e-3 * cmax {
            con_err = con_err.max((fd_con - gc).abs() / gc.abs());
        }
        rows.push(json!({"element": e, "adjoint": ga, "finite_difference": fd_obj, "constraint_adjoint": gc, "constraint_finite_difference": fd_con,
                         "non_discreteness_gradient": gn, "non_discreteness_finite_difference": fd_nd}));
    }
    let line = json!({
        "max_rel_error": obj_err.max(con_err).max(nd_err),
        "objective_max_rel_error": obj_err,
        "constraint_max_rel_error": con_err,
        "non_discreteness_max_rel_error": nd_err,
        "samples": picks.len(),
        "step": step,
        "beta": beta,
        "seed": seed,
        "objective": base.objective,
        "components": rows,
    });
    println!("{line}");
    Ok(0)
}
