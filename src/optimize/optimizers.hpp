// The four optimizers over the mesh complex (optimize layer). Each works on a
// Mover (mover.hpp), which keeps the complex up to date and every move sound,
// and returns what it did and why it stopped. The pipeline (src/pipeline)
// checks their options before any of them runs, and calls them in the order
// ODT, Lloyd, (pre-exude,) perturb, exude.
#pragma once

#include <cstdint>

#include "optimize/mover.hpp"
#include "tessa/mesh.hpp"
#include "tessa/options.hpp"

namespace tessa::optimize {

enum class Smoother { odt, lloyd };
OptimizerReport smooth(Mover& mover, Smoother kind, const SmootherOptions& options,
                       const ProgressCallback& progress);
OptimizerReport perturb(Mover& mover, const PerturberOptions& options, uint64_t seed,
                        const ProgressCallback& progress);
OptimizerReport exude(Mover& mover, const ExuderOptions& options, const ProgressCallback& progress);

// Runs what `options` enables, in order, appending the reports.
void run_optimizers(Mover& mover, const OptimizeOptions& options, uint64_t seed,
                    const ProgressCallback& progress, std::vector<OptimizerReport>& reports);

}  // namespace tessa::optimize
