// The CGAL peer of bench_mesh_image (the manual's "3D Images" cases): CGAL
// Mesh_3 reads an Inrimage file into a CGAL::Image_3, makes the
// Labeled_mesh_domain_3 of create_labeled_image_mesh_domain (labels: the
// voxel values, 0 outside) or, with --gray, of create_gray_image_mesh_domain
// (inside where the trilinear value is above --iso, --value-outside beyond
// the image), meshes it under the criteria of bench_image.hpp by refinement
// only, on one thread (Sequential_tag), then runs the optimization
// make_mesh_3 runs by default, perturbation then exudation, as separate
// calls, each timed, and prints the same key=value line as bench_mesh_image.
// The dihedral figures are bench_implicit.hpp's and the label agreement
// bench_image.hpp's, measured on the cells in the complex. Built only when
// Debian's libcgal-dev is found; CGAL (GPL) never reaches the Tessa library
// or the tessa command.
//
//   bench_cgal_mesh_image --input F.inr[.gz] --facet-size S
//       [--gray --iso V [--value-outside W]] [--facet-angle 30]
//       [--facet-distance D] [--radius-edge 3] [--cell-size C] [--no-optimize]
//       [--out file.mesh]
//
// make_mesh_3's default optimization (CGAL 5.5, as bench_cgal_mesh_polyhedral):
// perturb_mesh_3 and exude_mesh_3 with sliver_bound 0 and each a time limit
// equal to the refinement's wall time. Both domains keep CGAL's default
// relative error bound (1e-3 of the bounding box's diagonal) and no features
// are protected (the manual's mesh_3D_image and mesh_3D_gray_image).
// read_seconds is CGAL::Image_3::read, domain_seconds the domain's
// construction; neither is in the refinement's time.

#include <CGAL/Image_3.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "bench_cgal_mesh.hpp"
#include "bench_image.hpp"

namespace {

namespace params = CGAL::parameters;
namespace defaults = CGAL::parameters::default_values_for_mesh_3;
using tessa_bench::cgal::C3t3;
using tessa_bench::cgal::Criteria;
using tessa_bench::cgal::Domain;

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

// ImageIO's word kinds and sizes as bench_image.hpp's names.
std::string word_type_name(const CGAL::Image_3& image) {
  const _image* im = image.image();
  const std::string bits = std::to_string(8 * im->wdim);
  if (im->wordKind == WK_FLOAT) return "float" + bits;
  if (im->wordKind == WK_FIXED) return (im->sign == SGN_SIGNED ? "int" : "uint") + bits;
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  const tessa_bench::ImageOptions options = tessa_bench::parse_image_options(argc, argv);

  tessa_bench::ImageResult r;
  r.lib = "cgal";
  r.options = options;

  CGAL::Image_3 image;
  const auto tr = std::chrono::steady_clock::now();
  if (!image.read(options.input)) {
    std::fprintf(stderr, "bench_cgal_mesh_image: cannot read '%s'\n", options.input.c_str());
    return 2;
  }
  r.read_seconds = tessa_bench::seconds_since(tr);
  if (image.image()->vdim != 1) {
    std::fprintf(stderr, "bench_cgal_mesh_image: '%s' has %zu values per voxel, not 1\n",
                 options.input.c_str(), std::size_t(image.image()->vdim));
    return 2;
  }
  r.grid.dims = {image.xdim(), image.ydim(), image.zdim()};
  r.grid.spacing = {image.vx(), image.vy(), image.vz()};
  r.grid.origin = {image.tx(), image.ty(), image.tz()};
  r.word_type = word_type_name(image);
  const size_t nx = image.xdim(), nxy = nx * image.ydim();
  const auto value = [&image, nx, nxy](size_t v) {
    return double(image.value(v % nx, (v / nx) % (nxy / nx), v / nxy));
  };

  const auto td = std::chrono::steady_clock::now();
  std::optional<Domain> domain;
  if (options.gray) {
    domain.emplace(Domain::create_gray_image_mesh_domain(
        image, params::iso_value = options.iso, params::value_outside = options.value_outside));
  } else {
    domain.emplace(Domain::create_labeled_image_mesh_domain(image));
  }
  r.domain_seconds = tessa_bench::seconds_since(td);

  if (options.gray) {
    r.subdomains = {1};
  } else {
    r.subdomains = tessa_bench::voxel_labels(r.grid, value);
    r.subdomains.erase(0);
  }

  // A facet distance or cell size of 0 is CGAL's "no criterion".
  const Criteria criteria(
      params::facet_angle = options.facet_angle, params::facet_size = options.facet_size,
      params::facet_distance = options.facet_distance,
      params::cell_radius_edge_ratio = options.radius_edge, params::cell_size = options.cell_size);

  r.rss_before = tessa_bench::current_rss_bytes();
  const double cpu0 = tessa_bench::process_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(*domain, criteria, params::no_odt(), params::no_lloyd(),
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
        stop_name(CGAL::perturb_mesh_3(c3t3, *domain, params::time_limit = limit,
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

  const auto& tr3 = c3t3.triangulation();
  const auto point = tr3.geom_traits().construct_point_3_object();
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<tessa_bench::Coords, 4> p;
    for (int i = 0; i < 4; ++i) {
      const auto q = point(tr3.point(c, i));
      p[i] = {q.x(), q.y(), q.z()};
    }
    const int64_t label = c3t3.subdomain_index(c);
    if (options.gray) {
      r.agreement.add_gray(r.grid, value, options.iso, options.value_outside, label, p);
    } else {
      r.agreement.add_labeled(r.grid, value, label, p);
    }
  }

  std::string extra;
  if (!options.out.empty()) {
    if (!tessa_bench::cgal::write_medit(options.out, c3t3)) {
      std::fprintf(stderr, "bench_cgal_mesh_image: cannot write '%s'\n", options.out.c_str());
      return 2;
    }
    extra = "out=" + options.out;
  }
  tessa_bench::print_image_result(r, extra);
  return 0;
}
