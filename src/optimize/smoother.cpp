// The global smoothers. Both move every free vertex, iteration after
// iteration, towards a target computed from the mesh as it was at the start
// of the iteration:
// - ODT (optimal Delaunay triangulation; Chen & Xu 2004, Alliez, Cohen-
//   Steiner, Yvinec and Desbrun, "Variational tetrahedral meshing", 2005):
//   the volume-weighted mean of the circumcentres of the vertex's mesh
//   tetrahedra, which minimizes the interpolation error of x^2 over the
//   Delaunay cells;
// - Lloyd (centroidal Voronoi tessellation; Du, Faber and Gunzburger 1999):
//   the centroid of the vertex's Voronoi cell clipped to the domain (each
//   Voronoi face is cut where its edges cross the surface, at the surface
//   centres of the complex's facets), which minimizes the same error over the
//   Voronoi cells.
// Surface vertices move in their tangent plane, for ODT only part of the way
// (odt_target), and are projected back on their surface; those next to a
// curve where patches meet stay (smoothable).
// A move is kept when no tetrahedron it creates is worse than the worst angle
// of the mesh before the smoother started (so the minimum never gets worse);
// a refused move is tried once more at half the length.
#include <algorithm>
#include <cmath>

#include "optimize/optimizers.hpp"
#include "optimize/run_clock.hpp"

namespace tessa::optimize {

namespace {

constexpr int kDefaultMaxIterations = 1000;

// A surface vertex goes kSurfaceOdtStep of the way to the same target (the
// caller keeps the tangential part of the step and projects the result back
// on the surface). The circumcentres of the flat tetrahedra along the
// boundary lie far off and swing as the vertex moves; their volumes weigh
// them little, and the shorter step keeps the vertex from going round in
// cycles (at the full step ODT ran to its iteration limit on torus+sphere).
// Against the 2D analogue (the area-weighted mean of the circumcentres of the
// vertex's facets, which evens out the facets but not the tetrahedra under
// them), on torus+sphere at the sizes 0.16-0.3 the tetrahedra with an angle
// under 10 degrees after ODT fell by 18-36% (382 to 271 at s = 0.2; CGAL's
// ODT: 247), for 11% more time; on the sphere at s = 0.1, from 8 to 3.
constexpr double kSurfaceOdtStep = 0.3;

Vec3 odt_target(const Mover& m, VertexId v, bool& ok) {
  const auto& tri = m.tri();
  Vec3 sum{0, 0, 0};
  double volume = 0;
  for (TetId t : m.star(v)) {
    if (!m.in_mesh(t)) continue;
    const VertexId* q = tri.vertices(t);
    const double vol =
        dot(tri.point(q[1]) - tri.point(q[0]),
            cross(tri.point(q[2]) - tri.point(q[0]), tri.point(q[3]) - tri.point(q[0])));
    sum = sum + vol * m.complex().label_point(t);
    volume += vol;
  }
  ok = volume > 0;
  if (!ok) return tri.point(v);
  const Vec3 target = sum * (1 / volume);
  return m.on_surface(v) ? tri.point(v) + kSurfaceOdtStep * (target - tri.point(v)) : target;
}

Vec3 lloyd_target(const Mover& m, VertexId v, bool& ok, std::vector<TetId>& ring,
                  std::vector<Vec3>& poly, std::vector<VertexId>& seen) {
  const auto& tri = m.tri();
  const Vec3 p = tri.point(v);
  Vec3 sum{0, 0, 0};
  double volume = 0;
  seen.clear();
  for (TetId t : m.star(v)) {
    const int iv = tri.index_of(t, v);
    for (int j = 0; j < 4; ++j) {
      const VertexId u = tri.vertex(t, j);
      if (j == iv || u == triangulation::kGhost) continue;
      if (std::find(seen.begin(), seen.end(), u) != seen.end()) continue;
      seen.push_back(u);
      ring.clear();
      tri.tets_around_edge(t, iv, j, ring);
      // The Voronoi face of edge (v, u): circumcentres around the edge,
      // clipped to the domain at the complex's facets.
      poly.clear();
      const size_t k = ring.size();
      for (size_t i = 0; i < k; ++i) {
        const TetId a = ring[i], b = ring[(i + 1) % k];
        const bool ina = m.in_mesh(a), inb = m.in_mesh(b);
        if (ina) poly.push_back(m.complex().label_point(a));
        if (ina != inb) {
          int f = 0;
          while (tri.neighbor(a, f) != b) ++f;
          if (m.complex().in_complex(a, f)) poly.push_back(m.complex().facet(a, f).center);
        }
      }
      for (size_t i = 1; i + 1 < poly.size(); ++i) {
        const double vol = std::fabs(dot(poly[0] - p, cross(poly[i] - p, poly[i + 1] - p)));
        sum = sum + (vol / 4) * (p + poly[0] + poly[i] + poly[i + 1]);
        volume += vol;
      }
    }
  }
  ok = volume > 0;
  return ok ? sum * (1 / volume) : p;
}

// The vertices a smoother may move: those Mover::movable allows, less the
// surface vertices next to a junction vertex (one whose facets lie on
// several patches) when the run starts. The junction vertices stay, and so
// does the ring of facets around them: a neighbour sliding along its patch
// drags the facets that meet at the unprotected curve, and with them the
// volume between subdomains. On the tests' coarse torus+sphere mesh whole
// runs took 0.84% (ODT) and 1.53% (Lloyd) of the smallest subdomain's volume
// with those neighbours free, 0.1% with them held; and on torus+sphere at
// s = 0.2 Lloyd then left 472 tetrahedra with an angle under 10 degrees
// instead of 631, in less than half the time.
std::vector<uint8_t> smoothable(const Mover& m) {
  const auto& tri = m.tri();
  std::vector<uint8_t> may(tri.vertex_capacity(), 0);
  for (VertexId v = 0; v < may.size(); ++v) may[v] = tri.is_active(v) && m.movable(v);
  std::vector<VertexId> around;
  for (VertexId v = 0; v < may.size(); ++v) {
    if (!tri.is_active(v) || !m.on_surface(v) || m.on_one_patch(v)) continue;
    around.clear();
    m.adjacent_vertices(v, around);
    for (VertexId u : around)
      if (u != triangulation::kGhost && m.on_surface(u)) may[u] = 0;
  }
  return may;
}

}  // namespace

OptimizerReport smooth(Mover& m, Smoother kind, const SmootherOptions& o,
                       const ProgressCallback& progress) {
  const char* name = kind == Smoother::odt ? "odt" : "lloyd";
  RunClock clock(o.time_limit);
  OptimizerReport rep;
  rep.name = name;
  const auto& tri = m.tri();
  rep.min_dihedral_before = m.mesh_min();
  const double floor = rep.min_dihedral_before;
  const int max_iterations = o.max_iteration_number > 0 ? o.max_iteration_number
                             : o.time_limit > 0         ? INT32_MAX
                                                        : kDefaultMaxIterations;
  // Vertices of the mesh that may move.
  const std::vector<uint8_t> may = smoothable(m);
  auto may_move = [&](VertexId v) { return v < may.size() && may[v]; };
  std::vector<uint8_t> active(tri.vertex_capacity(), 0);
  tri.for_each_finite_tet([&](TetId t) {
    if (!m.in_mesh(t)) return;
    for (int i = 0; i < 4; ++i)
      if (may_move(tri.vertex(t, i))) active[tri.vertex(t, i)] = 1;
  });
  std::vector<std::pair<VertexId, Vec3>> moves;
  struct LastMove {
    int iteration = -2;
    Vec3 d{0, 0, 0};
  };
  std::vector<LastMove> last(tri.vertex_capacity());
  std::vector<TetId> ring;
  std::vector<Vec3> poly;
  std::vector<VertexId> seen, around;
  rep.stop = OptimizeStop::iteration_limit;
  bool stopped = false;
  for (int it = 0; it < max_iterations && !stopped; ++it) {
    if (clock.tick(progress, name, tri.number_of_vertices(), rep.stop, true)) break;
    ++rep.iterations;
    // Targets, all from the mesh as it is now.
    moves.clear();
    double largest = 0;
    for (VertexId v = 0; v < active.size(); ++v) {
      if (!active[v] || !tri.is_active(v)) continue;
      bool ok = false;
      const Vec3 target =
          kind == Smoother::odt ? odt_target(m, v, ok) : lloyd_target(m, v, ok, ring, poly, seen);
      if (!ok) continue;
      const double L = m.shortest_edge(v);
      Vec3 d = target - tri.point(v);
      if (m.on_surface(v)) {
        const auto n = m.normal(v);
        if (!n) continue;
        d = d - dot(d, *n) * *n;
      }
      const double ratio = norm(d) / L;
      if (ratio < o.freeze_bound) {
        active[v] = 0;  // frozen until a neighbour moves
        continue;
      }
      // A vertex sent back the way it came (its target jumps across it from
      // one iteration to the next, as next to the unprotected curves where
      // surfaces meet) oscillates: it stays where it is and does not count
      // against convergence.
      if (last[v].iteration + 1 == it && dot(d, last[v].d) < -0.5 * norm(d) * norm(last[v].d)) {
        active[v] = 0;
        continue;
      }
      moves.push_back({v, tri.point(v) + d});
    }
    if (moves.empty()) {
      rep.stop = OptimizeStop::converged;
      break;
    }
    std::fill(active.begin(), active.end(), 0);
    for (const auto& [v, target] : moves) {
      if (clock.tick(progress, name, tri.number_of_vertices(), rep.stop)) {
        stopped = true;
        break;
      }
      const Vec3 p = tri.point(v);
      bool kept = false;
      for (double f : {1.0, 0.5}) {
        Vec3 q = p + f * (target - p);
        if (m.on_surface(v)) {
          const auto n = m.normal(v);
          if (!n) break;
          const auto s = m.project(v, q, *n, m.shortest_edge(v));
          if (!s) continue;
          q = *s;
        }
        if (m.try_move(v, q, tri.weight(v), floor, true)) {
          kept = true;
          break;
        }
      }
      if (!kept) continue;  // refused: it stays, and waits for its neighbours
      ++rep.moves;
      largest = std::max(largest, norm(tri.point(v) - p) / m.shortest_edge(v));
      if (last.size() <= v) last.resize(tri.vertex_capacity());
      last[v] = {it, tri.point(v) - p};
      active.resize(tri.vertex_capacity(), 0);
      active[v] = 1;
      around.clear();
      m.adjacent_vertices(v, around);
      for (VertexId u : around)
        if (u != triangulation::kGhost && may_move(u)) active[u] = 1;
    }
    // Converged when no kept move was longer than `convergence` times the
    // vertex's shortest edge (refused moves do not count: those vertices
    // cannot move).
    if (!stopped && largest < o.convergence) {
      rep.stop = OptimizeStop::converged;
      break;
    }
  }
  rep.min_dihedral_after = m.mesh_min();
  rep.seconds = clock.seconds();
  return rep;
}

}  // namespace tessa::optimize
