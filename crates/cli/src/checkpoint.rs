//! Checkpoints of an optimisation (checkpoint.json in the output folder): the design text,
//! the driver and MMA state and the history so far, so that `optimise --resume DIR` continues
//! a stopped run and ends with the same design as an uninterrupted one. Floats are written
//! with shortest round-trip formatting and read back exactly (serde_json float_roundtrip);
//! NaN is stored as null.
//!
//! A path run (SPEC §2) adds a `path` object: the index of the target being optimised and,
//! per finished target, what later targets and the path outputs need (its design ρ, the
//! anchor of the next target's transition penalty; its illumination and deformed node
//! positions, for path.png and path.gif; its row of result.json). `driver`, `mma` and
//! `history` are then those of the current target. A checkpoint without `path` is a
//! single-objective one, as written before path runs could be resumed.
//!
//! `checksum` (FNV-1a, 64 bit, over the compact JSON text of everything else) detects a
//! damaged file; checkpoints written before it existed have none and are read unchecked.

use std::path::Path;

use anyhow::{anyhow, Context};
use lce_fem::model::ShellState;
use lce_fem::solver::PredictorMemory;
use lce_opt::driver::{BestDesign, DriverState, IterationLog};
use lce_opt::mma::{MmaMultipliers, MmaState};
use nalgebra::{Matrix3, Vector3};
use serde_json::{json, Value};

use crate::atomic;

pub const FILE: &str = "checkpoint.json";

fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn vec(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| num(*x)).collect())
}

fn get_f(v: &Value, k: &str) -> anyhow::Result<f64> {
    match &v[k] {
        Value::Null => Ok(f64::NAN),
        x => x
            .as_f64()
            .ok_or_else(|| anyhow!("checkpoint: '{k}' is not a number")),
    }
}

fn get_v(v: &Value, k: &str) -> anyhow::Result<Vec<f64>> {
    v[k].as_array()
        .ok_or_else(|| anyhow!("checkpoint: '{k}' is not an array"))?
        .iter()
        .map(|x| {
            Ok(if x.is_null() {
                f64::NAN
            } else {
                x.as_f64()
                    .ok_or_else(|| anyhow!("checkpoint: '{k}' holds a non-number"))?
            })
        })
        .collect()
}

fn get_u(v: &Value, k: &str) -> anyhow::Result<usize> {
    v[k].as_u64()
        .map(|x| x as usize)
        .ok_or_else(|| anyhow!("checkpoint: '{k}' is not a count"))
}

fn state_json(s: &ShellState) -> Value {
    let p: Vec<f64> = s
        .positions
        .iter()
        .flat_map(|x| [x[0], x[1], x[2]])
        .collect();
    let r: Vec<f64> = s
        .rotations
        .iter()
        .flat_map(|m| m.as_slice().to_vec())
        .collect();
    json!({"positions": vec(&p), "rotations": vec(&r)})
}

fn state_from(v: &Value) -> anyhow::Result<ShellState> {
    let p = get_v(v, "positions")?;
    let r = get_v(v, "rotations")?;
    if p.len() % 3 != 0 || r.len() != 3 * p.len() {
        return Err(anyhow!("checkpoint: inconsistent shell state"));
    }
    Ok(ShellState {
        positions: p
            .chunks(3)
            .map(|c| Vector3::new(c[0], c[1], c[2]))
            .collect(),
        rotations: r.chunks(9).map(Matrix3::from_column_slice).collect(),
    })
}

fn log_json(l: &IterationLog) -> Value {
    json!({"iteration": l.iteration, "objective": num(l.objective), "constraint": num(l.constraint), "change": num(l.change),
           "non_discreteness": num(l.non_discreteness), "beta": l.beta, "kkt_residual": num(l.kkt_residual),
           "newton_iterations": l.newton_iterations, "seconds": num(l.seconds), "fem_s": num(l.fem_s),
           "adjoint_s": num(l.adjoint_s), "update_s": num(l.update_s)})
}

fn log_from(v: &Value) -> anyhow::Result<IterationLog> {
    Ok(IterationLog {
        iteration: get_u(v, "iteration")?,
        objective: get_f(v, "objective")?,
        constraint: get_f(v, "constraint")?,
        change: get_f(v, "change")?,
        non_discreteness: get_f(v, "non_discreteness")?,
        beta: get_f(v, "beta")?,
        kkt_residual: get_f(v, "kkt_residual")?,
        newton_iterations: get_u(v, "newton_iterations")?,
        seconds: get_f(v, "seconds")?,
        fem_s: get_f(v, "fem_s")?,
        adjoint_s: get_f(v, "adjoint_s")?,
        update_s: get_f(v, "update_s")?,
    })
}

/// A finished target of a path run.
#[derive(Debug, Clone, PartialEq)]
pub struct FinishedTarget {
    /// Its row of the top-level result.json `targets` (folder, target, position, error, ..).
    pub row: Value,
    /// Its optimised design variables (the next target's warm start and penalty anchor).
    pub rho: Vec<f64>,
    /// Its illumination levels per cell.
    pub illumination: Vec<f64>,
    /// Deformed positions of all nodes at its equilibrium.
    pub positions: Vec<[f64; 3]>,
}

/// Where a path run stands.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PathProgress {
    /// Index (from 0) of the target being optimised; the number of targets once all are done.
    pub target: usize,
    /// The targets before it, in order.
    pub finished: Vec<FinishedTarget>,
}

impl PathProgress {
    /// Iterations of the finished targets.
    pub fn iterations_done(&self) -> usize {
        self.finished
            .iter()
            .map(|f| f.row["iterations"].as_u64().unwrap_or(0) as usize)
            .sum()
    }
}

fn finished_json(f: &FinishedTarget) -> Value {
    let p: Vec<f64> = f.positions.iter().flatten().copied().collect();
    json!({"row": f.row, "rho": vec(&f.rho), "illumination": vec(&f.illumination), "positions": vec(&p)})
}

fn finished_from(v: &Value) -> anyhow::Result<FinishedTarget> {
    let p = get_v(v, "positions")?;
    if p.len() % 3 != 0 {
        return Err(anyhow!("'positions' is not a list of points"));
    }
    if !v["row"].is_object() {
        return Err(anyhow!("'row' is not an object"));
    }
    Ok(FinishedTarget {
        row: v["row"].clone(),
        rho: get_v(v, "rho")?,
        illumination: get_v(v, "illumination")?,
        positions: p.chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
    })
}

/// FNV-1a, 64 bit.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn checksum_of(v: &Value) -> anyhow::Result<String> {
    Ok(format!(
        "{:016x}",
        fnv1a(serde_json::to_string(v)?.as_bytes())
    ))
}

/// Write checkpoint.json atomically; `path` for a path run.
pub fn write(
    dir: &Path,
    design_path: &Path,
    design_text: &str,
    state: &DriverState,
    history: &[IterationLog],
    path: Option<&PathProgress>,
) -> anyhow::Result<()> {
    let m = &state.mma;
    let mu = &m.multipliers;
    let mut v = json!({
        "version": 1,
        "design_path": design_path.display().to_string(),
        "design": design_text,
        "driver": {
            "rho": vec(&state.rho), "beta": state.beta, "iterations_at_beta": state.iterations_at_beta,
            "iteration": state.iteration, "last_objective": state.last_objective.map(num),
            "objective_scale": state.objective_scale,
            "warm_start": state.warm_start.as_ref().map(state_json),
            "prev_illumination": state.prev_illumination.as_deref().map(vec),
            "predictor_memory": state.predictor_memory.as_ref().map(|m| json!({
                "correction": vec(&m.correction), "step_norm": m.step_norm})),
            "best": state.best.as_ref().map(|b| json!({"iteration": b.iteration, "rho": vec(&b.rho),
                                                        "objective": num(b.objective), "violation": num(b.violation)})),
        },
        "mma": {
            "n": m.n, "m": m.m, "iteration": m.iteration, "x_old1": vec(&m.x_old1), "x_old2": vec(&m.x_old2),
            "low": vec(&m.low), "upp": vec(&m.upp),
            "multipliers": {"lambda": vec(&mu.lambda), "y": vec(&mu.y), "z": num(mu.z), "xsi": vec(&mu.xsi),
                            "eta": vec(&mu.eta), "mu": vec(&mu.mu), "zet": num(mu.zet), "s": vec(&mu.s)},
        },
        "history": history.iter().map(log_json).collect::<Vec<_>>(),
    });
    if let Some(p) = path {
        v["path"] = json!({
            "target": p.target,
            "finished": p.finished.iter().map(finished_json).collect::<Vec<_>>(),
        });
    }
    v["checksum"] = json!(checksum_of(&v)?);
    atomic::write_atomic(&dir.join(FILE), serde_json::to_string(&v)?.as_bytes())?;
    Ok(())
}

/// What a checkpoint holds.
pub struct Checkpoint {
    pub design_path: String,
    pub design_text: String,
    pub state: DriverState,
    pub history: Vec<IterationLog>,
    /// Progress of a path run (None for a single-objective run).
    pub path: Option<PathProgress>,
}

/// Read DIR/checkpoint.json; a damaged or incomplete file is an error that names it.
pub fn read(dir: &Path) -> anyhow::Result<Checkpoint> {
    let path = dir.join(FILE);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let mut v: Value = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a checkpoint, or a damaged one (invalid JSON)",
            path.display()
        )
    })?;
    if !v.is_object() {
        return Err(anyhow!("{}: not a checkpoint", path.display()));
    }
    if v["version"] != 1 {
        return Err(anyhow!("{}: unknown checkpoint version", path.display()));
    }
    if let Some(stored) = v.as_object_mut().and_then(|o| o.remove("checksum")) {
        let actual = checksum_of(&v)?;
        if stored.as_str() != Some(actual.as_str()) {
            return Err(anyhow!(
                "{}: the checkpoint is damaged (its checksum does not match its contents)",
                path.display()
            ));
        }
    }
    parse(&v).with_context(|| format!("{}: damaged checkpoint", path.display()))
}

fn parse(v: &Value) -> anyhow::Result<Checkpoint> {
    let d = &v["driver"];
    let mv = &v["mma"];
    let mu = &mv["multipliers"];
    let mma = MmaState {
        n: get_u(mv, "n")?,
        m: get_u(mv, "m")?,
        iteration: get_u(mv, "iteration")?,
        x_old1: get_v(mv, "x_old1")?,
        x_old2: get_v(mv, "x_old2")?,
        low: get_v(mv, "low")?,
        upp: get_v(mv, "upp")?,
        multipliers: MmaMultipliers {
            lambda: get_v(mu, "lambda")?,
            y: get_v(mu, "y")?,
            z: get_f(mu, "z")?,
            xsi: get_v(mu, "xsi")?,
            eta: get_v(mu, "eta")?,
            mu: get_v(mu, "mu")?,
            zet: get_f(mu, "zet")?,
            s: get_v(mu, "s")?,
        },
        workspace: Default::default(),
    };
    let state = DriverState {
        rho: get_v(d, "rho")?,
        beta: get_f(d, "beta")?,
        iterations_at_beta: get_u(d, "iterations_at_beta")?,
        iteration: get_u(d, "iteration")?,
        mma,
        last_objective: if d["last_objective"].is_null() {
            None
        } else {
            Some(get_f(d, "last_objective")?)
        },
        objective_scale: get_f(d, "objective_scale")?,
        warm_start: if d["warm_start"].is_null() {
            None
        } else {
            Some(state_from(&d["warm_start"])?)
        },
        prev_illumination: if d["prev_illumination"].is_null() {
            None
        } else {
            Some(get_v(d, "prev_illumination")?)
        },
        // absent in checkpoints written before the second-order predictor
        predictor_memory: match d.get("predictor_memory") {
            None | Some(Value::Null) => None,
            Some(m) => Some(PredictorMemory {
                correction: get_v(m, "correction")?,
                step_norm: get_f(m, "step_norm")?,
            }),
        },
        // absent in checkpoints written before the best design was kept
        best: match d.get("best") {
            None | Some(Value::Null) => None,
            Some(b) => Some(BestDesign {
                iteration: get_u(b, "iteration")?,
                rho: get_v(b, "rho")?,
                objective: get_f(b, "objective")?,
                violation: get_f(b, "violation")?,
            }),
        },
    };
    let history = v["history"]
        .as_array()
        .ok_or_else(|| anyhow!("checkpoint: no history"))?
        .iter()
        .map(log_from)
        .collect::<anyhow::Result<Vec<_>>>()?;
    let path = match &v["path"] {
        Value::Null => None,
        p => Some(PathProgress {
            target: get_u(p, "target")?,
            finished: p["finished"]
                .as_array()
                .ok_or_else(|| anyhow!("checkpoint: 'path.finished' is not an array"))?
                .iter()
                .enumerate()
                .map(|(k, f)| {
                    finished_from(f)
                        .with_context(|| format!("checkpoint: finished target {}", k + 1))
                })
                .collect::<anyhow::Result<Vec<_>>>()?,
        }),
    };
    Ok(Checkpoint {
        path,
        design_path: v["design_path"].as_str().unwrap_or_default().to_string(),
        design_text: v["design"]
            .as_str()
            .ok_or_else(|| anyhow!("checkpoint: no design"))?
            .to_string(),
        state,
        history,
    })
}

fn expect_len(what: &str, got: usize, want: usize) -> anyhow::Result<()> {
    if got == want {
        Ok(())
    } else {
        Err(anyhow!("{what} has {got} entries, the design needs {want}"))
    }
}

impl Checkpoint {
    /// Does the checkpoint fit its design: `cells` design cells, `nodes` mesh nodes,
    /// `targets` for a path objective (None otherwise), at most `max_iterations` per run
    /// (per target for a path)? Catches a checkpoint that was edited or mixed up with another
    /// run's before anything is computed from it.
    /// `constraints`: the number of MMA constraints of the design (1, or 2 with
    /// `constraints.non_discreteness_max`).
    pub fn check(
        &self,
        cells: usize,
        nodes: usize,
        constraints: usize,
        targets: Option<&[[f64; 3]]>,
        max_iterations: usize,
    ) -> anyhow::Result<()> {
        let s = &self.state;
        expect_len("'driver.rho'", s.rho.len(), cells)?;
        if let Some(ws) = &s.warm_start {
            expect_len("'driver.warm_start'", ws.positions.len(), nodes)?;
        }
        if let Some(b) = &s.best {
            expect_len("'driver.best.rho'", b.rho.len(), cells)?;
        }
        if let Some(il) = &s.prev_illumination {
            expect_len("'driver.prev_illumination'", il.len(), cells)?;
        }
        if s.warm_start.is_some() != s.prev_illumination.is_some() {
            return Err(anyhow!(
                "'driver.warm_start' and 'driver.prev_illumination' must be given together"
            ));
        }
        let m = &s.mma;
        if m.n != cells || m.m != constraints {
            return Err(anyhow!(
                "'mma' is for {} variables and {} constraints, the design has {cells} and {constraints}",
                m.n,
                m.m
            ));
        }
        for (k, x) in [
            ("x_old1", &m.x_old1),
            ("x_old2", &m.x_old2),
            ("low", &m.low),
            ("upp", &m.upp),
        ] {
            expect_len(&format!("'mma.{k}'"), x.len(), cells)?;
        }
        let mu = &m.multipliers;
        if !mu.xsi.is_empty() || !mu.lambda.is_empty() {
            expect_len("'mma.multipliers.xsi'", mu.xsi.len(), cells)?;
            expect_len("'mma.multipliers.eta'", mu.eta.len(), cells)?;
            for (k, x) in [
                ("lambda", &mu.lambda),
                ("y", &mu.y),
                ("mu", &mu.mu),
                ("s", &mu.s),
            ] {
                expect_len(&format!("'mma.multipliers.{k}'"), x.len(), constraints)?;
            }
        }
        if s.iteration > max_iterations {
            return Err(anyhow!(
                "it is at iteration {}, beyond optimizer.max_iterations = {max_iterations}",
                s.iteration
            ));
        }
        if self.history.len() != s.iteration
            || self
                .history
                .iter()
                .enumerate()
                .any(|(k, l)| l.iteration != k + 1)
        {
            return Err(anyhow!(
                "its history does not list iterations 1 to {}",
                s.iteration
            ));
        }
        match (&self.path, targets) {
            (None, None) => Ok(()),
            (Some(_), None) => Err(anyhow!(
                "it is a path run's checkpoint, but the design's objective is not 'path'"
            )),
            (None, Some(_)) => Err(anyhow!(
                "the design's objective is 'path', but the checkpoint has no 'path' progress"
            )),
            (Some(p), Some(t)) => {
                if p.target > t.len() || p.finished.len() != p.target {
                    return Err(anyhow!(
                        "'path' is at target {} with {} finished targets, the design has {} targets",
                        p.target + 1,
                        p.finished.len(),
                        t.len()
                    ));
                }
                for (k, f) in p.finished.iter().enumerate() {
                    let what = |x: &str| format!("finished target {}: '{x}'", k + 1);
                    expect_len(&what("rho"), f.rho.len(), cells)?;
                    expect_len(&what("illumination"), f.illumination.len(), cells)?;
                    expect_len(&what("positions"), f.positions.len(), nodes)?;
                    let row_target: Option<Vec<f64>> = f.row["target"]
                        .as_array()
                        .map(|a| a.iter().filter_map(Value::as_f64).collect());
                    if row_target.as_deref() != Some(&t[k][..]) {
                        return Err(anyhow!(
                            "finished target {} is {}, the design's target {} is {:?}",
                            k + 1,
                            f.row["target"],
                            k + 1,
                            t[k]
                        ));
                    }
                    if f.row["iterations"].as_u64().is_none() {
                        return Err(anyhow!(what("row.iterations") + " is not a count"));
                    }
                }
                Ok(())
            }
        }
    }
}
