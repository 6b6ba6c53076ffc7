// Regular triangulation, vertex removal (triangulation layer): the hole is
// filled from the regular triangulation of the vertex's link.
#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "triangulation/triangulation.hpp"
#include "triangulation/triangulation_impl.hpp"

namespace tessa::triangulation {

using geometry::orient3d;

void Triangulation::remove(Context& ctx, VertexId v) {
  State& S = begin(ctx);
  if (!is_active(v))
    throw InputError("triangulation: cannot remove vertex " + std::to_string(v) +
                     ": it is not a vertex of the triangulation");
  if (n_active_vertices_ <= 4)
    throw InputError("triangulation: cannot remove vertex " + std::to_string(v) +
                     ": fewer than four vertices would remain");
  remove_impl(S, v);
}

// The hole left by v is filled with the tetrahedra of the regular
// triangulation of v's link vertices that lie inside it (Devillers & Teillaud,
// "Perturbations and vertex removal in a 3D Delaunay triangulation", 2003):
// those tetrahedra are regular for all the remaining vertices. The link is
// inserted in increasing id order so that the sub-triangulation's own ids, its
// SoS keys, order the points exactly as the main ids do.
void Triangulation::remove_impl(State& S, VertexId v) {
  S.star.clear();
  collect_star(S, v, S.star);
  S.link.clear();
  for (TetId t : S.star)
    for (int i = 0; i < 4; ++i) {
      const VertexId u = records_[t].v[i];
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
        const VertexId u = records_[o].v[i];
        if (!std::binary_search(S.link.begin(), S.link.end(), u)) extra = u;
      }
      if (extra != kNoVertex) break;
    }
    if (extra == kNoVertex)
      throw InputError("triangulation: cannot remove vertex " + std::to_string(v) +
                       ": the remaining vertices would be coplanar");
    S.link.insert(std::lower_bound(S.link.begin(), S.link.end(), extra), extra);
  }

  // A new start for each link: the same calls on the same link give the
  // same sub-triangulation, slot for slot, whatever was removed before.
  if (!S.sub) S.sub = std::make_unique<State::Sub>();
  Triangulation& sub = S.sub->tri;
  Context& sub_ctx = S.sub->ctx;
  sub.clear();
  sub_ctx.reset();
  sub.reserve(sub.state_of(sub_ctx), S.link.size());
  for (VertexId u : S.link) {
    const InsertResult r = sub.insert(sub_ctx, points_[u], weight(u));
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
  std::vector<FacetSlot>& wall = S.wall;  // sub slot -> outer main slot, or none
  wall.assign(4 * sub_cap, FacetSlot());
  std::vector<State::HoleFacet>& table = S.facets;
  size_t cap = 16;
  while (cap < 2 * S.star.size()) cap *= 2;
  table.assign(cap, State::HoleFacet{{kNoVertex, kNoVertex, kNoVertex}, kNoTet});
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
    for (int j = 0; j < 3; ++j) k[j] = records_[t].v[kFacet[f][j]];
    std::sort(k.begin(), k.end());
    size_t h = hash(k);
    while (table[h].star_index != kNoTet) h = (h + 1) & (cap - 1);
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
      for (size_t h = hash(k); table[h].star_index != kNoTet; h = (h + 1) & (cap - 1)) {
        if (table[h].k[0] != k[0] || table[h].k[1] != k[1] || table[h].k[2] != k[2]) continue;
        const TetId t = S.star[table[h].star_index];
        const int f = index_of(t, v);
        VertexId fv[3];
        for (int j = 0; j < 3; ++j) fv[j] = records_[t].v[kFacet[f][j]];
        if (same_cyclic_order(fv, sv)) {
          wall[FacetSlot(st, sf).index()] = records_[t].adj[f];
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
      if (!wall[FacetSlot(s, f).index()].is_none()) continue;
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
    records_[t].v[0] = kDeadMark;
    free_tets_.push_back(t);
    --n_tets_;
  }
  S.removed.assign(S.star.begin(), S.star.end());
  std::vector<TetId>& created = S.created;
  created.clear();
  for (TetId s : inside) {
    const TetId t = new_tet(S);
    main_of[s] = t;
    created.push_back(t);
    S.mark[t] = 0;
  }
  for (TetId s : inside) {
    const TetId t = main_of[s];
    bool infinite = false;
    for (int i = 0; i < 4; ++i) {
      const VertexId u = to_main(sub.vertex(s, i));
      records_[t].v[i] = u;
      if (u == kGhost)
        infinite = true;
      else
        vertex_tet_[u] = t;
    }
    n_infinite_tets_ += infinite;
    for (int f = 0; f < 4; ++f) {
      const FacetSlot outer = wall[FacetSlot(s, f).index()];
      if (!outer.is_none()) {
        records_[t].adj[f] = outer;
        adj_at(outer) = FacetSlot(t, f);
      } else {
        records_[t].adj[f] = FacetSlot(main_of[sub.neighbor(s, f)], sub.mirror_index(s, f));
      }
    }
  }
  vstate_[v] = VertexState::removed;
  vertex_tet_[v] = kNoTet;
  --n_active_vertices_;
  S.start = created.empty() ? kNoTet : created.front();
}

}  // namespace tessa::triangulation
