// The manual's "Domains From 3D Images, with a Custom Initialization": a
// labeled image of a big sphere and 50 small random spheres, each its own
// label (2..51), which a sampling by random rays misses. Tessa's image
// domain samples the boundary on the voxel centres themselves, so the
// default initialization already finds every sphere; the program checks
// that each of the 51 labels is meshed. Then the manual's custom
// initialization itself: the caller's own initial points
// (MeshOptions::initial_points), here a point on the surface of each sphere
// (its patch taken from the domain) and its centre as a volume vertex of
// its label, with which the domain's own sample is not needed; the
// second mesh (out_custom.mesh beside the first) meshes all 51 too.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "tessa/tessa.hpp"

namespace {

// 100^3 voxels of size 1: a sphere of radius 25 at the centre (label 1) and
// 50 spheres of radius 2 to 5 around it (labels 2..51), apart from each other.
struct Ball {
  tessa::Vec3 c;
  double r;
};

std::shared_ptr<tessa::Image> random_labeled_image(std::vector<Ball>& balls) {
  const std::size_t n = 100;
  auto image =
      std::make_shared<tessa::Image>(std::array<std::size_t, 3>{n, n, n}, tessa::ImageWordType::u8);
  balls = {{{49.5, 49.5, 49.5}, 25}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> position(6, n - 7), radius(2, 5);
  while (balls.size() < 51) {
    const Ball b{{position(rng), position(rng), position(rng)}, radius(rng)};
    bool apart = true;
    for (const Ball& o : balls) apart = apart && tessa::norm(o.c - b.c) > o.r + b.r + 2;
    if (apart) balls.push_back(b);
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t s = 0; s < balls.size(); ++s)
          if (tessa::norm(tessa::Vec3{double(i), double(j), double(k)} - balls[s].c) <= balls[s].r)
            image->set(i, j, k, static_cast<double>(s + 1));
  return image;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string output = argc > 1 ? argv[1] : "out.mesh";
  try {
    std::vector<Ball> balls;
    const auto domain = tessa::make_labeled_image_domain(random_labeled_image(balls));
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 3;
    criteria.facet.distance = 1;
    criteria.cell.radius_edge_ratio = 3;
    criteria.cell.size = 3;
    size_t meshed[2] = {0, 0};
    for (int custom = 0; custom < 2; ++custom) {
      tessa::MeshOptions options;
      if (custom) {
        for (size_t s = 0; s < balls.size(); ++s) {
          // Voxel size 1 and origin 0: index coordinates are world ones. A
          // point just inside the sphere's voxels, on its +x side.
          const tessa::Vec3 side = balls[s].c + tessa::Vec3{balls[s].r - 0.2, 0, 0};
          options.initial_points.push_back({side, 2, 0});
          options.initial_points.push_back({balls[s].c, 3, static_cast<int>(s + 1)});
        }
      }
      const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, options);
      std::string path = output;
      if (custom) path = path.substr(0, path.size() - 5) + "_custom.mesh";
      tessa::write_mesh(path, mesh);
      const std::set<int> labels(mesh.tetrahedron_subdomain.begin(),
                                 mesh.tetrahedron_subdomain.end());
      meshed[custom] = labels.size();
      std::printf("%s: %zu vertices, %zu tetrahedra, %zu of 51 spheres meshed, min dihedral %.2f\n",
                  path.c_str(), mesh.vertices.size(), mesh.tetrahedra.size(), labels.size(),
                  tessa::quality(mesh).dihedral_min);
    }
    return meshed[0] == 51 && meshed[1] == 51 ? 0 : 1;
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
