// `tessa mesh` (CLI layer): its flags (domain, criteria, optimizers, the run's
// options and output) and the run: make_mesh, write the mesh, report.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include "commands.hpp"
#include "criteria_flags.hpp"
#include "domain_flags.hpp"
#include "flag_names.hpp"
#include "initial_points_file.hpp"
#include "optimizer_flags.hpp"
#include "report.hpp"
#include "tessa/tessa.hpp"

namespace tessa::cli {

namespace {

// The values of every flag of `tessa mesh`, as parsed.
struct MeshArgs {
  DomainArgs domain;
  CriteriaArgs criteria;
  OptimizerArgs optimizers;
  std::string manifold = "none";
  uint64_t seed = 1;
  size_t max_vertices = 0;
  double time_limit = 0;
  std::string output = "out.mesh";
  std::string initial_points;  // a file of points
  bool stats = false, list_shapes = false, validate = false;
};

// The condition --manifold names; InputError for another word.
Manifold manifold_option(const std::string& text) {
  if (text == "manifold") return Manifold::manifold;
  if (text == "with-boundary") return Manifold::manifold_with_boundary;
  if (text != "none")
    throw InputError(flag_name("manifold") +
                     " must be 'none', 'manifold' or 'with-boundary', not '" + text + "'");
  return Manifold::non_manifold;
}

// --surface-only meshes no volume and runs no optimizer: a flag for either
// would do nothing.
void surface_only_flags(const MeshArgs& a) {
  const OptimizerArgs& z = a.optimizers;
  for (const auto& [on, flag] : {std::pair{z.odt, "--odt"}, std::pair{z.lloyd, "--lloyd"},
                                 std::pair{z.perturb, "--perturb"}, std::pair{z.exude, "--exude"}})
    if (on) throw InputError(std::string("--surface-only runs no optimizer: drop ") + flag);
  for (const OptimizerArgs::Param& p : z.params)
    if (p.option->count() > 0)
      throw InputError(p.option->get_name() + " has no effect: --surface-only runs no optimizer");
  if (a.criteria.cell_size_flag && a.criteria.cell_size_flag->count() > 0)
    throw InputError(flag_name("cell_size") + " has no effect: --surface-only meshes no volume");
}

int run_mesh(const MeshArgs& a) {
  if (a.list_shapes) {
    print_shape_list();
    return 0;
  }
  MeshOptions o;
  o.optimize = optimize_options(a.optimizers);  // before any work: a bad switch fails at once
  o.surface_only = a.domain.surface_only;
  if (o.surface_only) surface_only_flags(a);
  const BuiltDomain dom = build_domain(a.domain);
  const MeshCriteria c = mesh_criteria(a.criteria, *dom.domain);
  o.seed = a.seed;
  o.max_vertices = a.max_vertices;
  o.time_limit = a.time_limit;
  o.validate = a.validate;
  o.manifold = manifold_option(a.manifold);
  o.progress = terminal_progress();
  InitialPointsFile points;
  if (!a.initial_points.empty()) {
    points = read_initial_points(a.initial_points);
    o.initial_points = points.points;
  }
  // Everything the library would refuse, refused before the work starts.
  try {
    print_warnings(check_run(*dom.domain, c, o));
  } catch (const CriteriaError& e) {
    if (points.path.empty()) throw;
    rethrow_in_file_terms(e, points);
  }

  Mesh mesh = make_mesh(*dom.domain, c, o);
  clear_terminal_progress();
  write_mesh(a.output, mesh);
  print_stopped_early(mesh);
  print_refinement_losses(mesh);
  print_unseen_parts(mesh);
  print_optimizer_reports(mesh);
  print_summary(mesh, a.output, a.stats, /*refined=*/true, dom.surfaces);
  return 0;
}

}  // namespace

Subcommand add_mesh_command(CLI::App& app) {
  auto a = std::make_shared<MeshArgs>();
  CLI::App* mesh = app.add_subcommand(
      "mesh", "mesh a built-in shape, implicit functions, triangle surfaces or a 3D image");
  mesh->footer(
      "Examples:\n"
      "  tessa mesh --shape sphere --facet-size 0.05 --cell-size 0.05 -o sphere.mesh\n"
      "  tessa mesh --function \"x^2+y^2+z^2-1\" --facet-distance 0.01 -o ball.vtu --stats\n"
      "  tessa mesh --function \"(sqrt(x^2+y^2)-1)^2+z^2-0.1\" --function \"x^2+y^2+z^2-1.2\" \\\n"
      "             --sign-vector -+ --sign-vector +- --sign-vector -- -o pair.msh\n"
      "  tessa mesh --shape torus --odt --odt-max-iterations 20 --perturb-time-limit 10 -o t.vtu\n"
      "  tessa mesh --input elephant.off --facet-size 0.05 --facet-distance 0.004 -o e.mesh\n"
      "  tessa mesh --input part.stl --surface-only --facet-size 2 -o part.off\n"
      "  tessa mesh --image liver.inr.gz --facet-size 6 --facet-distance 4 --cell-size 8 -o "
      "l.mesh\n"
      "  tessa mesh --image skull.inr --iso-value 2.9 --facet-size 6 --facet-distance 2 -o s.vtu\n"
      "Without any size, distance or cell size, facet and cell sizes default to the bounding\n"
      "radius / 20 and the facet distance to radius / 200.\n"
      "The domain is where the function is negative; with several functions a sign vector\n"
      "('-' where function i is negative) names each subdomain. Closed --input surfaces bound\n"
      "solids numbered 1, 2, ... (docs/surfaces.md); an --image's labels are its subdomains\n"
      "(docs/images.md). The output format follows\n"
      "the extension: .mesh (medit), .vtu, .msh (Gmsh 4.1), .off (boundary surface).\n"
      "After refinement the sliver perturber and the sliver exuder run unless --no-perturb,\n"
      "--no-exude or --no-optimize; --odt and --lloyd add a smoother before them. With both\n"
      "the exuder also runs before the perturber (pre-exude; --no-pre-exude). A parameter\n"
      "of an optimizer that does not run is an error. Each optimizer that ran prints one line\n"
      "on stderr: why it stopped, its time, moves and the smallest dihedral angle before and\n"
      "after.");
  add_domain_options(*mesh, a->domain);
  mesh->add_flag("--list-shapes", a->list_shapes, "list the built-in shapes and exit")
      ->group("Domain");
  add_criteria_options(*mesh, a->criteria);
  mesh->add_option(flag_name("manifold"), a->manifold, "none | manifold | with-boundary")
      ->capture_default_str();
  add_optimizer_options(*mesh, a->optimizers);
  mesh->add_option(flag_name("seed"), a->seed, "random seed (same seed, same mesh)")
      ->capture_default_str();
  mesh->add_option(flag_name("max_vertices"), a->max_vertices,
                   "stop refining at this many vertices");
  mesh->add_option(flag_name("time_limit"), a->time_limit, "stop refining after this many seconds");
  mesh->add_option(flag_name("initial_points"), a->initial_points,
                   "file of points inserted before refinement, one a line: x y z [dimension "
                   "[index]] (dimension 2: surface, the default; 3: volume; index 0: the "
                   "domain's); the domain's own sample is added only when they span no "
                   "tetrahedron");
  mesh->add_option("-o,--output", a->output, "output file; format from the extension")
      ->capture_default_str();
  mesh->add_flag("--stats", a->stats, "print a JSON quality report on stdout");
  mesh->add_flag(
      "--validate", a->validate,
      "debug: check the mesh complex against the domain after refinement and optimization");
  return {mesh, [a] { return run_mesh(*a); }};
}

}  // namespace tessa::cli
