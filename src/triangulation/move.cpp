// Regular triangulation, vertex move (triangulation layer): in place, by
// re-coning the changed region (with at most one 2-3 flip), or by removal and
// re-insertion; the journal that undoes a move.
#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "triangulation/triangulation.hpp"
#include "triangulation/triangulation_impl.hpp"

namespace tessa::triangulation {

using geometry::orient3d;

InsertStatus Triangulation::move(Context& ctx, VertexId v, const Vec3& p, double w, Hiding hiding) {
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
  State& S = begin(ctx);
  S.journal.clear();
  S.journal_v = v;
  S.journal_p = points_[v];
  S.journal_w = weight(v);
  S.journal_valid = true;
  S.journal_generation = generation_.id();
  S.journal_change = changes_;
  // The two local paths need v inside the hull (no infinite tetrahedron in
  // its star); they share the star.
  S.star.clear();
  collect_star(S, v, S.star);
  const bool on_hull =
      std::any_of(S.star.begin(), S.star.end(), [&](TetId t) { return is_infinite(t); });
  if (!on_hull && move_in_place(S, v, p, w)) {
    ++S.move_stats.in_place;
    return InsertStatus::inserted;
  }
  if (!on_hull && move_by_recone(S, v, p, w)) {
    ++S.move_stats.recone;
    return InsertStatus::inserted;
  }
  ++S.move_stats.general;

  // The star changes: remove, then insert at the new place. The lists of
  // deleted and created tetrahedra cover both steps: deleted = the old star
  // and the old tetrahedra the insertion destroyed; created = what is alive
  // of both steps' new tetrahedra.
  S.star.clear();
  collect_star(S, v, S.star);
  journal_tets(S, S.star);
  remove_impl(S, v);
  S.removed_first.assign(S.removed.begin(), S.removed.end());
  S.created_first.assign(S.created.begin(), S.created.end());
  std::sort(S.created_first.begin(), S.created_first.end());
  points_[v] = p;
  if (weighted_) weights_[v] = w;
  vstate_[v] = VertexState::pending;
  const TetId hint = S.start;
  S.journal_insert = true;
  S.refuse_hiding = hiding == Hiding::refuse;
  const InsertResult r = insert_vertex(S, v, hint);
  S.journal_insert = false;
  S.refuse_hiding = false;
  if (hiding == Hiding::refuse && r.status != InsertStatus::inserted) {
    restore_removed(S, v);
    return InsertStatus::rejected;
  }
  if (r.status != InsertStatus::inserted || r.hidden_vertices > 0) S.journal_valid = false;
  // insert_vertex set S's lists to its own step (and emptied them if v
  // ended up hidden or a duplicate).
  const bool inserted = r.status == InsertStatus::inserted;
  std::vector<TetId>& removed = S.removed_all;
  std::vector<TetId>& created = S.created_all;
  removed = S.removed_first;
  created.clear();
  if (inserted) {
    std::vector<TetId> second(S.removed.begin(), S.removed.end());
    std::sort(second.begin(), second.end());
    for (TetId t : second)
      if (!std::binary_search(S.created_first.begin(), S.created_first.end(), t))
        removed.push_back(t);
    for (TetId t : S.created_first)
      if (!std::binary_search(second.begin(), second.end(), t)) created.push_back(t);
    created.insert(created.end(), S.created.begin(), S.created.end());
  } else {
    created = S.created_first;
  }
  S.removed.assign(removed.begin(), removed.end());
  S.created.assign(created.begin(), created.end());
  return r.status;
}

// A move's insertion step changed nothing (v would be hidden, a duplicate or
// hide vertices): the removal's tetrahedra go and v's star comes back from
// the journal in its own slots, so that nothing outside the triangulation
// (per-slot data of the complex) sees a change.
void Triangulation::restore_removed(State& S, VertexId v) {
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
    S.mark[r.slot] = 0;
    records_[r.slot] = r.rec;
    bool infinite = false;
    for (int j = 0; j < 4; ++j) {
      if (r.rec.v[j] == kGhost)
        infinite = true;
      else
        vertex_tet_[r.rec.v[j]] = r.slot;
    }
    n_infinite_tets_ += infinite;
    for (int f = 0; f < 4; ++f) {
      const FacetSlot outer = r.rec.adj[f];
      if (!std::binary_search(star.begin(), star.end(), outer.tet()))
        adj_at(outer) = FacetSlot(r.slot, f);
    }
  }
  points_[v] = S.journal_p;
  if (weighted_) weights_[v] = S.journal_w;
  vstate_[v] = VertexState::active;
  --n_hidden_;  // the failed insertion counted v as hidden
  ++n_active_vertices_;
  S.journal_valid = false;
  S.removed.clear();
  S.created.clear();
  S.start = S.journal.front().slot;
}

void Triangulation::tets_before_move(const Context& ctx, std::vector<TetId>& slots,
                                     std::vector<VertexId>& vertices) const {
  if (!can_look_back(ctx)) throw InternalError("triangulation: no move to look back on");
  const State& S = *ctx.state_;
  slots.clear();
  vertices.clear();
  if (S.journal.empty()) {  // in place: the same tetrahedra, the vertex elsewhere
    for (TetId t : S.removed) {
      slots.push_back(t);
      vertices.insert(vertices.end(), records_[t].v, records_[t].v + 4);
    }
    return;
  }
  for (const auto& r : S.journal) {
    slots.push_back(r.slot);
    vertices.insert(vertices.end(), r.rec.v, r.rec.v + 4);
  }
}

Vec3 Triangulation::point_before_move(const Context& ctx) const {
  if (!can_look_back(ctx)) throw InternalError("triangulation: no move to look back on");
  return ctx.state_->journal_p;
}

void Triangulation::journal_tets(State& S, std::span<const TetId> tets) {
  for (TetId t : tets) {
    State::Record r;
    r.slot = t;
    r.rec = records_[t];
    S.journal.push_back(r);
  }
}

void Triangulation::undo_move(Context& ctx) {
  if (!can_look_back(ctx) || !is_active(ctx.state_->journal_v))
    throw InternalError("triangulation: undo_move without a move to undo");
  State& S = begin(ctx);  // (the journal is no longer valid after this)
  const VertexId v = S.journal_v;
  points_[v] = S.journal_p;
  if (weighted_) weights_[v] = S.journal_w;
  std::vector<TetId>& created = S.created;
  if (S.journal.empty()) {  // an in-place move: the star is unchanged
    std::swap(S.removed, created);
    S.undo_origins.assign(created.begin(), created.end());
    return;
  }
  // The tetrahedra of the move go; the old ones come back in free slots,
  // linked to each other through the map and to the unchanged outer ones.
  std::vector<TetId> gone(created.begin(), created.end());
  for (TetId t : gone) kill_tet(t);
  created.clear();
  for (size_t i = 0; i < S.journal.size(); ++i) {
    const TetId t = new_tet(S);
    S.mark[t] = 0;
    created.push_back(t);
  }
  // Facets shared by two restored tetrahedra are matched by their vertices
  // (a record taken after the removal step points into the removal's own
  // tetrahedra on those facets); the others keep their recorded outer
  // neighbour, which the move did not touch.
  auto& keys = S.journal_keys;
  keys.clear();
  for (size_t i = 0; i < S.journal.size(); ++i) {
    const auto& r = S.journal[i];
    const TetId t = created[i];
    bool infinite = false;
    for (int j = 0; j < 4; ++j) {
      records_[t].v[j] = r.rec.v[j];
      if (r.rec.v[j] == kGhost)
        infinite = true;
      else
        vertex_tet_[r.rec.v[j]] = t;
    }
    n_infinite_tets_ += infinite;
    for (int f = 0; f < 4; ++f) {
      std::array<VertexId, 3> k = {r.rec.v[kFacet[f][0]], r.rec.v[kFacet[f][1]],
                                   r.rec.v[kFacet[f][2]]};
      std::sort(k.begin(), k.end());
      keys.push_back({k, FacetSlot(TetId(i), f)});  // by journal index
    }
  }
  std::sort(keys.begin(), keys.end());
  // From journal indices to the restored tetrahedra's slots.
  auto slot_of = [&](FacetSlot k) { return FacetSlot(created[k.tet()], k.facet()); };
  for (size_t i = 0; i < keys.size(); ++i) {
    const FacetSlot a = slot_of(keys[i].slot);
    if (i + 1 < keys.size() && keys[i + 1].k == keys[i].k) {
      const FacetSlot b = slot_of(keys[i + 1].slot);
      adj_at(a) = b;
      adj_at(b) = a;
      ++i;
      continue;
    }
    const FacetSlot outer = S.journal[keys[i].slot.tet()].rec.adj[keys[i].slot.facet()];
    adj_at(a) = outer;
    adj_at(outer) = a;
  }
  S.removed.assign(gone.begin(), gone.end());
  S.undo_origins.clear();
  for (const auto& r : S.journal) S.undo_origins.push_back(r.slot);
  S.start = created.front();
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
bool Triangulation::move_by_recone(State& S, VertexId v, const Vec3& p, double w) {
  const Placement old = place(v, p, w);
  uint8_t* mark = S.mark.data();
  std::vector<TetId>& cavity = S.removed;  // the region
  cavity.assign(S.star.begin(), S.star.end());
  for (TetId t : cavity) mark[t] = kIn;
  S.boundary.clear();
  bool ok = true;
  for (size_t q = 0; q < cavity.size() && ok; ++q) {
    const TetId c = cavity[q];
    for (int f = 0; f < 4; ++f) {
      const FacetSlot slot = records_[c].adj[f];
      const TetId n = slot.tet();
      if (mark[n] == kIn) continue;
      if (mark[n] != kOut) {
        if (conflict(n, v)) {
          if (is_infinite(n)) {
            ok = false;
            break;
          }
          mark[n] = kIn;
          cavity.push_back(n);
          continue;
        }
        mark[n] = kOut;
      }
      S.add_boundary(records_[c].v, f, v, slot);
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
      edges.push_back({edge_key(e0, e1), uint32_t(i)});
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
  if (ok && bad != SIZE_MAX) ok = plan_flip23(S, v, bad, flip);
  if (ok) {  // no vertex of the region may vanish inside it
    auto& on = S.recone_vertices;
    on.clear();
    for (const auto& b : S.boundary)
      for (int j = 0; j < 4; ++j) on.push_back(b.v[j]);
    std::sort(on.begin(), on.end());
    for (TetId c : cavity)
      for (int j = 0; j < 4 && ok; ++j)
        if (!std::binary_search(on.begin(), on.end(), records_[c].v[j])) ok = false;
  }
  if (!ok) {
    for (TetId c : cavity) mark[c] = 0;
    for (const auto& b : S.boundary) mark[b.outer.tet()] = 0;
    // Outer tetrahedra tested before the search stopped.
    for (TetId c : cavity)
      for (int f = 0; f < 4; ++f) mark[records_[c].adj[f].tet()] = 0;
    place(v, old.p, old.w);
    cavity.clear();
    return false;
  }
  journal_tets(S, cavity);
  star_cavity(S);
  if (bad != SIZE_MAX) {
    apply_flip23(S, flip);
    ++S.move_stats.recone_flip;
  }
  S.start = S.created.front();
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
bool Triangulation::plan_flip23(const State& S, VertexId v, size_t edge_index, Flip23& fl) const {
  const auto& edges = S.recone_edges;
  fl.i1 = edges[edge_index].second;
  fl.i2 = edges[edge_index + 1].second;
  fl.e0 = VertexId(edges[edge_index].first >> 32);
  fl.e1 = VertexId(edges[edge_index].first);
  const auto& b1 = S.boundary[fl.i1];
  const auto& b2 = S.boundary[fl.i2];
  auto apex_of = [&](const State::Boundary& b, VertexId x, VertexId y) {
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
    const VertexId x = records_[bb->outer.tet()].v[bb->outer.facet()];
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
      const uint64_t key = edge_key(e, c);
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
// tetrahedra over boundary facets i1 and i2 (S.created[i1] and [i2])
// give their slots and one new slot to the three tetrahedra.
void Triangulation::apply_flip23(State& S, const Flip23& fl) {
  const TetId t1 = S.created[fl.i1], t2 = S.created[fl.i2];
  // The six outer faces, by their vertex sets: for each old face not shared
  // by t1 and t2, its packed neighbour slot.
  struct Outer {
    VertexId k[3];
    FacetSlot slot;
  };
  Outer outer[6];
  int n = 0;
  for (TetId t : {t1, t2})
    for (int f = 0; f < 4; ++f) {
      const FacetSlot slot = records_[t].adj[f];
      if (slot.tet() == t1 || slot.tet() == t2) continue;  // the flipped facet
      Outer& o = outer[n++];
      for (int j = 0; j < 3; ++j) o.k[j] = records_[t].v[kFacet[f][j]];
      std::sort(o.k, o.k + 3);
      o.slot = slot;
    }
  const TetId t3 = new_tet(S);
  S.mark[t3] = 0;
  S.created.push_back(t3);
  const TetId slots[3] = {t1, t3, t2};  // (a, b, v, e0), (a, b, e0, e1), (a, b, e1, v)
  for (int k = 0; k < 3; ++k) {
    std::memcpy(records_[slots[k]].v, fl.t[k], sizeof fl.t[k]);
    for (int j = 0; j < 4; ++j) vertex_tet_[fl.t[k][j]] = slots[k];
  }
  for (int k = 0; k < 3; ++k) {
    const TetId t = slots[k];
    for (int f = 0; f < 4; ++f) {
      VertexId key[3];
      for (int j = 0; j < 3; ++j) key[j] = records_[t].v[kFacet[f][j]];
      std::sort(key, key + 3);
      bool done = false;
      for (int m = 0; m < 6 && !done; ++m)
        if (outer[m].k[0] == key[0] && outer[m].k[1] == key[1] && outer[m].k[2] == key[2]) {
          records_[t].adj[f] = outer[m].slot;
          adj_at(outer[m].slot) = FacetSlot(t, f);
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
          for (int j = 0; j < 3; ++j) key2[j] = records_[u].v[kFacet[g][j]];
          std::sort(key2, key2 + 3);
          if (key2[0] == key[0] && key2[1] == key[1] && key2[2] == key[2]) {
            records_[t].adj[f] = FacetSlot(u, g);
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
bool Triangulation::move_in_place(State& S, VertexId v, const Vec3& p, double w) {
  const Placement old = place(v, p, w);
  bool ok = true;
  for (TetId t : S.star) {
    const VertexId* q = records_[t].v;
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
      const VertexId x = records_[n].v[mirror_index(t, f)];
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
  S.removed.assign(S.star.begin(), S.star.end());
  S.created.assign(S.star.begin(), S.star.end());
  S.start = S.star.front();
  return true;
}

}  // namespace tessa::triangulation
