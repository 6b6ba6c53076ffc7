// The `tessa` command: `tessa mesh` meshes a built-in shape or implicit
// functions given as expressions and writes the mesh; `tessa demo` runs the
// triangulation demo. Errors print one line and exit non-zero.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "domain/expression.hpp"
#include "domain/shapes.hpp"
#include "geometry/predicates.hpp"
#include "tessa/tessa.hpp"
#include "triangulation/triangulation.hpp"

namespace {

int demo(size_t n, uint64_t seed) {
  using tessa::triangulation::Triangulation;
  std::mt19937_64 rng(seed);
  std::vector<tessa::Vec3> pts(n);
  const double scale = 1.0 / double(std::mt19937_64::max());
  for (auto& p : pts) p = {double(rng()) * scale, double(rng()) * scale, double(rng()) * scale};
  Triangulation tri;
  const auto t0 = std::chrono::steady_clock::now();
  tri.insert_bulk(pts);
  const auto t1 = std::chrono::steady_clock::now();
  const auto report = tri.validate();
  const auto t2 = std::chrono::steady_clock::now();
  const double secs = std::chrono::duration<double>(t1 - t0).count();
  const auto& st = tessa::geometry::predicate_stats();
  std::printf("points %zu  vertices %zu  finite tetrahedra %zu\n", n, tri.number_of_vertices(),
              tri.number_of_finite_tets());
  std::printf("insertion %.3f s (%.0f points/s)  validation %.3f s: %s\n", secs, double(n) / secs,
              std::chrono::duration<double>(t2 - t1).count(),
              report.ok ? "valid" : report.message.c_str());
  std::printf("insphere: %llu filtered, %llu exact; orient3d: %llu filtered, %llu exact\n",
              (unsigned long long)st.insphere_filter, (unsigned long long)st.insphere_exact,
              (unsigned long long)st.orient3d_filter, (unsigned long long)st.orient3d_exact);
  return report.ok ? 0 : 1;
}

struct MeshArgs {
  std::string shape;
  std::vector<std::string> functions, sign_vectors;
  double radius = 0, relative_error = 1e-3;
  std::vector<double> center;
  double facet_angle = 30, facet_size = 0, facet_distance = 0, facet_min_size = 0;
  std::string facet_topology = "surface";
  double cell_radius_edge_ratio = 2, cell_size = 0, cell_min_size = 0, edge_size = 0;
  std::string manifold = "none";
  bool no_perturb = false, no_exude = false, perturb = false, exude = false, odt = false,
       lloyd = false;
  uint64_t seed = 1;
  size_t max_vertices = 0;
  double time_limit = 0;
  std::string output = "out.mesh";
  bool stats = false, list_shapes = false, validate = false;
};

int run_mesh(const MeshArgs& a) {
  using namespace tessa;
  if (a.list_shapes) {
    for (const auto& s : domain::builtin_shapes())
      std::printf("%-14s %s\n", s.name.c_str(), s.description.c_str());
    return 0;
  }
  // The domain: a built-in shape, or expressions (several: sign vectors).
  std::vector<ImplicitFunction> fs;
  std::vector<std::string> signs = a.sign_vectors;
  BoundingSphere sphere{{0, 0, 0}, 2.0};
  if (!a.functions.empty()) {
    if (!a.shape.empty()) throw InputError("give either --shape or --function, not both");
    for (const auto& e : a.functions) fs.push_back(domain::parse_expression(e));
  } else {
    const std::string name = a.shape.empty() ? "sphere" : a.shape;
    const domain::Shape* s = domain::find_shape(name);
    if (!s) throw InputError("unknown shape '" + name + "' (see tessa mesh --list-shapes)");
    fs = s->functions;
    sphere = s->sphere;
    if (signs.empty()) signs = s->sign_vectors;
  }
  if (a.radius > 0) sphere.radius = a.radius;
  if (!a.center.empty()) {
    if (a.center.size() != 3) throw InputError("--center takes three numbers: x y z");
    sphere.center = {a.center[0], a.center[1], a.center[2]};
  }
  std::unique_ptr<Domain> dom = fs.size() == 1 && signs.empty()
                                    ? make_implicit_domain(fs[0], sphere, a.relative_error)
                                    : make_multi_domain(fs, sphere, signs, a.relative_error);

  MeshCriteria c;
  // No size at all would give a mesh as coarse as the initial points: default
  // to sizes relative to the bounding sphere.
  const bool sized = a.facet_size != 0 || a.cell_size != 0 || a.facet_distance != 0;
  const double facet_size = sized ? a.facet_size : sphere.radius / 20;
  const double cell_size = sized ? a.cell_size : sphere.radius / 20;
  const double facet_distance = sized ? a.facet_distance : sphere.radius / 200;
  c.facet.angle = a.facet_angle;
  if (facet_size != 0) c.facet.size = facet_size;
  if (facet_distance != 0) c.facet.distance = facet_distance;
  c.facet.min_size = a.facet_min_size;
  if (a.facet_topology == "same-patch")
    c.facet.topology = FacetTopology::vertices_on_same_surface_patch;
  else if (a.facet_topology != "surface")
    throw InputError("--facet-topology must be 'surface' or 'same-patch', not '" +
                     a.facet_topology + "'");
  c.cell.radius_edge_ratio = a.cell_radius_edge_ratio;
  if (cell_size != 0) c.cell.size = cell_size;
  c.cell.min_size = a.cell_min_size;
  if (a.edge_size != 0) c.edge.size = a.edge_size;
  for (const auto& w : check_criteria(c)) std::fprintf(stderr, "tessa: warning: %s\n", w.c_str());

  MeshOptions o;
  o.seed = a.seed;
  o.max_vertices = a.max_vertices;
  o.time_limit = a.time_limit;
  o.validate = a.validate;
  if (a.manifold == "manifold")
    o.manifold = Manifold::manifold;
  else if (a.manifold == "with-boundary")
    o.manifold = Manifold::manifold_with_boundary;
  else if (a.manifold != "none")
    throw InputError("--manifold must be 'none', 'manifold' or 'with-boundary', not '" +
                     a.manifold + "'");
  o.optimize.perturb.enabled = !a.no_perturb;
  o.optimize.exude.enabled = !a.no_exude;
  o.optimize.odt.enabled = a.odt;
  o.optimize.lloyd.enabled = a.lloyd;
  const bool tty = isatty(STDERR_FILENO);
  if (tty)
    o.progress = [](const char* stage, size_t vertices, double) {
      std::fprintf(stderr, "\r%s: %zu vertices", stage, vertices);
      return true;
    };

  Mesh mesh = make_mesh(*dom, c, o);
  if (tty) std::fprintf(stderr, "\r\033[K");
  write_mesh(a.output, mesh);
  if (mesh.stop_reason != StopReason::done)
    std::fprintf(stderr, "tessa: stopped early: %s (the mesh does not meet every criterion)\n",
                 to_string(mesh.stop_reason));
  if (a.perturb || a.exude || a.odt || a.lloyd)
    std::fprintf(stderr,
                 "tessa: note: the optimizers are not built yet; the mesh is unoptimized\n");
  if (a.stats) {
    std::printf("%s\n", stats_json(mesh).c_str());
  } else {
    const QualityReport q = quality(mesh);
    std::printf("wrote %s: %zu vertices, %zu tetrahedra, %zu surface triangles\n", a.output.c_str(),
                q.vertices, q.tetrahedra, q.surface_triangles);
    std::printf("dihedral angles %.2f .. %.2f degrees, radius-edge ratio max %.3f mean %.3f\n",
                q.dihedral_min, q.dihedral_max, q.radius_edge_max, q.radius_edge_mean);
    std::printf("refinement %.3f s, total %.3f s (%s)\n", mesh.times.refine, mesh.times.total,
                to_string(mesh.stop_reason));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tessa: isotropic tetrahedral meshes by Delaunay refinement"};
  app.set_version_flag("--version", std::string("tessa ") + TESSA_VERSION);
  app.require_subcommand(1);

  MeshArgs a;
  CLI::App* mesh = app.add_subcommand("mesh", "mesh a built-in shape or implicit functions");
  mesh->footer(
      "Examples:\n"
      "  tessa mesh --shape sphere --facet-size 0.05 --cell-size 0.05 -o sphere.mesh\n"
      "  tessa mesh --function \"x^2+y^2+z^2-1\" --facet-distance 0.01 -o ball.vtu --stats\n"
      "  tessa mesh --function \"(sqrt(x^2+y^2)-1)^2+z^2-0.1\" --function \"x^2+y^2+z^2-1.2\" \\\n"
      "             --sign-vector -+ --sign-vector +- --sign-vector -- -o pair.msh\n"
      "Without any size, distance or cell size, facet and cell sizes default to the bounding\n"
      "radius / 20 and the facet distance to radius / 200.\n"
      "The domain is where the function is negative; with several functions a sign vector\n"
      "('-' where function i is negative) names each subdomain. The output format follows\n"
      "the extension: .mesh (medit), .vtu, .msh (Gmsh 4.1), .off (boundary surface).");
  mesh->add_option("--shape", a.shape, "built-in shape (see --list-shapes); default sphere");
  mesh->add_flag("--list-shapes", a.list_shapes, "list the built-in shapes and exit");
  mesh->add_option("--function", a.functions,
                   "implicit function of x, y, z (muParser syntax), negative inside; repeatable");
  mesh->add_option("--sign-vector", a.sign_vectors,
                   "with several functions: a subdomain's sign vector, e.g. +-; repeatable");
  mesh->add_option("--bounding-radius", a.radius, "radius of the bounding sphere (default 2)");
  mesh->add_option("--center", a.center, "centre of the bounding sphere: x y z")->expected(3);
  mesh->add_option("--relative-error", a.relative_error,
                   "surface intersection accuracy, relative to the bounding radius");
  mesh->add_option("--facet-angle", a.facet_angle,
                   "lower bound on surface triangle angles, "
                   "degrees (0: off)")
      ->capture_default_str();
  mesh->add_option("--facet-size", a.facet_size, "upper bound on surface Delaunay ball radii");
  mesh->add_option("--facet-distance", a.facet_distance,
                   "upper bound on the distance from triangles to the surface");
  mesh->add_option("--facet-topology", a.facet_topology,
                   "surface | same-patch: where surface triangle vertices must lie")
      ->capture_default_str();
  mesh->add_option("--facet-min-size", a.facet_min_size, "never refine smaller facets");
  mesh->add_option("--cell-radius-edge-ratio", a.cell_radius_edge_ratio,
                   "upper bound on circumradius / shortest edge (0: off)")
      ->capture_default_str();
  mesh->add_option("--cell-size", a.cell_size, "upper bound on tetrahedron circumradii");
  mesh->add_option("--cell-min-size", a.cell_min_size, "never refine smaller cells");
  mesh->add_option("--edge-size", a.edge_size, "protecting-ball spacing on sharp features");
  mesh->add_option("--manifold", a.manifold, "none | manifold | with-boundary")
      ->capture_default_str();
  mesh->add_flag("--perturb", a.perturb, "run the sliver perturber (default on)");
  mesh->add_flag("--no-perturb", a.no_perturb, "do not run the sliver perturber");
  mesh->add_flag("--exude", a.exude, "run the sliver exuder (default on)");
  mesh->add_flag("--no-exude", a.no_exude, "do not run the sliver exuder");
  mesh->add_flag("--odt", a.odt, "run the ODT smoother");
  mesh->add_flag("--lloyd", a.lloyd, "run the Lloyd smoother");
  mesh->add_option("--seed", a.seed, "random seed (same seed, same mesh)")->capture_default_str();
  mesh->add_option("--max-vertices", a.max_vertices, "stop refining at this many vertices");
  mesh->add_option("--time-limit", a.time_limit, "stop refining after this many seconds");
  mesh->add_option("-o,--output", a.output, "output file; format from the extension")
      ->capture_default_str();
  mesh->add_flag("--stats", a.stats, "print a JSON quality report on stdout");
  mesh->add_flag("--validate", a.validate, "debug: check the triangulation after refinement");

  size_t demo_points = 100000;
  uint64_t demo_seed = 1;
  CLI::App* demo_cmd = app.add_subcommand(
      "demo", "triangulate random points in the unit cube; print counts, timing and validity");
  demo_cmd->add_option("--points", demo_points, "number of points")->capture_default_str();
  demo_cmd->add_option("--seed", demo_seed, "random seed")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*demo_cmd) return demo(demo_points, demo_seed);
    return run_mesh(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessa: %s\n", e.what());
    return 1;
  }
}
