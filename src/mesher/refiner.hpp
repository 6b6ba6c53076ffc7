// Delaunay refinement of the mesh complex (mesher layer): the refine-facets /
// refine-cells stage of the pipeline. Bad facets are refined first (their
// surface centre is inserted); then bad cells (their circumcentre), unless
// the circumcentre lies in the surface Delaunay ball of a facet of the
// complex that it would destroy, which is refined instead (Shewchuk 1998;
// Rineau & Yvinec 2007). Both queues are fed from each insertion's changes
// only (ComplexDelta). The criteria are element_criteria.hpp's; the manifold
// passes manifold.hpp's.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "mesher/element_criteria.hpp"
#include "mesher/mesh_complex.hpp"
#include "mesher/refine_queue.hpp"
#include "tessa/criteria.hpp"
#include "tessa/mesh.hpp"
#include "tessa/options.hpp"

namespace tessa::mesher {

// The elements of a complex that fail the criteria: what refinement would
// start from. Zero on a complex that refinement finished, but for elements
// whose refinement point could not be inserted (RefinementStats counts
// those). For tests and checks of a finished mesh.
struct BadElements {
  size_t facets = 0, cells = 0;
};
BadElements count_bad_elements(const MeshComplex& complex, const MeshCriteria& criteria);

class Refiner {
 public:
  // The complex must be initialized (three-dimensional, labelled).
  Refiner(MeshComplex& complex, const MeshCriteria& criteria, const MeshOptions& options);

  // Refines until the criteria hold or a bound of the options stops it;
  // adds what it did to `stats`.
  StopReason refine(RefinementStats& stats);

 private:
  void queue_all();
  void queue(const ComplexDelta& delta);
  bool facet_is_bad(TetId t, int f, const FacetInfo& info, double& priority) const;
  bool cell_is_bad(TetId t, double& priority) const;
  void refine_facet(TetId t, const FacetInfo& info, RefinementStats& stats);
  void refine_cell(TetId t, RefinementStats& stats);
  bool stop_requested(StopReason& why);

  MeshComplex& c_;
  const Triangulation& tri_;
  const MeshCriteria& criteria_;
  const MeshOptions& options_;
  FacetTest facet_test_;
  CellTest cell_test_;
  BucketQueue facet_queue_, cell_queue_;
  triangulation::Context ctx_;  // the refinement's insertions
  ComplexDelta delta_;
  // Per tetrahedron, the refused insertions of its centre at one version of
  // the slot: a cell refused three times at one version is inserted anyway.
  struct Refusals {
    uint32_t version = 0;
    uint32_t count = 0;
  };
  std::vector<Refusals> refusals_;
  // Unseen-part seeding: orphans that had surface seeds, and volume seeds.
  std::vector<char> surface_tried_, volume_tried_;
  std::chrono::steady_clock::time_point start_;
  size_t insertions_ = 0;
  // Squared kMinSeparation times the domain box's diagonal (refine_facet).
  double min_separation2_ = 0;

 public:
  static constexpr double kMinSeparation = 1e-9;
};

}  // namespace tessa::mesher
