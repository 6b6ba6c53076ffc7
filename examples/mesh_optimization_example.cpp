// The manual's "Disabling Exudation and Tuning Perturbation": after the
// refinement only the perturber runs, with a sliver bound of 10 degrees (the
// dihedral angle it aims at) and a time limit of 15 s. Two ways to the same
// result: one make_mesh call with the exuder disabled and the perturber
// tuned, or make_mesh without optimization followed by perturb_mesh. Then,
// beyond the manual's example, the exuder on its own with its own bounds
// (the manual's advice: never before a perturber or a smoother).
//
// The manual meshes a segmented image (a liver); this example meshes the
// chair surface, (x^2+y^2+z^2 - a k^2)^2 - b ((z-k)^2 - 2x^2) ((z+k)^2 - 2y^2)
// with k = 5, a = 0.95, b = 0.8, scaled by 1/5.5 into the unit ball.
//
// Writes chair_perturb.mesh, chair_perturb_bis.mesh and
// chair_perturb_exude.mesh into the directory given as argv[1] (default: the
// current directory) and prints one line of quality per stage.
#include <cstdio>
#include <string>

#include "tessa/tessa.hpp"

namespace {

double sq(double v) {
  return v * v;
}

double chair(const tessa::Vec3& p) {
  constexpr double k = 5.0, a = 0.95, b = 0.8;
  const tessa::Vec3 q = 5.5 * p;
  return sq(tessa::squared_norm(q) - a * k * k) -
         b * (sq(q.z - k) - 2 * sq(q.x)) * (sq(q.z + k) - 2 * sq(q.y));
}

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
    auto domain = tessa::make_implicit_domain(chair, {{0, 0, 0}, 1.25});

    // Mesh criteria
    tessa::MeshCriteria criteria;
    criteria.facet.angle = 30;
    criteria.facet.size = 0.05;
    criteria.facet.distance = 0.01;
    criteria.cell.radius_edge_ratio = 2;
    criteria.cell.size = 0.05;

    // Mesh generation and optimization in one call: no exudation, and the
    // perturber aims at 10 degrees for at most 15 seconds.
    tessa::MeshOptions options;
    options.optimize.exude.enabled = false;
    options.optimize.perturb.sliver_bound = 10;
    options.optimize.perturb.time_limit = 15;
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, options);
    print_quality("make_mesh + perturb", mesh);

    // Mesh generation and optimization in several calls: first without any
    // optimization ...
    tessa::MeshOptions no_optimization;
    no_optimization.optimize = tessa::OptimizeOptions::none();
    tessa::Mesh mesh_bis = tessa::make_mesh(*domain, criteria, no_optimization);
    print_quality("make_mesh, no optimizer", mesh_bis);

    // ... then the perturber with the same bounds.
    tessa::PerturberOptions perturb;
    perturb.sliver_bound = 10;
    perturb.time_limit = 15;
    tessa::perturb_mesh(mesh_bis, *domain, perturb);
    print_quality("perturb_mesh", mesh_bis);

    // Output
    tessa::write_mesh(dir + "/chair_perturb.mesh", mesh);
    tessa::write_mesh(dir + "/chair_perturb_bis.mesh", mesh_bis);

    // Not in the manual's example: the exuder afterwards, on its own, for at
    // most 10 seconds on the tetrahedra under 15 degrees.
    tessa::ExuderOptions exude;
    exude.sliver_bound = 15;
    exude.time_limit = 10;
    tessa::exude_mesh(mesh_bis, *domain, exude);
    print_quality("exude_mesh", mesh_bis);
    tessa::write_mesh(dir + "/chair_perturb_exude.mesh", mesh_bis);
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
