// End-to-end tests of the four optimizers (ODT, Lloyd, perturber, exuder),
// alone and combined, through make_mesh and the standalone functions. The
// "before" of every comparison is the same mesh made with
// OptimizeOptions::none() (same seed, same criteria: the refinement is the
// same), so an optimizer must never lower the smallest dihedral angle, invert
// or flatten a tetrahedron, move a surface vertex off its surface, change the
// volume of a subdomain, open the boundary or leave the regular triangulation
// of the weighted vertices. Reports, determinism, time limits, the sliver
// bound and parameter errors are checked too. Meshes are coarse, and each
// is made once per process (ctest runs every test in its own): the file also
// runs under the sanitizers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numbers>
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

namespace tessa {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// How far past its time limit an optimizer may stop (one unit of work, and
// a loaded test machine).
constexpr double kTimeMargin = kSanitized ? 1.0 : 0.5;

// The smoothers run this many iterations at most (they would otherwise run to
// convergence, up to 1000 iterations).
constexpr int kSmootherIterations = 5;

// --- the two domains ---------------------------------------------------------

enum class Shape { sphere, torus_sphere };

struct Case {
  std::unique_ptr<Domain> domain;
  std::vector<ImplicitFunction> functions;  // the surfaces: f = 0
  MeshCriteria criteria;
  mutable std::optional<std::map<int, double>> reference;  // reference_volumes, once
};

MeshCriteria criteria(double facet_size, double facet_distance, double cell_size) {
  MeshCriteria c;
  c.facet.angle = 30;
  c.facet.size = facet_size;
  c.facet.distance = facet_distance;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = cell_size;
  return c;
}

double sphere_f(const Vec3& p) {
  return dot(p, p) - 1.0;
}

// The unit sphere, f = |p|^2 - 1 in a bounding sphere of radius 2, with the
// mesher tests' criteria at size s.
Case sphere_case(double s) {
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
Case torus_sphere_case() {
  const tessa::Shape* shape = find_shape("torus_sphere");
  Case c;
  c.domain = make_shape_domain(*shape);
  c.functions = shape->functions;
  c.criteria = criteria(0.25, 0.025, 0.5);
  return c;
}

const Case& get_case(Shape s) {
  static const Case sphere = sphere_case(0.2);
  static const Case torus_sphere = torus_sphere_case();
  return s == Shape::sphere ? sphere : torus_sphere;
}

// --- the optimizer configurations -------------------------------------------

enum class Config { odt, lloyd, perturb, exude, defaults, all };

OptimizeOptions options_for(Config k) {
  if (k == Config::defaults) return {};
  OptimizeOptions o = OptimizeOptions::none();
  o.odt.max_iteration_number = o.lloyd.max_iteration_number = kSmootherIterations;
  o.odt.enabled = k == Config::odt || k == Config::all;
  o.lloyd.enabled = k == Config::lloyd || k == Config::all;
  o.perturb.enabled = k == Config::perturb || k == Config::all;
  o.exude.enabled = k == Config::exude || k == Config::all;
  return o;
}

// The names of the enabled optimizers in the order they must run.
std::vector<std::string> enabled_names(const OptimizeOptions& o) {
  std::vector<std::string> n;
  if (o.odt.enabled) n.push_back("odt");
  if (o.lloyd.enabled) n.push_back("lloyd");
  if (o.perturb.enabled && o.exude.enabled && o.exude.pre_exude) n.push_back("pre-exude");
  if (o.perturb.enabled) n.push_back("perturb");
  if (o.exude.enabled) n.push_back("exude");
  return n;
}

Mesh mesh_with(Shape s, const OptimizeOptions& optimize) {
  const Case& c = get_case(s);
  MeshOptions o;
  o.optimize = optimize;
  return make_mesh(*c.domain, c.criteria, o);
}

// Built once per shape (the tests of one executable run in one thread).
const Mesh& before(Shape s) {
  static std::map<Shape, Mesh> cache;
  auto it = cache.find(s);
  if (it == cache.end()) it = cache.emplace(s, mesh_with(s, OptimizeOptions::none())).first;
  return it->second;
}

const Mesh& after(Shape s, Config k) {
  static std::map<std::pair<Shape, Config>, Mesh> cache;
  auto it = cache.find({s, k});
  if (it == cache.end()) it = cache.emplace(std::pair{s, k}, mesh_with(s, options_for(k))).first;
  return it->second;
}

// --- checks -----------------------------------------------------------------

double det_volume(const Mesh& m, size_t i) {
  const auto& t = m.tetrahedra[i];
  const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]],
             &d = m.vertices[t[3]];
  return dot(cross(b - a, c - a), d - a) / 6.0;
}

void expect_consistent_arrays(const Mesh& m) {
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
double order_free_min_dihedral(const Mesh& m) {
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

void expect_min_dihedral_not_lower(const Mesh& before, const Mesh& after) {
  // quality() measures a tetrahedron from its first corner: listed in another
  // order, the same tetrahedron's angle may differ in the last bits.
  const QualityReport qb = quality(before), qa = quality(after);
  EXPECT_GE(qa.dihedral_min, qb.dihedral_min - 1e-9);
  EXPECT_GE(order_free_min_dihedral(after), order_free_min_dihedral(before));
}

void expect_no_inverted_or_flat(const Mesh& m) {
  const QualityReport q = quality(m);
  EXPECT_EQ(q.inverted_tetrahedra, 0u);
  EXPECT_EQ(q.flat_tetrahedra, 0u);
  size_t bad = 0;
  for (size_t i = 0; i < m.tetrahedra.size(); ++i) bad += !(det_volume(m, i) > 0);
  EXPECT_EQ(bad, 0u) << "tetrahedra with a determinant <= 0";
}

// The first-order distance |f| / |grad f| (central differences) to the zero
// set of f.
double distance_estimate(const ImplicitFunction& f, const Vec3& p) {
  const double h = 1e-6;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 d{0, 0, 0};
    d[k] = h;
    g[k] = (f(p + d) - f(p - d)) / (2 * h);
  }
  return std::fabs(f(p)) / norm(g);
}

void expect_surface_vertices_on_surface(const Case& c, const Mesh& m) {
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

std::map<int, double> volume_per_subdomain(const Mesh& m) {
  std::map<int, double> v;
  for (size_t i = 0; i < m.tetrahedra.size(); ++i)
    v[m.tetrahedron_subdomain[i]] += det_volume(m, i);
  return v;
}

// The domain's own volume per subdomain, by the midpoint rule on a 200^3 grid
// over the box of its subdomains (found on a 64^3 grid over its bbox, one
// cell wider each way); within about 0.2% here.
std::map<int, double> midpoint_volumes(const Domain& d, const Bbox& box, int n, Bbox* occupied) {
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

std::map<int, double> reference_volumes(const Domain& d) {
  Bbox occupied;
  midpoint_volumes(d, d.bbox(), 64, &occupied);
  return midpoint_volumes(d, occupied, 200, nullptr);
}

// Each subdomain's volume stays within 1% of before, or, where the
// unoptimized mesh is itself that far off (its facets are chords: on
// torus+sphere the inner subdomain is 0.9% short of the domain's), it comes
// closer to the domain's volume and is within 1% of it: smoothing the
// surface restores volume, which is no label lost.
void expect_volumes_kept(const Case& c, const Mesh& before, const Mesh& after) {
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
void expect_boundary_closed(const Mesh& m) {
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

Quad sorted_quad(Quad q) {
  std::sort(q.begin(), q.end());
  return q;
}

// Every tetrahedron of the mesh is a tetrahedron of the regular
// triangulation of its weighted vertices.
void expect_regular(const Mesh& m) {
  triangulation::Triangulation t;
  const auto ids =
      t.insert_bulk(m.vertices, m.vertex_weight, 1, triangulation::Triangulation::BulkIds::input);
  for (size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], i) << "vertex " << i << " is hidden";
  std::set<Quad> tets;
  t.for_each_finite_tet([&](triangulation::TetId c) {
    tets.insert(sorted_quad({t.vertex(c, 0), t.vertex(c, 1), t.vertex(c, 2), t.vertex(c, 3)}));
  });
  size_t missing = 0;
  for (const auto& q : m.tetrahedra) missing += !tets.count(sorted_quad(q));
  EXPECT_EQ(missing, 0u) << "mesh tetrahedra that are not regular";
}

bool allowed_stop(const OptimizerReport& r) {
  if (r.name == "odt" || r.name == "lloyd")
    return r.stop == OptimizeStop::converged || r.stop == OptimizeStop::iteration_limit ||
           r.stop == OptimizeStop::time_limit;
  return r.stop == OptimizeStop::bound_reached || r.stop == OptimizeStop::cannot_improve ||
         r.stop == OptimizeStop::time_limit;
}

void expect_sane_report(const OptimizerReport& r) {
  EXPECT_TRUE(allowed_stop(r)) << r.name << " stopped by " << to_string(r.stop);
  EXPECT_GE(r.seconds, 0) << r.name;
  EXPECT_TRUE(std::isfinite(r.seconds)) << r.name;
  EXPECT_GE(r.min_dihedral_after, r.min_dihedral_before) << r.name;
  EXPECT_GE(r.min_dihedral_before, 0) << r.name;
  EXPECT_LE(r.min_dihedral_after, 90) << r.name;
}

// Everything an optimized mesh must satisfy against its unoptimized self.
void expect_valid(const Case& c, const Mesh& before, const Mesh& after) {
  expect_consistent_arrays(after);
  expect_min_dihedral_not_lower(before, after);
  expect_no_inverted_or_flat(after);
  expect_surface_vertices_on_surface(c, after);
  expect_volumes_kept(c, before, after);
  expect_boundary_closed(after);
  expect_regular(after);
}

uint64_t bits(double x) {
  return std::bit_cast<uint64_t>(x);
}

void expect_identical(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  size_t differ = 0;
  for (size_t i = 0; i < a.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) differ += bits(a.vertices[i][k]) != bits(b.vertices[i][k]);
  EXPECT_EQ(differ, 0u) << "vertex coordinates differ";
  ASSERT_EQ(a.vertex_weight.size(), b.vertex_weight.size());
  differ = 0;
  for (size_t i = 0; i < a.vertex_weight.size(); ++i)
    differ += bits(a.vertex_weight[i]) != bits(b.vertex_weight[i]);
  EXPECT_EQ(differ, 0u) << "weights differ";
  EXPECT_EQ(a.vertex_dimension, b.vertex_dimension);
  EXPECT_EQ(a.vertex_index, b.vertex_index);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.tetrahedron_subdomain, b.tetrahedron_subdomain);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_patch, b.triangle_patch);
  EXPECT_EQ(a.triangle_sides, b.triangle_sides);
  ASSERT_EQ(a.optimization.size(), b.optimization.size());
  for (size_t i = 0; i < a.optimization.size(); ++i) {
    EXPECT_EQ(a.optimization[i].name, b.optimization[i].name);
    EXPECT_EQ(a.optimization[i].stop, b.optimization[i].stop);
    EXPECT_EQ(a.optimization[i].iterations, b.optimization[i].iterations);
    EXPECT_EQ(a.optimization[i].moves, b.optimization[i].moves);
  }
}

// --- each configuration on each domain --------------------------------------

const char* shape_name(Shape s) {
  return s == Shape::sphere ? "Sphere" : "TorusSphere";
}

const char* config_name(Config k) {
  switch (k) {
    case Config::odt:
      return "Odt";
    case Config::lloyd:
      return "Lloyd";
    case Config::perturb:
      return "Perturb";
    case Config::exude:
      return "Exude";
    case Config::defaults:
      return "Default";
    case Config::all:
      return "All";
  }
  return "?";
}

// The reports of a make_mesh run: one per enabled optimizer, in order, each
// sane, chained, and agreeing with the meshes at both ends.
void expect_reports(const OptimizeOptions& o, const Mesh& before, const Mesh& m) {
  std::vector<std::string> names;
  for (const auto& r : m.optimization) names.push_back(r.name);
  ASSERT_EQ(names, enabled_names(o));
  double total = 0;
  for (size_t i = 0; i < m.optimization.size(); ++i) {
    const OptimizerReport& r = m.optimization[i];
    expect_sane_report(r);
    total += r.seconds;
    if (r.name == "odt" || r.name == "lloyd") {
      const int limit = r.name == "odt" ? o.odt.max_iteration_number : o.lloyd.max_iteration_number;
      EXPECT_LE(r.iterations, size_t(limit)) << r.name;
      if (r.stop == OptimizeStop::iteration_limit) {
        EXPECT_EQ(r.iterations, size_t(limit)) << r.name;
      }
    }
    // Each optimizer starts from where the previous one ended.
    if (i > 0) {
      EXPECT_EQ(r.min_dihedral_before, m.optimization[i - 1].min_dihedral_after);
    }
  }
  // The first starts from the refined mesh, the last ends with the result
  // (the reports use a faster angle formula than the quality report).
  ASSERT_FALSE(m.optimization.empty());
  EXPECT_NEAR(m.optimization.front().min_dihedral_before, quality(before).dihedral_min, 1e-6);
  EXPECT_NEAR(m.optimization.back().min_dihedral_after, quality(m).dihedral_min, 1e-6);
  EXPECT_GE(m.times.optimize, total);
  EXPECT_EQ(m.stop_reason, StopReason::done);
}

// Weights are never negative, and only the exuder sets them.
void expect_weights_from_the_exuder(const Mesh& m, bool exude_alone) {
  size_t nonzero = 0, negative = 0;
  for (double w : m.vertex_weight) {
    nonzero += w != 0;
    negative += w < 0;
  }
  EXPECT_EQ(negative, 0u);
  const auto exude = std::find_if(m.optimization.begin(), m.optimization.end(),
                                  [](const OptimizerReport& r) { return r.name == "exude"; });
  if (exude == m.optimization.end()) {
    EXPECT_EQ(nonzero, 0u);
    return;
  }
  if (exude->moves > 0) {
    EXPECT_GT(nonzero, 0u);
  }
  if (exude_alone) {
    EXPECT_GT(exude->moves, 0u);
    EXPECT_GT(nonzero, 0u);
  }
}

std::string param_name(Shape s, Config k) {
  return std::string(shape_name(s)) + config_name(k);
}

// ctest runs every test in a process of its own: one test per shape and
// configuration makes each mesh once (the checks are traced by name).
class Optimizers : public ::testing::TestWithParam<std::tuple<Shape, Config>> {
 protected:
  Shape shape() const { return std::get<0>(GetParam()); }
  Config config() const { return std::get<1>(GetParam()); }
};

TEST_P(Optimizers, ImproveTheMeshWithoutBreakingIt) {
  const Case& c = get_case(shape());
  const Mesh& b = before(shape());
  const Mesh& a = after(shape(), config());
  {
    SCOPED_TRACE("consistent arrays");
    expect_consistent_arrays(a);
  }
  if (HasFatalFailure()) return;
  {
    SCOPED_TRACE("smallest dihedral angle");
    expect_min_dihedral_not_lower(b, a);
  }
  {
    SCOPED_TRACE("no inverted or flat tetrahedron");
    expect_no_inverted_or_flat(a);
  }
  {
    SCOPED_TRACE("surface vertices on the surface");
    expect_surface_vertices_on_surface(c, a);
  }
  {
    SCOPED_TRACE("volume per subdomain");
    expect_volumes_kept(c, b, a);
  }
  {
    SCOPED_TRACE("closed boundary");
    expect_boundary_closed(a);
  }
  {
    SCOPED_TRACE("regular triangulation");
    expect_regular(a);
  }
  {
    SCOPED_TRACE("reports");
    expect_reports(options_for(config()), b, a);
  }
  {
    SCOPED_TRACE("weights");
    expect_weights_from_the_exuder(a, config() == Config::exude);
  }
}

INSTANTIATE_TEST_SUITE_P(All, Optimizers,
                         ::testing::Combine(::testing::Values(Shape::sphere, Shape::torus_sphere),
                                            ::testing::Values(Config::odt, Config::lloyd,
                                                              Config::perturb, Config::exude,
                                                              Config::defaults, Config::all)),
                         [](const ::testing::TestParamInfo<std::tuple<Shape, Config>>& info) {
                           return param_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

// The same call twice gives bit-identical meshes: with all four optimizers
// (each of them runs there) and with the defaults.
class OptimizersDeterminism : public Optimizers {};

TEST_P(OptimizersDeterminism, SameCallTwiceGivesTheSameMesh) {
  expect_identical(after(shape(), config()), mesh_with(shape(), options_for(config())));
}

INSTANTIATE_TEST_SUITE_P(All, OptimizersDeterminism,
                         ::testing::Combine(::testing::Values(Shape::sphere, Shape::torus_sphere),
                                            ::testing::Values(Config::defaults, Config::all)),
                         [](const ::testing::TestParamInfo<std::tuple<Shape, Config>>& info) {
                           return param_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

// Surface vertices with triangles on several patches (near the curves where
// the torus and the sphere meet, which are not protected): the perturber
// moves some of them, on their own patch. (The smoothers move only those that
// lose their other patches' facets on the way.)
std::set<std::array<double, 3>> junction_vertices(const Mesh& m) {
  std::vector<std::set<int>> patches(m.vertices.size());
  for (size_t i = 0; i < m.triangles.size(); ++i)
    for (uint32_t v : m.triangles[i]) patches[v].insert(m.triangle_patch[i]);
  std::set<std::array<double, 3>> out;
  for (size_t v = 0; v < m.vertices.size(); ++v)
    if (m.vertex_dimension[v] == 2 && patches[v].size() > 1)
      out.insert({m.vertices[v].x, m.vertices[v].y, m.vertices[v].z});
  return out;
}

std::set<std::array<double, 3>> all_vertices(const Mesh& m) {
  std::set<std::array<double, 3>> out;
  for (const Vec3& p : m.vertices) out.insert({p.x, p.y, p.z});
  return out;
}

size_t moved(const std::set<std::array<double, 3>>& from, const Mesh& to) {
  const auto there = all_vertices(to);
  size_t n = 0;
  for (const auto& p : from) n += !there.count(p);
  return n;
}

TEST(JunctionVertices, ThePerturberMovesThem) {
  const auto junction = junction_vertices(before(Shape::torus_sphere));
  ASSERT_GT(junction.size(), 100u);
  EXPECT_GT(moved(junction, after(Shape::torus_sphere, Config::perturb)), 10u);
}

// The reference the volume check falls back on is the domain's volume.
TEST(ReferenceVolumes, UnitSphereAndTorusSphere) {
  const auto sphere = reference_volumes(*get_case(Shape::sphere).domain);
  ASSERT_EQ(sphere.size(), 1u);
  EXPECT_NEAR(sphere.at(1), 4.0 * std::numbers::pi / 3.0, 2e-3 * 4.19);
  // The torus (R = 1.5, r = 0.5) has volume 2 pi^2 R r^2 = 7.4022, shared by
  // subdomains 1 (torus only) and 3 (torus and sphere).
  const auto ts = reference_volumes(*get_case(Shape::torus_sphere).domain);
  ASSERT_EQ(ts.size(), 3u);
  EXPECT_NEAR(ts.at(1) + ts.at(3), 2 * std::numbers::pi * std::numbers::pi * 1.5 * 0.25,
              2e-3 * 7.4);
}

TEST(OptimizeNone, RunsNothing) {
  const Mesh& m = before(Shape::sphere);
  EXPECT_TRUE(m.optimization.empty());
  for (double w : m.vertex_weight) ASSERT_EQ(w, 0);
}

// --- the standalone functions -------------------------------------------------

TEST(StandaloneOptimizers, PerturbThenExudeAppendTheirReports) {
  const Case& c = get_case(Shape::sphere);
  const Mesh& none = before(Shape::sphere);
  Mesh m = none;
  const OptimizerReport p = perturb_mesh(m, *c.domain);
  ASSERT_EQ(m.optimization.size(), 1u);
  EXPECT_EQ(m.optimization[0].name, "perturb");
  EXPECT_EQ(p.name, "perturb");
  EXPECT_EQ(p.moves, m.optimization[0].moves);
  expect_sane_report(p);
  EXPECT_NEAR(p.min_dihedral_after, quality(m).dihedral_min, 1e-6);
  expect_valid(c, none, m);
  const Mesh perturbed = m;
  const OptimizerReport e = exude_mesh(m, *c.domain);
  ASSERT_EQ(m.optimization.size(), 2u);
  EXPECT_EQ(m.optimization[0].name, "perturb");
  EXPECT_EQ(m.optimization[1].name, "exude");
  EXPECT_EQ(e.name, "exude");
  expect_sane_report(e);
  EXPECT_NEAR(e.min_dihedral_after, quality(m).dihedral_min, 1e-6);
  expect_valid(c, perturbed, m);
  expect_valid(c, none, m);
  EXPECT_GE(m.times.optimize, p.seconds + e.seconds);
}

TEST(StandaloneOptimizers, ExuderGivesWeightsAndKeepsTheTriangulationRegular) {
  const Case& c = get_case(Shape::sphere);
  Mesh m = before(Shape::sphere);
  const OptimizerReport e = exude_mesh(m, *c.domain);
  EXPECT_GT(e.moves, 0u);
  size_t nonzero = 0;
  for (double w : m.vertex_weight) nonzero += w != 0;
  EXPECT_GT(nonzero, 0u);
  expect_valid(c, before(Shape::sphere), m);
}

TEST(StandaloneOptimizers, SmoothersOnTheirOwn) {
  const Case& c = get_case(Shape::torus_sphere);
  const Mesh& none = before(Shape::torus_sphere);
  SmootherOptions o;
  o.max_iteration_number = kSmootherIterations;
  Mesh m = none;
  const OptimizerReport odt = odt_optimize_mesh(m, *c.domain, o);
  EXPECT_EQ(odt.name, "odt");
  EXPECT_LE(odt.iterations, size_t(kSmootherIterations));
  expect_sane_report(odt);
  expect_valid(c, none, m);
  const Mesh smoothed = m;
  const OptimizerReport lloyd = lloyd_optimize_mesh(m, *c.domain, o);
  EXPECT_EQ(lloyd.name, "lloyd");
  expect_sane_report(lloyd);
  ASSERT_EQ(m.optimization.size(), 2u);
  EXPECT_EQ(m.optimization[1].name, "lloyd");
  expect_valid(c, smoothed, m);
}

// Run to convergence the smoothers keep every subdomain's volume within 1%
// too, because the surface vertices next to a junction vertex (one whose
// triangles lie on several patches) stay where they are. With them free, a
// whole Lloyd run took 1.53% of the smallest subdomain's volume here.
TEST(StandaloneOptimizers, WholeSmootherRunsHoldTheJunctionsAndTheVolumes) {
  const Case& c = get_case(Shape::torus_sphere);
  const Mesh& none = before(Shape::torus_sphere);
  std::vector<std::set<int>> patches(none.vertices.size());
  for (size_t i = 0; i < none.triangles.size(); ++i)
    for (auto v : none.triangles[i]) patches[v].insert(none.triangle_patch[i]);
  using Point = std::array<double, 3>;
  std::set<Point> held;  // one-patch surface vertices on a mesh edge with a junction vertex
  for (const auto& t : none.tetrahedra)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (patches[t[i]].size() > 1 && patches[t[j]].size() == 1) {
          const Vec3& p = none.vertices[t[j]];
          held.insert({p.x, p.y, p.z});
        }
  ASSERT_GT(held.size(), 20u);
  for (auto run : {odt_optimize_mesh, lloyd_optimize_mesh}) {
    Mesh m = none;
    const OptimizerReport r = run(m, *c.domain, SmootherOptions{}, 1);
    SCOPED_TRACE(r.name);
    EXPECT_EQ(r.stop, OptimizeStop::converged);
    EXPECT_GT(r.moves, 0u);
    expect_valid(c, none, m);
    std::set<Point> after;
    for (const Vec3& p : m.vertices) after.insert({p.x, p.y, p.z});
    size_t stayed = 0;
    for (const Point& p : held) stayed += after.count(p);
    EXPECT_EQ(stayed, held.size());
  }
}

TEST(StandaloneOptimizers, OptimizeMeshRunsTheEnabledOnesInOrder) {
  const Case& c = get_case(Shape::sphere);
  const Mesh& none = before(Shape::sphere);
  Mesh m = none;
  const OptimizeOptions o = options_for(Config::all);
  optimize_mesh(m, *c.domain, o);
  std::vector<std::string> names;
  for (const auto& r : m.optimization) {
    names.push_back(r.name);
    expect_sane_report(r);
  }
  EXPECT_EQ(names, enabled_names(o));
  expect_valid(c, none, m);
  // Deterministic too.
  Mesh again = none;
  optimize_mesh(again, *c.domain, o);
  expect_identical(m, again);
}

TEST(StandaloneOptimizers, EmptyMeshIsAnInputError) {
  const Case& c = get_case(Shape::sphere);
  Mesh empty;
  EXPECT_THROW(optimize_mesh(empty, *c.domain, OptimizeOptions{}), InputError);
  EXPECT_THROW(perturb_mesh(empty, *c.domain), InputError);
  EXPECT_THROW(exude_mesh(empty, *c.domain), InputError);
  EXPECT_THROW(odt_optimize_mesh(empty, *c.domain), InputError);
  EXPECT_THROW(lloyd_optimize_mesh(empty, *c.domain), InputError);
}

// --- bad parameters -------------------------------------------------------------

std::vector<SmootherOptions> bad_smoother_options() {
  std::vector<SmootherOptions> bad;
  auto with = [&](auto change) {
    SmootherOptions o;
    o.enabled = true;
    change(o);
    bad.push_back(o);
  };
  with([](SmootherOptions& o) { o.time_limit = -1; });
  with([](SmootherOptions& o) { o.time_limit = std::nan(""); });
  with([](SmootherOptions& o) { o.convergence = 0; });
  with([](SmootherOptions& o) { o.convergence = 1; });
  with([](SmootherOptions& o) { o.convergence = std::nan(""); });
  with([](SmootherOptions& o) { o.freeze_bound = -0.1; });
  with([](SmootherOptions& o) { o.freeze_bound = 1; });
  with([](SmootherOptions& o) { o.freeze_bound = std::nan(""); });
  with([](SmootherOptions& o) { o.max_iteration_number = -1; });
  return bad;
}

template <class Options>
std::vector<Options> bad_sliver_options() {
  std::vector<Options> bad(5);
  bad[0].time_limit = -1;
  bad[1].time_limit = std::nan("");
  bad[2].sliver_bound = -1;
  bad[3].sliver_bound = 90;
  bad[4].sliver_bound = std::nan("");
  return bad;
}

TEST(OptimizerParameters, BadOnesThrowCriteriaErrorThroughMakeMesh) {
  const Case& c = get_case(Shape::sphere);
  auto expect_throws = [&](const OptimizeOptions& o, const char* what) {
    MeshOptions mo;
    mo.optimize = o;
    EXPECT_THROW(make_mesh(*c.domain, c.criteria, mo), CriteriaError) << what;
  };
  for (const SmootherOptions& s : bad_smoother_options()) {
    OptimizeOptions o = OptimizeOptions::none();
    o.odt = s;
    expect_throws(o, "odt");
    o = OptimizeOptions::none();
    o.lloyd = s;
    expect_throws(o, "lloyd");
  }
  for (const PerturberOptions& p : bad_sliver_options<PerturberOptions>()) {
    OptimizeOptions o;
    o.perturb = p;
    expect_throws(o, "perturb");
  }
  for (const ExuderOptions& e : bad_sliver_options<ExuderOptions>()) {
    OptimizeOptions o;
    o.exude = e;
    expect_throws(o, "exude");
  }
}

TEST(OptimizerParameters, BadOnesThrowCriteriaErrorThroughTheStandaloneFunctions) {
  const Case& c = get_case(Shape::sphere);
  const Mesh& none = before(Shape::sphere);
  for (const SmootherOptions& s : bad_smoother_options()) {
    Mesh m = none;
    EXPECT_THROW(odt_optimize_mesh(m, *c.domain, s), CriteriaError);
    EXPECT_THROW(lloyd_optimize_mesh(m, *c.domain, s), CriteriaError);
    OptimizeOptions o = OptimizeOptions::none();
    o.odt = s;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
    o = OptimizeOptions::none();
    o.lloyd = s;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
  }
  for (const PerturberOptions& p : bad_sliver_options<PerturberOptions>()) {
    Mesh m = none;
    EXPECT_THROW(perturb_mesh(m, *c.domain, p), CriteriaError);
    OptimizeOptions o;
    o.perturb = p;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
  }
  for (const ExuderOptions& e : bad_sliver_options<ExuderOptions>()) {
    Mesh m = none;
    EXPECT_THROW(exude_mesh(m, *c.domain, e), CriteriaError);
    OptimizeOptions o;
    o.exude = e;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
  }
}

TEST(OptimizerParameters, LimitsOfTheRangesAreAccepted) {
  // Not errors: time limit 0 (none), freeze bound 0, sliver bound 0 (each
  // optimizer's automatic bound) and just under 90.
  const Case& c = get_case(Shape::sphere);
  Mesh m = before(Shape::sphere);
  SmootherOptions s;
  s.max_iteration_number = 1;
  s.freeze_bound = 0;
  EXPECT_NO_THROW(odt_optimize_mesh(m, *c.domain, s));
  ExuderOptions e;
  e.sliver_bound = 0;
  EXPECT_NO_THROW(exude_mesh(m, *c.domain, e));
  PerturberOptions p;
  p.sliver_bound = 89.9;
  p.time_limit = 0.05;
  EXPECT_NO_THROW(perturb_mesh(m, *c.domain, p));
}

// --- time limits and the sliver bound -------------------------------------------

// A mesh on which the optimizers without a limit take well over 0.1 s.
const Mesh& big_sphere() {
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

TEST(OptimizerTimeLimit, PerturberStopsAtItsTimeLimit) {
  PerturberOptions o;
  o.sliver_bound = 0;  // as high as it goes: much work
  expect_time_limit_stops(
      o, [](Mesh& m, const Domain& d, const PerturberOptions& p) { return perturb_mesh(m, d, p); });
}

TEST(OptimizerTimeLimit, ExuderStopsAtItsTimeLimit) {
  ExuderOptions o;
  o.sliver_bound = 0;  // every tetrahedron it can improve
  expect_time_limit_stops(
      o, [](Mesh& m, const Domain& d, const ExuderOptions& e) { return exude_mesh(m, d, e); });
}

// The first exudation and the last share the exuder's time limit: spent by
// the first, the last stops at once.
TEST(OptimizerTimeLimit, BothExudationsShareTheExudersTimeLimit) {
  const Case& c = get_case(Shape::sphere);
  OptimizeOptions o;
  o.perturb.sliver_bound = 30;  // the first exudation's bound: much work
  o.perturb.time_limit = 0.01;
  o.exude.time_limit = 0.01;
  Mesh m = big_sphere();
  optimize_mesh(m, *c.domain, o);
  std::vector<std::string> names;
  for (const auto& r : m.optimization) names.push_back(r.name);
  ASSERT_EQ(names, (std::vector<std::string>{"pre-exude", "perturb", "exude"}));
  const OptimizerReport &first = m.optimization[0], &last = m.optimization[2];
  EXPECT_EQ(first.stop, OptimizeStop::time_limit);
  EXPECT_EQ(last.stop, OptimizeStop::time_limit);
  EXPECT_EQ(last.moves, 0u);
  EXPECT_LT(first.seconds + last.seconds, o.exude.time_limit + kTimeMargin);
  expect_valid(c, big_sphere(), m);
}

TEST(OptimizerTimeLimit, OdtStopsAtItsTimeLimit) {
  expect_time_limit_stops(SmootherOptions{},
                          [](Mesh& m, const Domain& d, const SmootherOptions& s) {
                            return odt_optimize_mesh(m, d, s);
                          });
}

TEST(OptimizerSliverBound, PerturberReachesOrReportsItCannot) {
  for (Shape s : {Shape::sphere, Shape::torus_sphere}) {
    const Case& c = get_case(s);
    Mesh m = before(s);
    PerturberOptions o;
    o.sliver_bound = 10;
    const OptimizerReport r = perturb_mesh(m, *c.domain, o);
    EXPECT_TRUE(r.stop == OptimizeStop::bound_reached || r.stop == OptimizeStop::cannot_improve)
        << shape_name(s) << ": " << to_string(r.stop);
    if (r.stop == OptimizeStop::bound_reached) {
      EXPECT_GE(quality(m).dihedral_min, 10);
    }
    expect_valid(c, before(s), m);
  }
}

// The slivers the first passes leave on torus + sphere are mostly flat
// tetrahedra with four surface vertices, which a move removes by flipping
// them away: the predictions (the star's combinatorics kept) miss that.
// Without the blind tries of the later passes the perturber stopped at
// 14.75 degrees here.
TEST(OptimizerSliverBound, PerturberReachesItsDefaultBoundOnTorusSphere) {
  const Case& c = get_case(Shape::torus_sphere);
  Mesh m = before(Shape::torus_sphere);
  const OptimizerReport r = perturb_mesh(m, *c.domain, PerturberOptions{});
  EXPECT_EQ(r.stop, OptimizeStop::bound_reached) << to_string(r.stop);
  EXPECT_GE(quality(m).dihedral_min, PerturberOptions{}.sliver_bound);
  expect_valid(c, before(Shape::torus_sphere), m);
}

// After the first exudation only a few slivers are left, and the
// perturber's two cheap passes can fail on all of them: it must go on to the
// passes that try harder instead of stopping (here it stopped at 13.1
// degrees after two passes).
TEST(OptimizerSliverBound, PerturberTriesHarderWhenItsCheapPassesKeepNothing) {
  const auto domain = make_shape_domain(*find_shape("ellipsoid"));
  const Mesh m = make_mesh(*domain, criteria(0.07, 0.007, 0.14), MeshOptions{});
  ASSERT_EQ(m.optimization.size(), 3u);
  const OptimizerReport& p = m.optimization[1];
  ASSERT_EQ(p.name, "perturb");
  EXPECT_EQ(p.stop, OptimizeStop::bound_reached) << to_string(p.stop);
  EXPECT_GE(quality(m).dihedral_min, PerturberOptions{}.sliver_bound);
}

// --- the first exudation ----------------------------------------------------------

// With both the perturber and the exuder the exuder runs first too, and
// leaves the perturber a fraction of the moves for the same bound; it keeps
// the mesh valid (the perturber moves weighted vertices) and runs only when
// both do.
TEST(FirstExudation, LeavesThePerturberFewerMovesForTheSameBound) {
  for (Shape s : {Shape::sphere, Shape::torus_sphere}) {
    SCOPED_TRACE(shape_name(s));
    const Case& c = get_case(s);
    const Mesh& with = after(s, Config::defaults);
    OptimizeOptions o;
    o.exude.pre_exude = false;
    const Mesh without = mesh_with(s, o);
    ASSERT_EQ(with.optimization.size(), 3u);
    ASSERT_EQ(without.optimization.size(), 2u);
    const OptimizerReport &first = with.optimization[0], &p = with.optimization[1];
    EXPECT_EQ(first.name, "pre-exude");
    EXPECT_GT(first.moves, 0u);
    EXPECT_GT(first.min_dihedral_after, first.min_dihedral_before);
    const OptimizerReport& p0 = without.optimization[0];
    ASSERT_EQ(p0.name, "perturb");
    std::printf("%s: perturber moves %zu with the first exudation, %zu without\n", shape_name(s),
                p.moves, p0.moves);
    EXPECT_EQ(p.stop, OptimizeStop::bound_reached) << to_string(p.stop);
    EXPECT_EQ(p0.stop, OptimizeStop::bound_reached) << to_string(p0.stop);
    EXPECT_LT(3 * p.moves, p0.moves);
    EXPECT_GE(quality(with).dihedral_min, PerturberOptions{}.sliver_bound);
    expect_valid(c, before(s), without);
  }
  // Only with both.
  for (const bool perturb : {false, true}) {
    OptimizeOptions o;
    o.perturb.enabled = perturb;
    o.exude.enabled = !perturb;
    const Mesh m = mesh_with(Shape::sphere, o);
    ASSERT_EQ(m.optimization.size(), 1u);
    EXPECT_EQ(m.optimization[0].name, perturb ? "perturb" : "exude");
  }
}

}  // namespace
}  // namespace tessa
