// The regular (weighted Delaunay) triangulation of a set of weighted points in
// 3D: the core data structure of the pipeline (triangulation layer; the mesher
// and the optimizers build on it).
//
// Storage is flat and index based (DESIGN.md): per tetrahedron four vertex ids
// and four neighbour slots packed as 4*tet + facet (FacetSlot); per vertex its point,
// weight and one incident tetrahedron. A ghost vertex (kGhost) stands for
// infinity: every facet of the convex hull is the base of one infinite
// tetrahedron whose fourth vertex is the ghost, so every facet has exactly two
// tetrahedra and no bounding super-tetrahedron is needed.
//
// Conventions
// - Finite tetrahedra are positively oriented: orient3d(p0,p1,p2,p3) > 0.
// - Facet f of a tetrahedron is the one opposite its vertex f; kFacet[f] lists
//   its vertices so that vertex f is on the positive side of them.
// - An infinite tetrahedron is positively oriented in the limit: replacing the
//   ghost by any point strictly beyond its hull facet gives a positive tetrahedron.
// - Insertion is Bowyer-Watson with the power test (Edelsbrunner & Shah 1996
//   for regular triangulations), exact with symbolic perturbation by vertex
//   id (see geometry/predicates.hpp): the triangulation is the regular
//   triangulation of the perturbed weighted points, hence unique and
//   independent of insertion order.
// - A point whose power test says it lies above the lifted lower hull is
//   hidden: it is reported, not stored as a vertex. A new point may also hide
//   existing vertices; they are reported and leave the triangulation.
//   Removing a vertex does not bring back points it had hidden.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "geometry/vec3.hpp"
#include "util/huge_pages.hpp"

namespace tessa::triangulation {

using geometry::Vec3;

using VertexId = uint32_t;
using TetId = uint32_t;
inline constexpr VertexId kGhost = std::numeric_limits<VertexId>::max();
inline constexpr VertexId kNoVertex = kGhost - 1;
inline constexpr TetId kNoTet = std::numeric_limits<TetId>::max();

// Limits of the 32-bit ids. Tetrahedron ids stay below kMaxTets, so that a
// FacetSlot (4*tet + facet in 32 bits) never reaches FacetSlot::kNone; vertex
// ids stay below kMaxVertices, where the reserved values begin (a free slot's
// mark, kNoVertex, kGhost). Going past either throws LimitError.
inline constexpr size_t kMaxTets = (size_t(1) << 30) - 1;
inline constexpr size_t kMaxVertices = size_t(kNoVertex) - 1;
// The tetrahedron capacity to grow to when all `slots` slots are in use: a
// chunk of 1/32 more (at least 1024), never past kMaxTets. Throws LimitError
// when `slots` is kMaxTets already.
size_t grown_tet_capacity(size_t slots);
// Throws LimitError unless n vertex ids (0 .. n-1) are all below kMaxVertices.
void check_vertex_count(size_t n);

// A facet of a tetrahedron in one 32-bit word, 4*tet + facet: how each
// tetrahedron record names the neighbour across its facet f (that
// neighbour's id and the index of the shared facet in it), and an index into
// per-facet arrays of 4 entries per tetrahedron slot. Tetrahedron ids stay
// below kMaxTets, so a packed slot never reaches kNone.
struct FacetSlot {
  static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  uint32_t packed = kNone;

  constexpr FacetSlot() = default;  // none
  constexpr FacetSlot(TetId t, int f) : packed(4 * t + uint32_t(f)) {}
  static constexpr FacetSlot from_packed(uint32_t p) {
    FacetSlot s;
    s.packed = p;
    return s;
  }
  constexpr TetId tet() const { return packed >> 2; }
  constexpr int facet() const { return int(packed & 3); }
  constexpr bool is_none() const { return packed == kNone; }
  constexpr size_t index() const { return packed; }  // 4*tet + facet, as an array index
  friend constexpr bool operator==(FacetSlot, FacetSlot) = default;
};
static_assert(FacetSlot(TetId(kMaxTets - 1), 3).packed < FacetSlot::kNone);

// Vertices of facet f (opposite vertex f), ordered so that vertex f lies on
// their positive side: orient3d(p[kFacet[f][0]], p[kFacet[f][1]], p[kFacet[f][2]], p[f]) > 0.
inline constexpr int kFacet[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

enum class VertexState : uint8_t {
  active,   // a vertex of the triangulation
  pending,  // inserted while the points were still coplanar; placed once 3D
  hidden,   // hidden by a heavier point (or a duplicate of an existing vertex)
  removed,  // removed by remove()
};

enum class InsertStatus : uint8_t {
  inserted,   // a new vertex
  pending,    // stored; the triangulation is not yet three-dimensional
  duplicate,  // same position as an existing vertex with at least the same weight:
              // the result's vertex is that existing vertex
  hidden,     // hidden by the existing vertices: not stored
  rejected,   // refused (by the caller's cavity filter, or an insertion or move with Hiding::refuse
              // that would hide a vertex): nothing changed
};

struct InsertResult {
  VertexId vertex = kNoVertex;
  InsertStatus status = InsertStatus::inserted;
  uint32_t hidden_vertices = 0;  // existing vertices this point hid
};

// Outcome of validate(): ok, or the first violation found, in words.
struct ValidityReport {
  bool ok = true;
  std::string message;
  explicit operator bool() const { return ok; }
};

// Dual of a facet: the segment between the weighted circumcentres of its two
// tetrahedra, or, for a convex-hull facet, the ray from the finite one's centre
// along the facet's outward normal.
struct DualOfFacet {
  bool is_ray = false;
  Vec3 source;
  Vec3 target_or_direction;  // segment end, or ray direction (not normalised)
};

// How the moves went: star kept, region re-coned (with one 2-3 flip, of
// those), or removal and re-insertion.
struct MoveStats {
  uint64_t in_place = 0, recone = 0, recone_flip = 0, general = 0;
};

// The state of the operations on a triangulation, apart from the
// triangulation itself. Every operation that changes a triangulation
// (insert, insert_bulk, remove, move, undo_move) and every query that marks
// tetrahedra while it searches (locate, incident_tets, adjacent_vertices,
// find_edge, find_facet) takes a Context, and writes there everything it
// writes besides the shared triangulation:
// - its scratch buffers, and one visit-mark byte per tetrahedron slot (0
//   between operations; grown to the triangulation's capacity on use);
// - the lists of its last operation: removed(), created(), undo_origins();
// - the journal of its last move, which undo_move, tets_before_move and
//   point_before_move read;
// - the walk's state: the tetrahedron a walk without a hint starts from
//   (where the context's last operation ended) and the random generator of
//   its facet order;
// - its counters: move_stats(), locate_fallbacks().
// The triangulation holds what is shared: the vertices, the tetrahedra, their
// free list and counts. A context may serve several triangulations (a start
// tetrahedron from another one is only a worse start; its lists are those of
// its last operation, on whichever triangulation that was), but its journal
// belongs to one triangulation and one moment: it undoes the move while that
// is the triangulation's last change through any context, and not once the
// triangulation was cleared, copied or assigned to. (Threads working at once
// will need a finer test: that nothing changed the move's region.)
//
// The aim: two threads working on one triangulation at once, in disjoint
// regions, one context each. That is not possible yet: the shared part (the
// free list, the counts, the growth of the arrays) is not synchronised, so
// operations must not overlap in time whatever their contexts. The
// sequential code gives each stage its own context and runs one operation
// at a time.
class Context {
 public:
  Context();
  ~Context();
  Context(Context&&) noexcept;  // the moved-from context is like a new one once used
  Context& operator=(Context&&) noexcept;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // What the context's last insertion, removal, move or undo changed: ids of
  // the tetrahedra it deleted or changed (as they were; now dead or reused)
  // and of those it created or changed. An id may be in both lists (slots
  // are reused). After insert_bulk: its last insertion's. Empty after an
  // insertion that was hidden, a duplicate or rejected; not touched by
  // insertions while the triangulation is not yet 3D. The mesher updates its
  // queues from them.
  std::span<const TetId> removed() const;
  std::span<const TetId> created() const;
  // After undo_move: undo_origins()[i] is the slot that created()[i] had
  // before the move.
  std::span<const TetId> undo_origins() const;
  // Moves through this context since it was made or reset.
  const MoveStats& move_stats() const;
  // Walks through this context that exceeded their budget and fell back to a scan.
  uint64_t locate_fallbacks() const;

  // Back to the state of a new context (lists, journal, walk, counters),
  // keeping the buffers' memory.
  void reset();

 private:
  friend class Triangulation;
  // Everything above and the buffers, behind one pointer: the insertion
  // loop then reaches all of it from one base register besides the
  // triangulation's (a second one measured spills in the cavity search).
  struct State;  // triangulation_impl.hpp
  std::unique_ptr<State> state_;
};

// A copy has the same vertices and tetrahedra in the same slots, and none of
// any context's state: no journal applies to the copy, nor to a triangulation
// that was assigned to. A moved-from triangulation may only be cleared,
// assigned to or destroyed.
class Triangulation {
 public:
  Triangulation();
  ~Triangulation();
  Triangulation(const Triangulation&);
  Triangulation& operator=(const Triangulation&);
  Triangulation(Triangulation&&) noexcept;
  Triangulation& operator=(Triangulation&&) noexcept;

  // --- construction -------------------------------------------------------
  // Inserts one weighted point. `hint` is a tetrahedron at or near the point
  // (the mesher always knows one); kNoTet starts from where ctx's last
  // operation ended. Throws InputError for non-finite or out-of-range
  // coordinates or weight, LimitError when the ids run out (kMaxVertices,
  // kMaxTets). ctx.removed() / ctx.created() then list the insertion's
  // cavity and the tetrahedra that replaced it.
  InsertResult insert(Context& ctx, const Vec3& p, double weight = 0.0, TetId hint = kNoTet);

  // Same, but `accept` first sees the conflict zone (the tetrahedra the
  // insertion would delete) and may refuse it: the mesher refines an
  // encroached surface facet instead of inserting a cell's circumcentre, and
  // so computes the zone once instead of twice. With Hiding::refuse an
  // insertion that would hide existing vertices (weights) is refused as
  // well, before anything changes: removing the new vertex could not bring
  // them back. A refusal returns rejected.
  using CavityFilter = std::function<bool(std::span<const TetId> cavity)>;
  enum class Hiding { allow, refuse };
  InsertResult insert(Context& ctx, const Vec3& p, double weight, TetId hint,
                      const CavityFilter& accept, Hiding hiding = Hiding::allow);

  // Inserts many points in a spatially coherent order (BRIO rounds, each sorted
  // along a Hilbert curve). `weights` is empty (all zero) or one per point.
  // Returns, per input point in input order, its vertex id: the new vertex, the
  // existing vertex it duplicates, or kNoVertex when it is hidden. With
  // BulkIds::spatial (the default, and faster: memory follows the insertion
  // order) the new ids follow the insertion order; with BulkIds::input they
  // follow the input order. Deterministic for a given seed (and state of ctx).
  // Throws InputError if a point is out of range, LimitError if the vertex
  // ids would run out (nothing is inserted then in either case).
  enum class BulkIds { spatial, input };
  std::vector<VertexId> insert_bulk(Context& ctx, std::span<const Vec3> points,
                                    std::span<const double> weights = {}, uint64_t seed = 1,
                                    BulkIds ids = BulkIds::spatial);

  // Removes an active vertex and retriangulates its hole so that the result is
  // the regular triangulation of the remaining vertices. Throws InputError if
  // the vertex is not active or the remaining vertices would span less than 3D.
  void remove(Context& ctx, VertexId v);

  // Changes the position and/or weight of an active vertex, keeping its id;
  // the result is the regular triangulation of the updated set. Returns the
  // status of the re-insertion (inserted, or hidden/duplicate, in which case
  // the vertex has left the triangulation and is in state hidden). When the
  // star keeps its combinatorics only the point changes (no tetrahedron is
  // rebuilt); when the new place sees the whole region the move changes, the
  // region is re-coned from it, with one 2-3 flip where one facet of the cone
  // is not locally regular; otherwise the vertex is removed and inserted
  // again (ctx.move_stats() counts them). Afterwards ctx.removed() lists the
  // tetrahedra that existed before and were deleted or changed, ctx.created()
  // the tetrahedra that are new or changed (ids may appear in both: slots are
  // reused). Moving a vertex back restores the same triangulation
  // (uniqueness), possibly with other tetrahedron ids.
  //
  // With Hiding::refuse a move that would leave v hidden or a duplicate,
  // or hide other vertices (possible with weights only), is refused instead:
  // it returns rejected, leaves the triangulation as it was, tetrahedron ids
  // included, and empties both lists.
  InsertStatus move(Context& ctx, VertexId v, const Vec3& p, double weight,
                    Hiding hiding = Hiding::allow);
  InsertStatus move(Context& ctx, VertexId v, const Vec3& p) { return move(ctx, v, p, weight(v)); }
  // Undoes ctx's last operation, which must be a move that returned inserted
  // and the triangulation's last change: the same triangulation as before it
  // (possibly in other slots), without recomputing anything. ctx.removed()
  // and ctx.created() then describe the undo, and ctx.undo_origins()[i] is
  // the slot that ctx.created()[i] had before the move. Throws InternalError
  // otherwise.
  void undo_move(Context& ctx);
  // After a move that can be undone: the tetrahedra it deleted as they were,
  // their slots then and four vertices each, and the moved vertex's place
  // before it. Throws InternalError otherwise.
  void tets_before_move(const Context& ctx, std::vector<TetId>& slots,
                        std::vector<VertexId>& vertices) const;
  Vec3 point_before_move(const Context& ctx) const;

  // Removes everything, keeping the arrays' memory. No context's journal
  // applies afterwards; the contexts keep the rest of their state (a walk
  // start from before is then only a worse start, as one from another
  // triangulation), and Context::reset makes one like new.
  void clear();

  // Reserves the triangulation's arrays for about n vertices (a context's
  // marks grow to the tetrahedron array when the context is used).
  void reserve(size_t n_vertices);

  // --- point location -----------------------------------------------------
  // A tetrahedron whose closure contains p (finite), or an infinite
  // tetrahedron whose hull facet p lies strictly beyond. Visibility walk with
  // random facet order (cannot cycle forever: after a step budget it falls
  // back to a scan). Requires dimension() == 3.
  TetId locate(Context& ctx, const Vec3& p, TetId hint = kNoTet) const;

  // --- sizes and state ----------------------------------------------------
  int dimension() const { return dimension_; }  // 3 once four points span 3D, else -1
  size_t number_of_vertices() const { return n_active_vertices_; }
  size_t number_of_finite_tets() const { return n_tets_ - n_infinite_tets_; }
  size_t number_of_tets() const { return n_tets_; }  // finite + infinite
  size_t number_of_hidden() const { return n_hidden_; }
  size_t vertex_capacity() const { return points_.size(); }  // ids are below this
  size_t tet_capacity() const { return n_slots_; }           // ids are below this
  bool is_weighted() const { return weighted_; }
  // Bytes held by the triangulation's own arrays: the vertices' points,
  // weights, incident tetrahedra and states, the tetrahedron records and the
  // free list. The contexts' marks and buffers are theirs, not counted here.
  size_t memory_bytes() const;

  // --- vertices -----------------------------------------------------------
  const Vec3& point(VertexId v) const { return points_[v]; }
  double weight(VertexId v) const { return weighted_ ? weights_[v] : 0.0; }
  VertexState state(VertexId v) const { return vstate_[v]; }
  bool is_active(VertexId v) const {
    return v < vstate_.size() && vstate_[v] == VertexState::active;
  }
  TetId incident_tet(VertexId v) const { return vertex_tet_[v]; }

  // --- tetrahedra ---------------------------------------------------------
  bool is_tet(TetId t) const { return t < tet_capacity() && records_[t].v[0] != kDeadMark; }
  VertexId vertex(TetId t, int i) const { return records_[t].v[i]; }
  const VertexId* vertices(TetId t) const { return records_[t].v; }
  TetId neighbor(TetId t, int f) const { return records_[t].adj[f].tet(); }
  int mirror_index(TetId t, int f) const { return records_[t].adj[f].facet(); }
  // The neighbour across facet f and the shared facet's index there, in one word.
  FacetSlot neighbor_slot(TetId t, int f) const { return records_[t].adj[f]; }
  bool is_infinite(TetId t) const {
    const VertexId* v = records_[t].v;
    return (v[0] == kGhost) | (v[1] == kGhost) | (v[2] == kGhost) | (v[3] == kGhost);
  }
  int index_of(TetId t, VertexId v) const;  // position of v in t, or -1
  int ghost_index(TetId t) const { return index_of(t, kGhost); }

  // Calls f(t) for every live tetrahedron (finite and infinite) in id order.
  template <class F>
  void for_each_tet(F&& f) const {
    const TetId n = TetId(tet_capacity());
    for (TetId t = 0; t < n; ++t)
      if (records_[t].v[0] != kDeadMark) f(t);
  }
  template <class F>
  void for_each_finite_tet(F&& f) const {
    for_each_tet([&](TetId t) {
      if (!is_infinite(t)) f(t);
    });
  }

  // --- adjacency queries ----------------------------------------------------
  // All tetrahedra incident to vertex v (finite and infinite), appended to out.
  void incident_tets(Context& ctx, VertexId v, std::vector<TetId>& out) const;
  // Vertices adjacent to v (may include kGhost), appended to out.
  void adjacent_vertices(Context& ctx, VertexId v, std::vector<VertexId>& out) const;
  // Tetrahedra around the edge (vertex(t,i), vertex(t,j)), in circular order
  // starting with t, appended to out.
  void tets_around_edge(TetId t, int i, int j, std::vector<TetId>& out) const;
  // The tetrahedra sharing an edge given by its two vertices; false if no such edge.
  bool find_edge(Context& ctx, VertexId a, VertexId b, TetId& t, int& i, int& j) const;
  // A tetrahedron t and facet index f with facet f of t = {a,b,c}; false if absent.
  bool find_facet(Context& ctx, VertexId a, VertexId b, VertexId c, TetId& t, int& f) const;

  // --- duals ----------------------------------------------------------------
  // Weighted circumcentre (power vertex) of a finite tetrahedron.
  Vec3 dual(TetId t) const;
  // Dual of facet f of t; t or its neighbour must be finite, and the facet
  // itself must be finite (not contain the ghost).
  DualOfFacet dual(TetId t, int f) const;

  // --- conflict test (exposed for the mesher and the tests) ----------------
  // True when weighted point (p, w) with SoS key `key` is in conflict with t
  // (its power with respect to t's orthogonal sphere is negative, after
  // perturbation). For an infinite t: p is strictly beyond the hull facet, or
  // on its plane and in conflict with the finite tetrahedron behind it.
  bool in_conflict(TetId t, const Vec3& p, double w, VertexId key) const;

  // --- checking -------------------------------------------------------------
  // Combinatorics (neighbour symmetry, shared facets, vertex incidences),
  // positive orientation of finite tetrahedra, local regularity of every facet
  // (which, with the others, implies global regularity) and hull convexity.
  ValidityReport validate() const;

 private:
  friend struct TriangulationTestAccess;  // lets the tests corrupt a copy
  friend struct Context::State;           // its journal keeps tetrahedron records
  static constexpr VertexId kDeadMark = kGhost - 2;
  static_assert(kDeadMark == kMaxVertices);
  using State = Context::State;

  // ctx's state (made again if ctx was moved from), its marks as long as the
  // tetrahedron array.
  State& state_of(Context& ctx) const;
  // The same at the start of an operation that changes the triangulation:
  // counts the change; no context has a move to undo any more.
  State& begin(Context& ctx);
  uint8_t* marks(State& S) const;  // S's marks, as long as the tetrahedron array

  VertexId new_vertex(const Vec3& p, double w);
  void check_input(const Vec3& p, double w, size_t index) const;
  void try_make_3d(State& S);
  void build_initial_tet(State& S, VertexId a, VertexId b, VertexId c, VertexId d);
  InsertResult insert_vertex(State& S, VertexId v, TetId hint,
                             const CavityFilter* accept = nullptr);
  TetId new_tet(State& S);
  void kill_tet(TetId t);
  void reserve(State& S, size_t n_vertices);  // reserve(n), and S's marks
  TetId locate_from(State& S, const Vec3& p, TetId start) const;
  TetId locate_scan(const Vec3& p) const;
  bool conflict(TetId t, const Vec3& p, double w, VertexId key) const;
  template <bool kWeighted>
  bool conflict_impl(TetId t, const Vec3& p, double w, VertexId key) const;
  bool conflict_infinite(TetId t, const Vec3& p, double w, VertexId key) const;
  template <bool kWeighted>
  InsertResult insert_vertex_impl(State& S, VertexId v, TetId hint, const CavityFilter* accept);
  bool conflict(TetId t, VertexId v) const { return conflict(t, points_[v], weight(v), v); }
  // The neighbour field that a slot names: across facet s.facet() of s.tet().
  FacetSlot& adj_at(FacetSlot s) { return records_[s.tet()].adj[s.facet()]; }
  void set_adj(TetId t, int f, TetId u, int g) {
    records_[t].adj[f] = FacetSlot(u, g);
    records_[u].adj[g] = FacetSlot(t, f);
  }
  void remove_impl(State& S, VertexId v);
  void restore_removed(State& S, VertexId v);  // see move(): a refused general move
  // Puts v at (p, w) (the weight only in a weighted triangulation) and
  // returns where it was: the two local move paths try a place and go back.
  struct Placement {
    Vec3 p;
    double w;
  };
  Placement place(VertexId v, const Vec3& p, double w);
  bool move_in_place(State& S, VertexId v, const Vec3& p, double w);
  bool move_by_recone(State& S, VertexId v, const Vec3& p, double w);
  struct Flip23 {
    size_t i1, i2;          // the two boundary entries whose cone tetrahedra flip
    VertexId e0, e1, a, b;  // the flipped facet is (v, e0, e1); a, b their apexes
    VertexId t[3][4];       // the new tetrahedra, positively oriented
  };
  bool plan_flip23(const State& S, VertexId v, size_t edge_index, Flip23& flip) const;
  void apply_flip23(State& S, const Flip23& flip);
  bool conflict_with(const VertexId q[4], VertexId x) const;
  void star_cavity(State& S);
  void journal_tets(State& S, std::span<const TetId> tets);
  void collect_star(State& S, VertexId v, std::vector<TetId>& out) const;  // incident_tets
  // ctx's journal is of this triangulation's last change.
  bool can_look_back(const Context& ctx) const;

  template <class T>
  using Array = std::vector<T, util::HugePageAllocator<T>>;
  // vertices
  Array<Vec3> points_;
  Array<double> weights_;  // empty while every weight is zero
  Array<TetId> vertex_tet_;
  Array<VertexState> vstate_;
  // tetrahedra
  // Per tetrahedron one 32-byte record, so that a visit touches one cache
  // line. Indexing an array of records keeps the address arithmetic in
  // size_t: a hand-made 8*t in 32 bits would wrap at 2^29 tetrahedra.
  struct TetRecord {
    VertexId v[4];     // its vertices; v[0] is kDeadMark when the slot is free
    FacetSlot adj[4];  // adj[f]: the neighbour across facet f, and the facet's index there
  };
  static_assert(sizeof(TetRecord) == 32);
  Array<TetRecord> records_;
  std::vector<TetId> free_tets_;               // dead slots to reuse
  static constexpr uint8_t kIn = 1, kOut = 2;  // visit marks (Context::State::mark)
  TetId n_slots_ = 0;                          // tetrahedron slots in use (live or free-listed)

  std::vector<VertexId> pending_;  // points waiting for the triangulation to be 3D

  int dimension_ = -1;
  bool weighted_ = false;
  uint8_t n_candidates_ = 0;  // try_make_3d's search state
  size_t n_active_vertices_ = 0, n_hidden_ = 0;
  size_t n_tets_ = 0, n_infinite_tets_ = 0;

  // Which contents a journal was written on: an id unique in the process,
  // that moves with the contents and is renewed when they are replaced
  // (clear, assignment) or copied.
  class Generation {
   public:
    Generation() : id_(next()) {}
    Generation(const Generation&) : id_(next()) {}
    Generation(Generation&& o) noexcept : id_(o.id_) { o.id_ = next(); }
    Generation& operator=(const Generation&) {
      id_ = next();
      return *this;
    }
    Generation& operator=(Generation&& o) noexcept {
      id_ = o.id_;
      o.id_ = next();
      return *this;
    }
    void renew() { id_ = next(); }
    uint64_t id() const { return id_; }

   private:
    static uint64_t next() noexcept;
    uint64_t id_;
  };
  Generation generation_;
  uint64_t changes_ = 0;  // operations that changed the triangulation, for the journals
};

}  // namespace tessa::triangulation
