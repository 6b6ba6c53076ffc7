// The mesh criteria flags and the criteria they make (CLI layer). The flag
// names come from the table in flag_names.cpp.
#include "criteria_flags.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <map>
#include <string>

#include "flag_names.hpp"
#include "tessa/error.hpp"
#include "tessa/tessa.hpp"

namespace tessa::cli {

void add_criteria_options(CLI::App& cmd, CriteriaArgs& a) {
  cmd.add_option(flag_name("facet_angle"), a.facet_angle,
                 "lower bound on surface triangle angles, "
                 "degrees (0: off)")
      ->capture_default_str();
  a.facet_size_flag = cmd.add_option(flag_name("facet_size"), a.facet_size,
                                     "upper bound on surface Delaunay ball radii");
  a.facet_distance_flag =
      cmd.add_option(flag_name("facet_distance"), a.facet_distance,
                     "upper bound on the distance from triangles to the surface");
  cmd.add_option(flag_name("facet_topology"), a.facet_topology,
                 "surface | same-patch: where surface triangle vertices must lie")
      ->capture_default_str();
  cmd.add_option(flag_name("facet_min_size"), a.facet_min_size, "never refine smaller facets");
  cmd.add_option(flag_name("cell_radius_edge_ratio"), a.cell_radius_edge_ratio,
                 "upper bound on circumradius / shortest edge (0: off)")
      ->capture_default_str();
  a.cell_size_flag =
      cmd.add_option(flag_name("cell_size"), a.cell_size, "upper bound on tetrahedron circumradii");
  cmd.add_option("--cell-size-in", a.cell_size_in,
                 "LABEL=SIZE: the cell size in subdomain LABEL (other subdomains: --cell-size, "
                 "else the default); repeatable");
  cmd.add_option(flag_name("cell_min_size"), a.cell_min_size, "never refine smaller cells");
  a.edge_size_flag = cmd.add_option(flag_name("edge_size"), a.edge_size,
                                    "protecting-ball spacing on sharp features");
}

MeshCriteria mesh_criteria(const CriteriaArgs& a, const Domain& domain) {
  MeshCriteria c;
  // No size at all would give a mesh as coarse as the initial points: the
  // library's default sizes, relative to the domain's bounding box.
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  const bool sized =
      given(a.facet_size_flag) || given(a.cell_size_flag) || given(a.facet_distance_flag);
  if (sized) {
    if (given(a.facet_size_flag)) c.facet.size = a.facet_size;
    if (given(a.facet_distance_flag)) c.facet.distance = a.facet_distance;
    if (given(a.cell_size_flag)) c.cell.size = a.cell_size;
  } else {
    const MeshCriteria defaults = default_criteria(domain);
    c.facet.size = defaults.facet.size;
    c.facet.distance = defaults.facet.distance;
    c.cell.size = defaults.cell.size;
  }
  c.facet.angle = a.facet_angle;
  c.facet.min_size = a.facet_min_size;
  if (a.facet_topology == "same-patch")
    c.facet.topology = FacetTopology::vertices_on_same_surface_patch;
  else if (a.facet_topology != "surface")
    throw InputError(flag_name("facet_topology") + " must be 'surface' or 'same-patch', not '" +
                     a.facet_topology + "'");
  if (!a.cell_size_in.empty()) {
    // The other subdomains keep the cell size they would have had (none:
    // no bound).
    std::map<int, double> table;
    for (const std::string& entry : a.cell_size_in) {
      const size_t eq = entry.find('=');
      int label = -1;
      double size = 0;
      size_t used_label = 0, used_size = 0;
      try {
        if (eq != std::string::npos) {
          label = std::stoi(entry.substr(0, eq), &used_label);
          size = std::stod(entry.substr(eq + 1), &used_size);
        }
      } catch (const std::exception&) {
        used_label = used_size = 0;
      }
      if (eq == std::string::npos || used_label != eq || used_size != entry.size() - eq - 1 ||
          used_size == 0 || label < 1)
        throw InputError("--cell-size-in takes LABEL=SIZE with a subdomain label >= 1, not '" +
                         entry + "'");
      if (!table.emplace(label, size).second)
        throw InputError("--cell-size-in gives subdomain " + std::to_string(label) + " two sizes");
    }
    const double fallback = c.cell.size.is_constant() ? c.cell.size.constant() : HUGE_VAL;
    c.cell.size = Sizing::per_index(std::move(table), fallback);
  }
  c.cell.radius_edge_ratio = a.cell_radius_edge_ratio;
  c.cell.min_size = a.cell_min_size;
  if (given(a.edge_size_flag)) c.edge.size = a.edge_size;
  return c;
}

}  // namespace tessa::cli
