// The optimizers as functions of their own, on a Mesh (public API).
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"

namespace tessa {

// Placeholders while the optimizers are written.
OptimizerReport odt_optimize_mesh(Mesh&, const Domain&, const SmootherOptions&, uint64_t) {
  throw InternalError("odt_optimize_mesh: not built yet");
}
OptimizerReport lloyd_optimize_mesh(Mesh&, const Domain&, const SmootherOptions&, uint64_t) {
  throw InternalError("lloyd_optimize_mesh: not built yet");
}
OptimizerReport perturb_mesh(Mesh&, const Domain&, const PerturberOptions&, uint64_t) {
  throw InternalError("perturb_mesh: not built yet");
}
OptimizerReport exude_mesh(Mesh&, const Domain&, const ExuderOptions&, uint64_t) {
  throw InternalError("exude_mesh: not built yet");
}
void optimize_mesh(Mesh&, const Domain&, const OptimizeOptions&, uint64_t) {
  throw InternalError("optimize_mesh: not built yet");
}

}  // namespace tessa
