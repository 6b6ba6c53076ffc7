// The checks of a triangle surface before meshing: topology (boundary and
// non-manifold edges, bow-tie vertices, orientation), exact geometry
// (degenerate triangles, coincident vertices, self-intersections) and the
// one-line message of check_surface (domain layer; the polyhedral domain and
// the CLI call them).
#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "domain/surface_edges.hpp"
#include "geometry/predicates.hpp"
#include "geometry/triangle_intersection.hpp"
#include "geometry/triangle_tree.hpp"
#include "tessa/error.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace {

using domain::DisjointSets;
using domain::EdgeUse;
using domain::SurfaceTriangle;

template <typename T>
void add(SurfaceFaults<T>& faults, T item) {
  ++faults.count;
  if (faults.first.size() < SurfaceFaults<T>::kExamples) faults.first.push_back(std::move(item));
}

bool less(const SurfaceIdPair& a, const SurfaceIdPair& b) {
  return a.first < b.first || (a.first == b.first && a.second < b.second);
}

// Keeps the kExamples smallest pairs, counting all.
void add_smallest(SurfaceFaults<SurfaceIdPair>& faults, SurfaceIdPair pair) {
  ++faults.count;
  auto& v = faults.first;
  const auto it = std::lower_bound(v.begin(), v.end(), pair, less);
  if (it - v.begin() >= static_cast<std::ptrdiff_t>(SurfaceFaults<SurfaceIdPair>::kExamples))
    return;
  v.insert(it, pair);
  if (v.size() > SurfaceFaults<SurfaceIdPair>::kExamples) v.pop_back();
}

SurfaceIdPair ordered(uint32_t a, uint32_t b) {
  return a < b ? SurfaceIdPair{a, b} : SurfaceIdPair{b, a};
}

// Coordinates order for grouping equal points (finite points only: NaN has
// no order); -0.0 and 0.0 compare equal, so they group.
bool point_less(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

// The self-intersection test of two triangles given by canonical vertex ids
// (coincident vertices identified): by the number of shared vertices.
bool pair_intersects(const SurfaceTriangle& a, const SurfaceTriangle& b,
                     const std::vector<Vec3>& p) {
  auto in = [](uint32_t v, const SurfaceTriangle& f) {
    return v == f[0] || v == f[1] || v == f[2];
  };
  // a's shared corners first, then its own; b's own corners.
  std::array<uint32_t, 3> sa{}, oa{}, ob{};
  int shared = 0, own_a = 0, own_b = 0;
  for (uint32_t v : a) (in(v, b) ? sa[shared++] : oa[own_a++]) = v;
  for (uint32_t v : b) {
    if (!in(v, a)) ob[own_b++] = v;
  }
  switch (shared) {
    case 0:
      return geometry::triangles_meet(p[a[0]], p[a[1]], p[a[2]], p[b[0]], p[b[1]], p[b[2]]);
    case 1:
      return geometry::triangles_meet_beyond_vertex(p[sa[0]], p[oa[0]], p[oa[1]], p[ob[0]],
                                                    p[ob[1]]);
    case 2:
      return geometry::triangles_meet_beyond_edge(p[sa[0]], p[sa[1]], p[oa[0]], p[ob[0]]);
    default:
      return false;  // the same vertex set: a duplicate, reported as such
  }
}

std::string plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// "a, b and c".
std::string and_list(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? " and " : ", ";
    out += items[i];
  }
  return out;
}

// "N KINDS (x, y)" or, when not all are listed, "N KINDS (first: x, y, ...)".
template <typename T, typename Name>
std::string describe(const SurfaceFaults<T>& faults, const char* one, const char* many,
                     Name&& name) {
  std::string out = plural(faults.count, one, many) + " (";
  if (faults.first.size() < faults.count) out += "first: ";
  for (size_t i = 0; i < faults.first.size(); ++i) {
    if (i > 0) out += ", ";
    out += name(faults.first[i]);
  }
  return out + ")";
}

// "edge 3-7 of triangles 1, 4 and 9"; past kEdgeTriangles triangles, "edge
// 3-7 of 40 triangles (first: 1, 4, 9, 12)", so that one fan of many
// triangles on an edge keeps the line short.
constexpr size_t kEdgeTriangles = 4;
std::string edge_name(const SurfaceEdge& e) {
  std::string out = "edge " + std::to_string(e.v0) + "-" + std::to_string(e.v1) + " of ";
  std::vector<std::string> ids;
  for (size_t i = 0; i < e.triangles.size() && i < kEdgeTriangles; ++i) {
    ids.push_back(std::to_string(e.triangles[i]));
  }
  if (e.triangles.size() > kEdgeTriangles) {
    std::string first;
    for (const std::string& id : ids) first += (first.empty() ? "" : ", ") + id;
    return out + std::to_string(e.triangles.size()) + " triangles (first: " + first + ")";
  }
  return out + (ids.size() == 1 ? "triangle " : "triangles ") + and_list(ids);
}

}  // namespace

bool SurfaceDiagnosis::clean(bool need_closed) const {
  return triangle_count > 0 && bad_points.count == 0 && bad_index_triangles.count == 0 &&
         !patch_size_mismatch && bad_patch_triangles.count == 0 &&
         repeated_index_triangles.count == 0 && (!need_closed || boundary_edges.count == 0) &&
         non_manifold_edges.count == 0 && inconsistent_edges.count == 0 &&
         non_manifold_vertices.count == 0 && degenerate_triangles.count == 0 &&
         duplicate_triangles.count == 0 && coincident_vertices.count == 0 &&
         self_intersections.count == 0;
}

bool SurfaceDiagnosis::repairable() const {
  return coincident_vertices.count > 0 || repeated_index_triangles.count > 0 ||
         degenerate_triangles.count > 0 || duplicate_triangles.count > 0 ||
         inconsistent_edges.count > 0;
}

SurfaceDiagnosis diagnose_surface(const TriangleSurface& surface, bool self_intersections) {
  const std::vector<Vec3>& points = surface.points;
  const std::vector<SurfaceTriangle>& triangles = surface.triangles;
  const size_t np = points.size(), nt = triangles.size();
  domain::check_surface_size(nt, np);
  SurfaceDiagnosis d;
  d.point_count = np;
  d.triangle_count = nt;

  d.patch_size = surface.patch.size();
  d.patch_size_mismatch = d.patch_size != nt;
  if (!d.patch_size_mismatch) {
    for (size_t t = 0; t < nt; ++t) {
      if (surface.patch[t] < 1) add(d.bad_patch_triangles, static_cast<uint32_t>(t));
    }
  }

  // Which triangles the topology can use, which points are used.
  std::vector<uint8_t> usable(nt, 0), used(np, 0);
  for (size_t t = 0; t < nt; ++t) {
    const SurfaceTriangle& f = triangles[t];
    if (!domain::indices_in_range(f, np)) {
      add(d.bad_index_triangles, static_cast<uint32_t>(t));
      for (uint32_t v : f) {
        if (v < np) used[v] = 1;
      }
      continue;
    }
    for (uint32_t v : f) used[v] = 1;
    if (!domain::indices_distinct(f)) {
      add(d.repeated_index_triangles, static_cast<uint32_t>(t));
      continue;
    }
    usable[t] = 1;
  }
  std::vector<uint8_t> bad_point(np, 0);
  for (size_t v = 0; v < np; ++v) {
    if (used[v] && !geometry::in_supported_range(points[v])) {
      bad_point[v] = 1;
      add(d.bad_points, static_cast<uint32_t>(v));
    }
  }

  // Edges: one run of uses per vertex pair. Manifold edges join the corners
  // of their two triangles at each end (for the fans around each vertex).
  const std::vector<EdgeUse> uses = domain::sorted_edge_uses(triangles, usable);
  DisjointSets corners(3 * nt);
  std::vector<uint8_t> on_non_manifold_edge(np, 0), has_boundary_edge(nt, 0);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i + 1;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    const size_t k = j - i;
    // Counted, and named while fewer than kExamples are.
    auto add_edge = [&](SurfaceFaults<SurfaceEdge>& faults) {
      ++faults.count;
      if (faults.first.size() >= SurfaceFaults<SurfaceEdge>::kExamples) return;
      SurfaceEdge& e = faults.first.emplace_back(SurfaceEdge{uses[i].v0(), uses[i].v1(), {}});
      for (size_t u = i; u < j; ++u) e.triangles.push_back(uses[u].triangle);
    };
    if (k == 1) {
      add_edge(d.boundary_edges);
      has_boundary_edge[uses[i].triangle] = 1;
    } else if (k > 2) {
      add_edge(d.non_manifold_edges);
      on_non_manifold_edge[uses[i].v0()] = on_non_manifold_edge[uses[i].v1()] = 1;
    } else {
      if (uses[i].forward == uses[i + 1].forward) add_edge(d.inconsistent_edges);
      // The corner of the edge's first vertex in each triangle, and of its
      // second: corner c of triangle t is slot 3t + c.
      const EdgeUse& x = uses[i];
      const EdgeUse& y = uses[i + 1];
      const uint32_t x0 = 3 * x.triangle + x.corner, x1 = 3 * x.triangle + (x.corner + 1) % 3;
      const uint32_t y0 = 3 * y.triangle + y.corner, y1 = 3 * y.triangle + (y.corner + 1) % 3;
      // Join the corners at the same vertex.
      if (x.forward == y.forward) {
        corners.unite(x0, y0);
        corners.unite(x1, y1);
      } else {
        corners.unite(x0, y1);
        corners.unite(x1, y0);
      }
    }
    i = j;
  }

  // Fans: the corner sets at each vertex.
  std::vector<uint32_t> fans(np, 0);
  for (size_t t = 0; t < nt; ++t) {
    if (!usable[t]) continue;
    for (uint32_t c = 0; c < 3; ++c) {
      const uint32_t slot = static_cast<uint32_t>(3 * t + c);
      if (corners.find(slot) == slot) ++fans[triangles[t][c]];
    }
  }
  for (size_t v = 0; v < np; ++v) {
    if (fans[v] > 1 && !on_non_manifold_edge[v]) {
      add(d.non_manifold_vertices, static_cast<uint32_t>(v));
    }
  }

  // Exact geometry on the triangles with good points.
  std::vector<uint8_t> geometric(nt, 0);
  for (size_t t = 0; t < nt; ++t) {
    if (!usable[t]) continue;
    const SurfaceTriangle& f = triangles[t];
    if (bad_point[f[0]] || bad_point[f[1]] || bad_point[f[2]]) continue;
    if (geometry::collinear(points[f[0]], points[f[1]], points[f[2]])) {
      add(d.degenerate_triangles, static_cast<uint32_t>(t));
      continue;
    }
    geometric[t] = 1;
  }

  // Duplicates: equal sorted vertex triples.
  {
    std::vector<std::pair<SurfaceTriangle, uint32_t>> sorted;
    sorted.reserve(nt);
    for (size_t t = 0; t < nt; ++t) {
      if (!usable[t]) continue;
      SurfaceTriangle f = triangles[t];
      std::sort(f.begin(), f.end());
      sorted.emplace_back(f, static_cast<uint32_t>(t));
    }
    std::sort(sorted.begin(), sorted.end());
    std::vector<SurfaceIdPair> pairs;
    for (size_t i = 0; i < sorted.size();) {
      size_t j = i + 1;
      while (j < sorted.size() && sorted[j].first == sorted[i].first) {
        pairs.push_back({sorted[i].second, sorted[j].second});
        ++j;
      }
      i = j;
    }
    std::sort(pairs.begin(), pairs.end(), less);
    for (const SurfaceIdPair& p : pairs) add(d.duplicate_triangles, p);
  }

  // Coincident vertices: each used, finite vertex takes the smallest id with
  // its coordinates.
  std::vector<uint32_t> canonical(np);
  for (size_t v = 0; v < np; ++v) canonical[v] = static_cast<uint32_t>(v);
  {
    std::vector<uint32_t> ids;
    for (size_t v = 0; v < np; ++v) {
      if (used[v] && is_finite(points[v])) ids.push_back(static_cast<uint32_t>(v));
    }
    std::sort(ids.begin(), ids.end(), [&](uint32_t a, uint32_t b) {
      return point_less(points[a], points[b]) || (points[a] == points[b] && a < b);
    });
    std::vector<SurfaceIdPair> pairs;
    for (size_t i = 0; i < ids.size();) {
      size_t j = i + 1;
      while (j < ids.size() && points[ids[j]] == points[ids[i]]) {
        canonical[ids[j]] = ids[i];
        pairs.push_back({ids[i], ids[j]});
        ++j;
      }
      i = j;
    }
    std::sort(pairs.begin(), pairs.end(), less);
    for (const SurfaceIdPair& p : pairs) add(d.coincident_vertices, p);
  }

  // Components through shared vertices.
  {
    DisjointSets sets(np);
    for (size_t t = 0; t < nt; ++t) {
      if (!usable[t]) continue;
      sets.unite(triangles[t][0], triangles[t][1]);
      sets.unite(triangles[t][0], triangles[t][2]);
    }
    std::vector<uint32_t> index(np, UINT32_MAX);
    for (size_t t = 0; t < nt; ++t) {
      if (!usable[t]) continue;
      const SurfaceTriangle& f = triangles[t];
      const uint32_t root = sets.find(f[0]);
      if (index[root] == UINT32_MAX) {
        index[root] = static_cast<uint32_t>(d.components.size());
        d.components.push_back({static_cast<uint32_t>(t), 0, true, 0.0});
      }
      SurfaceComponent& c = d.components[index[root]];
      ++c.triangle_count;
      if (has_boundary_edge[t]) c.closed = false;
      // Relative to the component's first vertex, which keeps the products
      // small for a part far from the origin.
      const Vec3 o = points[triangles[c.first_triangle][0]];
      c.signed_volume += dot(points[f[0]] - o, cross(points[f[1]] - o, points[f[2]] - o)) / 6.0;
    }
  }

  if (!self_intersections) return d;
  d.self_intersections_checked = true;
  // The candidates: non-degenerate triangles with good points, on canonical
  // vertex ids; a tree over them gives the pairs whose boxes meet.
  std::vector<uint32_t> ids;
  std::vector<SurfaceTriangle> subset;
  for (size_t t = 0; t < nt; ++t) {
    if (!geometric[t]) continue;
    const SurfaceTriangle& f = triangles[t];
    ids.push_back(static_cast<uint32_t>(t));
    subset.push_back({canonical[f[0]], canonical[f[1]], canonical[f[2]]});
  }
  std::vector<Vec3> tree_points = points;
  for (Vec3& p : tree_points) {
    if (!geometry::in_supported_range(p)) p = Vec3{};  // used by no candidate
  }
  const std::vector<SurfaceTriangle> candidates = subset;
  const geometry::TriangleTree tree(tree_points, std::move(subset));
  tree.for_each_overlapping_pair([&](uint32_t i, uint32_t j) {
    if (pair_intersects(candidates[i], candidates[j], tree_points)) {
      add_smallest(d.self_intersections, ordered(ids[i], ids[j]));
    }
  });
  return d;
}

std::string describe_faults(const SurfaceDiagnosis& d, bool need_closed) {
  if (d.triangle_count == 0) return "no triangles";
  std::vector<std::string> parts;
  auto id = [](const char* what) {
    return [what](uint32_t v) { return std::string(what) + " " + std::to_string(v); };
  };
  auto pair = [](const char* what) {
    return [what](const SurfaceIdPair& p) {
      return std::string(what) + " " + std::to_string(p.first) + " and " + std::to_string(p.second);
    };
  };
  if (d.bad_points.count > 0) {
    parts.push_back(describe(d.bad_points, "point not finite or out of range",
                             "points not finite or out of range",
                             [](uint32_t v) { return "point " + std::to_string(v); }));
  }
  if (d.bad_index_triangles.count > 0) {
    const std::string below =
        " with a vertex index not below the " + std::to_string(d.point_count) + " points";
    parts.push_back(describe(d.bad_index_triangles, ("triangle" + below).c_str(),
                             ("triangles" + below).c_str(), id("triangle")));
  }
  if (d.patch_size_mismatch) {
    parts.push_back(plural(d.patch_size, "patch", "patches") + " for " +
                    plural(d.triangle_count, "triangle", "triangles"));
  }
  if (d.bad_patch_triangles.count > 0) {
    parts.push_back(describe(d.bad_patch_triangles, "triangle with a patch below 1",
                             "triangles with a patch below 1", id("triangle")));
  }
  if (need_closed && d.boundary_edges.count > 0) {
    parts.push_back("not closed: " +
                    describe(d.boundary_edges, "boundary edge", "boundary edges", edge_name));
  }
  if (d.non_manifold_edges.count > 0) {
    parts.push_back(
        describe(d.non_manifold_edges, "non-manifold edge", "non-manifold edges", edge_name));
  }
  if (d.non_manifold_vertices.count > 0) {
    parts.push_back(describe(d.non_manifold_vertices, "non-manifold vertex",
                             "non-manifold vertices", id("vertex")));
  }
  if (d.inconsistent_edges.count > 0) {
    parts.push_back(describe(d.inconsistent_edges, "inconsistently oriented edge",
                             "inconsistently oriented edges", edge_name));
  }
  if (d.repeated_index_triangles.count > 0) {
    parts.push_back(describe(d.repeated_index_triangles, "triangle with a repeated vertex",
                             "triangles with a repeated vertex", id("triangle")));
  }
  if (d.degenerate_triangles.count > 0) {
    parts.push_back(describe(d.degenerate_triangles, "degenerate triangle", "degenerate triangles",
                             id("triangle")));
  }
  if (d.duplicate_triangles.count > 0) {
    parts.push_back(describe(d.duplicate_triangles, "duplicate triangle", "duplicate triangles",
                             [](const SurfaceIdPair& p) {
                               return "triangle " + std::to_string(p.second) + " repeats " +
                                      std::to_string(p.first);
                             }));
  }
  if (d.coincident_vertices.count > 0) {
    parts.push_back(describe(d.coincident_vertices, "coincident vertex", "coincident vertices",
                             pair("vertices")));
  }
  if (d.self_intersections.count > 0) {
    parts.push_back(describe(d.self_intersections, "self-intersection", "self-intersections",
                             pair("triangles")));
  }
  if (parts.empty()) return {};
  std::vector<std::string> actions;
  if (d.coincident_vertices.count > 0) actions.emplace_back("merge coincident vertices");
  if (d.degenerate_triangles.count + d.repeated_index_triangles.count > 0) {
    actions.emplace_back("drop degenerate triangles");
  }
  if (d.duplicate_triangles.count > 0) actions.emplace_back("drop duplicate triangles");
  if (d.inconsistent_edges.count > 0) actions.emplace_back("orient consistently");
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  if (!actions.empty()) out += "; repair would " + and_list(actions);
  return out;
}

void check_surface(const TriangleSurface& surface, const std::string& name, bool need_closed) {
  const std::string faults = describe_faults(diagnose_surface(surface, true), need_closed);
  if (!faults.empty()) throw InputError("'" + name + "': " + faults);
}

}  // namespace tessa
