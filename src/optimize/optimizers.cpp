// The fixed order of the optimizers (their parameters are checked by the
// pipeline, src/pipeline/checks.cpp, before any of them runs).
#include "optimize/optimizers.hpp"

#include <algorithm>

namespace tessa::optimize {

void run_optimizers(Mover& mover, const OptimizeOptions& o, uint64_t seed,
                    const ProgressCallback& progress, std::vector<OptimizerReport>& reports) {
  auto cancelled = [&] {
    return !reports.empty() && reports.back().stop == OptimizeStop::cancelled;
  };
  if (o.odt.enabled) reports.push_back(smooth(mover, Smoother::odt, o.odt, progress));
  if (o.lloyd.enabled && !cancelled())
    reports.push_back(smooth(mover, Smoother::lloyd, o.lloyd, progress));
  ExuderOptions last = o.exude;
  if (o.perturb.enabled && o.exude.enabled && o.exude.pre_exude && !cancelled()) {
    ExuderOptions first = o.exude;
    if (o.perturb.sliver_bound > 0) first.sliver_bound = o.perturb.sliver_bound;
    reports.push_back(exude(mover, first, progress));
    reports.back().name = "pre-exude";
    // The two exudations share the time limit (a limit spent leaves the
    // last one the smallest positive time: it stops at once).
    if (o.exude.time_limit > 0)
      last.time_limit = std::max(o.exude.time_limit - reports.back().seconds, 1e-9);
  }
  if (o.perturb.enabled && !cancelled())
    reports.push_back(perturb(mover, o.perturb, seed, progress));
  if (o.exude.enabled && !cancelled()) reports.push_back(exude(mover, last, progress));
}

}  // namespace tessa::optimize
