#!/usr/bin/env python3
"""Reads mesh files with meshio (independent of Tessa) and prints what the io
tests compare, as one JSON object keyed by file name.

Usage: read_back.py FILE...

Per file:
  points        coordinates as read
  cells         {"tetra": [[...]], "triangle": [[...]], "line": [[...]],
                "vertex": [[...]]} (the types the file has), blocks of one
                type joined; lines are the curve edges, vertex cells the
                corners (Gmsh; medit's Corners section is not a cell type for
                meshio, VTU has no corner cells)
  cell_data     {name: {type: [...]}}, joined the same way: the labels of each
                type (medit:ref, VTU "subdomain" / "patch" / "curve",
                gmsh:physical and gmsh:geometrical)
  point_data    {name: [...]}
  field_data    {name: [...]} (Gmsh physical names: [tag, dim])
  tetra_volume_min   smallest signed volume (positive for positive tetrahedra)
  triangle_sides     per triangle [label behind, label in front] of its
                     right-hand normal, found from the tetrahedra that share it
                     (0 where none); labels from the format's tetrahedron label
  directed_edges_paired   every directed triangle edge has exactly one reverse
                     (a closed, consistently oriented surface)
  enclosed_volume    sum of a . (b x c) / 6 over the triangles
  lines_on_triangles every line cell joins two vertices of one triangle (the
                     curve edges lie on the surface), when there are both
"""
import json
import sys

import meshio
import numpy as np

TET_LABEL = {".mesh": "medit:ref", ".vtu": "subdomain", ".msh": "gmsh:physical"}


def joined(mesh):
    cells, cell_data = {}, {}
    for i, block in enumerate(mesh.cells):
        cells.setdefault(block.type, []).append(np.asarray(block.data, dtype=np.int64))
        for name, arrays in mesh.cell_data.items():
            cell_data.setdefault(name, {}).setdefault(block.type, []).append(
                np.asarray(arrays[i]).reshape(len(block.data), -1)[:, 0])
    cells = {t: np.concatenate(b) for t, b in cells.items()}
    cell_data = {n: {t: np.concatenate(b) for t, b in d.items()} for n, d in cell_data.items()}
    return cells, cell_data


def triangle_sides(points, tets, tet_labels, tris):
    faces = {}
    for t, tet in enumerate(tets):
        for k in range(4):
            face = tuple(sorted(int(v) for j, v in enumerate(tet) if j != k))
            faces.setdefault(face, []).append((t, int(tet[k])))
    sides = []
    for tri in tris:
        a, b, c = points[tri[0]], points[tri[1]], points[tri[2]]
        normal = np.cross(b - a, c - a)
        behind = front = 0
        for t, apex in faces.get(tuple(sorted(int(v) for v in tri)), []):
            s = float(np.dot(normal, points[apex] - a))
            if s < 0:
                behind = int(tet_labels[t])
            elif s > 0:
                front = int(tet_labels[t])
        sides.append([behind, front])
    return sides


def surface_checks(points, tris):
    directed = {}
    for tri in tris:
        for i in range(3):
            e = (int(tri[i]), int(tri[(i + 1) % 3]))
            directed[e] = directed.get(e, 0) + 1
    paired = all(n == 1 and directed.get((b, a), 0) == 1 for (a, b), n in directed.items())
    p = points[tris]
    volume = float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)
    return paired, volume


def lines_on_triangles(lines, tris):
    edges = set()
    for tri in tris:
        for i in range(3):
            a, b = int(tri[i]), int(tri[(i + 1) % 3])
            edges.add((min(a, b), max(a, b)))
    return all((min(int(a), int(b)), max(int(a), int(b))) in edges for a, b in lines)


def describe(path):
    mesh = meshio.read(path)
    points = np.asarray(mesh.points, dtype=float)
    cells, cell_data = joined(mesh)
    out = {
        "points": points.tolist(),
        "cells": {t: c.tolist() for t, c in cells.items()},
        "cell_data": {n: {t: a.tolist() for t, a in d.items()} for n, d in cell_data.items()},
        "point_data": {n: np.asarray(a).tolist() for n, a in mesh.point_data.items()},
        "field_data": {n: np.asarray(a).tolist() for n, a in mesh.field_data.items()},
    }
    tets = cells.get("tetra")
    tris = cells.get("triangle")
    if tets is not None and len(tets):
        p = points[tets]
        vol6 = np.einsum("ij,ij->i", p[:, 1] - p[:, 0],
                         np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))
        out["tetra_volume_min"] = float(vol6.min() / 6.0)
        label = TET_LABEL.get(path[path.rfind("."):].lower())
        if tris is not None and label in cell_data:
            out["triangle_sides"] = triangle_sides(points, tets, cell_data[label]["tetra"], tris)
    if tris is not None and len(tris):
        out["directed_edges_paired"], out["enclosed_volume"] = surface_checks(points, tris)
    lines = cells.get("line")
    if lines is not None and tris is not None:
        out["lines_on_triangles"] = lines_on_triangles(lines, tris)
    return out


def main():
    print(json.dumps({path: describe(path) for path in sys.argv[1:]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
