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

}  // namespace tessa
