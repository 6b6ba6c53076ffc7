// Command line and output shared by the polyhedral-domain meshing benchmarks
// (bench/): bench_mesh_polyhedral (Tessa) and bench_cgal_mesh_polyhedral (CGAL
// Mesh_3's Polyhedral_mesh_domain_3) include this header so that both mesh the
// same OFF surface under the same criteria and print the same fields
// (run_mesh_polyhedral.sh parses them). Header only, standard library only: no
// Tessa or CGAL types. Timing and memory come from bench_points.hpp, the
// dihedral measure from bench_implicit.hpp and the "na" fields from
// bench_optimize.hpp.
//
// The flags are the implicit benchmark's (--facet-angle, --facet-distance,
// --radius-edge, --out) with the two sizes apart, since the manual's
// polyhedral example sets a facet size and no cell size:
//   --input F.off --facet-size S [--facet-angle 25] [--facet-distance D]
//   [--radius-edge 3] [--cell-size C] [--no-optimize] [--out file.mesh]
// The defaults are the manual's elephant criteria but the facet size and
// distance, which are absolute lengths: both programs get the same values.
// A facet distance or cell size of 0 (the default) is no criterion.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_implicit.hpp"
#include "bench_optimize.hpp"

namespace tessa_bench {

struct PolyhedralOptions {
  std::string input;          // OFF surface
  double facet_angle = 25;    // degrees
  double facet_size = 0;      // required
  double facet_distance = 0;  // 0: criterion off
  double radius_edge = 3;     // cell_radius_edge_ratio
  double cell_size = 0;       // 0: criterion off
  bool optimize = true;       // false: refinement only
  std::string out;            // medit file of the final mesh (untimed); empty: none
};

[[noreturn]] inline void polyhedral_usage(const char* prog, const char* error) {
  if (error) std::fprintf(stderr, "%s: %s\n", prog, error);
  std::fprintf(stderr,
               "usage: %s --input F.off --facet-size S [--facet-angle A] [--facet-distance D]\n"
               "       [--radius-edge R] [--cell-size C] [--no-optimize] [--out file.mesh]\n",
               prog);
  std::exit(error ? 2 : 0);
}

inline PolyhedralOptions parse_polyhedral_options(int argc, char** argv) {
  PolyhedralOptions o;
  const char* prog = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) polyhedral_usage(prog, (a + " needs a value").c_str());
      return argv[++i];
    };
    // A number > 0, or >= 0 with allow_zero (0: the criterion is off).
    auto number = [&](bool allow_zero) {
      const char* s = value();
      double v = 0;
      if (!parse_number(s, allow_zero, v))
        polyhedral_usage(prog, ("bad value for " + a + ": '" + s + "'").c_str());
      return v;
    };
    if (a == "--input") {
      o.input = value();
    } else if (a == "--facet-angle") {
      o.facet_angle = number(false);
    } else if (a == "--facet-size") {
      o.facet_size = number(false);
    } else if (a == "--facet-distance") {
      o.facet_distance = number(true);
    } else if (a == "--radius-edge") {
      o.radius_edge = number(false);
    } else if (a == "--cell-size") {
      o.cell_size = number(true);
    } else if (a == "--no-optimize") {
      o.optimize = false;
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--help" || a == "-h") {
      polyhedral_usage(prog, nullptr);
    } else {
      polyhedral_usage(prog, ("unknown argument '" + a + "'").c_str());
    }
  }
  if (o.input.empty()) polyhedral_usage(prog, "--input is required");
  if (o.facet_size == 0) polyhedral_usage(prog, "--facet-size is required");
  return o;
}

// The file name without its directory ("elephant.off").
inline std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

struct PolyhedralResult {
  const char* lib = "";
  PolyhedralOptions options;
  uint64_t input_points = 0, input_triangles = 0;
  double domain_seconds = 0;        // wall time of building the domain (untimed in the ratios)
  uint64_t refine_vertices = 0;     // vertices after refinement (see each program)
  double refine_seconds = 0;        // wall time of the refinement
  double refine_cpu_seconds = kNa;  // CPU time of the refinement (na: not apart)
  Quality refine_quality;           // after refinement (min only where not measured)
  // "ok", "off" (--no-optimize) or "not_available" (the library ran none).
  std::string optimize = "off";
  double pre_exude_seconds = kNa, perturb_seconds = kNa, exude_seconds = kNa;
  double optimize_seconds = kNa;  // wall time of the whole optimization
  std::string perturb_stop = "off", exude_stop = "off";
  uint64_t vertices = 0;          // vertices of the final mesh
  uint64_t complex_vertices = 0;  // distinct vertices of its facets and cells
  uint64_t facets = 0, cells = 0;
  DihedralStats quality;  // final mesh
  uint64_t rss_before = 0;
  uint64_t refine_peak_rss = 0;  // peak RSS when refinement ended (0: not apart)
  uint64_t peak_rss = 0;         // peak RSS when the optimization ended
};

// One line of space-separated key=value fields; `extra` is appended as is.
// vertices_per_second = refine_vertices / refine_seconds; bytes_per_vertex is
// the peak RSS growth over the whole meshing (refinement and optimization)
// divided by the final vertices.
inline void print_polyhedral_result(const PolyhedralResult& r, const std::string& extra = {}) {
  const PolyhedralOptions& o = r.options;
  const double vps = r.refine_seconds > 0 ? double(r.refine_vertices) / r.refine_seconds : 0.0;
  auto growth = [&](uint64_t peak, uint64_t n) {
    return n && peak > r.rss_before ? double(peak - r.rss_before) / double(n) : kNa;
  };
  char head[768];
  std::snprintf(
      head, sizeof head,
      "lib=%s input=%s input_points=%llu input_triangles=%llu facet_angle=%g facet_size=%g "
      "facet_distance=%g radius_edge=%g cell_size=%g domain_seconds=%.6f refine_vertices=%llu "
      "refine_seconds=%.6f %s vertices_per_second=%.0f optimize=%s vertices=%llu "
      "complex_vertices=%llu facets=%llu cells=%llu",
      r.lib, base_name(o.input).c_str(), (unsigned long long)r.input_points,
      (unsigned long long)r.input_triangles, o.facet_angle, o.facet_size, o.facet_distance,
      o.radius_edge, o.cell_size, r.domain_seconds, (unsigned long long)r.refine_vertices,
      r.refine_seconds, number_field("refine_cpu_seconds", r.refine_cpu_seconds).c_str(), vps,
      r.optimize.c_str(), (unsigned long long)r.vertices, (unsigned long long)r.complex_vertices,
      (unsigned long long)r.facets, (unsigned long long)r.cells);
  std::string line = head;
  auto add = [&line](const std::string& fields) {
    line.push_back(' ');
    line.append(fields);
  };
  add(number_field("pre_exude_seconds", r.pre_exude_seconds));
  add(number_field("perturb_seconds", r.perturb_seconds));
  add(number_field("exude_seconds", r.exude_seconds));
  add(number_field("optimize_seconds", r.optimize_seconds));
  add("perturb_stop=" + r.perturb_stop + " exude_stop=" + r.exude_stop);
  add(quality_fields("", Quality(r.quality)));
  add(quality_fields("refine_", r.refine_quality));
  add("histogram=" + r.quality.histogram_field());
  add("rss_before_bytes=" + std::to_string(r.rss_before));
  add("peak_rss_bytes=" + std::to_string(r.peak_rss));
  add(number_field("refine_bytes_per_vertex",
                   r.refine_peak_rss ? growth(r.refine_peak_rss, r.refine_vertices) : kNa, "%.1f"));
  add(number_field("bytes_per_vertex", growth(r.peak_rss, r.vertices), "%.1f"));
  if (!extra.empty()) add(extra);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

}  // namespace tessa_bench
