// Regular triangulation, storage (triangulation layer): construction, copies,
// memory, tetrahedron slots, input checks and the first tetrahedron. The
// operations are in insert, locate, remove, move, queries and validate.cpp.
#include "triangulation/triangulation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "triangulation/triangulation_impl.hpp"

namespace tessa::triangulation {

using geometry::orient3d;

// ---------------------------------------------------------------------------
// Contexts

Context::Context() : state_(std::make_unique<State>()) {}
Context::~Context() = default;
Context::Context(Context&&) noexcept = default;
Context& Context::operator=(Context&&) noexcept = default;

std::span<const TetId> Context::removed() const {
  return state_ ? std::span<const TetId>(state_->removed) : std::span<const TetId>();
}
std::span<const TetId> Context::created() const {
  return state_ ? std::span<const TetId>(state_->created) : std::span<const TetId>();
}
std::span<const TetId> Context::undo_origins() const {
  return state_ ? std::span<const TetId>(state_->undo_origins) : std::span<const TetId>();
}
const MoveStats& Context::move_stats() const {
  static const MoveStats none;
  return state_ ? state_->move_stats : none;
}
uint64_t Context::locate_fallbacks() const {
  return state_ ? state_->locate_fallbacks : 0;
}

void Context::reset() {
  if (state_) state_->reset();
}

Context::State& Triangulation::state_of(Context& ctx) const {
  if (!ctx.state_) ctx.state_ = std::make_unique<State>();
  State& S = *ctx.state_;
  marks(S);
  return S;
}

Context::State& Triangulation::begin(Context& ctx) {
  State& S = state_of(ctx);
  S.journal_valid = false;
  ++changes_;
  return S;
}

uint8_t* Triangulation::marks(State& S) const {
  if (S.mark.size() < records_.size()) S.mark.resize(records_.size(), 0);
  return S.mark.data();
}

bool Triangulation::can_look_back(const Context& ctx) const {
  const State* S = ctx.state_.get();
  return S && S->journal_valid && S->journal_generation == generation_.id() &&
         S->journal_change == changes_;
}

uint64_t Triangulation::Generation::next() noexcept {
  static std::atomic<uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

// ---------------------------------------------------------------------------
// Storage

Triangulation::Triangulation() = default;
Triangulation::~Triangulation() = default;
Triangulation::Triangulation(Triangulation&&) noexcept = default;
Triangulation& Triangulation::operator=(Triangulation&&) noexcept = default;

// The arrays and counts; the generation is a new one (Generation's copy),
// so no context's journal applies to the copy.
Triangulation::Triangulation(const Triangulation&) = default;

Triangulation& Triangulation::operator=(const Triangulation& o) {
  if (this != &o) *this = Triangulation(o);
  return *this;
}

void Triangulation::clear() {
  generation_.renew();  // no journal of any context applies any more
  // Keeps the buffers' capacity: the removal code clears a small triangulation
  // per call.
  points_.clear();
  weights_.clear();
  vertex_tet_.clear();
  vstate_.clear();
  // records_ keeps its size too, as do the contexts' marks: slots from 0 up
  // are handed out again by new_tet, whose callers write every word (growing
  // them anew filled a 1024-slot chunk per removal).
  free_tets_.clear();
  n_slots_ = 0;
  pending_.clear();
  dimension_ = -1;
  weighted_ = false;
  n_candidates_ = 0;
  n_active_vertices_ = n_hidden_ = n_tets_ = n_infinite_tets_ = 0;
}

// About 6.5 tetrahedra per vertex for random points; reserved pages that are
// never touched cost no memory.
static size_t tets_for(size_t n_vertices) {
  return n_vertices * 7 + 64;
}

void Triangulation::reserve(size_t n) {
  points_.reserve(n);
  if (weighted_) weights_.reserve(n);
  vertex_tet_.reserve(n);
  vstate_.reserve(n);
  records_.reserve(tets_for(n));
}

void Triangulation::reserve(State& S, size_t n) {
  reserve(n);
  S.mark.reserve(tets_for(n));
}

// Slots below n_slots_ are live or on the free list; beyond it the arrays are
// only capacity.

size_t Triangulation::memory_bytes() const {
  return points_.capacity() * sizeof(Vec3) + weights_.capacity() * sizeof(double) +
         vertex_tet_.capacity() * sizeof(TetId) + vstate_.capacity() +
         records_.capacity() * sizeof(TetRecord) + free_tets_.capacity() * sizeof(TetId);
}

int Triangulation::index_of(TetId t, VertexId v) const {
  const VertexId* tv = records_[t].v;
  for (int i = 0; i < 4; ++i)
    if (tv[i] == v) return i;
  return -1;
}

// ---------------------------------------------------------------------------
// Id limits and input

size_t grown_tet_capacity(size_t slots) {
  if (slots >= kMaxTets)
    throw LimitError("triangulation: too many tetrahedra for 32-bit ids (at most 2^30 - 1)");
  return std::min(slots + std::max<size_t>(1024, slots / 32), kMaxTets);
}

void check_vertex_count(size_t n) {
  if (n > kMaxVertices)
    throw LimitError("triangulation: too many vertices for 32-bit ids (at most 2^32 - 3)");
}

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
  check_vertex_count(points_.size() + 1);
  const VertexId v = VertexId(points_.size());
  if (w != 0.0 && !weighted_) {
    weighted_ = true;
    weights_.assign(points_.size(), 0.0);
  }
  points_.push_back(p);
  if (weighted_) weights_.push_back(w);
  vertex_tet_.push_back(kNoTet);
  vstate_.push_back(VertexState::pending);
  return v;
}

// Builds the first tetrahedron once four pending points span 3D, then inserts
// the other pending points. Called after each new pending point, it examines
// only that point: the candidates found so far stay at the front of pending_
// ([0] the first point, [1] one different from it, [2] one off their line), so
// all-coplanar input stays linear.
void Triangulation::try_make_3d(State& S) {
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
  build_initial_tet(S, P[0], P[1], P[2], P[3]);
  pending_.clear();
  n_candidates_ = 0;
  // The others in id order: deterministic whatever order they came in.
  std::sort(rest.begin(), rest.end());
  for (VertexId v : rest) insert_vertex(S, v, kNoTet);
}

// A slot for a new tetrahedron, from the free list or past the used ones;
// S's marks stay as long as the tetrahedron array (the caller made them so).
TetId Triangulation::new_tet(State& S) {
  TetId t;
  if (!free_tets_.empty()) {
    t = free_tets_.back();
    free_tets_.pop_back();
  } else {
    t = n_slots_;
    if (t == records_.size()) {
      // Grow by a chunk: per-tetrahedron resizes cost more than the rest of the
      // loop's bookkeeping, while a chunk of 1/32 touches little memory that
      // is not used soon (capacity reserved but untouched costs no RSS).
      const size_t cap = grown_tet_capacity(t);
      // Every word of a free slot holds kDeadMark.
      constexpr FacetSlot dead = FacetSlot::from_packed(kDeadMark);
      records_.resize(
          cap, TetRecord{{kDeadMark, kDeadMark, kDeadMark, kDeadMark}, {dead, dead, dead, dead}});
      if (S.mark.size() < cap) S.mark.resize(cap, 0);
    } else {
      S.mark[t] = 0;  // a slot used before the last clear()
    }
    ++n_slots_;
  }
  ++n_tets_;
  return t;
}

void Triangulation::kill_tet(TetId t) {
  if (is_infinite(t)) --n_infinite_tets_;
  records_[t].v[0] = kDeadMark;
  free_tets_.push_back(t);
  --n_tets_;
}

void Triangulation::build_initial_tet(State& S, VertexId a, VertexId b, VertexId c, VertexId d) {
  if (orient3d(points_[a], points_[b], points_[c], points_[d]) < 0) std::swap(c, d);
  const TetId t = new_tet(S);
  const VertexId tv[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) records_[t].v[i] = tv[i];
  TetId inf[4];
  for (int f = 0; f < 4; ++f) {
    // Infinite tetrahedron on facet f: (F1, F0, F2, ghost) is positive in the limit.
    const TetId u = new_tet(S);
    inf[f] = u;
    records_[u].v[0] = tv[kFacet[f][1]];
    records_[u].v[1] = tv[kFacet[f][0]];
    records_[u].v[2] = tv[kFacet[f][2]];
    records_[u].v[3] = kGhost;
    set_adj(t, f, u, 3);
  }
  n_infinite_tets_ += 4;
  // Infinite tetrahedra meet along hull edges: match their ghost facets.
  for (int f = 0; f < 4; ++f)
    for (int i = 0; i < 3; ++i) {
      const TetId u = inf[f];
      const VertexId e0 = records_[u].v[(i + 1) % 3], e1 = records_[u].v[(i + 2) % 3];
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
  S.start = t;
}
}  // namespace tessa::triangulation
