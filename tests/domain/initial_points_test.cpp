// Initial points of labeled domains: on the boundary, on every component
// (small ones that rays from the centre miss, a thin torus), spread, about n of
// them, deterministic; empty for an empty domain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "domain/labeled_domain.hpp"
#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa::domain {
namespace {

double sq(double v) {
  return v * v;
}

struct Ball {
  Vec3 centre;
  double radius;
};

// One big ball at the centre and three small ones (radius 0.05) far from it,
// in directions no handful of rays from the centre would find.
const std::vector<Ball> kBalls = {{{0, 0, 0}, 0.8},
                                  {{1.37, 0.21, -0.13}, 0.05},
                                  {{-0.52, 1.23, 0.49}, 0.05},
                                  {{0.31, -0.66, -1.21}, 0.05}};

std::unique_ptr<Domain> balls_domain() {
  return make_implicit_domain(
      [](const Vec3& p) {
        double f = std::numeric_limits<double>::infinity();
        for (const Ball& b : kBalls) f = std::min(f, squared_distance(p, b.centre) - sq(b.radius));
        return f;
      },
      {{0, 0, 0}, 1.6});
}

// Index of the ball a boundary point is on, or -1.
int ball_of(const Vec3& p, double tolerance) {
  for (std::size_t i = 0; i < kBalls.size(); ++i) {
    if (std::abs(norm(p - kBalls[i].centre) - kBalls[i].radius) <= tolerance) return int(i);
  }
  return -1;
}

TEST(InitialPoints, EveryComponentOfDisjointBalls) {
  auto d = balls_domain();
  for (int n : {0, 1, 20, 200}) {
    const std::vector<SurfacePoint> points = d->initial_points(n, 1);
    std::vector<int> per_ball(kBalls.size(), 0);
    for (const SurfacePoint& s : points) {
      const int b = ball_of(s.point, d->error_bound());
      ASSERT_GE(b, 0) << util::format_point(s.point);
      ++per_ball[b];
      EXPECT_EQ(s.patch, 1);
    }
    for (std::size_t b = 0; b < kBalls.size(); ++b) {
      EXPECT_GE(per_ball[b], 4) << "ball " << b << ", n = " << n;
    }
    EXPECT_GE(int(points.size()), n);
    EXPECT_LE(int(points.size()), 2 * n + 8 * int(kBalls.size()) + 8);
    // The first points cover every component.
    std::set<int> first;
    for (std::size_t i = 0; i < kBalls.size(); ++i) {
      first.insert(ball_of(points[i].point, d->error_bound()));
    }
    EXPECT_EQ(first.size(), kBalls.size()) << "n = " << n;
  }
}

TEST(InitialPoints, RaysFromTheCentreWouldMissTheSmallBalls) {
  // The premise of the test above: the small balls cover a tiny solid angle.
  double fraction = 0;
  for (std::size_t i = 1; i < kBalls.size(); ++i) {
    fraction += sq(kBalls[i].radius / norm(kBalls[i].centre)) / 4.0;
  }
  EXPECT_LT(fraction, 1e-3);
}

TEST(InitialPoints, ThinTorusAllAround) {
  constexpr double R = 1.0, r = 0.06;
  auto d = make_implicit_domain(
      [](const Vec3& p) { return sq(std::hypot(p.x, p.y) - R) + sq(p.z) - sq(r); },
      {{0, 0, 0}, 1.5});
  const std::vector<SurfacePoint> points = d->initial_points(50, 1);
  ASSERT_GE(points.size(), 50u);
  std::set<int> sectors;
  for (const SurfacePoint& s : points) {
    const Vec3& p = s.point;
    EXPECT_LE(std::abs(std::hypot(std::hypot(p.x, p.y) - R, p.z) - r), d->error_bound());
    const double angle = std::atan2(p.y, p.x) + std::numbers::pi;
    sectors.insert(std::min(11, int(angle / (2 * std::numbers::pi) * 12)));
  }
  EXPECT_EQ(sectors.size(), 12u);  // spread all around the ring
}

TEST(InitialPoints, SpreadOverASphere) {
  auto d =
      make_implicit_domain([](const Vec3& p) { return squared_norm(p) - 1.0; }, {{0, 0, 0}, 2.0});
  const std::vector<SurfacePoint> points = d->initial_points(100, 1);
  EXPECT_GE(points.size(), 100u);
  EXPECT_LE(points.size(), 200u);
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_LE(std::abs(norm(points[i].point) - 1.0), d->error_bound());
    for (std::size_t j = 0; j < i; ++j) {
      closest = std::min(closest, norm(points[i].point - points[j].point));
    }
  }
  // Every octant is used and no two points nearly coincide.
  std::set<int> octants;
  for (const SurfacePoint& s : points) {
    octants.insert((s.point.x > 0) + 2 * (s.point.y > 0) + 4 * (s.point.z > 0));
  }
  EXPECT_EQ(octants.size(), 8u);
  EXPECT_GT(closest, 0.02);
}

TEST(InitialPoints, ManyPointsRefineTheGrid) {
  auto d =
      make_implicit_domain([](const Vec3& p) { return squared_norm(p) - 0.25; }, {{0, 0, 0}, 1.0});
  const std::vector<SurfacePoint> points = d->initial_points(3000, 1);
  EXPECT_GE(points.size(), 3000u);
}

TEST(InitialPoints, Deterministic) {
  auto a = balls_domain();
  auto b = balls_domain();
  const auto pa = a->initial_points(60, 1);
  const auto pb = b->initial_points(60, 1);
  const auto pa2 = a->initial_points(60, 1);
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_EQ(pa.size(), pa2.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].point, pb[i].point);
    EXPECT_EQ(pa[i].point, pa2[i].point);
    EXPECT_EQ(pa[i].patch, pb[i].patch);
  }
}

TEST(InitialPoints, TheSeedShiftsTheGrid) {
  // Seed 1 (the default) keeps the unshifted grid; other seeds shift it by a
  // fraction of a cell, one cell longer so that it still covers the box.
  EXPECT_EQ(LabeledDomain::grid_offset(1), (Vec3{0, 0, 0}));
  for (const uint64_t seed : {0, 2, 3, 99}) {
    const Vec3 o = LabeledDomain::grid_offset(seed);
    EXPECT_EQ(o, LabeledDomain::grid_offset(seed));
    EXPECT_NE(o, LabeledDomain::grid_offset(1));
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(o[a], 0.0);
      EXPECT_LT(o[a], 1.0);
    }
  }
  auto d = balls_domain();
  const auto& labeled = dynamic_cast<const LabeledDomain&>(*d);
  const SamplingGrid g = labeled.sampling_grid(64, 2);
  EXPECT_EQ(g.cells[0], 65);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(g.origin[a], labeled.bbox().min[a]);
    EXPECT_GE(g.origin[a] + g.cells[a] * g.spacing[a], labeled.bbox().max[a]);
  }
  // Another seed, another sample, still on every ball; the same seed, the
  // same sample.
  const auto a = d->initial_points(20, 2), b = d->initial_points(20, 2),
             c = d->initial_points(20, 1);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].point, b[i].point);
  EXPECT_FALSE(a.size() == c.size() && std::equal(a.begin(), a.end(), c.begin(),
                                                  [](const SurfacePoint& x, const SurfacePoint& y) {
                                                    return x.point == y.point;
                                                  }));
  std::set<int> balls;
  for (const SurfacePoint& s : a) balls.insert(ball_of(s.point, d->error_bound()));
  EXPECT_EQ(balls.size(), kBalls.size());
  EXPECT_EQ(balls.count(-1), 0u);
}

TEST(InitialPoints, MultiDomainPatches) {
  // Nested spheres: both patches get points, each on its own sphere.
  auto d = make_multi_domain({[](const Vec3& p) { return squared_norm(p) - 0.25; },
                              [](const Vec3& p) { return squared_norm(p) - 1.0; }},
                             {{0, 0, 0}, 1.25}, {"--", "+-"});
  const auto points = d->initial_points(40, 1);
  int inner = 0, outer = 0;
  for (const SurfacePoint& s : points) {
    const auto [lo, hi] = d->patch_sides(s.patch);
    if (lo == 1 && hi == 2) {
      EXPECT_NEAR(norm(s.point), 0.5, d->error_bound());
      ++inner;
    } else {
      EXPECT_EQ(lo, 0);
      EXPECT_EQ(hi, 2);
      EXPECT_NEAR(norm(s.point), 1.0, d->error_bound());
      ++outer;
    }
  }
  EXPECT_GE(inner, 8);
  EXPECT_GE(outer, 8);
}

TEST(InitialPoints, EmptyDomain) {
  auto d = make_implicit_domain([](const Vec3&) { return 1.0; }, {{0, 0, 0}, 1.0});
  EXPECT_TRUE(d->initial_points(20, 1).empty());
  // Smaller than the sampling grid: empty too (documented).
  auto tiny = make_implicit_domain(
      [](const Vec3& p) {
        return squared_distance(p, {0.013, 0.017, 0.011}) - 1e-6;
      },
      {{0, 0, 0}, 1.0});
  EXPECT_EQ(tiny->subdomain({0.013, 0.017, 0.011}), 1);
  EXPECT_TRUE(tiny->initial_points(20, 1).empty());
}

TEST(InitialPoints, ResolutionIsChecked) {
  auto d =
      make_implicit_domain([](const Vec3& p) { return squared_norm(p) - 0.25; }, {{0, 0, 0}, 1.0});
  const auto& labeled = dynamic_cast<const LabeledDomain&>(*d);
  EXPECT_THROW(labeled.sample_boundary(10, 1), DomainError);
  EXPECT_THROW(labeled.sample_boundary(10, 257), DomainError);
  EXPECT_FALSE(labeled.sample_boundary(10, 8).empty());
}

}  // namespace
}  // namespace tessa::domain
