// Labels, patches, bisection and ray queries of the implicit, multi-function
// and labeling-function domains, and their errors (sign vectors, NaN, bad
// parameters).
#include "domain/labeled_domain.hpp"
#include "util/format.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tessa/error.hpp"

namespace tessa::domain {
namespace {

double sq(double v) {
  return v * v;
}

ImplicitFunction ball(Vec3 c, double r) {
  return [c, r](const Vec3& p) { return squared_distance(p, c) - r * r; };
}

Vec3 random_point(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  const double x = u(rng), y = u(rng), z = u(rng);
  return {x, y, z};
}

template <typename F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const DomainError& e) {
    return e.what();
  }
  return "(no DomainError)";
}

TEST(PatchNumbering, PairsInColexOrder) {
  EXPECT_EQ(patch_index(0, 1), 1);
  EXPECT_EQ(patch_index(0, 2), 2);
  EXPECT_EQ(patch_index(1, 2), 3);
  EXPECT_EQ(patch_index(0, 3), 4);
  EXPECT_EQ(patch_index(2, 3), 6);
  EXPECT_EQ(patch_index(3, 1), patch_index(1, 3));
  EXPECT_EQ(patch_index(2, 2), 0);
  EXPECT_EQ(patch_index(-1, 2), 0);
  EXPECT_EQ(patch_index(0, kMaxLabel + 1), 0);
  EXPECT_GT(patch_index(kMaxLabel - 1, kMaxLabel), 0);
  EXPECT_EQ(patch_labels(0), std::make_pair(0, 0));
  EXPECT_EQ(patch_labels(-5), std::make_pair(0, 0));
  EXPECT_EQ(patch_labels(patch_index(kMaxLabel - 1, kMaxLabel) + 1), std::make_pair(0, 0));
}

TEST(PatchNumbering, InverseRoundTrips) {
  for (int hi = 1; hi < 300; ++hi) {
    for (int lo = 0; lo < hi; ++lo) {
      const int patch = patch_index(lo, hi);
      ASSERT_EQ(patch_labels(patch), std::make_pair(lo, hi)) << patch;
    }
  }
  // Consecutive ids, no gaps.
  int expected = 1;
  for (int hi = 1; hi < 50; ++hi) {
    for (int lo = 0; lo < hi; ++lo) EXPECT_EQ(patch_index(lo, hi), expected++);
  }
  for (int hi : {kMaxLabel - 1, kMaxLabel}) {
    for (int lo : {0, 1, hi / 2, hi - 1}) {
      EXPECT_EQ(patch_labels(patch_index(lo, hi)), std::make_pair(lo, hi));
    }
  }
}

TEST(ImplicitDomain, LabelsAndPatches) {
  auto d = make_implicit_domain(ball({0, 0, 0}, 1.0), {{0, 0, 0}, 2.0});
  EXPECT_EQ(d->subdomain({0, 0, 0}), 1);
  EXPECT_EQ(d->subdomain({0.9, 0.3, 0}), 1);
  EXPECT_EQ(d->subdomain({1.1, 0, 0}), 0);
  EXPECT_EQ(d->subdomain({5, 5, 5}), 0);
  EXPECT_EQ(d->subdomain({std::numeric_limits<double>::infinity(), 0, 0}), 0);
  EXPECT_TRUE(d->crossings_follow_labels());
  EXPECT_TRUE(d->features().empty());
  EXPECT_EQ(d->patch_sides(1), std::make_pair(0, 1));
  EXPECT_EQ(d->patch_sides(2), std::make_pair(0, 0));
  EXPECT_EQ(d->patch_sides(0), std::make_pair(0, 0));
  EXPECT_DOUBLE_EQ(d->error_bound(), 2e-3);
  const Bbox box = d->bbox();
  EXPECT_EQ(box.min, (Vec3{-2, -2, -2}));
  EXPECT_EQ(box.max, (Vec3{2, 2, 2}));
}

TEST(ImplicitDomain, BoundingSphereClips) {
  // Inside everywhere: the domain is the bounding sphere itself.
  auto d = make_implicit_domain([](const Vec3&) { return -1.0; }, {{1, 2, 3}, 0.5});
  EXPECT_EQ(d->subdomain({1, 2, 3}), 1);
  EXPECT_EQ(d->subdomain({1.49, 2, 3}), 1);
  EXPECT_EQ(d->subdomain({1.51, 2, 3}), 0);
  const auto hit = d->intersect({1, 2, 3}, {1, 2, 4});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.z, 3.5, d->error_bound());
  EXPECT_EQ(hit->patch, 1);
}

TEST(ImplicitDomain, IntersectionsWithinErrorBound) {
  for (double rel : {1e-3, 1e-6}) {
    auto d = make_implicit_domain(ball({0, 0, 0}, 1.0), {{0, 0, 0}, 2.0}, rel);
    std::mt19937_64 rng(7);
    int hits = 0;
    for (int t = 0; t < 2000; ++t) {
      const Vec3 a = random_point(rng, -1.9, 1.9), b = random_point(rng, -1.9, 1.9);
      const bool crosses = (norm(a) < 1.0) != (norm(b) < 1.0);
      const auto hit = d->intersect(a, b);
      ASSERT_EQ(hit.has_value(), crosses);
      if (!hit) continue;
      ++hits;
      EXPECT_LE(std::abs(norm(hit->point) - 1.0), d->error_bound());
      EXPECT_EQ(hit->patch, 1);
      // On the segment.
      EXPECT_NEAR(norm(hit->point - a) + norm(hit->point - b), norm(b - a), 1e-12);
    }
    EXPECT_GT(hits, 100);
  }
}

// The function domains cut the bracket by false position (Anderson-Bjorck):
// a crossing of a smooth function takes a few evaluations where halving the
// bracket to a 1e-6 bound takes about 20 (23 with the endpoints, here).
TEST(ImplicitDomain, FalsePositionNeedsFewEvaluations) {
  auto calls = std::make_shared<std::atomic<long>>(0);
  auto f = [calls](const Vec3& p) {
    ++*calls;
    return dot(p, p) - 1.0;
  };
  auto d = make_implicit_domain(f, {{0, 0, 0}, 2.0}, 1e-6);
  std::mt19937_64 rng(11);
  long hits = 0, spent = 0;
  for (int t = 0; t < 2000; ++t) {
    const Vec3 a = random_point(rng, -1.9, 1.9), b = random_point(rng, -1.9, 1.9);
    if (squared_norm(a) > 4 || squared_norm(b) > 4) continue;  // both inside the sphere
    const long before = *calls;
    const auto hit = d->intersect(a, b);
    if (!hit) continue;
    ++hits;
    spent += *calls - before;
    EXPECT_LE(std::abs(norm(hit->point) - 1.0), d->error_bound());
  }
  ASSERT_GT(hits, 100);
  EXPECT_LT(double(spent) / double(hits), 11.0);  // two of them at the endpoints
}

// Functions false position handles badly on its own (a triple root, a
// saturating step, an exponential wall, a bare sign, a sphere-clipped end)
// still give a crossing within the error bound, in a bounded number of steps.
TEST(ImplicitDomain, HardFunctionsStayWithinTheBound) {
  const std::vector<std::pair<const char*, ImplicitFunction>> cases = {
      {"cubic", [](const Vec3& p) { return std::pow(norm(p) - 1.0, 3); }},
      {"tanh", [](const Vec3& p) { return std::tanh(200 * (norm(p) - 1.0)); }},
      {"exp", [](const Vec3& p) { return std::exp(30 * (norm(p) - 1.0)) - 1.0; }},
      {"sign", [](const Vec3& p) { return norm(p) < 1.0 ? -1.0 : 1.0; }},
  };
  for (const auto& [name, f] : cases) {
    SCOPED_TRACE(name);
    auto calls = std::make_shared<std::atomic<long>>(0);
    auto counted = [calls, f](const Vec3& p) {
      ++*calls;
      return f(p);
    };
    auto d = make_implicit_domain(counted, {{0, 0, 0}, 2.0}, 1e-6);
    std::mt19937_64 rng(5);
    int hits = 0;
    for (int t = 0; t < 1000; ++t) {
      // Some endpoints beyond the bounding sphere: label 0 there, no value.
      const Vec3 a = random_point(rng, -0.9, 0.9), b = random_point(rng, -2.5, 2.5);
      const bool crosses = (norm(a) < 1.0) != (norm(b) < 1.0);
      const long before = *calls;
      const auto hit = d->intersect(a, b);
      ASSERT_EQ(hit.has_value(), crosses);
      if (!hit) continue;
      ++hits;
      EXPECT_LE(*calls - before, 80);
      // The unit ball is convex: its one crossing, wherever b is.
      EXPECT_LE(std::abs(norm(hit->point) - 1.0), d->error_bound());
    }
    EXPECT_GT(hits, 100);
  }
}

TEST(ImplicitDomain, RayQuery) {
  auto d = make_implicit_domain(ball({0.1, 0, 0}, 1.0), {{0, 0, 0}, 2.0});
  std::mt19937_64 rng(3);
  for (int t = 0; t < 200; ++t) {
    const Vec3 dir = random_point(rng, -1, 1);
    const Vec3 origin = random_point(rng, -0.3, 0.3);
    const auto hit = d->intersect_ray(origin, dir);
    ASSERT_TRUE(hit);
    EXPECT_LE(std::abs(norm(hit->point - Vec3{0.1, 0, 0}) - 1.0), d->error_bound());
    EXPECT_GT(dot(hit->point - origin, dir), 0.0);
  }
  // From outside the box, away from it or along an axis past it.
  EXPECT_FALSE(d->intersect_ray({3, 0, 0}, {1, 0, 0}));
  EXPECT_FALSE(d->intersect_ray({3, 3, 0}, {0, 0, 1}));
  EXPECT_FALSE(d->intersect_ray({0, 0, 0}, {0, 0, 0}));
  // Axis-parallel ray from inside.
  const auto hit = d->intersect_ray({0.1, 0, 0}, {0, 0, -2});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.z, -1.0, d->error_bound());
  EXPECT_THROW(d->intersect_ray({0, 0, 0}, {std::nan(""), 0, 0}), DomainError);
}

TEST(ImplicitDomain, NaNNamesThePoint) {
  auto d = make_implicit_domain(
      [](const Vec3& p) { return p.x > 0.25 ? std::nan("") : squared_norm(p) - 1.0; },
      {{0, 0, 0}, 2.0});
  EXPECT_EQ(d->subdomain({0, 0, 0}), 1);
  const std::string message = error_message([&] { d->subdomain({0.5, 0, 1.25}); });
  EXPECT_NE(message.find("implicit function returned NaN at (0.5, 0, 1.25)"), std::string::npos)
      << message;
  EXPECT_THROW(d->intersect({0, 0, 0}, {1.5, 0, 0}), DomainError);
  EXPECT_THROW(d->initial_points(10, 1), DomainError);
  EXPECT_THROW(d->subdomain({std::nan(""), 0, 0}), DomainError);
  EXPECT_THROW(d->intersect({0, 0, 0}, {std::numeric_limits<double>::infinity(), 0, 0}),
               DomainError);
}

TEST(ImplicitDomain, BadParameters) {
  const auto f = ball({0, 0, 0}, 1.0);
  EXPECT_THROW(make_implicit_domain(f, {{0, 0, 0}, 0.0}), DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{0, 0, 0}, -1.0}), DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{0, 0, 0}, std::nan("")}), DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{0, 0, 0}, std::numeric_limits<double>::infinity()}),
               DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{std::nan(""), 0, 0}, 1.0}), DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{0, std::numeric_limits<double>::infinity(), 0}, 1.0}),
               DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{0, 0, 0}, 1.0}, 0.0), DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{0, 0, 0}, 1.0}, -1e-3), DomainError);
  EXPECT_THROW(make_implicit_domain(f, {{0, 0, 0}, 1.0}, std::nan("")), DomainError);
  EXPECT_THROW(make_implicit_domain(nullptr, {{0, 0, 0}, 1.0}), DomainError);
  const std::string message = error_message([&] { make_implicit_domain(f, {{0, 0, 0}, -2.5}); });
  EXPECT_NE(message.find("radius -2.5"), std::string::npos) << message;
}

// The manual's multi-domain example: torus (around y, radii 1.5 and 0.5) and
// a sphere of radius sqrt(3), no sign vector list.
std::unique_ptr<Domain> torus_sphere() {
  auto torus = [](const Vec3& p) { return sq(std::hypot(p.x, p.z) - 1.5) + sq(p.y) - 0.25; };
  auto sphere = [](const Vec3& p) { return squared_norm(p) - 3.0; };
  return make_multi_domain({torus, sphere}, {{0, 0, 0}, 5.0}, {}, 1e-6);
}

TEST(MultiDomain, BinaryLabels) {
  auto d = torus_sphere();
  EXPECT_EQ(d->subdomain({0, 0, 0}), 2);      // sphere only: "+-"
  EXPECT_EQ(d->subdomain({1.9, 0, 0}), 1);    // torus only: "-+"
  EXPECT_EQ(d->subdomain({0, 0, 1.5}), 3);    // both: "--"
  EXPECT_EQ(d->subdomain({0, 2.5, 0}), 0);    // "++"
  EXPECT_EQ(d->subdomain({4.9, 0, 0.5}), 0);  // outside both, inside the bounding sphere
  EXPECT_EQ(d->patch_sides(4), std::make_pair(0, 3));
  EXPECT_EQ(d->patch_sides(6), std::make_pair(2, 3));
  EXPECT_EQ(d->patch_sides(7), std::make_pair(0, 0));  // label 4 does not exist with two functions
}

TEST(MultiDomain, IntersectionPatches) {
  auto d = torus_sphere();
  const double eb = d->error_bound();
  // Along +x (and +z): sphere only (2) up to the torus at 1, both (3) up to
  // sqrt 3, torus only (1) up to 2, then outside.
  EXPECT_EQ(d->subdomain({0.5, 0, 0}), 2);
  EXPECT_EQ(d->subdomain({1.2, 0, 0}), 3);
  EXPECT_EQ(d->subdomain({1.9, 0, 0}), 1);
  auto hit = d->intersect({0.5, 0, 0}, {0.9, 0, 0});
  EXPECT_FALSE(hit);
  hit = d->intersect({0.5, 0, 0}, {1.2, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x, 1.0, eb);
  EXPECT_EQ(hit->patch, patch_index(2, 3));
  hit = d->intersect({0, 0, 1.9}, {0, 0, 1.2});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.z, std::sqrt(3.0), eb);
  EXPECT_EQ(hit->patch, patch_index(1, 3));
  hit = d->intersect({1.9, 0, 0}, {3, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x, 2.0, eb);
  EXPECT_EQ(hit->patch, patch_index(0, 1));
  // Along +y: sphere only, then outside.
  hit = d->intersect({0, 0.5, 0}, {0, 2.5, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.y, std::sqrt(3.0), eb);
  EXPECT_EQ(hit->patch, patch_index(0, 2));
  // Sphere only (2) to torus only (1): the two never share a surface; the
  // first midpoint is in both (3), so the crossing found is {2, 3} at x = 1.
  hit = d->intersect({0.5, 0, 0}, {1.9, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x, 1.0, eb);
  EXPECT_EQ(hit->patch, patch_index(2, 3));
  // Outside (0) to sphere only (2) through torus only and both: the crossing
  // found lies between the labels met at the end of the bisection.
  hit = d->intersect({0, 0, 2.5}, {0, 0, 0.7});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.z, 2.0, eb);
  EXPECT_EQ(hit->patch, patch_index(0, 1));
}

TEST(MultiDomain, BracketLabelsDecideThePatch) {
  // Centre (1) to outside (0) through the shell (2): the first midpoint lands
  // in the shell, so the crossing found is the inner sphere, patch {1, 2}, not
  // the endpoints' {0, 1}.
  auto d = make_multi_domain({ball({0, 0, 0}, 0.5), ball({0, 0, 0}, 1.0)}, {{0, 0, 0}, 1.25},
                             {"--", "+-"});
  EXPECT_EQ(d->subdomain({0, 0, 0}), 1);
  EXPECT_EQ(d->subdomain({0.75, 0, 0}), 2);
  EXPECT_EQ(d->subdomain({1.1, 0, 0}), 0);
  const auto hit = d->intersect({0, 0, 0}, {1.2, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x, 0.5, d->error_bound());
  EXPECT_EQ(hit->patch, patch_index(1, 2));
  EXPECT_EQ(d->patch_sides(hit->patch), std::make_pair(1, 2));
  // Random segments: the patch always matches the labels on both sides of
  // the point returned.
  std::mt19937_64 rng(11);
  for (int t = 0; t < 500; ++t) {
    const Vec3 a = random_point(rng, -1.2, 1.2), b = random_point(rng, -1.2, 1.2);
    const auto h = d->intersect(a, b);
    if (!h) continue;
    const double r = norm(h->point);
    const auto [lo, hi] = d->patch_sides(h->patch);
    if (std::abs(r - 0.5) <= d->error_bound()) {
      EXPECT_EQ(lo, 1);
      EXPECT_EQ(hi, 2);
    } else {
      EXPECT_LE(std::abs(r - 1.0), d->error_bound());
      EXPECT_EQ(lo, 0);
      EXPECT_EQ(hi, 2);
    }
  }
}

TEST(MultiDomain, OneFunctionOutsideIsTheSubdomain) {
  // The sign vector "+" makes the outside of the ball (within the bounding
  // sphere) subdomain 1: a label that is not the sign mask.
  auto d = make_multi_domain({ball({0, 0, 0}, 1.0)}, {{0, 0, 0}, 2.0}, {"+"}, 1e-6);
  EXPECT_EQ(d->subdomain({0, 0, 0}), 0);
  EXPECT_EQ(d->subdomain({1.5, 0, 0}), 1);
  const auto hit = d->intersect({0, 0, 0}, {1.5, 0, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->point.x, 1.0, d->error_bound());
  EXPECT_EQ(hit->patch, 1);
  // Across the bounding sphere as well: 1 inside it, 0 beyond.
  const auto out = d->intersect({1.5, 0, 0}, {3, 0, 0});
  ASSERT_TRUE(out.has_value());
  EXPECT_NEAR(out->point.x, 2.0, d->error_bound());
}

TEST(MultiDomain, ListedSignVectors) {
  // Two balls; only "-+" (first without second) and "--" are subdomains.
  auto d = make_multi_domain({ball({-0.4, 0, 0}, 0.6), ball({0.4, 0, 0}, 0.6)}, {{0, 0, 0}, 1.25},
                             {"--", "-+"});
  EXPECT_EQ(d->subdomain({0, 0, 0}), 1);
  EXPECT_EQ(d->subdomain({-0.8, 0, 0}), 2);
  EXPECT_EQ(d->subdomain({0.8, 0, 0}), 0);  // "+-" is not listed
  EXPECT_EQ(d->patch_sides(3), std::make_pair(1, 2));
  EXPECT_EQ(d->patch_sides(4), std::make_pair(0, 0));  // label 3 does not exist
}

TEST(MultiDomain, MalformedSignVectors) {
  const std::vector<ImplicitFunction> two = {ball({0, 0, 0}, 0.5), ball({0, 0, 0}, 1.0)};
  const BoundingSphere s{{0, 0, 0}, 2.0};
  std::string m = error_message([&] { make_multi_domain(two, s, {"--", "+"}); });
  EXPECT_NE(m.find("sign vector 2 '+'"), std::string::npos) << m;
  EXPECT_NE(m.find("expected 2"), std::string::npos) << m;
  m = error_message([&] { make_multi_domain(two, s, {"-x"}); });
  EXPECT_NE(m.find("sign vector 1 '-x'"), std::string::npos) << m;
  m = error_message([&] { make_multi_domain(two, s, {"--", "+-", "--"}); });
  EXPECT_NE(m.find("sign vector 3 '--' is listed twice"), std::string::npos) << m;
  m = error_message([&] { make_multi_domain(two, s, {""}); });
  EXPECT_NE(m.find("sign vector 1 ''"), std::string::npos) << m;
  EXPECT_THROW(make_multi_domain({}, s), DomainError);
  EXPECT_THROW(make_multi_domain({two[0], nullptr}, s), DomainError);
  EXPECT_THROW(make_multi_domain(std::vector<ImplicitFunction>(17, two[0]), s), DomainError);
  EXPECT_NO_THROW(make_multi_domain(std::vector<ImplicitFunction>(16, two[0]), s));
  EXPECT_THROW(make_multi_domain(two, {{0, 0, 0}, 0.0}), DomainError);
}

TEST(MultiDomain, NaNNamesFunctionAndPoint) {
  auto d = make_multi_domain(
      {ball({0, 0, 0}, 0.5), [](const Vec3& p) { return p.z < -0.5 ? std::nan("") : 1.0; }},
      {{0, 0, 0}, 2.0});
  EXPECT_EQ(d->subdomain({0, 0, 0}), 1);
  const std::string m = error_message([&] { d->subdomain({0, 0, -1}); });
  EXPECT_NE(m.find("implicit function 2 of 2 returned NaN at (0, 0, -1)"), std::string::npos) << m;
}

TEST(LabeledDomain, OctantLabels) {
  auto label = [](const Vec3& p) {
    if (squared_norm(p) > 1.0) return 0;
    return 1 + (p.x > 0 ? 1 : 0) + (p.y > 0 ? 2 : 0) + (p.z > 0 ? 4 : 0);
  };
  auto d = make_labeled_domain(label, {{0, 0, 0}, 1.5}, 1e-5);
  EXPECT_EQ(d->subdomain({0.1, 0.1, 0.1}), 8);
  EXPECT_EQ(d->subdomain({-0.1, -0.1, -0.1}), 1);
  const auto hit = d->intersect({-0.5, 0.2, 0.2}, {0.5, 0.2, 0.2});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x, 0.0, d->error_bound());
  EXPECT_EQ(hit->patch, patch_index(7, 8));
  EXPECT_EQ(d->patch_sides(7 * 8 / 2 + 7 + 1), std::make_pair(7, 8));
  EXPECT_EQ(d->patch_sides(patch_index(3, 100)), std::make_pair(3, 100));
  EXPECT_EQ(patch_index(0, kMaxLabel + 1), 0);
}

TEST(LabeledDomain, LabelOutOfRange) {
  auto d =
      make_labeled_domain([](const Vec3& p) { return p.x < 0 ? -3 : 70000; }, {{0, 0, 0}, 1.0});
  std::string m = error_message([&] { d->subdomain({-0.5, 0, 0}); });
  EXPECT_NE(m.find("label -3 at (-0.5, 0, 0)"), std::string::npos) << m;
  m = error_message([&] { d->subdomain({0.5, 0, 0}); });
  EXPECT_NE(m.find("label 70000"), std::string::npos) << m;
  EXPECT_EQ(d->subdomain({2, 0, 0}), 0);  // never asked outside the sphere
  EXPECT_THROW(make_labeled_domain(nullptr, {{0, 0, 0}, 1.0}), DomainError);
}

TEST(FormatPoint, ShortestRoundTrip) {
  EXPECT_EQ(util::format_point({0.1, -2, 1e-20}), "(0.1, -2, 1e-20)");
  EXPECT_EQ(util::format_point({std::nan(""), std::numeric_limits<double>::infinity(), 0}),
            "(nan, inf, 0)");
}

}  // namespace
}  // namespace tessa::domain
