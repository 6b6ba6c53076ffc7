// Benchmark of Tessa's whole pipeline on an image domain (the manual's "3D
// Images" cases): read_image, make_labeled_image_domain (labels: the voxel
// values, 0 outside) or, with --gray, make_gray_image_domain (inside where
// the trilinear value is above --iso, --value-outside beyond the image), then
// make_mesh under the criteria of bench_image.hpp with its default
// optimization, and one key=value line: counts, refinement and optimization
// seconds, speed, peak memory per vertex, the dihedral figures
// (bench_implicit.hpp's measure) and the label agreement (bench_image.hpp's),
// the CGAL side's measures too. run_mesh_image.sh runs it next to
// bench_cgal_mesh_image in separate processes. Public API only.
//
//   bench_mesh_image --input F.inr[.gz] --facet-size S
//       [--gray --iso V [--value-outside W]] [--facet-angle 30]
//       [--facet-distance D] [--radius-edge 3] [--cell-size C] [--no-optimize]
//       [--out file.mesh]
//
// As bench_mesh_polyhedral: one make_mesh call with the default MeshOptions;
// refine_seconds is its wall time less mesh.times.optimize, the optimizers'
// seconds, stops and the minimum dihedral angle after refinement come from
// mesh.optimization, and refine_vertices is the final count less the
// vertices the perturber inserted. The domains keep their default options
// (no label smoothing, relative error 1e-3). read_seconds is read_image,
// domain_seconds the domain's construction; neither is in the refinement's
// time.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "bench_image.hpp"
#include "tessa/image.hpp"
#include "tessa/io.hpp"
#include "tessa/tessa.hpp"

namespace {

std::array<tessa_bench::Coords, 4> corners(const tessa::Mesh& mesh, size_t t) {
  std::array<tessa_bench::Coords, 4> p;
  for (int i = 0; i < 4; ++i) {
    const tessa::Vec3& v = mesh.vertices[mesh.tetrahedra[t][i]];
    p[i] = {v.x, v.y, v.z};
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const tessa_bench::ImageOptions options = tessa_bench::parse_image_options(argc, argv);

  tessa_bench::ImageResult r;
  r.lib = "tessa";
  r.options = options;

  try {
    const auto tr = std::chrono::steady_clock::now();
    auto image = std::make_shared<const tessa::Image>(tessa::read_image(options.input));
    r.read_seconds = tessa_bench::seconds_since(tr);
    r.grid.dims = image->dims();
    r.grid.spacing = {image->spacing.x, image->spacing.y, image->spacing.z};
    r.grid.origin = {image->origin.x, image->origin.y, image->origin.z};
    r.grid.direction = image->direction;
    r.word_type = tessa::word_type_name(image->word_type());
    const auto value = [&image](size_t v) { return image->value(v); };

    const auto td = std::chrono::steady_clock::now();
    std::unique_ptr<tessa::Domain> domain;
    if (options.gray) {
      tessa::GrayImageOptions gray;
      gray.iso_value = options.iso;
      gray.value_outside = options.value_outside;
      domain = tessa::make_gray_image_domain(image, gray);
    } else {
      domain = tessa::make_labeled_image_domain(image);
    }
    r.domain_seconds = tessa_bench::seconds_since(td);

    if (options.gray) {
      r.subdomains = {1};
    } else {
      r.subdomains = tessa_bench::voxel_labels(r.grid, value);
      r.subdomains.erase(0);
    }

    tessa::MeshCriteria criteria;
    criteria.facet.angle = options.facet_angle;
    criteria.facet.size = options.facet_size;
    if (options.facet_distance > 0) criteria.facet.distance = options.facet_distance;
    criteria.cell.radius_edge_ratio = options.radius_edge;
    if (options.cell_size > 0) criteria.cell.size = options.cell_size;

    // Threads: TESSA_NUM_THREADS (run_mesh_image.sh sets 1; the goals are per
    // thread). The optimizers: MeshOptions' defaults.
    tessa::MeshOptions mesh_options;
    if (!options.optimize) mesh_options.optimize = tessa::OptimizeOptions::none();

    r.rss_before = tessa_bench::current_rss_bytes();
    const double cpu0 = tessa_bench::process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, mesh_options);
    const double seconds = tessa_bench::seconds_since(t0);
    const double cpu_seconds = tessa_bench::process_cpu_seconds() - cpu0;
    r.peak_rss = tessa_bench::peak_rss_bytes();  // before any untimed work below

    r.vertices = mesh.vertices.size();
    r.complex_vertices =
        tessa_bench::count_used_vertices(mesh.vertices.size(), mesh.tetrahedra, mesh.triangles);
    r.facets = mesh.triangles.size();
    r.cells = mesh.tetrahedra.size();
    for (size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      const auto p = corners(mesh, t);
      r.quality.add(p);
      const int64_t label = mesh.tetrahedron_subdomain[t];
      if (options.gray) {
        r.agreement.add_gray(r.grid, value, options.iso, options.value_outside, label, p);
      } else {
        r.agreement.add_labeled(r.grid, value, label, p);
      }
    }

    r.refine_seconds = seconds - mesh.times.optimize;
    uint64_t inserted = 0;
    if (options.optimize) {
      r.optimize = mesh.optimization.empty() ? "not_available" : "ok";
      r.pre_exude_seconds = r.perturb_seconds = r.exude_seconds = 0;
      for (const tessa::OptimizerReport& rep : mesh.optimization) {
        inserted += rep.inserted;
        if (std::isnan(r.refine_quality.min_dihedral))
          r.refine_quality.min_dihedral = rep.min_dihedral_before;
        if (rep.name == "pre-exude") {
          r.pre_exude_seconds += rep.seconds;
        } else if (rep.name == "perturb") {
          r.perturb_seconds += rep.seconds;
          r.perturb_stop = tessa::to_string(rep.stop);
        } else if (rep.name == "exude") {
          r.exude_seconds += rep.seconds;
          r.exude_stop = tessa::to_string(rep.stop);
        }
      }
      if (r.optimize == "ok") r.optimize_seconds = mesh.times.optimize;
    } else {
      r.refine_quality = tessa_bench::Quality(r.quality);
      r.refine_cpu_seconds = cpu_seconds;
    }
    r.refine_vertices = r.vertices - inserted;

    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "make_mesh_seconds=%.6f make_mesh_cpu_seconds=%.6f mesh_initialize_seconds=%.6f "
                  "mesh_refine_seconds=%.6f mesh_optimize_seconds=%.6f perturb_inserted=%llu "
                  "stop=%s",
                  seconds, cpu_seconds, mesh.times.initialize, mesh.times.refine,
                  mesh.times.optimize, (unsigned long long)inserted,
                  tessa::to_string(mesh.stop_reason));
    std::string extra = buf;
    if (!options.out.empty()) {
      tessa::write_medit(options.out, mesh);
      extra += " out=" + options.out;
    }
    tessa_bench::print_image_result(r, extra);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_mesh_image: %s\n", e.what());
    return 2;
  }
}
