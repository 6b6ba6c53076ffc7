// Cases, command line and output shared by the mesh optimization benchmarks
// (bench/): bench_mesh_optimize (Tessa) and bench_cgal_mesh_optimize (CGAL
// Mesh_3) include this header so that both mesh the same domain under the same
// criteria, optimize it, and print the same fields (run_mesh_optimize.sh parses
// them). Header only, standard library only: no Tessa or CGAL types.
//
// Cases:
//   sphere        the unit ball of bench_implicit.hpp (f = |p|^2 - 1, bounding
//                 sphere of radius 2, relative error 1e-3) under facet_angle 30,
//                 cell_radius_edge_ratio 2, facet_size = cell_size = s (default
//                 0.05), no facet distance: the implicit benchmark's criteria.
//   torus_sphere  the manual's "Meshing Multiple Domains" example: a torus and
//                 a sphere (torus_sphere_function below), every sign vector
//                 but "++" a subdomain, bounding sphere of radius 5, relative
//                 error 1e-6, and the manual's criteria facet angle 30, size
//                 0.2, distance 0.02, radius-edge 2, cell size 0.4. --size s
//                 scales them: facet_size s, facet_distance s / 10, cell_size
//                 2 s (default s = 0.2, the manual's).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>

#include "bench_implicit.hpp"

namespace tessa_bench {

enum class Case { sphere, torus_sphere };

inline const char* case_name(Case c) {
  return c == Case::sphere ? "sphere" : "torus_sphere";
}

// The torus_sphere case (the manual's torus_function and sphere_function<3>).
constexpr double kTorusSphereBoundingRadius = 5.0;
constexpr double kTorusSphereRelativeError = 1e-6;

// Function i of the torus_sphere case (< 0 inside). 0: the torus about the y
// axis with radii R = 1.5 and r = 0.5 as the quartic
// (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + z^2), expanded; 1: the sphere of radius
// sqrt 3 as |p|^2 / 3 - 1. Tessa's built-in shape torus_sphere
// (src/domain/shapes.cpp) is the same pair; bench_mesh_optimize checks it.
inline double torus_sphere_function(int i, double x, double y, double z) {
  const double x2 = x * x, y2 = y * y, z2 = z * z;
  if (i == 1) return (x2 + y2 + z2) / 3.0 - 1.0;
  const double r2 = x2 + y2 + z2;
  return r2 * r2 - 5.0 * x2 + 4.0 * y2 - 5.0 * z2 + 4.0;
}

struct CaseCriteria {
  double facet_angle = 30, facet_size = 0, facet_distance = 0;  // distance 0: off
  double radius_edge = 2, cell_size = 0;
};

inline CaseCriteria case_criteria(Case c, double s) {
  CaseCriteria k;
  k.facet_size = s;
  k.cell_size = c == Case::sphere ? s : 2 * s;
  if (c == Case::torus_sphere) k.facet_distance = s / 10;
  return k;
}

inline double default_size(Case c) {
  return c == Case::sphere ? 0.05 : 0.2;
}

// A parameter the command line may leave unset: each library's default.
constexpr double kUnset = -1;

struct OptimizeBenchOptions {
  Case mesh_case = Case::sphere;
  double size = 0;  // s; 0 until parsed: default_size
  CaseCriteria criteria;
  std::string out;        // medit file of the final mesh (untimed); empty: none
  bool optimize = true;   // false: refinement only
  bool separate = false;  // Tessa: standalone optimizers, not make_mesh's
  bool odt = false, lloyd = false;
  bool perturb = true, exude = true;
  bool pre_exude = true;  // Tessa: ExuderOptions::pre_exude
  double perturb_sliver_bound = kUnset, exude_sliver_bound = kUnset;  // degrees
  double perturb_time_limit = kUnset, exude_time_limit = kUnset;      // seconds
};

enum class Program { tessa, cgal };

[[noreturn]] inline void optimize_usage(const char* prog, Program program, const char* error) {
  if (error) std::fprintf(stderr, "%s: %s\n", prog, error);
  std::fprintf(stderr,
               "usage: %s [--case sphere|torus_sphere] [--size S] [--out file.mesh]\n"
               "       [--no-optimize] [--odt] [--lloyd] [--no-perturb] [--no-exude]\n"
               "       [--perturb-sliver-bound DEG] [--exude-sliver-bound DEG]\n"
               "       [--perturb-time-limit SEC] [--exude-time-limit SEC]%s\n",
               prog, program == Program::tessa ? " [--separate] [--no-pre-exude]" : "");
  std::exit(error ? 2 : 0);
}

inline OptimizeBenchOptions parse_optimize_options(int argc, char** argv, Program program) {
  OptimizeBenchOptions o;
  const char* prog = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) optimize_usage(prog, program, (a + " needs a value").c_str());
      return argv[++i];
    };
    // A number >= 0 (> 0 unless allow_zero), below `below`.
    auto number = [&](bool allow_zero, double below) {
      const char* s = value();
      double v = 0;
      if (!parse_number(s, allow_zero, v) || !(v < below))
        optimize_usage(prog, program, ("bad value for " + a + ": '" + s + "'").c_str());
      return v;
    };
    constexpr double kHuge = std::numeric_limits<double>::infinity();
    if (a == "--case") {
      const std::string c = value();
      if (c == "sphere") {
        o.mesh_case = Case::sphere;
      } else if (c == "torus_sphere") {
        o.mesh_case = Case::torus_sphere;
      } else {
        optimize_usage(prog, program, ("unknown case '" + c + "'").c_str());
      }
    } else if (a == "--size") {
      o.size = number(false, kHuge);
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--no-optimize") {
      o.optimize = false;
    } else if (a == "--separate" && program == Program::tessa) {
      o.separate = true;
    } else if (a == "--no-pre-exude" && program == Program::tessa) {
      o.pre_exude = false;
    } else if (a == "--odt") {
      o.odt = true;
    } else if (a == "--lloyd") {
      o.lloyd = true;
    } else if (a == "--no-perturb") {
      o.perturb = false;
    } else if (a == "--no-exude") {
      o.exude = false;
    } else if (a == "--perturb-sliver-bound") {
      o.perturb_sliver_bound = number(true, 90);
    } else if (a == "--exude-sliver-bound") {
      o.exude_sliver_bound = number(true, 90);
    } else if (a == "--perturb-time-limit") {
      o.perturb_time_limit = number(true, kHuge);
    } else if (a == "--exude-time-limit") {
      o.exude_time_limit = number(true, kHuge);
    } else if (a == "--help" || a == "-h") {
      optimize_usage(prog, program, nullptr);
    } else {
      optimize_usage(prog, program, ("unknown argument '" + a + "'").c_str());
    }
  }
  if (o.size == 0) o.size = default_size(o.mesh_case);
  o.criteria = case_criteria(o.mesh_case, o.size);
  if (!o.odt && !o.lloyd && !o.perturb && !o.exude) o.optimize = false;
  return o;
}

// --- output -----------------------------------------------------------------

constexpr double kNa = std::numeric_limits<double>::quiet_NaN();

// Dihedral figures of a mesh (DihedralStats); NaN: not measured.
struct Quality {
  double min_dihedral = kNa, max_dihedral = kNa, share_below_10 = kNa;

  Quality() = default;
  explicit Quality(const DihedralStats& q) {
    if (!q.tets) return;
    min_dihedral = q.min;
    max_dihedral = q.max;
    share_below_10 = q.share_below_10();
  }
};

// What one optimizer did.
struct StageResult {
  bool enabled = false;
  bool ran = false;      // it ran to its end (false: disabled or it threw)
  double seconds = kNa;  // wall time of the call
  std::string stop;      // why it stopped
  Quality after;         // the mesh after it
};

struct OptimizeResult {
  const char* lib = "";
  const char* mode = "";  // how the optimizers were called
  OptimizeBenchOptions options;
  uint64_t vertices = 0;          // vertices of the final mesh (see each program)
  uint64_t complex_vertices = 0;  // distinct vertices of its facets and cells
  uint64_t cells = 0;             // tetrahedra in the complex, final mesh
  double refine_cells = kNa;      // the same after refinement (NaN: not counted)
  double refine_seconds = 0;      // wall time of the refinement call
  Quality refine_quality;         // after refinement
  // pre_exude: Tessa's exudation before the perturbation (ExuderOptions::
  // pre_exude); CGAL has none ("off").
  StageResult odt, lloyd, pre_exude, perturb, exude;
  // "ok" (every enabled optimizer ran), "off" (none enabled) or
  // "not_available" (one threw, or the library ran none of them).
  std::string optimize = "off";
  double optimize_seconds = kNa;  // total wall time of the optimization
  DihedralStats quality;          // final mesh
};

inline std::string number_field(const std::string& key, double v, const char* format = "%.6f") {
  std::string s = key + "=";
  if (std::isnan(v)) return s + "na";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return s + buf;
}

// "<prefix>min_dihedral=... <prefix>max_dihedral=... <prefix>share_below_10=...".
inline std::string quality_fields(const std::string& prefix, const Quality& q) {
  return number_field(prefix + "min_dihedral", q.min_dihedral, "%.4f") + " " +
         number_field(prefix + "max_dihedral", q.max_dihedral, "%.4f") + " " +
         number_field(prefix + "share_below_10", q.share_below_10);
}

// One line of space-separated key=value fields; `extra` is appended as is.
// Missing figures are "na"; the stop of a disabled optimizer is "off", of one
// that did not run "not_available".
inline void print_optimize_result(const OptimizeResult& r, const std::string& extra = {}) {
  const OptimizeBenchOptions& o = r.options;
  const CaseCriteria& k = o.criteria;
  char head[512];
  std::snprintf(head, sizeof head,
                "lib=%s case=%s size=%g facet_angle=%g facet_size=%g facet_distance=%g "
                "radius_edge=%g cell_size=%g mode=%s vertices=%llu complex_vertices=%llu "
                "cells=%llu %s refine_seconds=%.6f optimize=%s",
                r.lib, case_name(o.mesh_case), o.size, k.facet_angle, k.facet_size,
                k.facet_distance, k.radius_edge, k.cell_size, r.mode,
                (unsigned long long)r.vertices, (unsigned long long)r.complex_vertices,
                (unsigned long long)r.cells,
                number_field("refine_cells", r.refine_cells, "%.0f").c_str(), r.refine_seconds,
                r.optimize.c_str());
  std::string line = head;
  auto add = [&line](const std::string& fields) {
    line.push_back(' ');
    line.append(fields);
  };
  const std::pair<std::string, const StageResult*> stages[] = {{"odt", &r.odt},
                                                               {"lloyd", &r.lloyd},
                                                               {"pre_exude", &r.pre_exude},
                                                               {"perturb", &r.perturb},
                                                               {"exude", &r.exude}};
  for (const auto& [name, st] : stages) add(number_field(name + "_seconds", st->seconds));
  add(number_field("optimize_seconds", r.optimize_seconds));
  add(quality_fields("", Quality(r.quality)));
  add("histogram=" + r.quality.histogram_field());
  add(quality_fields("refine_", r.refine_quality));
  for (const auto& [name, st] : stages) {
    add(quality_fields(name + "_", st->after));
    add(name + "_stop=" + (!st->enabled ? "off" : st->stop.empty() ? "not_available" : st->stop));
  }
  if (!extra.empty()) add(extra);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

}  // namespace tessa_bench
