// The `tessa` command: `tessa mesh` meshes a built-in shape or implicit
// functions given as expressions and writes the mesh; `tessa optimize` runs
// the optimizers on a .mesh file.
// Errors print one line and exit non-zero.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tessa/shapes.hpp"
#include "tessa/tessa.hpp"

namespace {

// The domain, as `tessa mesh` and `tessa optimize` take it: a built-in shape
// or expressions (several: sign vectors), in a bounding sphere.
struct DomainArgs {
  std::string shape;
  std::vector<std::string> functions, sign_vectors;
  double radius = 0, relative_error = 1e-3;
  std::vector<double> center;
};

void add_domain_options(CLI::App& cmd, DomainArgs& a) {
  const char* group = "Domain";
  cmd.add_option("--shape", a.shape,
                 "built-in shape (see tessa mesh --list-shapes); default sphere")
      ->group(group);
  cmd.add_option("--function", a.functions,
                 "implicit function of x, y, z (muParser syntax), negative inside; repeatable")
      ->group(group);
  cmd.add_option("--sign-vector", a.sign_vectors,
                 "with several functions: a subdomain's sign vector, e.g. +-; repeatable")
      ->group(group);
  cmd.add_option("--bounding-radius", a.radius, "radius of the bounding sphere (default 2)")
      ->group(group);
  cmd.add_option("--center", a.center, "centre of the bounding sphere: x y z")
      ->expected(3)
      ->group(group);
  cmd.add_option("--relative-error", a.relative_error,
                 "surface intersection accuracy, relative to the bounding radius")
      ->capture_default_str()
      ->group(group);
}

struct BuiltDomain {
  std::unique_ptr<tessa::Domain> domain;
  tessa::BoundingSphere sphere;
};

BuiltDomain build_domain(const DomainArgs& a) {
  using namespace tessa;
  std::vector<ImplicitFunction> fs;
  std::vector<std::string> signs = a.sign_vectors;
  BoundingSphere sphere{{0, 0, 0}, 2.0};
  if (!a.functions.empty()) {
    if (!a.shape.empty()) throw InputError("give either --shape or --function, not both");
    for (const auto& e : a.functions) fs.push_back(parse_expression(e));
  } else {
    const std::string name = a.shape.empty() ? "sphere" : a.shape;
    const Shape* s = find_shape(name);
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
  BuiltDomain d;
  d.domain = fs.size() == 1 && signs.empty()
                 ? make_implicit_domain(fs[0], sphere, a.relative_error)
                 : make_multi_domain(fs, sphere, signs, a.relative_error);
  d.sphere = sphere;
  return d;
}

// The optimizers' switches and parameters. The parameters are bound to the
// fields of `options` (so their defaults are the library's); which
// optimizers run is decided from the switches by optimize_options().
struct OptimizerArgs {
  tessa::OptimizeOptions options;
  bool odt = false, lloyd = false, perturb = false, no_perturb = false, exude = false,
       no_exude = false, no_pre_exude = false, none = false;
  struct Param {
    CLI::Option* option;
    const char* optimizer;  // "odt", "lloyd", "perturb", "exude"
  };
  std::vector<Param> params;
};

constexpr const char* kOptimizerGroup =
    "Optimizers (run in this order: ODT, Lloyd, pre-exude, perturb, exude)";

void add_smoother_options(CLI::App& cmd, OptimizerArgs& a, const char* name, const char* title,
                          bool& on, tessa::SmootherOptions& o) {
  const std::string n = name, t = title;
  auto param = [&](const std::string& flag, auto& value, const std::string& help) {
    a.params.push_back(
        {cmd.add_option(flag, value, help)->capture_default_str()->group(kOptimizerGroup), name});
  };
  cmd.add_flag("--" + n, on, "run the " + t + " smoother (default off)")->group(kOptimizerGroup);
  param("--" + n + "-time-limit", o.time_limit,
        "stop " + t + " after this many seconds (0: no limit)");
  param("--" + n + "-max-iterations", o.max_iteration_number,
        "stop " + t +
            " after this many iterations (0: no limit; without a time limit either, "
            "at most 1000)");
  param("--" + n + "-convergence", o.convergence,
        "in (0, 1): " + t +
            " has converged when every move is below this fraction of the vertex's shortest "
            "edge");
  param("--" + n + "-freeze-bound", o.freeze_bound,
        "in [0, 1): " + t +
            " freezes a vertex whose move is below this fraction of its shortest edge");
}

void add_sliver_options(CLI::App& cmd, OptimizerArgs& a, const char* name, const char* title,
                        bool& on, bool& off, double& time_limit, double& sliver_bound,
                        const std::string& bound_help) {
  const std::string n = name, t = title;
  auto param = [&](const std::string& flag, double& value, const std::string& help) {
    a.params.push_back(
        {cmd.add_option(flag, value, help)->capture_default_str()->group(kOptimizerGroup), name});
  };
  cmd.add_flag("--" + n, on, "run the " + t + " (default on)")->group(kOptimizerGroup);
  cmd.add_flag("--no-" + n, off, "do not run the " + t)->group(kOptimizerGroup);
  param("--" + n + "-time-limit", time_limit,
        "stop the " + t + " after this many seconds (0: no limit)");
  param("--" + n + "-sliver-bound", sliver_bound, bound_help);
}

void add_optimizer_options(CLI::App& cmd, OptimizerArgs& a) {
  add_smoother_options(cmd, a, "odt", "ODT", a.odt, a.options.odt);
  add_smoother_options(cmd, a, "lloyd", "Lloyd", a.lloyd, a.options.lloyd);
  add_sliver_options(cmd, a, "perturb", "sliver perturber", a.perturb, a.no_perturb,
                     a.options.perturb.time_limit, a.options.perturb.sliver_bound,
                     "degrees in [0, 90): the perturber raises the smallest dihedral angle "
                     "above this (0: as high as it goes)");
  add_sliver_options(cmd, a, "exude", "sliver exuder", a.exude, a.no_exude,
                     a.options.exude.time_limit, a.options.exude.sliver_bound,
                     "degrees in [0, 90): the exuder removes the tetrahedra whose smallest "
                     "dihedral angle is below this (0: 30)");
  cmd.add_flag("--no-pre-exude", a.no_pre_exude,
               "do not exude before perturbing too (the default when both run: the "
               "exuder's time limit is shared, its bound the perturber's)")
      ->group(kOptimizerGroup);
  cmd.add_flag("--no-optimize", a.none, "run no optimizer at all")->group(kOptimizerGroup);
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

void check_seconds(const std::string& option, double s) {
  if (!(s >= 0) || !std::isfinite(s))
    throw tessa::InputError(option + " must be a number of seconds >= 0, not " + number_text(s));
}

void check_sliver_bound(const std::string& option, double degrees) {
  if (!(degrees >= 0 && degrees < 90))
    throw tessa::InputError(option + " must be in [0, 90) degrees, not " + number_text(degrees));
}

void check_smoother(const std::string& name, const tessa::SmootherOptions& o) {
  check_seconds("--" + name + "-time-limit", o.time_limit);
  if (o.max_iteration_number < 0) {
    throw tessa::InputError("--" + name + "-max-iterations must be >= 0, not " +
                            std::to_string(o.max_iteration_number));
  }
  if (!(o.convergence > 0 && o.convergence < 1)) {
    throw tessa::InputError("--" + name + "-convergence must be in (0, 1), not " +
                            number_text(o.convergence));
  }
  if (!(o.freeze_bound >= 0 && o.freeze_bound < 1)) {
    throw tessa::InputError("--" + name + "-freeze-bound must be in [0, 1), not " +
                            number_text(o.freeze_bound));
  }
}

// The options the switches ask for; InputError for contradictory switches, a
// parameter of an optimizer that does not run, or a value out of range.
tessa::OptimizeOptions optimize_options(const OptimizerArgs& a) {
  using tessa::InputError;
  if (a.perturb && a.no_perturb) throw InputError("give --perturb or --no-perturb, not both");
  if (a.exude && a.no_exude) throw InputError("give --exude or --no-exude, not both");
  if (a.none) {
    for (const auto& [on, flag] :
         {std::pair{a.odt, "--odt"}, std::pair{a.lloyd, "--lloyd"},
          std::pair{a.perturb, "--perturb"}, std::pair{a.exude, "--exude"}})
      if (on) throw InputError(std::string("--no-optimize runs no optimizer: drop ") + flag);
  }
  tessa::OptimizeOptions o = a.options;
  o.odt.enabled = a.odt;
  o.lloyd.enabled = a.lloyd;
  o.perturb.enabled = !a.none && !a.no_perturb;
  o.exude.enabled = !a.none && !a.no_exude;
  o.exude.pre_exude = !a.no_pre_exude;
  if (a.no_pre_exude && !(o.perturb.enabled && o.exude.enabled))
    throw InputError(
        "--no-pre-exude has no effect: the first exudation runs only with both "
        "the perturber and the exuder");
  for (const OptimizerArgs::Param& p : a.params) {
    if (p.option->count() == 0) continue;
    const std::string opt = p.option->get_name();
    const std::string name = p.optimizer;
    const bool enabled = name == "odt"       ? o.odt.enabled
                         : name == "lloyd"   ? o.lloyd.enabled
                         : name == "perturb" ? o.perturb.enabled
                                             : o.exude.enabled;
    if (enabled) continue;
    if (name == "odt" || name == "lloyd") throw InputError(opt + " needs --" + name);
    throw InputError(opt + " has no effect: " + (a.none ? "--no-optimize" : "--no-" + name) +
                     " turns the " + (name == "perturb" ? "perturber" : "exuder") + " off");
  }
  check_smoother("odt", o.odt);
  check_smoother("lloyd", o.lloyd);
  check_seconds("--perturb-time-limit", o.perturb.time_limit);
  check_sliver_bound("--perturb-sliver-bound", o.perturb.sliver_bound);
  check_seconds("--exude-time-limit", o.exude.time_limit);
  check_sliver_bound("--exude-sliver-bound", o.exude.sliver_bound);
  return o;
}

// One line on stderr per optimizer that ran.
void print_optimizer_reports(const tessa::Mesh& mesh) {
  for (const tessa::OptimizerReport& r : mesh.optimization) {
    const bool smoother = r.name == "odt" || r.name == "lloyd";
    const std::string iterations = smoother ? std::to_string(r.iterations) + " iterations, " : "";
    std::fprintf(stderr,
                 "tessa: %s: stopped: %s (%.2f s, %s%zu moves, min dihedral %.1f -> %.1f deg)\n",
                 r.name.c_str(), to_string(r.stop), r.seconds, iterations.c_str(), r.moves,
                 r.min_dihedral_before, r.min_dihedral_after);
  }
}

// The report on stdout: the JSON object, or a few lines on the mesh written
// (with the refinement time when the command refined).
void print_summary(const tessa::Mesh& mesh, const std::string& output, bool stats, bool refined) {
  using namespace tessa;
  if (stats) {
    std::printf("%s\n", stats_json(mesh).c_str());
    return;
  }
  const QualityReport q = quality(mesh);
  std::printf("wrote %s: %zu vertices, %zu tetrahedra, %zu surface triangles\n", output.c_str(),
              q.vertices, q.tetrahedra, q.surface_triangles);
  std::printf("dihedral angles %.2f .. %.2f degrees, radius-edge ratio max %.3f mean %.3f\n",
              q.dihedral_min, q.dihedral_max, q.radius_edge_max, q.radius_edge_mean);
  if (refined) {
    std::printf("refinement %.3f s, optimization %.3f s, total %.3f s (%s)\n", mesh.times.refine,
                mesh.times.optimize, mesh.times.total, to_string(mesh.stop_reason));
  } else {
    std::printf("optimization %.3f s, total %.3f s\n", mesh.times.optimize, mesh.times.total);
  }
}

struct MeshArgs {
  DomainArgs domain;
  OptimizerArgs optimizers;
  double facet_angle = 30, facet_size = 0, facet_distance = 0, facet_min_size = 0;
  std::string facet_topology = "surface";
  double cell_radius_edge_ratio = 2, cell_size = 0, cell_min_size = 0, edge_size = 0;
  std::string manifold = "none";
  uint64_t seed = 1;
  size_t max_vertices = 0;
  double time_limit = 0;
  std::string output = "out.mesh";
  bool stats = false, list_shapes = false, validate = false;
};

int run_mesh(const MeshArgs& a) {
  using namespace tessa;
  if (a.list_shapes) {
    for (const auto& s : builtin_shapes())
      std::printf("%-14s %s\n", s.name.c_str(), s.description.c_str());
    return 0;
  }
  MeshOptions o;
  o.optimize = optimize_options(a.optimizers);  // before any work: a bad switch fails at once
  const BuiltDomain dom = build_domain(a.domain);
  const BoundingSphere& sphere = dom.sphere;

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
  const bool tty = isatty(STDERR_FILENO);
  if (tty)
    o.progress = [](const char* stage, size_t vertices, double) {
      std::fprintf(stderr, "\r%s: %zu vertices", stage, vertices);
      return true;
    };

  Mesh mesh = make_mesh(*dom.domain, c, o);
  if (tty) std::fprintf(stderr, "\r\033[K");
  write_mesh(a.output, mesh);
  if (mesh.stop_reason != StopReason::done)
    std::fprintf(stderr, "tessa: stopped early: %s (the mesh does not meet every criterion)\n",
                 to_string(mesh.stop_reason));
  print_optimizer_reports(mesh);
  print_summary(mesh, a.output, a.stats, /*refined=*/true);
  return 0;
}

struct OptimizeArgs {
  std::string input;
  DomainArgs domain;
  OptimizerArgs optimizers;
  uint64_t seed = 1;
  std::string output = "out.mesh";
  bool stats = false;
};

int run_optimize(const OptimizeArgs& a) {
  using namespace tessa;
  const auto t0 = std::chrono::steady_clock::now();
  // Every argument is checked before the work starts.
  const OptimizeOptions options = optimize_options(a.optimizers);
  const BuiltDomain dom = build_domain(a.domain);
  Mesh mesh = read_medit(a.input);
  const auto t1 = std::chrono::steady_clock::now();
  optimize_mesh(mesh, *dom.domain, options, a.seed);
  const auto t2 = std::chrono::steady_clock::now();
  mesh.times = {};
  mesh.times.optimize = std::chrono::duration<double>(t2 - t1).count();
  mesh.times.total = std::chrono::duration<double>(t2 - t0).count();
  write_mesh(a.output, mesh);
  print_optimizer_reports(mesh);
  print_summary(mesh, a.output, a.stats, /*refined=*/false);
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
      "  tessa mesh --shape torus --odt --odt-max-iterations 20 --perturb-time-limit 10 -o t.vtu\n"
      "Without any size, distance or cell size, facet and cell sizes default to the bounding\n"
      "radius / 20 and the facet distance to radius / 200.\n"
      "The domain is where the function is negative; with several functions a sign vector\n"
      "('-' where function i is negative) names each subdomain. The output format follows\n"
      "the extension: .mesh (medit), .vtu, .msh (Gmsh 4.1), .off (boundary surface).\n"
      "After refinement the sliver perturber and the sliver exuder run unless --no-perturb,\n"
      "--no-exude or --no-optimize; --odt and --lloyd add a smoother before them. With both\n"
      "the exuder also runs before the perturber (pre-exude; --no-pre-exude). A parameter\n"
      "of an optimizer that does not run is an error. Each optimizer that ran prints one line\n"
      "on stderr: why it stopped, its time, moves and the smallest dihedral angle before and\n"
      "after.");
  add_domain_options(*mesh, a.domain);
  mesh->add_flag("--list-shapes", a.list_shapes, "list the built-in shapes and exit")
      ->group("Domain");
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
  add_optimizer_options(*mesh, a.optimizers);
  mesh->add_option("--seed", a.seed, "random seed (same seed, same mesh)")->capture_default_str();
  mesh->add_option("--max-vertices", a.max_vertices, "stop refining at this many vertices");
  mesh->add_option("--time-limit", a.time_limit, "stop refining after this many seconds");
  mesh->add_option("-o,--output", a.output, "output file; format from the extension")
      ->capture_default_str();
  mesh->add_flag("--stats", a.stats, "print a JSON quality report on stdout");
  mesh->add_flag("--validate", a.validate, "debug: check the triangulation after refinement");

  OptimizeArgs oa;
  CLI::App* optimize =
      app.add_subcommand("optimize", "run the optimizers on a .mesh file made for a domain");
  optimize->footer(
      "Examples:\n"
      "  tessa mesh --shape torus --no-optimize -o raw.mesh\n"
      "  tessa optimize raw.mesh --shape torus -o torus.mesh\n"
      "  tessa optimize raw.mesh --shape torus --odt --odt-time-limit 30 --no-exude -o t.vtu\n"
      "The input is a medit .mesh file (as tessa mesh writes it). The domain options must\n"
      "describe the domain the mesh was made for, as they were given to tessa mesh: the\n"
      "optimizers keep surface vertices on its surfaces and label the tetrahedra by it.\n"
      "Defaults as for tessa mesh: the sliver exuder, the sliver perturber and the sliver\n"
      "exuder again, no smoother.\n"
      "Each optimizer that ran prints one line on stderr. The output format follows the\n"
      "extension: .mesh (medit), .vtu, .msh (Gmsh 4.1), .off (boundary surface).");
  optimize->add_option("input", oa.input, "the mesh to optimize (medit .mesh)")->required();
  add_domain_options(*optimize, oa.domain);
  add_optimizer_options(*optimize, oa.optimizers);
  optimize->add_option("--seed", oa.seed, "random seed (same seed, same result)")
      ->capture_default_str();
  optimize->add_option("-o,--output", oa.output, "output file; format from the extension")
      ->capture_default_str();
  optimize->add_flag("--stats", oa.stats, "print a JSON quality report on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print their text; a bad command line, one line
    // and status 2.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "tessa: %s\n", e.what());
    return 2;
  }
  try {
    if (*optimize) return run_optimize(oa);
    return run_mesh(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessa: %s\n", e.what());
    return 1;
  }
}
