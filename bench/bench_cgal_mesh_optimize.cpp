// The CGAL peer of bench_mesh_optimize: CGAL Mesh_3 meshes a case of
// bench_optimize.hpp (the unit sphere, or the manual's torus + sphere
// multi-domain) by refinement only, on one thread (Sequential_tag), then runs
// the optimization make_mesh_3 runs by default, perturbation then exudation,
// as separate calls, each timed, and prints the same key=value line as
// bench_mesh_optimize, the dihedral figures measured by bench_implicit.hpp's
// code on the cells in the complex after each stage. Built only when Debian's
// libcgal-dev is found; CGAL (GPL) never reaches the Tessa library or the
// tessa command.
//
//   bench_cgal_mesh_optimize [--case sphere|torus_sphere] [--size S]
//       [--out file.mesh] [--no-optimize] [--odt] [--lloyd] [--no-perturb]
//       [--no-exude] [--perturb-sliver-bound DEG] [--exude-sliver-bound DEG]
//       [--perturb-time-limit SEC] [--exude-time-limit SEC]
//
// make_mesh_3's defaults (CGAL 5.5, refine_mesh_3.h and
// Mesh_3/parameters_defaults.h): parameters::perturb() and exude() leave the
// time limit unset and take sliver_bound = 0 (default_values_for_mesh_3::
// perturb_sliver_bound and exude_sliver_bound: as high as it goes / every
// sliver it can improve); make_mesh_3 then gives perturb_mesh_3 and
// exude_mesh_3 each a time limit equal to the wall time of the refinement
// (what Mesher_3::refine_mesh returns). Here that is the wall time of the
// refining make_mesh_3 call, which also counts the initial points (a small
// share). The --perturb-*/--exude-* options override them; --odt and --lloyd
// run odt_optimize_mesh_3 / lloyd_optimize_mesh_3 first, with the defaults of
// parameters::odt() / lloyd() (no time or iteration limit, convergence 0.02,
// freeze bound 0.01).

#include <CGAL/Implicit_to_labeling_function_wrapper.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/lloyd_optimize_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/odt_optimize_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

#include "bench_cgal_mesh.hpp"
#include "bench_optimize.hpp"

using namespace tessa_bench::cgal;

namespace {

namespace params = CGAL::parameters;
namespace defaults = CGAL::parameters::default_values_for_mesh_3;
using tessa_bench::Case;

Kernel::FT torus_function(const Point& p) {
  return tessa_bench::torus_sphere_function(0, p.x(), p.y(), p.z());
}
Kernel::FT sphere3_function(const Point& p) {
  return tessa_bench::torus_sphere_function(1, p.x(), p.y(), p.z());
}

// The bounding objects are Sphere_3 given by centre and SQUARED radius.
Domain make_domain(Case c) {
  if (c == Case::sphere) {
    const std::function<Kernel::FT(const Point&)> f = [](const Point& p) {
      return tessa_bench::shape_function(tessa_bench::Shape::sphere, p.x(), p.y(), p.z());
    };
    return Domain::create_implicit_mesh_domain(
        f,
        Kernel::Sphere_3(CGAL::ORIGIN, tessa_bench::kBoundingRadius * tessa_bench::kBoundingRadius),
        params::relative_error_bound = tessa_bench::kRelativeError);
  }
  // Every sign vector but "++" is a subdomain (the wrapper's constructor
  // without sign vectors), as in the manual's first multi-domain example.
  using Wrapper =
      CGAL::Implicit_multi_domain_to_labeling_function_wrapper<Kernel::FT (*)(const Point&)>;
  const Wrapper::Function_vector functions{&torus_function, &sphere3_function};
  constexpr double r = tessa_bench::kTorusSphereBoundingRadius;
  return Domain(params::function = Wrapper(functions),
                params::bounding_object = Kernel::Sphere_3(CGAL::ORIGIN, r * r),
                params::relative_error_bound = tessa_bench::kTorusSphereRelativeError);
}

const char* stop_name(CGAL::Mesh_optimization_return_code code) {
  switch (code) {
    case CGAL::BOUND_REACHED:
      return "bound_reached";
    case CGAL::TIME_LIMIT_REACHED:
      return "time_limit";
    case CGAL::CANT_IMPROVE_ANYMORE:
      return "cannot_improve";
    case CGAL::CONVERGENCE_REACHED:
      return "converged";
    case CGAL::MAX_ITERATION_NUMBER_REACHED:
      return "iteration_limit";
    case CGAL::ALL_VERTICES_FROZEN:
      return "all_frozen";
    default:
      return "unknown_error";
  }
}

// Runs one optimizer (`call` returns its code), times it and measures the mesh.
template <class Call>
void run_stage(tessa_bench::StageResult& stage, const C3t3& c3t3, Call&& call) {
  stage.enabled = true;
  const auto t0 = std::chrono::steady_clock::now();
  const CGAL::Mesh_optimization_return_code code = call();
  stage.seconds = tessa_bench::seconds_since(t0);
  stage.ran = true;
  stage.stop = stop_name(code);
  stage.after = tessa_bench::Quality(complex_dihedral_stats(c3t3));
}

}  // namespace

int main(int argc, char** argv) {
  const tessa_bench::OptimizeBenchOptions options =
      tessa_bench::parse_optimize_options(argc, argv, tessa_bench::Program::cgal);
  const tessa_bench::CaseCriteria& k = options.criteria;

  tessa_bench::OptimizeResult r;
  r.lib = "cgal";
  r.mode = "separate";
  r.options = options;

  const Domain domain = make_domain(options.mesh_case);
  // A facet distance of 0 is CGAL's "no distance criterion", the same as
  // leaving the parameter out.
  const Criteria criteria(params::facet_angle = k.facet_angle, params::facet_size = k.facet_size,
                          params::facet_distance = k.facet_distance,
                          params::cell_radius_edge_ratio = k.radius_edge,
                          params::cell_size = k.cell_size);

  const auto t0 = std::chrono::steady_clock::now();
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_odt(), params::no_lloyd(),
                                      params::no_perturb(), params::no_exude());
  r.refine_seconds = tessa_bench::seconds_since(t0);
  r.refine_cells = double(c3t3.number_of_cells_in_complex());
  r.refine_quality = tessa_bench::Quality(complex_dihedral_stats(c3t3));

  // make_mesh_3's choices when the options leave them unset (see the top).
  auto limit = [&](double set) { return set == tessa_bench::kUnset ? r.refine_seconds : set; };
  auto bound = [](double set, double fallback) {
    return set == tessa_bench::kUnset ? fallback : set;
  };
  const double perturb_limit = limit(options.perturb_time_limit);
  const double exude_limit = limit(options.exude_time_limit);
  const double perturb_bound = bound(options.perturb_sliver_bound, defaults::perturb_sliver_bound);
  const double exude_bound = bound(options.exude_sliver_bound, defaults::exude_sliver_bound);

  if (options.optimize) {
    if (options.odt)
      run_stage(r.odt, c3t3, [&] {
        return CGAL::odt_optimize_mesh_3(c3t3, domain, params::time_limit = 0,
                                         params::max_iteration_number = 0,
                                         params::convergence = defaults::odt_convergence_ratio,
                                         params::freeze_bound = defaults::odt_freeze_ratio);
      });
    if (options.lloyd)
      run_stage(r.lloyd, c3t3, [&] {
        return CGAL::lloyd_optimize_mesh_3(c3t3, domain, params::time_limit = 0,
                                           params::max_iteration_number = 0,
                                           params::convergence = defaults::lloyd_convergence_ratio,
                                           params::freeze_bound = defaults::lloyd_freeze_ratio);
      });
    if (options.perturb)
      run_stage(r.perturb, c3t3, [&] {
        return CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = perturb_limit,
                                    params::sliver_bound = perturb_bound);
      });
    if (options.exude)
      run_stage(r.exude, c3t3, [&] {
        return CGAL::exude_mesh_3(c3t3, params::time_limit = exude_limit,
                                  params::sliver_bound = exude_bound);
      });
    r.optimize = "ok";
    r.optimize_seconds = 0;
    for (const tessa_bench::StageResult* s : {&r.odt, &r.lloyd, &r.perturb, &r.exude})
      if (s->ran) r.optimize_seconds += s->seconds;
  }

  r.vertices = c3t3.triangulation().number_of_vertices();
  r.complex_vertices = count_complex_vertices(c3t3);
  r.cells = c3t3.number_of_cells_in_complex();
  r.quality = complex_dihedral_stats(c3t3);

  char buf[256];
  std::snprintf(buf, sizeof buf,
                "perturb_time_limit=%g perturb_sliver_bound=%g exude_time_limit=%g "
                "exude_sliver_bound=%g facets=%llu",
                perturb_limit, perturb_bound, exude_limit, exude_bound,
                (unsigned long long)c3t3.number_of_facets_in_complex());
  std::string extra = buf;
  if (!options.out.empty()) {
    if (!write_medit(options.out, c3t3)) {
      std::fprintf(stderr, "bench_cgal_mesh_optimize: cannot write '%s'\n", options.out.c_str());
      return 2;
    }
    extra += " out=" + options.out;
  }
  tessa_bench::print_optimize_result(r, extra);
  return 0;
}
