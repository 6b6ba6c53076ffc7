// What the commands print (CLI layer). The summary, the JSON report and the
// shape list go to stdout, so that they can be piped; warnings, notes, the
// optimizer lines and the progress line go to stderr.
#include "report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "tessa/io.hpp"
#include "tessa/shapes.hpp"

namespace tessa::cli {

void print_shape_list() {
  for (const Shape& s : builtin_shapes())
    std::printf("%-14s %s\n", s.name.c_str(), s.description.c_str());
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "tessa: warning: %s\n", w.c_str());
}

ProgressCallback terminal_progress() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](const char* stage, size_t vertices, double) {
    std::fprintf(stderr, "\r%s: %zu vertices", stage, vertices);
    return true;
  };
}

void clear_terminal_progress() {
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\r\033[K");
}

void print_stopped_early(const Mesh& mesh) {
  if (mesh.stop_reason == StopReason::not_converging) {
    std::fprintf(stderr,
                 "tessa: stopped early: not_converging (refinement towards a facet angle over 30 "
                 "or a radius-edge ratio under 2 ran out of its budget; the mesh meets facet "
                 "angle 30 and ratio 2 instead)\n");
    return;
  }
  if (mesh.stop_reason != StopReason::done)
    std::fprintf(stderr, "tessa: stopped early: %s (the mesh does not meet every criterion)\n",
                 to_string(mesh.stop_reason));
}

void print_refinement_losses(const Mesh& mesh) {
  const RefinementStats& r = mesh.refinement;
  const size_t lost = r.duplicate_facet_centres + r.duplicate_cell_centres + r.hidden_points;
  if (lost == 0 && r.hidden_vertices == 0) return;
  std::fprintf(stderr,
               "tessa: refinement: %zu refinement points not inserted (%zu facet centres and %zu "
               "cell centres at existing vertices, %zu hidden by weights; their elements stay "
               "as they are), %zu vertices hidden\n",
               lost, r.duplicate_facet_centres, r.duplicate_cell_centres, r.hidden_points,
               r.hidden_vertices);
}

void print_unseen_parts(const Mesh& mesh) {
  const size_t n = mesh.refinement.unseen_vertices;
  if (n == 0) return;
  std::fprintf(stderr,
               "tessa: refinement: %zu surface vertices are on no surface triangle: a part of "
               "the domain thinner than the criteria resolve is meshed in pieces or not at all "
               "(a smaller --facet-size and --facet-distance resolve it)\n",
               n);
}

void print_optimizer_reports(const Mesh& mesh) {
  for (const OptimizerReport& r : mesh.optimization) {
    const bool smoother = r.name == "odt" || r.name == "lloyd";
    const std::string iterations = smoother ? std::to_string(r.iterations) + " iterations, " : "";
    const std::string inserted =
        r.inserted > 0 ? ", " + std::to_string(r.inserted) + " vertices inserted" : "";
    std::fprintf(stderr,
                 "tessa: %s: stopped: %s (%.2f s, %s%zu moves%s, min dihedral %.1f -> %.1f deg)\n",
                 r.name.c_str(), to_string(r.stop), r.seconds, iterations.c_str(), r.moves,
                 inserted.c_str(), r.min_dihedral_before, r.min_dihedral_after);
  }
}

void print_summary(const Mesh& mesh, const std::string& output, bool stats, bool refined,
                   const std::vector<TriangleSurface>& surfaces) {
  std::optional<SurfaceDistance> distance;
  double diagonal = 1;
  if (!surfaces.empty() && !mesh.triangles.empty()) {
    const TriangleSurface all = join_surfaces(surfaces);
    Vec3 lo = all.points.empty() ? Vec3{} : all.points[0], hi = lo;
    for (const Vec3& p : all.points) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    // Corners and centroids only: the report's figure at a third of the
    // default sampling's cost (meshcheck.py --surface samples more).
    distance = surface_distance(mesh, all, 1);
    diagonal = norm(hi - lo);
  }
  if (stats) {
    std::printf("%s\n", stats_json(mesh, distance ? &*distance : nullptr, diagonal).c_str());
    return;
  }
  const QualityReport q = quality(mesh);
  std::printf("wrote %s: %zu vertices, %zu tetrahedra, %zu surface triangles\n", output.c_str(),
              q.vertices, q.tetrahedra, q.surface_triangles);
  if (q.tetrahedra > 0) {
    std::printf("dihedral angles %.2f .. %.2f degrees, radius-edge ratio max %.3f mean %.3f\n",
                q.dihedral_min, q.dihedral_max, q.radius_edge_max, q.radius_edge_mean);
  } else {
    std::printf("a surface mesh: no tetrahedra, so no dihedral angles\n");
  }
  if (refined) {
    std::printf("refinement %.3f s, optimization %.3f s, total %.3f s (%s)\n", mesh.times.refine,
                mesh.times.optimize, mesh.times.total, to_string(mesh.stop_reason));
  } else {
    std::printf("optimization %.3f s, total %.3f s\n", mesh.times.optimize, mesh.times.total);
  }
  if (distance) {
    std::printf(
        "distance to the input: Hausdorff %.4g (%.3g of its box diagonal; mesh to input %.4g, "
        "input to mesh %.4g)\n",
        distance->hausdorff(), distance->hausdorff() / diagonal, distance->mesh_to_surface,
        distance->surface_to_mesh);
  }
}

}  // namespace tessa::cli
