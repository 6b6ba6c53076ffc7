// The mesh criteria flags of `tessa mesh` (CLI layer): facet, cell and edge
// bounds named after the manual's parameters, and the MeshCriteria they ask
// for, with default sizes relative to the bounding sphere.
#pragma once

#include <string>
#include <vector>

#include "tessa/criteria.hpp"
#include "tessa/domain.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace tessa::cli {

// The flags' values, as parsed; a size, distance or edge size counts when
// its flag was given (any value: the library judges it).
struct CriteriaArgs {
  double facet_angle = 30, facet_size = 0, facet_distance = 0, facet_min_size = 0;
  std::string facet_topology = "surface";
  std::vector<std::string> cell_size_in;  // "LABEL=SIZE": a cell size per subdomain
  double cell_radius_edge_ratio = 2, cell_size = 0, cell_min_size = 0, edge_size = 0;
  const CLI::Option *facet_size_flag = nullptr, *facet_distance_flag = nullptr,
                    *cell_size_flag = nullptr, *edge_size_flag = nullptr;
};

// Adds the criteria flags, bound to `a`, to the command.
void add_criteria_options(CLI::App& cmd, CriteriaArgs& a);

// The criteria the flags ask for. Without any facet size, facet distance or
// cell size, the sizes and the distance are the library's defaults for the
// domain (default_criteria: the bounding radius / 20 and / 200). Throws
// InputError for an unknown --facet-topology; the values themselves are the
// library's to judge (check_run).
MeshCriteria mesh_criteria(const CriteriaArgs& a, const Domain& domain);

}  // namespace tessa::cli
