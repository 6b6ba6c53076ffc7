// TriangleTree::generalized_winding_number against the brute-force sum of
// solid angles over every triangle: closed sphere and torus (1 inside, 0
// outside), an open sphere (values in between), a doubled soup (2 inside),
// the exact mode, thread safety, and the speed of both modes (printed).
//
// Measured (Release, the shared 2-core build machine, second-order
// expansion): max |approx - exact| over random points in the box and within
// 0.05 of the surface is 3.6e-3 at accuracy 2 (mean about 1e-3 near the
// surface, 5e-4 in the box) and 2e-4 at accuracy 4; the sphere is a bad case,
// every node's error has one sign. On the 81920-triangle sphere: about 2.3e5
// queries/s at accuracy 2, 6e4 at accuracy 4, 300-470 for the exact sum
// (docs/surfaces.md has the table).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include "common/surfaces.hpp"
#include "geometry/triangle_tree.hpp"

namespace tessa::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

TriangleTree tree_of(const TriangleSurface& s) {
  return TriangleTree(s.points, s.triangles);
}

// The oracle: every triangle's solid angle, by the half-angle formula written
// out again here (Van Oosterom & Strackee), summed in order.
double brute_force(const TriangleSurface& s, const Vec3& p) {
  double omega = 0;
  for (const auto& t : s.triangles) {
    const Vec3 a = s.points[t[0]] - p, b = s.points[t[1]] - p, c = s.points[t[2]] - p;
    const double la = norm(a), lb = norm(b), lc = norm(c);
    omega += 2 * std::atan2(dot(a, cross(b, c)),
                            la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la);
  }
  return omega / (4 * kPi);
}

// n points: half uniform in the box [-lim, lim]^3, half within 0.05 of the
// unit sphere (where the approximation is used closest to its limit).
std::vector<Vec3> sample_points(int n, double lim, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-lim, lim);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> shell(0.95, 1.05);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0) {
      pts.push_back({u(rng), u(rng), u(rng)});
    } else {
      Vec3 d{g(rng), g(rng), g(rng)};
      pts.push_back(shell(rng) * d / norm(d));
    }
  }
  return pts;
}

TEST(WindingNumber, EmptySoupIsZero) {
  const TriangleTree tree({}, {});
  EXPECT_EQ(tree.generalized_winding_number({0, 0, 0}), 0.0);
}

TEST(WindingNumber, SingleTriangleIsItsSolidAngle) {
  // The octant triangle seen from the origin covers 1/8 of the sphere.
  const TriangleTree tree({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{{0, 1, 2}}});
  EXPECT_NEAR(tree.generalized_winding_number({0, 0, 0}), 1.0 / 8, 1e-15);
  const TriangleTree flipped({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{{0, 2, 1}}});
  EXPECT_NEAR(flipped.generalized_winding_number({0, 0, 0}), -1.0 / 8, 1e-15);
}

TEST(WindingNumber, ClosedSphereMatchesBruteForce) {
  const TriangleSurface s = test::icosphere(5);  // 20480 triangles
  const TriangleTree tree = tree_of(s);
  double err2 = 0, err4 = 0, err_exact = 0;
  for (const Vec3& p : sample_points(400, 1.5, 1)) {
    const double exact = brute_force(s, p);
    err2 = std::max(err2, std::fabs(tree.generalized_winding_number(p) - exact));
    err4 = std::max(err4, std::fabs(tree.generalized_winding_number(p, 4.0) - exact));
    err_exact =
        std::max(err_exact, std::fabs(tree.generalized_winding_number(p, INFINITY) - exact));
    const double r = norm(p);
    if (r < 0.9) {
      EXPECT_NEAR(exact, 1.0, 1e-9);
    } else if (r > 1.1) {
      EXPECT_NEAR(exact, 0.0, 1e-9);
    }
  }
  std::printf("sphere, 20480 triangles: max error %.2e (accuracy 2), %.2e (4), %.2e (exact)\n",
              err2, err4, err_exact);
  EXPECT_LT(err2, 5e-3);
  EXPECT_LT(err4, 3e-4);
  EXPECT_LT(err_exact, 1e-10);
}

TEST(WindingNumber, ClosedTorusIsOneInsideZeroOutside) {
  const TriangleSurface s = test::torus(160, 64);  // 20480 triangles
  ASSERT_GT(test::enclosed_volume(s), 0);          // outwards
  const TriangleTree tree = tree_of(s);
  double err = 0;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  for (int i = 0; i < 400; ++i) {
    const Vec3 p{u(rng), u(rng), 0.5 * u(rng)};
    const double w = tree.generalized_winding_number(p);
    err = std::max(err, std::fabs(w - brute_force(s, p)));
    // Distance to the tube's centre circle: inside below 0.4 (less the
    // polygon's sagitta), outside above.
    const double rho = std::hypot(std::hypot(p.x, p.y) - 1.0, p.z);
    if (rho < 0.38) {
      EXPECT_NEAR(w, 1.0, 5e-3) << p.x << " " << p.y << " " << p.z;
    } else if (rho > 0.42) {
      EXPECT_NEAR(w, 0.0, 5e-3) << p.x << " " << p.y << " " << p.z;
    }
  }
  std::printf("torus, 20480 triangles: max error %.2e (accuracy 2)\n", err);
  EXPECT_LT(err, 5e-3);
}

TEST(WindingNumber, OpenSphereGivesValuesInBetween) {
  // Remove the cap z > 0.8: seen from the centre it covers (1 - 0.8) / 2 of
  // the sphere (a bit less, the cap's polygon edge is jagged).
  TriangleSurface s = test::icosphere(4);
  std::vector<std::array<uint32_t, 3>> kept;
  for (const auto& t : s.triangles) {
    const Vec3 c = (s.points[t[0]] + s.points[t[1]] + s.points[t[2]]) / 3.0;
    if (c.z <= 0.8) kept.push_back(t);
  }
  ASSERT_LT(kept.size(), s.triangles.size());
  s.triangles = kept;
  const TriangleTree tree = tree_of(s);
  const double centre = tree.generalized_winding_number({0, 0, 0});
  EXPECT_NEAR(centre, 0.9, 0.02);
  EXPECT_NEAR(centre, brute_force(s, {0, 0, 0}), 5e-3);
  // Through the hole the value falls from about 1 to about 0.
  double last = 2;
  for (double z = 0.0; z < 2.0; z += 0.1) {
    const double w = tree.generalized_winding_number({0, 0, z});
    EXPECT_GT(w, -5e-3);
    EXPECT_LT(w, 1.0 + 5e-3);
    EXPECT_NEAR(w, brute_force(s, {0, 0, z}), 5e-3);
    EXPECT_LT(w, last + 5e-3);  // decreasing along the axis
    last = w;
  }
  EXPECT_LT(last, 0.1);
}

TEST(WindingNumber, DoubledSoupCountsTwiceInside) {
  TriangleSurface s = test::icosphere(3);
  const size_t n = s.triangles.size();
  for (size_t i = 0; i < n; ++i) s.triangles.push_back(s.triangles[i]);
  const TriangleTree tree = tree_of(s);
  for (double accuracy : {2.0, 4.0, double{INFINITY}}) {
    const double tol = accuracy == 2.0 ? 1e-2 : 1e-3;
    EXPECT_NEAR(tree.generalized_winding_number({0.1, -0.2, 0.3}, accuracy), 2.0, tol);
    EXPECT_NEAR(tree.generalized_winding_number({0.0, 0.0, 0.0}, accuracy), 2.0, tol);
    EXPECT_NEAR(tree.generalized_winding_number({1.5, 0.2, 0.3}, accuracy), 0.0, tol);
  }
}

TEST(WindingNumber, ConcurrentCallsAgree) {
  const TriangleSurface s = test::icosphere(4);
  const TriangleTree tree = tree_of(s);
  const std::vector<Vec3> pts = sample_points(2000, 1.5, 3);
  std::vector<double> serial;
  for (const Vec3& p : pts) serial.push_back(tree.generalized_winding_number(p));
  std::vector<std::vector<double>> results(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (const Vec3& p : pts) results[t].push_back(tree.generalized_winding_number(p));
    });
  }
  for (auto& th : threads) th.join();
  for (const auto& r : results) EXPECT_EQ(r, serial);  // bit for bit
}

TEST(WindingNumber, SpeedOnAHundredThousandTriangles) {
  const TriangleSurface s = test::icosphere(6);  // 81920 triangles
  const auto t0 = std::chrono::steady_clock::now();
  const TriangleTree tree = tree_of(s);
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<Vec3> pts = sample_points(20000, 1.5, 4);
  auto rate = [&](double accuracy, size_t n, double* max_err) {
    const auto a = std::chrono::steady_clock::now();
    double sum = 0;
    for (size_t i = 0; i < n; ++i) sum += tree.generalized_winding_number(pts[i], accuracy);
    const auto b = std::chrono::steady_clock::now();
    EXPECT_TRUE(std::isfinite(sum));
    if (max_err) {
      for (size_t i = 0; i < 20; ++i) {
        *max_err = std::max(*max_err, std::fabs(tree.generalized_winding_number(pts[i], accuracy) -
                                                tree.generalized_winding_number(pts[i], INFINITY)));
      }
    }
    return static_cast<double>(n) / std::chrono::duration<double>(b - a).count();
  };
  double e2 = 0, e4 = 0;
  const double q2 = rate(2.0, pts.size(), &e2), q4 = rate(4.0, pts.size() / 4, &e4);
  const double qx = rate(INFINITY, 100, nullptr);
  std::printf(
      "sphere, %zu triangles: tree built in %.3f s; queries/s: %.0f (accuracy 2, max error "
      "%.1e), %.0f (accuracy 4, %.1e), %.0f (exact)\n",
      s.triangles.size(), std::chrono::duration<double>(t1 - t0).count(), q2, e2, q4, e4, qx);
  EXPECT_GT(q2, 10 * qx);  // the point of the hierarchy
}

}  // namespace
}  // namespace tessa::geometry
