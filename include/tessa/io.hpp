// Writers and the quality report (public API; implemented in src/io).
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "tessa/mesh.hpp"
#include "tessa/surface.hpp"

namespace tessa {

// Writes the mesh in the format its extension names (case-insensitive):
// .mesh (medit ASCII, version 2), .vtu (VTK XML, inline base64 binary), .msh
// (Gmsh 4.1 ASCII), .off (the boundary surface only, oriented outward).
// Labels travel with the elements: medit references (curve edges in Edges,
// the vertices of dimension 0 listed in Corners), VTU cell data "subdomain",
// "patch" and, with curve edges (line cells), "curve" (point data
// "dimension", "feature_index"), Gmsh physical groups "subdomain_N" /
// "patch_N" / "curve_N" / "corner_N" (one point entity per corner); OFF has
// neither curves nor corners. Numbers are written so that they read back
// exactly. Throws InputError naming the path for an unknown extension, a file
// that cannot be written or an inconsistent mesh (array sizes, vertex indices
// out of range, an edge with equal ends, non-finite coordinates).
void write_mesh(const std::string& path, const Mesh& mesh);
void write_medit(const std::string& path, const Mesh& mesh);
void write_vtu(const std::string& path, const Mesh& mesh);
void write_msh(const std::string& path, const Mesh& mesh);
void write_off(const std::string& path, const Mesh& mesh);

// Reads a medit .mesh file (ASCII; as write_medit writes it, and the common
// subset other tools write: Vertices, Edges, Triangles, Tetrahedra with
// references, and Corners; the other well-known sections (Normals, Ridges,
// ...) are skipped, an unknown keyword is an error; docs/formats.md has the
// list). Tetrahedra keep their reference as subdomain (a reference <= 0
// becomes 1), triangles theirs as patch, edges theirs as curve, and the
// triangle sides are recovered from the tetrahedra on each side. A vertex
// gets its dimension from the first of these that lists it: Corners (0, its
// reference as index), an edge (1, the edge's curve as index; the smallest
// curve when its edges have several), a triangle (2, its reference), none (3,
// its reference, or when that is 0 the subdomain of a tetrahedron around it).
// So in a file with Edges but no Corners, as other tools write them, the edge
// vertices are curve vertices. Weights are 0 (medit has no place for them).
// Tetrahedra are reoriented positively. Throws InputError naming the path and
// the line for an unreadable file, a malformed or truncated section, an index
// out of range, a non-finite coordinate or an edge or tetrahedron with a
// repeated vertex.
Mesh read_medit(const std::string& path);

// Shape quality of the tetrahedra. Angle and ratio figures are NaN when the
// mesh has no tetrahedra; radius_edge_max is +infinity when a tetrahedron is
// degenerate (flat, or with coincident corners), and radius_edge_mean is
// taken over the tetrahedra whose ratio is finite.
struct QualityReport {
  size_t vertices = 0, tetrahedra = 0, surface_triangles = 0;
  double dihedral_min = 0, dihedral_max = 0;         // degrees, over all six angles
  double radius_edge_max = 0, radius_edge_mean = 0;  // circumradius / shortest edge
  double share_dihedral_below_10 = 0;  // fraction of tetrahedra whose smallest angle is < 10
  std::array<size_t, 18> dihedral_histogram{};  // all six angles, 10-degree bins over [0, 180]
  size_t inverted_tetrahedra = 0, flat_tetrahedra = 0;  // orient3d < 0, == 0 (exact)
};
QualityReport quality(const Mesh& mesh);

// One JSON object: counts, quality, stop reason, timings per stage and element
// counts per label: vertices, tetrahedra, surface_triangles (boundary_triangles
// and interface_triangles split it), dihedral_min, dihedral_max,
// radius_edge_max, radius_edge_mean, share_dihedral_below_10,
// dihedral_histogram, inverted_tetrahedra, flat_tetrahedra, volume,
// curve_edges, corners (vertices of dimension 0), stop_reason,
// initialize_seconds, protect_seconds, refine_seconds, optimize_seconds,
// extract_seconds, total_seconds, refinement (the RefinementStats counts by
// name), optimizers (one object per entry of mesh.optimization, in order:
// name, stop, seconds, iterations, moves, min_dihedral_before,
// min_dihedral_after), subdomains {"label": tetrahedra}, patches {"label":
// triangles}; with a distance, surface_distance {hausdorff, mesh_to_surface,
// surface_to_mesh, mean_mesh_to_surface, hausdorff_relative (to `diagonal`,
// the input's box diagonal)}. Non-finite numbers are written as null. No
// trailing newline.
std::string stats_json(const Mesh& mesh, const SurfaceDistance* distance = nullptr,
                       double diagonal = 1.0);

}  // namespace tessa
