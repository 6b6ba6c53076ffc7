// make_mesh and refine_mesh: the driver over the named stages of the
// pipeline. Reads top to bottom: check, initialize, protect, refine,
// optimize, extract; each stage timed in the mesh's report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "mesher/initialize.hpp"
#include "mesher/mesh_complex.hpp"
#include "mesher/refiner.hpp"
#include "optimize/mover.hpp"
#include "optimize/optimizers.hpp"
#include "pipeline/checks.hpp"
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"
#include "util/format.hpp"

namespace tessa {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Runs `stage` and adds its duration to `seconds`.
template <class Stage>
void timed(double& seconds, Stage&& stage) {
  const auto t = Clock::now();
  stage();
  seconds += seconds_since(t);
}

void validate_if(bool asked, const mesher::MeshComplex& complex, const char* after) {
  if (!asked) return;
  const auto report = complex.validate();
  if (!report.ok)
    throw InternalError(std::string("invalid mesh complex after ") + after + ": " + report.message);
}

// Corners and curves would be protected here, before refinement (the
// features issue); no domain has them yet, and a domain that reports some
// is refused rather than meshed without them.
void protect(const mesher::MeshComplex& complex) {
  const Features& f = complex.domain().features();
  if (f.empty()) return;
  throw DomainError("the domain has " + std::to_string(f.corners.size()) + " corners and " +
                    std::to_string(f.curves.size()) +
                    " feature curves, and their protection is not built yet");
}

// The refine stage. Within the criteria that guarantee termination (facet
// angle <= 30, radius-edge ratio >= 2 or off) one refinement. Beyond them,
// first the nearest guaranteed criteria, then the asked ones within
// divergence_budget times the vertices that took (MeshOptions); when the
// budget runs out the run stops with not_converging and returns the mesh of
// the guaranteed criteria (the complex is rebuilt from it), rather than
// running for hours or handing back whatever the last insertions left.
StopReason refine(std::unique_ptr<mesher::MeshComplex>& complex, const MeshCriteria& criteria,
                  const MeshOptions& options, RefinementStats& stats) {
  const bool guaranteed = criteria.facet.angle <= 30 && (criteria.cell.radius_edge_ratio == 0 ||
                                                         criteria.cell.radius_edge_ratio >= 2);
  if (guaranteed || options.divergence_budget == 0)
    return mesher::Refiner(*complex, criteria, options).refine(stats);
  const auto t0 = Clock::now();
  MeshCriteria safe = criteria;
  safe.facet.angle = std::min(criteria.facet.angle, 30.0);
  if (safe.cell.radius_edge_ratio > 0) safe.cell.radius_edge_ratio = 2;
  const StopReason first = mesher::Refiner(*complex, safe, options).refine(stats);
  if (first != StopReason::done) return first;
  const Mesh converged = complex->extract();
  const RefinementStats converged_stats = stats;
  MeshOptions bounded = options;
  const double cap =
      std::ceil(options.divergence_budget * double(complex->triangulation().number_of_vertices()));
  const bool budget_binds = options.max_vertices == 0 || cap < double(options.max_vertices);
  if (budget_binds) bounded.max_vertices = size_t(cap);
  if (options.time_limit > 0) {  // what the first part left
    bounded.time_limit = options.time_limit - seconds_since(t0);
    if (bounded.time_limit <= 0) return StopReason::time_limit;
  }
  const StopReason why = mesher::Refiner(*complex, criteria, bounded).refine(stats);
  if (why != StopReason::max_vertices || !budget_binds) return why;
  complex = std::make_unique<mesher::MeshComplex>(complex->domain());
  RefinementStats rebuilt;
  mesher::initialize_from_mesh(*complex, converged, options.seed, mesher::InputWeights::keep,
                               "make_mesh", rebuilt);
  stats = converged_stats;
  return StopReason::not_converging;
}

// The surface of a mesh: its triangles, their vertices (renumbered in order
// of first use by the triangles, then by the curve edges), its curve edges.
void keep_surface(Mesh& m) {
  std::vector<uint32_t> index(m.vertices.size(), UINT32_MAX);
  std::vector<uint32_t> kept;  // old ids, in the new order
  auto use = [&](uint32_t& v) {
    if (index[v] == UINT32_MAX) {
      index[v] = uint32_t(kept.size());
      kept.push_back(v);
    }
    v = index[v];
  };
  for (auto& t : m.triangles)
    for (uint32_t& v : t) use(v);
  for (auto& e : m.edges)
    for (uint32_t& v : e) use(v);
  auto pick = [&](auto& values) {
    std::remove_reference_t<decltype(values)> out;
    out.reserve(kept.size());
    for (uint32_t v : kept) out.push_back(values[v]);
    values = std::move(out);
  };
  pick(m.vertices);
  pick(m.vertex_weight);
  pick(m.vertex_dimension);
  pick(m.vertex_index);
  m.tetrahedra.clear();
  m.tetrahedron_subdomain.clear();
}

Mesh run(const Domain& domain, const MeshCriteria& asked, const MeshOptions& options,
         const Mesh* start) {
  MeshCriteria criteria = asked;
  if (options.surface_only) criteria.cell = CellCriteria{};
  const auto t0 = Clock::now();
  pipeline::check_criteria(criteria);
  pipeline::check_criteria_for(criteria, domain);
  pipeline::check_options(options);
  const std::vector<InitialPoint> given =
      pipeline::check_initial_points(options, domain, /*refining=*/start != nullptr);

  auto complex = std::make_unique<mesher::MeshComplex>(domain);
  RefinementStats stats;
  StageTimes times;
  timed(times.initialize, [&] {
    if (start)
      mesher::initialize_from_mesh(*complex, *start, options.seed, mesher::InputWeights::reset,
                                   "refine_mesh", stats);
    else
      mesher::initialize_from_domain(*complex, options.seed, stats, given);
  });
  timed(times.protect, [&] { protect(*complex); });
  StopReason why = StopReason::done;
  timed(times.refine, [&] { why = refine(complex, criteria, options, stats); });
  stats.subdomain_queries = complex->oracle_counts().subdomain;
  stats.intersect_queries = complex->oracle_counts().intersect;
  validate_if(options.validate, *complex, "refinement");

  std::vector<OptimizerReport> reports;
  if (why != StopReason::cancelled && !options.surface_only) {
    timed(times.optimize, [&] {
      optimize::Mover mover(*complex);
      optimize::run_optimizers(mover, options.optimize, options.seed, options.progress, reports);
    });
    validate_if(options.validate, *complex, "optimization");
  }

  Mesh mesh;
  timed(times.extract, [&] { mesh = complex->extract(); });
  // Refinement ends "done" on an empty complex when no tetrahedron of the
  // first triangulation had its circumcentre inside (a part thinner than
  // its sample) and none was seen later: an error, never an empty mesh.
  if (options.surface_only) {
    keep_surface(mesh);
    if (why == StopReason::done && mesh.triangles.empty())
      throw DomainError(
          "no facet of the mesh is on the domain's surfaces: its parts are smaller "
          "than its initial points resolve");
  } else if (why == StopReason::done && mesh.tetrahedra.empty()) {
    const double h = domain.sampling_resolution();
    throw DomainError(
        "no tetrahedron of the mesh is inside the domain: its parts are thinner than its "
        "boundary sample resolves" +
        (h > 0 ? " (the sampling grid's cells are " + util::format_number(h) + ")"
               : std::string()));
  }
  mesh.stop_reason = why;
  mesh.refinement = stats;
  if (start) mesh.optimization = start->optimization;
  mesh.optimization.insert(mesh.optimization.end(), reports.begin(), reports.end());
  times.total = seconds_since(t0);
  mesh.times = times;
  return mesh;
}

}  // namespace

Mesh make_mesh(const Domain& domain, const MeshCriteria& criteria, const MeshOptions& options) {
  return run(domain, criteria, options, nullptr);
}

void refine_mesh(Mesh& mesh, const Domain& domain, const MeshCriteria& criteria,
                 const MeshOptions& options) {
  mesh = run(domain, criteria, options, &mesh);
}

}  // namespace tessa
