"""The MMA update side by side: mmapy's mmasub against lce-opt's bench_mma.

For n = 10^3, 10^4, 10^5 and m = 1, 3, bench_mma writes one seeded random case (the
topology-like data of crates/opt/examples/bench_mma.rs) to a file; this script times
mmapy.mmasub on it (first iteration, the same MMA parameters: move 0.5, asyinit 0.5,
albefa 0.1, raa0 1e-5, a0 = 1, a = 0, c = 1000, d = 1) and bench_mma --case on the same
file, one thread each, and writes the median times, their ratio and max |x_ours - x_mmapy|
to target/peers/mma.md (its section of docs/peers.md, which run.sh assembles), with the
difference to mmapy's subsolv run to 1e-13.

Run through scripts/peers/run.sh, which creates the virtual environment; by hand:
    target/peers-venv/bin/python scripts/peers/mma_peer.py [repeats]
"""

import os
import statistics
import subprocess
import sys
import time

import numpy as np
import mmapy.mma
from mmapy import mmasub

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORK = os.path.join(ROOT, "target", "peers")
BENCH = os.path.join(ROOT, "target", "release", "examples", "bench_mma")
SIZES = [1_000, 10_000, 100_000]
CONSTRAINTS = [1, 3]


def read_case(path):
    with open(path) as f:
        n, m = (int(v) for v in f.readline().split())
        vals = np.array([float(line) for line in f])
    if vals.size != 4 * n + 1 + m + m * n:
        raise SystemExit(f"{path}: {vals.size} values for n = {n}, m = {m}")
    col = lambda a: a.reshape(-1, 1)
    x, xmin, xmax, df0 = (col(vals[k * n:(k + 1) * n]) for k in range(4))
    f0 = vals[4 * n]
    g = col(vals[4 * n + 1:4 * n + 1 + m])
    dg = vals[4 * n + 1 + m:].reshape(m, n)
    return n, m, x, xmin, xmax, f0, df0, g, dg


def run_mmapy(case, repeats):
    n, m, x, xmin, xmax, f0, df0, g, dg = case
    a0, a = 1.0, np.zeros((m, 1))
    c, d = 1000.0 * np.ones((m, 1)), np.ones((m, 1))
    times = []
    xnew = None
    for _ in range(repeats):
        t = time.perf_counter()
        out = mmasub(m, n, 1, x, xmin, xmax, x.copy(), x.copy(), f0, df0, g, dg,
                     np.zeros((n, 1)), np.zeros((n, 1)), a0, a, c, d, move=0.5)
        times.append((time.perf_counter() - t) * 1e3)
        xnew = out[0].flatten()
    return statistics.median(times), xnew


def run_mmapy_tight(case, epsimin=1e-13):
    """mmasub once with its interior point run to `epsimin` instead of its fixed 1e-7
    (mmasub calls the module's subsolv, which is wrapped for the call)."""
    plain = mmapy.mma.subsolv

    def tight(m, n, _epsimin, *args, **kwargs):
        return plain(m, n, epsimin, *args, **kwargs)

    mmapy.mma.subsolv = tight
    try:
        return run_mmapy(case, 1)[1]
    finally:
        mmapy.mma.subsolv = plain


def run_ours(case_file, repeats, env):
    xout = case_file + ".x"
    out = subprocess.run([BENCH, "--case", case_file, str(repeats), xout], env=env,
                         check=True, capture_output=True, text=True).stdout
    fields = dict(line.split(" ", 1) for line in out.splitlines())
    x = np.loadtxt(xout)
    return float(fields["median_ms"]), fields["status"].strip(), x


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    os.makedirs(WORK, exist_ok=True)
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    rows = []
    for n in SIZES:
        for m in CONSTRAINTS:
            case_file = os.path.join(WORK, f"mma-{n}-{m}.case")
            subprocess.run([BENCH, "--write-case", case_file, str(n), str(m)], check=True)
            case = read_case(case_file)
            reps = repeats if n < 100_000 else max(3, repeats // 2)
            t_ours, status, x_ours = run_ours(case_file, reps, env)
            t_peer, x_peer = run_mmapy(case, reps)
            dx = float(np.max(np.abs(x_ours - x_peer)))
            dx_tight = float(np.max(np.abs(x_ours - run_mmapy_tight(case))))
            rows.append((n, m, reps, t_peer, t_ours, t_peer / t_ours, dx, dx_tight, status))
            print(f"n = {n:>6} m = {m}: mmapy {t_peer:8.2f} ms, ours {t_ours:7.2f} ms "
                  f"({t_peer / t_ours:5.1f}x), max|dx| = {dx:.1e}, at eps 1e-13 {dx_tight:.1e}, "
                  f"{status}", flush=True)
    write_doc(rows, repeats)


def write_doc(rows, repeats):
    load = os.getloadavg()[0]
    lines = [
        "## MMA update: mmapy 0.3.1",
        "",
        "One MMA update (the subproblem built and solved, first iteration) on the seeded",
        "random topology-like data of `crates/opt/examples/bench_mma.rs`, which writes each",
        "case to a file that both sides read: mmapy's `mmasub` (Svanberg's primal-dual",
        "interior point on the full subproblem, NumPy, `OMP_NUM_THREADS=1`) against",
        "`bench_mma --case` (`RAYON_NUM_THREADS=1`: the default subproblem path, the",
        "interior point on the separable dual and the Newton polish, docs/theory.md §9,",
        "with the KKT residuals our update reports). Same MMA parameters (move 0.5,",
        "asyinit 0.5, albefa 0.1, raa0 1e-5, a0 = 1, a_i = 0, c_i = 1000, d_i = 1). Times",
        f"are medians over {repeats} repeats (at n = 10⁵ over {max(3, repeats // 2)});",
        f"load average at the end of the run {load:.1f} on 2 cores. max |Δx| is the",
        "largest difference of the two new iterates. mmapy stops its interior point at",
        "ε = 1e-7, an absolute tolerance: its barrier terms ε/(x_j − α_j) then perturb",
        "the stationarity ∂ψ/∂x_j, which is of the size of the gradients (~1/n here, the",
        "gradients of means), by up to per cent, and the iterate with it. The last column",
        "runs mmapy's own `subsolv` to ε = 1e-13 instead (once, untimed), which shows",
        "that both solve the same subproblem; ours solves it to a subproblem KKT residual",
        "of ~1e-14.",
        "",
        "| n | m | mmapy ms | ours ms | mmapy / ours | max \\|Δx\\| | max \\|Δx\\|, mmapy at ε = 1e-13 | our path |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for n, m, _, tp, to, ratio, dx, dx_tight, status in rows:
        lines.append(f"| {n} | {m} | {tp:.2f} | {to:.2f} | {ratio:.1f}× | {dx:.1e} | {dx_tight:.1e} "
                     f"| {status} |")
    lines.append("")
    with open(os.path.join(WORK, "mma.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
