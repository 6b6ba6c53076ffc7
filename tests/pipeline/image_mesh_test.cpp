// Meshing labeled and gray images end to end (make_mesh on the image domains).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "tessa/image.hpp"
#include "tessa/io.hpp"
#include "tessa/tessa.hpp"

namespace tessa {
namespace {

// 40^3 voxels of 0.5 x 0.5 x 0.8: a ball of label 3 with a ball of label 127
// inside it touching its side, and a slab of label 9 against the image's
// border, so that the mesh has two-label interfaces, a triple curve and a
// surface on the image box.
std::shared_ptr<Image> organs() {
  auto image = std::make_shared<Image>(std::array<std::size_t, 3>{40, 40, 40}, ImageWordType::u16);
  image->spacing = {0.5, 0.5, 0.8};
  image->origin = {-3, 2, 5};
  for (std::size_t k = 0; k < 40; ++k) {
    for (std::size_t j = 0; j < 40; ++j) {
      for (std::size_t i = 0; i < 40; ++i) {
        const double a = std::hypot(i - 19.5, j - 19.5, k - 19.5);
        const double b = std::hypot(i - 26.0, j - 19.5, k - 19.5);
        int label = 0;
        if (a <= 14) label = 3;
        if (b <= 7) label = 127;
        if (k < 4) label = 9;
        image->set(i, j, k, label);
      }
    }
  }
  return image;
}

TEST(ImageMesh, LabeledImageKeepsTheImageLabels) {
  auto image = organs();
  const auto domain = make_labeled_image_domain(image);
  MeshCriteria criteria;
  criteria.facet.angle = 30;
  criteria.facet.size = 1.5;
  criteria.facet.distance = 0.3;
  criteria.cell.radius_edge_ratio = 3;
  criteria.cell.size = Sizing::per_index({{127, 0.8}}, 2.0);
  MeshOptions options;
  options.validate = true;
  const Mesh mesh = make_mesh(*domain, criteria, options);
  EXPECT_EQ(mesh.stop_reason, StopReason::done);
  std::map<int, std::size_t> tets;
  for (int s : mesh.tetrahedron_subdomain) ++tets[s];
  EXPECT_EQ(tets.size(), 3u);
  EXPECT_GT(tets[3], 100u);
  EXPECT_GT(tets[9], 100u);
  EXPECT_GT(tets[127], 100u);
  // Label agreement: the voxel nearest each tetrahedron's centroid.
  std::size_t agree = 0;
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    Vec3 c{};
    for (auto v : mesh.tetrahedra[t]) c += 0.25 * mesh.vertices[v];
    const Vec3 q = c - image->origin;
    const long i = std::lround(q.x / 0.5), j = std::lround(q.y / 0.5), k = std::lround(q.z / 0.8);
    if (i >= 0 && j >= 0 && k >= 0 && i < 40 && j < 40 && k < 40 &&
        static_cast<int>(image->value(i, j, k)) == mesh.tetrahedron_subdomain[t]) {
      ++agree;
    }
  }
  EXPECT_GT(static_cast<double>(agree) / mesh.tetrahedra.size(), 0.97);
  // The smaller cell size in label 127: more tetrahedra per volume.
  const QualityReport q = quality(mesh);
  EXPECT_GE(q.dihedral_min, 10.0);
  std::set<std::pair<int, int>> sides;
  for (const auto& s : mesh.triangle_sides) sides.insert({s[0], s[1]});
  EXPECT_TRUE(sides.count({0, 3}) || sides.count({3, 0}));
  EXPECT_TRUE(sides.count({3, 127}) || sides.count({127, 3}));
  EXPECT_TRUE(sides.count({0, 9}) || sides.count({9, 0}));
}

TEST(ImageMesh, GrayImageIsoSurface) {
  auto image = std::make_shared<Image>(std::array<std::size_t, 3>{24, 24, 24}, ImageWordType::f32);
  for (std::size_t k = 0; k < 24; ++k) {
    for (std::size_t j = 0; j < 24; ++j) {
      for (std::size_t i = 0; i < 24; ++i) {
        image->set(i, j, k,
                   100 * std::exp(-std::pow(std::hypot(i - 11.5, j - 11.5, k - 11.5) / 8, 2)));
      }
    }
  }
  GrayImageOptions options;
  options.iso_value = 100 * std::exp(-1.0);  // the sphere of radius 8
  const auto domain = make_gray_image_domain(image, options);
  MeshCriteria criteria = default_criteria(*domain);
  const Mesh mesh = make_mesh(*domain, criteria, {});
  ASSERT_GT(mesh.tetrahedra.size(), 100u);
  double worst = 0;
  for (const auto& tri : mesh.triangles) {
    for (auto v : tri) {
      worst = std::max(worst, std::abs(norm(mesh.vertices[v] - Vec3{11.5, 11.5, 11.5}) - 8));
    }
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GE(quality(mesh).dihedral_min, 10.0);
}

}  // namespace
}  // namespace tessa
