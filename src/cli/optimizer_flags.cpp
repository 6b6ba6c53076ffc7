// The optimizer flags and the options they make (CLI layer). The parameter
// flags' names come from the table in flag_names.cpp; the command checks its
// switches (contradictions, a parameter of an optimizer that does not run),
// the library the values.
#include "optimizer_flags.hpp"

#include <CLI/CLI.hpp>
#include <string>
#include <utility>

#include "flag_names.hpp"
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"

namespace tessa::cli {

namespace {

constexpr const char* kOptimizerGroup =
    "Optimizers (run in this order: ODT, Lloyd, pre-exude, perturb, exude)";

void add_smoother_options(CLI::App& cmd, OptimizerArgs& a, const char* name, const char* title,
                          bool& on, SmootherOptions& o) {
  const std::string n = name, t = title;
  auto param = [&](const std::string& field, auto& value, const std::string& help) {
    a.params.push_back({cmd.add_option(flag_name(n + "." + field), value, help)
                            ->capture_default_str()
                            ->group(kOptimizerGroup),
                        name});
  };
  cmd.add_flag("--" + n, on, "run the " + t + " smoother (default off)")->group(kOptimizerGroup);
  param("time_limit", o.time_limit, "stop " + t + " after this many seconds (0: no limit)");
  param("max_iteration_number", o.max_iteration_number,
        "stop " + t +
            " after this many iterations (0: no limit; without a time limit either, "
            "at most 1000)");
  param("convergence", o.convergence,
        "in (0, 1): " + t +
            " has converged when every move is below this fraction of the vertex's shortest "
            "edge");
  param("freeze_bound", o.freeze_bound,
        "in [0, 1): " + t +
            " freezes a vertex whose move is below this fraction of its shortest edge");
}

void add_sliver_options(CLI::App& cmd, OptimizerArgs& a, const char* name, const char* title,
                        bool& on, bool& off, double& time_limit, double& sliver_bound,
                        const std::string& bound_help) {
  const std::string n = name, t = title;
  auto param = [&](const std::string& field, double& value, const std::string& help) {
    a.params.push_back({cmd.add_option(flag_name(n + "." + field), value, help)
                            ->capture_default_str()
                            ->group(kOptimizerGroup),
                        name});
  };
  cmd.add_flag("--" + n, on, "run the " + t + " (default on)")->group(kOptimizerGroup);
  cmd.add_flag("--no-" + n, off, "do not run the " + t)->group(kOptimizerGroup);
  param("time_limit", time_limit, "stop the " + t + " after this many seconds (0: no limit)");
  param("sliver_bound", sliver_bound, bound_help);
}

}  // namespace

void add_optimizer_options(CLI::App& cmd, OptimizerArgs& a) {
  add_smoother_options(cmd, a, "odt", "ODT", a.odt, a.options.odt);
  add_smoother_options(cmd, a, "lloyd", "Lloyd", a.lloyd, a.options.lloyd);
  add_sliver_options(cmd, a, "perturb", "sliver perturber", a.perturb, a.no_perturb,
                     a.options.perturb.time_limit, a.options.perturb.sliver_bound,
                     "degrees in [0, 90): the perturber raises the smallest dihedral angle "
                     "above this (0: as high as it goes)");
  add_sliver_options(cmd, a, "exude", "sliver exuder", a.exude, a.no_exude,
                     a.options.exude.time_limit, a.options.exude.sliver_bound,
                     "degrees in [0, 90): the exuder removes the tetrahedra whose smallest "
                     "dihedral angle is below this (0: 30)");
  cmd.add_flag("--no-pre-exude", a.no_pre_exude,
               "do not exude before perturbing too (the default when both run: the "
               "exuder's time limit is shared, its bound the perturber's)")
      ->group(kOptimizerGroup);
  cmd.add_flag("--no-optimize", a.none, "run no optimizer at all")->group(kOptimizerGroup);
}

OptimizeOptions optimize_options(const OptimizerArgs& a) {
  if (a.perturb && a.no_perturb) throw InputError("give --perturb or --no-perturb, not both");
  if (a.exude && a.no_exude) throw InputError("give --exude or --no-exude, not both");
  if (a.none) {
    for (const auto& [on, flag] :
         {std::pair{a.odt, "--odt"}, std::pair{a.lloyd, "--lloyd"},
          std::pair{a.perturb, "--perturb"}, std::pair{a.exude, "--exude"}})
      if (on) throw InputError(std::string("--no-optimize runs no optimizer: drop ") + flag);
  }
  OptimizeOptions o = a.options;
  o.odt.enabled = a.odt;
  o.lloyd.enabled = a.lloyd;
  o.perturb.enabled = !a.none && !a.no_perturb;
  o.exude.enabled = !a.none && !a.no_exude;
  o.exude.pre_exude = !a.no_pre_exude;
  if (a.no_pre_exude && !(o.perturb.enabled && o.exude.enabled))
    throw InputError(
        "--no-pre-exude has no effect: the first exudation runs only with both "
        "the perturber and the exuder");
  for (const OptimizerArgs::Param& p : a.params) {
    if (p.option->count() == 0) continue;
    const std::string opt = p.option->get_name();
    const std::string name = p.optimizer;
    const bool enabled = name == "odt"       ? o.odt.enabled
                         : name == "lloyd"   ? o.lloyd.enabled
                         : name == "perturb" ? o.perturb.enabled
                                             : o.exude.enabled;
    if (enabled) continue;
    if (name == "odt" || name == "lloyd") throw InputError(opt + " needs --" + name);
    throw InputError(opt + " has no effect: " + (a.none ? "--no-optimize" : "--no-" + name) +
                     " turns the " + (name == "perturb" ? "perturber" : "exuder") + " off");
  }
  // The values: the library's checks (CriteriaError naming the field, which
  // main() puts in flag words).
  check_optimize_options(o);
  return o;
}

}  // namespace tessa::cli
