// The boundary sampler on its own, without a domain object: boxes labeled by a
// callable or by labels given in bulk, its guarantees (a cluster per component
// and per patch, a few points on each, about n in all, determinism) and its
// errors on bad input.
#include "domain/boundary_sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include "tessa/error.hpp"

namespace tessa::domain {
namespace {

constexpr double kTolerance = 1e-6;

struct Box {
  Vec3 lo, hi;
  int label;
};

bool inside(const Box& b, const Vec3& p) {
  return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
         p.z <= b.hi.z;
}

// Distance from p to the boundary of b.
double distance_to_surface(const Box& b, const Vec3& p) {
  if (inside(b, p)) {
    double d = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) d = std::min({d, p[a] - b.lo[a], b.hi[a] - p[a]});
    return d;
  }
  Vec3 q;
  for (int a = 0; a < 3; ++a) q[a] = std::clamp(p[a], b.lo[a], b.hi[a]);
  return norm(p - q);
}

// The label of the first box that holds p, 0 outside them all.
LabelingFunction boxes_label(std::vector<Box> boxes) {
  return [boxes](const Vec3& p) {
    for (const Box& b : boxes)
      if (inside(b, p)) return b.label;
    return 0;
  };
}

// Any numbering of label pairs will do: the sampler only groups by it.
int pair_patch(int a, int b) {
  return 100 * std::min(a, b) + std::max(a, b);
}

// Bisection between two points of different labels, to kTolerance.
BoundaryQueries queries_for(LabelingFunction label, int* calls = nullptr) {
  BoundaryQueries q;
  q.intersect = [label, calls](const Vec3& a, const Vec3& b) -> std::optional<SurfacePoint> {
    if (calls) ++*calls;
    const int la = label(a);
    int lb = label(b);
    if (la == lb) return std::nullopt;
    Vec3 p = a, r = b;
    while (norm(r - p) > kTolerance) {
      const Vec3 m = 0.5 * (p + r);
      const int lm = label(m);
      if (lm == la) {
        p = m;
      } else {
        r = m;
        lb = lm;
      }
    }
    return SurfacePoint{0.5 * (p + r), pair_patch(la, lb)};
  };
  q.patch = pair_patch;
  q.tolerance = kTolerance;
  return q;
}

// 16 cells of 1/8 over [-1, 1]^3; no box face below lies on a grid plane.
SamplingGrid cube_grid() {
  return {{-1, -1, -1}, {0.125, 0.125, 0.125}, {16, 16, 16}};
}

std::vector<int> labels_in_bulk(const SamplingGrid& g, const LabelingFunction& label) {
  std::vector<int> labels;
  for (int k = 0; k <= g.cells[2]; ++k)
    for (int j = 0; j <= g.cells[1]; ++j)
      for (int i = 0; i <= g.cells[0]; ++i) labels.push_back(label(g.point(i, j, k)));
  return labels;
}

// The index of the box whose surface p is on, or -1.
int box_of(const std::vector<Box>& boxes, const Vec3& p) {
  for (std::size_t b = 0; b < boxes.size(); ++b)
    if (distance_to_surface(boxes[b], p) <= kTolerance) return static_cast<int>(b);
  return -1;
}

const std::vector<Box> kTwoBoxes = {{{-0.7, -0.7, -0.7}, {-0.2, -0.2, -0.2}, 1},
                                    {{0.3, 0.1, -0.4}, {0.8, 0.6, 0.1}, 2}};

TEST(BoundarySampler, TwoBoxesFromALabelCallable) {
  const LabelingFunction label = boxes_label(kTwoBoxes);
  for (const int n : {0, 1, 10, 60}) {
    SCOPED_TRACE(n);
    const std::vector<SurfacePoint> points =
        sample_grid_boundary(cube_grid(), label, queries_for(label), n);
    std::vector<int> per_box(kTwoBoxes.size(), 0);
    for (const SurfacePoint& s : points) {
      const int b = box_of(kTwoBoxes, s.point);
      ASSERT_GE(b, 0) << s.point.x << " " << s.point.y << " " << s.point.z;
      EXPECT_EQ(s.patch, pair_patch(0, kTwoBoxes[b].label));
      ++per_box[b];
    }
    // Each box has far more than 8 crossings: at least 8 points each.
    for (const int count : per_box) EXPECT_GE(count, 8);
    EXPECT_GE(static_cast<int>(points.size()), n);
    EXPECT_LE(static_cast<int>(points.size()), n + 8 * 2);
    // One point per cluster first.
    ASSERT_GE(points.size(), 2u);
    EXPECT_NE(box_of(kTwoBoxes, points[0].point), box_of(kTwoBoxes, points[1].point));
  }
}

TEST(BoundarySampler, LabelsInBulkGiveTheSamePoints) {
  const LabelingFunction label = boxes_label(kTwoBoxes);
  const SamplingGrid grid = cube_grid();
  const std::vector<int> labels = labels_in_bulk(grid, label);
  // The same labels in 16 and 8 bits, too.
  const std::vector<std::uint16_t> labels16(labels.begin(), labels.end());
  const std::vector<std::uint8_t> labels8(labels.begin(), labels.end());
  for (const int n : {0, 25}) {
    const auto a = sample_grid_boundary(grid, label, queries_for(label), n);
    const auto b = sample_grid_boundary(grid, labels, queries_for(label), n);
    const auto c =
        sample_grid_boundary(grid, std::span<const std::uint16_t>(labels16), queries_for(label), n);
    const auto d =
        sample_grid_boundary(grid, std::span<const std::uint8_t>(labels8), queries_for(label), n);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), c.size());
    ASSERT_EQ(a.size(), d.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].point, b[i].point);
      EXPECT_EQ(a[i].patch, b[i].patch);
      EXPECT_EQ(a[i].point, c[i].point);
      EXPECT_EQ(a[i].point, d[i].point);
      EXPECT_EQ(a[i].patch, d[i].patch);
    }
  }
}

TEST(BoundarySampler, Deterministic) {
  const LabelingFunction label = boxes_label(kTwoBoxes);
  const auto a = sample_grid_boundary(cube_grid(), label, queries_for(label), 30);
  const auto b = sample_grid_boundary(cube_grid(), boxes_label(kTwoBoxes), queries_for(label), 30);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].point, b[i].point);
    EXPECT_EQ(a[i].patch, b[i].patch);
  }
}

TEST(BoundarySampler, AClusterPerComponentAndPerPatch) {
  // Two disjoint boxes of one label (two components of one patch) and, apart
  // from them, two boxes of labels 2 and 3 sharing a face (three patches):
  // five clusters, so the first five points lie on five different pieces.
  const std::vector<Box> boxes = {{{-0.9, -0.9, -0.9}, {-0.6, -0.6, -0.6}, 1},
                                  {{0.6, 0.6, 0.6}, {0.9, 0.9, 0.9}, 1},
                                  {{-0.7, 0.1, -0.3}, {0.05, 0.45, 0.3}, 2},
                                  {{0.05, 0.1, -0.3}, {0.7, 0.45, 0.3}, 3}};
  const LabelingFunction label = boxes_label(boxes);
  const auto points = sample_grid_boundary(cube_grid(), label, queries_for(label), 0);
  // A piece: the box for patch {0, 1}, else the patch.
  const auto piece = [&](const SurfacePoint& s) {
    return s.patch == pair_patch(0, 1) ? box_of(boxes, s.point) : s.patch;
  };
  ASSERT_GE(points.size(), 5u);
  std::set<int> first;
  for (std::size_t i = 0; i < 5; ++i) first.insert(piece(points[i]));
  EXPECT_EQ(first.size(), 5u);
  std::set<int> all;
  for (const SurfacePoint& s : points) all.insert(piece(s));
  EXPECT_EQ(all, first);
  EXPECT_EQ(points.size(), 5u * 8u);  // n = 0: the few per cluster only
}

TEST(BoundarySampler, ComponentWithinACellGetsItsDiagonals) {
  // A box around the single grid point (0, 0, 0): 6 edge crossings, fewer
  // than 8, so the 20 cell diagonals from that point join its cluster and 8
  // crossings are chosen.
  const std::vector<Box> boxes = {{{-0.05, -0.04, -0.03}, {0.06, 0.07, 0.08}, 1}};
  const LabelingFunction label = boxes_label(boxes);
  int calls = 0;
  const auto points = sample_grid_boundary(cube_grid(), label, queries_for(label, &calls), 0);
  EXPECT_EQ(calls, 8);
  ASSERT_EQ(points.size(), 8u);
  for (const SurfacePoint& s : points) EXPECT_EQ(box_of(boxes, s.point), 0);
}

TEST(BoundarySampler, AnisotropicGrid) {
  // Cells of 0.25 x 0.5 x 1 over [0, 2] x [0, 4] x [0, 8].
  const SamplingGrid grid{{0, 0, 0}, {0.25, 0.5, 1.0}, {8, 8, 8}};
  const std::vector<Box> boxes = {{{0.6, 1.3, 2.5}, {1.4, 2.7, 5.5}, 4}};
  const LabelingFunction label = boxes_label(boxes);
  const auto points = sample_grid_boundary(grid, label, queries_for(label), 20);
  EXPECT_GE(points.size(), 20u);
  for (const SurfacePoint& s : points) {
    EXPECT_EQ(box_of(boxes, s.point), 0);
    EXPECT_EQ(s.patch, pair_patch(0, 4));
  }
  const auto bulk = sample_grid_boundary(grid, labels_in_bulk(grid, label), queries_for(label), 20);
  ASSERT_EQ(bulk.size(), points.size());
  for (std::size_t i = 0; i < bulk.size(); ++i) EXPECT_EQ(bulk[i].point, points[i].point);
}

TEST(BoundarySampler, PointsWithinTheToleranceAreDropped) {
  // An intersect that always answers the same point: one point is left.
  const LabelingFunction label = boxes_label(kTwoBoxes);
  BoundaryQueries q = queries_for(label);
  q.intersect = [](const Vec3&, const Vec3&) { return SurfacePoint{{0.5, 0.5, 0.5}, 1}; };
  EXPECT_EQ(sample_grid_boundary(cube_grid(), label, q, 40).size(), 1u);
  // No answer at all: no point.
  q.intersect = [](const Vec3&, const Vec3&) { return std::optional<SurfacePoint>(); };
  EXPECT_TRUE(sample_grid_boundary(cube_grid(), label, q, 40).empty());
}

TEST(BoundarySampler, NoBoundaryNoPoints) {
  const LabelingFunction everywhere = [](const Vec3&) { return 3; };
  EXPECT_TRUE(sample_grid_boundary(cube_grid(), everywhere, queries_for(everywhere), 10).empty());
  // A box between grid points: no grid edge sees it.
  const LabelingFunction tiny = boxes_label({{{0.01, 0.01, 0.01}, {0.02, 0.02, 0.02}, 1}});
  EXPECT_TRUE(sample_grid_boundary(cube_grid(), tiny, queries_for(tiny), 10).empty());
}

TEST(BoundarySampler, BadInputThrows) {
  const LabelingFunction label = boxes_label(kTwoBoxes);
  const BoundaryQueries q = queries_for(label);
  const auto with = [](auto change) {
    SamplingGrid g = cube_grid();
    change(g);
    return g;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<SamplingGrid> bad = {
      with([](SamplingGrid& g) { g.cells[0] = 0; }),
      with([](SamplingGrid& g) { g.cells[1] = -3; }),
      with([](SamplingGrid& g) { g.cells[2] = kMaxSamplingCells + 1; }),
      with([](SamplingGrid& g) { g.spacing.x = 0; }),
      with([](SamplingGrid& g) { g.spacing.y = -0.1; }),
      with([nan](SamplingGrid& g) { g.spacing.z = nan; }),
      with([inf](SamplingGrid& g) { g.spacing.x = inf; }),
      with([inf](SamplingGrid& g) { g.origin.y = -inf; }),
      with([nan](SamplingGrid& g) { g.origin.z = nan; })};
  for (const SamplingGrid& g : bad) {
    EXPECT_THROW(sample_grid_boundary(g, label, q, 10), DomainError);
    EXPECT_THROW(sample_grid_boundary(g, std::vector<int>(8, 0), q, 10), DomainError);
  }
  // The resolution limits themselves are accepted.
  EXPECT_NO_THROW(sample_grid_boundary({{0, 0, 0}, {1, 1, 1}, {1, 1, 1}}, label, q, 10));
  EXPECT_NO_THROW(sample_grid_boundary(
      {{-1, -1, -1}, {2.0 / kMaxSamplingCells, 2, 2}, {kMaxSamplingCells, 1, 1}}, label, q, 10));

  // Labels in bulk: one per grid point.
  const SamplingGrid grid = cube_grid();
  std::vector<int> labels = labels_in_bulk(grid, label);
  labels.pop_back();
  EXPECT_THROW(sample_grid_boundary(grid, labels, q, 10), DomainError);
  labels.push_back(0);
  labels.push_back(0);
  EXPECT_THROW(sample_grid_boundary(grid, labels, q, 10), DomainError);

  // Missing queries and tolerances that are no distance.
  EXPECT_THROW(sample_grid_boundary(grid, LabelingFunction(), q, 10), DomainError);
  BoundaryQueries no_intersect = q;
  no_intersect.intersect = nullptr;
  EXPECT_THROW(sample_grid_boundary(grid, label, no_intersect, 10), DomainError);
  BoundaryQueries no_patch = q;
  no_patch.patch = nullptr;
  EXPECT_THROW(sample_grid_boundary(grid, label, no_patch, 10), DomainError);
  for (const double t : {-1e-9, nan, inf}) {
    BoundaryQueries bad_tolerance = q;
    bad_tolerance.tolerance = t;
    EXPECT_THROW(sample_grid_boundary(grid, label, bad_tolerance, 10), DomainError) << t;
  }
  BoundaryQueries zero = q;
  zero.tolerance = 0;
  EXPECT_FALSE(sample_grid_boundary(grid, label, zero, 10).empty());
}

TEST(BoundarySampler, ErrorsNameTheFault) {
  const LabelingFunction label = boxes_label(kTwoBoxes);
  SamplingGrid g = cube_grid();
  g.cells[1] = 600;
  try {
    sample_grid_boundary(g, label, queries_for(label), 10);
    FAIL() << "no DomainError";
  } catch (const DomainError& e) {
    EXPECT_STREQ(e.what(), "sampling grid has 600 cells along y, not in 1..512");
  }
  try {
    sample_grid_boundary(cube_grid(), std::vector<int>(5, 0), queries_for(label), 10);
    FAIL() << "no DomainError";
  } catch (const DomainError& e) {
    EXPECT_STREQ(e.what(), "sampling grid of 4913 points given 5 labels");
  }
}

}  // namespace
}  // namespace tessa::domain
