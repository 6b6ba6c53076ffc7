// The CGAL peer of bench_mesh_polyhedral (the manual's "Polyhedral Domains"
// case): CGAL Mesh_3 reads an OFF surface into a Polyhedron_3, meshes the
// Polyhedral_mesh_domain_3 it bounds (no features) under the criteria of
// bench_polyhedral.hpp by refinement only, on one thread (Sequential_tag),
// then runs the optimization make_mesh_3 runs by default, perturbation then
// exudation, as separate calls, each timed, and prints the same key=value line
// as bench_mesh_polyhedral. The dihedral figures are bench_implicit.hpp's,
// measured on the cells in the complex. Built only when Debian's libcgal-dev
// is found; CGAL (GPL) never reaches the Tessa library or the tessa command.
//
//   bench_cgal_mesh_polyhedral --input F.off --facet-size S [--facet-angle 25]
//       [--facet-distance D] [--radius-edge 3] [--cell-size C] [--no-optimize]
//       [--out file.mesh]
//
// make_mesh_3's default optimization (CGAL 5.5, see bench_cgal_mesh_optimize):
// perturb_mesh_3 and exude_mesh_3 with sliver_bound 0 and each a time limit
// equal to the refinement's wall time. Polyhedral_mesh_domain_3 has no error
// bound: its intersections are computed on the triangles (AABB tree), as
// Tessa's are. domain_seconds is the construction of the domain (its AABB
// tree), outside the refinement's time.

#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "bench_cgal_mesh.hpp"
#include "bench_polyhedral.hpp"

namespace {

namespace params = CGAL::parameters;
namespace defaults = CGAL::parameters::default_values_for_mesh_3;
using Kernel = tessa_bench::cgal::Kernel;
using Polyhedron = CGAL::Polyhedron_3<Kernel>;
using PolyDomain = CGAL::Polyhedral_mesh_domain_3<Polyhedron, Kernel>;
using PolyTr = CGAL::Mesh_triangulation_3<PolyDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using PolyC3t3 = CGAL::Mesh_complex_3_in_triangulation_3<PolyTr>;
using PolyCriteria = CGAL::Mesh_criteria_3<PolyTr>;

const char* stop_name(CGAL::Mesh_optimization_return_code code) {
  switch (code) {
    case CGAL::BOUND_REACHED:
      return "bound_reached";
    case CGAL::TIME_LIMIT_REACHED:
      return "time_limit";
    case CGAL::CANT_IMPROVE_ANYMORE:
      return "cannot_improve";
    default:
      return "unknown_error";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const tessa_bench::PolyhedralOptions options = tessa_bench::parse_polyhedral_options(argc, argv);

  tessa_bench::PolyhedralResult r;
  r.lib = "cgal";
  r.options = options;

  Polyhedron polyhedron;
  if (!CGAL::IO::read_polygon_mesh(options.input, polyhedron) || polyhedron.empty()) {
    std::fprintf(stderr, "bench_cgal_mesh_polyhedral: cannot read '%s'\n", options.input.c_str());
    return 2;
  }
  if (!CGAL::is_triangle_mesh(polyhedron)) {
    std::fprintf(stderr, "bench_cgal_mesh_polyhedral: '%s' is not a triangle mesh\n",
                 options.input.c_str());
    return 2;
  }
  r.input_points = polyhedron.size_of_vertices();
  r.input_triangles = polyhedron.size_of_facets();

  const auto td = std::chrono::steady_clock::now();
  const PolyDomain domain(polyhedron);
  r.domain_seconds = tessa_bench::seconds_since(td);

  // A facet distance or cell size of 0 is CGAL's "no criterion".
  const PolyCriteria criteria(
      params::facet_angle = options.facet_angle, params::facet_size = options.facet_size,
      params::facet_distance = options.facet_distance,
      params::cell_radius_edge_ratio = options.radius_edge, params::cell_size = options.cell_size);

  r.rss_before = tessa_bench::current_rss_bytes();
  const double cpu0 = tessa_bench::process_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  PolyC3t3 c3t3 =
      CGAL::make_mesh_3<PolyC3t3>(domain, criteria, params::no_odt(), params::no_lloyd(),
                                  params::no_perturb(), params::no_exude());
  r.refine_seconds = tessa_bench::seconds_since(t0);
  r.refine_cpu_seconds = tessa_bench::process_cpu_seconds() - cpu0;
  r.refine_peak_rss = tessa_bench::peak_rss_bytes();
  r.refine_vertices = c3t3.triangulation().number_of_vertices();
  r.refine_quality = tessa_bench::Quality(tessa_bench::cgal::complex_dihedral_stats(c3t3));

  if (options.optimize) {
    // make_mesh_3's defaults (see the top).
    const double limit = r.refine_seconds;
    const auto tp = std::chrono::steady_clock::now();
    r.perturb_stop =
        stop_name(CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = limit,
                                       params::sliver_bound = defaults::perturb_sliver_bound));
    r.perturb_seconds = tessa_bench::seconds_since(tp);
    const auto te = std::chrono::steady_clock::now();
    r.exude_stop = stop_name(CGAL::exude_mesh_3(
        c3t3, params::time_limit = limit, params::sliver_bound = defaults::exude_sliver_bound));
    r.exude_seconds = tessa_bench::seconds_since(te);
    r.optimize_seconds = r.perturb_seconds + r.exude_seconds;
    r.optimize = "ok";
  }
  r.peak_rss = tessa_bench::peak_rss_bytes();

  r.vertices = c3t3.triangulation().number_of_vertices();
  r.complex_vertices = tessa_bench::cgal::count_complex_vertices(c3t3);
  r.facets = c3t3.number_of_facets_in_complex();
  r.cells = c3t3.number_of_cells_in_complex();
  r.quality = tessa_bench::cgal::complex_dihedral_stats(c3t3);

  std::string extra;
  if (!options.out.empty()) {
    if (!tessa_bench::cgal::write_medit(options.out, c3t3)) {
      std::fprintf(stderr, "bench_cgal_mesh_polyhedral: cannot write '%s'\n", options.out.c_str());
      return 2;
    }
    extra = "out=" + options.out;
  }
  tessa_bench::print_polyhedral_result(r, extra);
  return 0;
}
