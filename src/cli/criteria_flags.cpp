// The mesh criteria flags and the criteria they make (CLI layer). The flag
// names come from the table in flag_names.cpp.
#include "criteria_flags.hpp"

#include <CLI/CLI.hpp>

#include "flag_names.hpp"
#include "tessa/error.hpp"

namespace tessa::cli {

void add_criteria_options(CLI::App& cmd, CriteriaArgs& a) {
  cmd.add_option(flag_name("facet_angle"), a.facet_angle,
                 "lower bound on surface triangle angles, "
                 "degrees (0: off)")
      ->capture_default_str();
  cmd.add_option(flag_name("facet_size"), a.facet_size,
                 "upper bound on surface Delaunay ball radii");
  cmd.add_option(flag_name("facet_distance"), a.facet_distance,
                 "upper bound on the distance from triangles to the surface");
  cmd.add_option(flag_name("facet_topology"), a.facet_topology,
                 "surface | same-patch: where surface triangle vertices must lie")
      ->capture_default_str();
  cmd.add_option(flag_name("facet_min_size"), a.facet_min_size, "never refine smaller facets");
  cmd.add_option(flag_name("cell_radius_edge_ratio"), a.cell_radius_edge_ratio,
                 "upper bound on circumradius / shortest edge (0: off)")
      ->capture_default_str();
  cmd.add_option(flag_name("cell_size"), a.cell_size, "upper bound on tetrahedron circumradii");
  cmd.add_option(flag_name("cell_min_size"), a.cell_min_size, "never refine smaller cells");
  cmd.add_option(flag_name("edge_size"), a.edge_size, "protecting-ball spacing on sharp features");
}

MeshCriteria mesh_criteria(const CriteriaArgs& a, const BoundingSphere& sphere) {
  MeshCriteria c;
  // No size at all would give a mesh as coarse as the initial points: default
  // to sizes relative to the bounding sphere.
  const bool sized = a.facet_size != 0 || a.cell_size != 0 || a.facet_distance != 0;
  const double facet_size = sized ? a.facet_size : sphere.radius / 20;
  const double cell_size = sized ? a.cell_size : sphere.radius / 20;
  const double facet_distance = sized ? a.facet_distance : sphere.radius / 200;
  c.facet.angle = a.facet_angle;
  if (facet_size != 0) c.facet.size = facet_size;
  if (facet_distance != 0) c.facet.distance = facet_distance;
  c.facet.min_size = a.facet_min_size;
  if (a.facet_topology == "same-patch")
    c.facet.topology = FacetTopology::vertices_on_same_surface_patch;
  else if (a.facet_topology != "surface")
    throw InputError(flag_name("facet_topology") + " must be 'surface' or 'same-patch', not '" +
                     a.facet_topology + "'");
  c.cell.radius_edge_ratio = a.cell_radius_edge_ratio;
  if (cell_size != 0) c.cell.size = cell_size;
  c.cell.min_size = a.cell_min_size;
  if (a.edge_size != 0) c.edge.size = a.edge_size;
  return c;
}

}  // namespace tessa::cli
