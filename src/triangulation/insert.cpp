// Regular triangulation, insertion (triangulation layer): the conflict test,
// Bowyer-Watson insertion with the power test (locate, conflict zone, star of
// its boundary) and bulk insertion in BRIO order.
#include <algorithm>
#include <cstring>
#include <string>

#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "triangulation/spatial_sort.hpp"
#include "triangulation/triangulation.hpp"
#include "triangulation/triangulation_impl.hpp"

namespace tessa::triangulation {

using geometry::orient3d;
using geometry::power_test;
using geometry::power_test_sos;

bool Triangulation::conflict_infinite(TetId t, const Vec3& p, double wp, VertexId key) const {
  const VertexId* tv = records_[t].v;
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
      const VertexId* tv = records_[t].v;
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

InsertResult Triangulation::insert(Context& ctx, const Vec3& p, double w, TetId hint) {
  return insert(ctx, p, w, hint, CavityFilter());
}

InsertResult Triangulation::insert(Context& ctx, const Vec3& p, double w, TetId hint,
                                   const CavityFilter& accept, Hiding hiding) {
  State& S = begin(ctx);
  check_input(p, w, points_.size());
  const VertexId v = new_vertex(p, w);
  if (dimension_ < 3) {
    pending_.push_back(v);
    try_make_3d(S);
    if (dimension_ < 3) return {v, InsertStatus::pending, 0};
    // The pending points, this one included, were placed by try_make_3d.
    if (vstate_[v] == VertexState::active) return {v, InsertStatus::inserted, 0};
    return {kNoVertex, InsertStatus::hidden, 0};
  }
  S.refuse_hiding = hiding == Hiding::refuse;
  InsertResult r = insert_vertex(S, v, hint, accept ? &accept : nullptr);
  S.refuse_hiding = false;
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

std::vector<VertexId> Triangulation::insert_bulk(Context& ctx, std::span<const Vec3> pts,
                                                 std::span<const double> ws, uint64_t seed,
                                                 BulkIds ids) {
  State& S = begin(ctx);
  if (!ws.empty() && ws.size() != pts.size())
    throw InputError("triangulation: " + std::to_string(ws.size()) + " weights for " +
                     std::to_string(pts.size()) + " points");
  for (size_t i = 0; i < pts.size(); ++i) check_input(pts[i], ws.empty() ? 0.0 : ws[i], i);
  check_vertex_count(points_.size() + pts.size());  // before any vertex is made
  reserve(S, points_.size() + pts.size());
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
      try_make_3d(S);
      continue;
    }
    const InsertResult r = insert_vertex(S, v, kNoTet);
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

// ---------------------------------------------------------------------------
// Insertion

InsertResult Triangulation::insert_vertex(State& S, VertexId v, TetId hint,
                                          const CavityFilter* accept) {
  return weighted_ ? insert_vertex_impl<true>(S, v, hint, accept)
                   : insert_vertex_impl<false>(S, v, hint, accept);
}

// Replaces the cavity (S.removed, marked kIn, its boundary in S.boundary
// with the outer neighbours marked kOut) by the cone from v over its
// boundary, reusing the cavity's slots; clears the marks and fills
// S.created.
void Triangulation::star_cavity(State& S) {
  uint8_t* mark = S.mark.data();
  const std::vector<TetId>& cavity = S.removed;
  std::vector<TetId>& created = S.created;
  created.clear();
  for (TetId c : cavity)
    if (is_infinite(c)) --n_infinite_tets_;
  const State::EdgeTable edges = S.reset_edges(S.boundary.size() * 3 / 2 + 1);
  size_t reuse = 0;
  for (const auto& b : S.boundary) {
    TetId t;
    if (reuse < cavity.size()) {
      t = cavity[reuse++];
    } else {
      t = new_tet(S);
      mark = S.mark.data();
    }
    created.push_back(t);
    mark[t] = 0;
    VertexId* tv = records_[t].v;
    std::memcpy(tv, b.v, sizeof b.v);
    bool infinite = false;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == kGhost)
        infinite = true;
      else
        vertex_tet_[tv[i]] = t;
    }
    n_infinite_tets_ += infinite;
    // (Local copies: the stores below may alias b in the compiler's eyes.)
    const int f = b.f;
    const FacetSlot outer = b.outer;
    records_[t].adj[f] = outer;
    adj_at(outer) = FacetSlot(t, f);
    // The three facets through v: matched with their twins by the edge they
    // have opposite to v's side.
    for (const auto& other : kOther[f]) {
      const int i = other[0];
      const VertexId e0 = tv[other[1]], e1 = tv[other[2]];
      const FacetSlot twin = edges.match(edge_key(e0, e1), FacetSlot(t, i));
      if (!twin.is_none()) {
        records_[t].adj[i] = twin;
        adj_at(twin) = FacetSlot(t, i);
      }
    }
  }
  for (const auto& b : S.boundary) mark[b.outer.tet()] = 0;
  // Cavity slots not reused (v hid vertices, or a move's region had more
  // tetrahedra than boundary facets) are freed.
  for (; reuse < cavity.size(); ++reuse) {
    const TetId c = cavity[reuse];
    records_[c].v[0] = kDeadMark;
    mark[c] = 0;
    free_tets_.push_back(c);
    --n_tets_;
  }
}

template <bool kWeighted>
InsertResult Triangulation::insert_vertex_impl(State& S, VertexId v, TetId hint,
                                               const CavityFilter* accept) {
  std::vector<TetId>& cavity = S.removed;
  const Vec3& p = points_[v];
  const TetId t0 = locate_from(S, p, hint);
  cavity.clear();
  S.created.clear();

  if (!is_infinite(t0)) {
    // A point at an existing vertex is a duplicate unless it is heavier.
    for (int i = 0; i < 4; ++i) {
      const VertexId u = records_[t0].v[i];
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

  // Conflict zone: a search from t0 through conflicting neighbours.
  // Marks: kIn for the cavity, kOut for tested neighbours outside it; both
  // are cleared again below (all of them are boundary neighbours or reused).
  uint8_t* mark = S.mark.data();
  S.boundary.clear();
  mark[t0] = kIn;
  cavity.push_back(t0);
  // Breadth first, with the cavity as the queue: a tetrahedron found in conflict
  // has its record in cache, so its neighbours' records are prefetched then
  // and have arrived by the time it is expanded.
  for (int f = 0; f < 4; ++f) __builtin_prefetch(&records_[records_[t0].adj[f].tet()]);
  for (size_t q = 0; q < cavity.size(); ++q) {
    const TetId c = cavity[q];
    for (int f = 0; f < 4; ++f) {
      const FacetSlot slot = records_[c].adj[f];
      const TetId n = slot.tet();
      if (mark[n] == kIn) continue;
      if (mark[n] != kOut) {
        if (conflict_impl<kWeighted>(n, p, wv, v)) {
          mark[n] = kIn;
          cavity.push_back(n);
          for (int g = 0; g < 4; ++g) __builtin_prefetch(&records_[records_[n].adj[g].tet()]);
          continue;
        }
        mark[n] = kOut;
      }
      S.add_boundary(records_[c].v, f, v, slot);
    }
  }

  if (accept && !(*accept)(cavity)) {
    for (TetId c : cavity) mark[c] = 0;
    for (const auto& b : S.boundary) mark[b.outer.tet()] = 0;
    cavity.clear();
    vstate_[v] = VertexState::hidden;  // given back by insert()
    ++n_hidden_;
    return {kNoVertex, InsertStatus::rejected, 0};
  }

  // Vertices inside the cavity but on no boundary facet are hidden by v.
  uint32_t n_hidden_by_v = 0;
  if constexpr (kWeighted) {
    if (S.vertex_stamp.size() < points_.size()) S.vertex_stamp.resize(points_.capacity(), 0);
    if (++S.vstamp == 0) {
      std::fill(S.vertex_stamp.begin(), S.vertex_stamp.end(), 0u);
      S.vstamp = 1;
    }
    const uint32_t on_boundary = S.vstamp;
    for (const auto& b : S.boundary)
      for (int i = 0; i < 4; ++i)
        if (b.v[i] != kGhost) S.vertex_stamp[b.v[i]] = on_boundary;
    if (S.refuse_hiding) {
      const bool hides = std::any_of(cavity.begin(), cavity.end(), [&](TetId c) {
        for (int i = 0; i < 4; ++i) {
          const VertexId u = records_[c].v[i];
          if (u != kGhost && S.vertex_stamp[u] != on_boundary) return true;
        }
        return false;
      });
      if (hides) {  // nothing changed yet
        for (TetId c : cavity) mark[c] = 0;
        for (const auto& b : S.boundary) mark[b.outer.tet()] = 0;
        cavity.clear();
        vstate_[v] = VertexState::hidden;
        ++n_hidden_;
        return {kNoVertex, InsertStatus::rejected, 0};
      }
    }
    for (TetId c : cavity)
      for (int i = 0; i < 4; ++i) {
        const VertexId u = records_[c].v[i];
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
    for (TetId c : cavity)
      if (!std::binary_search(S.created_first.begin(), S.created_first.end(), c))
        journal_tets(S, std::span<const TetId>(&c, 1));
  star_cavity(S);
  vstate_[v] = VertexState::active;
  ++n_active_vertices_;
  S.start = S.created.front();
  return {v, InsertStatus::inserted, n_hidden_by_v};
}

}  // namespace tessa::triangulation
