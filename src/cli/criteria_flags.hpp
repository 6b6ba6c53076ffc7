// The mesh criteria flags of `tessa mesh` (CLI layer): facet, cell and edge
// bounds named after the manual's parameters, and the MeshCriteria they ask
// for, with default sizes relative to the bounding sphere.
#pragma once

#include <string>

#include "tessa/criteria.hpp"
#include "tessa/domain.hpp"

namespace CLI {
class App;
}

namespace tessa::cli {

// The flags' values, as parsed (0: not given, for the sizes).
struct CriteriaArgs {
  double facet_angle = 30, facet_size = 0, facet_distance = 0, facet_min_size = 0;
  std::string facet_topology = "surface";
  double cell_radius_edge_ratio = 2, cell_size = 0, cell_min_size = 0, edge_size = 0;
};

// Adds the criteria flags, bound to `a`, to the command.
void add_criteria_options(CLI::App& cmd, CriteriaArgs& a);

// The criteria the flags ask for. Without any facet size, facet distance or
// cell size, the facet and cell sizes default to the bounding radius / 20 and
// the facet distance to radius / 200. Throws InputError for an unknown
// --facet-topology; the values themselves are check_criteria's to judge.
MeshCriteria mesh_criteria(const CriteriaArgs& a, const BoundingSphere& sphere);

}  // namespace tessa::cli
