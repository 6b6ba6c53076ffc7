// make_mesh and refine_mesh: the driver over the named stages. Reads top to
// bottom: check criteria, initialize, refine, optimize, extract; each stage
// timed. (It sits in the optimize layer, the highest one it calls.)
#include <chrono>

#include "mesher/refiner.hpp"
#include "optimize/optimizers.hpp"
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"

namespace tessa {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

Mesh run(const Domain& domain, const MeshCriteria& criteria, const MeshOptions& options,
         const Mesh* start) {
  const auto t0 = std::chrono::steady_clock::now();
  check_criteria(criteria);
  const OptimizeOptions& opt = options.optimize;
  if (opt.odt.enabled) optimize::check_options(opt.odt, "odt");
  if (opt.lloyd.enabled) optimize::check_options(opt.lloyd, "lloyd");
  if (opt.perturb.enabled) optimize::check_options(opt.perturb);
  if (opt.exude.enabled) optimize::check_options(opt.exude);
  mesher::Refiner refiner(domain, criteria, options);
  StageTimes times;
  auto t = std::chrono::steady_clock::now();
  if (start)
    refiner.initialize_from(*start);
  else
    refiner.initialize();
  times.initialize = seconds_since(t);
  t = std::chrono::steady_clock::now();
  const StopReason why = refiner.refine();
  times.refine = seconds_since(t);
  if (options.validate) {
    const auto report = refiner.triangulation().validate();
    if (!report.ok)
      throw InternalError("invalid triangulation after refinement: " + report.message);
  }
  std::vector<OptimizerReport> reports;
  if (why != StopReason::cancelled) {
    t = std::chrono::steady_clock::now();
    optimize::Mover mover(refiner);
    optimize::run_optimizers(mover, opt, options.seed, options.progress, reports);
    times.optimize = seconds_since(t);
    if (options.validate) {
      const auto report = refiner.triangulation().validate();
      if (!report.ok)
        throw InternalError("invalid triangulation after optimization: " + report.message);
    }
  }
  Mesh mesh = refiner.extract();
  mesh.stop_reason = why;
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
