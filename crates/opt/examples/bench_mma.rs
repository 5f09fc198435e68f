//! Benchmark: one MMA update (subproblem build + Clarabel SOCP solve +
//! polish) for random data at n = 1e3, 1e4, 1e5 and m = 1, 3.
//!
//! Run with
//! `cargo run --release -p lce-opt --example bench_mma [repeats] [n1,n2,..]`.
//!
//! Columns:
//! * `wall` / `cpu`: wall-clock and process CPU milliseconds, medians. The
//!   machine is shared; CPU time (all threads, from
//!   `/proc/self/task/*/schedstat`) is what the update costs when it has a
//!   core to itself, up to cache pressure from other processes;
//! * `fresh`: `MmaState::update` on a new state, so Clarabel's solver is built
//!   from scratch (copy, KKT assembly, AMD, symbolic LDLᵀ);
//! * `reuse`: `MmaState::update` on a state whose cached solver is updated
//!   in place (`update_P/q/A/b`) — the cost per iteration in a real run;
//! * `ipm`: Clarabel iterations of the reused solves (median);
//! * `polish`: share of reused updates whose Newton polish was accepted.
//!
//! The data mimic a topology-optimisation step: x ∈ [0.05, 0.95] random,
//! objective gradient mostly negative (compliance-like), constraint 0 a
//! volume constraint with positive gradient, further constraints with mixed
//! signs, constraint values near 0 so several constraints are active.

use lce_opt::mma::{MmaSettings, MmaState};
use std::time::Instant;

/// Minimal xorshift generator (no extra dependency for an example).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

struct Data {
    x: Vec<f64>,
    xmin: Vec<f64>,
    xmax: Vec<f64>,
    df0: Vec<f64>,
    g: Vec<f64>,
    dg: Vec<f64>,
}

fn random_data(n: usize, m: usize, seed: u64) -> Data {
    let mut r = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let nf = n as f64;
    let x: Vec<f64> = (0..n).map(|_| 0.05 + 0.9 * r.next()).collect();
    let df0: Vec<f64> = (0..n)
        .map(|_| -(r.next() + 0.05) / nf + 0.1 * (r.next() - 0.9) / nf)
        .collect();
    let mut dg = Vec::with_capacity(m * n);
    for i in 0..m {
        for _ in 0..n {
            dg.push(if i == 0 {
                1.0 / nf
            } else {
                (r.next() - 0.5) / nf
            });
        }
    }
    let g: Vec<f64> = (0..m)
        .map(|i| {
            if i == 0 {
                0.01
            } else {
                0.02 * (r.next() - 0.5)
            }
        })
        .collect();
    Data {
        x,
        xmin: vec![0.0; n],
        xmax: vec![1.0; n],
        df0,
        g,
        dg,
    }
}

/// CPU time of all threads of this process, nanoseconds.
fn cpu_ns() -> u64 {
    let mut total = 0;
    if let Ok(dir) = std::fs::read_dir("/proc/self/task") {
        for e in dir.flatten() {
            if let Ok(s) = std::fs::read_to_string(e.path().join("schedstat")) {
                total += s
                    .split_whitespace()
                    .next()
                    .and_then(|v| v.parse::<u64>().ok())
                    .unwrap_or(0);
            }
        }
    }
    total
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

/// One timed update: (wall ms, cpu ms, ipm iterations, polished?).
fn timed(st: &mut MmaState, s: &MmaSettings, d: &Data) -> (f64, f64, f64, bool) {
    let mut x = d.x.clone();
    let (t, c) = (Instant::now(), cpu_ns());
    let r = st
        .update(s, &mut x, &d.xmin, &d.xmax, 0.0, &d.df0, &d.g, &d.dg)
        .expect("MMA update");
    (
        t.elapsed().as_secs_f64() * 1e3,
        (cpu_ns() - c) as f64 * 1e-6,
        r.subproblem_iterations as f64,
        r.subproblem_status.ends_with("+polished"),
    )
}

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let sizes: Vec<usize> = match std::env::args().nth(2) {
        Some(v) => v.split(',').filter_map(|s| s.parse().ok()).collect(),
        None => vec![1_000, 10_000, 100_000],
    };
    println!(
        "MMA update (Clarabel SOCP + polish), medians of {repeats} repeats, rayon threads: {}",
        rayon::current_num_threads()
    );
    println!(
        "{:>7} {:>2} {:>11} {:>10} {:>11} {:>10} {:>4} {:>6}",
        "n", "m", "fresh wall", "fresh cpu", "reuse wall", "reuse cpu", "ipm", "polish"
    );
    for &n in &sizes {
        for &m in &[1usize, 3] {
            let settings = MmaSettings::new(m);
            let d = random_data(n, m, (n + m) as u64);
            let reps = if n >= 100_000 {
                repeats.min(3)
            } else {
                repeats
            };
            let (mut fw, mut fc) = (Vec::new(), Vec::new());
            for _ in 0..reps {
                let mut st = MmaState::new(n, m);
                let (w, c, _, _) = timed(&mut st, &settings, &d);
                fw.push(w);
                fc.push(c);
            }
            // reused solver: same data, the state advanced by one update each time
            let mut st = MmaState::new(n, m);
            timed(&mut st, &settings, &d);
            let (mut rw, mut rc, mut ipm, mut pol) = (Vec::new(), Vec::new(), Vec::new(), 0);
            for _ in 0..reps {
                let (w, c, k, p) = timed(&mut st, &settings, &d);
                rw.push(w);
                rc.push(c);
                ipm.push(k);
                pol += usize::from(p);
            }
            assert_eq!(st.workspace.builds, 1, "solver was rebuilt");
            println!(
                "{:>7} {:>2} {:>11.1} {:>10.1} {:>11.1} {:>10.1} {:>4.0} {:>4}/{}",
                n,
                m,
                median(&mut fw),
                median(&mut fc),
                median(&mut rw),
                median(&mut rc),
                median(&mut ipm),
                pol,
                reps
            );
        }
    }
}
