// Regular triangulation, queries (triangulation layer): incident tetrahedra
// and vertices, edges and facets by their vertices, and the duals (weighted
// circumcentres, the dual segment or ray of a facet).
#include <algorithm>
#include <string>
#include <vector>

#include "geometry/constructions.hpp"
#include "tessa/error.hpp"
#include "triangulation/triangulation.hpp"
#include "triangulation/triangulation_impl.hpp"

namespace tessa::triangulation {

void Triangulation::incident_tets(Context& ctx, VertexId v, std::vector<TetId>& out) const {
  collect_star(state_of(ctx), v, out);
}

void Triangulation::collect_star(State& S, VertexId v, std::vector<TetId>& out) const {
  const TetId t0 = vertex_tet_[v];
  if (t0 == kNoTet) return;
  uint8_t* mark = marks(S);
  const size_t first = out.size();
  out.push_back(t0);
  mark[t0] = kIn;
  for (size_t q = first; q < out.size(); ++q) {
    const TetId t = out[q];
    for (int f = 0; f < 4; ++f) {
      if (records_[t].v[f] == v) continue;  // the facet opposite v does not contain it
      const TetId n = neighbor(t, f);
      if (mark[n] == kIn) continue;
      mark[n] = kIn;
      out.push_back(n);
    }
  }
  for (size_t q = first; q < out.size(); ++q) mark[out[q]] = 0;
}

void Triangulation::adjacent_vertices(Context& ctx, VertexId v, std::vector<VertexId>& out) const {
  std::vector<TetId> star;
  incident_tets(ctx, v, star);
  const size_t first = out.size();
  for (TetId t : star)
    for (int i = 0; i < 4; ++i) {
      const VertexId u = records_[t].v[i];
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

bool Triangulation::find_edge(Context& ctx, VertexId a, VertexId b, TetId& t, int& i,
                              int& j) const {
  if (!is_active(a)) return false;
  std::vector<TetId> star;
  incident_tets(ctx, a, star);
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

bool Triangulation::find_facet(Context& ctx, VertexId a, VertexId b, VertexId c, TetId& t,
                               int& f) const {
  if (!is_active(a)) return false;
  std::vector<TetId> star;
  incident_tets(ctx, a, star);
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
  const VertexId* tv = records_[t].v;
  const auto z =
      geometry::weighted_circumcenter(points_[tv[0]], weight(tv[0]), points_[tv[1]], weight(tv[1]),
                                      points_[tv[2]], weight(tv[2]), points_[tv[3]], weight(tv[3]));
  if (!z) throw InternalError("triangulation: flat tetrahedron " + std::to_string(t));
  return *z;
}

DualOfFacet Triangulation::dual(TetId t, int f) const {
  TetId n = neighbor(t, f);
  if (records_[t].v[f] == kGhost || (is_infinite(t) && is_infinite(n)))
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
  const VertexId* tv = records_[t].v;
  const Vec3& a = points_[tv[kFacet[f][0]]];
  const Vec3& b = points_[tv[kFacet[f][1]]];
  const Vec3& c = points_[tv[kFacet[f][2]]];
  d.is_ray = true;
  d.target_or_direction = -cross(b - a, c - a);  // away from t's vertex f
  return d;
}

}  // namespace tessa::triangulation
