// Regular triangulation: insertion (Bowyer-Watson with the power test), point
// location, vertex removal and move, adjacency and dual queries, validity check.
#include "triangulation/triangulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "geometry/constructions.hpp"
#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "triangulation/spatial_sort.hpp"

namespace tessa::triangulation {

using geometry::insphere;
using geometry::insphere_sos;
using geometry::orient3d;
using geometry::power_test;
using geometry::power_test_sos;

namespace {

// Parity of the permutation taking (a0,a1,a2) to (b0,b1,b2): true when even.
// Both triples hold the same three distinct values.
// For the new vertex at position f of a tetrahedron: its three other
// positions i, each with the two positions j, k of the edge that facet i
// (which contains the new vertex) has away from it.
constexpr int8_t kOther[4][3][3] = {{{1, 2, 3}, {2, 1, 3}, {3, 1, 2}},
                                    {{0, 2, 3}, {2, 0, 3}, {3, 0, 2}},
                                    {{0, 1, 3}, {1, 0, 3}, {3, 0, 1}},
                                    {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}}};

bool same_cyclic_order(const VertexId a[3], const VertexId b[3]) {
  int k = 0;
  while (b[k] != a[0]) ++k;
  return b[(k + 1) % 3] == a[1];
}

}  // namespace

// Reusable buffers: nothing in the insertion loop allocates once they are warm.
struct Triangulation::Scratch {
  struct Boundary {
    VertexId v[4];   // vertices of the new tetrahedron
    uint32_t outer;  // packed neighbour slot across the boundary facet
    uint8_t f;       // position of the new vertex in v
  };
  std::vector<TetId> stack;
  std::vector<Boundary> boundary;
  // The cone tetrahedron over facet f of a cavity tetrahedron (vertices tv),
  // with v in place of vertex f, and the outer slot across that facet.
  void add_boundary(const VertexId* tv, int f, VertexId v, uint32_t outer) {
    Boundary b;
    std::memcpy(b.v, tv, sizeof b.v);
    b.v[f] = v;
    b.outer = outer;
    b.f = uint8_t(f);
    boundary.push_back(b);
  }
  // Open-addressing table keyed by an edge (two vertex ids), valued by a packed
  // facet slot; entries are live when their stamp matches.
  struct EdgeSlot {
    uint64_t key;
    uint32_t value;
    uint32_t stamp;
  };
  std::vector<EdgeSlot> edges;
  uint32_t edge_stamp = 0;
  std::vector<uint32_t> vertex_stamp;  // per vertex, for hidden-vertex detection
  uint32_t vstamp = 0;
  std::vector<VertexId> cavity_vertices;

  // removal
  struct FacetKey {
    std::array<VertexId, 3> k;  // sorted vertex ids
    uint32_t slot;              // packed 4*tet + facet
    bool operator<(const FacetKey& o) const { return k < o.k; }
  };
  std::vector<TetId> star, seeds, inside, main_of;
  // move
  std::vector<TetId> removed_first, created_first, removed_all, created_all;
  std::vector<std::pair<uint64_t, uint32_t>> recone_edges;  // (edge, boundary index)
  // The last move's journal, for undo_move(): the vertex, its old point and
  // weight, and the records of the tetrahedra the move deleted (old slot,
  // its 8 words).
  struct Record {
    TetId slot;
    uint32_t w[8];
  };
  std::vector<Record> journal;
  VertexId journal_v = kNoVertex;
  Vec3 journal_p;
  double journal_w = 0;
  bool journal_valid = false, journal_insert = false;
  // A move's insertion step refuses to hide vertices (MoveHiding::refuse).
  bool refuse_hiding = false;
  std::vector<FacetKey> journal_keys;
  std::vector<VertexId> recone_vertices;
  std::vector<VertexId> link;
  std::vector<FacetKey> facets;
  std::vector<uint32_t> wall;
  std::vector<uint8_t> seen;
  std::unique_ptr<Triangulation> sub;

  void reset_edges(size_t n_edges) {
    size_t cap = 64;
    while (cap < 2 * n_edges) cap *= 2;
    if (edges.size() < cap) {
      edges.assign(cap, EdgeSlot{0, 0, 0});
      edge_stamp = 0;
    }
    if (++edge_stamp == 0) {
      for (auto& e : edges) e.stamp = 0;
      edge_stamp = 1;
    }
  }
  // Returns the value stored under key, or inserts value and returns kNoTet.
  uint32_t match_edge(uint64_t key, uint32_t value) {
    const size_t mask = edges.size() - 1;
    size_t h = size_t((key * 0x9E3779B97F4A7C15ull) >> 40) & mask;
    for (;; h = (h + 1) & mask) {
      EdgeSlot& s = edges[h];
      if (s.stamp != edge_stamp) {
        s = EdgeSlot{key, value, edge_stamp};
        return kNoTet;
      }
      // Each edge is shared by exactly two new facets, so a matched entry is
      // never looked up again; it stays (emptying it would cut probe chains).
      if (s.key == key) return s.value;
    }
  }
};

Triangulation::Triangulation() : scratch_(std::make_unique<Scratch>()) {}
Triangulation::~Triangulation() = default;
Triangulation::Triangulation(Triangulation&&) noexcept = default;
Triangulation& Triangulation::operator=(Triangulation&&) noexcept = default;

Triangulation::Triangulation(const Triangulation& o)
    : points_(o.points_),
      weights_(o.weights_),
      vertex_tet_(o.vertex_tet_),
      vstate_(o.vstate_),
      tets_(o.tets_),
      free_tets_(o.free_tets_),
      mark_(o.mark_),
      n_slots_(o.n_slots_),
      pending_(o.pending_),
      scratch_(std::make_unique<Scratch>()),
      dimension_(o.dimension_),
      weighted_(o.weighted_),
      n_candidates_(o.n_candidates_),
      n_active_vertices_(o.n_active_vertices_),
      n_hidden_(o.n_hidden_),
      n_tets_(o.n_tets_),
      n_infinite_tets_(o.n_infinite_tets_),
      last_tet_(o.last_tet_),
      rng_state_(o.rng_state_),
      locate_fallbacks_(o.locate_fallbacks_) {}

Triangulation& Triangulation::operator=(const Triangulation& o) {
  if (this != &o) *this = Triangulation(o);
  return *this;
}

void Triangulation::clear() {
  if (scratch_) scratch_->journal_valid = false;
  // Keeps the buffers' capacity: the removal code clears a small triangulation
  // per call.
  points_.clear();
  weights_.clear();
  vertex_tet_.clear();
  vstate_.clear();
  // tets_ and mark_ keep their size too: slots from 0 up are handed out
  // again by new_tet, whose callers write every word (growing them anew
  // filled a 1024-slot chunk per removal).
  free_tets_.clear();
  n_slots_ = 0;
  pending_.clear();
  cavity_.clear();
  created_.clear();
  undo_origins_.clear();
  move_stats_ = {};
  dimension_ = -1;
  weighted_ = false;
  n_candidates_ = 0;
  n_active_vertices_ = n_hidden_ = n_tets_ = n_infinite_tets_ = 0;
  last_tet_ = kNoTet;
  rng_state_ = 0x9E3779B97F4A7C15ull;
  locate_fallbacks_ = 0;
}

void Triangulation::reserve(size_t n) {
  points_.reserve(n);
  if (weighted_) weights_.reserve(n);
  vertex_tet_.reserve(n);
  vstate_.reserve(n);
  // About 6.5 tetrahedra per vertex for random points; reserved pages that are
  // never touched cost no memory.
  const size_t nt = n * 7 + 64;
  tets_.reserve(8 * nt);
  mark_.reserve(nt);
}

// Slots below n_slots_ are live or on the free list; beyond it the arrays are
// only capacity.

size_t Triangulation::memory_bytes() const {
  return points_.capacity() * sizeof(Vec3) + weights_.capacity() * sizeof(double) +
         vertex_tet_.capacity() * sizeof(TetId) + vstate_.capacity() +
         tets_.capacity() * sizeof(uint32_t) + mark_.capacity() +
         free_tets_.capacity() * sizeof(TetId);
}

int Triangulation::index_of(TetId t, VertexId v) const {
  const VertexId* tv = &tets_[8 * t];
  for (int i = 0; i < 4; ++i)
    if (tv[i] == v) return i;
  return -1;
}

// ---------------------------------------------------------------------------
// Input

void Triangulation::check_input(const Vec3& p, double w, size_t index) const {
  if (geometry::in_supported_range(p, w)) return;
  std::string what = "point " + std::to_string(index) + " (" + std::to_string(p.x) + ", " +
                     std::to_string(p.y) + ", " + std::to_string(p.z) + ") with weight " +
                     std::to_string(w);
  if (!geometry::is_finite(p) || !std::isfinite(w))
    throw InputError("triangulation: " + what + " is not finite");
  throw InputError("triangulation: " + what +
                   " is outside the supported range (coordinates: 0 or magnitude in "
                   "[2^-120, 2^120]; weights: 0 or magnitude in [2^-240, 2^240])");
}

VertexId Triangulation::new_vertex(const Vec3& p, double w) {
  if (points_.size() >= size_t(kDeadMark) - 1)
    throw LimitError("triangulation: too many vertices for 32-bit ids");
  const VertexId v = VertexId(points_.size());
  if (w != 0.0 && !weighted_) {
    weighted_ = true;
    weights_.assign(points_.size(), 0.0);
  }
  points_.push_back(p);
  if (weighted_) weights_.push_back(w);
  vertex_tet_.push_back(kNoTet);
  vstate_.push_back(VertexState::pending);
  // Only weighted insertions look for hidden vertices (and use the stamps).
  if (weighted_ && scratch_->vertex_stamp.size() < points_.size())
    scratch_->vertex_stamp.resize(points_.capacity(), 0);
  return v;
}

InsertResult Triangulation::insert(const Vec3& p, double w, TetId hint) {
  return insert(p, w, hint, CavityFilter());
}

InsertResult Triangulation::insert(const Vec3& p, double w, TetId hint,
                                   const CavityFilter& accept) {
  scratch_->journal_valid = false;
  check_input(p, w, points_.size());
  const VertexId v = new_vertex(p, w);
  if (dimension_ < 3) {
    pending_.push_back(v);
    try_make_3d();
    if (dimension_ < 3) return {v, InsertStatus::pending, 0};
    // The pending points, this one included, were placed by try_make_3d.
    if (vstate_[v] == VertexState::active) return {v, InsertStatus::inserted, 0};
    return {kNoVertex, InsertStatus::hidden, 0};
  }
  InsertResult r = insert_vertex(v, hint, accept ? &accept : nullptr);
  if (r.status != InsertStatus::inserted) {
    // Not stored: give the id back (it is the last one).
    points_.pop_back();
    if (weighted_) weights_.pop_back();
    vertex_tet_.pop_back();
    vstate_.pop_back();
    --n_hidden_;
  }
  return r;
}

std::vector<VertexId> Triangulation::insert_bulk(std::span<const Vec3> pts,
                                                 std::span<const double> ws, uint64_t seed,
                                                 BulkIds ids) {
  scratch_->journal_valid = false;
  if (!ws.empty() && ws.size() != pts.size())
    throw InputError("triangulation: " + std::to_string(ws.size()) + " weights for " +
                     std::to_string(pts.size()) + " points");
  for (size_t i = 0; i < pts.size(); ++i) check_input(pts[i], ws.empty() ? 0.0 : ws[i], i);
  reserve(points_.size() + pts.size());
  const std::vector<uint32_t> order = brio_order(pts, seed);
  // Vertex k of this call is input point order[k] (spatial ids: the points
  // array is then in insertion order, so the walk and the conflict search
  // read memory that the previous insertions just touched), or point k.
  const VertexId base = VertexId(points_.size());
  const bool spatial = ids == BulkIds::spatial;
  for (size_t k = 0; k < pts.size(); ++k) {
    const size_t i = spatial ? order[k] : k;
    new_vertex(pts[i], ws.empty() ? 0.0 : ws[i]);
  }
  std::vector<VertexId> result(pts.size(), kNoVertex);
  for (size_t k = 0; k < pts.size(); ++k) {
    const size_t i = order[k];
    const VertexId v = base + VertexId(spatial ? k : i);
    if (dimension_ < 3) {
      pending_.push_back(v);
      try_make_3d();
      continue;
    }
    const InsertResult r = insert_vertex(v, kNoTet);
    result[i] = r.status == InsertStatus::duplicate ? r.vertex : v;
  }
  // Points placed by try_make_3d or still pending get their own id; points
  // hidden by a later insertion lose it.
  for (size_t k = 0; k < pts.size(); ++k) {
    const size_t i = spatial ? order[k] : k;
    const VertexId v = base + VertexId(k);
    if (vstate_[v] == VertexState::active || vstate_[v] == VertexState::pending)
      result[i] = v;
    else if (result[i] == v)
      result[i] = kNoVertex;
  }
  return result;
}

// Builds the first tetrahedron once four pending points span 3D, then inserts
// the other pending points. Called after each new pending point, it examines
// only that point: the candidates found so far stay at the front of pending_
// ([0] the first point, [1] one different from it, [2] one off their line), so
// all-coplanar input stays linear.
void Triangulation::try_make_3d() {
  std::vector<VertexId>& P = pending_;
  const size_t i = P.size() - 1;
  auto pt = [&](size_t k) -> const Vec3& { return points_[P[k]]; };
  switch (n_candidates_) {
    case 0:
      n_candidates_ = 1;
      return;
    case 1:
      if (!(pt(i) == pt(0))) {
        std::swap(P[1], P[i]);
        n_candidates_ = 2;
      }
      return;
    case 2:
      if (!geometry::collinear(pt(0), pt(1), pt(i))) {
        std::swap(P[2], P[i]);
        n_candidates_ = 3;
      }
      return;
    default:
      if (orient3d(pt(0), pt(1), pt(2), pt(i)) == 0) return;
  }
  std::swap(P[3], P[i]);
  std::vector<VertexId> rest(P.begin() + 4, P.end());
  build_initial_tet(P[0], P[1], P[2], P[3]);
  pending_.clear();
  n_candidates_ = 0;
  // The others in id order: deterministic whatever order they came in.
  std::sort(rest.begin(), rest.end());
  for (VertexId v : rest) insert_vertex(v, kNoTet);
}

TetId Triangulation::new_tet() {
  TetId t;
  if (!free_tets_.empty()) {
    t = free_tets_.back();
    free_tets_.pop_back();
  } else {
    t = n_slots_;
    if (8 * size_t(t) == tets_.size()) {
      // Grow by a chunk: per-tetrahedron resizes cost more than the rest of the
      // loop's bookkeeping, while a chunk of 1/32 touches little memory that
      // is not used soon (capacity reserved but untouched costs no RSS).
      if (t >= kNoTet / 4 - 1)
        throw LimitError("triangulation: too many tetrahedra for 32-bit ids");
      const size_t cap = std::min<size_t>(size_t(t) + std::max<size_t>(1024, t / 32), kNoTet / 4);
      tets_.resize(8 * cap, kDeadMark);
      mark_.resize(cap, 0);
    } else {
      mark_[t] = 0;  // a slot used before the last clear()
    }
    ++n_slots_;
  }
  ++n_tets_;
  return t;
}

void Triangulation::kill_tet(TetId t) {
  if (is_infinite(t)) --n_infinite_tets_;
  tets_[8 * t] = kDeadMark;
  free_tets_.push_back(t);
  --n_tets_;
}

void Triangulation::build_initial_tet(VertexId a, VertexId b, VertexId c, VertexId d) {
  if (orient3d(points_[a], points_[b], points_[c], points_[d]) < 0) std::swap(c, d);
  const TetId t = new_tet();
  const VertexId tv[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) tets_[8 * t + i] = tv[i];
  TetId inf[4];
  for (int f = 0; f < 4; ++f) {
    // Infinite tetrahedron on facet f: (F1, F0, F2, ghost) is positive in the limit.
    const TetId u = new_tet();
    inf[f] = u;
    tets_[8 * u + 0] = tv[kFacet[f][1]];
    tets_[8 * u + 1] = tv[kFacet[f][0]];
    tets_[8 * u + 2] = tv[kFacet[f][2]];
    tets_[8 * u + 3] = kGhost;
    set_adj(t, f, u, 3);
  }
  n_infinite_tets_ += 4;
  // Infinite tetrahedra meet along hull edges: match their ghost facets.
  for (int f = 0; f < 4; ++f)
    for (int i = 0; i < 3; ++i) {
      const TetId u = inf[f];
      const VertexId e0 = tets_[8 * u + (i + 1) % 3], e1 = tets_[8 * u + (i + 2) % 3];
      for (int g = 0; g < 4; ++g) {
        if (g == f) continue;
        const TetId w = inf[g];
        const int j0 = index_of(w, e0), j1 = index_of(w, e1);
        if (j0 < 0 || j1 < 0) continue;
        set_adj(u, i, w, 3 - j0 - j1);  // the remaining finite position of w (0+1+2 = 3)
      }
    }
  for (int i = 0; i < 4; ++i) {
    vertex_tet_[tv[i]] = t;
    vstate_[tv[i]] = VertexState::active;
  }
  n_active_vertices_ += 4;
  dimension_ = 3;
  last_tet_ = t;
}

// ---------------------------------------------------------------------------
// Conflict test and point location

// The conflict test of the insertion loop, inlined there; kWeighted selects
// the power test or the (cheaper) insphere test.
template <bool kWeighted>
[[gnu::always_inline]] inline bool Triangulation::conflict_impl(TetId t, const Vec3& p, double wp,
                                                                VertexId key) const {
  const VertexId* tv = &tets_[8 * t];
  if ((tv[0] == kGhost) | (tv[1] == kGhost) | (tv[2] == kGhost) | (tv[3] == kGhost)) [[unlikely]]
    return conflict_infinite(t, p, wp, key);
  const Vec3 &a = points_[tv[0]], &b = points_[tv[1]], &c = points_[tv[2]], &d = points_[tv[3]];
  if constexpr (!kWeighted) {
    const int s = geometry::detail::insphere_filter(a, b, c, d, p);
    if (s != 0) [[likely]] {
      ++geometry::detail::tls_predicate_stats.insphere_filter;
      return s > 0;
    }
    return insphere_sos(a, tv[0], b, tv[1], c, tv[2], d, tv[3], p, key) > 0;
  } else {
    const double* w = weights_.data();
    const double wa = w[tv[0]], wb = w[tv[1]], wc = w[tv[2]], wd = w[tv[3]];
    const int s = power_test(a, wa, b, wb, c, wc, d, wd, p, wp);
    if (s != 0) [[likely]]
      return s > 0;
    return power_test_sos(a, wa, tv[0], b, wb, tv[1], c, wc, tv[2], d, wd, tv[3], p, wp, key) > 0;
  }
}

bool Triangulation::conflict_infinite(TetId t, const Vec3& p, double wp, VertexId key) const {
  const VertexId* tv = &tets_[8 * t];
  const int g = index_of(t, kGhost);
  const Vec3* q[4];
  for (int i = 0; i < 4; ++i) q[i] = i == g ? &p : &points_[tv[i]];
  const int o = orient3d(*q[0], *q[1], *q[2], *q[3]);
  if (o != 0) return o > 0;
  // On the plane of the hull facet: decided by the finite tetrahedron behind
  // it, whose orthogonal sphere cuts that plane in the facet's orthogonal
  // circle (and whose opposite vertex never decides the perturbation).
  return conflict(neighbor(t, g), p, wp, key);
}

bool Triangulation::conflict(TetId t, const Vec3& p, double wp, VertexId key) const {
  if (weighted_ || wp != 0.0) {
    if (!weighted_) {
      // An unweighted triangulation queried with a weighted point.
      const VertexId* tv = &tets_[8 * t];
      if (is_infinite(t)) return conflict_infinite(t, p, wp, key);
      const Vec3 &a = points_[tv[0]], &b = points_[tv[1]], &c = points_[tv[2]], &d = points_[tv[3]];
      const int s = power_test(a, 0, b, 0, c, 0, d, 0, p, wp);
      if (s != 0) return s > 0;
      return power_test_sos(a, 0, tv[0], b, 0, tv[1], c, 0, tv[2], d, 0, tv[3], p, wp, key) > 0;
    }
    return conflict_impl<true>(t, p, wp, key);
  }
  return conflict_impl<false>(t, p, wp, key);
}

bool Triangulation::in_conflict(TetId t, const Vec3& p, double w, VertexId key) const {
  return conflict(t, p, w, key);
}

TetId Triangulation::locate(const Vec3& p, TetId hint) const {
  if (dimension_ < 3) throw InputError("triangulation: locate() needs a 3D triangulation");
  return locate_from(p, hint);
}

TetId Triangulation::locate_from(const Vec3& p, TetId t) const {
  if (t == kNoTet || t >= tet_capacity() || tets_[8 * t] == kDeadMark) t = last_tet_;
  if (t == kNoTet || t >= tet_capacity() || tets_[8 * t] == kDeadMark) {
    t = 0;
    while (tets_[8 * t] == kDeadMark) ++t;
  }
  if (is_infinite(t)) t = neighbor(t, ghost_index(t));
  // Visibility walk, crossing a facet that separates t from p; the facet order
  // is random so that the walk cannot cycle forever (Devillers, Pion &
  // Teillaud 2002), and the step budget makes even bad luck finite.
  const size_t budget = 64 + 4 * n_tets_;
  TetId prev = kNoTet;
  for (size_t step = 0; step < budget; ++step) {
    const VertexId* tv = &tets_[8 * t];
    // The next tetrahedron is one of these: start loading them all while the
    // orientation tests decide which.
    for (int f = 0; f < 4; ++f) __builtin_prefetch(&tets_[8 * size_t(tv[4 + f] >> 2)]);
    rng_state_ ^= rng_state_ << 13;
    rng_state_ ^= rng_state_ >> 7;
    rng_state_ ^= rng_state_ << 17;
    const int r = int(rng_state_ & 3);
    TetId next = kNoTet;
    for (int k = 0; k < 4; ++k) {
      const int f = (r + k) & 3;
      const TetId n = tets_[8 * t + 4 + f] >> 2;
      if (n == prev) continue;
      const Vec3& a = points_[tv[kFacet[f][0]]];
      const Vec3& b = points_[tv[kFacet[f][1]]];
      const Vec3& c = points_[tv[kFacet[f][2]]];
      if (orient3d(a, b, c, p) < 0) {
        next = n;
        break;
      }
    }
    if (next == kNoTet) return t;
    prev = t;
    t = next;
    if (is_infinite(t)) return t;
  }
  ++locate_fallbacks_;
  return locate_scan(p);
}

TetId Triangulation::locate_scan(const Vec3& p) const {
  TetId outside = kNoTet;
  for (TetId t = 0; t < tet_capacity(); ++t) {
    if (tets_[8 * t] == kDeadMark) continue;
    const VertexId* tv = &tets_[8 * t];
    if (is_infinite(t)) {
      if (outside != kNoTet) continue;
      const int g = ghost_index(t);
      const Vec3* q[4];
      for (int i = 0; i < 4; ++i) q[i] = i == g ? &p : &points_[tv[i]];
      if (orient3d(*q[0], *q[1], *q[2], *q[3]) > 0) outside = t;
      continue;
    }
    bool inside = true;
    for (int f = 0; f < 4 && inside; ++f)
      inside = orient3d(points_[tv[kFacet[f][0]]], points_[tv[kFacet[f][1]]],
                        points_[tv[kFacet[f][2]]], p) >= 0;
    if (inside) return t;
  }
  if (outside == kNoTet) throw InternalError("triangulation: point location found no tetrahedron");
  return outside;
}

// ---------------------------------------------------------------------------
// Insertion

InsertResult Triangulation::insert_vertex(VertexId v, TetId hint, const CavityFilter* accept) {
  return weighted_ ? insert_vertex_impl<true>(v, hint, accept)
                   : insert_vertex_impl<false>(v, hint, accept);
}

// Replaces the cavity (cavity_, marked kIn, its boundary in S.boundary with
// the outer neighbours marked kOut) by the cone from v over its boundary,
// reusing the cavity's slots; clears the marks and fills created_.
void Triangulation::star_cavity() {
  Scratch& S = *scratch_;
  uint8_t* mark = mark_.data();
  created_.clear();
  for (TetId c : cavity_)
    if (is_infinite(c)) --n_infinite_tets_;
  S.reset_edges(S.boundary.size() * 3 / 2 + 1);
  size_t reuse = 0;
  for (const auto& b : S.boundary) {
    TetId t;
    if (reuse < cavity_.size()) {
      t = cavity_[reuse++];
    } else {
      t = new_tet();
      mark = mark_.data();
    }
    created_.push_back(t);
    mark[t] = 0;
    VertexId* tv = &tets_[8 * t];
    std::memcpy(tv, b.v, sizeof b.v);
    bool infinite = false;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == kGhost)
        infinite = true;
      else
        vertex_tet_[tv[i]] = t;
    }
    n_infinite_tets_ += infinite;
    tets_[8 * t + 4 + b.f] = b.outer;
    tets_[slot_index(b.outer)] = 4 * t + b.f;
    // The three facets through v: matched with their twins by the edge they
    // have opposite to v's side.
    for (int k = 0; k < 3; ++k) {
      const int i = kOther[b.f][k][0];
      const VertexId e0 = tv[kOther[b.f][k][1]], e1 = tv[kOther[b.f][k][2]];
      const uint64_t key = e0 < e1 ? (uint64_t(e0) << 32 | e1) : (uint64_t(e1) << 32 | e0);
      const uint32_t twin = S.match_edge(key, 4 * t + uint32_t(i));
      if (twin != kNoTet) {
        tets_[8 * t + 4 + i] = twin;
        tets_[slot_index(twin)] = 4 * t + uint32_t(i);
      }
    }
  }
  for (const auto& b : S.boundary) mark[b.outer >> 2] = 0;
  // Cavity slots not reused (v hid vertices, or a move's region had more
  // tetrahedra than boundary facets) are freed.
  for (; reuse < cavity_.size(); ++reuse) {
    const TetId c = cavity_[reuse];
    tets_[8 * c] = kDeadMark;
    mark[c] = 0;
    free_tets_.push_back(c);
    --n_tets_;
  }
}

template <bool kWeighted>
InsertResult Triangulation::insert_vertex_impl(VertexId v, TetId hint, const CavityFilter* accept) {
  Scratch& S = *scratch_;
  const Vec3& p = points_[v];
  const TetId t0 = locate_from(p, hint);
  cavity_.clear();
  created_.clear();

  if (!is_infinite(t0)) {
    // A point at an existing vertex is a duplicate unless it is heavier.
    for (int i = 0; i < 4; ++i) {
      const VertexId u = tets_[8 * t0 + i];
      if (points_[u] == p && weight(v) <= weight(u)) {
        vstate_[v] = VertexState::hidden;
        ++n_hidden_;
        return {u, InsertStatus::duplicate, 0};
      }
    }
  }
  const double wv = kWeighted ? weights_[v] : 0.0;
  if (!conflict_impl<kWeighted>(t0, p, wv, v)) {
    vstate_[v] = VertexState::hidden;
    ++n_hidden_;
    return {kNoVertex, InsertStatus::hidden, 0};
  }

  // Conflict zone: depth-first search from t0 through conflicting neighbours.
  // Marks: kIn for the cavity, kOut for tested neighbours outside it; both
  // are cleared again below (all of them are boundary neighbours or reused).
  uint8_t* mark = mark_.data();
  S.stack.clear();
  S.boundary.clear();
  mark[t0] = kIn;
  cavity_.push_back(t0);
  // Breadth first, with cavity_ as the queue: a tetrahedron found in conflict
  // has its record in cache, so its neighbours' records are prefetched then
  // and have arrived by the time it is expanded.
  for (int f = 0; f < 4; ++f) __builtin_prefetch(&tets_[8 * size_t(tets_[8 * t0 + 4 + f] >> 2)]);
  for (size_t q = 0; q < cavity_.size(); ++q) {
    const TetId c = cavity_[q];
    for (int f = 0; f < 4; ++f) {
      const uint32_t slot = tets_[8 * c + 4 + f];
      const TetId n = slot >> 2;
      if (mark[n] == kIn) continue;
      if (mark[n] != kOut) {
        if (conflict_impl<kWeighted>(n, p, wv, v)) {
          mark[n] = kIn;
          cavity_.push_back(n);
          for (int g = 0; g < 4; ++g)
            __builtin_prefetch(&tets_[8 * size_t(tets_[8 * n + 4 + g] >> 2)]);
          continue;
        }
        mark[n] = kOut;
      }
      S.add_boundary(&tets_[8 * c], f, v, slot);
    }
  }

  if (accept && !(*accept)(cavity_)) {
    for (TetId c : cavity_) mark[c] = 0;
    for (const auto& b : S.boundary) mark[b.outer >> 2] = 0;
    cavity_.clear();
    vstate_[v] = VertexState::hidden;  // given back by insert()
    ++n_hidden_;
    return {kNoVertex, InsertStatus::rejected, 0};
  }

  // Vertices inside the cavity but on no boundary facet are hidden by v.
  uint32_t n_hidden_by_v = 0;
  if constexpr (kWeighted) {
    if (++S.vstamp == 0) {
      std::fill(S.vertex_stamp.begin(), S.vertex_stamp.end(), 0u);
      S.vstamp = 1;
    }
    const uint32_t on_boundary = S.vstamp;
    for (const auto& b : S.boundary)
      for (int i = 0; i < 4; ++i)
        if (b.v[i] != kGhost) S.vertex_stamp[b.v[i]] = on_boundary;
    if (S.refuse_hiding) {
      const bool hides = std::any_of(cavity_.begin(), cavity_.end(), [&](TetId c) {
        for (int i = 0; i < 4; ++i) {
          const VertexId u = tets_[8 * c + i];
          if (u != kGhost && S.vertex_stamp[u] != on_boundary) return true;
        }
        return false;
      });
      if (hides) {  // nothing changed yet
        for (TetId c : cavity_) mark[c] = 0;
        for (const auto& b : S.boundary) mark[b.outer >> 2] = 0;
        cavity_.clear();
        vstate_[v] = VertexState::hidden;
        ++n_hidden_;
        return {kNoVertex, InsertStatus::rejected, 0};
      }
    }
    for (TetId c : cavity_)
      for (int i = 0; i < 4; ++i) {
        const VertexId u = tets_[8 * c + i];
        if (u == kGhost || S.vertex_stamp[u] == on_boundary) continue;
        S.vertex_stamp[u] = on_boundary;
        vstate_[u] = VertexState::hidden;
        vertex_tet_[u] = kNoTet;
        --n_active_vertices_;
        ++n_hidden_;
        ++n_hidden_by_v;
      }
  }

  if (S.journal_insert)  // a move's insertion step: keep the old tetrahedra's records
    for (TetId c : cavity_)
      if (!std::binary_search(S.created_first.begin(), S.created_first.end(), c))
        journal_tets(std::span<const TetId>(&c, 1));
  star_cavity();
  vstate_[v] = VertexState::active;
  ++n_active_vertices_;
  last_tet_ = created_.front();
  return {v, InsertStatus::inserted, n_hidden_by_v};
}

// ---------------------------------------------------------------------------
// Adjacency queries

void Triangulation::incident_tets(VertexId v, std::vector<TetId>& out) const {
  const TetId t0 = vertex_tet_[v];
  if (t0 == kNoTet) return;
  const size_t first = out.size();
  out.push_back(t0);
  mark_[t0] = kIn;
  for (size_t q = first; q < out.size(); ++q) {
    const TetId t = out[q];
    for (int f = 0; f < 4; ++f) {
      if (tets_[8 * t + f] == v) continue;  // the facet opposite v does not contain it
      const TetId n = neighbor(t, f);
      if (mark_[n] == kIn) continue;
      mark_[n] = kIn;
      out.push_back(n);
    }
  }
  for (size_t q = first; q < out.size(); ++q) mark_[out[q]] = 0;
}

void Triangulation::adjacent_vertices(VertexId v, std::vector<VertexId>& out) const {
  std::vector<TetId> star;
  incident_tets(v, star);
  const size_t first = out.size();
  for (TetId t : star)
    for (int i = 0; i < 4; ++i) {
      const VertexId u = tets_[8 * t + i];
      if (u != v) out.push_back(u);
    }
  std::sort(out.begin() + long(first), out.end());
  out.erase(std::unique(out.begin() + long(first), out.end()), out.end());
}

void Triangulation::tets_around_edge(TetId t, int i, int j, std::vector<TetId>& out) const {
  const VertexId a = vertex(t, i), b = vertex(t, j);
  int k = 0;
  while (k == i || k == j) ++k;
  // c has vertices {a, b, x, y}, x at position k: crossing the facet opposite
  // x leads to {a, b, y, z}; there the next facet to cross is the one opposite y.
  TetId c = t;
  VertexId x = vertex(t, k);
  for (size_t guard = 0; guard <= n_tets_; ++guard) {
    out.push_back(c);
    VertexId y = kNoVertex;
    for (int m = 0; m < 4; ++m) {
      const VertexId u = vertex(c, m);
      if (u != a && u != b && u != x) y = u;
    }
    const TetId n = neighbor(c, index_of(c, x));
    if (n == t) return;
    c = n;
    x = y;
  }
  throw InternalError("triangulation: edge circulation did not close");
}

bool Triangulation::find_edge(VertexId a, VertexId b, TetId& t, int& i, int& j) const {
  if (!is_active(a)) return false;
  std::vector<TetId> star;
  incident_tets(a, star);
  for (TetId s : star) {
    const int jb = index_of(s, b);
    if (jb >= 0) {
      t = s;
      i = index_of(s, a);
      j = jb;
      return true;
    }
  }
  return false;
}

bool Triangulation::find_facet(VertexId a, VertexId b, VertexId c, TetId& t, int& f) const {
  if (!is_active(a)) return false;
  std::vector<TetId> star;
  incident_tets(a, star);
  for (TetId s : star) {
    const int jb = index_of(s, b), jc = index_of(s, c);
    if (jb >= 0 && jc >= 0) {
      t = s;
      f = 6 - index_of(s, a) - jb - jc;
      return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------
// Duals

Vec3 Triangulation::dual(TetId t) const {
  const VertexId* tv = &tets_[8 * t];
  const auto z =
      geometry::weighted_circumcenter(points_[tv[0]], weight(tv[0]), points_[tv[1]], weight(tv[1]),
                                      points_[tv[2]], weight(tv[2]), points_[tv[3]], weight(tv[3]));
  if (!z) throw InternalError("triangulation: flat tetrahedron " + std::to_string(t));
  return *z;
}

DualOfFacet Triangulation::dual(TetId t, int f) const {
  TetId n = neighbor(t, f);
  if (tets_[8 * t + f] == kGhost || (is_infinite(t) && is_infinite(n)))
    throw InputError("triangulation: dual of an infinite facet");
  if (is_infinite(t)) {
    const int g = mirror_index(t, f);
    t = n;
    f = g;
    n = neighbor(t, f);
  }
  DualOfFacet d;
  d.source = dual(t);
  if (!is_infinite(n)) {
    d.target_or_direction = dual(n);
    return d;
  }
  const VertexId* tv = &tets_[8 * t];
  const Vec3& a = points_[tv[kFacet[f][0]]];
  const Vec3& b = points_[tv[kFacet[f][1]]];
  const Vec3& c = points_[tv[kFacet[f][2]]];
  d.is_ray = true;
  d.target_or_direction = -cross(b - a, c - a);  // away from t's vertex f
  return d;
}

// ---------------------------------------------------------------------------
// Removal and move

void Triangulation::remove(VertexId v) {
  scratch_->journal_valid = false;
  if (!is_active(v))
    throw InputError("triangulation: cannot remove vertex " + std::to_string(v) +
                     ": it is not a vertex of the triangulation");
  if (n_active_vertices_ <= 4)
    throw InputError("triangulation: cannot remove vertex " + std::to_string(v) +
                     ": fewer than four vertices would remain");
  remove_impl(v);
}

// The hole left by v is filled with the tetrahedra of the regular
// triangulation of v's link vertices that lie inside it (Devillers & Teillaud,
// "Perturbations and vertex removal in a 3D Delaunay triangulation", 2003):
// those tetrahedra are regular for all the remaining vertices. The link is
// inserted in increasing id order so that the sub-triangulation's own ids, its
// SoS keys, order the points exactly as the main ids do.
void Triangulation::remove_impl(VertexId v) {
  Scratch& S = *scratch_;
  S.star.clear();
  incident_tets(v, S.star);
  S.link.clear();
  for (TetId t : S.star)
    for (int i = 0; i < 4; ++i) {
      const VertexId u = tets_[8 * t + i];
      if (u != v && u != kGhost) S.link.push_back(u);
    }
  std::sort(S.link.begin(), S.link.end());
  S.link.erase(std::unique(S.link.begin(), S.link.end()), S.link.end());

  // A flat link (v a hull vertex above a planar polygon) needs one more vertex
  // off its plane: the apex of a tetrahedron across the hole's boundary.
  auto spans_3d = [&](const std::vector<VertexId>& L) {
    size_t i1 = 1;
    while (i1 < L.size() && points_[L[i1]] == points_[L[0]]) ++i1;
    size_t i2 = i1 + 1;
    while (i2 < L.size() && geometry::collinear(points_[L[0]], points_[L[i1]], points_[L[i2]]))
      ++i2;
    size_t i3 = i2 + 1;
    while (i3 < L.size() &&
           orient3d(points_[L[0]], points_[L[i1]], points_[L[i2]], points_[L[i3]]) == 0)
      ++i3;
    return i3 < L.size();
  };
  if (!spans_3d(S.link)) {
    VertexId extra = kNoVertex;
    for (TetId t : S.star) {
      const TetId o = neighbor(t, index_of(t, v));
      if (is_infinite(o)) continue;
      for (int i = 0; i < 4 && extra == kNoVertex; ++i) {
        const VertexId u = tets_[8 * o + i];
        if (!std::binary_search(S.link.begin(), S.link.end(), u)) extra = u;
      }
      if (extra != kNoVertex) break;
    }
    if (extra == kNoVertex)
      throw InputError("triangulation: cannot remove vertex " + std::to_string(v) +
                       ": the remaining vertices would be coplanar");
    S.link.insert(std::lower_bound(S.link.begin(), S.link.end(), extra), extra);
  }

  if (!S.sub) S.sub = std::make_unique<Triangulation>();
  Triangulation& sub = *S.sub;
  sub.clear();
  sub.reserve(S.link.size());
  for (VertexId u : S.link) {
    const InsertResult r = sub.insert(points_[u], weight(u));
    (void)r;
  }
  if (sub.dimension() != 3 || sub.number_of_vertices() != S.link.size())
    throw InternalError("triangulation: removal of vertex " + std::to_string(v) +
                        ": the link triangulation lost vertices");
  auto to_main = [&](VertexId s) { return s == kGhost ? kGhost : S.link[s]; };

  // Hole boundary facet -> the sub facet slot on the hole's side: the hole's
  // facets go into a small open-addressing table keyed by their sorted main
  // ids, and one scan of the sub-triangulation's facets finds each (with the
  // same cyclic order: v is on the positive side of the hole facet, and so is
  // the apex of the sub tetrahedron on the hole's side).
  const size_t sub_cap = sub.tet_capacity();
  std::vector<uint32_t>& wall = S.wall;  // sub slot -> outer main slot
  wall.assign(4 * sub_cap, kNoTet);
  using FacetKey = Scratch::FacetKey;
  std::vector<FacetKey>& table = S.facets;  // k: sorted ids; slot: index in S.star
  size_t cap = 16;
  while (cap < 2 * S.star.size()) cap *= 2;
  table.assign(cap, FacetKey{{kNoVertex, kNoVertex, kNoVertex}, kNoTet});
  auto hash = [&](const std::array<VertexId, 3>& k) {
    return size_t((uint64_t(k[0]) * 0x9E3779B97F4A7C15ull ^ uint64_t(k[1]) * 0xC2B2AE3D27D4EB4Full ^
                   uint64_t(k[2]) * 0x165667B19E3779F9ull) >>
                  40) &
           (cap - 1);
  };
  for (size_t i = 0; i < S.star.size(); ++i) {
    const TetId t = S.star[i];
    const int f = index_of(t, v);
    std::array<VertexId, 3> k;
    for (int j = 0; j < 3; ++j) k[j] = tets_[8 * t + kFacet[f][j]];
    std::sort(k.begin(), k.end());
    size_t h = hash(k);
    while (table[h].slot != kNoTet) h = (h + 1) & (cap - 1);
    table[h] = {k, uint32_t(i)};
  }
  std::vector<TetId>& seeds = S.seeds;
  seeds.clear();
  size_t matched = 0;
  // Without a ghost in the link (v inside the hull) the hole is inside the
  // link's hull: only finite sub tetrahedra can be on its side of a wall.
  const bool ghost_in_link =
      std::any_of(S.star.begin(), S.star.end(), [&](TetId t) { return is_infinite(t); });
  sub.for_each_tet([&](TetId st) {
    if (!ghost_in_link && sub.is_infinite(st)) return;
    for (int sf = 0; sf < 4; ++sf) {
      VertexId sv[3];
      for (int j = 0; j < 3; ++j) sv[j] = to_main(sub.vertex(st, kFacet[sf][j]));
      std::array<VertexId, 3> k = {sv[0], sv[1], sv[2]};
      std::sort(k.begin(), k.end());
      for (size_t h = hash(k); table[h].slot != kNoTet; h = (h + 1) & (cap - 1)) {
        if (table[h].k[0] != k[0] || table[h].k[1] != k[1] || table[h].k[2] != k[2]) continue;
        const TetId t = S.star[table[h].slot];
        const int f = index_of(t, v);
        VertexId fv[3];
        for (int j = 0; j < 3; ++j) fv[j] = tets_[8 * t + kFacet[f][j]];
        if (same_cyclic_order(fv, sv)) {
          wall[4 * st + sf] = tets_[8 * t + 4 + f];
          seeds.push_back(st);
          ++matched;
        }
        break;
      }
    }
  });
  if (matched != S.star.size())
    throw InternalError("triangulation: removal of vertex " + std::to_string(v) +
                        ": a facet of the hole is missing from the link triangulation");
  // Flood the hole's side from the walls.
  std::vector<TetId>& inside = S.inside;
  inside.clear();
  std::vector<uint8_t>& seen = S.seen;
  seen.assign(sub_cap, 0);
  for (TetId s : seeds)
    if (!seen[s]) {
      seen[s] = 1;
      inside.push_back(s);
    }
  for (size_t q = 0; q < inside.size(); ++q) {
    const TetId s = inside[q];
    for (int f = 0; f < 4; ++f) {
      if (wall[4 * s + f] != kNoTet) continue;
      const TetId n = sub.neighbor(s, f);
      if (!seen[n]) {
        seen[n] = 1;
        inside.push_back(n);
      }
    }
    if (inside.size() > 4 * S.star.size() + 64)
      throw InternalError("triangulation: removal of vertex " + std::to_string(v) +
                          ": the hole is not closed in the link triangulation");
  }

  // Replace the star by the inside tetrahedra.
  std::vector<TetId>& main_of = S.main_of;
  main_of.assign(sub_cap, kNoTet);
  for (TetId t : S.star) {
    if (is_infinite(t)) --n_infinite_tets_;
    tets_[8 * t] = kDeadMark;
    free_tets_.push_back(t);
    --n_tets_;
  }
  cavity_.assign(S.star.begin(), S.star.end());
  created_.clear();
  for (TetId s : inside) {
    const TetId t = new_tet();
    main_of[s] = t;
    created_.push_back(t);
    mark_[t] = 0;
  }
  for (TetId s : inside) {
    const TetId t = main_of[s];
    bool infinite = false;
    for (int i = 0; i < 4; ++i) {
      const VertexId u = to_main(sub.vertex(s, i));
      tets_[8 * t + i] = u;
      if (u == kGhost)
        infinite = true;
      else
        vertex_tet_[u] = t;
    }
    n_infinite_tets_ += infinite;
    for (int f = 0; f < 4; ++f) {
      const uint32_t outer = wall[4 * s + f];
      if (outer != kNoTet) {
        tets_[8 * t + 4 + f] = outer;
        tets_[slot_index(outer)] = 4 * t + uint32_t(f);
      } else {
        tets_[8 * t + 4 + f] = 4 * main_of[sub.neighbor(s, f)] + uint32_t(sub.mirror_index(s, f));
      }
    }
  }
  vstate_[v] = VertexState::removed;
  vertex_tet_[v] = kNoTet;
  --n_active_vertices_;
  last_tet_ = created_.empty() ? kNoTet : created_.front();
}

InsertStatus Triangulation::move(VertexId v, const Vec3& p, double w, MoveHiding hiding) {
  if (!is_active(v))
    throw InputError("triangulation: cannot move vertex " + std::to_string(v) +
                     ": it is not a vertex of the triangulation");
  check_input(p, w, v);
  if (n_active_vertices_ <= 4)
    throw InputError("triangulation: cannot move vertex " + std::to_string(v) +
                     ": it is one of the last four vertices");
  if (w != 0.0 && !weighted_) {
    weighted_ = true;
    weights_.assign(points_.size(), 0.0);
  }
  if (weighted_ && scratch_->vertex_stamp.size() < points_.size())
    scratch_->vertex_stamp.resize(points_.capacity(), 0);
  Scratch& S = *scratch_;
  S.journal.clear();
  S.journal_v = v;
  S.journal_p = points_[v];
  S.journal_w = weight(v);
  S.journal_valid = true;
  // The two local paths need v inside the hull (no infinite tetrahedron in
  // its star); they share the star.
  S.star.clear();
  incident_tets(v, S.star);
  const bool on_hull =
      std::any_of(S.star.begin(), S.star.end(), [&](TetId t) { return is_infinite(t); });
  if (!on_hull && move_in_place(v, p, w)) {
    ++move_stats_.in_place;
    return InsertStatus::inserted;
  }
  if (!on_hull && move_by_recone(v, p, w)) {
    ++move_stats_.recone;
    return InsertStatus::inserted;
  }
  ++move_stats_.general;

  // The star changes: remove, then insert at the new place. The lists of
  // deleted and created tetrahedra cover both steps: deleted = the old star
  // and the old tetrahedra the insertion destroyed; created = what is alive
  // of both steps' new tetrahedra.
  S.star.clear();
  incident_tets(v, S.star);
  journal_tets(S.star);
  remove_impl(v);
  S.removed_first.assign(cavity_.begin(), cavity_.end());
  S.created_first.assign(created_.begin(), created_.end());
  std::sort(S.created_first.begin(), S.created_first.end());
  points_[v] = p;
  if (weighted_) weights_[v] = w;
  vstate_[v] = VertexState::pending;
  const TetId hint = last_tet_;
  S.journal_insert = true;
  S.refuse_hiding = hiding == MoveHiding::refuse;
  const InsertResult r = insert_vertex(v, hint);
  S.journal_insert = false;
  S.refuse_hiding = false;
  if (hiding == MoveHiding::refuse && r.status != InsertStatus::inserted) {
    restore_removed(v);
    return InsertStatus::rejected;
  }
  if (r.status != InsertStatus::inserted || r.hidden_vertices > 0) S.journal_valid = false;
  // insert_vertex set cavity_/created_ to its own step (and left them as the
  // removal's if v ended up hidden or a duplicate).
  const bool inserted = r.status == InsertStatus::inserted;
  std::vector<TetId>& removed = S.removed_all;
  std::vector<TetId>& created = S.created_all;
  removed = S.removed_first;
  created.clear();
  if (inserted) {
    std::vector<TetId> second(cavity_.begin(), cavity_.end());
    std::sort(second.begin(), second.end());
    for (TetId t : second)
      if (!std::binary_search(S.created_first.begin(), S.created_first.end(), t))
        removed.push_back(t);
    for (TetId t : S.created_first)
      if (!std::binary_search(second.begin(), second.end(), t)) created.push_back(t);
    created.insert(created.end(), created_.begin(), created_.end());
  } else {
    created = S.created_first;
  }
  cavity_.assign(removed.begin(), removed.end());
  created_.assign(created.begin(), created.end());
  return r.status;
}

// A move's insertion step changed nothing (v would be hidden, a duplicate or
// hide vertices): the removal's tetrahedra go and v's star comes back from
// the journal in its own slots, so that nothing outside the triangulation
// (per-slot data of the complex) sees a change.
void Triangulation::restore_removed(VertexId v) {
  Scratch& S = *scratch_;
  for (TetId t : S.created_first) kill_tet(t);
  auto& star = S.removed_first;  // the star's slots (the journal's, in order)
  std::sort(star.begin(), star.end());
  for (const auto& r : S.journal) {
    // The slot is dead, so it is in the free list: near its end, where the
    // removal and the kills above put it.
    auto it = std::find(free_tets_.rbegin(), free_tets_.rend(), r.slot);
    if (it == free_tets_.rend())
      throw InternalError("triangulation: slot " + std::to_string(r.slot) +
                          " of a refused move is not free");
    *it = free_tets_.back();
    free_tets_.pop_back();
    ++n_tets_;
    mark_[r.slot] = 0;
    std::memcpy(&tets_[8 * size_t(r.slot)], r.w, sizeof r.w);
    bool infinite = false;
    for (int j = 0; j < 4; ++j) {
      if (r.w[j] == kGhost)
        infinite = true;
      else
        vertex_tet_[r.w[j]] = r.slot;
    }
    n_infinite_tets_ += infinite;
    for (int f = 0; f < 4; ++f) {
      const uint32_t outer = r.w[4 + f];
      if (!std::binary_search(star.begin(), star.end(), outer >> 2))
        tets_[slot_index(outer)] = 4 * r.slot + uint32_t(f);
    }
  }
  points_[v] = S.journal_p;
  if (weighted_) weights_[v] = S.journal_w;
  vstate_[v] = VertexState::active;
  --n_hidden_;  // the failed insertion counted v as hidden
  ++n_active_vertices_;
  S.journal_valid = false;
  cavity_.clear();
  created_.clear();
  last_tet_ = S.journal.front().slot;
}

void Triangulation::tets_before_move(std::vector<TetId>& slots,
                                     std::vector<VertexId>& vertices) const {
  const Scratch& S = *scratch_;
  if (!S.journal_valid) throw InternalError("triangulation: no move to look back on");
  slots.clear();
  vertices.clear();
  if (S.journal.empty()) {  // in place: the same tetrahedra, the vertex elsewhere
    for (TetId t : cavity_) {
      slots.push_back(t);
      vertices.insert(vertices.end(), &tets_[8 * t], &tets_[8 * t] + 4);
    }
    return;
  }
  for (const auto& r : S.journal) {
    slots.push_back(r.slot);
    vertices.insert(vertices.end(), r.w, r.w + 4);
  }
}

Vec3 Triangulation::point_before_move() const {
  if (!scratch_->journal_valid) throw InternalError("triangulation: no move to look back on");
  return scratch_->journal_p;
}

void Triangulation::journal_tets(std::span<const TetId> tets) {
  Scratch& S = *scratch_;
  for (TetId t : tets) {
    Scratch::Record r;
    r.slot = t;
    std::memcpy(r.w, &tets_[8 * t], sizeof r.w);
    S.journal.push_back(r);
  }
}

void Triangulation::undo_move() {
  Scratch& S = *scratch_;
  if (!S.journal_valid || !is_active(S.journal_v))
    throw InternalError("triangulation: undo_move without a move to undo");
  S.journal_valid = false;
  const VertexId v = S.journal_v;
  points_[v] = S.journal_p;
  if (weighted_) weights_[v] = S.journal_w;
  if (S.journal.empty()) {  // an in-place move: the star is unchanged
    std::swap(cavity_, created_);
    undo_origins_.assign(created_.begin(), created_.end());
    return;
  }
  // The tetrahedra of the move go; the old ones come back in free slots,
  // linked to each other through the map and to the unchanged outer ones.
  std::vector<TetId> gone(created_.begin(), created_.end());
  for (TetId t : gone) kill_tet(t);
  created_.clear();
  for (size_t i = 0; i < S.journal.size(); ++i) {
    const TetId t = new_tet();
    mark_[t] = 0;
    created_.push_back(t);
  }
  // Facets shared by two restored tetrahedra are matched by their vertices
  // (a record taken after the removal step points into the removal's own
  // tetrahedra on those facets); the others keep their recorded outer
  // neighbour, which the move did not touch.
  auto& keys = S.journal_keys;
  keys.clear();
  for (size_t i = 0; i < S.journal.size(); ++i) {
    const auto& r = S.journal[i];
    const TetId t = created_[i];
    bool infinite = false;
    for (int j = 0; j < 4; ++j) {
      tets_[8 * t + j] = r.w[j];
      if (r.w[j] == kGhost)
        infinite = true;
      else
        vertex_tet_[r.w[j]] = t;
    }
    n_infinite_tets_ += infinite;
    for (int f = 0; f < 4; ++f) {
      std::array<VertexId, 3> k = {r.w[kFacet[f][0]], r.w[kFacet[f][1]], r.w[kFacet[f][2]]};
      std::sort(k.begin(), k.end());
      keys.push_back({k, 4 * uint32_t(i) + uint32_t(f)});  // by journal index
    }
  }
  std::sort(keys.begin(), keys.end());
  auto slot_of = [&](uint32_t k) { return 4 * created_[k >> 2] + (k & 3); };
  for (size_t i = 0; i < keys.size(); ++i) {
    const uint32_t a = slot_of(keys[i].slot);
    if (i + 1 < keys.size() && keys[i + 1].k == keys[i].k) {
      const uint32_t b = slot_of(keys[i + 1].slot);
      tets_[slot_index(a)] = b;
      tets_[slot_index(b)] = a;
      ++i;
      continue;
    }
    const uint32_t outer = S.journal[keys[i].slot >> 2].w[4 + (keys[i].slot & 3)];
    tets_[slot_index(a)] = outer;
    tets_[slot_index(outer)] = a;
  }
  cavity_.assign(gone.begin(), gone.end());
  undo_origins_.clear();
  for (const auto& r : S.journal) undo_origins_.push_back(r.slot);
  last_tet_ = created_.front();
}

// Power test of x against the tetrahedron with vertices q (positively
// oriented, finite, not yet built), with the triangulation's perturbation.
bool Triangulation::conflict_with(const VertexId q[4], VertexId x) const {
  const Vec3 &a = points_[q[0]], &b = points_[q[1]], &c = points_[q[2]], &d = points_[q[3]];
  const double wa = weight(q[0]), wb = weight(q[1]), wc = weight(q[2]), wd = weight(q[3]);
  const int r = geometry::power_test(a, wa, b, wb, c, wc, d, wd, points_[x], weight(x));
  if (r != 0) return r > 0;
  return geometry::power_test_sos(a, wa, q[0], b, wb, q[1], c, wc, q[2], d, wd, q[3], points_[x],
                                  weight(x), x) > 0;
}

Triangulation::Placement Triangulation::place(VertexId v, const Vec3& p, double w) {
  const Placement old{points_[v], weight(v)};
  points_[v] = p;
  if (weighted_) weights_[v] = w;
  return old;
}

// The move re-cones a region when v's new place (p, w) sees it all: the
// region is v's star plus every tetrahedron around it that (p, w) is in
// conflict with, and the cone from (p, w) over its boundary replaces it when
// every cone tetrahedron is positively oriented, every facet between two of
// them is locally regular (those on the boundary are, by construction), and
// no vertex of the region is left inside it. Then the result is locally
// regular everywhere, hence the regular triangulation. When exactly one facet
// between cone tetrahedra is not locally regular, a planned 2-3 flip of it
// (plan_flip23) may still give the regular triangulation. Most of the
// optimizers' moves (short steps, growing weights) pass, and skip the
// removal's link triangulation.
bool Triangulation::move_by_recone(VertexId v, const Vec3& p, double w) {
  Scratch& S = *scratch_;  // S.star: v's star, without infinite tetrahedra
  const Placement old = place(v, p, w);
  uint8_t* mark = mark_.data();
  cavity_.assign(S.star.begin(), S.star.end());
  for (TetId t : cavity_) mark[t] = kIn;
  S.boundary.clear();
  bool ok = true;
  for (size_t q = 0; q < cavity_.size() && ok; ++q) {
    const TetId c = cavity_[q];
    for (int f = 0; f < 4; ++f) {
      const uint32_t slot = tets_[8 * c + 4 + f];
      const TetId n = slot >> 2;
      if (mark[n] == kIn) continue;
      if (mark[n] != kOut) {
        if (conflict(n, v)) {
          if (is_infinite(n)) {
            ok = false;
            break;
          }
          mark[n] = kIn;
          cavity_.push_back(n);
          continue;
        }
        mark[n] = kOut;
      }
      S.add_boundary(&tets_[8 * c], f, v, slot);
    }
  }
  // Every cone tetrahedron positive; every edge of the boundary on exactly
  // two boundary facets; the facet between their cone tetrahedra regular.
  auto& edges = S.recone_edges;
  edges.clear();
  for (size_t i = 0; ok && i < S.boundary.size(); ++i) {
    const auto& b = S.boundary[i];
    if (orient3d(points_[b.v[0]], points_[b.v[1]], points_[b.v[2]], points_[b.v[3]]) <= 0) {
      ok = false;
      break;
    }
    for (int k = 0; k < 3; ++k) {
      const VertexId e0 = b.v[kOther[b.f][k][1]], e1 = b.v[kOther[b.f][k][2]];
      const uint64_t key = e0 < e1 ? (uint64_t(e0) << 32 | e1) : (uint64_t(e1) << 32 | e0);
      edges.push_back({key, uint32_t(i)});
    }
  }
  // One facet between cone tetrahedra may fail the test: a 2-3 flip of it
  // may then give the regular triangulation (planned and checked below).
  size_t bad = SIZE_MAX;
  if (ok) {
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; ok && i < edges.size(); i += 2) {
      if (i + 1 >= edges.size() || edges[i].first != edges[i + 1].first ||
          (i + 2 < edges.size() && edges[i + 2].first == edges[i].first)) {
        ok = false;
        break;
      }
      const auto& b1 = S.boundary[edges[i].second];
      const auto& b2 = S.boundary[edges[i + 1].second];
      // The apex of b2 across the shared facet (v, e0, e1): its corner that
      // is neither v nor on the edge.
      const VertexId e0 = VertexId(edges[i].first >> 32), e1 = VertexId(edges[i].first);
      VertexId apex = kNoVertex;
      for (int j = 0; j < 4; ++j)
        if (b2.v[j] != v && b2.v[j] != e0 && b2.v[j] != e1) apex = b2.v[j];
      if (apex == kNoVertex || apex == kGhost) {
        ok = false;
      } else if (conflict_with(b1.v, apex)) {
        if (bad == SIZE_MAX)
          bad = i;
        else
          ok = false;
      }
    }
  }
  Flip23 flip;
  if (ok && bad != SIZE_MAX) ok = plan_flip23(v, bad, flip);
  if (ok) {  // no vertex of the region may vanish inside it
    auto& on = S.recone_vertices;
    on.clear();
    for (const auto& b : S.boundary)
      for (int j = 0; j < 4; ++j) on.push_back(b.v[j]);
    std::sort(on.begin(), on.end());
    for (TetId c : cavity_)
      for (int j = 0; j < 4 && ok; ++j)
        if (!std::binary_search(on.begin(), on.end(), tets_[8 * c + j])) ok = false;
  }
  if (!ok) {
    for (TetId c : cavity_) mark[c] = 0;
    for (const auto& b : S.boundary) mark[b.outer >> 2] = 0;
    // Outer tetrahedra tested before the search stopped.
    for (TetId c : cavity_)
      for (int f = 0; f < 4; ++f) mark[tets_[8 * c + 4 + f] >> 2] = 0;
    place(v, old.p, old.w);
    cavity_.clear();
    return false;
  }
  journal_tets(cavity_);
  star_cavity();
  if (bad != SIZE_MAX) {
    apply_flip23(flip);
    ++move_stats_.recone_flip;
  }
  last_tet_ = created_.front();
  return true;
}

// The 2-3 flip of the one facet (v, e0, e1) between the cone tetrahedra over
// boundary facets i1 and i2 (apexes a and b) that is not locally regular:
// when the segment ab crosses that triangle, the two tetrahedra become
// (a, b, v, e0), (a, b, e0, e1), (a, b, e1, v). The result is the regular
// triangulation when each of the six facets around the three new ones is
// locally regular: the two on the region's boundary against the outer
// tetrahedra, the four through v against the neighbouring cone tetrahedra
// (the three facets between the new ones are, as the flipped one was not).
bool Triangulation::plan_flip23(VertexId v, size_t edge_index, Flip23& fl) const {
  const Scratch& S = *scratch_;
  const auto& edges = S.recone_edges;
  fl.i1 = edges[edge_index].second;
  fl.i2 = edges[edge_index + 1].second;
  fl.e0 = VertexId(edges[edge_index].first >> 32);
  fl.e1 = VertexId(edges[edge_index].first);
  const auto& b1 = S.boundary[fl.i1];
  const auto& b2 = S.boundary[fl.i2];
  auto apex_of = [&](const Scratch::Boundary& b, VertexId x, VertexId y) {
    for (int j = 0; j < 4; ++j)
      if (b.v[j] != v && b.v[j] != x && b.v[j] != y) return b.v[j];
    return kNoVertex;
  };
  fl.a = apex_of(b1, fl.e0, fl.e1);
  fl.b = apex_of(b2, fl.e0, fl.e1);
  const VertexId a = fl.a, b = fl.b, e0 = fl.e0, e1 = fl.e1;
  if (a == kNoVertex || b == kNoVertex || a == kGhost || b == kGhost || e0 == kGhost ||
      e1 == kGhost)
    return false;
  // The three new tetrahedra, positively oriented: ab crosses (v, e0, e1)
  // when all three orientations have one sign.
  const VertexId cand[3][4] = {{a, b, v, e0}, {a, b, e0, e1}, {a, b, e1, v}};
  int sign = 0;
  for (int k = 0; k < 3; ++k) {
    const double o = orient3d(points_[cand[k][0]], points_[cand[k][1]], points_[cand[k][2]],
                              points_[cand[k][3]]);
    const int sk = o > 0 ? 1 : o < 0 ? -1 : 0;
    if (sk == 0 || (sign != 0 && sk != sign)) return false;
    sign = sk;
  }
  for (int k = 0; k < 3; ++k) {
    std::memcpy(fl.t[k], cand[k], sizeof fl.t[k]);
    if (sign < 0) std::swap(fl.t[k][2], fl.t[k][3]);
  }
  // Boundary facets (e0, e1, a) and (e0, e1, b) against their outer
  // tetrahedra, both in the middle tetrahedron (a, b, e0, e1).
  for (const auto* bb : {&b1, &b2}) {
    const TetId o = bb->outer >> 2;
    const VertexId x = tets_[8 * o + (bb->outer & 3)];
    if (x == kGhost || conflict_with(fl.t[1], x)) return false;
  }
  // The facets (v, e, c) for e in {e0, e1} and c in {a, b}: the cone
  // tetrahedron across them from b1 (c = a) or b2 (c = b), over the boundary
  // facet sharing the edge (e, c); its apex against the new tetrahedron
  // holding (v, e, c): (a, b, v, e0) for e0, (a, b, e1, v) for e1.
  for (int side = 0; side < 2; ++side) {
    const size_t own = side == 0 ? fl.i1 : fl.i2;
    const VertexId c = side == 0 ? a : b;
    for (int k = 0; k < 2; ++k) {
      const VertexId e = k == 0 ? e0 : e1;
      const uint64_t key = e < c ? (uint64_t(e) << 32 | c) : (uint64_t(c) << 32 | e);
      auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(key, uint32_t(0)));
      if (it == edges.end() || it->first != key || it + 1 == edges.end() || (it + 1)->first != key)
        return false;
      const size_t other = it->second == own ? (it + 1)->second : it->second;
      const VertexId x = apex_of(S.boundary[other], e, c);
      if (x == kNoVertex || x == kGhost || conflict_with(fl.t[k == 0 ? 0 : 2], x)) return false;
    }
  }
  return true;
}

// Carries out a planned flip on the cone star_cavity() built: the cone
// tetrahedra over boundary facets i1 and i2 (created_[i1], created_[i2])
// give their slots and one new slot to the three tetrahedra.
void Triangulation::apply_flip23(const Flip23& fl) {
  const TetId t1 = created_[fl.i1], t2 = created_[fl.i2];
  // The six outer faces, by their vertex sets: for each old face not shared
  // by t1 and t2, its packed neighbour slot.
  struct Outer {
    VertexId k[3];
    uint32_t slot;
  };
  Outer outer[6];
  int n = 0;
  for (TetId t : {t1, t2})
    for (int f = 0; f < 4; ++f) {
      const uint32_t slot = tets_[8 * t + 4 + f];
      if ((slot >> 2) == t1 || (slot >> 2) == t2) continue;  // the flipped facet
      Outer& o = outer[n++];
      for (int j = 0; j < 3; ++j) o.k[j] = tets_[8 * t + kFacet[f][j]];
      std::sort(o.k, o.k + 3);
      o.slot = slot;
    }
  const TetId t3 = new_tet();
  mark_[t3] = 0;
  created_.push_back(t3);
  const TetId slots[3] = {t1, t3, t2};  // (a, b, v, e0), (a, b, e0, e1), (a, b, e1, v)
  for (int k = 0; k < 3; ++k) {
    std::memcpy(&tets_[8 * slots[k]], fl.t[k], sizeof fl.t[k]);
    for (int j = 0; j < 4; ++j) vertex_tet_[fl.t[k][j]] = slots[k];
  }
  for (int k = 0; k < 3; ++k) {
    const TetId t = slots[k];
    for (int f = 0; f < 4; ++f) {
      VertexId key[3];
      for (int j = 0; j < 3; ++j) key[j] = tets_[8 * t + kFacet[f][j]];
      std::sort(key, key + 3);
      bool done = false;
      for (int m = 0; m < 6 && !done; ++m)
        if (outer[m].k[0] == key[0] && outer[m].k[1] == key[1] && outer[m].k[2] == key[2]) {
          tets_[8 * t + 4 + f] = outer[m].slot;
          tets_[slot_index(outer[m].slot)] = 4 * t + uint32_t(f);
          done = true;
        }
      // Otherwise a facet between two of the new tetrahedra: (a, b, e0)
      // between the first two, (a, b, e1) between the last two, (a, b, v)
      // between the first and the last.
      for (int k2 = 0; k2 < 3 && !done; ++k2) {
        if (k2 == k) continue;
        const TetId u = slots[k2];
        for (int g = 0; g < 4 && !done; ++g) {
          VertexId key2[3];
          for (int j = 0; j < 3; ++j) key2[j] = tets_[8 * u + kFacet[g][j]];
          std::sort(key2, key2 + 3);
          if (key2[0] == key[0] && key2[1] == key[1] && key2[2] == key[2]) {
            tets_[8 * t + 4 + f] = 4 * u + uint32_t(g);
            done = true;
          }
        }
      }
      if (!done) throw InternalError("triangulation: 2-3 flip lost a facet");
    }
  }
}

// The move keeps the star's combinatorics when every tetrahedron of the star
// stays positively oriented and every facet of the star stays locally
// regular (the rest of the triangulation does not see v): then only the
// point changes, and the star is both the deleted and the created set. Hull
// vertices take the general path.
bool Triangulation::move_in_place(VertexId v, const Vec3& p, double w) {
  Scratch& S = *scratch_;  // S.star: v's star, without infinite tetrahedra
  const Placement old = place(v, p, w);
  bool ok = true;
  for (TetId t : S.star) {
    const VertexId* q = &tets_[8 * t];
    if (orient3d(points_[q[0]], points_[q[1]], points_[q[2]], points_[q[3]]) <= 0) {
      ok = false;
      break;
    }
  }
  for (size_t i = 0; ok && i < S.star.size(); ++i) {
    const TetId t = S.star[i];
    const int iv = index_of(t, v);
    for (int f = 0; f < 4 && ok; ++f) {
      const TetId n = neighbor(t, f);
      const VertexId x = tets_[8 * n + mirror_index(t, f)];
      if (f == iv) {
        ok = !conflict(n, v);  // the facet opposite v: v against the outer tetrahedron
      } else if (t < n) {      // a facet through v, shared by two star tetrahedra
        ok = !conflict(t, x);
      }
    }
  }
  if (!ok) {
    place(v, old.p, old.w);
    return false;
  }
  cavity_.assign(S.star.begin(), S.star.end());
  created_.assign(S.star.begin(), S.star.end());
  last_tet_ = S.star.front();
  return true;
}

// ---------------------------------------------------------------------------
// Validity

ValidityReport Triangulation::validate() const {
  auto fail = [](std::string m) { return ValidityReport{false, std::move(m)}; };
  if (dimension_ < 3) return {};
  size_t live = 0, infinite = 0;
  for (TetId t = 0; t < tet_capacity(); ++t) {
    if (tets_[8 * t] == kDeadMark) continue;
    ++live;
    const VertexId* tv = &tets_[8 * t];
    const std::string name = "tetrahedron " + std::to_string(t);
    int ghosts = 0;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == kGhost) {
        ++ghosts;
        continue;
      }
      if (tv[i] >= points_.size() || vstate_[tv[i]] != VertexState::active)
        return fail(name + " uses vertex " + std::to_string(tv[i]) + " which is not active");
      for (int j = 0; j < i; ++j)
        if (tv[j] == tv[i]) return fail(name + " repeats vertex " + std::to_string(tv[i]));
    }
    if (ghosts > 1) return fail(name + " has more than one ghost vertex");
    infinite += ghosts;
    if (!ghosts && orient3d(points_[tv[0]], points_[tv[1]], points_[tv[2]], points_[tv[3]]) <= 0)
      return fail(name + " is not positively oriented");
    for (int f = 0; f < 4; ++f) {
      const TetId n = neighbor(t, f);
      const int g = mirror_index(t, f);
      if (n >= tet_capacity() || tets_[8 * n] == kDeadMark)
        return fail(name + " has a dead neighbour across facet " + std::to_string(f));
      if (neighbor(n, g) != t || mirror_index(n, g) != f)
        return fail(name + " and its neighbour " + std::to_string(n) + " disagree");
      // The shared facet: same three vertices, opposite orientation.
      VertexId a[3], b[3];
      for (int i = 0; i < 3; ++i) {
        a[i] = tv[kFacet[f][i]];
        b[i] = vertex(n, kFacet[g][i]);
      }
      VertexId rb[3] = {b[0], b[2], b[1]};
      bool same_set = true;
      for (int i = 0; i < 3; ++i) same_set &= (a[i] == b[0] || a[i] == b[1] || a[i] == b[2]);
      if (!same_set || !same_cyclic_order(a, rb))
        return fail(name + " and " + std::to_string(n) + " do not share facet " +
                    std::to_string(f) + " with opposite orientations");
      // Local regularity: the neighbour's opposite vertex is not in conflict
      // with t. For an infinite t and a facet through the ghost this is local
      // convexity of the hull. (The facet of an infinite t opposite the ghost
      // needs no test: the conflict test would only look at the tetrahedron
      // behind it, which is that very neighbour.)
      const VertexId opp = vertex(n, g);
      if (opp == kGhost || (ghosts && tv[f] == kGhost)) continue;
      if (conflict(t, opp))
        return fail("facet " + std::to_string(f) + " of " + name +
                    " is not locally regular: vertex " + std::to_string(opp) +
                    " of its neighbour is in conflict with it");
    }
  }
  if (live != n_tets_) return fail("tetrahedron count is wrong");
  if (infinite != n_infinite_tets_) return fail("infinite tetrahedron count is wrong");
  size_t active = 0;
  for (VertexId v = 0; v < points_.size(); ++v) {
    if (vstate_[v] != VertexState::active) continue;
    ++active;
    const TetId t = vertex_tet_[v];
    if (t == kNoTet || t >= tet_capacity() || tets_[8 * t] == kDeadMark || index_of(t, v) < 0)
      return fail("vertex " + std::to_string(v) + " has a wrong incident tetrahedron");
  }
  if (active != n_active_vertices_) return fail("vertex count is wrong");
  // Euler characteristic of the triangulated 3-sphere (ghost included):
  // V - E + F - T = 0 with F = 2T, so E = V + T.
  size_t edges = 0;
  {
    std::vector<std::pair<VertexId, VertexId>> es;
    es.reserve(6 * live);
    for_each_tet([&](TetId t) {
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          VertexId a = vertex(t, i), b = vertex(t, j);
          if (a > b) std::swap(a, b);
          es.emplace_back(a, b);
        }
    });
    std::sort(es.begin(), es.end());
    edges = size_t(std::unique(es.begin(), es.end()) - es.begin());
  }
  if (edges != active + 1 + live)
    return fail("Euler characteristic is wrong: the tetrahedra do not form one closed sphere");
  return {};
}

}  // namespace tessa::triangulation
