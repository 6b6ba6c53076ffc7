// Shared by the end-to-end tests of the four optimizers (smoother_test,
// perturber_test, exuder_test, optimize_pipeline_test): the two domains, their
// meshes before and after each optimizer configuration, and the checks.
//
// The "before" of every comparison is the same mesh made with
// OptimizeOptions::none() (same seed, same criteria: the refinement is the
// same), so an optimizer must never lower the smallest dihedral angle, invert
// or flatten a tetrahedron, move a surface vertex off its surface, change the
// volume of a subdomain, open the boundary or leave the regular triangulation
// of the weighted vertices (expect_valid). Meshes are coarse, and each is made
// once per process (ctest runs every test in its own): the tests also run
// under the sanitizers.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "optimize/quality.hpp"
#include "tessa/shapes.hpp"
#include "tessa/tessa.hpp"
#include "triangulation/triangulation.hpp"

namespace tessa::optimize_test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

// How far past its time limit an optimizer may stop (one unit of work, and
// a loaded test machine).
inline constexpr double kTimeMargin = kSanitized ? 1.0 : 0.5;

// The smoothers run this many iterations at most (they would otherwise run to
// convergence, up to 1000 iterations).
inline constexpr int kSmootherIterations = 5;

// --- the two domains ---------------------------------------------------------

enum class Shape { sphere, torus_sphere };

struct Case {
  std::unique_ptr<Domain> domain;
  std::vector<ImplicitFunction> functions;  // the surfaces: f = 0
  MeshCriteria criteria;
  mutable std::optional<std::map<int, double>> reference;  // reference_volumes, once
};

inline MeshCriteria criteria(double facet_size, double facet_distance, double cell_size) {
  MeshCriteria c;
  c.facet.angle = 30;
  c.facet.size = facet_size;
  c.facet.distance = facet_distance;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = cell_size;
  return c;
}

inline double sphere_f(const Vec3& p) {
  return dot(p, p) - 1.0;
}

// The unit sphere, f = |p|^2 - 1 in a bounding sphere of radius 2, with the
// mesher tests' criteria at size s.
inline Case sphere_case(double s) {
  Case c;
  c.domain = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  c.functions = {sphere_f};
  c.criteria = criteria(s, s / 10, s);
  return c;
}

// The built-in torus_sphere multi-domain (the manual's torus and sphere;
// subdomains 1, 2, 3): the benchmark's criteria at s = 0.25 (facet size s,
// distance s / 10, cell size 2 s). Coarser meshes do not resolve the torus's
// tube outside the sphere (at s = 0.4 subdomain 1 has 6% less volume than
// the domain), and there the volume moves by more than the 1% these tests
// allow as the smoothers even out the surface.
inline Case torus_sphere_case() {
  const tessa::Shape* shape = find_shape("torus_sphere");
  Case c;
  c.domain = make_shape_domain(*shape);
  c.functions = shape->functions;
  c.criteria = criteria(0.25, 0.025, 0.5);
  return c;
}

inline const Case& get_case(Shape s) {
  static const Case sphere = sphere_case(0.2);
  static const Case torus_sphere = torus_sphere_case();
  return s == Shape::sphere ? sphere : torus_sphere;
}

inline const char* shape_name(Shape s) {
  return s == Shape::sphere ? "Sphere" : "TorusSphere";
}

// --- the optimizer configurations -------------------------------------------

enum class Config { odt, lloyd, perturb, exude, defaults, all };

inline OptimizeOptions options_for(Config k) {
  if (k == Config::defaults) return {};
  OptimizeOptions o = OptimizeOptions::none();
  o.odt.max_iteration_number = o.lloyd.max_iteration_number = kSmootherIterations;
  o.odt.enabled = k == Config::odt || k == Config::all;
  o.lloyd.enabled = k == Config::lloyd || k == Config::all;
  o.perturb.enabled = k == Config::perturb || k == Config::all;
  o.exude.enabled = k == Config::exude || k == Config::all;
  return o;
}

inline Mesh mesh_with(Shape s, const OptimizeOptions& optimize) {
  const Case& c = get_case(s);
  MeshOptions o;
  o.optimize = optimize;
  return make_mesh(*c.domain, c.criteria, o);
}

// Built once per shape (the tests of one executable run in one thread).
inline const Mesh& before(Shape s) {
  static std::map<Shape, Mesh> cache;
  auto it = cache.find(s);
  if (it == cache.end()) it = cache.emplace(s, mesh_with(s, OptimizeOptions::none())).first;
  return it->second;
}

inline const Mesh& after(Shape s, Config k) {
  static std::map<std::pair<Shape, Config>, Mesh> cache;
  auto it = cache.find({s, k});
  if (it == cache.end()) it = cache.emplace(std::pair{s, k}, mesh_with(s, options_for(k))).first;
  return it->second;
}

// --- checks -----------------------------------------------------------------

inline double det_volume(const Mesh& m, size_t i) {
  const auto& t = m.tetrahedra[i];
  const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]],
             &d = m.vertices[t[3]];
  return dot(cross(b - a, c - a), d - a) / 6.0;
}

inline void expect_consistent_arrays(const Mesh& m) {
  const size_t n = m.vertices.size();
  ASSERT_EQ(m.vertex_weight.size(), n);
  ASSERT_EQ(m.vertex_dimension.size(), n);
  ASSERT_EQ(m.vertex_index.size(), n);
  ASSERT_EQ(m.tetrahedron_subdomain.size(), m.tetrahedra.size());
  ASSERT_EQ(m.triangle_patch.size(), m.triangles.size());
  ASSERT_EQ(m.triangle_sides.size(), m.triangles.size());
  ASSERT_GT(m.tetrahedra.size(), 0u);
  for (const auto& t : m.tetrahedra)
    for (uint32_t v : t) ASSERT_LT(v, n);
  for (const auto& t : m.triangles)
    for (uint32_t v : t) ASSERT_LT(v, n);
  for (int32_t s : m.tetrahedron_subdomain) ASSERT_GE(s, 1);
}

// The smallest dihedral angle with the corners of each tetrahedron sorted
// first: the same tetrahedron gives the same value whatever the order of its
// vertices in the mesh (the standalone functions renumber them).
inline double order_free_min_dihedral(const Mesh& m) {
  double best = 180;
  for (const auto& t : m.tetrahedra) {
    std::array<Vec3, 4> p{m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]};
    std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) {
      return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
    });
    best = std::min(best, optimize::min_dihedral_angle(p[0], p[1], p[2], p[3]));
  }
  return best;
}

inline void expect_min_dihedral_not_lower(const Mesh& before, const Mesh& after) {
  // quality() measures a tetrahedron from its first corner: listed in another
  // order, the same tetrahedron's angle may differ in the last bits.
  const QualityReport qb = quality(before), qa = quality(after);
  EXPECT_GE(qa.dihedral_min, qb.dihedral_min - 1e-9);
  EXPECT_GE(order_free_min_dihedral(after), order_free_min_dihedral(before));
}

inline void expect_no_inverted_or_flat(const Mesh& m) {
  const QualityReport q = quality(m);
  EXPECT_EQ(q.inverted_tetrahedra, 0u);
  EXPECT_EQ(q.flat_tetrahedra, 0u);
  size_t bad = 0;
  for (size_t i = 0; i < m.tetrahedra.size(); ++i) bad += !(det_volume(m, i) > 0);
  EXPECT_EQ(bad, 0u) << "tetrahedra with a determinant <= 0";
}

// The first-order distance |f| / |grad f| (central differences) to the zero
// set of f.
inline double distance_estimate(const ImplicitFunction& f, const Vec3& p) {
  const double h = 1e-6;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 d{0, 0, 0};
    d[k] = h;
    g[k] = (f(p + d) - f(p - d)) / (2 * h);
  }
  return std::fabs(f(p)) / norm(g);
}

inline void expect_surface_vertices_on_surface(const Case& c, const Mesh& m) {
  const double err = c.domain->error_bound();
  size_t on_surface = 0;
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    if (m.vertex_dimension[i] != 2) continue;
    ++on_surface;
    const Vec3& p = m.vertices[i];
    if (c.functions.size() == 1) {  // the unit sphere: the exact distance
      EXPECT_LE(std::fabs(norm(p) - 1.0), err * (1 + 1e-9)) << "vertex " << i;
    } else {
      double best = INFINITY;
      for (const auto& f : c.functions) best = std::min(best, distance_estimate(f, p));
      EXPECT_LE(best, 1.5 * err) << "vertex " << i << " (" << p.x << ", " << p.y << ", " << p.z
                                 << ")";
    }
  }
  EXPECT_GT(on_surface, 0u);
}

inline std::map<int, double> volume_per_subdomain(const Mesh& m) {
  std::map<int, double> v;
  for (size_t i = 0; i < m.tetrahedra.size(); ++i)
    v[m.tetrahedron_subdomain[i]] += det_volume(m, i);
  return v;
}

// The domain's own volume per subdomain, by the midpoint rule on a 200^3 grid
// over the box of its subdomains (found on a 64^3 grid over its bbox, one
// cell wider each way); within about 0.2% here.
inline std::map<int, double> midpoint_volumes(const Domain& d, const Bbox& box, int n,
                                              Bbox* occupied) {
  const Vec3 h = (box.max - box.min) * (1.0 / n);
  std::map<int, double> v;
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 p = box.min + Vec3{(i + 0.5) * h.x, (j + 0.5) * h.y, (k + 0.5) * h.z};
        const int label = d.subdomain(p);
        if (label <= 0) continue;
        v[label] += h.x * h.y * h.z;
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
  if (occupied) *occupied = {lo - h, hi + h};
  return v;
}

inline std::map<int, double> reference_volumes(const Domain& d) {
  Bbox occupied;
  midpoint_volumes(d, d.bbox(), 64, &occupied);
  return midpoint_volumes(d, occupied, 200, nullptr);
}

// Each subdomain's volume stays within 1% of before, or, where the
// unoptimized mesh is itself that far off (its facets are chords: on
// torus+sphere the inner subdomain is 0.9% short of the domain's), it comes
// closer to the domain's volume and is within 1% of it: smoothing the
// surface restores volume, which is no label lost.
inline void expect_volumes_kept(const Case& c, const Mesh& before, const Mesh& after) {
  const auto vb = volume_per_subdomain(before), va = volume_per_subdomain(after);
  ASSERT_EQ(vb.size(), va.size());
  if (!c.reference) c.reference = reference_volumes(*c.domain);
  for (const auto& [label, volume] : vb) {
    ASSERT_TRUE(va.count(label)) << "subdomain " << label << " is gone";
    const double now = va.at(label);
    if (std::fabs(now - volume) <= 0.01 * volume) continue;
    ASSERT_TRUE(c.reference->count(label)) << "subdomain " << label;
    const double exact = c.reference->at(label);
    EXPECT_TRUE(std::fabs(now - exact) <= 0.01 * exact &&
                std::fabs(now - exact) < std::fabs(volume - exact))
        << "subdomain " << label << ": " << volume << " before, " << now << " after, " << exact
        << " in the domain";
  }
}

// Every edge of the boundary triangles (the outer side 0) is shared by
// exactly two of them.
inline void expect_boundary_closed(const Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  size_t boundary = 0;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    if (m.triangle_sides[i][1] != 0) continue;
    ++boundary;
    const auto& t = m.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  EXPECT_GT(boundary, 0u);
  size_t open = 0;
  for (const auto& [e, n] : edges) open += n != 2;
  EXPECT_EQ(open, 0u) << "boundary edges not shared by exactly two boundary triangles";
}

using Quad = std::array<uint32_t, 4>;

inline Quad sorted_quad(Quad q) {
  std::sort(q.begin(), q.end());
  return q;
}

// Every tetrahedron of the mesh is a tetrahedron of the regular
// triangulation of its weighted vertices.
inline void expect_regular(const Mesh& m) {
  triangulation::Triangulation t;
  triangulation::Context ctx;
  const auto ids = t.insert_bulk(ctx, m.vertices, m.vertex_weight, 1,
                                 triangulation::Triangulation::BulkIds::input);
  for (size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], i) << "vertex " << i << " is hidden";
  std::set<Quad> tets;
  t.for_each_finite_tet([&](triangulation::TetId c) {
    tets.insert(sorted_quad({t.vertex(c, 0), t.vertex(c, 1), t.vertex(c, 2), t.vertex(c, 3)}));
  });
  size_t missing = 0;
  for (const auto& q : m.tetrahedra) missing += !tets.count(sorted_quad(q));
  EXPECT_EQ(missing, 0u) << "mesh tetrahedra that are not regular";
}

inline bool allowed_stop(const OptimizerReport& r) {
  if (r.name == "odt" || r.name == "lloyd")
    return r.stop == OptimizeStop::converged || r.stop == OptimizeStop::iteration_limit ||
           r.stop == OptimizeStop::time_limit;
  return r.stop == OptimizeStop::bound_reached || r.stop == OptimizeStop::cannot_improve ||
         r.stop == OptimizeStop::time_limit;
}

inline void expect_sane_report(const OptimizerReport& r) {
  EXPECT_TRUE(allowed_stop(r)) << r.name << " stopped by " << to_string(r.stop);
  EXPECT_GE(r.seconds, 0) << r.name;
  EXPECT_TRUE(std::isfinite(r.seconds)) << r.name;
  EXPECT_GE(r.min_dihedral_after, r.min_dihedral_before) << r.name;
  EXPECT_GE(r.min_dihedral_before, 0) << r.name;
  EXPECT_LE(r.min_dihedral_after, 90) << r.name;
}

// Everything an optimized mesh must satisfy against its unoptimized self.
inline void expect_valid(const Case& c, const Mesh& before, const Mesh& after) {
  expect_consistent_arrays(after);
  expect_min_dihedral_not_lower(before, after);
  expect_no_inverted_or_flat(after);
  expect_surface_vertices_on_surface(c, after);
  expect_volumes_kept(c, before, after);
  expect_boundary_closed(after);
  expect_regular(after);
}

// --- time limits ------------------------------------------------------------------

// A mesh on which the optimizers without a limit take well over 0.1 s.
inline const Mesh& big_sphere() {
  static const Mesh m = [] {
    const Case& c = get_case(Shape::sphere);
    MeshOptions o;
    o.optimize = OptimizeOptions::none();
    return make_mesh(*c.domain, sphere_case(0.06).criteria, o);
  }();
  return m;
}

// Runs `run` (one standalone optimizer) with a time limit of 0.25 s to see
// that it would take longer than 0.1 s, then with 0.01 s: it must stop by
// its time limit, soon after it.
template <class Options, class Run>
void expect_time_limit_stops(Options options, Run run) {
  const Case& c = get_case(Shape::sphere);
  {
    Mesh m = big_sphere();
    options.time_limit = 0.25;
    const OptimizerReport r = run(m, *c.domain, options);
    ASSERT_GT(r.seconds, 0.1) << r.name << " is too fast on this mesh to test its time limit ("
                              << to_string(r.stop) << "): make the mesh bigger";
  }
  Mesh m = big_sphere();
  options.time_limit = 0.01;
  const OptimizerReport r = run(m, *c.domain, options);
  EXPECT_EQ(r.stop, OptimizeStop::time_limit) << r.name;
  EXPECT_LT(r.seconds, options.time_limit + kTimeMargin) << r.name;
  EXPECT_GE(r.seconds, options.time_limit) << r.name;
  expect_valid(c, big_sphere(), m);
}

}  // namespace tessa::optimize_test
