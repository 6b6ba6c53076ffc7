// Polyhedral domains (public API; implemented in src/domain): domains bounded
// by triangle surfaces, the manual's "Polyhedral Domains" sections. One model
// serves a closed surface, several nested or disjoint ones, a bounding
// surface with inner closed or open surfaces, a complex of patches with their
// subdomain pairs, and open surfaces for surface-only remeshing.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tessa/domain.hpp"
#include "tessa/surface.hpp"

namespace tessa {

// One input surface of a polyhedral domain.
struct PolyhedralSurface {
  TriangleSurface surface;
  // How messages name it ("elephant.off"); "surface N" (1-based) when empty.
  std::string name;
  // For a complex (PolyhedralInput::complex): the two subdomains this surface
  // separates, the first on the side its triangles' normals point to
  // ((b - a) x (c - a) for a triangle (a, b, c)), the second behind it; 0 is
  // outside. Ignored otherwise.
  std::pair<int, int> sides{0, 0};
  // For a complex: the same per triangle, overriding `sides` (empty: every
  // triangle has `sides`).
  std::vector<std::pair<int, int>> triangle_sides;
};

// What the surfaces mean. Subdomains are found by exact ray parity (the
// perturbed ray of geometry/triangle_tree.hpp), so orientation does not matter
// except in a complex, whose pairs are given front / back.
//
// - No bounding surface, not a complex: every closed surface bounds a solid,
//   numbered 1, 2, ... in list order; where solids nest, a point takes the
//   innermost one's number (a sphere inside a sphere: the shell is 1, the core
//   2). A surface's "solid" is where a ray from a point crosses it an odd
//   number of times, so one file holding a hollow shell (outer and inner
//   sheets) is the shell. An open surface (one with boundary edges) separates
//   nothing: its triangles are an internal patch with the subdomain it lies in
//   on both sides (0 outside every solid: surface-only remeshing).
// - A bounding surface: the same, with the bounding surface first: its
//   inside is subdomain 1, every point outside it is outside the domain, and
//   the surfaces inside it are numbered 2, 3, ... in list order.
// - A complex (`complex` true): each surface (or triangle) carries its
//   subdomain pair; the triangles that have a subdomain s on one side must
//   close up (every edge of them, merged by coordinates, met by an even
//   number), so that parity finds s.
//
// Surfaces are joined by exact coordinates: points equal in two surfaces are
// one point. They must not cross each other (a conforming complex shares
// edges, it does not cross); check_surface on their union finds crossings.
struct PolyhedralInput {
  std::vector<PolyhedralSurface> surfaces;
  // Optional; its inside is subdomain 1 (see above). Must be closed.
  std::vector<PolyhedralSurface> bounding;  // empty or one surface
  bool complex = false;
  // Strict by default: every surface must pass check_surface (exact
  // self-intersections, non-manifold edges and vertices, inconsistent
  // orientation, degenerate and duplicate triangles, coincident vertices;
  // boundary edges in a surface that must be closed: the bounding one, and
  // the others unless they lie in a bounding surface, form a complex or
  // `surface_only` says open surfaces are meant), and no two surfaces may
  // cross. false skips the checks (the caller vouches for the surfaces).
  bool check = true;
  // repair_surface on every surface first (not with triangle_sides).
  bool repair = false;
  // The domain is for a surface-only run (MeshOptions::surface_only): open
  // surfaces outside any bounding surface are what is meshed.
  bool surface_only = false;
};

// Patches: each distinct (surface, the surface's own patch id, subdomain pair)
// in the order the triangles first show it, the bounding surface first, then
// `surfaces` in order, numbered 1, 2, ...: one closed surface with one patch
// is patch 1, and an OBJ's groups or a PLY's patch property keep their order.
// patch_sides gives the pair (equal for an internal open patch). The domain
// sees every triangle: a segment that crosses a surface twice, or an open one,
// reports a crossing (Domain::crossings_follow_labels is false).
//
// Throws InputError naming the surface for: a failed check (the message of
// check_surface; for two surfaces that cross, both names and the first pair
// of triangles), no surface, an empty surface,
// points out of the supported range, a closed solid wanted where the surface
// has a boundary (a bounding surface; or, in a complex, a subdomain whose
// triangles do not close up: the edge and the subdomain are named), a
// subdomain pair with a negative label or the same label twice, sides given
// for a surface without `complex`, and more than kMaxPolyhedralSubdomains
// subdomains.
std::unique_ptr<Domain> make_polyhedral_domain(PolyhedralInput input);

inline constexpr int kMaxPolyhedralSubdomains = 65535;

}  // namespace tessa
