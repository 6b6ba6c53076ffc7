// The quality report of a finished mesh and its JSON form (io layer; printed by
// `tessa --stats`, returned by the Python module), and the names of the stop
// reasons.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geometry/predicates.hpp"
#include "io/output.hpp"
#include "optimize/quality.hpp"
#include "tessa/io.hpp"
#include "tessa/mesh.hpp"

namespace tessa {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::done:
      return "done";
    case StopReason::max_vertices:
      return "max_vertices";
    case StopReason::time_limit:
      return "time_limit";
    case StopReason::cancelled:
      return "cancelled";
    case StopReason::not_converging:
      return "not_converging";
  }
  return "unknown";
}

const char* to_string(OptimizeStop r) {
  switch (r) {
    case OptimizeStop::bound_reached:
      return "bound_reached";
    case OptimizeStop::time_limit:
      return "time_limit";
    case OptimizeStop::converged:
      return "converged";
    case OptimizeStop::iteration_limit:
      return "iteration_limit";
    case OptimizeStop::cannot_improve:
      return "cannot_improve";
    case OptimizeStop::cancelled:
      return "cancelled";
  }
  return "unknown";
}

QualityReport quality(const Mesh& mesh) {
  io::check_mesh(mesh, "quality report", /*require_finite=*/false);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  QualityReport r;
  r.vertices = mesh.vertices.size();
  r.tetrahedra = mesh.tetrahedra.size();
  r.surface_triangles = mesh.triangles.size();
  if (mesh.tetrahedra.empty()) {
    r.dihedral_min = r.dihedral_max = r.radius_edge_max = r.radius_edge_mean = kNaN;
    return r;
  }
  r.dihedral_min = kInfinity;
  r.dihedral_max = -kInfinity;
  r.radius_edge_max = 0;
  double ratio_sum = 0;
  size_t finite_ratios = 0, below_10 = 0;
  for (const auto& t : mesh.tetrahedra) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]],
               &d = mesh.vertices[t[3]];
    const optimize::TetQuality q = optimize::tet_quality(a, b, c, d);
    r.dihedral_min = std::min(r.dihedral_min, q.min_dihedral);
    r.dihedral_max = std::max(r.dihedral_max, q.max_dihedral);
    if (q.min_dihedral < 10) ++below_10;
    for (double angle : q.dihedral) {
      const size_t bin = std::min(size_t(angle / 10), r.dihedral_histogram.size() - 1);
      ++r.dihedral_histogram[bin];
    }
    r.radius_edge_max = std::max(r.radius_edge_max, q.radius_edge);
    if (std::isfinite(q.radius_edge)) {
      ratio_sum += q.radius_edge;
      ++finite_ratios;
    }
    const int orientation = geometry::orient3d(a, b, c, d);
    if (orientation < 0) ++r.inverted_tetrahedra;
    if (orientation == 0) ++r.flat_tetrahedra;
  }
  r.radius_edge_mean = finite_ratios ? ratio_sum / double(finite_ratios) : kNaN;
  r.share_dihedral_below_10 = double(below_10) / double(mesh.tetrahedra.size());
  return r;
}

namespace {

// Builds one JSON object, one member per line; numbers in shortest
// round-trip form, null when not finite.
class JsonWriter {
 public:
  JsonWriter() { text_ = "{"; }

  JsonWriter& number(const char* key, double value) {
    open(key);
    append(value);
    return *this;
  }
  JsonWriter& count(const char* key, size_t value) {
    open(key);
    text_ += std::to_string(value);
    return *this;
  }
  JsonWriter& string(const char* key, const char* value) {  // value: no escapes needed
    open(key);
    (text_ += '"') += value;
    text_ += '"';
    return *this;
  }
  template <class Range>
  JsonWriter& counts(const char* key, const Range& values) {
    open(key);
    text_ += '[';
    bool first = true;
    for (size_t v : values) {
      if (!first) text_ += ", ";
      first = false;
      text_ += std::to_string(v);
    }
    text_ += ']';
    return *this;
  }
  JsonWriter& label_counts(const char* key, const std::map<int32_t, size_t>& values) {
    open(key);
    text_ += '{';
    bool first = true;
    for (const auto& [label, n] : values) {
      if (!first) text_ += ", ";
      first = false;
      text_ += '"' + std::to_string(label) + "\": " + std::to_string(n);
    }
    text_ += '}';
    return *this;
  }
  // An object of named counts, on one line.
  JsonWriter& count_object(const char* key,
                           std::initializer_list<std::pair<const char*, uint64_t>> values) {
    open(key);
    text_ += '{';
    bool first = true;
    for (const auto& [name, n] : values) {
      if (!first) text_ += ", ";
      first = false;
      ((text_ += '"') += name) += "\": " + std::to_string(n);
    }
    text_ += '}';
    return *this;
  }
  // An object of named numbers, on one line.
  JsonWriter& number_object(const char* key,
                            std::initializer_list<std::pair<const char*, double>> values) {
    open(key);
    text_ += '{';
    bool first = true;
    for (const auto& [name, v] : values) {
      if (!first) text_ += ", ";
      first = false;
      ((text_ += '"') += name) += "\": ";
      append(v);
    }
    text_ += '}';
    return *this;
  }
  // An array of one object per optimizer report, each on one line.
  JsonWriter& reports(const char* key, const std::vector<OptimizerReport>& values) {
    open(key);
    text_ += '[';
    for (size_t i = 0; i < values.size(); ++i) {
      const OptimizerReport& r = values[i];
      text_ += i == 0 ? "\n    {\"name\": " : ",\n    {\"name\": ";
      append(r.name);
      text_ += ", \"stop\": ";
      append(to_string(r.stop));
      text_ += ", \"seconds\": ";
      append(r.seconds);
      text_ += ", \"iterations\": " + std::to_string(r.iterations);
      text_ += ", \"moves\": " + std::to_string(r.moves);
      text_ += ", \"inserted\": " + std::to_string(r.inserted);
      text_ += ", \"min_dihedral_before\": ";
      append(r.min_dihedral_before);
      text_ += ", \"min_dihedral_after\": ";
      append(r.min_dihedral_after);
      text_ += '}';
    }
    text_ += values.empty() ? "]" : "\n  ]";
    return *this;
  }
  std::string finish() { return std::move(text_) + "\n}"; }

 private:
  void open(const char* key) {
    text_ += first_ ? "\n  \"" : ",\n  \"";
    first_ = false;
    (text_ += key) += "\": ";
  }
  void append(double value) {
    if (!std::isfinite(value)) {
      text_ += "null";
      return;
    }
    char buf[32];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, value).ptr);
  }
  // A JSON string: quotes, backslashes and control characters escaped.
  void append(std::string_view value) {
    text_ += '"';
    for (const char c : value) {
      if (c == '"' || c == '\\') {
        (text_ += '\\') += c;
      } else if (c == '\n') {
        text_ += "\\n";
      } else if (c == '\t') {
        text_ += "\\t";
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(c));
        text_ += buf;
      } else {
        text_ += c;
      }
    }
    text_ += '"';
  }

  std::string text_;
  bool first_ = true;
};

}  // namespace

std::string stats_json(const Mesh& mesh, const SurfaceDistance* distance, double diagonal) {
  const QualityReport q = quality(mesh);
  const RefinementStats& r = mesh.refinement;
  size_t boundary = 0;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) boundary += io::is_boundary_triangle(mesh, i);
  double volume = 0;
  for (const auto& t : mesh.tetrahedra) {
    volume += optimize::signed_volume(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]],
                                      mesh.vertices[t[3]]);
  }
  std::map<int32_t, size_t> subdomains, patches;
  for (int32_t s : mesh.tetrahedron_subdomain) ++subdomains[s];
  for (int32_t p : mesh.triangle_patch) ++patches[p];

  JsonWriter json;
  json.count("vertices", q.vertices)
      .count("tetrahedra", q.tetrahedra)
      .count("surface_triangles", q.surface_triangles)
      .count("boundary_triangles", boundary)
      .count("interface_triangles", q.surface_triangles - boundary)
      .number("dihedral_min", q.dihedral_min)
      .number("dihedral_max", q.dihedral_max)
      .number("radius_edge_max", q.radius_edge_max)
      .number("radius_edge_mean", q.radius_edge_mean)
      .number("share_dihedral_below_10", q.share_dihedral_below_10)
      .counts("dihedral_histogram", q.dihedral_histogram)
      .count("inverted_tetrahedra", q.inverted_tetrahedra)
      .count("flat_tetrahedra", q.flat_tetrahedra)
      .number("volume", volume)
      .count("curve_edges", mesh.edges.size())
      .count("corners", io::corners(mesh).size())
      .string("stop_reason", to_string(mesh.stop_reason))
      .number("initialize_seconds", mesh.times.initialize)
      .number("protect_seconds", mesh.times.protect)
      .number("refine_seconds", mesh.times.refine)
      .number("optimize_seconds", mesh.times.optimize)
      .number("extract_seconds", mesh.times.extract)
      .number("total_seconds", mesh.times.total)
      .count_object("refinement", {{"initial_points", r.initial_points},
                                   {"initial_points_merged", r.initial_points_merged},
                                   {"user_initial_points", r.user_initial_points},
                                   {"facet_centres", r.facet_centres},
                                   {"cell_centres", r.cell_centres},
                                   {"encroachment_refusals", r.encroachment_refusals},
                                   {"forced_cell_centres", r.forced_cell_centres},
                                   {"duplicate_facet_centres", r.duplicate_facet_centres},
                                   {"duplicate_cell_centres", r.duplicate_cell_centres},
                                   {"hidden_points", r.hidden_points},
                                   {"hidden_vertices", r.hidden_vertices},
                                   {"weights_reset", r.weights_reset},
                                   {"input_edges_dropped", r.input_edges_dropped},
                                   {"unseen_part_seeds", r.unseen_part_seeds},
                                   {"unseen_vertices", r.unseen_vertices},
                                   {"subdomain_queries", r.subdomain_queries},
                                   {"intersect_queries", r.intersect_queries}})
      .reports("optimizers", mesh.optimization)
      .label_counts("subdomains", subdomains)
      .label_counts("patches", patches);
  if (distance) {
    json.number_object("surface_distance",
                       {{"hausdorff", distance->hausdorff()},
                        {"mesh_to_surface", distance->mesh_to_surface},
                        {"surface_to_mesh", distance->surface_to_mesh},
                        {"mean_mesh_to_surface", distance->mean_mesh_to_surface},
                        {"hausdorff_relative", distance->hausdorff() / diagonal}});
  }
  return json.finish();
}

}  // namespace tessa
