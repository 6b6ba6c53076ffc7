// The labeled and gray image domains (src/domain/image_domain.hpp).
#include "domain/image_domain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <set>

#include "domain/labeled_domain.hpp"
#include "tessa/error.hpp"
#include "tessa/image.hpp"

namespace tessa::domain {
namespace {

// An n^3 image of `type` whose voxels within `radius` (voxels) of the centre
// are `label`, the others `background`.
std::shared_ptr<Image> ball_image(std::size_t n, double radius, int label, int background = 0,
                                  ImageWordType type = ImageWordType::u8) {
  auto image = std::make_shared<Image>(std::array<std::size_t, 3>{n, n, n}, type);
  const double c = (n - 1) / 2.0;
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < n; ++i) {
        const double d = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c));
        image->set(i, j, k, d <= radius ? label : background);
      }
    }
  }
  return image;
}

TEST(ImageDomain, VoxelCentresHaveTheirOwnLabels) {
  auto image = ball_image(20, 6, 7);
  image->set(3, 4, 5, 127);
  image->spacing = {0.5, 1.0, 2.0};
  image->origin = {10, -3, 1};
  ImageDomain domain(image, LabeledImageOptions{});
  for (std::size_t k = 0; k < 20; ++k) {
    for (std::size_t j = 0; j < 20; ++j) {
      for (std::size_t i = 0; i < 20; ++i) {
        ASSERT_EQ(domain.subdomain(image->world(i, j, k)), static_cast<int>(image->value(i, j, k)))
            << i << " " << j << " " << k;
      }
    }
  }
  EXPECT_EQ(domain.max_label(), 127);
  // Outside the image box: outside.
  EXPECT_EQ(domain.subdomain(image->world(-2, 5, 5)), 0);
  EXPECT_EQ(domain.subdomain(image->world(5, 5, 25)), 0);
  const Bbox box = domain.bbox();
  EXPECT_DOUBLE_EQ(box.min.x, 10 - 0.5);
  EXPECT_DOUBLE_EQ(box.max.z, 1 + 2.0 * 20);
  EXPECT_EQ(domain.patch_sides(patch_index(7, 127)), (std::pair<int, int>{7, 127}));
}

// The labels' trilinear weights, computed the plain way: what subdomain()
// answers, whether a point's block of cells is uniform or not.
int plain_label(const Image& image, const Vec3& q) {
  const auto& d = image.dims();
  if (!(q.x > -1 && q.y > -1 && q.z > -1 && q.x < d[0] && q.y < d[1] && q.z < d[2])) return 0;
  const long i0 = long(std::floor(q.x)), j0 = long(std::floor(q.y)), k0 = long(std::floor(q.z));
  std::map<int, double> score;
  for (int c = 0; c < 8; ++c) {
    const long i = i0 + (c & 1), j = j0 + ((c >> 1) & 1), k = k0 + ((c >> 2) & 1);
    const double w = (c & 1 ? q.x - i0 : 1 - (q.x - i0)) * (c & 2 ? q.y - j0 : 1 - (q.y - j0)) *
                     (c & 4 ? q.z - k0 : 1 - (q.z - k0));
    const bool in =
        i >= 0 && j >= 0 && k >= 0 && i < long(d[0]) && j < long(d[1]) && k < long(d[2]);
    score[in ? int(image.value(i, j, k)) : 0] += w;
  }
  int best = score.begin()->first;
  for (const auto& [label, w] : score) {
    if (w > score[best]) best = label;
  }
  return best;
}

TEST(ImageDomain, AnswersAreTheLabelsTrilinearWeights) {
  auto image = ball_image(40, 13, 2);
  for (std::size_t k = 0; k < 40; ++k) {
    for (std::size_t j = 0; j < 40; ++j) {
      for (std::size_t i = 25; i < 40; ++i) {
        if (image->value(i, j, k) == 2) image->set(i, j, k, 5);
      }
    }
  }
  ImageDomain domain(image, LabeledImageOptions{});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-1.5, 40.5);
  for (int r = 0; r < 200000; ++r) {
    const Vec3 q{x(rng), x(rng), x(rng)};
    ASSERT_EQ(domain.label_at_index(q), plain_label(*image, q)) << q.x << " " << q.y << " " << q.z;
  }
}

TEST(ImageDomain, HonoursARotation) {
  auto image = ball_image(16, 4, 3);
  image->set(1, 2, 3, 9);
  // 90 degrees about z: the image's x axis is world y, its y axis world -x.
  image->direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  image->origin = {1, 2, 3};
  ImageDomain domain(image, LabeledImageOptions{});
  const Vec3 w = image->world(1, 2, 3);
  EXPECT_DOUBLE_EQ(w.x, 1 - 2.0);
  EXPECT_DOUBLE_EQ(w.y, 2 + 1.0);
  EXPECT_EQ(domain.subdomain(w), 9);
  EXPECT_EQ(domain.subdomain(image->world(7.5, 7.5, 7.5)), 3);
  const Vec3 q = domain.to_index(w);
  EXPECT_NEAR(q.x, 1, 1e-12);
  EXPECT_NEAR(q.y, 2, 1e-12);
  image->direction = {1, 0, 0, 0, 2, 0, 0, 0, 1};
  EXPECT_THROW(ImageDomain(image, LabeledImageOptions{}), DomainError);
}

TEST(ImageDomain, IntersectFindsTheLabelChange) {
  auto image = ball_image(24, 8, 2);
  ImageDomain domain(image, LabeledImageOptions{});
  const Vec3 c = image->world(11.5, 11.5, 11.5);
  const Vec3 far = image->world(30, 11.5, 11.5);
  const auto hit = domain.intersect(c, far);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->patch, patch_index(0, 2));
  // Between the last voxel inside (x index 19) and the first outside (20).
  const Vec3 q = domain.to_index(hit->point);
  EXPECT_GT(q.x, 19.0);
  EXPECT_LT(q.x, 20.0);
  EXPECT_FALSE(domain.intersect(c, image->world(12, 12, 12)));
  // The image border closes the domain: a label touching it ends half a voxel out.
  auto full = ball_image(8, 100, 4);
  ImageDomain filled(full, LabeledImageOptions{});
  const auto border = filled.intersect(full->world(3, 3, 3), full->world(12, 3, 3));
  ASSERT_TRUE(border);
  EXPECT_NEAR(border->point.x, 7.5, 1e-2);
  EXPECT_THROW(domain.intersect(c, Vec3{NAN, 0, 0}), DomainError);
  EXPECT_THROW(domain.subdomain(Vec3{0, NAN, 0}), DomainError);
}

TEST(ImageDomain, OutsideLabel) {
  auto image = ball_image(12, 3, 5, 9);
  LabeledImageOptions options;
  options.outside_label = 9;
  ImageDomain domain(image, options);
  EXPECT_EQ(domain.subdomain(image->world(5.5, 5.5, 5.5)), 5);
  EXPECT_EQ(domain.subdomain(image->world(0, 0, 0)), 0);
  // A 0 voxel cannot be a subdomain.
  image->set(0, 0, 0, 0);
  try {
    ImageDomain bad(image, options);
    FAIL();
  } catch (const DomainError& e) {
    EXPECT_STREQ(e.what(),
                 "labeled image: voxel (0, 0, 0) has label 0 while label 9 is outside (0 is "
                 "outside to the mesher; choose 0 as the outside label)");
  }
}

TEST(ImageDomain, RefusesWhatIsNoLabeledImage) {
  auto message = [](const std::shared_ptr<Image>& image, LabeledImageOptions options = {}) {
    try {
      ImageDomain domain(image, options);
    } catch (const DomainError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(std::make_shared<Image>()), "image domain: the image is empty");
  EXPECT_EQ(message(ball_image(6, 2, 1, 0, ImageWordType::f32)),
            "labeled image: the voxels are float32, labels must be integers (a gray image "
            "takes an iso value)");
  auto big = ball_image(6, 2, 1, 0, ImageWordType::u32);
  big->set(1, 2, 3, 70000);
  EXPECT_EQ(message(big),
            "labeled image: voxel (1, 2, 3) has label 70000, labels must be in 0..65535");
  auto negative = ball_image(6, 2, 1, 0, ImageWordType::i16);
  negative->set(4, 0, 0, -3);
  EXPECT_EQ(message(negative),
            "labeled image: voxel (4, 0, 0) has label -3, labels must be in 0..65535");
  EXPECT_EQ(message(ball_image(6, 0.1, 0)),
            "labeled image: no voxel is inside (every voxel has the outside label 0)");
  auto image = ball_image(6, 2, 1);
  image->spacing = {1, 0, 1};
  EXPECT_EQ(message(image), "image domain: voxel size (1, 0, 1) must be positive and finite");
  LabeledImageOptions sigma;
  sigma.label_weights = true;
  sigma.label_weights_sigma = 3;
  EXPECT_EQ(message(ball_image(6, 2, 1), sigma),
            "labeled image: label weights sigma must be in (0, 2] voxels, not 3");
  LabeledImageOptions error;
  error.relative_error = 0;
  EXPECT_EQ(message(ball_image(6, 2, 1), error),
            "image domain: relative error must be positive and finite, not 0");
}

// How far the crossings along random rays from the centre are from the
// sphere the image samples: root mean square, largest, and the spread about
// their mean (the stairs, without the blur's shrinkage).
struct SurfaceError {
  double rms = 0, max = 0, spread = 0;
};
SurfaceError surface_error(const ImageDomain& domain, const Vec3& c, double radius) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  double sum = 0, sum2 = 0;
  SurfaceError e;
  const int rays = 2000;
  for (int r = 0; r < rays; ++r) {
    Vec3 d{normal(rng), normal(rng), normal(rng)};
    d = d / norm(d);
    const auto hit = domain.intersect(c, c + 2 * radius * d);
    EXPECT_TRUE(hit);
    if (!hit) continue;
    const double x = norm(hit->point - c) - radius;
    sum += x;
    sum2 += x * x;
    e.max = std::max(e.max, std::abs(x));
  }
  e.rms = std::sqrt(sum2 / rays);
  e.spread = std::sqrt(std::max(0.0, sum2 / rays - (sum / rays) * (sum / rays)));
  return e;
}

TEST(ImageDomain, LabelWeightsSmoothTheStairs) {
  // A sphere of radius 12.7 voxels centred between voxels.
  const double radius = 12.7;
  const Vec3 c{15.5, 15.5, 15.5};
  auto image = std::make_shared<Image>(std::array<std::size_t, 3>{32, 32, 32}, ImageWordType::u8);
  for (std::size_t k = 0; k < 32; ++k) {
    for (std::size_t j = 0; j < 32; ++j) {
      for (std::size_t i = 0; i < 32; ++i) {
        image->set(i, j, k, norm(image->world(i, j, k) - c) <= radius ? 1 : 0);
      }
    }
  }
  ImageDomain stairs(image, LabeledImageOptions{});
  LabeledImageOptions options;
  options.label_weights = true;
  ImageDomain smooth(image, options);
  EXPECT_EQ(smooth.label_weights().size(), image->voxel_count());
  const SurfaceError e0 = surface_error(stairs, c, radius);
  const SurfaceError e1 = surface_error(smooth, c, radius);
  // Measured: rms 0.188 -> 0.132, max 0.471 -> 0.322, spread 0.186 -> 0.075 voxels.
  EXPECT_LT(e1.rms, 0.8 * e0.rms) << e0.rms << " " << e1.rms;
  EXPECT_LT(e1.max, 0.8 * e0.max) << e0.max << " " << e1.max;
  EXPECT_LT(e1.spread, 0.5 * e0.spread) << e0.spread << " " << e1.spread;
  // Far from the surface the labels are the voxels'.
  EXPECT_EQ(smooth.subdomain(c), 1);
  EXPECT_EQ(smooth.subdomain(image->world(0, 0, 0)), 0);
}

TEST(ImageDomain, InitialPointsOnFiftyBalls) {
  // 50 random balls of radius 1.5 to 4 voxels in a 100^3 image (labels 1..5),
  // apart from each other: every one gets an initial point.
  const std::size_t n = 100;
  auto image = std::make_shared<Image>(std::array<std::size_t, 3>{n, n, n}, ImageWordType::u8);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(6, n - 7), rad(1.5, 4);
  struct Ball {
    Vec3 c;
    double r;
  };
  std::vector<Ball> balls;
  while (balls.size() < 50) {
    const Ball b{{pos(rng), pos(rng), pos(rng)}, rad(rng)};
    bool apart = true;
    for (const Ball& o : balls) apart = apart && norm(o.c - b.c) > o.r + b.r + 3;
    if (apart) balls.push_back(b);
  }
  for (std::size_t s = 0; s < balls.size(); ++s) {
    const Ball& b = balls[s];
    for (long k = long(b.c.z - 5); k <= long(b.c.z + 5); ++k) {
      for (long j = long(b.c.y - 5); j <= long(b.c.y + 5); ++j) {
        for (long i = long(b.c.x - 5); i <= long(b.c.x + 5); ++i) {
          if (norm(Vec3{double(i), double(j), double(k)} - b.c) <= b.r) {
            image->set(i, j, k, 1 + s % 5);
          }
        }
      }
    }
  }
  ImageDomain domain(image, LabeledImageOptions{});
  EXPECT_EQ(domain.sampling_stride(), 1);
  const auto points = domain.initial_points(60, 1);
  for (const Ball& b : balls) {
    int near = 0;
    for (const SurfacePoint& p : points) near += norm(p.point - b.c) < b.r + 1.5;
    EXPECT_GE(near, 1) << "ball at " << b.c.x << " " << b.c.y << " " << b.c.z << " r " << b.r;
  }
  for (const SurfacePoint& p : points) {
    const auto sides = domain.patch_sides(p.patch);
    EXPECT_EQ(sides.first, 0);
    EXPECT_GE(sides.second, 1);
  }
}

TEST(ImageDomain, LargeImagesAreSampledWithAStride) {
  // A rod along the whole of a 600-voxel axis: 601 cells are too many.
  auto image = std::make_shared<Image>(std::array<std::size_t, 3>{600, 40, 40}, ImageWordType::u8);
  for (std::size_t i = 0; i < 600; ++i) image->set(i, 20, 20, 1);
  ImageDomain domain(image, LabeledImageOptions{});
  EXPECT_EQ(domain.sampling_stride(), 2);
  EXPECT_DOUBLE_EQ(domain.sampling_resolution(), 2.0);
  // The sampling covers the voxels inside only: one voxel needs no stride.
  auto speck = std::make_shared<Image>(std::array<std::size_t, 3>{600, 40, 40}, ImageWordType::u8);
  speck->set(300, 20, 20, 1);
  speck->set(303, 21, 20, 1);
  ImageDomain small(speck, LabeledImageOptions{});
  EXPECT_EQ(small.sampling_stride(), 1);
  EXPECT_FALSE(small.initial_points(10, 1).empty());
}

TEST(ImageDomain, GrayImage) {
  // f = radius - distance: above 0 inside a ball of radius 7.
  auto image = std::make_shared<Image>(std::array<std::size_t, 3>{20, 20, 20}, ImageWordType::f32);
  const Vec3 c{9.5, 9.5, 9.5};
  for (std::size_t k = 0; k < 20; ++k) {
    for (std::size_t j = 0; j < 20; ++j) {
      for (std::size_t i = 0; i < 20; ++i) {
        image->set(i, j, k, 7 - norm(Vec3{double(i), double(j), double(k)} - c));
      }
    }
  }
  GrayImageOptions options;
  options.iso_value = 0;
  options.value_outside = -10;
  ImageDomain domain(image, options);
  EXPECT_EQ(domain.subdomain(c), 1);
  EXPECT_EQ(domain.subdomain({0, 0, 0}), 0);
  const auto hit = domain.intersect(c, c + Vec3{20, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->patch, 1);
  EXPECT_NEAR(hit->point.x, c.x + 7, 0.05);
  EXPECT_EQ(domain.patch_sides(1), (std::pair<int, int>{0, 1}));
  EXPECT_EQ(domain.patch_sides(2), (std::pair<int, int>{0, 0}));
  options.inside_above = false;
  ImageDomain below(image, options);
  EXPECT_EQ(below.subdomain(c), 0);
  EXPECT_EQ(below.subdomain({0, 0, 0}), 1);
  EXPECT_FALSE(domain.initial_points(30, 1).empty());
  // Beyond the image box: outside, even where the value outside is inside.
  EXPECT_EQ(below.subdomain(image->world(-1.5, 3, 3)), 0);
  EXPECT_EQ(below.subdomain(image->world(-0.9, 3, 3)), 1);
  EXPECT_FALSE(below.initial_points(30, 1).empty());
  GrayImageOptions high;
  high.iso_value = 100;
  try {
    ImageDomain none(image, high);
    FAIL();
  } catch (const DomainError& e) {
    EXPECT_STREQ(e.what(),
                 "gray image: no voxel is above the iso value 100 (nor is the value outside)");
  }
  image->set(3, 4, 5, NAN);
  try {
    ImageDomain bad(image, GrayImageOptions{});
    FAIL();
  } catch (const DomainError& e) {
    EXPECT_STREQ(e.what(), "gray image: voxel (3, 4, 5) is nan, voxel values must be finite");
  }
}

}  // namespace
}  // namespace tessa::domain
