// The CGAL peer of bench_mesh_implicit (the manual's "Implicit Function" case):
// CGAL Mesh_3 meshes the same implicit domain (bench_implicit.hpp) under the
// same criteria, refinement only (no ODT, Lloyd, perturber or exuder), on one
// thread (Sequential_tag), and prints the same key=value line. Built only when
// Debian's libcgal-dev is found; CGAL (GPL) never reaches the Tessa library or
// the tessa command.
//
//   bench_cgal_mesh_implicit --shape sphere --size S [--facet-angle 30]
//       [--radius-edge 2] [--facet-distance D] [--out file.mesh]

#include <CGAL/make_mesh_3.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

#include "bench_cgal_mesh.hpp"
#include "bench_implicit.hpp"

using namespace tessa_bench::cgal;

int main(int argc, char** argv) {
  namespace params = CGAL::parameters;
  const tessa_bench::ImplicitOptions options = tessa_bench::parse_mesh_options(argc, argv);
  const tessa_bench::Shape shape = options.shape;

  tessa_bench::ImplicitResult r;
  r.lib = "cgal";
  r.options = options;

  const std::function<Kernel::FT(const Point&)> function = [shape](const Point& p) {
    return tessa_bench::shape_function(shape, p.x(), p.y(), p.z());
  };
  // The bounding object is a Sphere_3 given by its centre and SQUARED radius
  // (kBoundingRadius^2 = 4); the relative error bound is 1e-3 (CGAL scales it
  // by half the diagonal of the sphere's bounding box, see bench_implicit.hpp).
  const Domain domain = Domain::create_implicit_mesh_domain(
      function,
      Kernel::Sphere_3(CGAL::ORIGIN, tessa_bench::kBoundingRadius * tessa_bench::kBoundingRadius),
      params::relative_error_bound = tessa_bench::kRelativeError);

  // A facet distance of 0 is CGAL's "no distance criterion", the same as
  // leaving the parameter out.
  const Criteria criteria(
      params::facet_angle = options.facet_angle, params::facet_size = options.size,
      params::facet_distance = options.facet_distance,
      params::cell_radius_edge_ratio = options.radius_edge, params::cell_size = options.size);

  r.rss_before = tessa_bench::current_rss_bytes();
  const double cpu0 = tessa_bench::process_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_odt(), params::no_lloyd(),
                                            params::no_perturb(), params::no_exude());
  r.seconds = tessa_bench::seconds_since(t0);
  r.cpu_seconds = tessa_bench::process_cpu_seconds() - cpu0;
  r.peak_rss = tessa_bench::peak_rss_bytes();  // before any untimed work below

  r.vertices = c3t3.triangulation().number_of_vertices();
  r.complex_vertices = count_complex_vertices(c3t3);
  r.facets = c3t3.number_of_facets_in_complex();
  r.cells = c3t3.number_of_cells_in_complex();

  // number_of_vertices_in_complex() counts the complex's corners (0-dimensional
  // features): none on a smooth surface, printed to show it.
  std::string extra = "corners=" + std::to_string(c3t3.number_of_vertices_in_complex());
  if (!options.out.empty()) {
    if (!write_medit(options.out, c3t3)) {
      std::fprintf(stderr, "bench_cgal_mesh_implicit: cannot write '%s'\n", options.out.c_str());
      return 2;
    }
    extra += " out=" + options.out;
  }
  tessa_bench::print_mesh_result(r, extra);
  return 0;
}
