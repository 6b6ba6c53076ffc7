// The table of flag names (CLI layer): library parameter name -> flag of the
// `tessa` command. A row per parameter that a flag of `tessa mesh` or
// `tessa optimize` sets; the domain flags (--shape, --function, ...) are not
// parameters of a library structure and stay in domain_flags.cpp.
#include "flag_names.hpp"

#include "tessa/error.hpp"

namespace tessa::cli {

namespace {

struct FlagName {
  std::string_view name, flag;
};

constexpr FlagName kFlagNames[] = {
    // MeshCriteria, by the manual's names (as check_criteria names them).
    {"facet_angle", "--facet-angle"},
    {"facet_size", "--facet-size"},
    {"facet_distance", "--facet-distance"},
    {"facet_topology", "--facet-topology"},
    {"facet_min_size", "--facet-min-size"},
    {"cell_radius_edge_ratio", "--cell-radius-edge-ratio"},
    {"cell_size", "--cell-size"},
    {"cell_min_size", "--cell-min-size"},
    {"edge_size", "--edge-size"},
    // MeshOptions (and the seed of optimize_mesh).
    {"manifold", "--manifold"},
    {"seed", "--seed"},
    {"max_vertices", "--max-vertices"},
    {"time_limit", "--time-limit"},
    {"initial_points", "--initial-points"},
    // OptimizeOptions, as optimizer.field.
    {"odt.time_limit", "--odt-time-limit"},
    {"odt.max_iteration_number", "--odt-max-iterations"},
    {"odt.convergence", "--odt-convergence"},
    {"odt.freeze_bound", "--odt-freeze-bound"},
    {"lloyd.time_limit", "--lloyd-time-limit"},
    {"lloyd.max_iteration_number", "--lloyd-max-iterations"},
    {"lloyd.convergence", "--lloyd-convergence"},
    {"lloyd.freeze_bound", "--lloyd-freeze-bound"},
    {"perturb.time_limit", "--perturb-time-limit"},
    {"perturb.sliver_bound", "--perturb-sliver-bound"},
    {"exude.time_limit", "--exude-time-limit"},
    {"exude.sliver_bound", "--exude-sliver-bound"},
};

const FlagName* find(std::string_view name) {
  for (const FlagName& row : kFlagNames)
    if (row.name == name) return &row;
  return nullptr;
}

}  // namespace

std::string flag_name(std::string_view name) {
  if (const FlagName* row = find(name)) return std::string(row->flag);
  throw InternalError("no flag sets the parameter '" + std::string(name) + "'");
}

std::string flag_or_field(std::string_view name) {
  const FlagName* row = find(name);
  return std::string(row ? row->flag : name);
}

}  // namespace tessa::cli
