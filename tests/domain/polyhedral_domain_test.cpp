// The polyhedral domain: labels by parity for nested, bounded and complex
// inputs, patches and their sides, crossings, the errors it names, and whole
// runs of make_mesh on triangle surfaces (volume and surface-only).
#include "domain/polyhedral_domain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>

#include "common/criteria.hpp"
#include "common/surfaces.hpp"
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"

namespace tessa::test {
namespace {

using domain::PolyhedralDomain;

PolyhedralSurface named(TriangleSurface s, std::string name) {
  PolyhedralSurface p;
  p.surface = std::move(s);
  p.name = std::move(name);
  return p;
}

std::string input_error(const PolyhedralInput& in) {
  try {
    PolyhedralDomain d(in);
    return "(no error)";
  } catch (const InputError& e) {
    return e.what();
  }
}

// Volume of the tetrahedra of each subdomain.
std::map<int, double> volumes(const Mesh& m) {
  std::map<int, double> v;
  for (size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& q = m.tetrahedra[t];
    const Vec3 a = m.vertices[q[0]];
    v[m.tetrahedron_subdomain[t]] +=
        std::abs(dot(m.vertices[q[1]] - a, cross(m.vertices[q[2]] - a, m.vertices[q[3]] - a))) / 6;
  }
  return v;
}

double ball(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

std::string util_point(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.17g, %.17g, %.17g)", p.x, p.y, p.z);
  return text;
}

// A square [-h, h]^2 at height z, n x n squares cut into triangles: an open
// surface.
TriangleSurface square_sheet(double h, double z, int n) {
  TriangleSurface s;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) s.points.push_back({-h + 2 * h * i / n, -h + 2 * h * j / n, z});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      s.triangles.push_back({a, b, d});
      s.triangles.push_back({a, d, c});
    }
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

TEST(PolyhedralDomain, NestedSpheresTakeTheInnermostLabel) {
  PolyhedralInput in;
  in.surfaces.push_back(named(icosphere(3, 1.0), "outer"));
  in.surfaces.push_back(named(icosphere(3, 0.5), "inner"));
  const PolyhedralDomain d(in);
  EXPECT_EQ(d.subdomain({0, 0, 0}), 2);
  EXPECT_EQ(d.subdomain({0.7, 0.1, 0.05}), 1);
  EXPECT_EQ(d.subdomain({1.5, 0, 0}), 0);
  EXPECT_EQ(d.subdomain({0, 0, 1.0}), d.subdomain({0, 0, 1.0}));  // a vertex: defined
  ASSERT_EQ(d.patch_count(), 2);
  EXPECT_EQ(d.patch_sides(1), std::make_pair(0, 1));
  EXPECT_EQ(d.patch_sides(2), std::make_pair(1, 2));
  EXPECT_EQ(d.patch_sides(3), std::make_pair(0, 0));
  // The first crossing from the centre outwards is the inner sphere's.
  const auto hit = d.intersect({0, 0, 0}, {2, 0.01, 0.02});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->patch, 2);
  EXPECT_NEAR(norm(hit->point), 0.5, 0.01);
  EXPECT_FALSE(d.crossings_follow_labels());
}

// Regression: the circumcentre of a nearly flat tetrahedron outside a planar
// face is at about 1e18, and a dual segment from there was hit at a point off
// by thousands (its length times the rounding unit), snapped to some vertex of
// the input: on the manual's polyhedral complex, refinement then put points
// an ulp apart along an edge without end. The segment is clipped to the box.
TEST(PolyhedralDomain, HitFromAFarEndIsAccurate) {
  PolyhedralInput in;
  in.surfaces.push_back(named(box_surface({0, 0, 0}, {1, 1, 1}), "box"));
  const PolyhedralDomain d(in);
  const Vec3 far{-9e18, 0.3, -6e16}, near{0.6, 0.4, 0.5};
  const auto hit = d.intersect(far, near);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->point.x, 0.0);
  // On the line from near towards far: y and z move by 1/90 and 1/150 of x.
  const Vec3 dir = far - near;
  const double s = (hit->point.x - near.x) / dir.x;
  EXPECT_NEAR(hit->point.y, near.y + s * dir.y, 1e-12);
  EXPECT_NEAR(hit->point.z, near.z + s * dir.z, 1e-12);
  EXPECT_FALSE(d.intersect(far, {-1, 0.5, 0.5}));  // the part in the box misses it
}

TEST(PolyhedralDomain, OrientationDoesNotMatterAndSamePointsMerge) {
  TriangleSurface s = icosphere(2);
  for (size_t t = 0; t < s.triangles.size(); t += 3)
    std::swap(s.triangles[t][1], s.triangles[t][2]);
  // Every triangle with its own copies of its corners: merged by coordinates.
  TriangleSurface soup;
  for (const auto& t : s.triangles) {
    const uint32_t base = uint32_t(soup.points.size());
    for (uint32_t v : t) soup.points.push_back(s.points[v]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  soup.patch.assign(soup.triangles.size(), 1);
  PolyhedralInput in;
  in.surfaces.push_back(named(soup, "soup"));
  // Strict by default: the flipped triangles and the coincident points are
  // faults, which repair fixes.
  const std::string e = input_error(in);
  EXPECT_EQ(e.substr(0, 31), "'soup': not closed: 960 boundar") << e;
  EXPECT_NE(e.find("repair would merge coincident vertices"), std::string::npos) << e;
  in.repair = true;
  EXPECT_EQ(input_error(in), "(no error)");
  in.repair = false;
  in.check = false;
  const PolyhedralDomain d(in);
  EXPECT_EQ(d.points().size(), s.points.size());
  EXPECT_EQ(d.subdomain({0.1, 0.2, 0.3}), 1);
  EXPECT_EQ(d.subdomain({0.1, 1.2, 0.3}), 0);
}

TEST(PolyhedralDomain, BoundingSurfaceWithOpenAndClosedInnerSurfaces) {
  PolyhedralInput in;
  in.bounding.push_back(named(box_surface({-1, -1, -1}, {1, 1, 1}), "box"));
  in.surfaces.push_back(named(square_sheet(0.5, 0.25, 4), "sheet"));
  in.surfaces.push_back(named(icosphere(2, 0.3, {0, 0, -0.5}), "ball"));
  const PolyhedralDomain d(in);
  EXPECT_EQ(d.subdomain({0, 0, 0.5}), 1);
  EXPECT_EQ(d.subdomain({0, 0, 0}), 1);     // the sheet separates nothing
  EXPECT_EQ(d.subdomain({0, 0, -0.5}), 3);  // inside the ball: surfaces[1] is 3
  EXPECT_EQ(d.subdomain({2, 0, 0}), 0);
  ASSERT_EQ(d.patch_count(), 3);
  EXPECT_EQ(d.patch_sides(1), std::make_pair(0, 1));
  EXPECT_EQ(d.patch_sides(2), std::make_pair(1, 1));
  EXPECT_EQ(d.patch_sides(3), std::make_pair(1, 3));
  const auto hit = d.intersect({0, 0, 0}, {0, 0, 0.5});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->patch, 2);
  EXPECT_DOUBLE_EQ(hit->point.z, 0.25);
}

// Two unit cubes side by side, as a complex of three patches: the left
// cube's outer faces (1 | 0), the right one's (2 | 0) and the shared face.
PolyhedralInput two_cubes() {
  const TriangleSurface left = box_surface({-1, 0, 0}, {0, 1, 1});
  const TriangleSurface right = box_surface({0, 0, 0}, {1, 1, 1});
  auto faces = [](const TriangleSurface& s, bool shared) {
    TriangleSurface out;
    out.points = s.points;
    for (const auto& t : s.triangles) {
      const bool on_shared =
          s.points[t[0]].x == 0 && s.points[t[1]].x == 0 && s.points[t[2]].x == 0;
      if (on_shared == shared) out.triangles.push_back(t);
    }
    out.patch.assign(out.triangles.size(), 1);
    return out;
  };
  PolyhedralInput in;
  in.complex = true;
  in.surfaces.push_back(named(faces(left, false), "left"));
  in.surfaces.back().sides = {0, 1};
  in.surfaces.push_back(named(faces(right, false), "right"));
  in.surfaces.back().sides = {0, 2};
  // The shared face seen from the left cube: its outward normal is +x, into
  // the right cube.
  in.surfaces.push_back(named(faces(left, true), "shared"));
  in.surfaces.back().sides = {2, 1};
  return in;
}

TEST(PolyhedralDomain, ComplexLabelsEachSubdomainByItsOwnBoundary) {
  const PolyhedralDomain d(two_cubes());
  EXPECT_EQ(d.subdomain({-0.5, 0.5, 0.5}), 1);
  EXPECT_EQ(d.subdomain({0.5, 0.5, 0.5}), 2);
  EXPECT_EQ(d.subdomain({1.5, 0.5, 0.5}), 0);
  EXPECT_EQ(d.subdomain({0.5, 0.5, 1.5}), 0);
  EXPECT_EQ(d.subdomain_count(), 2);
  ASSERT_EQ(d.patch_count(), 3);
  EXPECT_EQ(d.patch_sides(3), std::make_pair(1, 2));
}

TEST(PolyhedralDomain, NamesWhatIsWrong) {
  PolyhedralInput empty;
  EXPECT_EQ(input_error(empty), "a polyhedral domain needs at least one surface");
  PolyhedralInput open_bound;
  TriangleSurface cut = box_surface({0, 0, 0}, {1, 1, 1});
  cut.triangles.pop_back();
  cut.patch.pop_back();
  open_bound.bounding.push_back(named(cut, "cut.off"));
  EXPECT_EQ(input_error(open_bound),
            "'cut.off': not closed: 3 boundary edges (edge 1-5 of triangle 4, edge 1-7 of "
            "triangle 10, edge 5-7 of triangle 2)");
  open_bound.check = false;  // the domain's own test
  EXPECT_EQ(input_error(open_bound),
            "'cut.off', the bounding surface, is not closed: 3 edges are met by an odd number "
            "of its triangles (first: edge (1, 0, 0) - (1, 0, 1))");
  PolyhedralInput no_triangles;
  no_triangles.surfaces.push_back(named(TriangleSurface{}, "void.stl"));
  EXPECT_EQ(input_error(no_triangles), "'void.stl' has no triangles");
  PolyhedralInput sides_without_complex;
  sides_without_complex.surfaces.push_back(named(icosphere(1), ""));
  sides_without_complex.surfaces.back().sides = {0, 1};
  EXPECT_EQ(input_error(sides_without_complex),
            "surface 1 has subdomain pairs, which only a complex takes "
            "(PolyhedralInput::complex)");
  PolyhedralInput unclosed = two_cubes();
  unclosed.surfaces.pop_back();  // the shared face missing: neither cube closes
  EXPECT_EQ(input_error(unclosed),
            "the complex's subdomain 1 is not closed: 4 edges are met by an odd number of the "
            "triangles that have it on a side (first: edge (0, 1, 0) - (0, 0, 0) of 'left' "
            "triangle 1)");
  PolyhedralInput same = two_cubes();
  same.surfaces[0].sides = {1, 1};
  EXPECT_EQ(input_error(same), "'left': subdomain pair (1, 1) must name two different subdomains");
}

TEST(PolyhedralDomain, SurfacesThatCrossAreRefused) {
  PolyhedralInput in;
  in.surfaces.push_back(named(icosphere(2, 1.0), "a.off"));
  in.surfaces.push_back(named(icosphere(2, 1.0, {1.5, 0, 0}), "b.off"));
  const std::string e = input_error(in);
  EXPECT_EQ(e.substr(0, 25), "'a.off' and 'b.off' cross") << e;
  EXPECT_NE(e.find("of triangles meet (first: triangle"), std::string::npos) << e;
  in.surfaces[1] = named(icosphere(2, 1.0, {2.5, 0, 0}), "b.off");  // apart: fine
  EXPECT_EQ(input_error(in), "(no error)");
}

TEST(PolyhedralDomain, InitialPointsLieOnEveryComponent) {
  PolyhedralInput in;
  TriangleSurface two = icosphere(3, 1.0);
  const TriangleSurface tiny = icosphere(0, 0.01, {3, 0, 0});
  const uint32_t base = uint32_t(two.points.size());
  two.points.insert(two.points.end(), tiny.points.begin(), tiny.points.end());
  for (auto t : tiny.triangles) two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  two.patch.assign(two.triangles.size(), 1);
  in.surfaces.push_back(named(two, "two"));
  const PolyhedralDomain d(in);
  const auto pts = d.initial_points(24, 1);
  int near_tiny = 0;
  for (const auto& p : pts) {
    if (norm(p.point - Vec3{3, 0, 0}) < 0.011)
      ++near_tiny;
    else
      EXPECT_NEAR(norm(p.point), 1.0, 0.01);
    EXPECT_EQ(p.patch, 1);
  }
  EXPECT_GE(near_tiny, PolyhedralDomain::kPointsPerComponent);
  EXPECT_EQ(pts.size(), d.initial_points(24, 1).size());
  EXPECT_NE(pts[0].point, d.initial_points(24, 2)[0].point);
}

TEST(PolyhedralMesh, ClosedSphereGivesAValidMeshOfItsVolume) {
  PolyhedralInput in;
  in.surfaces.push_back(named(icosphere(4), "sphere"));
  const auto d = make_polyhedral_domain(in);
  MeshOptions o;
  o.validate = true;
  const Mesh m = make_mesh(*d, sphere_criteria(0.2), o);
  EXPECT_EQ(m.stop_reason, StopReason::done);
  const auto v = volumes(m);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v.at(1), ball(1), 0.04 * ball(1));
  ASSERT_FALSE(m.triangles.empty());
  for (size_t t = 0; t < m.triangles.size(); ++t) EXPECT_EQ(m.triangle_patch[t], 1);
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    if (m.vertex_dimension[i] == 2) {
      EXPECT_NEAR(norm(m.vertices[i]), 1.0, 0.01);
    }
  }
  const auto q = quality(m);
  EXPECT_GE(q.dihedral_min, 10.0);
  EXPECT_EQ(q.inverted_tetrahedra, 0u);
}

TEST(PolyhedralMesh, NestedAndComplexDomainsKeepTheirSubdomains) {
  PolyhedralInput nested;
  nested.surfaces.push_back(named(icosphere(4, 1.0), "outer"));
  nested.surfaces.push_back(named(icosphere(3, 0.5), "inner"));
  const auto d = make_polyhedral_domain(nested);
  const Mesh m = make_mesh(*d, sphere_criteria(0.15), {});
  const auto v = volumes(m);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v.at(1), ball(1) - ball(0.5), 0.05 * ball(1));
  EXPECT_NEAR(v.at(2), ball(0.5), 0.06 * ball(0.5));
  const auto c = make_polyhedral_domain(two_cubes());
  MeshCriteria cube = sphere_criteria(0.25);
  const Mesh mc = make_mesh(*c, cube, {});
  const auto vc = volumes(mc);
  ASSERT_EQ(vc.size(), 2u);
  EXPECT_NEAR(vc.at(1), 1.0, 0.02);
  EXPECT_NEAR(vc.at(2), 1.0, 0.02);
}

TEST(PolyhedralMesh, OpenSurfaceInsideABoundingBoxIsAnInternalPatch) {
  PolyhedralInput in;
  in.bounding.push_back(named(box_surface({-1, -1, -1}, {1, 1, 1}), "box"));
  in.surfaces.push_back(named(square_sheet(0.5, 0.1, 4), "sheet"));
  const auto d = make_polyhedral_domain(in);
  const Mesh m = make_mesh(*d, sphere_criteria(0.3), {});
  size_t on_sheet = 0;
  double area = 0;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.triangle_patch[t] != 2) continue;
    ++on_sheet;
    EXPECT_EQ(m.triangle_sides[t], (std::array<int, 2>{1, 1}));
    const auto& f = m.triangles[t];
    area +=
        0.5 * norm(cross(m.vertices[f[1]] - m.vertices[f[0]], m.vertices[f[2]] - m.vertices[f[0]]));
    for (uint32_t v : f) EXPECT_NEAR(m.vertices[v].z, 0.1, 1e-9);
  }
  EXPECT_GT(on_sheet, 8u);
  // The sheet's border is not protected (the features issue adds borders):
  // the restricted triangulation covers it up to about half a facet size
  // from the border, never beyond it.
  EXPECT_GT(area, 0.6);
  EXPECT_LT(area, 1.0 + 1e-9);
  EXPECT_NEAR(volumes(m).at(1), 8.0, 0.05);
}

TEST(PolyhedralMesh, SurfaceOnlyRemeshesAnOpenSurface) {
  // The upper half of a sphere: open, no volume.
  TriangleSurface s = icosphere(4);
  TriangleSurface half;
  half.points = s.points;
  for (const auto& t : s.triangles)
    if (s.points[t[0]].z + s.points[t[1]].z + s.points[t[2]].z > 0) half.triangles.push_back(t);
  half.patch.assign(half.triangles.size(), 1);
  PolyhedralInput in;
  in.surfaces.push_back(named(half, "dome"));
  EXPECT_EQ(input_error(in).substr(0, 33), "'dome': not closed: 96 boundary e");
  in.surface_only = true;
  const auto d = make_polyhedral_domain(in);
  EXPECT_EQ(d->patch_sides(1), std::make_pair(0, 0));
  MeshOptions o;
  o.surface_only = true;
  const Mesh m = make_mesh(*d, sphere_criteria(0.2), o);
  EXPECT_TRUE(m.tetrahedra.empty());
  ASSERT_GT(m.triangles.size(), 50u);
  for (const Vec3& p : m.vertices) {
    EXPECT_NEAR(norm(p), 1.0, 0.01);
    EXPECT_GT(p.z, -0.2);
  }
  // Without surface_only there is no volume to mesh.
  EXPECT_THROW(make_mesh(*d, sphere_criteria(0.2), {}), DomainError);
}

TEST(PolyhedralMesh, SameSeedSameMesh) {
  PolyhedralInput in;
  in.surfaces.push_back(named(icosphere(3), "sphere"));
  const auto d = make_polyhedral_domain(in);
  const Mesh a = make_mesh(*d, sphere_criteria(0.3), {});
  const Mesh b = make_mesh(*d, sphere_criteria(0.3), {});
  EXPECT_EQ(a.vertices.size(), b.vertices.size());
  EXPECT_TRUE(a.vertices == b.vertices);
  EXPECT_TRUE(a.tetrahedra == b.tetrahedra);
}

// The manual's hybrid domain: a polyhedral cube [0, 1.2]^3 (subdomain 1, it
// comes first) and the implicit unit sphere (its subdomain 1, offset to 2).
TEST(HybridDomain, CubeBeforeSphere) {
  PolyhedralInput cube;
  cube.surfaces.push_back(named(box_surface({0, 0, 0}, {1.2, 1.2, 1.2}), "cube"));
  std::vector<DomainPart> parts;
  parts.push_back({std::shared_ptr<const Domain>(make_polyhedral_domain(cube)), 0});
  parts.push_back({std::shared_ptr<const Domain>(make_implicit_domain(
                       [](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2.0})),
                   1});
  const auto d = make_hybrid_domain(parts);
  EXPECT_EQ(d->subdomain({0.5, 0.5, 0.5}), 1);
  EXPECT_EQ(d->subdomain({1.1, 1.1, 1.1}), 1);
  EXPECT_EQ(d->subdomain({-0.5, 0, 0}), 2);
  EXPECT_EQ(d->subdomain({-1.5, 0, 0}), 0);
  // The sphere's surface inside the cube is no surface of the hybrid.
  EXPECT_FALSE(d->intersect({0.1, 0.1, 0.1}, {1.1, 1.1, 1.0}));
  const auto hit = d->intersect({-0.5, 0.5, 0.5}, {0.5, 0.5, 0.5});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x, 0.0, 1e-12);  // on the cube's face, not the bracket's middle
  EXPECT_EQ(d->patch_sides(hit->patch), std::make_pair(1, 2));
  const Mesh m = make_mesh(*d, sphere_criteria(0.15), {});
  const auto v = volumes(m);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v.at(1), 1.2 * 1.2 * 1.2, 0.03);
  EXPECT_NEAR(v.at(2), 7.0 / 8.0 * ball(1), 0.05 * ball(1));
  EXPECT_THROW(make_hybrid_domain({}), DomainError);
}

// The grid's shortcuts (a label per region of cells no triangle comes near,
// candidate triangles near short segments) answer what the ray and the tree
// answer, on nested spheres, a bounded sheet and a complex, at random points
// and segments of every length, and at points on the grid's cell faces.
TEST(PolyhedralDomain, GridAnswersAsTheRayAndTheTree) {
  std::vector<PolyhedralInput> inputs(3);
  inputs[0].surfaces.push_back(named(icosphere(3, 1.0), "outer"));
  inputs[0].surfaces.push_back(named(icosphere(2, 0.5, {0.1, 0, 0}), "inner"));
  inputs[1].bounding.push_back(named(box_surface({-1, -1, -1}, {1, 1, 1}), "box"));
  inputs[1].surfaces.push_back(named(square_sheet(0.5, 0.25, 4), "sheet"));
  inputs[2] = two_cubes();
  uint64_t state = 12345;
  auto unit = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * 0x1.0p-53;
  };
  for (const auto& in : inputs) {
    const PolyhedralDomain d(in);
    const Bbox b = d.bbox();
    auto random_point = [&] {
      Vec3 p;
      for (int i = 0; i < 3; ++i) p[i] = b.min[i] - 0.1 + (b.max[i] - b.min[i] + 0.2) * unit();
      return p;
    };
    size_t hits = 0;
    for (int k = 0; k < 4000; ++k) {
      const Vec3 p = random_point();
      // Snapped to a grid-aligned coordinate now and then: on cell faces.
      Vec3 q = p;
      if (k % 4 == 0) q.x = std::round(q.x * 8) / 8;
      ASSERT_EQ(d.subdomain(q), d.subdomain_by_ray(q)) << util_point(q);
      const double len = std::pow(10.0, -3 + 3 * unit());
      const Vec3 e = p + len * Vec3{unit() - 0.5, unit() - 0.5, unit() - 0.5};
      const auto fast = d.intersect(p, e);
      const auto slow = d.tree().first_hit(p, e);
      ASSERT_EQ(bool(fast), bool(slow)) << util_point(p) << " " << util_point(e);
      if (fast) {
        ++hits;
        // Equal but for the clipping of segments that leave the box, which
        // moves the parameter by rounding.
        EXPECT_LT(norm(fast->point - slow->point), 1e-12) << util_point(p);
        EXPECT_EQ(fast->patch, d.triangle_patch(slow->triangle));
      }
    }
    EXPECT_GT(hits, 20u);
  }
}

}  // namespace
}  // namespace tessa::test
