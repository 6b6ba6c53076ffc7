// The checks and repair of triangle surfaces (tessa/surface.hpp, domain layer):
// one small hand-built surface per fault, each message checked whole; repair
// on every repairable one, after which check_surface passes; a torus of 100k
// triangles, clean and then with one vertex pushed through the tube; the
// self-intersection search against every pair; and the corpus of
// tests/domain/bad_surface_checks (OFF files and their expected messages).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../io/corpus.hpp"
#include "common/surfaces.hpp"
#include "geometry/predicates.hpp"
#include "geometry/triangle_intersection.hpp"
#include "tessa/error.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace {

using test::error_of;

TriangleSurface surface(std::vector<Vec3> points, std::vector<std::array<uint32_t, 3>> triangles) {
  TriangleSurface s;
  s.points = std::move(points);
  s.triangles = std::move(triangles);
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

// The unit corner tetrahedron, outward.
TriangleSurface tetrahedron(Vec3 shift = {}) {
  return surface(
      {shift + Vec3{0, 0, 0}, shift + Vec3{1, 0, 0}, shift + Vec3{0, 1, 0}, shift + Vec3{0, 0, 1}},
      {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

// b's points and triangles appended to a's.
TriangleSurface joined(TriangleSurface a, const TriangleSurface& b) {
  const uint32_t base = static_cast<uint32_t>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  a.patch.insert(a.patch.end(), b.patch.begin(), b.patch.end());
  return a;
}

std::string check_message(const TriangleSurface& s, bool need_closed = true) {
  return error_of([&] { check_surface(s, "s", need_closed); });
}

constexpr const char* kPassed = "(read without error)";

TEST(SurfaceCheck, TetrahedronIsClean) {
  const TriangleSurface s = tetrahedron();
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_TRUE(d.clean(true));
  EXPECT_TRUE(d.self_intersections_checked);
  ASSERT_EQ(d.components.size(), 1u);
  EXPECT_TRUE(d.components[0].closed);
  EXPECT_EQ(d.components[0].triangle_count, 4u);
  EXPECT_DOUBLE_EQ(d.components[0].signed_volume, 1.0 / 6.0);
  EXPECT_EQ(check_message(s), kPassed);
  TriangleSurface r = s;
  EXPECT_EQ(repair_surface(r).summary(), "nothing to repair");
  EXPECT_EQ(r.triangles, s.triangles);
}

TEST(SurfaceCheck, EmptySurface) {
  EXPECT_EQ(check_message(TriangleSurface{}), "'s': no triangles");
  EXPECT_EQ(check_message(TriangleSurface{}, false), "'s': no triangles");
}

TEST(SurfaceCheck, MissingFace) {
  TriangleSurface s = tetrahedron();
  s.triangles.pop_back();
  s.patch.pop_back();
  EXPECT_EQ(check_message(s),
            "'s': not closed: 3 boundary edges (edge 1-2 of triangle 0, edge 1-3 of triangle 1, "
            "edge 2-3 of triangle 2)");
  EXPECT_EQ(check_message(s, false), kPassed);  // an open surface is fine
  const SurfaceDiagnosis d = diagnose_surface(s);
  ASSERT_EQ(d.components.size(), 1u);
  EXPECT_FALSE(d.components[0].closed);
  EXPECT_FALSE(d.repairable());
}

TEST(SurfaceCheck, ManyBoundaryEdgesListTheFirstFive) {
  // Two separate triangles and a missing face: 9 boundary edges.
  TriangleSurface s = tetrahedron();
  s.triangles.pop_back();
  s.patch.pop_back();
  s = joined(s, surface({{5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {7, 0, 0}, {8, 0, 0}, {7, 1, 0}},
                        {{0, 1, 2}, {3, 4, 5}}));
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.boundary_edges.count, 9u);
  EXPECT_EQ(d.boundary_edges.first.size(), 5u);
  EXPECT_EQ(check_message(s),
            "'s': not closed: 9 boundary edges (first: edge 1-2 of triangle 0, edge 1-3 of "
            "triangle 1, edge 2-3 of triangle 2, edge 4-5 of triangle 3, edge 4-6 of triangle 3)");
  EXPECT_EQ(d.components.size(), 3u);
}

TEST(SurfaceCheck, BowTieVertexAndTetrahedraSharingAVertex) {
  // Two tetrahedra touching at vertex 0 only: a bow-tie, no intersection.
  TriangleSurface a = tetrahedron();
  TriangleSurface b = surface({{0, 0, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
                              {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
  TriangleSurface s = joined(a, b);
  for (auto& t : s.triangles) {
    for (auto& v : t) {
      if (v == 4) v = 0;  // the shared vertex
    }
  }
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.self_intersections.count, 0u);
  EXPECT_EQ(d.non_manifold_vertices.count, 1u);
  EXPECT_EQ(d.boundary_edges.count + d.inconsistent_edges.count + d.coincident_vertices.count, 0u);
  ASSERT_EQ(d.components.size(), 1u);
  EXPECT_TRUE(d.components[0].closed);
  EXPECT_GT(d.components[0].signed_volume, 0.0);
  EXPECT_EQ(check_message(s), "'s': 1 non-manifold vertex (vertex 0)");
  EXPECT_EQ(check_message(s, false), "'s': 1 non-manifold vertex (vertex 0)");
  // Repair orients both tetrahedra (they are outward already) and keeps the
  // bow-tie.
  TriangleSurface r = s;
  const SurfaceRepair rep = repair_surface(r);
  EXPECT_EQ(rep.summary(), "nothing to repair");
  EXPECT_EQ(rep.oriented_components, 2u);
  EXPECT_EQ(check_message(r), "'s': 1 non-manifold vertex (vertex 0)");
}

TEST(SurfaceCheck, ThreeTrianglesOnOneEdge) {
  // A fin on edge 1-2 of the tetrahedron.
  TriangleSurface s = tetrahedron();
  s.points.push_back({1, 1, 1});
  s.triangles.push_back({1, 2, 4});
  s.patch.push_back(2);
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.non_manifold_vertices.count, 0u);  // vertices 1, 2: on the edge, not counted twice
  EXPECT_EQ(d.self_intersections.count, 0u);
  EXPECT_EQ(check_message(s),
            "'s': not closed: 2 boundary edges (edge 1-4 of triangle 4, edge 2-4 of triangle 4); "
            "1 non-manifold edge (edge 1-2 of triangles 0, 3 and 4)");
  EXPECT_EQ(check_message(s, false), "'s': 1 non-manifold edge (edge 1-2 of triangles 0, 3 and 4)");
  TriangleSurface r = s;
  repair_surface(r);
  EXPECT_EQ(check_message(r, false), check_message(s, false));  // not repairable
}

// Many triangles on one edge: the message names the first four.
TEST(SurfaceCheck, ManyTrianglesOnOneEdge) {
  TriangleSurface s = surface({{0, 0, 0}, {1, 0, 0}}, {});
  for (uint32_t k = 0; k < 6; ++k) {
    const double a = 2 * std::numbers::pi * k / 6;
    s.points.push_back({0.5, std::cos(a), std::sin(a)});
    s.triangles.push_back({0, 1, k + 2});
  }
  s.patch.assign(6, 1);
  EXPECT_EQ(check_message(s, false),
            "'s': 1 non-manifold edge (edge 0-1 of 6 triangles (first: 0, 1, 2, 3))");
  EXPECT_EQ(diagnose_surface(s).non_manifold_edges.first[0].triangles.size(), 6u);
}

TEST(SurfaceCheck, FlippedFace) {
  TriangleSurface s = tetrahedron();
  std::swap(s.triangles[3][1], s.triangles[3][2]);
  EXPECT_EQ(check_message(s),
            "'s': 3 inconsistently oriented edges (edge 1-2 of triangles 0 and 3, edge 1-3 of "
            "triangles 1 and 3, edge 2-3 of triangles 2 and 3); repair would orient consistently");
  TriangleSurface r = s;
  const SurfaceRepair rep = repair_surface(r);
  EXPECT_EQ(rep.summary(), "flipped 1 triangle");
  EXPECT_EQ(check_message(r), kPassed);
  EXPECT_EQ(r.triangles, tetrahedron().triangles);
}

TEST(SurfaceCheck, InsideOutIsOrientedOutward) {
  TriangleSurface s = tetrahedron();
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  EXPECT_EQ(check_message(s), kPassed);  // consistent: the check does not ask for outward
  EXPECT_LT(diagnose_surface(s).components[0].signed_volume, 0.0);
  const SurfaceRepair rep = repair_surface(s);
  EXPECT_EQ(rep.summary(), "flipped 4 triangles");
  EXPECT_EQ(s.triangles, tetrahedron().triangles);
}

// The bottom face split at m = (0.5, 0.5, 0) on edge 1-2, with the needle
// (2, 1, m) closing the surface: triangle 5 is exactly collinear.
TriangleSurface needle() {
  return surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0.5, 0}},
                 {{0, 2, 4}, {0, 4, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {2, 1, 4}});
}

TEST(SurfaceCheck, DegenerateNeedle) {
  const TriangleSurface s = needle();
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_TRUE(d.components[0].closed);
  // Vertex 4 is a T-junction on edge 1-2 of triangle 4: triangles 0 and 1
  // touch triangle 4 along that edge, not in a shared edge. That is a fault of
  // its own, which dropping the needle does not remove.
  EXPECT_EQ(check_message(s),
            "'s': 1 degenerate triangle (triangle 5); 2 self-intersections (triangles 0 and 4, "
            "triangles 1 and 4); repair would drop degenerate triangles");
  // Repair does not split edges: the crack along edge 1-2 is reported.
  TriangleSurface r = s;
  EXPECT_EQ(repair_surface(r).summary(), "dropped 1 degenerate triangle");
  EXPECT_EQ(check_message(r),
            "'s': not closed: 3 boundary edges (edge 1-2 of triangle 4, edge 1-4 of triangle 1, "
            "edge 2-4 of triangle 0); 2 self-intersections (triangles 0 and 4, triangles 1 and 4)");
}

// A needle that merging coincident vertices turns into a repeated index:
// repair closes the surface.
TEST(SurfaceCheck, NeedleOnCoincidentVertices) {
  TriangleSurface s = tetrahedron();
  s.points.push_back({1, 0, 0});  // vertex 4 = vertex 1
  s.triangles[3] = {4, 2, 3};
  s.triangles.push_back({1, 2, 4});  // collinear: 4 and 1 coincide
  s.patch.push_back(1);
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.degenerate_triangles.count, 1u);
  EXPECT_EQ(d.coincident_vertices.count, 1u);
  EXPECT_EQ(d.self_intersections.count, 0u);
  const SurfaceRepair rep = repair_surface(s);
  EXPECT_EQ(rep.summary(), "merged 1 vertex, dropped 1 degenerate triangle");
  EXPECT_EQ(check_message(s), kPassed);
}

TEST(SurfaceCheck, RepeatedIndexTriangle) {
  TriangleSurface s = tetrahedron();
  s.triangles.push_back({1, 1, 2});
  s.patch.push_back(1);
  EXPECT_EQ(check_message(s),
            "'s': 1 triangle with a repeated vertex (triangle 4); repair would drop degenerate "
            "triangles");
  EXPECT_EQ(repair_surface(s).summary(), "dropped 1 degenerate triangle");
  EXPECT_EQ(check_message(s), kPassed);
}

TEST(SurfaceCheck, CoincidentVertices) {
  // Vertex 3 again as 4 (with -0.0), used by face 2; and a needle (3, 4, 1)
  // that merging makes a repeated-index triangle.
  TriangleSurface s = tetrahedron();
  s.points.push_back({-0.0, 0, 1});
  s.triangles[2] = {0, 4, 2};
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.self_intersections.count, 0u);  // shared through the coincident vertex
  EXPECT_EQ(check_message(s),
            "'s': not closed: 4 boundary edges (edge 0-3 of triangle 1, edge 0-4 of triangle 2, "
            "edge 2-3 of triangle 3, edge 2-4 of triangle 2); 1 coincident vertex (vertices 3 and "
            "4); repair would merge coincident vertices");
  s.triangles.push_back({3, 4, 1});
  s.patch.push_back(1);
  EXPECT_EQ(diagnose_surface(s).degenerate_triangles.count, 1u);
  const SurfaceRepair rep = repair_surface(s);
  EXPECT_EQ(rep.summary(), "merged 1 vertex, dropped 1 degenerate triangle");
  EXPECT_EQ(check_message(s), kPassed);
  EXPECT_EQ(s.points.size(), 5u);  // points are kept
  EXPECT_EQ(s.triangles, tetrahedron().triangles);
}

TEST(SurfaceCheck, DuplicateTriangles) {
  TriangleSurface s = tetrahedron();
  s.triangles.push_back({3, 2, 1});  // face 3 reversed
  s.triangles.push_back({2, 3, 1});  // face 3 again
  s.patch = {1, 1, 1, 1, 7, 8};
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.duplicate_triangles.count, 2u);
  EXPECT_EQ(d.self_intersections.count, 0u);  // duplicates are not intersections too
  EXPECT_EQ(check_message(s),
            "'s': 3 non-manifold edges (edge 1-2 of triangles 0, 3, 4 and 5, edge 1-3 of "
            "triangles 1, 3, 4 and 5, edge 2-3 of triangles 2, 3, 4 and 5); 2 duplicate triangles "
            "(triangle 4 repeats 3, triangle 5 repeats 3); repair would drop duplicate triangles");
  const SurfaceRepair rep = repair_surface(s);
  EXPECT_EQ(rep.summary(), "dropped 2 duplicate triangles");
  EXPECT_EQ(check_message(s), kPassed);
  EXPECT_EQ(s.patch, std::vector<int>(4, 1));
}

TEST(SurfaceCheck, IntersectingTetrahedra) {
  const TriangleSurface s = joined(tetrahedron(), tetrahedron({0.25, 0.25, 0.25}));
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.components.size(), 2u);
  EXPECT_GT(d.self_intersections.count, 0u);
  // Face 3 (x + y + z = 1) is cut by the three faces of the shifted copy
  // through its corner (0.25, 0.25, 0.25), and by nothing else of it.
  EXPECT_EQ(check_message(s),
            "'s': 3 self-intersections (triangles 3 and 4, triangles 3 and 5, triangles 3 and 6)");
  EXPECT_FALSE(diagnose_surface(s, false).self_intersections_checked);
  EXPECT_TRUE(diagnose_surface(s, false).clean(true));
  TriangleSurface r = s;
  EXPECT_EQ(repair_surface(r).summary(), "nothing to repair");
  EXPECT_EQ(check_message(r), check_message(s));  // never "fixed"
}

TEST(SurfaceCheck, FoldedPairOnASharedEdge) {
  // Two triangles on edge 0-1 in the plane z = 0, the second folded over the
  // first; and flat (not folded) for contrast.
  TriangleSurface folded =
      surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 0}}, {{0, 1, 2}, {1, 0, 3}});
  EXPECT_EQ(check_message(folded, false), "'s': 1 self-intersection (triangles 0 and 1)");
  TriangleSurface flat = folded;
  flat.points[3] = {0.5, -0.5, 0};
  EXPECT_EQ(check_message(flat, false), kPassed);
  // Bent out of the plane: fine too.
  flat.points[3] = {0.5, 0.5, 1e-9};
  EXPECT_EQ(check_message(flat, false), kPassed);
}

TEST(SurfaceCheck, CoplanarOverlaps) {
  // No shared vertex; then sharing vertex 0, one inside the other's corner;
  // then sharing vertex 0, side by side.
  TriangleSurface apart =
      surface({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, 0}, {3, 0.5, 0}, {0.5, 3, 0}},
              {{0, 1, 2}, {3, 4, 5}});
  EXPECT_EQ(check_message(apart, false), "'s': 1 self-intersection (triangles 0 and 1)");
  TriangleSurface nested =
      surface({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 0.2, 0}, {0.2, 1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_EQ(check_message(nested, false),
            "'s': 1 non-manifold vertex (vertex 0); 1 self-intersection (triangles 0 and 1)");
  TriangleSurface side =
      surface({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {-1, 0, 0}, {0, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_EQ(check_message(side, false), "'s': 1 non-manifold vertex (vertex 0)");
}

TEST(SurfaceCheck, BadPointsAndIndices) {
  TriangleSurface s = tetrahedron();
  s.points[3] = {std::nan(""), 0, 1};
  s.triangles.push_back({0, 1, 9});
  s.patch.push_back(1);
  EXPECT_EQ(check_message(s),
            "'s': 1 point not finite or out of range (point 3); 1 triangle with a vertex index not "
            "below the 4 points (triangle 4)");
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.degenerate_triangles.count, 0u);  // not decided on a bad point
  TriangleSurface r = s;
  EXPECT_EQ(repair_surface(r).summary(), "nothing to repair");
  EXPECT_EQ(r.triangles, s.triangles);
}

TEST(SurfaceCheck, Patches) {
  TriangleSurface s = tetrahedron();
  s.patch = {1, 0, 2, -4};
  EXPECT_EQ(check_message(s), "'s': 2 triangles with a patch below 1 (triangle 1, triangle 3)");
  s.patch.clear();
  EXPECT_EQ(check_message(s), "'s': 0 patches for 4 triangles");
  // Repair keeps a patch array of the wrong size as it is.
  s.triangles.push_back(s.triangles[0]);
  EXPECT_EQ(repair_surface(s).summary(), "dropped 1 duplicate triangle");
  EXPECT_TRUE(s.patch.empty());
}

// Random small surfaces on a 3x3x3 grid, with repeated and out-of-range
// indices and a non-finite point: diagnosis and repair never fail, and after
// a repair nothing repairable is left (unless a piece could not be oriented).
TEST(SurfaceCheck, RandomSurfacesRepairToNothingRepairable) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> coord(0, 2), count(1, 30);
  for (int round = 0; round < 300; ++round) {
    TriangleSurface s;
    const int np = count(rng);
    for (int i = 0; i < np; ++i) {
      s.points.push_back({double(coord(rng)), double(coord(rng)), double(coord(rng))});
    }
    if (round % 5 == 0) s.points[0].y = std::nan("");
    std::uniform_int_distribution<uint32_t> index(0, static_cast<uint32_t>(np + (round % 7 == 0)));
    const int nt = count(rng);
    for (int t = 0; t < nt; ++t) s.triangles.push_back({index(rng), index(rng), index(rng)});
    s.patch.assign(s.triangles.size(), 1);
    const SurfaceDiagnosis before = diagnose_surface(s);
    const std::string message = describe_faults(before, true);
    EXPECT_EQ(message.find('\n'), std::string::npos);
    const SurfaceRepair r = repair_surface(s);
    const SurfaceDiagnosis after = diagnose_surface(s);
    EXPECT_EQ(after.coincident_vertices.count, 0u) << round;
    EXPECT_EQ(after.degenerate_triangles.count, 0u) << round;
    EXPECT_EQ(after.repeated_index_triangles.count, 0u) << round;
    EXPECT_EQ(after.duplicate_triangles.count, 0u) << round;
    if (r.unorientable_components == 0) {
      EXPECT_EQ(after.inconsistent_edges.count, 0u) << round;
    }
    EXPECT_EQ(after.bad_index_triangles.count, before.bad_index_triangles.count) << round;
    EXPECT_EQ(repair_surface(s).summary().rfind("nothing to repair", 0), 0u) << round;
  }
}

// Two tetrahedra sharing edge 0-1 (four triangles on it), the second inside
// out: each is a closed piece of its own, and repair turns it outward.
TEST(SurfaceCheck, TetrahedraSharingAnEdgeAreOrientedApart) {
  TriangleSurface s = tetrahedron();
  s.points.push_back({0, -1, 0});  // 4
  s.points.push_back({0, 0, -1});  // 5
  // The first turned half a turn about the x axis, inside out.
  for (std::array<uint32_t, 3> t :
       {std::array<uint32_t, 3>{0, 1, 4}, {0, 5, 1}, {0, 4, 5}, {1, 5, 4}}) {
    s.triangles.push_back(t);
    s.patch.push_back(2);
  }
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.self_intersections.count, 0u);
  EXPECT_EQ(d.inconsistent_edges.count, 0u);  // the shared edge is non-manifold, not compared
  EXPECT_EQ(check_message(s), "'s': 1 non-manifold edge (edge 0-1 of triangles 0, 1, 4 and 5)");
  const SurfaceRepair rep = repair_surface(s);
  EXPECT_EQ(rep.summary(), "flipped 4 triangles");
  EXPECT_EQ(rep.oriented_components, 2u);
  ASSERT_EQ(s.triangles.size(), 8u);
  EXPECT_EQ(s.triangles[4], (std::array<uint32_t, 3>{0, 4, 1}));
  EXPECT_EQ(s.patch[4], 2);
}

// A Möbius strip of 10 quads: consistent locally, not globally.
TEST(SurfaceCheck, MoebiusStripCannotBeOriented) {
  const int n = 10;
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    for (double w : {-1.0, 1.0}) {
      const double r = 3 + w * std::cos(t / 2);
      points.push_back({r * std::cos(t), r * std::sin(t), w * std::sin(t / 2)});
    }
  }
  std::vector<std::array<uint32_t, 3>> triangles;
  for (int i = 0; i < n; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1;
    // The last quad joins the first with its two sides exchanged.
    const uint32_t c = i + 1 < n ? 2 * i + 2 : 1, d = i + 1 < n ? 2 * i + 3 : 0;
    triangles.push_back({a, b, c});
    triangles.push_back({b, d, c});
  }
  TriangleSurface s = surface(points, triangles);
  const SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_EQ(d.inconsistent_edges.count, 1u);
  EXPECT_EQ(d.self_intersections.count, 0u);
  EXPECT_EQ(d.boundary_edges.count, 2u * n);
  const SurfaceRepair rep = repair_surface(s);
  EXPECT_EQ(rep.unorientable_components, 1u);
  EXPECT_EQ(rep.flipped_triangles, 0u);
  EXPECT_EQ(rep.summary(), "nothing to repair; 1 piece could not be oriented (triangle 0)");
  EXPECT_EQ(s.triangles, triangles);
}

// Correctness at scale (bench/bench_surface_check times the same surface).
TEST(SurfaceCheck, LargeTorus) {
  TriangleSurface s = test::torus(400, 125, 3.0, 1.0);  // 100000 triangles
  ASSERT_EQ(s.triangles.size(), 100000u);
  SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_TRUE(d.clean(true)) << describe_faults(d, true);
  ASSERT_EQ(d.components.size(), 1u);
  EXPECT_TRUE(d.components[0].closed);
  EXPECT_NEAR(d.components[0].signed_volume, 2 * std::numbers::pi * std::numbers::pi * 3, 0.1);

  // Vertex (0, 0) at (4, 0, 0) pushed through the tube's inner wall (x = 2).
  s.points[0] = {1.5, 0, 0};
  d = diagnose_surface(s);
  EXPECT_GT(d.self_intersections.count, 0u);
  EXPECT_EQ(d.boundary_edges.count + d.degenerate_triangles.count, 0u);
  // Every pair reported has a triangle around vertex 0.
  auto has0 = [](const std::array<uint32_t, 3>& t) { return t[0] == 0 || t[1] == 0 || t[2] == 0; };
  for (const SurfaceIdPair& p : d.self_intersections.first) {
    EXPECT_TRUE(has0(s.triangles[p.first]) || has0(s.triangles[p.second]))
        << p.first << " " << p.second;
  }

  TriangleSurface r = test::torus(400, 125, 3.0, 1.0);
  for (auto& t : r.triangles) std::swap(t[1], t[2]);
  const SurfaceRepair rep = repair_surface(r);
  EXPECT_EQ(rep.flipped_triangles, 100000u);
  EXPECT_EQ(r.triangles, test::torus(400, 125, 3.0, 1.0).triangles);
}

TEST(SurfaceCheck, FlatFaces) {
  TriangleSurface s = test::grid_cube(12);
  SurfaceDiagnosis d = diagnose_surface(s);
  EXPECT_TRUE(d.clean(true)) << describe_faults(d, true);
  EXPECT_NEAR(d.components[0].signed_volume, 1.0, 1e-12);
  // A vertex inside the face z = 0 slid, in the face, past its neighbours:
  // its triangles fold over theirs (coplanar overlaps only).
  for (Vec3& p : s.points) {
    if (p == Vec3{5.0 / 12, 5.0 / 12, 0}) p = {7.5 / 12, 6.5 / 12, 0};
  }
  d = diagnose_surface(s);
  EXPECT_GT(d.self_intersections.count, 3u);
  EXPECT_EQ(d.boundary_edges.count + d.inconsistent_edges.count, 0u);
}

// The tree's candidates and the per-pair dispatch against every pair: a
// torus crumpled by random moves (many intersections, folds and touching
// pairs), with a few vertices moved onto others (coincident vertices).
TEST(SurfaceCheck, SelfIntersectionsMatchBruteForce) {
  TriangleSurface s = test::torus(24, 12, 3.0, 1.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> move(-0.4, 0.4);
  for (Vec3& p : s.points) p += Vec3{move(rng), move(rng), move(rng)};
  s.points[7] = s.points[100];
  s.points[30] = s.points[31];
  const SurfaceDiagnosis d = diagnose_surface(s);
  // Canonical ids as the check defines them: the smallest with equal coordinates.
  std::vector<uint32_t> canonical(s.points.size());
  for (uint32_t v = 0; v < s.points.size(); ++v) {
    canonical[v] = v;
    for (uint32_t w = 0; w < v; ++w) {
      if (s.points[w] == s.points[v]) {
        canonical[v] = w;
        break;
      }
    }
  }
  auto corner = [&](uint32_t t, int k) { return s.points[s.triangles[t][k]]; };
  std::vector<SurfaceIdPair> found;
  const uint32_t n = static_cast<uint32_t>(s.triangles.size());
  for (uint32_t i = 0; i < n; ++i) {
    if (geometry::collinear(corner(i, 0), corner(i, 1), corner(i, 2))) continue;
    for (uint32_t j = i + 1; j < n; ++j) {
      if (geometry::collinear(corner(j, 0), corner(j, 1), corner(j, 2))) continue;
      std::vector<uint32_t> a, b, shared, own_a, own_b;
      for (int k = 0; k < 3; ++k) {
        a.push_back(canonical[s.triangles[i][k]]);
        b.push_back(canonical[s.triangles[j][k]]);
      }
      for (uint32_t v : a) {
        (std::count(b.begin(), b.end(), v) ? shared : own_a).push_back(v);
      }
      for (uint32_t v : b) {
        if (!std::count(a.begin(), a.end(), v)) own_b.push_back(v);
      }
      const auto& p = s.points;
      bool meet = false;
      if (shared.empty()) {
        meet = geometry::triangles_meet(p[a[0]], p[a[1]], p[a[2]], p[b[0]], p[b[1]], p[b[2]]);
      } else if (shared.size() == 1) {
        meet = geometry::triangles_meet_beyond_vertex(p[shared[0]], p[own_a[0]], p[own_a[1]],
                                                      p[own_b[0]], p[own_b[1]]);
      } else if (shared.size() == 2) {
        meet = geometry::triangles_meet_beyond_edge(p[shared[0]], p[shared[1]], p[own_a[0]],
                                                    p[own_b[0]]);
      }
      if (meet) found.push_back({i, j});
    }
  }
  EXPECT_GT(found.size(), 20u);
  EXPECT_EQ(d.self_intersections.count, found.size());
  found.resize(std::min<size_t>(found.size(), 5));
  EXPECT_EQ(d.self_intersections.first, found);
  EXPECT_EQ(d.coincident_vertices.count, 2u);
}

TEST(SurfaceCheck, RepairIsIdempotent) {
  TriangleSurface s = test::torus(30, 10, 3.0, 1.0);
  for (size_t t = 0; t < s.triangles.size(); t += 7)
    std::swap(s.triangles[t][0], s.triangles[t][1]);
  // Vertex 3 repeated as a new point, used by the first triangle at 3 only.
  s.points.push_back(s.points[3]);
  for (auto& v : *std::find_if(s.triangles.begin(), s.triangles.end(), [](const auto& t) {
         return std::count(t.begin(), t.end(), 3u) > 0;
       })) {
    if (v == 3) v = static_cast<uint32_t>(s.points.size() - 1);
  }
  s.triangles.push_back(s.triangles[4]);
  s.patch.push_back(1);
  EXPECT_TRUE(diagnose_surface(s).repairable());
  const SurfaceRepair first = repair_surface(s);
  EXPECT_EQ(first.summary(), "merged 1 vertex, dropped 1 duplicate triangle, flipped 86 triangles");
  EXPECT_EQ(check_message(s), kPassed);
  const TriangleSurface once = s;
  EXPECT_EQ(repair_surface(s).summary(), "nothing to repair");
  EXPECT_EQ(s.triangles, once.triangles);
}

const std::string kCorpus = std::string(TESSA_SOURCE_DIR) + "/tests/domain/bad_surface_checks";

TEST(SurfaceCheckCorpus, BadSurfacesGiveTheirMessage) {
  const auto expected = test::expected_messages(kCorpus);
  EXPECT_GE(expected.size(), 8u);
  for (const auto& [name, message] : expected) {
    const std::string path = kCorpus + "/" + name;
    ASSERT_TRUE(std::filesystem::is_regular_file(path)) << "expected.tsv lists a missing " << name;
    const TriangleSurface s = read_off(path);
    EXPECT_EQ(error_of([&] { check_surface(s, name, true); }), message) << name;
  }
  for (const auto& entry : std::filesystem::directory_iterator(kCorpus)) {
    const std::string name = entry.path().filename().string();
    if (name != "expected.tsv") {
      EXPECT_TRUE(expected.count(name)) << name << " is not in expected.tsv";
    }
  }
}

}  // namespace
}  // namespace tessa
