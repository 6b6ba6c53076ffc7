// Parameter checks and the fixed order of the optimizers.
#include "optimize/optimizers.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tessa/error.hpp"

namespace tessa::optimize {

namespace {

void check_time(double t, const std::string& name) {
  if (!(t >= 0) || !std::isfinite(t))
    throw CriteriaError(name + ".time_limit must be a finite number >= 0 (seconds), not " +
                        std::to_string(t));
}

void check_bound(double b, const std::string& name) {
  if (!(b >= 0 && b < 90))
    throw CriteriaError(name + ".sliver_bound must be in [0, 90) degrees, not " +
                        std::to_string(b));
}

}  // namespace

void check_options(const SmootherOptions& o, const char* name) {
  const std::string n = name;
  check_time(o.time_limit, n);
  if (o.max_iteration_number < 0)
    throw CriteriaError(n + ".max_iteration_number must be >= 0, not " +
                        std::to_string(o.max_iteration_number));
  if (!(o.convergence > 0 && o.convergence < 1))
    throw CriteriaError(n + ".convergence must be in (0, 1), not " + std::to_string(o.convergence));
  if (!(o.freeze_bound >= 0 && o.freeze_bound < 1))
    throw CriteriaError(n + ".freeze_bound must be in [0, 1), not " +
                        std::to_string(o.freeze_bound));
}

void check_options(const PerturberOptions& o) {
  check_time(o.time_limit, "perturb");
  check_bound(o.sliver_bound, "perturb");
}

void check_options(const ExuderOptions& o) {
  check_time(o.time_limit, "exude");
  check_bound(o.sliver_bound, "exude");
}

void run_optimizers(Mover& mover, const OptimizeOptions& o, uint64_t seed,
                    const ProgressCallback& progress, std::vector<OptimizerReport>& reports) {
  // Check everything first: a bad parameter of the exuder must not cost an
  // ODT run.
  if (o.odt.enabled) check_options(o.odt, "odt");
  if (o.lloyd.enabled) check_options(o.lloyd, "lloyd");
  if (o.perturb.enabled) check_options(o.perturb);
  if (o.exude.enabled) check_options(o.exude);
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
