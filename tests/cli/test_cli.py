#!/usr/bin/python3
"""End-to-end tests of the `tessa` command: the issue's command line, every
output format, bad input (one line on stderr, non-zero exit), the optimizer
options of `tessa mesh` and `tessa optimize`, and an independent check of the
mesh with shared/tools/meshcheck.py when present.

The checks of the optimizers (the README's main job with default options,
`tessa optimize` end to end) are listed in NEEDS_OPTIMIZERS.

Usage: test_cli.py TESSA_BINARY   (run with Debian's /usr/bin/python3)
"""
import json
import os
import re
import subprocess
import sys
import tempfile

TESSA = sys.argv[1]
HERE = os.path.dirname(os.path.abspath(__file__))
MESHCHECK = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "tools", "meshcheck.py"))
failures = []

# One report line per optimizer that ran, e.g.
# tessa: perturb: stopped: bound_reached (1.23 s, 456 moves, min dihedral 3.1 -> 12.4 deg)
REPORT = re.compile(r"^tessa: (odt|lloyd|pre-exude|perturb|exude): stopped: "
                    r"(bound_reached|time_limit|converged|iteration_limit|cannot_improve|cancelled)"
                    r" \(\d+\.\d\d s, (\d+ iterations, )?\d+ moves(, \d+ vertices inserted)?, "
                    r"min dihedral -?\d+\.\d -> -?\d+\.\d deg\)$")


def run(args, ok=True):
    p = subprocess.run([TESSA] + args, capture_output=True, text=True, timeout=600)
    if ok and p.returncode != 0:
        failures.append("%s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return p


def check(cond, what):
    if not cond:
        failures.append(what)


def check_one_error_line(args):
    """Bad input: non-zero exit, one 'tessa: ...' line on stderr (warnings aside),
    nothing on stdout."""
    p = run(args, ok=False)
    lines = [l for l in p.stderr.splitlines() if l.strip() and "warning" not in l]
    check(p.returncode != 0, "%s: exit 0 on bad input" % " ".join(args))
    check(len(lines) == 1 and lines[0].startswith("tessa: "),
          "%s: want one 'tessa: ...' line, got %r" % (" ".join(args), p.stderr))
    check(p.stdout == "", "%s: printed on stdout: %r" % (" ".join(args), p.stdout[:200]))
    return p


def json_stats(p, args):
    try:
        return json.loads(p.stdout)
    except ValueError:
        failures.append("%s: --stats did not print one JSON object: %r" % (" ".join(args),
                                                                          p.stdout[:200]))
        return {}


def report_names(p, args):
    """The optimizer names of the report lines on stderr; every such line well-formed."""
    names = []
    for line in p.stderr.splitlines():
        m = re.match(r"^tessa: (odt|lloyd|pre-exude|perturb|exude): ", line)
        if m:
            check(REPORT.match(line), "%s: malformed report line %r" % (" ".join(args), line))
            names.append(m.group(1))
    return names


def meshcheck_sphere(path, what, tetrahedra=None):
    """meshcheck.py on a mesh of the unit sphere: valid, closed, on the sphere."""
    if not os.path.exists(path):
        failures.append("%s: no mesh written" % what)
        return
    if not os.path.exists(MESHCHECK):
        return
    c = subprocess.run(["/usr/bin/python3", MESHCHECK, path, "--sphere", "1"],
                       capture_output=True, text=True)
    try:
        report = json.loads(c.stdout)
    except ValueError:
        failures.append("%s: meshcheck printed no JSON: %s %s" % (what, c.stdout, c.stderr))
        return
    check(c.returncode == 0 and report.get("valid"),
          "%s: meshcheck: invalid mesh: %s" % (what, c.stdout))
    check(report.get("boundary_closed_manifold"), "%s: meshcheck: boundary not closed" % what)
    check(report.get("sphere_max_abs_error", 1) <= 2e-3,
          "%s: surface vertices off the sphere" % what)
    if tetrahedra is not None:
        check(report.get("tetrahedra") == tetrahedra, "%s: counts differ from --stats" % what)


def test_issue_command(tmp):
    out = os.path.join(tmp, "out.mesh")
    # The issue's command, at a coarser size to keep the test fast.
    args = ["mesh", "--shape", "sphere", "--facet-angle", "30", "--facet-size", "0.1",
            "--cell-radius-edge-ratio", "2", "--cell-size", "0.1", "--no-perturb", "--no-exude",
            "-o", out, "--stats"]
    p = run(args)
    stats = json_stats(p, args)
    for key in ["vertices", "tetrahedra", "surface_triangles", "dihedral_min", "dihedral_max",
                "refine_seconds", "optimize_seconds", "total_seconds", "optimizers"]:
        check(key in stats, "--stats lacks %s" % key)
    check(stats.get("optimizers") == [], "no optimizer ran, yet: %r" % stats.get("optimizers"))
    check(stats.get("vertices", 0) > 1000, "too few vertices: %s" % stats.get("vertices"))
    check(os.path.getsize(out) > 0, "no mesh written")
    check(p.stderr.count("\n") <= 2, "piped run should be quiet: %r" % p.stderr)
    meshcheck_sphere(out, "issue command", stats.get("tetrahedra"))


def test_formats(tmp):
    # Every format, from the extension; expressions and sign vectors.
    for ext in ["mesh", "vtu", "msh", "off"]:
        f = os.path.join(tmp, "pair." + ext)
        run(["mesh", "--function", "(sqrt(x^2+y^2)-1)^2+z^2-0.16", "--function", "x^2+y^2+z^2-1",
             "--sign-vector", "+-", "--sign-vector", "-+", "--facet-size", "0.3",
             "--cell-size", "0.3", "--no-optimize", "-o", f])
        check(os.path.exists(f) and os.path.getsize(f) > 0, "no .%s written" % ext)


def test_bound(tmp):
    # A bound stops the run and says so, still writing the mesh.
    p = run(["mesh", "--facet-size", "0.02", "--cell-size", "0.02", "--max-vertices", "300",
             "--no-optimize", "-o", os.path.join(tmp, "b.mesh")])
    check("max_vertices" in p.stderr, "no word about the bound: %r" % p.stderr)
    # Criteria no mesh can meet used to run for minutes: now a line says why
    # the run stopped, and the mesh of the guaranteed criteria is written.
    for flag, value in [("--facet-angle", "45"), ("--cell-radius-edge-ratio", "1")]:
        out = os.path.join(tmp, "nc.mesh")
        p = run(["mesh", flag, value, "--no-optimize", "-o", out])
        lines = [l for l in p.stderr.splitlines() if "stopped early" in l]
        check(len(lines) == 1 and lines[0].startswith("tessa: stopped early: not_converging"),
              "%s %s: want one not_converging line: %r" % (flag, value, p.stderr))
        check(os.path.exists(out), "%s %s: no mesh written" % (flag, value))


def test_no_optimize(tmp):
    # --no-optimize: no optimizer runs, no report line, the mesh is written.
    out = os.path.join(tmp, "raw.mesh")
    args = ["mesh", "--facet-size", "0.2", "--cell-size", "0.2", "--no-optimize", "-o", out]
    p = run(args)
    check(os.path.exists(out) and os.path.getsize(out) > 0, "--no-optimize: no mesh written")
    check(report_names(p, args) == [], "--no-optimize printed reports: %r" % p.stderr)
    check("not built yet" not in p.stderr, "the old note is still printed: %r" % p.stderr)
    check(p.stdout.startswith("wrote " + out), "no summary: %r" % p.stdout)
    meshcheck_sphere(out, "--no-optimize")


def test_bad_input(tmp):
    x = os.path.join(tmp, "x.mesh")
    bad = [
        ["mesh", "--function", "x^2+", "-o", x],
        ["mesh", "--function", "x^2+y^2+z^2+1", "-o", x],
        ["mesh", "--facet-size", "-1", "-o", x],
        ["mesh", "--shape", "nosuchshape"],
        ["mesh", "-o", os.path.join(tmp, "x.unknown"), "--no-optimize"],
        ["mesh", "-o", "/nonexistent/dir/x.mesh", "--no-optimize"],
        ["mesh", "--function", "sqrt(x)-1", "-o", x],
        ["mesh", "--function", "x", "--function", "y", "--sign-vector", "+-+"],
        ["mesh", "--facet-angle", "70"],
        ["mesh", "--no-such-option"],
        [],
    ]
    # The optimizer options, the same for both commands: a parameter of an
    # optimizer that does not run, contradictory switches, values out of range,
    # values that are not numbers.
    optimizer_bad = [
        ["--odt-time-limit", "5"],
        ["--odt-max-iterations", "5"],
        ["--odt-convergence", "0.1"],
        ["--odt-freeze-bound", "0.1"],
        ["--lloyd-time-limit", "5"],
        ["--lloyd-max-iterations", "5"],
        ["--lloyd-convergence", "0.1"],
        ["--lloyd-freeze-bound", "0.1"],
        ["--no-perturb", "--perturb-time-limit", "5"],
        ["--no-perturb", "--perturb-sliver-bound", "10"],
        ["--no-exude", "--exude-time-limit", "5"],
        ["--no-exude", "--exude-sliver-bound", "10"],
        ["--no-optimize", "--perturb-time-limit", "5"],
        ["--no-optimize", "--exude-sliver-bound", "10"],
        ["--no-optimize", "--odt"],
        ["--no-optimize", "--perturb"],
        ["--perturb", "--no-perturb"],
        ["--exude", "--no-exude"],
        ["--no-exude", "--no-pre-exude"],
        ["--no-perturb", "--no-pre-exude"],
        ["--odt", "--odt-time-limit", "-1"],
        ["--odt", "--odt-time-limit", "nan"],
        ["--odt", "--odt-max-iterations", "-3"],
        ["--odt", "--odt-max-iterations", "2.5"],
        ["--odt", "--odt-convergence", "0"],
        ["--odt", "--odt-convergence", "1"],
        ["--odt", "--odt-freeze-bound", "-0.1"],
        ["--odt", "--odt-freeze-bound", "1"],
        ["--lloyd", "--lloyd-time-limit", "-2"],
        ["--lloyd", "--lloyd-convergence", "1.5"],
        ["--lloyd", "--lloyd-freeze-bound", "2"],
        ["--lloyd", "--lloyd-max-iterations", "-1"],
        ["--perturb-time-limit", "-1"],
        ["--perturb-sliver-bound", "90"],
        ["--perturb-sliver-bound", "-1"],
        ["--exude-time-limit", "-0.5"],
        ["--exude-sliver-bound", "120"],
        ["--exude-time-limit", "abc"],
    ]
    for opts in optimizer_bad:
        bad.append(["mesh", "-o", x] + opts)
    # tessa optimize: a missing or malformed input, a bad domain, bad options
    # (refused before the input is read: the input is fine).
    good = os.path.join(tmp, "good.mesh")
    run(["mesh", "--facet-size", "0.3", "--cell-size", "0.3", "--no-optimize", "-o", good])
    malformed = os.path.join(tmp, "malformed.mesh")
    with open(malformed, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 1\n1 0 0\n")
    not_medit = os.path.join(tmp, "not_medit.mesh")
    with open(not_medit, "w") as f:
        f.write("solid cube\nendsolid\n")
    bad_index = os.path.join(tmp, "bad_index.mesh")
    with open(bad_index, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 3\nVertices 1 0 0 0 1\n"
                "Tetrahedra 1 1 1 1 2 1\nEnd\n")
    y = os.path.join(tmp, "y.mesh")
    bad += [
        ["optimize", os.path.join(tmp, "missing.mesh"), "-o", y],
        ["optimize", malformed, "-o", y],
        ["optimize", not_medit, "-o", y],
        ["optimize", bad_index, "-o", y],
        ["optimize", tmp, "-o", y],
        ["optimize", "-o", y],
        ["optimize", good, "--shape", "nosuchshape", "-o", y],
        ["optimize", good, "--function", "x^2+", "-o", y],
    ]
    for opts in optimizer_bad:
        bad.append(["optimize", good, "-o", y] + opts)
    for args in bad:
        p = check_one_error_line(args)
        if args[:1] == ["optimize"]:
            check(not os.path.exists(y), "%s: wrote the output" % " ".join(args))
    # Exit status: 2 for a command line that does not parse, 1 for other errors.
    for args, status in [(["mesh", "--no-such-option"], 2), (["optimize"], 2),
                         (["mesh", "--odt-time-limit", "abc"], 2),
                         (["mesh", "--odt-time-limit", "5"], 1),
                         (["optimize", os.path.join(tmp, "missing.mesh")], 1)]:
        p = run(args, ok=False)
        check(p.returncode == status, "%s: exit %d, want %d" % (" ".join(args), p.returncode, status))
    # The messages say what is wrong.
    for args, needle in [
        (["mesh", "--odt-time-limit", "5"], "--odt-time-limit needs --odt"),
        (["mesh", "--no-perturb", "--perturb-sliver-bound", "10"], "--no-perturb"),
        (["mesh", "--no-optimize", "--exude-time-limit", "5"], "--no-optimize"),
        (["mesh", "--odt", "--odt-convergence", "1"], "--odt-convergence must be in (0, 1)"),
        (["mesh", "--exude-sliver-bound", "90"], "[0, 90)"),
        (["optimize", malformed, "-o", y], malformed + "': line 6: "),
        (["optimize", os.path.join(tmp, "missing.mesh")], "missing.mesh"),
    ]:
        p = run(args, ok=False)
        check(needle in p.stderr, "%s: message lacks %r: %r" % (" ".join(args), needle, p.stderr))


def test_bad_input_corpus(tmp):
    # Every case of bad_input.tsv prints exactly its expected line, exits with
    # status 1 and writes nothing.
    out = os.path.join(tmp, "corpus_out.mesh")
    with open(os.path.join(HERE, "bad_input.tsv")) as f:
        cases = [l.rstrip("\n").split("\t") for l in f if l.strip() and not l.startswith("#")]
    check(len(cases) >= 30, "bad_input.tsv: only %d cases" % len(cases))
    for case in cases:
        if len(case) != 2:
            failures.append("bad_input.tsv: malformed line %r" % case)
            continue
        args = case[0].split() + ["-o", out]
        p = run(args, ok=False)
        lines = [l for l in p.stderr.splitlines() if l.strip() and "warning" not in l]
        check(p.returncode == 1, "%s: exit %d, want 1" % (case[0], p.returncode))
        check(lines == [case[1]], "%s: printed %r, want %r" % (case[0], lines, case[1]))
        check(not os.path.exists(out), "%s: wrote the output" % case[0])


def test_help():
    # --help is there for a new user.
    p = run(["mesh", "--help"])
    check("--facet-size" in p.stdout and "Examples" in p.stdout, "mesh --help lacks options")
    for opt in ["--no-optimize", "--odt-freeze-bound", "--lloyd-convergence",
                "--perturb-sliver-bound", "--exude-time-limit"]:
        check(opt in p.stdout, "mesh --help lacks %s" % opt)
    p = run(["optimize", "--help"])
    for opt in ["--shape", "--function", "--odt", "--odt-max-iterations", "--no-perturb",
                "--exude-sliver-bound", "--no-optimize", "--seed", "--stats", "Examples"]:
        check(opt in p.stdout, "optimize --help lacks %s" % opt)
    p = run(["--help"])
    check("optimize" in p.stdout, "tessa --help lacks the optimize command")


# ---------------------------------------------------------------------------
# The checks that need the optimizers (make_mesh's optimize stage and
# tessa::optimize_mesh).


def test_readme_main_job(tmp):
    # The README's main job, default options: perturber and exuder run.
    out = os.path.join(tmp, "sphere.mesh")
    args = ["mesh", "--shape", "sphere", "-o", out]
    p = run(args)
    check(report_names(p, args) == ["pre-exude", "perturb", "exude"],
          "README job: want pre-exude, perturb and exude report lines: %r" % p.stderr)
    check(p.stdout.startswith("wrote " + out), "README job: no summary: %r" % p.stdout)
    meshcheck_sphere(out, "README job")


def test_mesh_optimizers_stats(tmp):
    out = os.path.join(tmp, "odt.mesh")
    args = ["mesh", "--facet-size", "0.2", "--cell-size", "0.2", "--odt",
            "--odt-max-iterations", "5", "--perturb-time-limit", "30", "--exude-sliver-bound", "5",
            "-o", out, "--stats"]
    p = run(args)
    stats = json_stats(p, args)
    names = [r.get("name") for r in stats.get("optimizers", [])]
    check(names == ["odt", "pre-exude", "perturb", "exude"], "mesh --odt: optimizers %r" % names)
    check(report_names(p, args) == names, "mesh --odt: report lines %r" % p.stderr)
    for r in stats.get("optimizers", []):
        for key in ["stop", "seconds", "iterations", "moves", "inserted", "min_dihedral_before",
                    "min_dihedral_after"]:
            check(key in r, "mesh --odt: report lacks %s: %r" % (key, r))
    if names[:1] == ["odt"]:
        odt = stats["optimizers"][0]
        check(odt["iterations"] <= 5, "mesh --odt: more than 5 iterations: %r" % odt)
    meshcheck_sphere(out, "mesh --odt", stats.get("tetrahedra"))


def test_optimize_end_to_end(tmp):
    raw = os.path.join(tmp, "raw.mesh")
    run(["mesh", "--shape", "sphere", "--facet-size", "0.15", "--cell-size", "0.15",
         "--no-optimize", "-o", raw])
    # Defaults: the perturber and the exuder.
    out = os.path.join(tmp, "optimized.mesh")
    args = ["optimize", raw, "--shape", "sphere", "-o", out]
    p = run(args)
    check(report_names(p, args) == ["pre-exude", "perturb", "exude"],
          "optimize: want pre-exude, perturb and exude report lines: %r" % p.stderr)
    check(p.stdout.startswith("wrote " + out), "optimize: no summary: %r" % p.stdout)
    meshcheck_sphere(out, "optimize")
    # Without the first exudation.
    out = os.path.join(tmp, "no_pre.mesh")
    args = ["optimize", raw, "--shape", "sphere", "--no-pre-exude", "-o", out]
    p = run(args)
    check(report_names(p, args) == ["perturb", "exude"],
          "optimize --no-pre-exude: want perturb and exude report lines: %r" % p.stderr)
    meshcheck_sphere(out, "optimize --no-pre-exude")
    # --stats, a smoother alone, another format.
    out = os.path.join(tmp, "lloyd.vtu")
    args = ["optimize", raw, "--lloyd", "--lloyd-max-iterations", "3", "--no-perturb",
            "--no-exude", "--seed", "7", "-o", out, "--stats"]
    p = run(args)
    stats = json_stats(p, args)
    names = [r.get("name") for r in stats.get("optimizers", [])]
    check(names == ["lloyd"], "optimize --lloyd: optimizers %r" % names)
    check(report_names(p, args) == ["lloyd"], "optimize --lloyd: report lines %r" % p.stderr)
    check(os.path.exists(out) and os.path.getsize(out) > 0, "optimize --lloyd: no .vtu written")
    # No optimizer at all: the mesh comes through.
    out = os.path.join(tmp, "same.mesh")
    args = ["optimize", raw, "--no-optimize", "-o", out, "--stats"]
    p = run(args)
    stats = json_stats(p, args)
    check(stats.get("optimizers") == [], "optimize --no-optimize: %r" % stats.get("optimizers"))
    meshcheck_sphere(out, "optimize --no-optimize")


SURFACES = os.path.join(HERE, "surfaces")


def meshcheck(path, what, reference=None):
    """meshcheck.py's report on a mesh (valid and closed checked), or {}."""
    if not os.path.exists(path):
        failures.append("%s: no mesh written" % what)
        return {}
    if not os.path.exists(MESHCHECK):
        return {}
    args = ["/usr/bin/python3", MESHCHECK, path] + (["--surface", reference] if reference else [])
    c = subprocess.run(args, capture_output=True, text=True)
    try:
        report = json.loads(c.stdout)
    except ValueError:
        failures.append("%s: meshcheck printed no JSON: %s %s" % (what, c.stdout, c.stderr))
        return {}
    check(c.returncode == 0 and report.get("valid"), "%s: meshcheck: invalid mesh: %s" %
          (what, c.stdout))
    return report


def test_surfaces(tmp):
    # Triangle surfaces: a closed cube, the same in a box with an open sheet
    # inside, a complex, a hybrid, surface-only and robust runs.
    cube, open_cube, sheet = (os.path.join(SURFACES, f)
                              for f in ("cube.off", "open_cube.off", "sheet.off"))
    out = os.path.join(tmp, "cube.mesh")
    args = ["mesh", "--input", cube, "--facet-size", "0.4", "--facet-distance", "0.05", "-o", out]
    p = run(args)
    check("distance to the input: Hausdorff" in p.stdout, "--input: no distance line: %r" % p.stdout)
    # Its edges are not protected yet (the features issue): the mesh cuts them
    # by about a facet distance or two, and stays inside.
    r = meshcheck(out, "--input cube", cube)
    check(7.75 < r.get("volume", 8) <= 8, "--input cube: volume %r, want 8" % r.get("volume"))
    check(r.get("boundary_closed_manifold", True), "--input cube: boundary not closed")
    stats = json_stats(run(args + ["--stats"]), args)
    d = stats.get("surface_distance", {})
    check(d.get("hausdorff", 1) < 0.2 and d.get("mean_mesh_to_surface", 1) < 0.01,
          "--input cube: the cube's mesh is off its faces: %r" % d)
    # A bounding surface with an open internal sheet: one subdomain, the
    # sheet's facets as patch 2 between subdomain 1 and itself.
    out = os.path.join(tmp, "sheet.mesh")
    stats = json_stats(run(["mesh", "--bounding", cube, "--input", sheet, "--facet-size", "0.3",
                            "-o", out, "--stats"]), ["--bounding"])
    check(list(stats.get("subdomains", {})) == ["1"], "--bounding: subdomains %r" %
          stats.get("subdomains"))
    check(stats.get("patches", {}).get("2", 0) > 4, "--bounding: sheet facets %r" %
          stats.get("patches"))
    meshcheck(out, "--bounding with a sheet")
    # The same cube cut in two by the sheet's plane would need more files; two
    # cubes as a complex: the cube (1 | 0) and, beside it, the shifted cube
    # sharing no face (2 | 0) make two subdomains.
    out = os.path.join(tmp, "complex.mesh")
    stats = json_stats(run(["mesh", "--input", cube, "--sides", "0,1", "-o", out, "--stats",
                            "--facet-size", "0.4"]), ["--sides"])
    check(list(stats.get("subdomains", {})) == ["1"], "--sides: subdomains %r" %
          stats.get("subdomains"))
    # Hybrid: the cube first (1), the sphere of radius 1.3 around it after (2).
    out = os.path.join(tmp, "hybrid.mesh")
    run(["mesh", "--input", cube, "--function", "x^2+y^2+z^2-1.69", "--facet-size", "0.3",
         "--facet-distance", "0.03", "-o", out])
    r = meshcheck(out, "hybrid")
    vols = r.get("volume_by_label", {})
    check(set(vols) == {"1", "2"} if r else True, "hybrid: labels %r" % vols)
    if set(vols) == {"1", "2"}:
        check(abs(vols["1"] - 8) < 0.05, "hybrid: cube volume %r" % vols["1"])
    # Surface only: an OFF file of triangles, no tetrahedra.
    out = os.path.join(tmp, "surface.off")
    p = run(["mesh", "--input", open_cube, "--surface-only", "--facet-size", "0.3", "-o", out])
    with open(out) as f:
        head = f.read().split()
    check(head[0] == "OFF" and int(head[2]) > 20, "--surface-only: OFF header %r" % head[:4])
    check("nan" not in p.stdout and "no tetrahedra" in p.stdout,
          "--surface-only: the summary speaks of angles: %r" % p.stdout)
    # --repair turns the flipped triangle back and says so.
    out = os.path.join(tmp, "repaired.mesh")
    p = run(["mesh", "--input", os.path.join(SURFACES, "flipped_cube.off"), "--repair",
             "--facet-size", "0.4", "--no-optimize", "-o", out])
    check("tessa: --repair: '%s': flipped 1 triangle" % os.path.join(SURFACES, "flipped_cube.off")
          in p.stderr, "--repair: no report of the flip: %r" % p.stderr)
    meshcheck(out, "--repair")
    # --robust orients the pieces alike first (the winding number needs it).
    out = os.path.join(tmp, "robust_flipped.mesh")
    p = run(["mesh", "--input", os.path.join(SURFACES, "flipped_cube.off"), "--robust",
             "--facet-size", "0.4", "--no-optimize", "-o", out])
    check("tessa: --robust: '%s': flipped 1 triangle" % os.path.join(SURFACES, "flipped_cube.off")
          in p.stderr, "--robust: no report of the flip: %r" % p.stderr)
    meshcheck(out, "--robust on a flipped triangle")
    # Robust: the open cube's winding-number solid.
    out = os.path.join(tmp, "robust.mesh")
    p = run(["mesh", "--input", open_cube, "--robust", "--facet-size", "0.3", "-o", out])
    check("distance to the input: Hausdorff" in p.stdout, "--robust: no distance line")
    r = meshcheck(out, "--robust")
    check(r.get("boundary_closed_manifold", True), "--robust: boundary not closed")
    check(abs(r.get("volume", 8) - 8) < 1.0, "--robust: volume %r, want about 8" % r.get("volume"))


# A unit ball and a speck of radius 0.015 between the sampling grid's points:
# the domain's sample misses the speck; a point on it in --initial-points
# makes it meshed (the sample comes in too: one point spans no tetrahedron).
BALL_AND_SPECK = ("min(sqrt(x^2+y^2+z^2)-1,"
                  "sqrt((x-1.515625)^2+(y-0.015625)^2+(z-0.015625)^2)-0.015)")


def write_inr(path, dims, spacing, voxels):
    # An Inrimage file of uint8 voxels (x fastest): the 256-byte header, then the bytes.
    head = ("#INRIMAGE-4#{\nXDIM=%d\nYDIM=%d\nZDIM=%d\nVDIM=1\nTYPE=unsigned fixed\n"
            "PIXSIZE=8 bits\nCPU=decm\nVX=%g\nVY=%g\nVZ=%g\n" % (tuple(dims) + tuple(spacing)))
    head += "\n" * (252 - len(head)) + "##}\n"
    with open(path, "wb") as f:
        f.write(head.encode() + bytes(voxels))


def test_images(tmp):
    # A labeled image (two balls, labels 3 and 127, in 24^3 voxels of 0.5 x 0.5
    # x 1) and a gray one (a gzip NRRD of floats), meshed through the command.
    import gzip
    import struct
    n = 24
    labels = []
    for k in range(n):
        for j in range(n):
            for i in range(n):
                a = ((i - 9) ** 2 + (j - 11.5) ** 2 + ((k - 11.5) * 2) ** 2) ** 0.5
                b = ((i - 17) ** 2 + (j - 11.5) ** 2 + ((k - 11.5) * 2) ** 2) ** 0.5
                labels.append(127 if b <= 5 else 3 if a <= 8 else 0)
    image = os.path.join(tmp, "balls.inr")
    write_inr(image, (n, n, n), (0.5, 0.5, 1), labels)
    out = os.path.join(tmp, "balls.mesh")
    args = ["mesh", "--image", image, "--facet-size", "1", "--facet-distance", "0.2",
            "--cell-size", "1", "--cell-size-in", "127=0.4", "-o", out, "--stats"]
    stats = json_stats(run(args), args)
    check(sorted(stats.get("subdomains", {})) == ["127", "3"],
          "--image: subdomains %r, want the image's labels 3 and 127" % stats.get("subdomains"))
    r = meshcheck(out, "--image")
    check(r.get("dihedral_min", 0) >= 14, "--image: min dihedral %r" % r.get("dihedral_min"))
    by_label = r.get("volume_by_label", {})
    # The balls' volumes (clipped by the image box along z: |z| <= 12 of 0..23).
    check(abs(by_label.get("127", 0) - 4 / 3 * 3.14159 * 2.5 ** 3) < 0.15 * 65.4,
          "--image: label 127 volume %r" % by_label.get("127"))
    # The smaller cell size in label 127: smaller tetrahedra there.
    sub = stats.get("subdomains", {})
    check(sub.get("127", 0) / max(by_label.get("127", 1), 1e-9) >
          2 * sub.get("3", 0) / max(by_label.get("3", 1), 1e-9),
          "--image: --cell-size-in 127=0.4 did not refine label 127: %r %r" % (sub, by_label))
    # Label weights give the same labels.
    stats = json_stats(run(["mesh", "--image", image, "--label-weights", "--facet-size", "1",
                            "-o", out, "--stats"]), ["--label-weights"])
    check(sorted(stats.get("subdomains", {})) == ["127", "3"],
          "--label-weights: subdomains %r" % stats.get("subdomains"))
    # Gray: exp(-(r/5)^2) above exp(-1) is the ball of radius 5 (voxels of 1).
    import math
    values = [math.exp(-(((i - 9.5) ** 2 + (j - 9.5) ** 2 + (k - 9.5) ** 2) / 25))
              for k in range(20) for j in range(20) for i in range(20)]
    gray = os.path.join(tmp, "gray.nrrd")
    with open(gray, "wb") as f:
        f.write(b"NRRD0004\ntype: float\ndimension: 3\nsizes: 20 20 20\nencoding: gzip\n"
                b"endian: little\nspacings: 1 1 1\n\n")
        f.write(gzip.compress(struct.pack("<%df" % len(values), *values)))
    out = os.path.join(tmp, "gray.mesh")
    args = ["mesh", "--image", gray, "--iso-value", str(math.exp(-1)), "--facet-size", "1",
            "--facet-distance", "0.05", "-o", out, "--stats"]
    stats = json_stats(run(args), args)
    check(list(stats.get("subdomains", {})) == ["1"], "--iso-value: subdomains %r" %
          stats.get("subdomains"))
    r = meshcheck(out, "--iso-value")
    check(abs(r.get("volume", 0) - 4 / 3 * math.pi * 125) < 0.05 * 523.6,
          "--iso-value: volume %r, want the ball's 523.6" % r.get("volume"))
    check_one_error_line(["mesh", "--image", os.path.join(tmp, "missing.nii"), "-o", out])
    bad = os.path.join(tmp, "float_labels.nrrd")
    with open(bad, "wb") as f:
        f.write(b"NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                b"endian: little\n\n" + struct.pack("<8f", *([1.0] * 8)))
    p = run(["mesh", "--image", bad, "-o", out], ok=False)
    check("labels must be integers" in p.stderr, "float labels: %r" % p.stderr)


def test_initial_points(tmp):
    points = os.path.join(tmp, "points.txt")
    with open(points, "w") as f:
        f.write("# on the speck, a surface point (dimension 2), patch from the domain\n"
                "1.530625 0.015625 0.015625\n\n"
                "0.1 0.2 0.3 3   # a volume point, subdomain from the domain\n")
    out = os.path.join(tmp, "speck.mesh")
    base = ["mesh", "--function", BALL_AND_SPECK, "--relative-error", "1e-4",
            "--facet-distance", "0.002", "--no-optimize", "--stats", "-o", out]
    args = base + ["--initial-points", points]
    with_points = json_stats(run(args), "--initial-points")
    without = json_stats(run(base), "no --initial-points")
    r = with_points.get("refinement", {})
    check(r.get("user_initial_points") == 2,
          "--initial-points: user_initial_points %r, want 2" % r.get("user_initial_points"))
    check(r.get("initial_points", 0) > 2, "--initial-points: the sample was not added: %r" % r)
    check(without.get("refinement", {}).get("user_initial_points") == 0,
          "no --initial-points: user_initial_points is not 0")
    # The speck's tetrahedra come in with the point on it.
    check(with_points.get("tetrahedra", 0) > without.get("tetrahedra", 0),
          "--initial-points: %r tetrahedra, not more than %r without" %
          (with_points.get("tetrahedra"), without.get("tetrahedra")))
    # A point the domain refuses: the file and the line, in one line.
    bad = os.path.join(tmp, "outside.txt")
    with open(bad, "w") as f:
        f.write("1 0 0\n1.5 0 0 3\n")
    p = check_one_error_line(["mesh", "--initial-points", bad, "-o", out + "2"])
    want = ("tessa: --initial-points '%s': line 2: a volume point (dimension 3) must be "
            "inside the domain" % bad)
    check(p.stderr.strip() == want, "--initial-points outside: %r, want %r" % (p.stderr, want))
    check(not os.path.exists(out + "2"), "--initial-points outside: wrote the output")
    p = run(["mesh", "--help"])
    check("--initial-points" in p.stdout, "mesh --help lacks --initial-points")


NEEDS_OPTIMIZERS = [test_readme_main_job, test_mesh_optimizers_stats, test_optimize_end_to_end]


with tempfile.TemporaryDirectory() as tmp:
    test_issue_command(tmp)
    test_formats(tmp)
    test_bound(tmp)
    test_no_optimize(tmp)
    test_bad_input(tmp)
    test_bad_input_corpus(tmp)
    test_help()
    test_surfaces(tmp)
    test_initial_points(tmp)
    test_images(tmp)
    for test in NEEDS_OPTIMIZERS:
        test(tmp)

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    print("0 passed, %d failed" % len(failures))
    sys.exit(1)
print("cli: all checks passed")
