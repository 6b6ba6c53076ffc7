// The manual's "Remeshing a Polyhedral Surface": one surface and no bounding
// polyhedron, so the volume is empty and only the surface is meshed (facet
// angle 25, facet size 0.1, facet distance 0.001), written as OFF. The
// manual detects features (edge size 0.025, borders included); their
// protection is the features issue's, so this runs without it.
#include <cstdio>
#include <string>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string input = argc > 1 ? argv[1] : "data/meshes/lion-head.off";
  const std::string out = argc > 2 ? argv[2] : "out.off";
  try {
    tessa::PolyhedralInput in;
    in.surfaces.push_back({tessa::read_surface(input), input, {}, {}});
    in.surface_only = true;  // an open surface is what is meshed
    const auto domain = tessa::make_polyhedral_domain(in);
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 25;
    criteria.facet.size = 0.1;
    criteria.facet.distance = 0.001;
    tessa::MeshOptions options;
    options.surface_only = true;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, options);
    tessa::write_mesh(out, mesh);
    std::printf("%s: %zu vertices, %zu triangles\n", out.c_str(), mesh.vertices.size(),
                mesh.triangles.size());
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
