// The optimizers' fast angle against the careful quality measure, and the
// Mover's move / undo on a small mesh complex.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mesher/initialize.hpp"
#include "mesher/mesh_complex.hpp"
#include "mesher/refiner.hpp"
#include "optimize/mover.hpp"
#include "optimize/quality.hpp"
#include "tessa/shapes.hpp"
#include "tessa/tessa.hpp"

namespace tessa::optimize {
namespace {

TEST(FastMinDihedral, AgreesWithTetQuality) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    Vec3 p[4];
    for (auto& q : p) q = {u(rng), u(rng), u(rng)};
    if (k % 4 == 0) p[3] = 0.5 * (p[0] + p[1]) + 1e-3 * Vec3{u(rng), u(rng), u(rng)};  // slivers
    const double careful = tet_quality(p[0], p[1], p[2], p[3]).min_dihedral;
    const double fast = fast_min_dihedral(p[0], p[1], p[2], p[3]);
    worst = std::max(worst, std::fabs(careful - fast));
  }
  EXPECT_LT(worst, 1e-5);  // degrees
  // Degenerate corners: no NaN.
  const Vec3 o{0, 0, 0};
  EXPECT_EQ(fast_min_dihedral(o, o, Vec3{1, 0, 0}, Vec3{0, 1, 0}), 0);
}

using Key = std::vector<std::array<double, 3>>;

Key corners(const Mesh& m, const uint32_t* v, int n) {
  Key k;
  for (int i = 0; i < n; ++i)
    k.push_back({m.vertices[v[i]].x, m.vertices[v[i]].y, m.vertices[v[i]].z});
  std::sort(k.begin(), k.end());
  return k;
}

std::set<std::pair<Key, int>> cells(const Mesh& m) {
  std::set<std::pair<Key, int>> s;
  for (size_t i = 0; i < m.tetrahedra.size(); ++i)
    s.insert({corners(m, m.tetrahedra[i].data(), 4), m.tetrahedron_subdomain[i]});
  return s;
}

std::set<std::pair<Key, int>> facets(const Mesh& m) {
  std::set<std::pair<Key, int>> s;
  for (size_t i = 0; i < m.triangles.size(); ++i)
    s.insert({corners(m, m.triangles[i].data(), 3), m.triangle_patch[i]});
  return s;
}

// A domain refined without optimization: its mesh complex.
struct Refined {
  std::unique_ptr<Domain> domain;
  std::unique_ptr<mesher::MeshComplex> complex;
};

std::unique_ptr<Refined> refined(std::unique_ptr<Domain> domain, double facet_size,
                                 double facet_distance, double cell_size) {
  auto r = std::make_unique<Refined>();
  r->domain = std::move(domain);
  MeshCriteria criteria;
  criteria.facet.angle = 30;
  criteria.facet.size = facet_size;
  criteria.facet.distance = facet_distance;
  criteria.cell.radius_edge_ratio = 2;
  criteria.cell.size = cell_size;
  MeshOptions options;
  options.optimize = OptimizeOptions::none();
  r->complex = std::make_unique<mesher::MeshComplex>(*r->domain);
  RefinementStats stats;
  mesher::initialize_from_domain(*r->complex, options.seed, stats);
  mesher::Refiner(*r->complex, criteria, options).refine(stats);
  return r;
}

TEST(Mover, RefusedMoveRestoresTheComplex) {
  const auto ref =
      refined(make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2}),
              0.25, 0.05, 0.25);
  mesher::MeshComplex& r = *ref->complex;
  const Mesh before = r.extract();
  Mover m(r);
  // Every vertex is pushed halfway to a neighbour and asked to beat 180
  // degrees: each move is refused and undone.
  std::vector<triangulation::VertexId> around;
  triangulation::Context query;  // the test's queries, apart from the Mover's context
  size_t tried = 0;
  for (triangulation::VertexId v = 0; v < m.tri().vertex_capacity(); v += 7) {
    if (!m.tri().is_active(v) || !m.movable(v)) continue;
    around.clear();
    m.tri().adjacent_vertices(query, v, around);
    triangulation::VertexId u = around[0] == triangulation::kGhost ? around[1] : around[0];
    const Vec3 p = 0.6 * m.tri().point(v) + 0.4 * m.tri().point(u);
    // Refused from the angles before the complex sees the move (reslot),
    // and, asking for the created minimum, after relabelling (restore).
    EXPECT_FALSE(m.try_move(v, p, 0, 180));
    double created_min = -1;
    EXPECT_FALSE(m.try_move(v, p, 0, 180, false, &created_min));
    EXPECT_GE(created_min, 0);
    ++tried;
  }
  EXPECT_GT(tried, 10u);
  const auto valid = r.validate();
  ASSERT_TRUE(valid.ok) << valid.message;
  // The same complex, whatever the slots (extract numbers vertices in the
  // order the tetrahedra's slots give): compare by coordinates.
  const Mesh after = r.extract();
  EXPECT_EQ(cells(after), cells(before));
  EXPECT_EQ(facets(after), facets(before));
}

// With weights a move can hide a vertex: next to a weighted neighbour a
// volume vertex is refused (it used to throw InternalError), and the
// complex is left as it was.
TEST(Mover, MoveThatWouldHideAVertexIsRefused) {
  const auto ref =
      refined(make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2}),
              0.25, 0.05, 0.25);
  mesher::MeshComplex& r = *ref->complex;
  Mover m(r);
  std::vector<triangulation::VertexId> around;
  triangulation::Context query;  // the test's queries, apart from the Mover's context
  size_t refused = 0;
  for (triangulation::VertexId v = 0; v < m.tri().vertex_capacity() && refused < 5; ++v) {
    if (!m.tri().is_active(v) || m.complex().vertex_dimension(v) != 3) continue;
    around.clear();
    m.tri().adjacent_vertices(query, v, around);
    triangulation::VertexId u = triangulation::kNoVertex;
    for (auto x : around)
      if (x != triangulation::kGhost && m.complex().vertex_dimension(x) == 3) u = x;
    if (u == triangulation::kNoVertex) continue;
    // u heavy (the exuder's largest weight; any angle accepted), then v
    // moved right next to it.
    const double w = 0.3 * m.shortest_edge(u) * m.shortest_edge(u);
    if (!m.try_move(u, m.tri().point(u), w, -1)) continue;
    const Mesh before = r.extract();
    const Vec3 p = m.tri().point(u) + 1e-3 * (m.tri().point(v) - m.tri().point(u));
    ASSERT_FALSE(m.try_move(v, p, 0, -1)) << "vertex " << v;
    ASSERT_TRUE(m.tri().is_active(v) && m.tri().is_active(u));
    const auto valid = r.validate();
    ASSERT_TRUE(valid.ok) << valid.message;
    const Mesh after = r.extract();
    EXPECT_EQ(cells(after), cells(before));
    EXPECT_EQ(facets(after), facets(before));
    ++refused;
  }
  EXPECT_EQ(refused, 5u);
}

// A move that passes volume between subdomains is refused under a cap of
// 1e-9 (of the region's volume: roundoff); moves inside one subdomain pass
// none.
TEST(Mover, VolumeExchangeCap) {
  const auto ref = refined(make_shape_domain(*find_shape("torus_sphere")), 0.3, 0.03, 0.6);
  Mover m(*ref->complex);
  size_t junction_tried = 0, junction_kept_uncapped = 0, inner_kept = 0;
  std::vector<triangulation::VertexId> around;
  triangulation::Context query;  // the test's queries, apart from the Mover's context
  for (triangulation::VertexId v = 0; v < m.tri().vertex_capacity(); ++v) {
    if (!m.tri().is_active(v) || !m.on_surface(v) || m.on_one_patch(v)) continue;
    const auto n = m.normal(v);
    if (!n) continue;
    around.clear();
    m.tri().adjacent_vertices(query, v, around);
    triangulation::VertexId u = around[0] == triangulation::kGhost ? around[1] : around[0];
    Vec3 d = m.tri().point(u) - m.tri().point(v);
    d = d - dot(d, *n) * *n;
    const auto q = m.project(v, m.tri().point(v) + 0.3 * d, *n, m.shortest_edge(v));
    if (!q) continue;
    ++junction_tried;
    EXPECT_FALSE(m.try_move(v, *q, 0, -1, false, nullptr, 1e-9)) << "vertex " << v;
    if (junction_tried <= 20 && m.try_move(v, *q, 0, -1, false, nullptr, INFINITY)) {
      ++junction_kept_uncapped;
      const auto valid = ref->complex->validate();
      ASSERT_TRUE(valid.ok) << valid.message;
    }
  }
  EXPECT_GT(junction_tried, 20u);
  EXPECT_GT(junction_kept_uncapped, 0u);
  // Volume vertices whose tetrahedra are all in one subdomain: a tiny move
  // changes no label.
  for (triangulation::VertexId v = 0; v < m.tri().vertex_capacity() && inner_kept < 5; ++v) {
    if (!m.tri().is_active(v) || m.complex().vertex_dimension(v) != 3) continue;
    const auto& star = m.star(v);
    bool one = true;
    for (auto t : star) one &= m.complex().label(t) == m.complex().label(star[0]);
    if (!one || m.complex().label(star[0]) <= 0) continue;
    const Vec3 q = m.tri().point(v) + Vec3{1e-3, 0, 0} * m.shortest_edge(v);
    inner_kept += m.try_move(v, q, 0, -1, false, nullptr, 1e-9);
  }
  EXPECT_GT(inner_kept, 0u);
}

}  // namespace
}  // namespace tessa::optimize

namespace tessa {
namespace {

// A progress callback that cancels during the perturber stops it there, and
// the exuder after it does not run.
TEST(Optimizers, CancelledByTheProgressCallback) {
  auto domain = make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2});
  MeshCriteria c;
  c.facet.angle = 30;
  c.facet.size = 0.08;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = 0.08;
  MeshOptions o;
  o.optimize.perturb.sliver_bound = 30;  // plenty of work to interrupt
  int calls = 0;
  o.progress = [&](const char* stage, size_t, double) {
    return std::string(stage) != "perturb" || ++calls < 3;
  };
  const Mesh m = make_mesh(*domain, c, o);
  // The first exudation ran to its end; the exuder does not run after the
  // cancel.
  ASSERT_EQ(m.optimization.size(), 2u);
  EXPECT_EQ(m.optimization[0].name, "pre-exude");
  EXPECT_NE(m.optimization[0].stop, OptimizeStop::cancelled);
  const OptimizerReport& r = m.optimization[1];
  EXPECT_EQ(r.name, "perturb");
  EXPECT_EQ(r.stop, OptimizeStop::cancelled);
  EXPECT_GE(r.min_dihedral_after, r.min_dihedral_before);
  EXPECT_EQ(quality(m).inverted_tetrahedra, 0u);
}

}  // namespace
}  // namespace tessa
