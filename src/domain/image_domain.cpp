// The image domain (src/domain/image_domain.hpp) and the two factories of
// include/tessa/image.hpp.
#include "domain/image_domain.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

#include "domain/image_words.hpp"
#include "domain/labeled_domain.hpp"
#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa::domain {
namespace {

using util::format_point;

std::string voxel_name(const Image& image, std::size_t v) {
  const auto& d = image.dims();
  const std::size_t i = v % d[0], j = (v / d[0]) % d[1], k = v / (d[0] * d[1]);
  return "voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ")";
}

void check_relative_error(double e) {
  if (!(e > 0) || !std::isfinite(e)) {
    throw DomainError("image domain: relative error must be positive and finite, not " +
                      util::format_number(e));
  }
}

const Image& checked_image(const std::shared_ptr<const Image>& image) {
  if (!image || image->empty()) throw DomainError("image domain: the image is empty");
  const Vec3 s = image->spacing;
  if (!(s.x > 0 && s.y > 0 && s.z > 0) || !is_finite(s)) {
    throw DomainError("image domain: voxel size " + format_point(s) +
                      " must be positive and finite");
  }
  if (!is_finite(image->origin)) {
    throw DomainError("image domain: origin " + format_point(image->origin) + " is not finite");
  }
  for (double d : image->direction) {
    if (!std::isfinite(d)) throw DomainError("image domain: the direction matrix is not finite");
  }
  return *image;
}

}  // namespace

ImageDomain::ImageDomain(std::shared_ptr<const Image> image, const LabeledImageOptions& options)
    : image_(std::move(image)) {
  const Image& im = checked_image(image_);
  check_relative_error(options.relative_error);
  if (!is_integer(im.word_type())) {
    throw DomainError(std::string("labeled image: the voxels are ") +
                      word_type_name(im.word_type()) +
                      ", labels must be integers (a gray image takes an iso value)");
  }
  if (options.outside_label < 0 || options.outside_label > kMaxLabel) {
    throw DomainError("labeled image: outside label must be in 0..65535, not " +
                      std::to_string(options.outside_label));
  }
  if (options.label_weights &&
      !(options.label_weights_sigma > 0 && options.label_weights_sigma <= 2)) {
    throw DomainError("labeled image: label weights sigma must be in (0, 2] voxels, not " +
                      util::format_number(options.label_weights_sigma));
  }
  outside_label_ = options.outside_label;
  // Every value a label, and at least one voxel inside.
  const std::size_t n = im.voxel_count();
  std::size_t inside = 0;
  int max_label = 0;
  with_word_type(im.word_type(), [&](auto t) {
    using T = decltype(t);
    const std::byte* data = im.data();
    const long nx = static_cast<long>(im.dims()[0]), ny = static_cast<long>(im.dims()[1]);
    long i = -1, j = 0, k = 0;
    for (std::size_t v = 0; v < n; ++v) {
      if (++i == nx) {
        i = 0;
        if (++j == ny) j = 0, ++k;
      }
      const T x = word<T>(data, v);
      bool bad;
      if constexpr (std::is_signed_v<T>) {
        bad = x < 0 || static_cast<long long>(x) > kMaxLabel;
      } else {
        bad = static_cast<unsigned long long>(x) > kMaxLabel;
      }
      if (bad) {
        const std::string shown = std::is_signed_v<T>
                                      ? std::to_string(static_cast<long long>(x))
                                      : std::to_string(static_cast<unsigned long long>(x));
        throw DomainError("labeled image: " + voxel_name(im, v) + " has label " + shown +
                          ", labels must be in 0..65535");
      }
      const int l = static_cast<int>(x);
      if (l == outside_label_) continue;
      if (l == 0) {
        throw DomainError(
            "labeled image: " + voxel_name(im, v) + " has label 0 while label " +
            std::to_string(outside_label_) +
            " is outside (0 is outside to the mesher; choose 0 as the outside label)");
      }
      ++inside;
      max_label = std::max(max_label, l);
      include_in_crop(i, j, k);
    }
  });
  if (inside == 0) {
    throw DomainError("labeled image: no voxel is inside (every voxel has the outside label " +
                      std::to_string(outside_label_) + ")");
  }
  max_label_ = max_label;
  set_geometry(options.relative_error, false);
  if (options.label_weights) compute_label_weights(options.label_weights_sigma);
  build_blocks();
}

ImageDomain::ImageDomain(std::shared_ptr<const Image> image, const GrayImageOptions& options)
    : image_(std::move(image)), gray_(true) {
  const Image& im = checked_image(image_);
  check_relative_error(options.relative_error);
  if (!std::isfinite(options.iso_value)) {
    throw DomainError("gray image: iso value must be finite, not " +
                      util::format_number(options.iso_value));
  }
  if (!std::isfinite(options.value_outside)) {
    throw DomainError("gray image: value outside must be finite, not " +
                      util::format_number(options.value_outside));
  }
  iso_ = options.iso_value;
  value_outside_ = options.value_outside;
  inside_above_ = options.inside_above;
  // Finite values, and the voxels on the inside side of the iso value.
  const std::size_t n = im.voxel_count();
  const long nx = static_cast<long>(im.dims()[0]), ny = static_cast<long>(im.dims()[1]);
  auto inside = [&](double x) { return inside_above_ ? x > iso_ : x < iso_; };
  with_word_type(im.word_type(), [&](auto t) {
    using T = decltype(t);
    const std::byte* data = im.data();
    long i = -1, j = 0, k = 0;
    for (std::size_t v = 0; v < n; ++v) {
      if (++i == nx) {
        i = 0;
        if (++j == ny) j = 0, ++k;
      }
      const double x = static_cast<double>(word<T>(data, v));
      if constexpr (!std::is_integral_v<T>) {
        if (!std::isfinite(x)) {
          throw DomainError("gray image: " + voxel_name(im, v) + " is " + util::format_number(x) +
                            ", voxel values must be finite");
        }
      }
      if (inside(x)) include_in_crop(i, j, k);
    }
  });
  if (crop_lo_[0] > crop_hi_[0] && !inside(value_outside_)) {
    throw DomainError(std::string("gray image: no voxel is ") +
                      (inside_above_ ? "above" : "below") + " the iso value " +
                      util::format_number(iso_) + " (nor is the value outside)");
  }
  max_label_ = 1;
  set_geometry(options.relative_error, inside(value_outside_));
  build_blocks();
}

void ImageDomain::include_in_crop(long i, long j, long k) {
  const long q[3] = {i, j, k};
  for (int a = 0; a < 3; ++a) {
    crop_lo_[a] = std::min(crop_lo_[a], q[a]);
    crop_hi_[a] = std::max(crop_hi_[a], q[a]);
  }
}

void ImageDomain::set_geometry(double relative_error, bool outside_is_inside) {
  const Image& im = *image_;
  for (int a = 0; a < 3; ++a) n_[a] = static_cast<long>(im.dims()[a]);
  spacing_ = im.spacing;
  origin_ = im.origin;
  for (int i = 0; i < 9; ++i) rot_[i] = im.direction[i];
  axis_aligned_ = rot_[0] == 1 && rot_[4] == 1 && rot_[8] == 1 && rot_[1] == 0 && rot_[2] == 0 &&
                  rot_[3] == 0 && rot_[5] == 0 && rot_[6] == 0 && rot_[7] == 0;
  // The columns must be orthonormal: to_index uses the transpose as inverse.
  for (int c = 0; c < 3; ++c) {
    for (int d = 0; d < 3; ++d) {
      double s = 0;
      for (int r = 0; r < 3; ++r) s += rot_[3 * r + c] * rot_[3 * r + d];
      if (std::abs(s - (c == d ? 1.0 : 0.0)) > 1e-6) {
        throw DomainError("image domain: the direction matrix is not a rotation");
      }
    }
  }
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Vec3 q{c & 1 ? double(n_[0]) : -1.0, c & 2 ? double(n_[1]) : -1.0,
                 c & 4 ? double(n_[2]) : -1.0};
    const Vec3 w = to_world(q);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], w[a]);
      hi[a] = std::max(hi[a], w[a]);
    }
  }
  bbox_ = {lo, hi};
  if (!is_finite(lo) || !is_finite(hi))
    throw DomainError("image domain: the image box is not finite");
  error_bound_ = relative_error * norm(hi - lo);
  // The sampling covers the voxel centres from one before the first voxel
  // inside to one after the last (or the whole image and the layer around
  // it, when the value outside is inside): beyond them everything is outside.
  for (int a = 0; a < 3; ++a) {
    if (outside_is_inside) {
      crop_lo_[a] = -1;
      crop_hi_[a] = n_[a];
    } else {
      crop_lo_[a] = std::max(crop_lo_[a] - 1, -1L);
      crop_hi_[a] = std::min(crop_hi_[a] + 1, n_[a]);
    }
  }
  // Sampling stride: at most kMaxSamplingCells cells per axis and
  // kMaxImageSamplingPoints points.
  for (stride_ = 1;; ++stride_) {
    std::size_t points = 1;
    bool fits = true;
    for (int a = 0; a < 3; ++a) {
      const long cells = (crop_hi_[a] - crop_lo_[a] + stride_ - 1) / stride_;
      fits = fits && cells <= kMaxSamplingCells;
      points *= static_cast<std::size_t>(cells + 1);
    }
    if (fits && points <= kMaxImageSamplingPoints) break;
  }
}

Vec3 ImageDomain::to_index(const Vec3& p) const {
  Vec3 d = p - origin_;
  if (!axis_aligned_) {
    const double* r = rot_;
    d = Vec3{r[0] * d.x + r[3] * d.y + r[6] * d.z, r[1] * d.x + r[4] * d.y + r[7] * d.z,
             r[2] * d.x + r[5] * d.y + r[8] * d.z};
  }
  return {d.x / spacing_.x, d.y / spacing_.y, d.z / spacing_.z};
}

Vec3 ImageDomain::to_world(const Vec3& q) const {
  return image_->world(q.x, q.y, q.z);
}

template <class T>
int ImageDomain::labeled_at(const Vec3& q) const {
  // Base voxel and fractions; outside [-1, n] everything is outside.
  if (!(q.x > -1 && q.y > -1 && q.z > -1 && q.x < n_[0] && q.y < n_[1] && q.z < n_[2])) return 0;
  const double fx = std::floor(q.x), fy = std::floor(q.y), fz = std::floor(q.z);
  const long i0 = static_cast<long>(fx), j0 = static_cast<long>(fy), k0 = static_cast<long>(fz);
  const std::byte* data = image_->data();
  // Inside the image, the block first, then the 8 labels: most cells have one.
  if (i0 >= 0 && j0 >= 0 && k0 >= 0 && i0 + 1 < n_[0] && j0 + 1 < n_[1] && k0 + 1 < n_[2]) {
    if (const int b = block_answer(i0, j0, k0); b >= 0) return b;
    const std::size_t nx = static_cast<std::size_t>(n_[0]);
    const std::size_t plane = nx * static_cast<std::size_t>(n_[1]);
    const std::size_t v = static_cast<std::size_t>(i0) + nx * static_cast<std::size_t>(j0) +
                          plane * static_cast<std::size_t>(k0);
    const T l = word<T>(data, v);
    if (word<T>(data, v + 1) == l && word<T>(data, v + nx) == l && word<T>(data, v + nx + 1) == l &&
        word<T>(data, v + plane) == l && word<T>(data, v + plane + 1) == l &&
        word<T>(data, v + plane + nx) == l && word<T>(data, v + plane + nx + 1) == l) {
      const int label = static_cast<int>(l);
      return label == outside_label_ ? 0 : label;
    }
  }
  const double t[3] = {q.x - fx, q.y - fy, q.z - fz};
  int labels[8];
  double w[8];
  std::size_t voxel[8];
  for (int c = 0; c < 8; ++c) {
    const long i = i0 + (c & 1), j = j0 + ((c >> 1) & 1), k = k0 + ((c >> 2) & 1);
    w[c] = (c & 1 ? t[0] : 1 - t[0]) * (c & 2 ? t[1] : 1 - t[1]) * (c & 4 ? t[2] : 1 - t[2]);
    if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) {
      labels[c] = 0;
      voxel[c] = SIZE_MAX;
    } else {
      voxel[c] = static_cast<std::size_t>(i + n_[0] * (j + n_[1] * k));
      const int l = static_cast<int>(word<T>(data, voxel[c]));
      labels[c] = l == outside_label_ ? 0 : l;
    }
  }
  // The distinct labels and their scores (a cell of the border can still
  // have one).
  int distinct[8];
  double score[8];
  int m = 0;
  for (int c = 0; c < 8; ++c) {
    int s = 0;
    while (s < m && distinct[s] != labels[c]) ++s;
    if (s == m) {
      distinct[m] = labels[c];
      score[m++] = 0;
    }
  }
  if (weights_.empty()) {
    for (int c = 0; c < 8; ++c) {
      for (int s = 0; s < m; ++s) {
        if (distinct[s] == labels[c]) score[s] += w[c];
      }
    }
  } else {
    // Each corner gives its own label its blurred indicator b and shares
    // 1 - b among the other labels present (exact where two labels meet).
    const double share = 1.0 / (m - 1);
    for (int c = 0; c < 8; ++c) {
      const double b = voxel[c] == SIZE_MAX ? 1.0 : weights_[voxel[c]] * (1.0 / 255);
      for (int s = 0; s < m; ++s) {
        score[s] += w[c] * (distinct[s] == labels[c] ? b : (1 - b) * share);
      }
    }
  }
  int best = 0;
  for (int s = 1; s < m; ++s) {
    if (score[s] > score[best] || (score[s] == score[best] && distinct[s] < distinct[best])) {
      best = s;
    }
  }
  return distinct[best];
}

template <class T>
int ImageDomain::gray_at(const Vec3& q) const {
  // Beyond the layer of outside values around the image: outside, so that
  // the image box closes the domain whatever the value outside.
  if (!(q.x > -1 && q.y > -1 && q.z > -1 && q.x < n_[0] && q.y < n_[1] && q.z < n_[2])) return 0;
  const double fx = std::floor(q.x), fy = std::floor(q.y), fz = std::floor(q.z);
  const long i0 = static_cast<long>(fx), j0 = static_cast<long>(fy), k0 = static_cast<long>(fz);
  if (i0 >= 0 && j0 >= 0 && k0 >= 0) {
    if (const int b = block_answer(i0, j0, k0); b >= 0) return b;
  }
  const double t[3] = {q.x - fx, q.y - fy, q.z - fz};
  const std::byte* data = image_->data();
  double v = 0;
  for (int c = 0; c < 8; ++c) {
    const long i = i0 + (c & 1), j = j0 + ((c >> 1) & 1), k = k0 + ((c >> 2) & 1);
    const double w =
        (c & 1 ? t[0] : 1 - t[0]) * (c & 2 ? t[1] : 1 - t[1]) * (c & 4 ? t[2] : 1 - t[2]);
    if (w == 0) continue;
    const double x = i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]
                         ? value_outside_
                         : static_cast<double>(word<T>(
                               data, static_cast<std::size_t>(i + n_[0] * (j + n_[1] * k))));
    v += w * x;
  }
  return (inside_above_ ? v > iso_ : v < iso_) ? 1 : 0;
}

int ImageDomain::block_answer(long i0, long j0, long k0) const {
  const long bi = i0 >> kBlockShift, bj = j0 >> kBlockShift, bk = k0 >> kBlockShift;
  if (bi >= block_dims_[0] || bj >= block_dims_[1] || bk >= block_dims_[2]) return -1;
  const std::size_t b =
      static_cast<std::size_t>(bi) +
      static_cast<std::size_t>(block_dims_[0]) *
          (static_cast<std::size_t>(bj) +
           static_cast<std::size_t>(block_dims_[1]) * static_cast<std::size_t>(bk));
  return static_cast<int>(blocks_[b]) - 1;
}

void ImageDomain::build_blocks() {
  // Block (bi, bj, bk) holds the cells whose base voxel is in
  // [bi B, bi B + B) x ..., B = 2^kBlockShift: their corners are the voxels
  // [bi B, bi B + B] x ... (blocks that would reach beyond the image stay
  // mixed). One answer for all of them when every such voxel has one label
  // (gray: one side of the iso value, trilinear values being convex
  // combinations of the corners').
  const long side = 1L << kBlockShift;
  for (int a = 0; a < 3; ++a) block_dims_[a] = std::max(0L, (n_[a] - 1) / side);
  const std::size_t count = static_cast<std::size_t>(block_dims_[0]) *
                            static_cast<std::size_t>(block_dims_[1]) *
                            static_cast<std::size_t>(block_dims_[2]);
  blocks_.assign(count, 0);
  if (count == 0) return;
  const std::size_t nx = static_cast<std::size_t>(n_[0]);
  const std::size_t plane = nx * static_cast<std::size_t>(n_[1]);
  with_word_type(image_->word_type(), [&](auto t) {
    using T = decltype(t);
    const std::byte* data = image_->data();
    auto answer = [&](T x) -> int {
      if (gray_) {
        const double v = static_cast<double>(x);
        return (inside_above_ ? v > iso_ : v < iso_) ? 1 : 0;
      }
      const int l = static_cast<int>(x);
      return l == outside_label_ ? 0 : l;
    };
    std::size_t b = 0;
    for (long bk = 0; bk < block_dims_[2]; ++bk) {
      for (long bj = 0; bj < block_dims_[1]; ++bj) {
        for (long bi = 0; bi < block_dims_[0]; ++bi, ++b) {
          const std::size_t v0 = static_cast<std::size_t>(bi * side) +
                                 nx * static_cast<std::size_t>(bj * side) +
                                 plane * static_cast<std::size_t>(bk * side);
          const int first = answer(word<T>(data, v0));
          bool one = true;
          for (long k = 0; k <= side && one; ++k) {
            for (long j = 0; j <= side && one; ++j) {
              const std::size_t row =
                  v0 + plane * static_cast<std::size_t>(k) + nx * static_cast<std::size_t>(j);
              for (long i = 0; i <= side; ++i) {
                if (answer(word<T>(data, row + static_cast<std::size_t>(i))) != first) {
                  one = false;
                  break;
                }
              }
            }
          }
          if (one) blocks_[b] = static_cast<std::uint16_t>(first + 1);
        }
      }
    }
  });
}

int ImageDomain::label_at_index(const Vec3& q) const {
  return with_word_type(image_->word_type(), [&](auto t) {
    using T = decltype(t);
    if (gray_) return gray_at<T>(q);
    if constexpr (std::is_integral_v<T>) return labeled_at<T>(q);
    return 0;  // unreachable: labeled images are integer
  });
}

int ImageDomain::subdomain(const Vec3& p) const {
  if (std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z)) {
    throw DomainError("image domain: subdomain query at a NaN point " + format_point(p));
  }
  return label_at_index(to_index(p));
}

std::optional<SurfacePoint> ImageDomain::intersect(const Vec3& a, const Vec3& b) const {
  if (!is_finite(a) || !is_finite(b)) {
    throw DomainError("segment query with a non-finite endpoint " + format_point(a) + " - " +
                      format_point(b));
  }
  Vec3 p = to_index(a), q = to_index(b);
  const int label_a = label_at_index(p);
  int label_b = label_at_index(q);
  if (label_a == label_b) return std::nullopt;
  // World length of an index-space step: the rotation keeps lengths.
  auto world_length2 = [&](const Vec3& d) {
    const Vec3 s{d.x * spacing_.x, d.y * spacing_.y, d.z * spacing_.z};
    return squared_norm(s);
  };
  const double bound2 = error_bound_ * error_bound_;
  // Invariant: label(p) == label_a != label(q) == label_b.
  while (world_length2(q - p) >= bound2) {
    const Vec3 m = 0.5 * (p + q);
    if (m == p || m == q) break;
    const int label_m = label_at_index(m);
    if (label_m == label_a) {
      p = m;
    } else {
      q = m;
      label_b = label_m;
    }
  }
  return SurfacePoint{to_world(0.5 * (p + q)), patch_index(label_a, label_b)};
}

std::vector<SurfacePoint> ImageDomain::initial_points(int n, uint64_t /*seed*/) const {
  // Grid point (i, j, k) is voxel centre crop_lo + (i s, j s, k s): the first
  // and last layers are outside (beyond the voxels inside, or beyond the
  // image).
  SamplingGrid grid;
  grid.origin = {double(crop_lo_[0]), double(crop_lo_[1]), double(crop_lo_[2])};
  grid.spacing = {double(stride_), double(stride_), double(stride_)};
  for (int a = 0; a < 3; ++a) {
    grid.cells[a] = static_cast<int>((crop_hi_[a] - crop_lo_[a] + stride_ - 1) / stride_);
  }
  // Labels of 8 bits when they fit (gray images, most segmentations), else 16.
  const bool direct = !gray_ && weights_.empty();
  auto fill = [&](auto& labels) {
    using L = typename std::remove_reference_t<decltype(labels)>::value_type;
    labels.resize(grid.point_count());
    with_word_type(image_->word_type(), [&](auto t) {
      using T = decltype(t);
      const std::byte* data = image_->data();
      std::size_t g = 0;
      for (int k = 0; k <= grid.cells[2]; ++k) {
        const long vk = crop_lo_[2] + static_cast<long>(k) * stride_;
        for (int j = 0; j <= grid.cells[1]; ++j) {
          const long vj = crop_lo_[1] + static_cast<long>(j) * stride_;
          for (int i = 0; i <= grid.cells[0]; ++i, ++g) {
            const long vi = crop_lo_[0] + static_cast<long>(i) * stride_;
            const bool in = vi >= 0 && vj >= 0 && vk >= 0 && vi < n_[0] && vj < n_[1] && vk < n_[2];
            int label = 0;
            if (in && direct) {
              label = static_cast<int>(
                  word<T>(data, static_cast<std::size_t>(vi + n_[0] * (vj + n_[1] * vk))));
              if (label == outside_label_) label = 0;
            } else if (in) {
              label = label_at_index(Vec3{double(vi), double(vj), double(vk)});
            }
            labels[g] = static_cast<L>(label);
          }
        }
      }
    });
  };
  BoundaryQueries queries;
  queries.intersect = [this](const Vec3& a, const Vec3& b) {
    return intersect(to_world(a), to_world(b));
  };
  queries.patch = [](int a, int b) { return patch_index(a, b); };
  queries.tolerance = error_bound_;
  if (max_label_ <= 255) {
    std::vector<std::uint8_t> labels;
    fill(labels);
    return sample_grid_boundary(grid, std::span<const std::uint8_t>(labels), queries, n);
  }
  std::vector<std::uint16_t> labels;
  fill(labels);
  return sample_grid_boundary(grid, std::span<const std::uint16_t>(labels), queries, n);
}

double ImageDomain::sampling_resolution() const {
  return stride_ * std::max({spacing_.x, spacing_.y, spacing_.z});
}

std::pair<int, int> ImageDomain::patch_sides(int patch) const {
  if (gray_) return patch == 1 ? std::pair<int, int>{0, 1} : std::pair<int, int>{0, 0};
  return patch_labels(patch);
}

void ImageDomain::compute_label_weights(double sigma) {
  const std::size_t n = image_->voxel_count();
  const long nx = n_[0], ny = n_[1], nz = n_[2];
  const std::size_t plane = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  const int r = static_cast<int>(std::ceil(2.5 * sigma));
  std::vector<double> g(2 * r + 1);
  double gsum = 0;
  for (int d = -r; d <= r; ++d) gsum += g[d + r] = std::exp(-0.5 * d * d / (sigma * sigma));
  for (double& x : g) x /= gsum;  // the 3D kernel g(dx) g(dy) g(dz) sums to 1
  std::vector<std::uint16_t> labels(n);
  with_word_type(image_->word_type(), [&](auto t) {
    using T = decltype(t);
    const std::byte* data = image_->data();
    for (std::size_t v = 0; v < n; ++v) {
      const int l = static_cast<int>(word<T>(data, v));
      labels[v] = static_cast<std::uint16_t>(l == outside_label_ ? 0 : l);
    }
  });
  // The weights matter only at the corners of cells whose corners have
  // different labels (subdomain() answers from the labels alone in the
  // others), i.e. voxels with a voxel of another label among their 26
  // neighbours: a voxel whose +x, +y or +z neighbour differs marks both,
  // then a dilation by one voxel along each axis.
  std::vector<std::uint8_t> near(n, 0), spread(n);
  for (long k = 0, v = 0; k < nz; ++k) {
    for (long j = 0; j < ny; ++j) {
      for (long i = 0; i < nx; ++i, ++v) {
        const std::uint16_t l = labels[v];
        if (i + 1 < nx && labels[v + 1] != l) near[v] = near[v + 1] = 1;
        if (j + 1 < ny && labels[v + nx] != l) near[v] = near[v + nx] = 1;
        if (k + 1 < nz && labels[v + plane] != l) near[v] = near[v + plane] = 1;
      }
    }
  }
  // Dilations: spread = near OR its two neighbours along the axis.
  for (long k = 0, v = 0; k < nz; ++k) {
    for (long j = 0; j < ny; ++j, v += nx) {
      const std::uint8_t* in = near.data() + v;
      std::uint8_t* out = spread.data() + v;
      for (long i = 0; i < nx; ++i) {
        out[i] = in[i] | (i > 0 ? in[i - 1] : 0) | (i + 1 < nx ? in[i + 1] : 0);
      }
    }
  }
  near.swap(spread);
  for (int a = 1; a < 3; ++a) {
    const std::size_t step = a == 1 ? static_cast<std::size_t>(nx) : plane;
    for (long k = 0, v = 0; k < nz; ++k) {
      for (long j = 0; j < ny; ++j, v += nx) {
        const long s = a == 1 ? j : k;
        const long len = a == 1 ? ny : nz;
        const std::uint8_t* in = near.data() + v;
        const std::uint8_t* before = s > 0 ? in - step : in;
        const std::uint8_t* after = s + 1 < len ? in + step : in;
        std::uint8_t* out = spread.data() + v;
        for (long i = 0; i < nx; ++i) out[i] = in[i] | before[i] | after[i];
      }
    }
    near.swap(spread);
  }
  std::vector<std::uint8_t>().swap(spread);
  // The blurred indicator of each near voxel's own label; voxels beyond the
  // image repeat the border (so that the image box stays where it is).
  weights_.assign(n, 255);
  auto at = [&](long i, long j, long k) { return static_cast<std::size_t>(i + nx * (j + ny * k)); };
  std::vector<long> xs(2 * r + 1), ys(2 * r + 1), zs(2 * r + 1);
  for (long k = 0; k < nz; ++k) {
    for (int d = -r; d <= r; ++d) zs[d + r] = std::clamp<long>(k + d, 0, nz - 1);
    for (long j = 0; j < ny; ++j) {
      for (int d = -r; d <= r; ++d) ys[d + r] = std::clamp<long>(j + d, 0, ny - 1);
      for (long i = 0; i < nx; ++i) {
        const std::size_t v = at(i, j, k);
        if (!near[v]) continue;
        for (int d = -r; d <= r; ++d) xs[d + r] = std::clamp<long>(i + d, 0, nx - 1);
        const std::uint16_t l = labels[v];
        double sum = 0;
        for (int dz = 0; dz <= 2 * r; ++dz) {
          for (int dy = 0; dy <= 2 * r; ++dy) {
            const std::uint16_t* row = labels.data() + at(0, ys[dy], zs[dz]);
            double line = 0;
            for (int dx = 0; dx <= 2 * r; ++dx) {
              if (row[xs[dx]] == l) line += g[dx];
            }
            sum += g[dz] * g[dy] * line;
          }
        }
        weights_[v] = static_cast<std::uint8_t>(std::lround(std::clamp(sum, 0.0, 1.0) * 255));
      }
    }
  }
}

}  // namespace tessa::domain

namespace tessa {

std::unique_ptr<Domain> make_labeled_image_domain(std::shared_ptr<const Image> image,
                                                  const LabeledImageOptions& options) {
  return std::make_unique<domain::ImageDomain>(std::move(image), options);
}

std::unique_ptr<Domain> make_gray_image_domain(std::shared_ptr<const Image> image,
                                               const GrayImageOptions& options) {
  return std::make_unique<domain::ImageDomain>(std::move(image), options);
}

}  // namespace tessa
