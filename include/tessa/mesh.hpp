// The mesh: the restricted Delaunay complex as flat arrays (public API).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tessa/vec3.hpp"

namespace tessa {

enum class StopReason {
  done,            // every criterion is met
  max_vertices,    // MeshOptions::max_vertices reached
  time_limit,      // MeshOptions::time_limit reached
  cancelled,       // the progress callback asked to stop
  not_converging,  // criteria beyond the guaranteed range ran out of their budget
                   // (MeshOptions::divergence_budget)
};
const char* to_string(StopReason r);

// Why an optimizer stopped.
enum class OptimizeStop {
  bound_reached,    // no tetrahedron below the sliver bound is left
  time_limit,       // its time_limit was reached
  converged,        // a smoother's moves fell below its convergence ratio
  iteration_limit,  // a smoother's max_iteration_number was reached
  cannot_improve,   // no move it tries improves the mesh any more
  cancelled,        // the progress callback asked to stop
};
const char* to_string(OptimizeStop r);

// What one optimizer did.
struct OptimizerReport {
  std::string name;  // "odt", "lloyd", "pre-exude", "perturb", "exude"
  OptimizeStop stop = OptimizeStop::cannot_improve;
  double seconds = 0;
  size_t iterations = 0;  // smoother iterations, or passes over the slivers
  size_t moves = 0;       // vertex moves or weight changes kept
  size_t inserted = 0;    // volume vertices the perturber added in slivers no move fixed
  double min_dihedral_before = 0, min_dihedral_after = 0;  // degrees, over the mesh
};

// Seconds per stage of the pipeline (make_mesh, refine_mesh), and in all.
struct StageTimes {
  double initialize = 0, protect = 0, refine = 0, optimize = 0, extract = 0, total = 0;
};

// What initialization and refinement did, and everything they could not do:
// no point is dropped without being counted here.
struct RefinementStats {
  size_t initial_points = 0;         // boundary (or input) points offered at initialization
  size_t initial_points_merged = 0;  // ... of them not inserted: duplicates, or hidden by weights
  // Of initial_points, those MeshOptions::initial_points gave (the rest are
  // the domain's sample, inserted only when these span no tetrahedron).
  size_t user_initial_points = 0;
  size_t facet_centres = 0;  // surface centres of bad facets inserted
  size_t cell_centres = 0;   // circumcentres of bad cells inserted
  // Cell centres refused because they encroach facets of the complex (the
  // facets are refined first), and those inserted all the same after three
  // refusals at one version of the cell (the facets could not be refined).
  size_t encroachment_refusals = 0, forced_cell_centres = 0;
  // Refinement points at an existing vertex (not inserted: the element stays
  // as it is, unrefined), per kind; for facets also those nearer a vertex than
  // 1e-9 of the domain box's diagonal.
  size_t duplicate_facet_centres = 0, duplicate_cell_centres = 0;
  size_t hidden_points = 0;    // refinement points hidden by weighted vertices (not inserted)
  size_t hidden_vertices = 0;  // vertices that an inserted point hid (they left the mesh)
  size_t weights_reset = 0;    // refine_mesh: input weights (exudation) set back to 0 first
  // Curve edges of an input mesh (refine_mesh, the standalone optimizers) that
  // are no edge of the triangulation of its vertices: not kept.
  size_t input_edges_dropped = 0;
  // Seeds placed where the complex did not see a part of the domain (a
  // boundary component without facets, found by its sample points: each seed
  // is four volume vertices around a point of the unseen subdomain).
  size_t unseen_part_seeds = 0;
  // Surface vertices that were a vertex of no facet when refinement ended
  // (after the seeds): a part of the domain thinner than the criteria
  // resolve (a shell thinner than the facet distance), meshed in pieces or
  // not at all. 0 for a mesh that resolves its domain; finer criteria
  // resolve the part.
  size_t unseen_vertices = 0;
  // Queries that reached the domain oracle (initial sampling excluded).
  uint64_t subdomain_queries = 0, intersect_queries = 0;
};

struct Mesh {
  // Vertices: position, weight (0 unless the exuder set one), dimension of the
  // feature they lie on (0 corner, 1 curve, 2 surface, 3 volume) and its index
  // (patch for 2, subdomain for 3).
  std::vector<Vec3> vertices;
  std::vector<double> vertex_weight;
  std::vector<int8_t> vertex_dimension;
  std::vector<int32_t> vertex_index;

  // Tetrahedra of the domain, positively oriented, with their subdomain (>= 1).
  std::vector<std::array<uint32_t, 4>> tetrahedra;
  std::vector<int32_t> tetrahedron_subdomain;

  // Boundary and interface triangles with their patch; the right-hand normal
  // points from triangle_sides[i][0] to triangle_sides[i][1] (subdomain
  // indices, 0 = outside). A boundary triangle has [0] > 0, [1] == 0, so its
  // normal points out of the domain.
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<int32_t> triangle_patch;
  std::vector<std::array<int32_t, 2>> triangle_sides;

  // Edges of the mesh on protected feature curves, with the curve's index
  // (corners are the vertices of dimension 0). Empty for domains without
  // features.
  std::vector<std::array<uint32_t, 2>> edges;
  std::vector<int32_t> edge_curve;

  // How the run that made it ended.
  StopReason stop_reason = StopReason::done;
  StageTimes times;
  RefinementStats refinement;
  // The optimizers that ran, in order.
  std::vector<OptimizerReport> optimization;
};

}  // namespace tessa
