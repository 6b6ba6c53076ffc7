// The optimizer flags of `tessa mesh` and `tessa optimize` (CLI layer): the
// switches that choose which optimizers run, their parameters, and the
// OptimizeOptions they ask for.
#pragma once

#include <vector>

#include "tessa/options.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace tessa::cli {

// The switches and parameters. The parameters are bound to the fields of
// `options` (so their defaults are the library's); which optimizers run is
// decided from the switches by optimize_options().
struct OptimizerArgs {
  OptimizeOptions options;
  bool odt = false, lloyd = false, perturb = false, no_perturb = false, exude = false,
       no_exude = false, no_pre_exude = false, none = false;
  struct Param {
    CLI::Option* option;
    const char* optimizer;  // "odt", "lloyd", "perturb", "exude"
  };
  std::vector<Param> params;
};

// Adds the optimizer flags, bound to `a`, to the command (one group, in the
// order the optimizers run).
void add_optimizer_options(CLI::App& cmd, OptimizerArgs& a);

// The options the switches ask for; InputError for contradictory switches, a
// parameter of an optimizer that does not run, or a value out of range.
OptimizeOptions optimize_options(const OptimizerArgs& a);

}  // namespace tessa::cli
