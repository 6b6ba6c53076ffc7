// Regular triangulation, point location (triangulation layer): a visibility
// walk with a random facet order, and the scan it falls back to.
#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "triangulation/triangulation.hpp"
#include "triangulation/triangulation_impl.hpp"

namespace tessa::triangulation {

using geometry::orient3d;

TetId Triangulation::locate(Context& ctx, const Vec3& p, TetId hint) const {
  if (dimension_ < 3) throw InputError("triangulation: locate() needs a 3D triangulation");
  return locate_from(state_of(ctx), p, hint);
}

// Starts at t, or where S's last operation ended, or at the first live
// tetrahedron, whichever is the first that is live.
TetId Triangulation::locate_from(State& S, const Vec3& p, TetId t) const {
  if (t == kNoTet || t >= tet_capacity() || records_[t].v[0] == kDeadMark) t = S.start;
  if (t == kNoTet || t >= tet_capacity() || records_[t].v[0] == kDeadMark) {
    t = 0;
    while (records_[t].v[0] == kDeadMark) ++t;
  }
  if (is_infinite(t)) t = neighbor(t, ghost_index(t));
  // Visibility walk, crossing a facet that separates t from p; the facet order
  // is random so that the walk cannot cycle forever (Devillers, Pion &
  // Teillaud 2002), and the step budget makes even bad luck finite.
  const size_t budget = 64 + 4 * n_tets_;
  uint64_t rng = S.rng;  // a local: the predicates' calls cannot touch it
  TetId prev = kNoTet;
  for (size_t step = 0; step < budget; ++step) {
    const TetRecord& rt = records_[t];
    const VertexId* tv = rt.v;
    // The next tetrahedron is one of these: start loading them all while the
    // orientation tests decide which.
    for (int f = 0; f < 4; ++f) __builtin_prefetch(&records_[rt.adj[f].tet()]);
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    const int r = int(rng & 3);
    TetId next = kNoTet;
    for (int k = 0; k < 4; ++k) {
      const int f = (r + k) & 3;
      const TetId n = rt.adj[f].tet();
      if (n == prev) continue;
      const Vec3& a = points_[tv[kFacet[f][0]]];
      const Vec3& b = points_[tv[kFacet[f][1]]];
      const Vec3& c = points_[tv[kFacet[f][2]]];
      if (orient3d(a, b, c, p) < 0) {
        next = n;
        break;
      }
    }
    if (next == kNoTet) {
      S.rng = rng;
      return t;
    }
    prev = t;
    t = next;
    if (is_infinite(t)) {
      S.rng = rng;
      return t;
    }
  }
  S.rng = rng;
  ++S.locate_fallbacks;
  return locate_scan(p);
}

TetId Triangulation::locate_scan(const Vec3& p) const {
  TetId outside = kNoTet;
  for (TetId t = 0; t < tet_capacity(); ++t) {
    if (records_[t].v[0] == kDeadMark) continue;
    const VertexId* tv = records_[t].v;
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

}  // namespace tessa::triangulation
