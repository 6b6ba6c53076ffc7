#!/usr/bin/python3
"""Sweep of the default optimization over shapes, sizes and seeds.

    bench/run_optimize_sweep.py [--tessa build/tessa] [--jobs 2] [--seeds 1 2]
        [--shapes sphere klein ...] [--fractions 0.02 0.03 ...] [--variants ...]
        [--bound 15] [--list] [-- extra tessa mesh arguments]

Runs `tessa mesh --stats` with the default optimization (pre-exude, perturb
to 15 degrees, exude to 18) on every built-in shape (`tessa mesh
--list-shapes`) at facet sizes s = f * (the shape's bounding radius) for each
fraction f (default 0.02 0.03 0.05 0.08 0.12 0.2 0.3; the CLI's default size
is 0.05), in three variants:

    d10-c1   facet distance s/10, cell size s
    d10-c2   facet distance s/10, cell size 2s
    s-only   the facet size alone (no distance, no cell size), as in the
             issue's reports (`--shape torus_sphere --facet-size 0.1`)

and for each seed (--seed: it shifts the implicit domains' sampling grid,
seed 1 keeping the unshifted one, so the refined mesh changes too, and it
drives the optimizers' random choices; docs/implicit.md). Then it prints the share of runs whose final
minimum dihedral angle reaches the bound (the perturber's, 15 by default;
`--stats`'s dihedral_min, measured by the careful formula, with 1e-6 degree
of slack for the optimizers' fast one), the worst final minimum, and the
command line of every run that missed, worst first, with each optimizer's
stop reason. Exit status 0 when every run reached the bound, 1 otherwise, 2
when a run failed.

The runs are independent processes, --jobs at a time (default 2); the
default sweep is 9 shapes x 7 sizes x 3 variants x 2 seeds = 378 runs, about
3 minutes on 2 cores. Wall times are printed for orientation only.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
FRACTIONS = [0.02, 0.03, 0.05, 0.08, 0.12, 0.2, 0.3]
VARIANTS = ["d10-c1", "d10-c2", "s-only"]
SLACK = 1e-6  # degrees: the optimizers' fast angle against the report's careful one


# The shapes' bounding radii (src/domain/shapes.cpp; --list-shapes does not
# print them): the sizes are fractions of these. A shape not listed here is
# swept with 1.25, with a note.
RADIUS = {"sphere": 2.0, "torus_sphere": 5.0, "ellipsoid": 1.25, "torus": 1.25, "chair": 1.25,
          "tanglecube": 1.25, "klein": 1.25, "nested_spheres": 1.25, "sphere_pair": 1.25}


def builtin_shapes(tessa):
    out = subprocess.run([tessa, "mesh", "--list-shapes"], capture_output=True, text=True,
                         check=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def fmt(x):
    return ("%.6f" % x).rstrip("0").rstrip(".")


def command(tessa, shape, s, variant, seed, extra):
    cmd = [tessa, "mesh", "--shape", shape, "--facet-size", fmt(s)]
    if variant == "d10-c1":
        cmd += ["--facet-distance", fmt(s / 10), "--cell-size", fmt(s)]
    elif variant == "d10-c2":
        cmd += ["--facet-distance", fmt(s / 10), "--cell-size", fmt(2 * s)]
    return cmd + ["--seed", str(seed)] + extra


def run(job):
    index, cmd, tmp = job
    out = os.path.join(tmp, "%d.mesh" % index)
    t0 = time.monotonic()
    p = subprocess.run(cmd + ["--stats", "-o", out], capture_output=True, text=True)
    seconds = time.monotonic() - t0
    if os.path.exists(out):
        os.remove(out)
    shown = " ".join(cmd)
    if p.returncode != 0:
        return {"cmd": shown, "error": p.stderr.strip().splitlines()[-1:] or ["exit %d" % p.returncode]}
    r = json.loads(p.stdout)
    r["cmd"] = shown
    r["wall"] = seconds
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tessa", default=os.path.join(SCRIPT_DIR, "..", "build", "tessa"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--shapes", nargs="+")
    ap.add_argument("--fractions", type=float, nargs="+", default=FRACTIONS)
    ap.add_argument("--variants", nargs="+", default=VARIANTS, choices=VARIANTS)
    ap.add_argument("--bound", type=float, default=15.0)
    ap.add_argument("--list", action="store_true", help="print the command lines and exit")
    ap.add_argument("extra", nargs="*", help="more tessa mesh arguments (after --)")
    a = ap.parse_args()
    tessa = os.path.abspath(a.tessa)
    names = builtin_shapes(tessa)
    for n in names:
        if n not in RADIUS:
            print("note: shape %s is new to this script; its bounding radius is taken as 1.25" % n,
                  file=sys.stderr)
    shapes = a.shapes or names
    cmds = []
    for shape in shapes:
        for f in a.fractions:
            for variant in a.variants:
                for seed in a.seeds:
                    cmds.append(command(tessa, shape, f * RADIUS.get(shape, 1.25), variant, seed, a.extra))
    if a.list:
        for c in cmds:
            print(" ".join(c))
        return 0
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="tessa_sweep.") as tmp, \
            ThreadPoolExecutor(max_workers=a.jobs) as pool:
        results = list(pool.map(run, [(i, c, tmp) for i, c in enumerate(cmds)]))
    wall = time.monotonic() - t0
    errors = [r for r in results if "error" in r]
    ok = [r for r in results if "error" not in r]
    reached = [r for r in ok if r["dihedral_min"] >= a.bound - SLACK]
    missed = sorted((r for r in ok if r["dihedral_min"] < a.bound - SLACK), key=lambda r: r["dihedral_min"])
    worst = min((r["dihedral_min"] for r in ok), default=float("nan"))
    print("runs: %d (%d failed to run), %.0f s wall on %d jobs" % (len(results), len(errors), wall, a.jobs))
    print("reached %g degrees: %d of %d (%.1f %%); worst final minimum %.2f degrees" %
          (a.bound, len(reached), len(ok), 100.0 * len(reached) / max(len(ok), 1), worst))
    grown = [sum(o.get("inserted", 0) for o in r.get("optimizers", [])) for r in ok]
    grown = [n for n in grown if n > 0]
    print("runs where the perturber inserted volume vertices: %d (%d vertices, at most %d in one)" %
          (len(grown), sum(grown), max(grown, default=0)))
    per_shape = {}
    for r in ok:
        shape = r["cmd"].split("--shape ")[1].split()[0]
        n, k, w = per_shape.get(shape, (0, 0, 180.0))
        per_shape[shape] = (n + 1, k + (r["dihedral_min"] >= a.bound - SLACK), min(w, r["dihedral_min"]))
    for shape in shapes:
        if shape in per_shape:
            n, k, w = per_shape[shape]
            print("  %-15s %3d / %3d reached, worst %.2f" % (shape, k, n, w))
    if missed:
        print("missed (final minimum, vertices, stops pre-exude/perturb/exude, command):")
        for r in missed:
            stops = "/".join("%s:%.2f" % (o["stop"], o["min_dihedral_after"]) for o in r.get("optimizers", []))
            print("  %6.2f %7d  %s  %s" % (r["dihedral_min"], r["vertices"], stops, r["cmd"]))
    for r in errors:
        print("error: %s: %s" % (r["cmd"], " ".join(r["error"])))
    return 2 if errors else (1 if missed else 0)


if __name__ == "__main__":
    sys.exit(main())
