// The manual's "Construction of a Hybrid Domain": an implicit sphere and a
// polyhedral cube as two subdomains of one domain. The cube [-0.5, 0.9]^3 is
// built here as 12 triangles and comes first (subdomain 1); the sphere of
// radius 1 around the origin is subdomain 2 wherever the cube is not.
#include <cstdio>
#include <string>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "out.mesh";
  try {
    tessa::TriangleSurface cube;
    const double lo = -0.5, hi = 0.9;
    for (int i = 0; i < 8; ++i)
      cube.points.push_back({i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo});
    cube.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                      {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    cube.patch.assign(cube.triangles.size(), 1);
    tessa::PolyhedralInput in;
    in.surfaces.push_back({cube, "cube", {}, {}});
    std::vector<tessa::DomainPart> parts;
    parts.push_back({std::shared_ptr<const tessa::Domain>(tessa::make_polyhedral_domain(in)), 0});
    parts.push_back({std::shared_ptr<const tessa::Domain>(tessa::make_implicit_domain(
                         [](const tessa::Vec3& p) { return p.x * p.x + p.y * p.y + p.z * p.z - 1; },
                         {{0, 0, 0}, 2.0})),
                     1});
    const auto domain = tessa::make_hybrid_domain(parts);
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 0.08;
    criteria.facet.distance = 0.01;
    criteria.cell.radius_edge_ratio = 2;
    criteria.cell.size = 0.1;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria);
    tessa::write_mesh(out, mesh);
    size_t in_cube = 0;
    for (int s : mesh.tetrahedron_subdomain) in_cube += s == 1;
    std::printf("%s: %zu vertices, %zu tetrahedra (%zu in the cube)\n", out.c_str(),
                mesh.vertices.size(), mesh.tetrahedra.size(), in_cube);
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
