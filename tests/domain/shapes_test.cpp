// Built-in shapes (tessa/shapes.hpp, implemented in the domain layer): each
// fits inside its bounding sphere, has a non-empty inside and initial points
// on its boundary.
#include "tessa/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "domain/labeled_domain.hpp"
#include "util/format.hpp"

namespace tessa {
namespace {

TEST(Shapes, NamesAreUniqueAndFound) {
  std::set<std::string> names;
  for (const Shape& s : builtin_shapes()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_EQ(find_shape(s.name), &s);
    EXPECT_FALSE(s.description.empty());
    EXPECT_FALSE(s.functions.empty());
  }
  for (const char* name : {"sphere", "ellipsoid", "torus", "chair", "tanglecube", "klein",
                           "torus_sphere", "nested_spheres", "sphere_pair"}) {
    EXPECT_NE(find_shape(name), nullptr) << name;
  }
  EXPECT_EQ(find_shape("teapot"), nullptr);
}

TEST(Shapes, InsideTheirBoundingSphere) {
  for (const Shape& s : builtin_shapes()) {
    // Every function is positive on a shell just inside the sphere.
    const double R = s.sphere.radius;
    for (double shell : {0.97, 1.0}) {
      for (int i = 0; i <= 60; ++i) {
        for (int j = 0; j < 120; ++j) {
          const double theta = std::numbers::pi * i / 60, phi = std::numbers::pi * j / 60;
          const Vec3 p =
              s.sphere.center + shell * R *
                                    Vec3{std::sin(theta) * std::cos(phi),
                                         std::sin(theta) * std::sin(phi), std::cos(theta)};
          for (std::size_t f = 0; f < s.functions.size(); ++f) {
            ASSERT_GT(s.functions[f](p), 0.0)
                << s.name << " function " << f << " at " << util::format_point(p);
          }
        }
      }
    }
  }
}

TEST(Shapes, NonEmptyWithInitialPoints) {
  for (const Shape& s : builtin_shapes()) {
    auto d = make_shape_domain(s);
    const std::vector<SurfacePoint> points = d->initial_points(30, 1);
    ASSERT_GE(points.size(), 30u) << s.name;
    std::set<int> labels;
    for (const SurfacePoint& p : points) {
      ASSERT_GT(p.patch, 0) << s.name;
      const auto [lo, hi] = d->patch_sides(p.patch);
      ASSERT_LT(lo, hi) << s.name;
      labels.insert(hi);
      // Both sides of the patch are met within the error bound of the point.
      bool seen_lo = false, seen_hi = false;
      const double e = d->error_bound();
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const Vec3 offset{double(dx), double(dy), double(dz)};
            const double len = norm(offset);
            const Vec3 q = len == 0 ? p.point : p.point + (e / len) * offset;
            const int label = d->subdomain(q);
            seen_lo = seen_lo || label == lo;
            seen_hi = seen_hi || label == hi;
          }
        }
      }
      EXPECT_TRUE(seen_lo && seen_hi) << s.name << " at " << util::format_point(p.point);
    }
    EXPECT_GE(*labels.rbegin(), 1);
  }
}

TEST(Shapes, MultiDomainSubdomains) {
  auto d = make_shape_domain(*find_shape("torus_sphere"));
  EXPECT_EQ(d->subdomain({0, 0, 0}), 2);
  EXPECT_EQ(d->subdomain({1.9, 0, 0}), 1);
  EXPECT_EQ(d->subdomain({0, 0, 1.5}), 3);
  EXPECT_EQ(d->subdomain({0, 3, 0}), 0);
  auto nested = make_shape_domain(*find_shape("nested_spheres"));
  EXPECT_EQ(nested->subdomain({0, 0, 0}), 1);
  EXPECT_EQ(nested->subdomain({0, 0.75, 0}), 2);
  auto pair = make_shape_domain(*find_shape("sphere_pair"));
  EXPECT_EQ(pair->subdomain({-0.8, 0, 0}), 1);
  EXPECT_EQ(pair->subdomain({0.8, 0, 0}), 2);
  EXPECT_EQ(pair->subdomain({0, 0, 0}), 3);
}

TEST(Shapes, KleinGradientMatchesFiniteDifferences) {
  // The shell is |k| - eps |grad k|; with eps = 0 it is |k|, so recover the
  // gradient norm as (|k| - shell) / eps and compare with central differences
  // of |k| (away from k = 0).
  const ImplicitFunction shell = find_shape("klein")->functions.front();
  const auto k = [](const Vec3& p) {
    const Vec3 q = 4.0 * p;
    const double r2 = squared_norm(q), a = r2 + 2 * q.y - 1, b = r2 - 2 * q.y - 1;
    return a * (b * b - 8 * q.z * q.z) + 16 * q.x * q.z * b;
  };
  for (const Vec3 p : {Vec3{0.3, 0.1, -0.2}, Vec3{-0.5, 0.4, 0.6}, Vec3{0.05, -0.7, 0.3}}) {
    const double h = 1e-6;
    Vec3 grad;
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 dp;
      dp[axis] = h / 4.0;  // a step of h in q = 4p
      grad[axis] = (k(p + dp) - k(p - dp)) / (2 * h);
    }
    const double expected = std::abs(k(p)) - 0.2 * norm(grad);
    EXPECT_NEAR(shell(p), expected, 1e-5 * (1 + std::abs(expected))) << util::format_point(p);
  }
}

}  // namespace
}  // namespace tessa
