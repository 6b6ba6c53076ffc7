// Regular triangulation, validity check (triangulation layer): combinatorics,
// orientation, local regularity, hull convexity and the Euler characteristic.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "geometry/predicates.hpp"
#include "triangulation/triangulation.hpp"
#include "triangulation/triangulation_impl.hpp"

namespace tessa::triangulation {

using geometry::orient3d;

ValidityReport Triangulation::validate() const {
  auto fail = [](std::string m) { return ValidityReport{false, std::move(m)}; };
  if (dimension_ < 3) return {};
  size_t live = 0, infinite = 0;
  for (TetId t = 0; t < tet_capacity(); ++t) {
    if (records_[t].v[0] == kDeadMark) continue;
    ++live;
    const VertexId* tv = records_[t].v;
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
      if (n >= tet_capacity() || records_[n].v[0] == kDeadMark)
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
    if (t == kNoTet || t >= tet_capacity() || records_[t].v[0] == kDeadMark || index_of(t, v) < 0)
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
