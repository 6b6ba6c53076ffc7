// `tessa optimize` (CLI layer): its flags (the input, the domain it was made
// for, the optimizers, output) and the run: read the mesh, optimize_mesh,
// write it, report.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "commands.hpp"
#include "domain_flags.hpp"
#include "flag_names.hpp"
#include "optimizer_flags.hpp"
#include "report.hpp"
#include "tessa/tessa.hpp"

namespace tessa::cli {

namespace {

// The values of every flag of `tessa optimize`, as parsed.
struct OptimizeArgs {
  std::string input;
  DomainArgs domain;
  OptimizerArgs optimizers;
  uint64_t seed = 1;
  std::string output = "out.mesh";
  bool stats = false;
};

int run_optimize(const OptimizeArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  // Every argument is checked before the work starts.
  const OptimizeOptions options = optimize_options(a.optimizers);
  if (a.domain.surface_only)
    throw InputError("--surface-only has no effect: tessa optimize moves the vertices of a volume");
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

Subcommand add_optimize_command(CLI::App& app) {
  auto a = std::make_shared<OptimizeArgs>();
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
  optimize->add_option("input", a->input, "the mesh to optimize (medit .mesh)")->required();
  add_domain_options(*optimize, a->domain);
  add_optimizer_options(*optimize, a->optimizers);
  optimize->add_option(flag_name("seed"), a->seed, "random seed (same seed, same result)")
      ->capture_default_str();
  optimize->add_option("-o,--output", a->output, "output file; format from the extension")
      ->capture_default_str();
  optimize->add_flag("--stats", a->stats, "print a JSON quality report on stdout");
  return {optimize, [a] { return run_optimize(*a); }};
}

}  // namespace tessa::cli
