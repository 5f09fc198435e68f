#!/usr/bin/env python3
"""The honeycomb arm's optimised heating against the shipped manual patterns
(designs/honeycomb-optimised.json), by one command (not run in CI):

    python3 scripts/honeycomb_optimised.py   # builds lce-design, writes docs/results-honeycomb-optimised.md

Simulates the four shipped heating patterns of the report's Fig. 16
(designs/honeycomb/pattern-{a-top,b-s,c-quarter,d-wave}.json: regions of the named wall
sets walls_top and walls_bottom, the director along each wall) at the optimised design's
incident intensity in place of their total `power` (the absorbed power must follow the
pattern in the optimisation, docs/design-files.md, "Optimisation through the thermal
route"), from temporary copies in out/honeycomb-optimised/. The design's target is the tip
position of pattern (b), the S shape, at that intensity: the script computes it and writes
it into the design file when the stored target differs by more than 0.0005 mm. Then
optimises the design (its power budget below what (b) absorbs) and simulates the optimised
pattern for its absorbed power. For each: the tip position, its distance to the target, the
tip angle (the turn of the segment from probe tip_bottom to probe tip_top), the absorbed
power and the hottest temperature. Writes the table and the pictures
(docs/results/honeycomb-optimised-*.png) into docs/results-honeycomb-optimised.md.
"""
import json
import math
import re
import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DESIGN = ROOT / "designs" / "honeycomb-optimised.json"
SHIPPED = ROOT / "designs" / "honeycomb"
OUT = ROOT / "out" / "honeycomb-optimised"
PICS = ROOT / "docs" / "results"
DOC = ROOT / "docs" / "results-honeycomb-optimised.md"
BIN = ROOT / "target" / "release" / "lce-design"

PATTERNS = {
    "a": ("pattern-a-top", "all top walls"),
    "b": ("pattern-b-s", "1/2 top + 1/2 bottom (S shape)"),
    "c": ("pattern-c-quarter", "1/4 top + 3/4 bottom"),
    "d": ("pattern-d-wave", "1/4 top + 1/2 bottom (wave)"),
}
TARGET_PATTERN = "b"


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
        "distance": math.dist(tip, target) if target else float("nan"),
        "angle": angle,
        "power": r["thermal"]["absorbed_power"],
        "t_max": r["thermal"]["temperature"]["max"],
    }


def set_target(target):
    """Writes `target` (rounded to 1e-3 mm) into the design file's objective line."""
    text = DESIGN.read_text()
    value = ", ".join(f"{round(v, 3):.3f}" for v in target)
    new, n = re.subn(r'("target": )\[[^\]]*\]', rf"\g<1>[{value}]", text, count=1)
    assert n == 1, "no objective target in the design file"
    DESIGN.write_text(new)


def main():
    subprocess.run(["cargo", "build", "--release", "-p", "lce-design"], cwd=ROOT, check=True)
    design = json.loads(DESIGN.read_text())
    heat = design["thermal"]["heat"]
    intensity = heat["intensity"]
    OUT.mkdir(parents=True, exist_ok=True)
    PICS.mkdir(parents=True, exist_ok=True)
    runs = {}
    for key, (stem, _) in PATTERNS.items():
        manual = json.loads((SHIPPED / f"{stem}.json").read_text())
        incident = manual["thermal"]["heat"].pop("power")
        manual["thermal"]["heat"]["intensity"] = intensity
        file = OUT / f"{stem}.json"
        file.write_text(json.dumps(manual, indent=1))
        lce("simulate", SHIPPED / f"{stem}.json", "--out", OUT / f"{key}-power")
        lce("simulate", file, "--out", OUT / key)
        runs[key] = incident
    target = summary(OUT / TARGET_PATTERN, None)["tip"]
    stored = design["objective"]["target"]
    if math.dist([round(v, 3) for v in target], stored) > 5e-4:
        print(f"target {stored} -> {[round(v, 3) for v in target]}: written into {DESIGN}")
        set_target(target)
        design = json.loads(DESIGN.read_text())
    target = design["objective"]["target"]
    budget = design["constraints"]["absorbed_power_max"]
    rows = []
    for key, (stem, name) in PATTERNS.items():
        s = summary(OUT / key, target)
        s["power_1w"] = summary(OUT / f"{key}-power", target)
        rows.append((f"({key}) {name}", key, s))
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
    table_1w = "\n".join(
        f"| {label} | ({s['power_1w']['tip'][0]:.3f}, {s['power_1w']['tip'][1]:.3f}) | "
        f"{s['power_1w']['angle']:.2f} | {s['power_1w']['power']:.4f} | "
        f"{s['power_1w']['t_max']:.1f} |"
        for label, _, s in rows[:4])
    pictures = "\n".join(
        f"| {label} | ![](results/honeycomb-optimised-{key}-deformed.png) | "
        f"![](results/honeycomb-optimised-{key}-temperature.png) |"
        for label, key, _ in rows)
    g = design["geometry"]
    best = min(rows[:4], key=lambda r: r[2]["distance"])
    ref = rows[list(PATTERNS).index(TARGET_PATTERN)][2]
    opt = rows[4][2]
    verdict = (
        f"The best manual pattern for this target is {best[0]}, {best[2]['distance']:.3f} mm "
        f"from it with {best[2]['power']:.4f} W absorbed; the optimised pattern comes within "
        f"{opt['distance']:.3f} mm with {opt['power']:.4f} W, "
        f"{100 * opt['power'] / best[2]['power']:.0f} % of that power. The objective is the "
        f"tip's position alone: the optimised tip turns {opt['angle']:.2f}° where "
        f"({TARGET_PATTERN})'s turns {ref['angle']:.2f}°."
    )
    DOC.write_text(f"""# Results: the honeycomb arm's heating, optimised

`designs/honeycomb-optimised.json`: the shipped honeycomb arm (designs/honeycomb-arm.json:
{g['length']:g} mm × {g['width']:g} mm, {g['thickness']:g} mm thick, {g['along']} holes along
and {g['across']} rows across, walls {g['wall']:g} mm), clamped and held at
{heat['fixed'][0]['temperature']:g} K at x = 0, each wall contracting along its own axis
(`thermal.director: "along_walls"`), lit by an intensity of {intensity:g} W/m² of which
{heat['absorptance']:g} is absorbed where the pattern says (docs/design-files.md, "thermal").
The light on each cell is the design variable; the whole mesh is walls, so the design
domain is every wall. The chain is light → absorbed power → steady heat → smoothed Q(T) →
thermal strain (along each wall) → shell, with the exact adjoint (docs/theory.md §8,
"Through the thermal route").

The optimisation needs an intensity (the absorbed power must follow the pattern); the shipped
patterns give a total incident power of {runs[TARGET_PATTERN]:g} W spread over what they
light. At {intensity:g} W/m² the S shape (b) receives about that power: it absorbs
{ref['power']:.4f} W against {ref['power_1w']['power']:.4f} W at {runs[TARGET_PATTERN]:g} W
incident. The four shipped patterns (designs/honeycomb/pattern-*.json, regions of the wall
sets `walls_top` and `walls_bottom` split by x) run here at the same intensity, from copies
with `power` replaced by `intensity` (out/honeycomb-optimised/pattern-*.json). The target is
the tip position of (b) at this intensity, ({', '.join(f'{v:g}' for v in target)}) mm, and
the power budget is {budget:g} W, below the {ref['power']:.4f} W (b) absorbs. The tip angle
is the turn of the segment from probe `tip_bottom` to `tip_top` (counter-clockwise positive).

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

For reference, the shipped patterns as shipped ({runs[TARGET_PATTERN]:g} W incident, spread
over what each lights):

| pattern | tip (mm) | tip angle (°) | absorbed power (W) | T max (K) |
|---|---|---|---|---|
{table_1w}
""")
    print(DOC.read_text())


if __name__ == "__main__":
    main()
