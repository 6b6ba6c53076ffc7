// The image domain (domain layer): labeled and gray 3D images as oracles.
// Points are mapped to the image's continuous index coordinates (voxel centres
// at integers) and labeled from the 8 voxels around them; crossings are found
// by bisection between differing labels; the initial points come from the
// boundary sampler run on the voxel centres themselves.
#pragma once

#include <climits>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "domain/boundary_sampler.hpp"
#include "tessa/domain.hpp"
#include "tessa/image.hpp"

namespace tessa::domain {

// Most grid points the initial sampling of an image asks labels for at once:
// a larger image is sampled at every second (third, ...) voxel centre.
inline constexpr std::size_t kMaxImageSamplingPoints = std::size_t{1} << 22;

class ImageDomain final : public Domain {
 public:
  // Throws DomainError as make_labeled_image_domain and make_gray_image_domain
  // document (include/tessa/image.hpp).
  ImageDomain(std::shared_ptr<const Image> image, const LabeledImageOptions& options);
  ImageDomain(std::shared_ptr<const Image> image, const GrayImageOptions& options);

  // The world box of the index range [-1, n] along each axis: voxel centres
  // and the outside layer around them (beyond it everything is outside).
  Bbox bbox() const override { return bbox_; }
  // Labeled: the label with the largest trilinear weight among the 8 voxels
  // around p (voxels beyond the image have the outside label), or with label
  // weights the largest interpolated blurred indicator (see LabeledImageOptions);
  // ties go to the smaller label. Gray: 1 where the trilinear interpolation is
  // above (below) the iso value. A voxel's own centre has the voxel's label
  // (without label weights). Throws DomainError for a NaN coordinate.
  int subdomain(const Vec3& p) const override;
  // Bisection of [a, b] (in index coordinates) between points of differing
  // labels until the bracket is shorter than error_bound() in world length;
  // the patch is the one between the final bracket's labels. Throws
  // DomainError for a non-finite endpoint.
  std::optional<SurfacePoint> intersect(const Vec3& a, const Vec3& b) const override;
  bool crossings_follow_labels() const override { return true; }
  // sample_grid_boundary on the voxel centres (every sampling_stride()-th)
  // of the box of the voxels inside and one outside layer around it.
  std::vector<SurfacePoint> initial_points(int n, uint64_t seed) const override;
  // sampling_stride() times the largest voxel side.
  double sampling_resolution() const override;
  // patch_labels(patch) (labels in 0..65535), {0, 0} otherwise; a gray image
  // has patch 1 only.
  std::pair<int, int> patch_sides(int patch) const override;
  double error_bound() const override { return error_bound_; }

  // Continuous index coordinates of a world point.
  Vec3 to_index(const Vec3& p) const;
  Vec3 to_world(const Vec3& q) const;
  // The subdomain at index coordinates q.
  int label_at_index(const Vec3& q) const;
  // Voxel centres between two grid points of the initial sampling.
  int sampling_stride() const { return stride_; }
  // The label weights (label_weights on): per voxel, 255 times the blurred
  // indicator of its own label; empty otherwise.
  const std::vector<std::uint8_t>& label_weights() const { return weights_; }
  // The largest subdomain label.
  int max_label() const { return max_label_; }

 private:
  // The voxel box of the sampling (crop_lo_, crop_hi_) grows over the voxels
  // inside; set_geometry widens it by the outside layer around them.
  void include_in_crop(long i, long j, long k);
  void set_geometry(double relative_error, bool outside_is_inside);
  void compute_label_weights(double sigma);
  // The uniform blocks of cells (see build_blocks): the answer of every point
  // in the cell of base voxel (i0, j0, k0) >= 0, or -1 when its block is mixed
  // or beyond the blocks.
  void build_blocks();
  int block_answer(long i0, long j0, long k0) const;
  template <class T>
  int labeled_at(const Vec3& q) const;
  template <class T>
  int gray_at(const Vec3& q) const;

  std::shared_ptr<const Image> image_;
  bool gray_ = false;
  // Labeled.
  int outside_label_ = 0;
  std::vector<std::uint8_t> weights_;
  // Gray.
  double iso_ = 0, value_outside_ = 0;
  bool inside_above_ = true;

  long n_[3] = {0, 0, 0};
  Vec3 spacing_;
  Vec3 origin_;
  double rot_[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, columns = image axes
  bool axis_aligned_ = true;
  Bbox bbox_;
  double error_bound_ = 0;
  // Per block of 8^3 cells, 1 + the answer of all its points, or 0 (mixed):
  // a query in a uniform block reads 2 bytes instead of 8 voxels spread over
  // up to 4 cache lines.
  static constexpr int kBlockShift = 3;
  std::vector<std::uint16_t> blocks_;
  long block_dims_[3] = {0, 0, 0};
  long crop_lo_[3] = {LONG_MAX, LONG_MAX, LONG_MAX}, crop_hi_[3] = {-1, -1, -1};
  int stride_ = 1;
  int max_label_ = 1;
};

}  // namespace tessa::domain
