// The mesh complex (mesher layer): the regular triangulation together with
// what makes it a mesh of the domain — each cell's subdomain, the facets of
// the restricted surface with their patch and surface centre, each vertex's
// dimension and index, the curve edges of protected features — kept up to
// date from the lists of cells each change removes and creates. Refinement,
// protection and the optimizers all edit the mesh through this one object;
// it can check itself against the domain (validate) and turn into a Mesh
// (extract).
//
// Definitions (Boissonnat & Oudot 2005; Rineau & Yvinec 2007):
// - a tetrahedron is in subdomain k when its weighted circumcentre is (the
//   "label point"); infinite tetrahedra are labelled -1, outside ones 0;
// - a facet is in the complex when the domain sees its dual (the segment
//   between its tetrahedra's label points, or the ray from the finite one's
//   along the outward normal of a hull facet) cross a surface patch; the
//   crossing is its surface centre. A domain whose crossings follow labels
//   (Domain::crossings_follow_labels) is only asked for facets whose two
//   sides have different labels.
// Every label point and every dual query is computed from the element
// alone (corners in id order, segments in a fixed direction), so the
// complex is a function of the triangulation, not of the order of the
// changes that made it: validate() recomputes it exactly.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "mesher/facet_map.hpp"
#include "tessa/domain.hpp"
#include "tessa/mesh.hpp"
#include "triangulation/triangulation.hpp"
#include "util/huge_pages.hpp"

namespace tessa::mesher {

using triangulation::TetId;
using triangulation::Triangulation;
using triangulation::VertexId;

using triangulation::FacetSlot;

// What an update brought into the complex, for whoever refines it: the
// created tetrahedra (labelled) and the facets that entered the complex,
// each once, named by the side they were computed from.
struct ComplexDelta {
  std::vector<TetId> cells;
  std::vector<FacetSlot> facets;
  void clear() {
    cells.clear();
    facets.clear();
  }
};

// Direct-mapped caches of oracle answers by their exact query. The
// optimizers undo most of their moves, and an undo asks the same questions
// again (the labels of the restored cells, the crossings of their duals);
// refinement rarely repeats a query and runs without one.
class OracleCache {
 public:
  // Returns the cached answer, or nullptr when the slot holds another query.
  const int* subdomain(const Vec3& p) const;
  void store_subdomain(const Vec3& p, int label);
  const std::optional<SurfacePoint>* crossing(const Vec3& a, const Vec3& b, bool ray) const;
  void store_crossing(const Vec3& a, const Vec3& b, bool ray,
                      const std::optional<SurfacePoint>& result);

 private:
  struct Label {
    Vec3 p;
    int label = -2;  // -2: empty
  };
  struct Crossing {
    Vec3 a, b;
    bool ray = false, used = false;
    std::optional<SurfacePoint> result;
  };
  static size_t hash(std::initializer_list<double> xs, uint64_t seed, size_t size);
  std::vector<Label> labels_ = std::vector<Label>(8192);
  std::vector<Crossing> crossings_ = std::vector<Crossing>(4096);
};

// What the complex keeps per tetrahedron, in one record (an update reads all
// of it; separate arrays cost a cache miss each): the label point, the label,
// the version and the mask of its facets in the complex.
struct CellData {
  Vec3 cc;
  int32_t label = -1;
  uint32_t version = 0;
  uint32_t stamp = 0;  // the update that created it (MeshComplex::update)
  uint8_t rmask = 0;
};

// What relabel() replaced, so that restore() can put it back after the
// triangulation undid the move, without asking the oracle.
class MoveRecord {
 public:
  // The label slot t had before the move (t one of the removed slots).
  // Throws InternalError for another slot or an outdated record.
  int label_before(TetId t) const;

 private:
  friend class MeshComplex;
  struct Saved {
    TetId slot;
    CellData data;
    FacetInfo facet[4];
  };
  std::vector<Saved> saved_;    // by slot
  std::vector<TetId> created_;  // sorted
  bool valid_ = false;
};

// How many queries reached the domain (the caches' hits excluded).
struct OracleCounts {
  uint64_t subdomain = 0, intersect = 0;
};

class MeshComplex {
 public:
  explicit MeshComplex(const Domain& domain);

  const Domain& domain() const { return domain_; }
  const Triangulation& triangulation() const { return tri_; }
  // The triangulation, for the operations that change it; each change must
  // be followed by update() (or by the relabel/refacet/restore steps of a
  // move) with the lists the change reports.
  Triangulation& mutable_triangulation() { return tri_; }

  // --- vertices -------------------------------------------------------------
  // Dimension of the feature a vertex lies on (0 corner, 1 curve, 2 surface,
  // 3 volume) and its index (corner, curve, patch or subdomain).
  int vertex_dimension(VertexId v) const { return vdim_[v]; }
  int vertex_index(VertexId v) const { return vindex_[v]; }
  void set_vertex(VertexId v, int dimension, int index);

  // --- cells ----------------------------------------------------------------
  // Subdomain of t (0 outside, -1 infinite).
  int label(TetId t) const { return cells_[t].label; }
  bool in_domain(TetId t) const { return cells_[t].label > 0; }
  // The weighted circumcentre that decided the label (finite t).
  const Vec3& label_point(TetId t) const { return cells_[t].cc; }
  // Bumped whenever slot t gets new content (or a new label).
  uint32_t version(TetId t) const { return cells_[t].version; }

  // --- facets of the complex ------------------------------------------------
  bool in_complex(TetId t, int f) const { return cells_[t].rmask >> f & 1; }
  uint8_t complex_mask(TetId t) const { return cells_[t].rmask; }
  const FacetInfo& facet(TetId t, int f) const { return *facets_.find(FacetSlot(t, f)); }
  size_t number_of_facets() const { return facets_.size() / 2; }
  // Whether facet f of t (in the complex) is seen from t: the side with the
  // larger label, or on a tie the side whose opposite vertex has the
  // smaller id. The output triangle is oriented from it (its normal points
  // away from t), and every "each facet once" pass uses it.
  bool owns(TetId t, int f) const;
  // Calls f(t, i, info) for every facet of the complex once, from its owner.
  template <class F>
  void for_each_facet(F&& f) const {
    facets_.for_each([&](FacetSlot slot, const FacetInfo& info) {
      if (owns(slot.tet(), slot.facet())) f(slot.tet(), slot.facet(), info);
    });
  }

  // --- curve edges (protected features) -------------------------------------
  // Edges of the triangulation that lie on feature curve `curve` (>= 1).
  void set_curve_edge(VertexId a, VertexId b, int curve);
  int curve_of_edge(VertexId a, VertexId b) const;  // 0: none
  size_t number_of_curve_edges() const { return edges_.size(); }

  // --- building and updating ------------------------------------------------
  // Inserts (p, w) as a vertex on the feature of dimension `dimension` and
  // index `index`, the search starting at `hint` (Triangulation::insert
  // through `ctx`, with its cavity filter when given, and refusing to hide
  // vertices with Hiding::refuse), then updates the complex from ctx's
  // lists; `delta` gets what came in. Returns what the triangulation did (a
  // point that is not inserted changes nothing).
  triangulation::InsertResult insert(triangulation::Context& ctx, const Vec3& p, double w,
                                     int dimension, int index, TetId hint, ComplexDelta* delta,
                                     const Triangulation::CavityFilter* accept = nullptr,
                                     Triangulation::Hiding hiding = Triangulation::Hiding::allow);
  // Recomputes every label and every facet. With `delta`, every cell and
  // every facet of the complex is listed in it.
  void rebuild(ComplexDelta* delta = nullptr);
  // After the triangulation replaced `removed` by `created` (an insertion,
  // or a removal): the created cells get their labels, the facets of the
  // removed ones leave, those of the created ones are computed (oracle
  // queries only for those), and `delta` lists what came in.
  void update(std::span<const TetId> removed, std::span<const TetId> created,
              ComplexDelta* delta = nullptr);
  // A move, in two steps, so that the optimizers can refuse it on the labels
  // alone: relabel drops the facets of `removed` and labels `created`,
  // keeping what it replaced in `record`; refacet then computes the facets of
  // the created cells. A move refused between the two is undone by the
  // triangulation, then by restore(), fed the undo's lists and the slots the
  // restored cells had before (Context::undo_origins), which gives
  // them back their labels and facets without the oracle. After refacet an
  // undo is an ordinary update().
  void relabel(std::span<const TetId> removed, std::span<const TetId> created, MoveRecord& record);
  void refacet(MoveRecord& record);
  void restore(std::span<const TetId> removed, std::span<const TetId> created,
               std::span<const TetId> origins, MoveRecord& record);
  // A move may also be refused before relabel, from what label_of() says of
  // a few created cells: the complex never saw it, and after the
  // triangulation's undo only the restored cells that came back in another
  // slot than before (created[i] != origins[i]) move, with their facets.
  void reslot(std::span<const TetId> created, std::span<const TetId> origins);
  // The label relabel() would give finite cell t, without storing it
  // (-1 for an infinite cell).
  int label_of(TetId t);

  // The optimizers ask the same questions again and again (undos): give the
  // complex a cache of oracle answers for that time, or take it away.
  void set_oracle_cache(std::unique_ptr<OracleCache> cache) { cache_ = std::move(cache); }
  const OracleCounts& oracle_counts() const { return counts_; }
  // Subdomain of a point, through the cache when there is one.
  int subdomain(const Vec3& p);

  // --- output and checking --------------------------------------------------
  // The mesh as flat arrays, in one pass over the tetrahedra: every cell in
  // the domain and every facet of the complex, with the vertices they use
  // (re-indexed in order of first use), curve edges and corners.
  Mesh extract() const;
  // Recomputes every label and every facet's membership, patch and centre
  // from the domain (no cache) and compares them with what the complex
  // holds; also the triangulation's own validity and the per-slot bookkeeping
  // (facets stored on both sides, masks). A debug option and a test helper.
  triangulation::ValidityReport validate() const;

 private:
  void grow_arrays();
  void label_cell(TetId t);
  // Clears and recomputes facet f of t (both sides); true when it is in the
  // complex.
  bool compute_facet(TetId t, int f);
  void clear_facet(TetId t, int f);
  std::optional<SurfacePoint> crossing(const Vec3& a, const Vec3& b, bool ray);
  // The oracle query that decides whether facet f of t is in the complex,
  // given the labels of its two sides: a segment between the label points
  // or a ray out of the hull, the same whichever side asks (so that the
  // complex depends on the triangulation alone, not on its history);
  // asked == false when no query is needed (the facet is not in it).
  struct DualQuery {
    bool asked = false, ray = false;
    Vec3 a, b;  // segment ends, or ray origin and direction
  };
  DualQuery dual_query(TetId t, int f, int label_t, int label_n) const;
  // The corners' weighted circumcentre, in increasing id order.
  Vec3 circumcentre(TetId t) const;

  const Domain& domain_;
  const bool follow_labels_;
  Triangulation tri_;
  template <class T>
  using Array = std::vector<T, util::HugePageAllocator<T>>;  // big, grown often
  Array<CellData> cells_;
  std::vector<MoveRecord::Saved> reslot_scratch_;
  FacetMap facets_;  // by packed facet slot, both sides
  std::vector<int8_t> vdim_;
  std::vector<int32_t> vindex_;
  std::unordered_map<uint64_t, int> edges_;  // (min id << 32 | max id) -> curve
  uint32_t stamp_ = 0;                       // of the current update
  std::unique_ptr<OracleCache> cache_;
  OracleCounts counts_;
};

}  // namespace tessa::mesher
