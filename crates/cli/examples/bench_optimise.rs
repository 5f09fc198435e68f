//! What a design iteration costs, in Newton iterations of the same mesh, measured in one
//! process (docs/performance.md).
//!
//! Run: `cargo run --release -p lce-design --example bench_optimise -- [DESIGN.json]
//! [--refine K] [--secant K] [--secant-window W] [--no-coarse] [--trace] [--light-twin]`
//! (default designs/pinch.json).
//! `--refine K` divides every cell into K × K (`--refine 2` is the 4× finer mesh);
//! `--secant K` sets the secant-accelerated chord steps allowed after a Newton step (0 turns
//! them off) and `--secant-window W` the relative residual below which they are tried;
//! `--no-coarse` turns the coarse-mesh start of cold solves off (`solver.coarse_start`), and
//! `--trace` prints one line per design iteration (Newton iterations, factorisations,
//! interior-point iterations, and the design iteration, equilibrium and update in Newton
//! iterations) to standard error. `--light-twin` runs a thermal design's light-route twin on
//! the same mesh: its `thermal` section replaced by the light's strain (`actuation` ε∥ =
//! −0.02 along the thermal director, uniform through the thickness) and its constraint by the
//! area limit 0.5, so that a thermal design iteration (with its heat solve and heat adjoint)
//! can be set against a light-route one.
//!
//! The optimisation runs exactly as `lce-design optimise` runs it, one design iteration per
//! call of the driver. After each design iteration one Newton iteration of the same mesh
//! (assembly of force and tangent, numeric factorisation, one solve) is timed three times at
//! the current equilibrium under the current pattern. That is the factorisation the solver
//! holds at that point anyway, so the measurement does not change the run. The ratio is the
//! sum of the design iterations over the sum of the medians of those three, each design
//! iteration paired with the Newton iterations right after it, so that the load from other
//! processes on a shared machine, which drifts over seconds to minutes, falls on both alike.
//! Also printed: the median of the per-iteration ratios, the ratio per 10 iterations, the
//! first design iteration's (the load-stepped solve from the flat state) and the others', and
//! a chunked estimator (mean design iteration of a chunk of 10 over the fastest of the three
//! Newton iterations after the chunk, which sets a mean that includes the slow moments
//! against a minimum that excludes them, and so overstates the ratio under load).
//!
//! A residual-only assembly (force without tangent, as the predictors use it) is timed three
//! times every 10 iterations. Also printed: the split of a design iteration into equilibrium
//! (assembly, numeric factorisation, triangular solves), adjoint, and update, summed over the
//! whole run; the filter's share (its forward and transposed products, timed separately); and
//! the update's share of the design iteration.

use std::path::PathBuf;
use std::time::Instant;

use lce_designfile::problem::{driver_settings, problem};
use lce_designfile::{self as design};
use lce_fem::linear::SparseSolver;
use lce_opt::driver::{self, DriverState, IterationLog, StopReason};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// Design iterations over Newton iterations, summed over `pairs` of (design iteration,
/// Newton iteration timed after it).
fn ratio(pairs: &[(f64, f64)]) -> f64 {
    let (t, r) = pairs.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    t / r
}

/// The value after `name` on the command line, parsed, if the flag is given with a value.
fn flag<T: std::str::FromStr>(args: &[String], name: &str) -> anyhow::Result<Option<T>>
where
    T::Err: std::error::Error + Send + Sync + 'static,
{
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(|v| v.parse())
        .transpose()
        .map_err(Into::into)
}

/// The light-route twin of a thermal design's text: `actuation` ε∥ = −0.02, ε⊥ = 0 along the
/// thermal director (uniform profile) in place of `thermal`, and the area limit 0.5 in place
/// of the power budget.
fn light_twin(text: &str) -> anyhow::Result<String> {
    let mut v: serde_json::Value = serde_json::from_str(text)?;
    let o = v
        .as_object_mut()
        .ok_or_else(|| anyhow::anyhow!("not a JSON object"))?;
    let thermal = o
        .remove("thermal")
        .ok_or_else(|| anyhow::anyhow!("--light-twin needs a thermal design"))?;
    o.insert(
        "actuation".into(),
        serde_json::json!({"strain_parallel": -0.02, "strain_perpendicular": 0.0,
                           "director_deg": thermal["director_deg"], "profile": {"kind": "uniform"}}),
    );
    o.insert(
        "constraints".into(),
        serde_json::json!({"illuminated_fraction_max": 0.5}),
    );
    Ok(serde_json::to_string(&v)?)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = PathBuf::from(
        args.iter()
            .find(|a| a.ends_with(".json"))
            .cloned()
            .unwrap_or_else(|| "designs/pinch.json".into()),
    );
    let refine: usize = flag(&args, "--refine")?.unwrap_or(1);
    let mut text = std::fs::read_to_string(&path)?;
    if args.iter().any(|a| a == "--light-twin") {
        text = light_twin(&text)?;
    }
    let mut d = design::parse_design(&text, &path).map_err(|e| anyhow::anyhow!("{e}"))?;
    d.mesh.nx *= refine;
    d.mesh.ny *= refine;
    if let Some(k) = flag(&args, "--secant")? {
        d.solver.secant_steps = k;
    }
    if let Some(w) = flag(&args, "--secant-window")? {
        d.solver.secant_window = w;
    }
    if args.iter().any(|a| a == "--no-coarse") {
        d.solver.coarse_start = false;
    }
    let trace = args.iter().any(|a| a == "--trace");
    let opt = d
        .optimizer
        .clone()
        .ok_or_else(|| anyhow::anyhow!("{}: no optimizer", path.display()))?;
    let beta_max = d.filter.as_ref().map_or(16.0, |f| f.projection.beta_max);
    let mut pb = problem(&path, &d)?;
    let mut settings = driver_settings(&opt, beta_max);
    let n = pb.model.n_cells();
    println!(
        "{} (refine {refine}): {n} cells, {} equations, {} threads",
        d.name,
        pb.model.n_equations,
        rayon::current_num_threads()
    );
    let mut state = DriverState::at_start(vec![pb.start_level(); n], &settings.continuation);
    let mut logs: Vec<IterationLog> = Vec::new();
    // per design iteration: its time and the median of the three Newton iterations after it
    let mut pairs: Vec<(f64, f64)> = Vec::new();
    // the earlier estimator: mean design iteration of a chunk of 10 / fastest of the three
    // Newton iterations after the chunk's last iteration
    let (mut old_ratios, mut old_spent, mut old_equivalent) = (Vec::new(), 0.0, 0.0);
    let (mut ref_assembly, mut ref_numeric, mut ref_solve) = (Vec::new(), Vec::new(), Vec::new());
    let mut ref_residual = Vec::new();
    // per design iteration (as `pairs`): the factorisations and interior-point iterations it
    // used
    let mut counts: Vec<(usize, usize)> = Vec::new();
    let t0 = Instant::now();
    let stop = loop {
        settings.max_iterations = (state.iteration + 1).min(opt.max_iterations);
        let first = logs.len();
        let before = (
            pb.solver.newton.linear.timings().factorisations,
            state.mma.workspace.interior_point_iterations,
        );
        let stop = driver::optimise(&mut pb, &settings, &mut state, &mut |log, _| {
            logs.push(log.clone());
            Ok::<_, anyhow::Error>(true)
        })?;
        let used = (
            pb.solver.newton.linear.timings().factorisations - before.0,
            state.mma.workspace.interior_point_iterations - before.1,
        );
        // Newton iterations at the current equilibrium (the factorisation held already)
        if let (Some(log), Some(ws), Some(il)) = (
            logs[first..].last(),
            &state.warm_start,
            &state.prev_illumination,
        ) {
            let field = pb.shell_field(il)?.into_owned();
            let scales = pb.model.element_scales(&field, 1.0);
            let mut three = Vec::new();
            for _ in 0..3 {
                let t = Instant::now();
                let ev = pb
                    .solver
                    .shell
                    .assembler
                    .evaluate(&pb.model, ws, &scales, 1.0, true);
                let ta = t.elapsed().as_secs_f64();
                pb.solver
                    .newton
                    .linear
                    .factorize(pb.solver.shell.assembler.matrix())?;
                let tf = t.elapsed().as_secs_f64();
                let mut b: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
                pb.solver.newton.linear.solve(&mut b)?;
                let ts = t.elapsed().as_secs_f64();
                ref_assembly.push(ta);
                ref_numeric.push(tf - ta);
                ref_solve.push(ts - tf);
                three.push(ts);
            }
            let newton_it = median(three.clone());
            pairs.push((log.seconds, newton_it));
            if trace {
                eprintln!(
                    "iteration {:>3}: beta {:>4}, change {:.4}, {:>2} Newton iterations, {:>2} \
                     factorisations, {:>2} interior-point iterations; in Newton iterations: \
                     design iteration {:.2}, equilibrium {:.2}, update {:.2}",
                    log.iteration,
                    log.beta,
                    log.change,
                    log.newton_iterations,
                    used.0,
                    used.1,
                    log.seconds / newton_it,
                    log.fem_s / newton_it,
                    log.update_s / newton_it
                );
            }
            counts.push(used);
            if logs.len().is_multiple_of(10) {
                for _ in 0..3 {
                    let t = Instant::now();
                    pb.solver
                        .shell
                        .assembler
                        .evaluate(&pb.model, ws, &scales, 1.0, false);
                    ref_residual.push(t.elapsed().as_secs_f64());
                }
                let chunk = &logs[logs.len() - 10..];
                let mean = chunk.iter().map(|l| l.seconds).sum::<f64>() / 10.0;
                let fastest = three.iter().copied().fold(f64::INFINITY, f64::min);
                old_ratios.push(mean / fastest);
                old_spent += 10.0 * mean;
                old_equivalent += 10.0 * fastest;
            }
        }
        if !matches!(stop, StopReason::MaxIterations) || state.iteration >= opt.max_iterations {
            break stop;
        }
    };
    let total = t0.elapsed().as_secs_f64();

    // the filter's products, as one evaluation does them (apply, then three transposes)
    let mut tf = Vec::new();
    let mut tmp = vec![0.0; n];
    let mut out = vec![0.0; n];
    for _ in 0..21 {
        let t = Instant::now();
        pb.filter.apply(&state.rho, &mut tmp);
        for _ in 0..3 {
            pb.filter.apply_transpose(&tmp, &mut out);
        }
        tf.push(t.elapsed().as_secs_f64());
    }
    let filter = median(tf);

    let iters = logs.len() as f64;
    let sum = |f: fn(&IterationLog) -> f64| logs.iter().map(f).sum::<f64>();
    let design_it = sum(|l| l.seconds) / iters;
    let (fem, adjoint, update) = (sum(|l| l.fem_s), sum(|l| l.adjoint_s), sum(|l| l.update_s));
    let lt = pb.solver.newton.linear.timings();
    // the reference measurements above are in the linear solver's totals: take them out
    let nref = ref_numeric.len();
    let numeric = lt.numeric.as_secs_f64() - ref_numeric.iter().sum::<f64>();
    let solves = lt.solve.as_secs_f64() - ref_solve.iter().sum::<f64>();
    let assembly = pb.solver.newton.total_assembly.as_secs_f64();
    let ms = |s: f64| s * 1e3;
    let per = |s: f64| ms(s / iters);
    println!(
        "stop: {stop:?} after {} iterations, {total:.1} s in all",
        logs.len()
    );
    if let Some(last) = logs.last() {
        println!(
            "last iteration: objective {:.6e}, constraint {:.3e}, non-discreteness {:.4}, beta {}",
            last.objective, last.constraint, last.non_discreteness, last.beta
        );
    }
    let references: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    println!(
        "Newton iteration of this mesh: {:.2} ms (median of the {} timed, three after each \
         design iteration; medians: assembly {:.2}, numeric factorisation {:.2}, solve {:.2}; \
         residual-only assembly {:.2})",
        ms(median(references)),
        nref,
        ms(median(ref_assembly)),
        ms(median(ref_numeric)),
        ms(median(ref_solve)),
        ms(median(ref_residual))
    );
    println!(
        "design iteration: {:.2} ms = equilibrium {:.2} + adjoint {:.2} + update {:.2}",
        ms(design_it),
        per(fem),
        per(adjoint),
        per(update)
    );
    println!(
        "  equilibrium: {:.2} Newton iterations (+ {:.2} secant steps), {:.2} factorisations, \
         {:.2} solves (adjoint included); assembly {:.2} ms, numeric factorisation {:.2} ms, \
         solves {:.2} ms",
        pb.solver.newton.total_iterations as f64 / iters,
        pb.solver.newton.total_secant_steps as f64 / iters,
        (lt.factorisations - nref) as f64 / iters,
        (lt.solves - nref) as f64 / iters,
        per(assembly),
        per(numeric),
        per(solves)
    );
    println!(
        "  filter (in equilibrium and adjoint): {:.3} ms ({:.2} %)",
        ms(filter),
        100.0 * filter / design_it
    );
    println!(
        "  update: {:.2} interior-point iterations per update ({:.2} per Clarabel solve; {} \
         updates screened, without Clarabel), {} fallbacks to stage 2",
        state.mma.workspace.interior_point_iterations as f64 / iters,
        state.mma.workspace.interior_point_iterations as f64
            / (iters - state.mma.workspace.screened as f64).max(1.0),
        state.mma.workspace.screened,
        state.mma.workspace.fallbacks
    );
    println!(
        "update share: {:.1} % (target <= 25 %)",
        100.0 * update / (iters * design_it)
    );
    let per_ten: Vec<String> = pairs
        .chunks(10)
        .map(|c| format!("{:.2}", ratio(c)))
        .collect();
    println!(
        "design iteration / Newton iteration: {:.2} on average (target <= 4; sum of the design \
         iterations over the sum of the Newton iterations timed after each); median of the \
         per-iteration ratios {:.2}; per 10 iterations: {}",
        ratio(&pairs),
        median(pairs.iter().map(|p| p.0 / p.1).collect()),
        per_ten.join(" ")
    );
    // per 20 design iterations: where the time goes, in Newton iterations
    println!("  per 20 design iterations (in Newton iterations: design iteration, equilibrium, update; factorisations and interior-point iterations per design iteration):");
    for (k, c) in pairs.chunks(20).enumerate() {
        let range = 20 * k..20 * k + c.len();
        let equivalent: f64 = c.iter().map(|p| p.1).sum();
        let l = &logs[range.clone()];
        let n = c.len() as f64;
        let per = |f: fn(&IterationLog) -> f64| l.iter().map(f).sum::<f64>() / equivalent;
        let (fact, ipm) = counts[range.clone()]
            .iter()
            .fold((0, 0), |a, c| (a.0 + c.0, a.1 + c.1));
        println!(
            "    {:>3}-{:<3} {:.2} = equilibrium {:.2} + update {:.2} (+ adjoint); {:.2} factorisations, {:.2} interior-point iterations",
            range.start + 1,
            range.end,
            per(|l| l.seconds),
            per(|l| l.fem_s),
            per(|l| l.update_s),
            fact as f64 / n,
            ipm as f64 / n
        );
    }
    if let Some(((first_t, first_n), rest)) = pairs.split_first() {
        println!(
            "  first design iteration (from the flat state): {:.2} Newton iterations; the \
             others: {:.2} on average",
            first_t / first_n,
            ratio(rest)
        );
    }
    println!(
        "  earlier estimator (chunk mean over the fastest of three after the chunk): {:.2} on \
         average, chunk median {:.2}",
        old_spent / old_equivalent,
        median(old_ratios)
    );
    Ok(())
}
