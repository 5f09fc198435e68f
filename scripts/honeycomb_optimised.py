#!/usr/bin/env python3
"""The honeycomb arm's optimised heating against the report's manual patterns
(designs/honeycomb-optimised.json), by one command (not run in CI):

    python3 scripts/honeycomb_optimised.py   # builds lce-design, writes docs/results-honeycomb-optimised.md

Simulates the four heating patterns of the report's Fig. 16 on the design's own mesh,
director and intensity (the design with `illumination` set to rectangles by cell centroid,
"top" meaning y > W/2 and "bottom" y < W/2, x split in quarters of the length):
(a) all top; (b) 1/2 top (left) + 1/2 bottom (right), the S-shape; (c) 1/4 top (left) + 3/4
bottom (right); (d) 1/4 top (left) + 1/2 bottom (the middle half; the last quarter dark),
the wave. Then optimises the design (its target: the S-shape's tip position, its power
budget below what the S-shape absorbs) and simulates the optimised pattern for its absorbed
power. For each: the tip position, its distance to the design's target, the tip angle (the
turn of the segment from probe tip_bottom to probe tip_top) and the absorbed power. Writes
the table and the pictures (docs/results/honeycomb-optimised-*.png) into
docs/results-honeycomb-optimised.md.
"""
import json
import math
import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DESIGN = ROOT / "designs" / "honeycomb-optimised.json"
OUT = ROOT / "out" / "honeycomb-optimised"
PICS = ROOT / "docs" / "results"
DOC = ROOT / "docs" / "results-honeycomb-optimised.md"
BIN = ROOT / "target" / "release" / "lce-design"


def patterns(length, width):
    q, h = length / 4.0, width / 2.0
    return {
        "a": ("all top", [[0, h, length, width]]),
        "b": ("1/2 top + 1/2 bottom (S-shape)", [[0, h, 2 * q, width], [2 * q, 0, length, h]]),
        "c": ("1/4 top + 3/4 bottom", [[0, h, q, width], [q, 0, length, h]]),
        "d": ("1/4 top + 1/2 bottom (wave)", [[0, h, q, width], [q, 0, 3 * q, h]]),
    }


def lce(*args):
    subprocess.run([str(BIN), *map(str, args)], check=True, stdout=subprocess.DEVNULL)


def summary(folder, target):
    r = json.loads((folder / "result.json").read_text())
    p = r["probes"]
    tip = p["tip"]["position"]
    bottom, top = p["tip_bottom"]["position"], p["tip_top"]["position"]
    # the segment bottom -> top points along +y before the load: its turn, counter-clockwise
    angle = math.degrees(math.atan2(-(top[0] - bottom[0]), top[1] - bottom[1]))
    return {
        "tip": tip,
        "distance": math.dist(tip, target),
        "angle": angle,
        "power": r["thermal"]["absorbed_power"],
        "t_max": r["thermal"]["temperature"]["max"],
    }


def main():
    subprocess.run(["cargo", "build", "--release", "-p", "lce-design"], cwd=ROOT, check=True)
    design = json.loads(DESIGN.read_text())
    target = design["objective"]["target"]
    budget = design["constraints"]["absorbed_power_max"]
    g = design["geometry"]
    OUT.mkdir(parents=True, exist_ok=True)
    PICS.mkdir(parents=True, exist_ok=True)
    rows = []
    for key, (name, rects) in patterns(g["length"], g["width"]).items():
        manual = dict(design, name=f"honeycomb-pattern-{key}",
                      illumination={"kind": "rects", "rects": rects})
        for k in ["objective", "constraints", "filter", "optimizer"]:
            manual.pop(k)
        file = OUT / f"pattern-{key}.json"
        file.write_text(json.dumps(manual, indent=1))
        lce("simulate", file, "--out", OUT / key)
        rows.append((f"({key}) {name}", key, summary(OUT / key, target)))
    lce("optimise", DESIGN, "--out", OUT / "optimised")
    lce("simulate", DESIGN, "--pattern", OUT / "optimised" / "pattern.csv",
        "--out", OUT / "optimised-simulated")
    result = json.loads((OUT / "optimised" / "result.json").read_text())
    rows.append(("optimised", "optimised", summary(OUT / "optimised-simulated", target)))
    for _, key, _ in rows:
        src = OUT / ("optimised-simulated" if key == "optimised" else key)
        for pic in ["deformed.png", "temperature.png"]:
            shutil.copy(src / pic, PICS / f"honeycomb-optimised-{key}-{pic}")
    shutil.copy(OUT / "optimised" / "pattern.png", PICS / "honeycomb-optimised-pattern.png")
    shutil.copy(OUT / "optimised" / "history.png", PICS / "honeycomb-optimised-history.png")
    table = "\n".join(
        f"| {label} | ({s['tip'][0]:.3f}, {s['tip'][1]:.3f}) | {s['distance']:.3f} | "
        f"{s['angle']:.2f} | {s['power']:.4f} | {s['t_max']:.1f} |"
        for label, _, s in rows)
    pictures = "\n".join(
        f"| {label} | ![](results/honeycomb-optimised-{key}-deformed.png) | "
        f"![](results/honeycomb-optimised-{key}-temperature.png) |"
        for label, key, _ in rows)
    t = design["thermal"]["heat"]
    best = min(rows[:4], key=lambda r: r[2]["distance"])
    opt = rows[4][2]
    verdict = (
        f"The best manual pattern for this target is {best[0]}, {best[2]['distance']:.3f} mm from it "
        f"with {best[2]['power']:.4f} W absorbed; the optimised pattern comes within "
        f"{opt['distance']:.3f} mm with {opt['power']:.4f} W, "
        f"{100 * opt['power'] / best[2]['power']:.0f} % of that power. The objective is the "
        f"tip's position alone: the optimised tip turns {opt['angle']:.2f}° where (b)'s turns "
        f"{rows[1][2]['angle']:.2f}°."
    )
    DOC.write_text(f"""# Results: the honeycomb arm's heating, optimised

`designs/honeycomb-optimised.json`: the honeycomb soft arm ({g['length']:g} mm × {g['width']:g} mm,
{g['thickness']:g} mm thick, {g['along']} holes along and {g['across']} rows across, walls
{g['wall']:g} mm), clamped and held at {t['fixed'][0]['temperature']:g} K at x = 0, the director
along x, lit by an intensity of {t['intensity']:g} W/m² of which {t['absorptance']:g} is absorbed
where the pattern says (docs/design-files.md, "thermal"). The light on each cell is the design
variable; the chain is light → absorbed power → steady heat → smoothed Q(T) → thermal strain →
shell, with the exact adjoint (docs/theory.md §8, "Through the thermal route").

The target is the tip position of the report's S-shape pattern (b) on this mesh,
({target[0]:g}, {target[1]:g}) mm, and the power budget is {budget:g} W, below what (b) absorbs.
The four manual patterns of the report's Fig. 16 are simulated on the same mesh, director and
intensity: "top" is y > {g['width'] / 2:g} mm and "bottom" y < {g['width'] / 2:g} mm by cell
centroid, the length split in quarters from the clamp; (d), "1/4 top + 1/2 bottom", lights
the first quarter's top and the middle half's bottom and leaves the last quarter dark. The
tip angle is the turn of the segment from probe `tip_bottom` to `tip_top` (counter-clockwise
positive).

Regenerate with `python3 scripts/honeycomb_optimised.py` (outputs in out/honeycomb-optimised/).

| pattern | tip (mm) | distance to target (mm) | tip angle (°) | absorbed power (W) | T max (K) |
|---|---|---|---|---|---|
{table}

{verdict}

The optimisation ran {result['iterations']} iterations (β 1 → {design['filter']['projection']['beta_max']:g}, stop:
{result['stop']}); its pattern's non-discreteness is {result['non_discreteness']:.3f} and the
objective reported |x − x*| = {result['objective_reported']:.3f} mm. The optimised pattern (lit
white) and its history:

![optimised pattern](results/honeycomb-optimised-pattern.png)

![history](results/honeycomb-optimised-history.png)

| pattern | deformed | temperature |
|---|---|---|
{pictures}
""")
    print(DOC.read_text())


if __name__ == "__main__":
    main()
