// The manual's "Polyhedral Complex": six conforming patches, each with the
// pair of subdomains on its two sides, bound three subdomains; facet angle
// 25, facet size 8, facet distance 0.2, radius-edge ratio 3, cell size 10.
// The manual detects and protects the curves where patches meet (the
// features issue); without them the mesh is finer near those curves.
#include <cstdio>
#include <string>
#include <utility>

#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "data/meshes";
  const std::string out = argc > 2 ? argv[2] : "out.mesh";
  const char* const files[] = {"patch-01.off", "patch-13.off", "patch-20.off",
                               "patch-21.off", "patch-23.off", "patch-30.off"};
  const std::pair<int, int> sides[] = {{0, 1}, {1, 3}, {2, 0}, {2, 1}, {2, 3}, {3, 0}};
  try {
    tessa::PolyhedralInput in;
    in.complex = true;
    for (int i = 0; i < 6; ++i) {
      const std::string path = dir + "/" + files[i];
      in.surfaces.push_back({tessa::read_surface(path), path, sides[i], {}});
    }
    const auto domain = tessa::make_polyhedral_domain(in);
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 25;
    criteria.facet.size = 8;
    criteria.facet.distance = 0.2;
    criteria.cell.radius_edge_ratio = 3;
    criteria.cell.size = 10;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria);
    tessa::write_mesh(out, mesh);
    std::printf("%s: %zu vertices, %zu tetrahedra\n", out.c_str(), mesh.vertices.size(),
                mesh.tetrahedra.size());
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
