// Command line, voxel look-ups and output shared by the image-domain meshing
// benchmarks (bench/): bench_mesh_image (Tessa's labeled and gray image
// domains) and bench_cgal_mesh_image (CGAL Mesh_3's Labeled_mesh_domain_3
// made by create_labeled_image_mesh_domain or create_gray_image_mesh_domain)
// include this header so that both mesh the same image file under the same
// criteria, judge their meshes against its voxels the same way and print the
// same fields (run_mesh_image.sh parses them). Header only, standard library
// only: no Tessa or CGAL types. Timing and memory come from bench_points.hpp,
// the dihedral measure from bench_implicit.hpp and the "na" fields from
// bench_optimize.hpp (through bench_polyhedral.hpp, whose file-name helper
// serves here too).
//
//   --input F.inr[.gz] --facet-size S [--gray --iso V [--value-outside W]]
//   [--facet-angle 30] [--facet-distance D] [--radius-edge 3] [--cell-size C]
//   [--no-optimize] [--out file.mesh]
//
// Without --gray the image is labeled: every voxel value is a subdomain and
// 0 is outside. With --gray the domain is where the trilinear interpolation
// of the voxel values is above V (both libraries' default side), W outside
// the image (default 0). A facet distance or cell size of 0 (the default) is
// no criterion.
//
// Label agreement (label_agreement=, the share of the mesh's tetrahedra that
// agree with the image at their centroid): for a labeled image, the tet's
// subdomain equals the value of the voxel whose centre is nearest to the
// centroid (0 beyond the image); for a gray image (every tet is inside), the
// trilinear interpolation of the voxel values at the centroid, value_outside
// for the corners beyond the image, is above the iso value. Both programs
// compute it from their own output with the code below and the geometry
// their library read from the file (spacing, origin, orientation).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>

#include "bench_polyhedral.hpp"

namespace tessa_bench {

struct ImageOptions {
  std::string input;          // .inr or .inr.gz (both libraries read it)
  bool gray = false;          // false: labeled
  double iso = kNa;           // gray only (required there)
  double value_outside = 0;   // gray only
  double facet_angle = 30;    // degrees (the manual's image examples)
  double facet_size = 0;      // required
  double facet_distance = 0;  // 0: criterion off
  double radius_edge = 3;     // cell_radius_edge_ratio
  double cell_size = 0;       // 0: criterion off
  bool optimize = true;       // false: refinement only
  std::string out;            // medit file of the final mesh (untimed); empty: none
};

[[noreturn]] inline void image_usage(const char* prog, const char* error) {
  if (error) std::fprintf(stderr, "%s: %s\n", prog, error);
  std::fprintf(stderr,
               "usage: %s --input F.inr[.gz] --facet-size S [--gray --iso V [--value-outside W]]\n"
               "       [--facet-angle A] [--facet-distance D] [--radius-edge R] [--cell-size C]\n"
               "       [--no-optimize] [--out file.mesh]\n",
               prog);
  std::exit(error ? 2 : 0);
}

// s as a finite number of any sign (the whole of s); false otherwise.
inline bool parse_finite(const char* s, double& v) {
  char* end = nullptr;
  v = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(v);
}

inline ImageOptions parse_image_options(int argc, char** argv) {
  ImageOptions o;
  const char* prog = argv[0];
  bool outside_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) image_usage(prog, (a + " needs a value").c_str());
      return argv[++i];
    };
    auto bad = [&](const char* s) {
      image_usage(prog, ("bad value for " + a + ": '" + s + "'").c_str());
    };
    // A number > 0, or >= 0 with allow_zero (0: the criterion is off).
    auto number = [&](bool allow_zero) {
      const char* s = value();
      double v = 0;
      if (!parse_number(s, allow_zero, v)) bad(s);
      return v;
    };
    auto finite = [&]() {
      const char* s = value();
      double v = 0;
      if (!parse_finite(s, v)) bad(s);
      return v;
    };
    if (a == "--input") {
      o.input = value();
    } else if (a == "--gray") {
      o.gray = true;
    } else if (a == "--iso") {
      o.iso = finite();
    } else if (a == "--value-outside") {
      o.value_outside = finite();
      outside_set = true;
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
      image_usage(prog, nullptr);
    } else {
      image_usage(prog, ("unknown argument '" + a + "'").c_str());
    }
  }
  if (o.input.empty()) image_usage(prog, "--input is required");
  if (o.facet_size == 0) image_usage(prog, "--facet-size is required");
  if (o.gray && std::isnan(o.iso)) image_usage(prog, "--gray needs --iso");
  if (!o.gray && (!std::isnan(o.iso) || outside_set))
    image_usage(prog, "--iso and --value-outside need --gray");
  return o;
}

// --- voxels -----------------------------------------------------------------

// Where the voxels are: voxel (i, j, k) has its centre at
// origin + direction * (i spacing[0], j spacing[1], k spacing[2]) (direction
// a rotation, row-major; its columns are the image axes), the convention of
// both libraries (CGAL: origin = (tx, ty, tz), no rotation).
struct VoxelGrid {
  std::array<size_t, 3> dims{0, 0, 0};
  Coords spacing{1, 1, 1};
  Coords origin{0, 0, 0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};

  size_t index(size_t i, size_t j, size_t k) const { return i + dims[0] * (j + dims[1] * k); }

  // The fractional voxel indices of world point p: direction^T (p - origin)
  // / spacing (the transpose inverts a rotation).
  Coords voxel_coords(const Coords& p) const {
    const Coords d{p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
    Coords u{};
    for (int a = 0; a < 3; ++a)
      u[a] = (direction[a] * d[0] + direction[3 + a] * d[1] + direction[6 + a] * d[2]) / spacing[a];
    return u;
  }

  // The voxel whose centre is nearest to p; false when p lies beyond the
  // image's voxels (more than half a voxel outside the outer centres).
  bool nearest_voxel(const Coords& p, size_t& voxel) const {
    const Coords u = voxel_coords(p);
    std::array<size_t, 3> ijk{};
    for (int a = 0; a < 3; ++a) {
      const double r = std::floor(u[a] + 0.5);
      if (!(r >= 0 && r < double(dims[a]))) return false;
      ijk[a] = size_t(r);
    }
    voxel = index(ijk[0], ijk[1], ijk[2]);
    return true;
  }

  // The trilinear interpolation at p of value(voxel), a corner beyond the
  // image counting as `outside`.
  template <class Value>
  double trilinear(const Coords& p, Value&& value, double outside) const {
    const Coords u = voxel_coords(p);
    std::array<double, 3> base{}, t{};
    for (int a = 0; a < 3; ++a) {
      base[a] = std::floor(u[a]);
      t[a] = u[a] - base[a];
    }
    double sum = 0;
    for (int corner = 0; corner < 8; ++corner) {
      double w = 1;
      bool inside = true;
      std::array<size_t, 3> ijk{};
      for (int a = 0; a < 3; ++a) {
        const int bit = (corner >> a) & 1;
        w *= bit ? t[a] : 1 - t[a];
        const double c = base[a] + bit;
        inside = inside && c >= 0 && c < double(dims[a]);
        if (inside) ijk[a] = size_t(c);
      }
      if (w == 0) continue;
      sum += w * (inside ? double(value(index(ijk[0], ijk[1], ijk[2]))) : outside);
    }
    return sum;
  }
};

// The distinct values of the voxels, as integers (a labeled image's labels,
// 0 included when present).
template <class Value>
std::set<int64_t> voxel_labels(const VoxelGrid& grid, Value&& value) {
  std::set<int64_t> labels;
  const size_t n = grid.dims[0] * grid.dims[1] * grid.dims[2];
  for (size_t v = 0; v < n; ++v) labels.insert(int64_t(std::llround(double(value(v)))));
  return labels;
}

// Label agreement and the labels of the mesh (see the top).
struct LabelAgreement {
  uint64_t tets = 0, agree = 0;
  std::map<int64_t, uint64_t> mesh_labels;  // subdomain -> its tetrahedra

  // Labeled image: `label`, the tet's subdomain, against the nearest voxel.
  template <class Value>
  void add_labeled(const VoxelGrid& grid, Value&& value, int64_t label,
                   const std::array<Coords, 4>& p) {
    const Coords c = centroid(p);
    size_t voxel = 0;
    const int64_t image_label =
        grid.nearest_voxel(c, voxel) ? int64_t(std::llround(double(value(voxel)))) : 0;
    count(label, image_label == label);
  }

  // Gray image: the trilinear value at the centroid above iso.
  template <class Value>
  void add_gray(const VoxelGrid& grid, Value&& value, double iso, double outside, int64_t label,
                const std::array<Coords, 4>& p) {
    count(label, grid.trilinear(centroid(p), value, outside) > iso);
  }

  double share() const { return tets ? double(agree) / double(tets) : kNa; }

 private:
  static Coords centroid(const std::array<Coords, 4>& p) {
    Coords c{};
    for (const Coords& q : p)
      for (int a = 0; a < 3; ++a) c[a] += q[a];
    for (double& x : c) x *= 0.25;
    return c;
  }
  void count(int64_t label, bool ok) {
    ++tets;
    agree += ok;
    ++mesh_labels[label];
  }
};

// "1,2,3,127" ("none" when empty).
inline std::string join_labels(const std::set<int64_t>& labels) {
  std::string s;
  for (int64_t l : labels) {
    if (!s.empty()) s.push_back(',');
    s += std::to_string(l);
  }
  return s.empty() ? "none" : s;
}

// --- output -----------------------------------------------------------------

struct ImageResult {
  const char* lib = "";
  ImageOptions options;
  VoxelGrid grid;
  std::string word_type;            // the voxels' type as the library read it
  double read_seconds = 0;          // reading the file (untimed in the ratios)
  double domain_seconds = 0;        // building the domain (untimed in the ratios)
  std::set<int64_t> subdomains;     // the image's labels but 0 (gray: {1})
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
  LabelAgreement agreement;
  uint64_t rss_before = 0;
  uint64_t refine_peak_rss = 0;  // peak RSS when refinement ended (0: not apart)
  uint64_t peak_rss = 0;         // peak RSS when the optimization ended
};

// One line of space-separated key=value fields; `extra` is appended as is.
// vertices_per_second = refine_vertices / refine_seconds; bytes_per_vertex is
// the peak RSS growth over the whole meshing (refinement and optimization)
// divided by the final vertices. labels= says how the mesh's subdomains
// compare with the image's: "exact" (the same set of values), "subset"
// (image values only, some missing) or "foreign" (a subdomain that is no
// value of the image).
inline void print_image_result(const ImageResult& r, const std::string& extra = {}) {
  const ImageOptions& o = r.options;
  const double vps = r.refine_seconds > 0 ? double(r.refine_vertices) / r.refine_seconds : 0.0;
  auto growth = [&](uint64_t peak, uint64_t n) {
    return n && peak > r.rss_before ? double(peak - r.rss_before) / double(n) : kNa;
  };
  std::set<int64_t> mesh_labels;
  for (const auto& [label, n] : r.agreement.mesh_labels) mesh_labels.insert(label);
  const bool foreign = !std::includes(r.subdomains.begin(), r.subdomains.end(), mesh_labels.begin(),
                                      mesh_labels.end());
  const char* labels = foreign ? "foreign" : mesh_labels == r.subdomains ? "exact" : "subset";
  char head[1024];
  std::snprintf(head, sizeof head,
                "lib=%s input=%s kind=%s dims=%zux%zux%zu spacing=%g,%g,%g origin=%g,%g,%g word=%s "
                "facet_angle=%g facet_size=%g facet_distance=%g radius_edge=%g cell_size=%g "
                "read_seconds=%.6f domain_seconds=%.6f refine_vertices=%llu refine_seconds=%.6f",
                r.lib, base_name(o.input).c_str(), o.gray ? "gray" : "labeled", r.grid.dims[0],
                r.grid.dims[1], r.grid.dims[2], r.grid.spacing[0], r.grid.spacing[1],
                r.grid.spacing[2], r.grid.origin[0], r.grid.origin[1], r.grid.origin[2],
                r.word_type.c_str(), o.facet_angle, o.facet_size, o.facet_distance, o.radius_edge,
                o.cell_size, r.read_seconds, r.domain_seconds,
                (unsigned long long)r.refine_vertices, r.refine_seconds);
  std::string line = head;
  auto add = [&line](const std::string& fields) {
    line.push_back(' ');
    line.append(fields);
  };
  if (o.gray) {
    add(number_field("iso", o.iso, "%g"));
    add(number_field("value_outside", o.value_outside, "%g"));
  }
  add(number_field("refine_cpu_seconds", r.refine_cpu_seconds));
  add(number_field("vertices_per_second", vps, "%.0f"));
  char counts[256];
  std::snprintf(counts, sizeof counts,
                "optimize=%s vertices=%llu complex_vertices=%llu facets=%llu cells=%llu",
                r.optimize.c_str(), (unsigned long long)r.vertices,
                (unsigned long long)r.complex_vertices, (unsigned long long)r.facets,
                (unsigned long long)r.cells);
  add(counts);
  add(number_field("pre_exude_seconds", r.pre_exude_seconds));
  add(number_field("perturb_seconds", r.perturb_seconds));
  add(number_field("exude_seconds", r.exude_seconds));
  add(number_field("optimize_seconds", r.optimize_seconds));
  add("perturb_stop=" + r.perturb_stop + " exude_stop=" + r.exude_stop);
  add(quality_fields("", Quality(r.quality)));
  add(quality_fields("refine_", r.refine_quality));
  add("histogram=" + r.quality.histogram_field());
  add(number_field("label_agreement", r.agreement.share()));
  add(std::string("labels=") + labels);
  add("mesh_labels=" + join_labels(mesh_labels));
  add("image_labels=" + join_labels(r.subdomains));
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
