// The manual's "3D Domains Bounded by Isosurfaces in 3D Gray-Level Images":
// skull_2.9.inr (Debian's libcgal-demo data), inside where the trilinear
// interpolation of the gray values is above 2.9, 0 beyond the image; facet
// angle 30, facet size 6, facet distance 2, radius-edge ratio 3, cell size 8.
#include <cstdio>
#include <memory>
#include <string>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string input = argc > 1 ? argv[1] : "data/images/skull_2.9.inr";
  const std::string output = argc > 2 ? argv[2] : "out.mesh";
  try {
    auto image = std::make_shared<const tessa::Image>(tessa::read_image(input));
    tessa::GrayImageOptions gray;
    gray.iso_value = 2.9;
    gray.value_outside = 0;
    const auto domain = tessa::make_gray_image_domain(image, gray);

    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 6;
    criteria.facet.distance = 2;
    criteria.cell.radius_edge_ratio = 3;
    criteria.cell.size = 8;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria);
    tessa::write_mesh(output, mesh);
    std::printf("%s: %zu vertices, %zu tetrahedra, min dihedral %.2f\n", output.c_str(),
                mesh.vertices.size(), mesh.tetrahedra.size(), tessa::quality(mesh).dihedral_min);
    return mesh.tetrahedra.empty() ? 1 : 0;
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
