// The optimizers as functions of their own, on a Mesh (public API): rebuild
// the complex from the mesh's vertices, optimize, extract.
#include <chrono>

#include "mesher/refiner.hpp"
#include "optimize/optimizers.hpp"
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"

namespace tessa {

namespace {

template <class Run>
void on_complex(Mesh& mesh, const Domain& domain, uint64_t seed, Run&& run) {
  const auto t0 = std::chrono::steady_clock::now();
  const MeshCriteria none;
  MeshOptions options;
  options.seed = seed;
  mesher::Refiner refiner(domain, none, options);
  refiner.initialize_from(mesh);
  std::vector<OptimizerReport> reports;
  {
    optimize::Mover mover(refiner);
    run(mover, reports);
  }
  Mesh out = refiner.extract();
  out.stop_reason = mesh.stop_reason;
  out.times = mesh.times;
  out.optimization = mesh.optimization;
  out.optimization.insert(out.optimization.end(), reports.begin(), reports.end());
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.times.optimize += dt;
  out.times.total += dt;
  mesh = std::move(out);
}

}  // namespace

OptimizerReport odt_optimize_mesh(Mesh& mesh, const Domain& domain, const SmootherOptions& options,
                                  uint64_t seed) {
  optimize::check_options(options, "odt");
  on_complex(mesh, domain, seed, [&](optimize::Mover& m, std::vector<OptimizerReport>& r) {
    r.push_back(optimize::smooth(m, optimize::Smoother::odt, options, {}));
  });
  return mesh.optimization.back();
}

OptimizerReport lloyd_optimize_mesh(Mesh& mesh, const Domain& domain,
                                    const SmootherOptions& options, uint64_t seed) {
  optimize::check_options(options, "lloyd");
  on_complex(mesh, domain, seed, [&](optimize::Mover& m, std::vector<OptimizerReport>& r) {
    r.push_back(optimize::smooth(m, optimize::Smoother::lloyd, options, {}));
  });
  return mesh.optimization.back();
}

OptimizerReport perturb_mesh(Mesh& mesh, const Domain& domain, const PerturberOptions& options,
                             uint64_t seed) {
  optimize::check_options(options);
  on_complex(mesh, domain, seed, [&](optimize::Mover& m, std::vector<OptimizerReport>& r) {
    r.push_back(optimize::perturb(m, options, seed, {}));
  });
  return mesh.optimization.back();
}

OptimizerReport exude_mesh(Mesh& mesh, const Domain& domain, const ExuderOptions& options,
                           uint64_t seed) {
  optimize::check_options(options);
  on_complex(mesh, domain, seed, [&](optimize::Mover& m, std::vector<OptimizerReport>& r) {
    r.push_back(optimize::exude(m, options, {}));
  });
  return mesh.optimization.back();
}

void optimize_mesh(Mesh& mesh, const Domain& domain, const OptimizeOptions& options,
                   uint64_t seed) {
  on_complex(mesh, domain, seed, [&](optimize::Mover& m, std::vector<OptimizerReport>& r) {
    optimize::run_optimizers(m, options, seed, {}, r);
  });
}

}  // namespace tessa
