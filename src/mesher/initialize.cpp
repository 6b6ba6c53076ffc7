// The initialize stage: first vertices and the complex on them.
#include "mesher/initialize.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa::mesher {

using triangulation::kNoVertex;

namespace {

// Enough points for the first complex to see every boundary component; the
// domain adds a few per component (Domain::initial_points).
constexpr int kInitialPoints = 24;
// When those are flat (a domain hardly larger than its sampling, whose few
// crossings the domain thinned to fewer than four points off a plane): ask
// for so many that the sample keeps every crossing it found.
constexpr int kAllPoints = 1 << 14;

// The sampling's cell, for the messages ("" when the domain has none).
std::string cells_of(const Domain& domain) {
  const double h = domain.sampling_resolution();
  return h > 0 ? util::format_number(h) : "";
}

}  // namespace

void initialize_from_domain(MeshComplex& complex, uint64_t seed, RefinementStats& stats,
                            std::span<const InitialPoint> given) {
  const Domain& domain = complex.domain();
  Triangulation& tri = complex.mutable_triangulation();
  triangulation::Context ctx;
  // The caller's points, then the sample's: one bulk insertion.
  std::vector<SurfacePoint> pts;
  const auto insert_all = [&] {
    std::vector<Vec3> xyz;
    xyz.reserve(given.size() + pts.size());
    for (const auto& g : given) xyz.push_back(g.point);
    for (const auto& s : pts) xyz.push_back(s.point);
    return tri.insert_bulk(ctx, xyz, {}, seed);
  };
  const auto restart = [&] {
    tri.clear();
    ctx.reset();
  };
  std::vector<VertexId> ids;
  if (!given.empty()) ids = insert_all();
  const std::string cell = cells_of(domain);
  if (tri.dimension() < 3) {
    restart();
    pts = domain.initial_points(kInitialPoints, seed);
    if (pts.empty() && given.empty())
      throw DomainError(
          "the domain is empty: no boundary point was found in its bounding box (check the "
          "function's sign: it must be negative inside)" +
          (cell.empty() ? std::string()
                        : ", or all its parts are smaller than the sampling grid's cells of " +
                              cell + " (a smaller bounding sphere resolves them)"));
    ids = insert_all();
  }
  if (tri.dimension() < 3) {
    restart();
    pts = domain.initial_points(kAllPoints, seed);
    ids = insert_all();
  }
  if (tri.dimension() < 3) {
    const std::string resolution =
        cell.empty() ? std::string("the domain is smaller than its sampling resolves")
                     : "the domain is hardly larger than the sampling grid's cells of " + cell +
                           " (a smaller bounding sphere resolves it)";
    if (!given.empty())
      throw DomainError(
          "the " + std::to_string(given.size()) + " initial points given and the domain's " +
          std::to_string(pts.size()) +
          " boundary points span no tetrahedron (give four points off a plane): " + resolution);
    throw DomainError("the domain's boundary was found at only " + std::to_string(pts.size()) +
                      (pts.size() == 1  ? " point: "
                       : pts.size() < 4 ? " points: "
                                        : " points, all coplanar: ") +
                      resolution);
  }
  const size_t offered = given.size() + pts.size();
  stats.initial_points += offered;
  stats.user_initial_points += given.size();
  stats.initial_points_merged += offered - tri.number_of_vertices();
  // The sample's first, so that a caller's point at a sample point keeps
  // the caller's dimension and index.
  for (size_t i = 0; i < pts.size(); ++i)
    if (const VertexId v = ids[given.size() + i]; v != kNoVertex)
      complex.set_vertex(v, 2, pts[i].patch);
  for (size_t i = 0; i < given.size(); ++i)
    if (ids[i] != kNoVertex) complex.set_vertex(ids[i], given[i].dimension, given[i].index);
  complex.rebuild();
}

void initialize_from_mesh(MeshComplex& complex, const Mesh& mesh, uint64_t seed,
                          InputWeights weights, const std::string& caller, RefinementStats& stats) {
  if (mesh.vertices.empty()) throw InputError(caller + ": the mesh has no vertices");
  const size_t n = mesh.vertices.size();
  auto check_size = [&](size_t size, const char* name) {
    if (size != 0 && size != n)
      throw InputError(caller + ": the mesh has " + std::to_string(size) + " " + name + " for " +
                       std::to_string(n) + " vertices");
  };
  check_size(mesh.vertex_weight.size(), "vertex weights");
  check_size(mesh.vertex_dimension.size(), "vertex dimensions");
  check_size(mesh.vertex_index.size(), "vertex indices");
  if (mesh.edge_curve.size() != mesh.edges.size())
    throw InputError(caller + ": the mesh has " + std::to_string(mesh.edge_curve.size()) +
                     " edge curves for " + std::to_string(mesh.edges.size()) + " edges");
  for (const auto& e : mesh.edges)
    if (e[0] >= n || e[1] >= n)
      throw InputError(caller + ": an edge of the mesh names vertex " +
                       std::to_string(std::max(e[0], e[1])) + " of " + std::to_string(n));
  std::vector<double> w;
  if (weights == InputWeights::keep) {
    w = mesh.vertex_weight;
  } else {
    stats.weights_reset += size_t(std::count_if(
        mesh.vertex_weight.begin(), mesh.vertex_weight.end(), [](double x) { return x != 0; }));
  }
  Triangulation& tri = complex.mutable_triangulation();
  triangulation::Context ctx;
  const auto ids = tri.insert_bulk(ctx, mesh.vertices, w, seed);
  if (tri.dimension() < 3) throw InputError(caller + ": the mesh's vertices are coplanar");
  stats.initial_points += n;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == kNoVertex) continue;
    complex.set_vertex(ids[i], mesh.vertex_dimension.empty() ? 3 : mesh.vertex_dimension[i],
                       mesh.vertex_index.empty() ? 0 : mesh.vertex_index[i]);
  }
  stats.initial_points_merged += n - tri.number_of_vertices();
  // Curve edges come along when they are edges of the new triangulation
  // (always, for a mesh Tessa made); the others are counted.
  for (size_t e = 0; e < mesh.edges.size(); ++e) {
    const VertexId a = ids[mesh.edges[e][0]], b = ids[mesh.edges[e][1]];
    TetId t;
    int i, j;
    if (a != kNoVertex && b != kNoVertex && a != b && tri.find_edge(ctx, a, b, t, i, j))
      complex.set_curve_edge(a, b, e < mesh.edge_curve.size() ? mesh.edge_curve[e] : 1);
    else
      ++stats.input_edges_dropped;
  }
  complex.rebuild();
}

}  // namespace tessa::mesher
