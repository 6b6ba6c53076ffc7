#!/usr/bin/python3
"""One line of what meshcheck.py says of a mesh, for the bench runners.

    meshcheck_summary.py TOOL LABEL MESH [meshcheck arguments...]

Runs TOOL (meshcheck.py) on MESH with the arguments given and prints
"meshcheck LABEL valid=... closed_manifold=... dihedral min=... max=...
share_below_10=... radius_edge_max=... vertices=... tetrahedra=..." (and
sphere_max_abs_error with --sphere; with --surface, hausdorff_rel, the
two-sided Hausdorff distance to the reference surface, the larger of the two
one-sided ones that follow it, and mean_distance_rel, all relative to the
reference's bounding-box diagonal). Exit status: meshcheck's (0 when the mesh
is valid, 1 when it is not, 2 when it cannot be read).
"""
import json
import subprocess
import sys


def main():
    if len(sys.argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    tool, label, mesh = sys.argv[1:4]
    run = subprocess.run([sys.executable, tool, mesh] + sys.argv[4:], capture_output=True, text=True)
    try:
        r = json.loads(run.stdout)
    except ValueError:
        print("meshcheck %s error: no report (%s)" % (label, run.stderr.strip().splitlines()[-1:]))
        return 2
    if "error" in r:
        print("meshcheck %s error: %s" % (label, r["error"]))
        return run.returncode or 2
    line = ("meshcheck %s valid=%s closed_manifold=%s dihedral min=%s max=%s share_below_10=%s "
            "radius_edge_max=%s vertices=%d tetrahedra=%d" % (
                label, str(r["valid"]).lower(), str(r["boundary_closed_manifold"]).lower(),
                r["dihedral_min"], r["dihedral_max"], r["share_min_dihedral_below_10"],
                r["radius_edge_max"], r["vertices"], r["tetrahedra"]))
    if "sphere_max_abs_error" in r:
        line += " sphere_max_abs_error=%.2e" % r["sphere_max_abs_error"]
    if "hausdorff_mesh_to_ref_rel" in r:
        a, b = r["hausdorff_mesh_to_ref_rel"], r["hausdorff_ref_to_mesh_rel"]
        line += (" hausdorff_rel=%.4e hausdorff_mesh_to_ref_rel=%.4e hausdorff_ref_to_mesh_rel=%.4e "
                 "mean_distance_rel=%.4e" % (max(a, b), a, b, r["mean_distance_rel"]))
    print(line)
    return run.returncode


if __name__ == "__main__":
    sys.exit(main())
