//! Shared MMA driver for the integration tests.
#![allow(dead_code)]

use lce_opt::mma::{kkt_residual, MmaSettings, MmaState};

/// f0, df0 (n), g (m), dg (m × n row-major).
pub type Eval = (f64, Vec<f64>, Vec<f64>, Vec<f64>);

/// One record per MMA iteration, in the style of mmapy's logs: the new iterate,
/// its function values, and the kktcheck residual there (new gradients,
/// multipliers of the subproblem that produced it).
#[derive(Debug, Clone)]
pub struct Record {
    pub x: Vec<f64>,
    pub f0: f64,
    pub g: Vec<f64>,
    pub kkt: f64,
    pub kkt_max: f64,
    pub change: f64,
    pub sub_iters: u32,
    pub sub_kkt: f64,
    pub status: String,
    /// `step.kkt_residual` reported by the *next* update (same point, same
    /// multipliers): must equal `kkt`.
    pub kkt_from_next_step: Option<f64>,
}

/// Runs MMA from `x0` until the KKT residual (2-norm) at the new iterate is
/// below `kkt_tol` or `max_iter` updates were done.
pub fn run_mma(
    eval: impl Fn(&[f64]) -> Eval,
    x0: &[f64],
    xmin: &[f64],
    xmax: &[f64],
    settings: &MmaSettings,
    max_iter: usize,
    kkt_tol: f64,
) -> Vec<Record> {
    let n = x0.len();
    let (mut f0, mut df0, mut g, mut dg) = eval(x0);
    let m = g.len();
    let mut state = MmaState::new(n, m);
    let mut x = x0.to_vec();
    let mut out: Vec<Record> = Vec::new();
    for _ in 0..max_iter {
        let step = state
            .update(settings, &mut x, xmin, xmax, f0, &df0, &g, &dg)
            .expect("MMA update");
        if let Some(last) = out.last_mut() {
            last.kkt_from_next_step = Some(step.kkt_residual);
        }
        (f0, df0, g, dg) = eval(&x);
        let kkt =
            kkt_residual(settings, &x, xmin, xmax, &df0, &g, &dg, &state.multipliers).unwrap();
        out.push(Record {
            x: x.clone(),
            f0,
            g: g.clone(),
            kkt: kkt.norm2,
            kkt_max: kkt.max,
            change: step.change,
            sub_iters: step.subproblem_iterations,
            sub_kkt: step.subproblem_kkt,
            status: step.subproblem_status.clone(),
            kkt_from_next_step: None,
        });
        if kkt.norm2 < kkt_tol {
            break;
        }
    }
    out
}

pub fn print_history(name: &str, hist: &[Record]) {
    for (k, r) in hist.iter().enumerate() {
        eprintln!(
            "{name} it {:3}: f0 = {:.10} kkt = {:.3e} change = {:.3e} sub_it = {} sub_kkt = {:.2e} {} x[..3] = {:?}",
            k + 1,
            r.f0,
            r.kkt,
            r.change,
            r.sub_iters,
            r.sub_kkt, r.status,
            &r.x[..r.x.len().min(3)]
        );
    }
}
