// Command line, shapes and output shared by the implicit-domain meshing
// benchmarks (bench/): bench_mesh_implicit (Tessa) and bench_cgal_mesh_implicit
// (CGAL Mesh_3) include this header so that both mesh the same function under
// the same criteria and print the same fields (run_mesh_implicit.sh parses
// them). Header only, standard library only: no Tessa or CGAL types. Timing and
// memory come from bench_points.hpp. The optimization benchmarks
// (bench_optimize.hpp) also take their mesh quality measure from here.
//
// Shapes (f < 0 inside, bounded by a sphere of radius kBoundingRadius about the
// origin, bisection to kRelativeError):
//   sphere  f = x^2 + y^2 + z^2 - 1, the unit ball.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "bench_points.hpp"

namespace tessa_bench {

enum class Shape { sphere };

inline const char* shape_name(Shape s) {
  (void)s;
  return "sphere";
}

inline double shape_function(Shape s, double x, double y, double z) {
  (void)s;
  return x * x + y * y + z * z - 1.0;
}

// The bounding sphere (centre at the origin) and the relative error bound of
// the surface intersections, as in the manual's implicit-function example.
// Both libraries take 1e-3 but relate it to different lengths: CGAL to half
// the diagonal of the sphere's bounding box (2 * sqrt(3) here, an absolute
// bound of 3.5e-3), Tessa to the sphere's radius (2, an absolute bound of
// 2e-3). Both are far below the smallest size benchmarked (0.0125).
constexpr double kBoundingRadius = 2.0;
constexpr double kRelativeError = 1e-3;

struct ImplicitOptions {
  Shape shape = Shape::sphere;
  double size = 0;            // facet_size = cell_size
  double facet_angle = 30;    // degrees
  double radius_edge = 2;     // cell_radius_edge_ratio
  double facet_distance = 0;  // 0: criterion off
  std::string out;            // medit file to write (untimed); empty: none
};

[[noreturn]] inline void mesh_usage(const char* prog, const char* error) {
  if (error) std::fprintf(stderr, "%s: %s\n", prog, error);
  std::fprintf(stderr,
               "usage: %s --shape sphere --size S [--facet-angle A] [--radius-edge R]\n"
               "       [--facet-distance D] [--out file.mesh]\n",
               prog);
  std::exit(error ? 2 : 0);
}

// s as a number: the whole of s, finite, > 0 (>= 0 with allow_zero);
// false otherwise.
inline bool parse_number(const char* s, bool allow_zero, double& v) {
  char* end = nullptr;
  v = std::strtod(s, &end);
  return *s && !*end && (v > 0 || (allow_zero && v == 0)) && v <= 1e300;
}

inline double parse_positive(const char* prog, const char* flag, const char* s) {
  double v = 0;
  if (!parse_number(s, false, v)) {
    const std::string msg =
        std::string("bad value for ") + flag + ": '" + s + "' (a positive number)";
    mesh_usage(prog, msg.c_str());
  }
  return v;
}

inline ImplicitOptions parse_mesh_options(int argc, char** argv) {
  ImplicitOptions o;
  const char* prog = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) mesh_usage(prog, (a + " needs a value").c_str());
      return argv[++i];
    };
    if (a == "--shape") {
      const std::string s = value();
      if (s != "sphere") mesh_usage(prog, ("unknown shape '" + s + "'").c_str());
      o.shape = Shape::sphere;
    } else if (a == "--size") {
      o.size = parse_positive(prog, "--size", value());
    } else if (a == "--facet-angle") {
      o.facet_angle = parse_positive(prog, "--facet-angle", value());
    } else if (a == "--radius-edge") {
      o.radius_edge = parse_positive(prog, "--radius-edge", value());
    } else if (a == "--facet-distance") {
      o.facet_distance = parse_positive(prog, "--facet-distance", value());
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--help" || a == "-h") {
      mesh_usage(prog, nullptr);
    } else {
      mesh_usage(prog, ("unknown argument '" + a + "'").c_str());
    }
  }
  if (o.size == 0) mesh_usage(prog, "--size is required");
  return o;
}

struct ImplicitResult {
  const char* lib = "";
  ImplicitOptions options;
  uint64_t vertices = 0;          // vertices of the mesh (see each program)
  uint64_t complex_vertices = 0;  // distinct vertices of the facets and cells in the complex
  uint64_t facets = 0;            // boundary triangles
  uint64_t cells = 0;             // tetrahedra in the domain
  double seconds = 0;             // wall time of the meshing call
  double cpu_seconds = 0;         // CPU time of the meshing call
  uint64_t rss_before = 0;
  uint64_t peak_rss = 0;
};

// One line of space-separated key=value fields; `extra` is appended as is.
// bytes_per_vertex is the peak RSS growth during meshing over the vertices.
inline void print_mesh_result(const ImplicitResult& r, const std::string& extra = {}) {
  const double vps = r.seconds > 0 ? double(r.vertices) / r.seconds : 0.0;
  const double bpv = r.vertices && r.peak_rss > r.rss_before
                         ? double(r.peak_rss - r.rss_before) / double(r.vertices)
                         : 0.0;
  std::printf(
      "lib=%s shape=%s size=%g facet_angle=%g radius_edge=%g facet_distance=%g "
      "vertices=%llu complex_vertices=%llu facets=%llu cells=%llu seconds=%.6f "
      "cpu_seconds=%.6f vertices_per_second=%.0f rss_before_bytes=%llu peak_rss_bytes=%llu "
      "bytes_per_vertex=%.1f%s%s\n",
      r.lib, shape_name(r.options.shape), r.options.size, r.options.facet_angle,
      r.options.radius_edge, r.options.facet_distance, (unsigned long long)r.vertices,
      (unsigned long long)r.complex_vertices, (unsigned long long)r.facets,
      (unsigned long long)r.cells, r.seconds, r.cpu_seconds, vps, (unsigned long long)r.rss_before,
      (unsigned long long)r.peak_rss, bpv, extra.empty() ? "" : " ", extra.c_str());
  std::fflush(stdout);
}

// Distinct vertices of a mesh's tetrahedra and triangles (arrays of vertex
// indices below n_vertices): a mesh may hold vertices that no element uses.
template <class Tets, class Tris>
uint64_t count_used_vertices(size_t n_vertices, const Tets& tets, const Tris& tris) {
  std::vector<char> used(n_vertices, 0);
  for (const auto& t : tets)
    for (auto v : t) used[v] = 1;
  for (const auto& t : tris)
    for (auto v : t) used[v] = 1;
  return uint64_t(std::count(used.begin(), used.end(), char(1)));
}

// --- tetrahedron quality ----------------------------------------------------
//
// Both programs of a pair measure their meshes with this code, on plain
// coordinates, so that neither needs the other library (nor CGAL's quality
// functions). The formula is the one of Tessa's tet_quality
// (src/optimize/quality.cpp): the corners are taken relative to the first one
// and scaled by a power of two (exact) so that the largest coordinate
// difference lies in [0.5, 1); at edge e, with u and v going from its first
// end to the two other corners, the interior angle is that between e x u and
// e x v, atan2(|e| |det|, (e x u).(e x v)) with det = 6 x the volume, which
// keeps its precision near 0 and 180 degrees. An angle without a face normal,
// and every angle of a tetrahedron with all corners equal or a non-finite
// coordinate, is 0.

using Coords = std::array<double, 3>;

namespace quality_detail {

inline Coords minus(const Coords& a, const Coords& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Coords cross(const Coords& a, const Coords& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Coords& a, const Coords& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}  // namespace quality_detail

// The interior dihedral angles (degrees, in [0, 180]) at the edges (0,1),
// (0,2), (0,3), (1,2), (1,3), (2,3) of the tetrahedron p[0..3].
inline std::array<double, 6> dihedral_angles(const std::array<Coords, 4>& p) {
  using namespace quality_detail;
  std::array<Coords, 4> q{};  // q[0] = 0
  double largest = 0;
  for (int i = 1; i < 4; ++i) {
    q[i] = minus(p[i], p[0]);
    for (double c : q[i]) largest = std::max(largest, std::fabs(c));
  }
  std::array<double, 6> angles{};
  if (!(largest > 0) || !std::isfinite(largest)) return angles;
  int exponent = 0;
  std::frexp(largest, &exponent);
  for (int i = 1; i < 4; ++i)
    for (double& c : q[i]) c = std::ldexp(c, -exponent);
  const double abs_det = std::fabs(dot(q[1], cross(q[2], q[3])));
  constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (int k = 0; k < 6; ++k) {
    const auto& [i, j, a, b] = kEdges[k];
    const Coords e = minus(q[j], q[i]);
    const Coords n1 = cross(e, minus(q[a], q[i])), n2 = cross(e, minus(q[b], q[i]));
    if (dot(n1, n1) == 0 || dot(n2, n2) == 0) continue;  // no face normal: 0
    angles[k] = std::atan2(std::sqrt(dot(e, e)) * abs_det, dot(n1, n2)) * (180 / std::numbers::pi);
  }
  return angles;
}

// Dihedral angles over a set of tetrahedra: extremes over all six angles,
// the tetrahedra whose smallest angle is under 10 degrees, and the histogram
// of all six angles in 18 bins of 10 degrees ([0,10), ..., [170,180]).
struct DihedralStats {
  uint64_t tets = 0;
  uint64_t below_10 = 0;
  double min = 180, max = 0;
  std::array<uint64_t, 18> histogram{};

  void add(const std::array<double, 6>& angles) {
    ++tets;
    const auto [lo, hi] = std::minmax_element(angles.begin(), angles.end());
    min = std::min(min, *lo);
    max = std::max(max, *hi);
    if (*lo < 10) ++below_10;
    for (double a : angles) ++histogram[std::min<size_t>(17, size_t(std::max(0.0, a) / 10))];
  }
  void add(const std::array<Coords, 4>& p) { add(dihedral_angles(p)); }

  double share_below_10() const { return tets ? double(below_10) / double(tets) : 0.0; }

  // The 18 bin counts, comma-separated.
  std::string histogram_field() const {
    std::string s;
    for (size_t i = 0; i < histogram.size(); ++i) {
      if (i) s.push_back(',');
      s.append(std::to_string(histogram[i]));
    }
    return s;
  }
};

}  // namespace tessa_bench
