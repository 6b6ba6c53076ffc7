// The manual's "Using Lloyd Global Optimization": the Lloyd smoother on the
// mesh, followed by the exuder with a time limit of 10 s and a sliver bound
// of 10 degrees; no perturber. Two ways to the same result: one make_mesh
// call with these optimizers, or make_mesh without optimization followed by
// lloyd_optimize_mesh and exude_mesh.
//
// The manual meshes a segmented image (a liver) and gives Lloyd a time limit
// of 30 s; this example meshes the unit sphere as an implicit domain and
// stops Lloyd after 10 iterations instead, so that it runs in a moment (it is
// also a test).
//
// Writes sphere_lloyd.mesh and sphere_lloyd_bis.mesh into the directory given
// as argv[1] (default: the current directory) and prints one line of quality
// per stage.
#include <cstdio>
#include <string>

#include "tessa/tessa.hpp"

namespace {

void print_quality(const char* stage, const tessa::Mesh& mesh) {
  const tessa::QualityReport q = tessa::quality(mesh);
  std::printf(
      "%-24s %6zu vertices %7zu tetrahedra  dihedral min %6.2f max %6.2f  below 10: %5.2f%%\n",
      stage, q.vertices, q.tetrahedra, q.dihedral_min, q.dihedral_max,
      100 * q.share_dihedral_below_10);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  try {
    // Domain
    auto domain = tessa::make_implicit_domain(
        [](const tessa::Vec3& p) { return p.x * p.x + p.y * p.y + p.z * p.z - 1.0; },
        {{0, 0, 0}, 2.0});

    // Mesh criteria
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 0.15;
    criteria.facet.distance = 0.025;
    criteria.cell.radius_edge_ratio = 2;
    criteria.cell.size = 0.15;

    // The optimizers' parameters (the manual: lloyd(time_limit=30) and
    // exude(time_limit=10, sliver_bound=10)).
    tessa::SmootherOptions lloyd;
    lloyd.enabled = true;
    lloyd.max_iteration_number = 10;  // the manual: time_limit = 30
    tessa::ExuderOptions exude;
    exude.time_limit = 10;
    exude.sliver_bound = 10;

    // Mesh generation and optimization in one call: Lloyd, no perturber,
    // the exuder.
    tessa::MeshOptions options;
    options.optimize.lloyd = lloyd;
    options.optimize.perturb.enabled = false;
    options.optimize.exude = exude;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, options);
    print_quality("make_mesh + lloyd, exude", mesh);

    // Mesh generation and optimization in several calls.
    tessa::MeshOptions no_optimization;
    no_optimization.optimize = tessa::OptimizeOptions::none();
    tessa::Mesh mesh_bis = tessa::make_mesh(*domain, criteria, no_optimization);
    print_quality("make_mesh, no optimizer", mesh_bis);
    tessa::lloyd_optimize_mesh(mesh_bis, *domain, lloyd);
    print_quality("lloyd_optimize_mesh", mesh_bis);
    tessa::exude_mesh(mesh_bis, *domain, exude);
    print_quality("exude_mesh", mesh_bis);

    // Output
    tessa::write_mesh(dir + "/sphere_lloyd.mesh", mesh);
    tessa::write_mesh(dir + "/sphere_lloyd_bis.mesh", mesh_bis);
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
