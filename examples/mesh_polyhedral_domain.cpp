// The manual's "3D Polyhedral Domains": the elephant's closed surface meshed
// with facet angle 25, facet size 0.15, facet distance 0.008 and radius-edge
// ratio 3 (no cell size), without optimization (out_1.mesh); then refined with
// a cell size of 0.03 and a manifold surface (out_2.mesh).
#include <cstdio>
#include <string>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string input = argc > 1 ? argv[1] : "data/meshes/elephant.off";
  const std::string dir = argc > 2 ? argv[2] : ".";
  try {
    tessa::PolyhedralInput in;
    in.surfaces.push_back({tessa::read_surface(input), input, {}, {}});
    const auto domain = tessa::make_polyhedral_domain(in);

    tessa::MeshCriteria criteria;
    criteria.facet.angle = 25;
    criteria.facet.size = 0.15;
    criteria.facet.distance = 0.008;
    criteria.cell.radius_edge_ratio = 3;
    tessa::MeshOptions options;
    options.optimize = tessa::OptimizeOptions::none();  // no_perturb(), no_exude()
    tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, options);
    tessa::write_mesh(dir + "/out_1.mesh", mesh);
    std::printf("out_1.mesh: %zu vertices, %zu tetrahedra\n", mesh.vertices.size(),
                mesh.tetrahedra.size());

    // Set the tetrahedron size (keep the radius-edge ratio), no facet
    // criterion but the angle, and make the surface manifold.
    tessa::MeshCriteria refined;
    refined.facet.angle = 25;
    refined.cell.radius_edge_ratio = 3;
    refined.cell.size = 0.03;
    tessa::MeshOptions manifold = options;
    manifold.manifold = tessa::Manifold::manifold;
    tessa::refine_mesh(mesh, *domain, refined, manifold);
    tessa::write_mesh(dir + "/out_2.mesh", mesh);
    std::printf("out_2.mesh: %zu vertices, %zu tetrahedra\n", mesh.vertices.size(),
                mesh.tetrahedra.size());
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
