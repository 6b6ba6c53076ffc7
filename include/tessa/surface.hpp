// Triangle surfaces read from files (public API; implemented in src/io): the
// input of the polyhedral domains. Plain arrays, so that a binding can hand
// them over as they are (numpy arrays of shape (n, 3)).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tessa/vec3.hpp"

namespace tessa {

// Points, triangles as 0-based indices into `points`, and one patch per
// triangle (>= 1). A reader returns the triangles as the file turns them, with
// no triangle that repeats a vertex index; it does not check manifoldness,
// orientation or self-intersections. Points no triangle uses are kept.
struct TriangleSurface {
  std::vector<Vec3> points;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<int> patch;  // per triangle, >= 1
};

// Reads the surface in the format its extension names (case-insensitive):
// .off, .stl, .obj, .ply, with the reader below. Every reader throws
// InputError with one line, "cannot read 'PATH': " followed, for the content,
// by "line N: " (text) and the record, 1-based, where there is one ("face 3
// of 12: ", "facet 2: ", "triangle 7 of 20: " in binary STL), then what is
// wrong: the file cannot be opened or read, is empty, has a bad header or
// counts that the file is too small to hold, ends early, has a bad number, an
// index out of range, a non-finite coordinate, a face with fewer than 3
// vertices or a triangle that repeats a vertex index (after the fan
// triangulation below). An unknown extension is an InputError too. A file
// with no triangles is no error: the surface is then empty.
TriangleSurface read_surface(const std::string& path);

// The surfaces as one: points and triangles in order, each surface's indices
// moved past the points before it, patches as they were.
TriangleSurface join_surfaces(const std::vector<TriangleSurface>& surfaces);

// OFF, ASCII: the header `OFF` (or `COFF`, `NOFF`, `CNOFF`: whatever follows
// a vertex's three coordinates or a face's indices on its line, colours or
// normals, is ignored), then the vertex, face and edge counts, the vertices
// (x y z) and the faces (k, then k 0-based vertex indices), `#` starting a
// comment to the end of the line. A face of k > 3 vertices v0 ... v(k-1) is
// fan-triangulated: (v0, vi, vi+1) for i = 1 .. k-2, in that order. Patch 1
// for every triangle. Binary OFF is refused.
TriangleSurface read_off(const std::string& path);

// STL, ASCII or binary. A file is ASCII when it starts with "solid" (after
// white space) and is text (no control byte other than white space; a binary
// file's count and floats always have some); any other file is binary, and
// must be exactly 84 + 50 n bytes, n the little-endian count at byte 80.
// Corners with bitwise-equal coordinates (-0.0 and 0.0 counting as
// equal) become one point, numbered in order of first appearance; the facet
// normals are ignored. Patches: binary, 1 for every triangle (the attribute
// bytes are ignored); ASCII, the number of the `solid ... endsolid` block the
// facet is in, from 1. An ASCII facet has exactly three vertices. A facet
// with two equal corners (a needle or a point) is an error, as in every
// reader. Binary coordinates are floats, widened exactly to double.
TriangleSurface read_stl(const std::string& path);

// Wavefront OBJ: `v x y z` (further numbers, w or a colour, are ignored) and
// `f` with 3 or more vertices, each `v`, `v/vt`, `v//vn` or `v/vt/vn`, only
// v used: 1-based, or negative counting back from the last vertex read so
// far (-1 is that vertex); a vertex must be defined before a face uses it.
// Faces are fan-triangulated as in read_off. Patches come from `g` (the rest
// of the line names the group) or from `usemtl` (the material): each name is
// numbered from 1 in the order the faces first use it, faces before any `g`
// (or `usemtl`) forming a group of their own. When the file has both, the
// statement that names more distinct patches wins, `g` on a tie; with
// neither, every triangle has patch 1. `#` starts a comment; every other
// statement (vt, vn, o, s, mtllib, l, p, ...) is ignored. A line ending in a
// backslash is not joined to the next.
TriangleSurface read_obj(const std::string& path);

// PLY (format ascii, binary_little_endian or binary_big_endian 1.0). The
// `vertex` element needs properties x, y, z (any scalar type; float or double
// in practice), the `face` element a list property `vertex_indices` (or
// `vertex_index`) with any integer count and index types; indices are
// 0-based. Every other property and element is skipped by its declared type.
// The patch is the first integer scalar face property named `patch`,
// `label` or `region`, in that order of preference; a value <= 0 becomes 1
// (as read_medit does with subdomain references), and a value above
// 2147483647 is an error; without such a property every triangle has patch 1.
// Faces are fan-triangulated as in read_off, each triangle keeping its face's
// patch. Element counts are checked against the file size before anything is
// read, errors in the data name the element ("face 3 of 12: ...") and, for
// ASCII, the line.
TriangleSurface read_ply(const std::string& path);

// ---- Robust mode and distance to the input (src/domain/robust_surface.cpp,
// src/domain/surface_distance.cpp; docs/surfaces.md) ----

class Domain;  // tessa/domain.hpp
struct Mesh;   // tessa/mesh.hpp

// The solid of a bad surface (open, self-intersecting, non-manifold, a soup
// of overlapping pieces): the points where the generalized winding number
// w(p), the sum of the triangles' signed solid angles over 4 pi (Jacobson,
// Kavan & Sorkine-Hornung 2013), exceeds 1/2; evaluated with the
// hierarchical approximation of Barill et al. 2018 (error a few 1e-3 in w
// near the surface, far less away from it). Triangles should be oriented
// consistently outwards (right-hand normals out of the solid); a surface
// oriented inwards gives w = -1 inside and an empty domain. The implicit
// domain f(p) = 1/2 - w(p) of make_implicit_domain (subdomain 1, patch 1)
// over the sphere around the box of the triangles' corners, its radius the
// box's half diagonal enlarged by 10%; relative_error as there. Points no
// triangle uses are ignored; patches are not kept (one patch). Throws
// InputError for a surface without triangles, or whose triangles all have
// collinear corners, or with a bad index or coordinate (naming it).
std::unique_ptr<Domain> make_robust_surface_domain(const TriangleSurface& surface,
                                                   double relative_error = 1e-3);

// Two-sided distance between a mesh's surface triangles (Mesh::triangles,
// boundary and interface ones) and a triangle surface: each side's sample
// points (every corner, and `samples_per_triangle` fixed points inside each
// triangle, the first one its centroid) against the nearest point of the
// other side's triangles. The maxima are the one-sided Hausdorff distances as
// the samples see them (lower bounds that tighten with more samples); the
// mean is over the mesh's inner samples, each triangle weighted by its area.
struct SurfaceDistance {
  double mesh_to_surface = 0, surface_to_mesh = 0;  // max over the samples
  double mean_mesh_to_surface = 0;
  double hausdorff() const {
    return mesh_to_surface > surface_to_mesh ? mesh_to_surface : surface_to_mesh;
  }
};
// Throws InputError for a mesh or a surface without triangles, an index out
// of range, or samples_per_triangle below 1.
SurfaceDistance surface_distance(const Mesh& mesh, const TriangleSurface& surface,
                                 int samples_per_triangle = 6);

// ---------------------------------------------------------------------------
// Checks and repair before meshing (implemented in src/domain/surface_check.cpp
// and surface_repair.cpp; docs/surfaces.md, "Checks and repair").

// How many faults of one kind a diagnosis found, and the first few of them
// (the smallest, in the order of the ids that name them).
template <typename T>
struct SurfaceFaults {
  static constexpr size_t kExamples = 5;
  size_t count = 0;
  std::vector<T> first;  // at most kExamples
};

// An edge by its vertices (v0 < v1) and the triangles using it, ascending.
struct SurfaceEdge {
  uint32_t v0 = 0, v1 = 0;
  std::vector<uint32_t> triangles;
};

// Two ids of one kind (triangles or vertices), first < second.
struct SurfaceIdPair {
  uint32_t first = 0, second = 0;
  friend bool operator==(const SurfaceIdPair&, const SurfaceIdPair&) = default;
};

// A set of triangles connected through shared vertices (of the triangles with
// in-range, distinct indices): its smallest triangle
// id, its number of triangles, whether it is closed (no boundary edge), and
// its signed volume (sum over its triangles of det[a, b, c] / 6 relative to
// its first vertex, in double: positive when a closed, consistently oriented
// component faces outward; meaningless for an open one).
struct SurfaceComponent {
  uint32_t first_triangle = 0;
  uint32_t triangle_count = 0;
  bool closed = false;
  double signed_volume = 0.0;
};

// Everything diagnose_surface found. Vertex and triangle ids are 0-based
// indices into the surface's points and triangles.
struct SurfaceDiagnosis {
  size_t point_count = 0, triangle_count = 0;
  // Points used by a triangle that are not finite or outside the exact
  // predicates' range (|x| <= 2^120 and, when x != 0, |x| >= 2^-120).
  SurfaceFaults<uint32_t> bad_points;
  // Triangles with a vertex index >= point_count.
  SurfaceFaults<uint32_t> bad_index_triangles;
  // The patch array: its size when it is not one value per triangle (then
  // the patches are not checked further), and the triangles whose patch is
  // below 1.
  bool patch_size_mismatch = false;
  size_t patch_size = 0;
  SurfaceFaults<uint32_t> bad_patch_triangles;
  // Triangles repeating a vertex index (the readers never return one).
  SurfaceFaults<uint32_t> repeated_index_triangles;
  // The edges of the other triangles: used by exactly one triangle, by more
  // than two, and by two that traverse it in the same direction.
  SurfaceFaults<SurfaceEdge> boundary_edges;
  SurfaceFaults<SurfaceEdge> non_manifold_edges;
  SurfaceFaults<SurfaceEdge> inconsistent_edges;
  // Vertices on no non-manifold edge whose triangles form more than one fan
  // through edges used by two triangles (a bow-tie).
  SurfaceFaults<uint32_t> non_manifold_vertices;
  // Triangles with three exactly collinear corners (distinct indices).
  SurfaceFaults<uint32_t> degenerate_triangles;
  // A triangle with the vertex set of an earlier one: (earlier, later).
  SurfaceFaults<SurfaceIdPair> duplicate_triangles;
  // A vertex used by a triangle with exactly the coordinates of a smaller
  // one (-0.0 == 0.0): (smaller, larger). Unused points are not compared.
  SurfaceFaults<SurfaceIdPair> coincident_vertices;
  // Pairs of triangles that meet other than in their shared vertices or
  // edge, vertices being shared when they are the same or coincident.
  // Degenerate, repeated-index and duplicate pairs are not tested here (they
  // are faults of their own), nor triangles on a bad point or index.
  bool self_intersections_checked = false;
  SurfaceFaults<SurfaceIdPair> self_intersections;
  // Ordered by their smallest triangle id.
  std::vector<SurfaceComponent> components;

  // No fault (boundary edges allowed unless need_closed); false for a surface
  // without triangles.
  bool clean(bool need_closed) const;
  // True when a fault repair_surface fixes was found (coincident vertices,
  // repeated indices, degenerate or duplicate triangles, inconsistent
  // orientation).
  bool repairable() const;
};

// Diagnoses the surface (any TriangleSurface: a hand-built one may break the
// readers' promises). Exact: collinearity and intersections are decided with
// the exact predicates. self_intersections = false skips that search (the
// only part that is not linear in the size, O(n log n) in practice). A bad
// surface is no error: only LimitError past 2^30 triangles or 2^32 points.
SurfaceDiagnosis diagnose_surface(const TriangleSurface& surface, bool self_intersections = true);

// The faults of a diagnosis as text: "; "-separated kinds, each with its count
// and first few examples, e.g. "not closed: 2 boundary edges (edge 3-7 of
// triangle 5, edge 7-9 of triangle 6); 1 self-intersection (triangles 4 and
// 90)", then, when some are repairable, "; repair would merge coincident
// vertices, drop degenerate triangles, drop duplicate triangles and orient
// consistently" (the actions that apply). Boundary edges count only when
// need_closed. Empty when clean; "no triangles" for an empty surface.
std::string describe_faults(const SurfaceDiagnosis& diagnosis, bool need_closed);

// Throws InputError with one line, "'NAME': " and the faults of
// diagnose_surface (describe_faults), when the surface has any; "'NAME': no
// triangles" for an empty one. need_closed = false accepts boundary edges
// (an open surface, meshed as an internal patch); everything else counts.
void check_surface(const TriangleSurface& surface, const std::string& name, bool need_closed);

// What repair_surface changed.
struct SurfaceRepair {
  size_t merged_vertices = 0;      // vertex ids replaced by a coincident one
  size_t dropped_degenerate = 0;   // collinear or repeated corners after merging
  size_t dropped_duplicates = 0;   // same vertex set as an earlier triangle
  size_t flipped_triangles = 0;    // orientation reversed
  size_t oriented_components = 0;  // pieces oriented (see repair_surface)
  size_t unorientable_components = 0;
  std::vector<uint32_t> unorientable_first;  // first few: a triangle of each (new ids)

  bool changed() const {
    return merged_vertices + dropped_degenerate + dropped_duplicates + flipped_triangles > 0;
  }
  // One line: "merged 2 vertices, dropped 1 degenerate triangle, flipped 4
  // triangles", "nothing to repair", and "; 1 piece could not be oriented
  // (triangle 7)" when one could not.
  std::string summary() const;
};

// Repairs what can be repaired without moving a point, in this order:
// 1. every triangle's vertex with exactly the coordinates of a smaller vertex
//    id used by some triangle takes that id (-0.0 == 0.0); points are kept
//    (merged and unused ones stay in `points`, so ids do not move);
// 2. triangles with a repeated vertex or exactly collinear corners are dropped,
//    then every triangle with the vertex set of an earlier one; the others
//    keep their order and patch;
// 3. each piece (triangles connected through edges used by exactly two
//    triangles) is oriented consistently by a breadth-first walk from its
//    smallest triangle: outward (positive signed volume) when the piece is
//    closed (each of its edges used by two of its triangles), as its smallest
//    triangle is when open. A piece that cannot be oriented (a Möbius strip)
//    is left as it is and counted. Each closed piece is turned outward on its
//    own: a cavity's surface then faces into the solid around it.
// Triangles with a bad index or point are left alone. Self-intersections,
// non-manifold edges and vertices and boundary edges are never "fixed":
// check_surface still reports them after the repair.
SurfaceRepair repair_surface(TriangleSurface& surface);

}  // namespace tessa
