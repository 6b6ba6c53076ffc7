// The labeled domain (domain layer): the one oracle model behind implicit,
// multi-function and labeling-function domains. A point's subdomain is a label
// function restricted to a bounding sphere; surfaces are found by bisection,
// initial points by the boundary sampler on a grid over the sphere's box.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "domain/boundary_sampler.hpp"
#include "tessa/domain.hpp"

namespace tessa::domain {

// Largest subdomain label a labeled domain accepts: every patch index of two
// labels up to it fits an int.
inline constexpr int kMaxLabel = 65535;

// The patch numbering of every labeled domain (documented in domain.hpp): for
// labels lo < hi, hi*(hi-1)/2 + lo + 1. Returns 0 when a == b or a label is
// outside 0..kMaxLabel.
int patch_index(int a, int b);

// Inverse of patch_index: {lo, hi} with lo < hi, or {0, 0} for an index that
// no pair of labels in 0..kMaxLabel has.
std::pair<int, int> patch_labels(int patch);

// A domain of implicit functions: the label of a point is a function of the
// signs of the functions there (bit i of the mask set when f_i(p) < 0), which
// lets intersect() find crossings from function values (see intersect).
struct FunctionLabels {
  std::vector<ImplicitFunction> functions;  // at most 64, none empty
  std::function<int(std::uint64_t mask)> label;
  bool mask_is_label = false;  // label(mask) == mask: the call is skipped
};

class LabeledDomain final : public Domain {
 public:
  // `label` returns a value in 0..max_label (max_label <= kMaxLabel) inside
  // the sphere; it is never called outside it. Throws DomainError for an empty
  // function, a non-finite centre, a non-positive or non-finite radius or
  // relative error, or max_label outside 1..kMaxLabel.
  LabeledDomain(LabelingFunction label, BoundingSphere sphere, double relative_error,
                int max_label = kMaxLabel);
  // The same from functions and the label of their signs; a NaN value throws
  // DomainError naming the function (of several, "i of n") and the point.
  LabeledDomain(FunctionLabels functions, BoundingSphere sphere, double relative_error,
                int max_label);

  Bbox bbox() const override;
  // Throws DomainError for a point with a NaN coordinate and for a label out
  // of range; points outside the sphere (infinite ones included) are 0.
  int subdomain(const Vec3& p) const override;
  // Shrinks a bracket [p, q] of the segment, label(p) = label(a) !=
  // label(q), until it is shorter than error_bound(), and returns its
  // midpoint. The patch is the one between the labels at the final bracket's
  // ends, which differ from the endpoints' labels when the segment crosses a
  // third subdomain. A labeling function's bracket is halved each step. A
  // function domain's is cut where the segment's linear interpolation of a
  // function whose sign differs at p and q vanishes (false position, with
  // Anderson and Bjorck's modification: the value at an end kept twice in a
  // row is scaled down), kept at least half an error bound away from both
  // ends so that the last cut closes the bracket: about 7 steps where halving
  // to a 1e-6 bound takes about 20. Throws DomainError for a non-finite
  // endpoint.
  std::optional<SurfacePoint> intersect(const Vec3& a, const Vec3& b) const override;
  // sample_boundary(n, 64, seed), or sample_boundary(n, 128, seed) when that
  // finds no point or fewer than 7n/8 of them. Empty when the domain is empty
  // or smaller than about a cell of the 128 grid (1/64 of the sphere's
  // radius). Crossings are found between differing labels only.
  bool crossings_follow_labels() const override { return true; }
  std::vector<SurfacePoint> initial_points(int n, uint64_t seed) const override;
  // The cell of the 128 grid: 2 radius / 128.
  double sampling_resolution() const override;
  std::pair<int, int> patch_sides(int patch) const override;
  double error_bound() const override { return error_bound_; }

  // The grid of sample_boundary: `resolution` cells of 2 radius / resolution
  // along each side of bbox() (2..256; DomainError otherwise), shifted back
  // from bbox().min by grid_offset(seed) cells and, when shifted, one cell
  // longer, so that it covers the box for every seed. The seed is all that
  // moves the sample.
  SamplingGrid sampling_grid(int resolution, uint64_t seed) const;
  // The shift of the grid for a seed, in cells along x, y and z: each in
  // [0, 1), a hash of the seed (different for neighbouring seeds); zero for
  // seed 1, the default.
  static Vec3 grid_offset(uint64_t seed);

  // sample_grid_boundary (boundary_sampler.hpp, which says what it
  // guarantees) on sampling_grid(resolution, seed), labeled by subdomain(),
  // with intersect() and patch_index, points within error_bound() of an
  // earlier one dropped. Deterministic; empty when no grid edge crosses the
  // boundary.
  std::vector<SurfacePoint> sample_boundary(int n, int resolution, uint64_t seed = 1) const;

  const BoundingSphere& sphere() const { return sphere_; }
  int max_label() const { return max_label_; }

 private:
  // Label and, for a function domain inside the sphere, the functions'
  // values (count() of them) at p.
  int label_and_values(const Vec3& p, double* values, std::uint64_t& mask) const;
  int checked(int label, const Vec3& p) const;

  LabelingFunction label_;
  FunctionLabels functions_;  // empty for a labeling-function domain
  BoundingSphere sphere_;
  double error_bound_;
  int max_label_;
};

}  // namespace tessa::domain
