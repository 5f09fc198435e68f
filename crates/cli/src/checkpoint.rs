//! Checkpoints of an optimisation (checkpoint.json in the output folder): the design text,
//! the driver and MMA state and the history so far, so that `optimise --resume DIR` continues
//! a stopped run and ends with the same design as an uninterrupted one. Floats are written
//! with shortest round-trip formatting and read back exactly (serde_json float_roundtrip);
//! NaN is stored as null.

use std::path::Path;

use anyhow::{anyhow, Context};
use lce_fem::model::ShellState;
use lce_opt::driver::{DriverState, IterationLog};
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

/// Write checkpoint.json atomically.
pub fn write(
    dir: &Path,
    design_path: &Path,
    design_text: &str,
    state: &DriverState,
    history: &[IterationLog],
) -> anyhow::Result<()> {
    let m = &state.mma;
    let mu = &m.multipliers;
    let v = json!({
        "version": 1,
        "design_path": design_path.display().to_string(),
        "design": design_text,
        "driver": {
            "rho": vec(&state.rho), "beta": state.beta, "iterations_at_beta": state.iterations_at_beta,
            "iteration": state.iteration, "last_objective": state.last_objective.map(num),
            "objective_scale": state.objective_scale,
            "warm_start": state.warm_start.as_ref().map(state_json),
            "prev_illumination": state.prev_illumination.as_deref().map(vec),
        },
        "mma": {
            "n": m.n, "m": m.m, "iteration": m.iteration, "x_old1": vec(&m.x_old1), "x_old2": vec(&m.x_old2),
            "low": vec(&m.low), "upp": vec(&m.upp),
            "multipliers": {"lambda": vec(&mu.lambda), "y": vec(&mu.y), "z": num(mu.z), "xsi": vec(&mu.xsi),
                            "eta": vec(&mu.eta), "mu": vec(&mu.mu), "zet": num(mu.zet), "s": vec(&mu.s)},
        },
        "history": history.iter().map(log_json).collect::<Vec<_>>(),
    });
    atomic::write_atomic(&dir.join(FILE), serde_json::to_string(&v)?.as_bytes())?;
    Ok(())
}

/// What a checkpoint holds.
pub struct Checkpoint {
    pub design_path: String,
    pub design_text: String,
    pub state: DriverState,
    pub history: Vec<IterationLog>,
}

pub fn read(dir: &Path) -> anyhow::Result<Checkpoint> {
    let path = dir.join(FILE);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let v: Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a checkpoint", path.display()))?;
    if v["version"] != 1 {
        return Err(anyhow!("{}: unknown checkpoint version", path.display()));
    }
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
    };
    let history = v["history"]
        .as_array()
        .ok_or_else(|| anyhow!("checkpoint: no history"))?
        .iter()
        .map(log_from)
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(Checkpoint {
        design_path: v["design_path"].as_str().unwrap_or_default().to_string(),
        design_text: v["design"]
            .as_str()
            .ok_or_else(|| anyhow!("checkpoint: no design"))?
            .to_string(),
        state,
        history,
    })
}
