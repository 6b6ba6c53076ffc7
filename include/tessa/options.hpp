// Options of a meshing run (public API).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tessa/vec3.hpp"

namespace tessa {

enum class Manifold {
  non_manifold,            // no topological condition on the surface mesh
  manifold,                // the surface mesh is a manifold without boundary
  manifold_with_boundary,  // a manifold, possibly with boundary
};

// The global smoothers (ODT, Lloyd). Each iteration computes a target for
// every free vertex (ODT: the volume-weighted mean of the circumcentres of
// its Delaunay cells; Lloyd: the centroid of its Voronoi cell clipped to the
// domain) and moves the vertices there, surface vertices projected back on
// their surface. A vertex whose move is below freeze_bound times the length
// of its shortest incident edge is frozen: it is not moved again unless a
// neighbour moves; one whose move is refused waits for its neighbours too.
// The smoother stops when every move it kept in an iteration is below
// `convergence` times that length, after max_iteration_number
// iterations, or at time_limit seconds. 0 means no limit for the last two; a
// smoother given neither stops by convergence alone, and at most after 1000
// iterations.
struct SmootherOptions {
  bool enabled = false;
  double time_limit = 0;         // seconds; 0: none
  int max_iteration_number = 0;  // 0: none
  double convergence = 0.02;     // in (0, 1)
  double freeze_bound = 0.01;    // in [0, 1)
};

// The sliver perturber: moves vertices of the tetrahedra whose smallest
// dihedral angle is below sliver_bound (degrees), worst first, so as to raise
// it, until none is left below the bound or no move improves one (passes are
// repeated while they improve something, and the harder passes run even
// when the cheap first ones improve nothing). sliver_bound 0 means "as high as it
// goes": the bound starts just above the worst angle and rises by 1 degree
// while the passes at a bound still improve something, up to 40 degrees; it
// gives the best meshes and takes far longer (minutes for 25,000 vertices),
// so the default is a fixed 15 degrees.
struct PerturberOptions {
  bool enabled = true;
  double time_limit = 0;     // seconds; 0: none
  double sliver_bound = 15;  // degrees in [0, 90); 0: as high as it goes
};

// The sliver exuder: gives vertices weights (the triangulation is regular)
// so that the tetrahedra whose smallest dihedral angle is below sliver_bound
// leave the triangulation, worst first; a weight is kept only when it raises
// the smallest angle around its vertex. sliver_bound 0 means 30 degrees.
//
// When the perturber runs too, the exuder also runs once before it (unless
// pre_exude is false), on the tetrahedra below the perturber's bound (its
// own when that is 0): a weight is much cheaper than a move, and removes
// most slivers, so the perturber is left the few a weight cannot remove
// (on the benchmark's sphere and torus + sphere, 2.1 and 3.3 times fewer
// instructions for the same 15-degree minimum, docs/optimize.md). The two
// runs share time_limit. The perturber keeps the weights (a move that would
// hide a vertex is refused).
struct ExuderOptions {
  bool enabled = true;
  double time_limit = 0;     // seconds; 0: none
  double sliver_bound = 18;  // degrees in [0, 90); 0: 30
  bool pre_exude = true;     // also before the perturber, when both run
};

// Whatever is enabled runs in the order ODT, Lloyd, perturber, exuder, with
// a first exudation before the perturber when both run (ExuderOptions).
struct OptimizeOptions {
  SmootherOptions odt, lloyd;
  PerturberOptions perturb;
  ExuderOptions exude;
  // None of them.
  static OptimizeOptions none() {
    OptimizeOptions o;
    o.perturb.enabled = o.exude.enabled = false;
    return o;
  }
};

// Progress report: stage name, vertices so far, fraction done when known (else
// negative). Return false to cancel (the run stops with StopReason::cancelled).
using ProgressCallback = std::function<bool(const char* stage, size_t vertices, double fraction)>;

// A point the caller puts in the mesh before refinement (CGAL's
// initial_points): inserted where it is given, as a vertex of `dimension`
// with `index` (as Mesh::vertex_dimension and vertex_index):
// - 2, a surface vertex: index is its patch, one the domain has
//   (Domain::patch_sides). Index 0 asks the domain: the patch of the nearest
//   crossing along the six axis directions from the point, within the
//   largest of the domain's sampling resolution, 16 times its error bound
//   and 1e-3 of its box's diagonal; none there is an error (a point that
//   far from every surface is no surface point). The point is not moved
//   onto the surface: give it on the surface.
// - 3, a volume vertex: index is its subdomain, the one the domain gives the
//   point; 0 asks the domain. A point outside the domain is an error.
// - 0 and 1, corners and curve points: only for a domain with sharp features
//   (the features issue: none has them yet), so refused today.
struct InitialPoint {
  Vec3 point;
  int dimension = 2;
  int index = 0;
};

struct MeshOptions {
  uint64_t seed = 1;
  Manifold manifold = Manifold::non_manifold;
  size_t max_vertices = 0;  // 0: no bound
  double time_limit = 0;    // seconds of refinement; 0: no bound
  // Delaunay refinement is guaranteed to end for facet angles up to 30
  // degrees and radius-edge ratios from 2 up; beyond them it may refine
  // forever (elements shrink without end where no mesh can meet the
  // criteria). There refinement first meets the nearest guaranteed criteria
  // (facet angle 30, ratio 2, every other criterion as asked), then goes on
  // towards the asked ones with at most divergence_budget times the vertices
  // that took. When they run out the run stops with
  // StopReason::not_converging, and the mesh is the one that meets the
  // guaranteed criteria (it is then optimized as usual). 0: no budget (bound
  // the run with max_vertices or time_limit).
  double divergence_budget = 8;
  OptimizeOptions optimize;
  ProgressCallback progress;
  bool validate = false;  // debug: check the triangulation after each stage
  // Surface remeshing (the manual's "Remeshing a Polyhedral Surface"): only
  // the facet criteria refine, no optimizer runs, and the mesh keeps the
  // complex's triangles and their vertices, no tetrahedra. The domain's
  // surfaces may then be open (a polyhedral domain of open surfaces has no
  // volume at all). An empty result is a DomainError as for volumes.
  bool surface_only = false;
  // Points inserted first (InitialPoint), for parts of the domain that its
  // own sample misses (a component smaller than its sampling resolution).
  // The domain's sample (Domain::initial_points) is inserted too only when
  // these points alone span no tetrahedron (fewer than four, or all
  // coplanar): given four points off a plane, they are the whole start, and
  // a boundary component with none of them may then be missed. Checked
  // before any work: CriteriaError with field "initial_points", whose problem
  // starts "point I at (x, y, z):" (I counts from 0) for a non-finite
  // coordinate, a point outside the domain's bbox, a dimension out of 0..3,
  // an index the domain does not have, a dimension 0 or 1. make_mesh only:
  // refine_mesh starts from the mesh's vertices and refuses them.
  std::vector<InitialPoint> initial_points;
};

}  // namespace tessa
