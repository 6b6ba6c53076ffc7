// The optimizers as functions of their own, on a Mesh (public API): check,
// rebuild the complex from the mesh's vertices (weights kept), optimize,
// extract.
#include <chrono>

#include "mesher/initialize.hpp"
#include "mesher/mesh_complex.hpp"
#include "optimize/mover.hpp"
#include "optimize/optimizers.hpp"
#include "pipeline/checks.hpp"
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"

namespace tessa {

namespace {

template <class Run>
void on_complex(Mesh& mesh, const Domain& domain, uint64_t seed, const char* caller, Run&& run) {
  const auto t0 = std::chrono::steady_clock::now();
  mesher::MeshComplex complex(domain);
  RefinementStats initial;
  mesher::initialize_from_mesh(complex, mesh, seed, mesher::InputWeights::keep, caller, initial);
  std::vector<OptimizerReport> reports;
  {
    optimize::Mover mover(complex);
    run(mover, reports);
  }
  Mesh out = complex.extract();
  out.stop_reason = mesh.stop_reason;
  out.times = mesh.times;
  out.refinement = mesh.refinement;
  out.refinement.input_edges_dropped += initial.input_edges_dropped;
  out.optimization = mesh.optimization;
  out.optimization.insert(out.optimization.end(), reports.begin(), reports.end());
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.times.optimize += dt;
  out.times.total += dt;
  mesh = std::move(out);
}

// One optimizer: its report, also appended to mesh.optimization.
template <class Run>
OptimizerReport one(Mesh& mesh, const Domain& domain, uint64_t seed, const char* caller,
                    Run&& run) {
  on_complex(mesh, domain, seed, caller,
             [&](optimize::Mover& m, std::vector<OptimizerReport>& r) { r.push_back(run(m)); });
  return mesh.optimization.back();
}

}  // namespace

OptimizerReport odt_optimize_mesh(Mesh& mesh, const Domain& domain, const SmootherOptions& options,
                                  uint64_t seed) {
  pipeline::check_smoother(options, "odt");
  return one(mesh, domain, seed, "odt_optimize_mesh", [&](optimize::Mover& m) {
    return optimize::smooth(m, optimize::Smoother::odt, options, {});
  });
}

OptimizerReport lloyd_optimize_mesh(Mesh& mesh, const Domain& domain,
                                    const SmootherOptions& options, uint64_t seed) {
  pipeline::check_smoother(options, "lloyd");
  return one(mesh, domain, seed, "lloyd_optimize_mesh", [&](optimize::Mover& m) {
    return optimize::smooth(m, optimize::Smoother::lloyd, options, {});
  });
}

OptimizerReport perturb_mesh(Mesh& mesh, const Domain& domain, const PerturberOptions& options,
                             uint64_t seed) {
  pipeline::check_perturber(options);
  return one(mesh, domain, seed, "perturb_mesh",
             [&](optimize::Mover& m) { return optimize::perturb(m, options, seed, {}); });
}

OptimizerReport exude_mesh(Mesh& mesh, const Domain& domain, const ExuderOptions& options,
                           uint64_t seed) {
  pipeline::check_exuder(options);
  return one(mesh, domain, seed, "exude_mesh",
             [&](optimize::Mover& m) { return optimize::exude(m, options, {}); });
}

void optimize_mesh(Mesh& mesh, const Domain& domain, const OptimizeOptions& options,
                   uint64_t seed) {
  pipeline::check_optimize(options);
  on_complex(mesh, domain, seed, "optimize_mesh",
             [&](optimize::Mover& m, std::vector<OptimizerReport>& r) {
               optimize::run_optimizers(m, options, seed, {}, r);
             });
}

}  // namespace tessa
