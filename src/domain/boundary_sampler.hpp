// Boundary points from a labeled grid (domain layer): the sampling behind the
// initial points of every domain whose subdomains can be read at grid points
// (function domains, and labeled 3D images from their voxels).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "tessa/domain.hpp"

namespace tessa::domain {

// Most cells a sampling grid has along an axis: every crossing's doubled grid
// coordinates then fit 11 bits, and every crossing and cluster number fits
// the sampler's 32-bit indices.
inline constexpr int kMaxSamplingCells = 512;

// A box of cells[0] x cells[1] x cells[2] cells. Grid point (i, j, k), for
// 0 <= i <= cells[0] and so on, is origin + (i spacing.x, j spacing.y,
// k spacing.z), numbered i + (cells[0] + 1) (j + (cells[1] + 1) k): labels
// given in bulk come in that order (x fastest).
struct SamplingGrid {
  Vec3 origin;
  Vec3 spacing;              // each positive and finite
  std::array<int, 3> cells;  // each in 1..kMaxSamplingCells

  std::size_t point_count() const {
    return static_cast<std::size_t>(cells[0] + 1) * static_cast<std::size_t>(cells[1] + 1) *
           static_cast<std::size_t>(cells[2] + 1);
  }
  Vec3 point(int i, int j, int k) const {
    return origin + Vec3{i * spacing.x, j * spacing.y, k * spacing.z};
  }
};

// What the sampler asks of its domain besides the labels.
struct BoundaryQueries {
  // The domain's segment query (Domain::intersect): a point of the boundary
  // between grid points a and b, whose labels differ.
  std::function<std::optional<SurfacePoint>(const Vec3& a, const Vec3& b)> intersect;
  // The patch between two different labels: crossings are grouped by it.
  std::function<int(int a, int b)> patch;
  // A point within this distance of an earlier one is dropped (the domain's
  // error bound; >= 0 and finite).
  double tolerance = 0.0;
};

// About n points on the boundary between grid points of different labels
// (n < 0 counts as 0). A crossing is a grid edge whose end labels differ (or,
// for a small cluster, a cell diagonal, see below). The sampler guarantees:
//  - clusters: two crossings of one patch on edges of a common cell are in
//    one cluster, so a cluster follows a connected component of a patch as
//    far as the grid resolves it, and every component that a grid edge
//    crosses has one;
//  - spread: min(n, crossings) of them over the whole boundary, one per
//    (cluster, block) of a coarser grid of blocks, of a size found by
//    bisection (at least n occupied, fewer at one half-cell more), thinned
//    to n by an even stride along the Morton order; blocks and distances
//    are measured in grid cells, not lengths;
//  - a few per cluster: every cluster then has at least min(8, its
//    crossings) chosen, the missing ones by farthest-point sampling; a
//    cluster of fewer than 8 edges also has the cell diagonals from its grid
//    points that cross its patch. For c clusters, at most n + 8 c are chosen;
//  - points: queries.intersect at the ends of each chosen crossing, one per
//    cluster first (clusters in order of their first edge, each by its first
//    chosen crossing), then the rest in crossing order (edges in grid order,
//    then the diagonals); a point within queries.tolerance of an earlier one
//    is dropped (crossings that meet at a grid point on the boundary can
//    converge to one point), and a crossing where intersect finds nothing
//    gives none;
//  - determinism: the same grid, labels and answers give the same points in
//    the same order.
// Empty when no two neighbouring grid points have different labels. Throws
// DomainError for a grid outside the bounds above, a label count other than
// grid.point_count(), a missing query or a tolerance that is negative or not
// finite.
std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               std::span<const int> labels,
                                               const BoundaryQueries& queries, int n);
// The same with labels of 16 or 8 bits (every label of a domain fits 16:
// kMaxLabel), a half or a quarter of the memory for a large grid; the same
// labels give the same points.
std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               std::span<const std::uint16_t> labels,
                                               const BoundaryQueries& queries, int n);
std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               std::span<const std::uint8_t> labels,
                                               const BoundaryQueries& queries, int n);

// The same with each grid point labeled by label(point), called in grid
// order, once per point.
std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               const LabelingFunction& label,
                                               const BoundaryQueries& queries, int n);

}  // namespace tessa::domain
