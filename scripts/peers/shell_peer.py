"""The end-shear plate side by side: Kratos 10.4.4 against lce-fem's peer_end_shear.

A 10 x 2 x 0.1 plate (E = 1.2e6, nu = 0.3), clamped at x = 0, total shear P = 8 in z on the
edge x = 10, at 50 x 10, 100 x 20 and 200 x 40 cells of two triangles. Our example
(crates/fem/examples/peer_end_shear.rs) solves it cold from 5 equal increments and writes
its mesh (nodes, triangles, clamped nodes, nodal loads); Kratos solves the same mesh with
ShellThinElementCorotational3D3N (thin corotational triangle) under the same nodal loads at
the load factors our solve accepted, static Newton-Raphson (block builder, Eigen sparse LU,
moving mesh), one thread each. Convergence: ours |r| <= 1e-8 max(lambda |f|, element force
scale) (docs/theory.md §6); Kratos' residual criterion tests |r| / |r_0| with r_0 the
residual at the start of the increment, |r_0| = (lambda_k - lambda_{k-1}) |f|, and its
iterations of increment k are counted to the first whose residual is at or below the one
ours accepted in that increment. Writes target/peers/kratos.md, the section of
docs/peers.md.

Run through scripts/peers/run.sh; by hand (after building the example):
    target/peers-venv/bin/python scripts/peers/shell_peer.py [repeats]
"""

import json
import os
import re
import statistics
import subprocess
import sys
import time

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORK = os.path.join(ROOT, "target", "peers")
EXAMPLE = os.path.join(ROOT, "target", "release", "examples", "peer_end_shear")
MESHES = [tuple(int(v) for v in m.split("x")) for m in os.environ.get("PEER_MESHES", "50x10,100x20,200x40").split(",")]
SHEAR, STEPS, TOLERANCE = 8.0, 5, 1e-8
ELEMENT = "ShellThinElementCorotational3D3N"


def kratos_solve(mesh_file, loads, tolerance):
    """One Kratos solve in this process: prints one JSON line (iterations per increment,
    the solve's wall time, the tip displacement)."""
    import KratosMultiphysics as K
    import KratosMultiphysics.StructuralMechanicsApplication as S
    import KratosMultiphysics.LinearSolversApplication  # noqa: F401 (registers sparse_lu)
    from KratosMultiphysics.python_linear_solver_factory import ConstructSolver

    with open(mesh_file) as f:
        mesh = json.load(f)
    model = K.Model()
    mp = model.CreateModelPart("Structure")
    mp.ProcessInfo[K.DOMAIN_SIZE] = 3
    for v in (K.DISPLACEMENT, K.ROTATION, K.REACTION, K.REACTION_MOMENT, S.POINT_LOAD):
        mp.AddNodalSolutionStepVariable(v)
    for i, p in enumerate(mesh["nodes"]):
        mp.CreateNewNode(i + 1, *p)
    prop = mp.GetProperties()[1]
    prop[K.YOUNG_MODULUS] = 1.2e6
    prop[K.POISSON_RATIO] = 0.3
    prop[K.THICKNESS] = 0.1
    prop[K.DENSITY] = 1.0
    prop[K.CONSTITUTIVE_LAW] = S.LinearElasticPlaneStress2DLaw()
    for e, t in enumerate(mesh["triangles"]):
        mp.CreateNewElement(ELEMENT, e + 1, [t[0] + 1, t[1] + 1, t[2] + 1], prop)
    conds = []
    for c, (n, fx, fy, fz) in enumerate(mesh["loads"]):
        conds.append((mp.CreateNewCondition("PointLoadCondition3D1N", c + 1, [n + 1], prop),
                      (fx, fy, fz)))
    var = K.KratosGlobals.GetVariable
    for d, r in (("DISPLACEMENT", "REACTION"), ("ROTATION", "REACTION_MOMENT")):
        for ax in "XYZ":
            K.VariableUtils().AddDof(var(f"{d}_{ax}"), var(f"{r}_{ax}"), mp)
    for n in mesh["clamped"]:
        for d in ("DISPLACEMENT", "ROTATION"):
            for ax in "XYZ":
                mp.Nodes[n + 1].Fix(var(f"{d}_{ax}"))
    linear = ConstructSolver(K.Parameters('{"solver_type": "sparse_lu"}'))
    scheme = K.ResidualBasedIncrementalUpdateStaticScheme()
    criterion = K.ResidualCriteria(tolerance, 0.0)
    criterion.SetEchoLevel(1)
    builder = K.ResidualBasedBlockBuilderAndSolver(linear)
    strategy = K.ResidualBasedNewtonRaphsonStrategy(mp, scheme, criterion, builder, 60,
                                                    False, False, True)
    # echo level 1 prints the criterion's ratio of each iteration, which run_kratos parses
    strategy.SetEchoLevel(1)
    iterations, converged = [], True
    t = time.perf_counter()
    strategy.Initialize()
    for k, lam in enumerate(loads, start=1):
        mp.CloneTimeStep(float(k))
        mp.ProcessInfo[K.STEP] = k
        for cond, f in conds:
            cond.SetValue(S.POINT_LOAD, K.Vector([lam * v for v in f]))
        print(f"INCREMENT {k}", flush=True)
        strategy.Solve()
        iterations.append(mp.ProcessInfo[K.NL_ITERATION_NUMBER])
        converged = converged and strategy.IsConverged()
    elapsed = (time.perf_counter() - t) * 1e3
    tip = min(mp.Nodes, key=lambda n: (n.X0 - 10.0) ** 2 + (n.Y0 - 1.0) ** 2)
    u = tip.GetSolutionStepValue(K.DISPLACEMENT)
    print("RESULT " + json.dumps({"iterations": iterations, "converged": converged,
                                  "solve_ms": elapsed, "tip": [u[0], u[1], u[2]]}),
          flush=True)


RATIO = re.compile(r"Obtained ratio = ([-+0-9.eE]+)")


def run_kratos(mesh_file, loads, ks, env):
    """Kratos in a subprocess at the strictest ratio tolerance `ks` of the increments; the
    iterations of increment k are counted to the first whose ratio meets ks[k]."""
    out = subprocess.run([sys.executable, __file__, "--kratos", mesh_file, json.dumps(loads),
                          repr(min(ks))], env=env, check=True, capture_output=True,
                         text=True).stdout
    ratios, result, k = [[] for _ in loads], None, -1
    for line in out.splitlines():
        if line.startswith("INCREMENT"):
            k = int(line.split()[1]) - 1
        elif line.startswith("RESULT"):
            result = json.loads(line.split(" ", 1)[1])
        elif (m := RATIO.search(line)) and k >= 0:
            ratios[k].append(float(m.group(1)))
    counted = []
    for k, performed in enumerate(result["iterations"]):
        hist = ratios[k][:performed]
        first = next((i + 1 for i, r in enumerate(hist) if r <= ks[k]), None)
        if first is None:
            raise SystemExit(f"{mesh_file}: Kratos did not reach ratio {ks[k]:.2e} in "
                             f"increment {k + 1} ({performed} iterations)")
        counted.append(first)
    result["counted"] = counted
    return result


def run_ours(nx, ny, repeats, mesh_file, env):
    out = subprocess.run([EXAMPLE, str(nx), str(ny), str(SHEAR), str(STEPS), str(TOLERANCE),
                          str(repeats), "--mesh", mesh_file], env=env, check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    os.makedirs(WORK, exist_ok=True)
    env = dict(os.environ, RAYON_NUM_THREADS="1", OMP_NUM_THREADS="1")
    rows = []
    for nx, ny in MESHES:
        mesh_file = os.path.join(WORK, f"end-shear-{nx}x{ny}.json")
        ours = run_ours(nx, ny, repeats, mesh_file, env)
        done = [s for s in ours["increments"] if s["converged"]]
        loads = [s["load"] for s in done]
        # Kratos' ratio in increment k reaching the residual ours accepted there:
        # |r| / ((lambda_k - lambda_(k-1)) |f|) <= (|r_ours| / (lambda_k |f|)) lambda_k / dlambda
        lams = [0.0] + loads
        ks = [s["relative_residuals"][-1] * lams[k + 1] / (lams[k + 1] - lams[k])
              for k, s in enumerate(done)]
        peer = [run_kratos(mesh_file, loads, ks, env) for _ in range(repeats)]
        k_ms = statistics.median(p["solve_ms"] for p in peer)
        k_done = sum(peer[0]["iterations"])
        k_it = sum(peer[0]["counted"])
        k_per = k_ms / k_done
        o_it = ours["corrections"]
        o_per = ours["solve_ms"] / o_it
        tip_o, tip_k = ours["tip"], peer[0]["tip"]
        dtip = max(abs(a - b) for a, b in zip(tip_o, tip_k)) / 10.0
        rows.append(dict(mesh=f"{nx}×{ny}", eq=ours["equations"], loads=loads, k_it=k_it,
                         k_per=k_per, k_total=k_per * k_it, o_it=o_it,
                         o_evals=ours["iterations"], o_sec=ours["secant_steps"], o_per=o_per,
                         o_total=ours["solve_ms"], tip_o=tip_o, tip_k=tip_k, dtip=dtip,
                         k_steps=peer[0]["counted"],
                         o_steps=[s["iterations"] for s in ours["increments"]]))
        r = rows[-1]
        print(f"{nx}x{ny}: Kratos {k_it} iterations, {k_per:.1f} ms each; ours {o_it} "
              f"({r['o_evals']} evaluations, {r['o_sec']} secant), {o_per:.2f} ms each; "
              f"total {r['k_total']:.0f} / {r['o_total']:.0f} ms; tip diff {dtip:.2e} L",
              flush=True)
    write_section(rows, repeats)


def write_section(rows, repeats):
    load = os.getloadavg()[0]
    lines = [
        "## Shell Newton solve: Kratos 10.4.4",
        "",
        "The end-shear plate of `crates/fem/examples/peer_end_shear.rs`: 10 × 2 × 0.1,",
        "E = 1.2e6, ν = 0.3, clamped at x = 0, a total shear P = 8 in z on the edge x = 10",
        "lumped on its nodes, NX × NY cells of two triangles. Our example writes its mesh",
        "(nodes, triangles, clamped nodes, nodal forces) and Kratos",
        "(KratosMultiphysics, KratosStructuralMechanicsApplication and",
        "KratosLinearSolversApplication 10.4.4 from PyPI) solves that mesh with",
        f"`{ELEMENT}` (its thin corotational triangle; ours is the corotational",
        "triangle of docs/theory.md §3) by its static Newton–Raphson strategy (block",
        "builder, Eigen sparse LU, moving mesh) at the load factors our solve accepted",
        "(ours starts from 5 equal increments and lets a fast one grow). Convergence,",
        "ours |r| ≤ 1e-8 max(λ |f|, √Σ|f_e|²) over the free equations (docs/theory.md §6);",
        "Kratos' residual criterion divides by the residual at the start of the increment,",
        "(λ_k − λ_(k−1)) |f|, and its iterations are counted to the first whose residual is",
        "at or below the one ours accepted in the same increment (Kratos run to the strictest",
        "of those; its time per iteration over all it ran, its solve time that times the",
        "counted iterations). Iterations",
        "are tangent solves that update the state (ours: the solver's count less the",
        "evaluation that finds an increment converged; the secant chord steps beside it are",
        "residual-only assemblies with the factorisation held, in the total time but not in",
        "the count). Per iteration: Kratos' solve time over the iterations it ran; ours",
        "the whole solve over the counted iterations. One thread each",
        f"(`OMP_NUM_THREADS=1`, `RAYON_NUM_THREADS=1`); medians of {repeats} solves;",
        f"load average at the end of the run {load:.1f} on 2 cores. Tip: the node at",
        "(10, 1, 0); the difference is the largest component over L = 10.",
        "",
        "| mesh | equations | increments (load factors) | Kratos iterations | ours (evaluations, secant steps) | Kratos ms / iteration | ours ms / iteration | ratio | Kratos solve ms | ours solve ms | ratio | tip ours (u, w) | tip Kratos (u, w) | Δtip / L |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['mesh']} | {r['eq']} | {', '.join(f'{v:g}' for v in r['loads'])} "
            f"| {r['k_it']} ({'+'.join(map(str, r['k_steps']))}) "
            f"| {r['o_it']} ({r['o_evals']}, {r['o_sec']}) "
            f"| {r['k_per']:.1f} | {r['o_per']:.2f} | {r['k_per'] / r['o_per']:.1f}× "
            f"| {r['k_total']:.0f} | {r['o_total']:.0f} | {r['k_total'] / r['o_total']:.1f}× "
            f"| {r['tip_o'][0]:.4f}, {r['tip_o'][2]:.4f} | {r['tip_k'][0]:.4f}, {r['tip_k'][2]:.4f} "
            f"| {r['dtip']:.1e} |")
    lines.append("")
    lines.append("Our evaluations per increment: " + "; ".join(
        f"{r['mesh']}: {'+'.join(map(str, r['o_steps']))}" for r in rows) + ".")
    lines.append("")
    with open(os.path.join(WORK, "kratos.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--kratos":
        kratos_solve(sys.argv[2], json.loads(sys.argv[3]), float(sys.argv[4]))
    else:
        main()
