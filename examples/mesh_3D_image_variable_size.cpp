// The manual's "Different Sizing Field for Different Subdomains": the liver
// image with a cell size of 8 everywhere but in the kidney (label 127),
// where it is 3; facet angle 30, facet size 6, facet distance 2,
// radius-edge ratio 3. Prints the mean tetrahedron volume per label: the
// kidney's is much smaller.
#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string input = argc > 1 ? argv[1] : "data/images/liver.inr.gz";
  const std::string output = argc > 2 ? argv[2] : "out.mesh";
  try {
    auto image = std::make_shared<const tessa::Image>(tessa::read_image(input));
    const auto domain = tessa::make_labeled_image_domain(image);

    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 6;
    criteria.facet.distance = 2;
    criteria.cell.radius_edge_ratio = 3;
    // Sizing field: 8 for every subdomain, 3 for the kidney (label 127).
    criteria.cell.size = tessa::Sizing::per_index({{127, 3.0}}, 8.0);
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria);
    tessa::write_mesh(output, mesh);

    std::map<int, std::array<double, 2>> volume;  // label -> {sum, count}
    for (size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      const auto& c = mesh.tetrahedra[t];
      const tessa::Vec3 a = mesh.vertices[c[0]];
      const double v = tessa::dot(mesh.vertices[c[1]] - a,
                                  tessa::cross(mesh.vertices[c[2]] - a, mesh.vertices[c[3]] - a)) /
                       6;
      auto& s = volume[mesh.tetrahedron_subdomain[t]];
      s[0] += v < 0 ? -v : v;
      s[1] += 1;
    }
    std::printf("%s: %zu vertices, %zu tetrahedra, min dihedral %.2f\n", output.c_str(),
                mesh.vertices.size(), mesh.tetrahedra.size(), tessa::quality(mesh).dihedral_min);
    for (const auto& [label, s] : volume)
      std::printf("  label %d: %.0f tetrahedra, mean volume %.2f\n", label, s[1], s[0] / s[1]);
    if (!volume.count(127)) return 1;
    return 0;
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
