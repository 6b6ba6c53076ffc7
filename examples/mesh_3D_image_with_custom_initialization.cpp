// The manual's "Domains From 3D Images, with a Custom Initialization": a
// labeled image of a big sphere and 50 small random spheres, each its own
// label (2..51), which a sampling by random rays misses. Tessa's image
// domain samples the boundary on the voxel centres themselves, so the
// default initialization already finds every sphere; the program checks
// that each of the 51 labels is meshed.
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
std::shared_ptr<tessa::Image> random_labeled_image() {
  const std::size_t n = 100;
  auto image =
      std::make_shared<tessa::Image>(std::array<std::size_t, 3>{n, n, n}, tessa::ImageWordType::u8);
  struct Ball {
    tessa::Vec3 c;
    double r;
  };
  std::vector<Ball> balls{{{49.5, 49.5, 49.5}, 25}};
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
    const auto domain = tessa::make_labeled_image_domain(random_labeled_image());
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 3;
    criteria.facet.distance = 1;
    criteria.cell.radius_edge_ratio = 3;
    criteria.cell.size = 3;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria);
    tessa::write_mesh(output, mesh);
    const std::set<int> labels(mesh.tetrahedron_subdomain.begin(),
                               mesh.tetrahedron_subdomain.end());
    std::printf("%s: %zu vertices, %zu tetrahedra, %zu of 51 spheres meshed, min dihedral %.2f\n",
                output.c_str(), mesh.vertices.size(), mesh.tetrahedra.size(), labels.size(),
                tessa::quality(mesh).dihedral_min);
    return labels.size() == 51 ? 0 : 1;
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
