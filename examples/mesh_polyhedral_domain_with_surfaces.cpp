// The manual's "Remeshing a Polyhedral Domain with Surfaces": a bounding
// polyhedron (horizons-domain.off, a box) with open surfaces inside it
// (horizons.off), meshed as internal patches: facet angle 25, facet size
// 0.05, facet distance 0.005, radius-edge ratio 3, cell size 0.05. The
// manual also detects sharp features (edge size 0.025); their protection is
// the features issue's, so this runs without it.
#include <cstdio>
#include <string>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string surfaces = argc > 1 ? argv[1] : "data/meshes/horizons.off";
  const std::string bounding = argc > 2 ? argv[2] : "data/meshes/horizons-domain.off";
  const std::string out = argc > 3 ? argv[3] : "out.mesh";
  try {
    tessa::PolyhedralInput in;
    in.surfaces.push_back({tessa::read_surface(surfaces), surfaces, {}, {}});
    in.bounding.push_back({tessa::read_surface(bounding), bounding, {}, {}});
    const auto domain = tessa::make_polyhedral_domain(in);
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 25;
    criteria.facet.size = 0.05;
    criteria.facet.distance = 0.005;
    criteria.cell.radius_edge_ratio = 3;
    criteria.cell.size = 0.05;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria);
    tessa::write_mesh(out, mesh);
    size_t internal = 0;
    for (const auto& s : mesh.triangle_sides) internal += s[0] == s[1];
    std::printf("%s: %zu vertices, %zu tetrahedra, %zu triangles on the inner surfaces\n",
                out.c_str(), mesh.vertices.size(), mesh.tetrahedra.size(), internal);
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
