// Delaunay refinement of the restricted Delaunay complex (mesher layer): the
// refine-facets / refine-cells stages of the pipeline, over the regular
// triangulation, asking the domain oracle only where the complex changes.
//
// A facet is in the complex when its dual Voronoi segment (or ray) crosses the
// boundary, i.e. when the circumcentres of its two tetrahedra lie in
// different subdomains (Boissonnat & Oudot 2005); its surface centre is that
// crossing, found once by the oracle and cached. A tetrahedron is in
// subdomain k when its circumcentre is. Bad facets are refined first (their
// surface centre is inserted); then bad cells (their circumcentre), unless
// the circumcentre lies in the surface Delaunay ball of a facet of the
// complex that it would destroy, which is refined instead (Shewchuk 1998;
// Rineau & Yvinec 2007). Both queues are updated from each insertion's
// cavity only.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "mesher/facet_map.hpp"
#include "tessa/criteria.hpp"
#include "tessa/domain.hpp"
#include "tessa/mesh.hpp"
#include "tessa/options.hpp"
#include "triangulation/triangulation.hpp"
#include "util/huge_pages.hpp"

namespace tessa::mesher {

using triangulation::TetId;
using triangulation::Triangulation;
using triangulation::VertexId;

class Refiner {
 public:
  Refiner(const Domain& domain, const MeshCriteria& criteria, const MeshOptions& options);

  // Seeds the triangulation with the domain's initial boundary points.
  // Throws DomainError when the domain is empty.
  void initialize();
  // Seeds the triangulation with the vertices of an existing mesh.
  void initialize_from(const Mesh& mesh);

  // Runs the refinement until the criteria hold or a bound of the options
  // stops it.
  StopReason refine();

  // The complex as flat arrays (vertices used by it only, re-indexed).
  Mesh extract() const;

  const Triangulation& triangulation() const { return tri_; }
  size_t facets_in_complex() const { return facet_info_.size() / 2; }

  // --- the complex, for the optimizers (src/optimize) ----------------------
  // They move vertices with Triangulation::move and then call
  // update_after_move(), which relabels what the move changed: the
  // tetrahedra it created, the facets of their boundary and inside. No
  // refinement queue is fed while `queueing` is off.
  Triangulation& mutable_triangulation() { return tri_; }
  void update_after_move() {
    relabel_after_move();
    refacet_after_move();
  }
  // The two halves of update_after_move. relabel_after_move drops the facets
  // of the deleted tetrahedra and labels the created ones (keeping what the
  // deleted ones had); refacet_after_move then computes the facets of the
  // created tetrahedra. A move refused between the two (on the labels alone)
  // is undone with Triangulation::undo_move and restore_after_undo(), which
  // gives the restored tetrahedra back what they had, without the oracle.
  // After refacet_after_move an undo needs update_after_move instead (the
  // facets on the region's boundary were rewritten).
  void relabel_after_move();
  void refacet_after_move();
  void restore_after_undo();
  // Between relabel_after_move and the next change: the label slot `t` had
  // before the move (one of the deleted slots). Throws InternalError for
  // another slot.
  int label_before_move(TetId t) const;
  void set_queueing(bool on) { queueing_ = on; }
  const Domain& domain() const { return domain_; }
  // Subdomain of t (0 outside, -1 infinite) and the point that decided it.
  int label(TetId t) const { return tets_[t].label; }
  // Bumped whenever slot t gets new content (or is relabelled).
  uint32_t version(TetId t) const { return tets_[t].version; }
  const Vec3& label_point(TetId t) const { return tets_[t].cc; }
  // Facet f of t is in the complex (a boundary or interface facet).
  bool in_complex(TetId t, int f) const { return tets_[t].rmask >> f & 1; }
  uint8_t complex_mask(TetId t) const { return tets_[t].rmask; }
  const FacetInfo& facet(TetId t, int f) const { return *facet_info_.find(4 * t + uint32_t(f)); }
  int vertex_dimension(VertexId v) const { return vdim_[v]; }
  int vertex_index(VertexId v) const { return vindex_[v]; }

 private:
  struct Entry {
    double priority;
    uint32_t slot;  // 4 * tet + facet for facets, tet for cells
    uint32_t version;
    bool forced;  // refine even if the criteria hold (encroached, topology)
  };
  // Largest-first queue, coarsely: entries go to a bucket by the binary
  // logarithm of their priority (a squared radius) in steps of 1/16, and each
  // bucket is a stack. Push and pop are O(1) (a binary heap's comparisons took
  // a tenth of the run), and the last element pushed to a bucket, usually in
  // the region just refined, comes out first: its memory is still in cache.
  class BucketQueue {
   public:
    void push(const Entry& e);
    bool empty() const { return size_ == 0; }
    Entry pop();
    size_t size() const { return size_; }

   private:
    static constexpr int kBuckets = 600 * 16;  // exponents -200 .. 400
    std::vector<std::vector<Entry>> buckets_;  // grown up to the highest bucket used
    std::vector<Entry> forced_;                // before every bucket
    int top_ = -1;                             // highest bucket that may be non-empty
    size_t size_ = 0;
  };

  void grow_arrays();
  void update_all();
  void update_after_insertion(VertexId v);
  void update_tet(TetId t);
  void update_facet(TetId t, int f);
  void clear_facet(TetId t, int f);
  bool facet_is_bad(TetId t, int f, const FacetInfo& info, double& priority) const;
  bool cell_is_bad(TetId t, double& priority) const;
  bool insert_point(const Vec3& p, int dim, int index, TetId hint);
  bool refine_cell(TetId t);
  size_t enforce_manifold();
  bool stop_requested(StopReason& why);

  const Domain& domain_;
  const MeshCriteria& criteria_;
  const MeshOptions& options_;
  Triangulation tri_;

  template <class T>
  using Array = std::vector<T, util::HugePageAllocator<T>>;  // big, grown often
  // Per vertex: dimension and index of the feature it lies on.
  std::vector<int8_t> vdim_;
  std::vector<int32_t> vindex_;
  // Per tetrahedron, in one record (the update after an insertion reads all
  // of it; separate arrays cost a cache miss each): circumcentre, subdomain of
  // it (0 outside, -1 infinite), version (bumped when the slot gets new
  // content), mask of its facets in the complex, and (version << 8 | count)
  // of refused cell insertions.
  struct TetData {
    Vec3 cc;
    int32_t label = -1;
    uint32_t version = 0;
    uint32_t refusals = 0;
    uint8_t rmask = 0;
  };
  Array<TetData> tets_;
  FacetMap facet_info_;  // by packed facet slot, both sides

  BucketQueue facet_queue_, cell_queue_;
  std::chrono::steady_clock::time_point start_;
  double sin2_angle_ = 0;        // sin^2 of the facet angle bound
  double min_facet_radius_ = 0;  // facets this small are never refined: the oracle's error bound
  size_t insertions_ = 0;
  bool queueing_ = true;
  // The optimizers undo moves, which recomputes the same crossings: a small
  // direct-mapped cache of oracle crossings by their exact query (segment
  // endpoints, or ray origin and direction) answers those.
  struct Crossing {
    Vec3 a, b;
    bool ray = false, used = false;
    std::optional<SurfacePoint> result;
  };
  std::vector<Crossing> crossings_;
  std::optional<SurfacePoint> crossing(const Vec3& a, const Vec3& b, bool ray);
  // The same for subdomain queries (labels of the tetrahedra an undo
  // restores).
  struct Label {
    Vec3 p;
    int label = -2;
  };
  std::vector<Label> labels_;
  int subdomain(const Vec3& p);
  std::vector<TetId> created_sorted_;  // scratch of update_after_move
  // What relabel_after_move found in the deleted slots, by slot, for
  // restore_after_undo.
  struct Saved {
    TetId slot;
    TetData data;
    FacetInfo facet[4];
  };
  std::vector<Saved> saved_;
  bool saved_valid_ = false;
};

}  // namespace tessa::mesher
