// The manual's "Domains From Segmented 3D Images": the labeled liver image
// (liver.inr.gz, Debian's libcgal-demo data) meshed with facet angle 30,
// facet size 6, facet distance 4, radius-edge ratio 3 and cell size 8. Every
// tetrahedron carries the image label of its tissue.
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
    criteria.facet.distance = 4;
    criteria.cell.radius_edge_ratio = 3;
    criteria.cell.size = 8;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria);
    tessa::write_mesh(output, mesh);

    std::map<int, size_t> per_label;
    for (int s : mesh.tetrahedron_subdomain) ++per_label[s];
    std::printf("%s: %zu vertices, %zu tetrahedra, min dihedral %.2f\n", output.c_str(),
                mesh.vertices.size(), mesh.tetrahedra.size(), tessa::quality(mesh).dihedral_min);
    for (const auto& [label, count] : per_label)
      std::printf("  label %d: %zu tetrahedra\n", label, count);
    return per_label.empty() ? 1 : 0;
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
