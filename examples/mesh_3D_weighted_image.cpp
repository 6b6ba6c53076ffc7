// Label weights (CGAL 5.6's "weighted images"): the liver image meshed as in
// mesh_3D_image, but with each label's indicator blurred by a Gaussian of one
// voxel, so that the surfaces between tissues are smooth instead of showing
// the voxel stairs.
#include <cstdio>
#include <memory>
#include <string>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string input = argc > 1 ? argv[1] : "data/images/liver.inr.gz";
  const std::string output = argc > 2 ? argv[2] : "out.mesh";
  try {
    auto image = std::make_shared<const tessa::Image>(tessa::read_image(input));
    tessa::LabeledImageOptions options;
    options.label_weights = true;
    options.label_weights_sigma = 1.0;
    const auto domain = tessa::make_labeled_image_domain(image, options);

    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 6;
    criteria.facet.distance = 0.5;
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
