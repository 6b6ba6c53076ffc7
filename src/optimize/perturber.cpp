// The sliver perturber: moves a vertex of each sliver, worst first, to raise
// the smallest dihedral angle around it (in the spirit of Tournois, Srinivasan
// and Alliez, "Perturbing slivers in 3D Delaunay meshes", 2008). For each
// vertex of a sliver the candidates are steps along the gradient of the
// worst angle around the vertex and a few random steps, all relative to the
// vertex's shortest edge; surface vertices step in their tangent plane and
// are projected back on their surface. The candidates are ranked by the
// predicted angles (the star's combinatorics kept) and the best ones are
// tried for real: a move is kept only if the tetrahedra it creates are all
// better than the worst angle around the vertex before (mover.hpp). Gradient
// steps grow while their prediction improves; from the third pass at a bound
// on, the few slivers left get more random directions and real tries, and
// then blind tries (below).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <queue>

#include "optimize/optimizers.hpp"
#include "optimize/run_clock.hpp"
#include "optimize/slivers.hpp"
#include "tessa/error.hpp"

namespace tessa::optimize {

namespace {

constexpr double kAutoStep = 1.0;  // degrees the automatic bound rises by per pass
constexpr double kAutoMax = 40.0;  // the automatic bound stops here
constexpr int kMaxPasses = 8;      // passes at one bound
constexpr int kEffortPass = 3;     // from this pass at a bound on, more candidates
// Blind tries, in the effort passes only, once the predicted candidates
// failed: real moves in random (tangent) directions, of lengths between
// kBlindShortest and kBlindLongest times the vertex's shortest edge
// (log-uniform), taking the four vertices in turn, kBlindTries in all. A
// sliver's four vertices are nearly cospherical, so a small move often flips
// it out of the triangulation, and a long one leaves the star's kernel; the
// predictions keep the star's combinatorics and see neither. After the
// first passes on torus + sphere (s = 0.2), brute force over 576 real moves
// per vertex found kept moves for a vertex of every sliver left, for most
// of them moves no prediction had ranked above the sliver. Over 21 facet
// sizes from 0.16 to 0.3 on torus + sphere the final minimum (after
// exudation) went from 8.3-15.0 degrees (mean 13.4, 15 at 3 sizes) to 15.0
// at every size, for -5% to +11% of the perturbation's instructions (4
// sizes measured). Uniform lengths in [0.03, 0.6] left 3 of the 21 sizes
// below 15; 48 tries of those, 3 of 11.
constexpr int kBlindTries = 96;
constexpr double kBlindShortest = 0.01, kBlindLongest = 0.6;
// Largest share of the changed region's volume a move of a vertex with facets
// on several patches may pass between subdomains (Mover::try_move). On
// torus+sphere with ODT and Lloyd first (which alone move 0.9% of the inner
// subdomain's volume) unlimited junction moves took the total past 1%; 5%
// per move keeps it at 0.99% and most of the gain in angle.
constexpr double kJunctionExchange = 0.05;
// Volume vertices inserted in the slivers that no move fixed: at the label
// point (the weighted circumcentre) and at random points within
// kInsertSpread times the circumradius of it, kInsertTries in all per
// sliver, in up to kInsertRounds rounds, each followed by the passes again.
// Where every corner of a sliver is on the surface (a thin part of the
// domain holds no volume vertex: the torus at facet size 0.15 has none)
// moves stay on the surface and could not lift the last slivers above 13.6
// degrees, even by brute force; a vertex inside the sliver splits it.
constexpr int kInsertRounds = 4, kInsertTries = 8;
constexpr double kInsertSpread = 0.3;

class Perturber {
 public:
  Perturber(Mover& m, uint64_t seed) : m_(m), rng_(seed * 0x9E3779B97F4A7C15ull + 1) {}

  // Tries to raise the smallest angle of t by moving one of its vertices.
  bool improve(TetId t);
  // Tries to replace t by inserting a volume vertex in it (Mover::try_insert).
  bool split(TetId t);
  // Candidates tried for real per kind, random directions per vertex, and
  // blind tries: raised for the few slivers the first passes leave.
  int max_tries = 3, random_directions = 8, blind_tries = 0;

 private:
  struct Candidate {
    double predicted;
    VertexId v;
    Vec3 p;
  };
  void candidates_for(VertexId v, bool random, double before, std::vector<Candidate>& out);
  // q itself for a volume vertex; for a surface vertex, q brought back on
  // its surface along its normal, within half its shortest edge (nullopt
  // when it has no normal or the projection fails).
  std::optional<Vec3> placed(VertexId v, const Vec3& q) const;
  // A step of `length` times v's shortest edge in direction d (tangent for
  // a surface vertex), placed.
  std::optional<Vec3> step(VertexId v, Vec3 d, double length) const;
  bool try_at(VertexId v, const Vec3& q, double before);
  double uniform() {  // splitmix64 -> [0, 1)
    uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return double(z >> 11) * 0x1p-53;
  }
  Vec3 random_unit() {
    while (true) {
      const Vec3 d{2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1};
      const double n2 = squared_norm(d);
      if (n2 > 1e-4 && n2 <= 1) return d * (1 / std::sqrt(n2));
    }
  }

  Mover& m_;
  uint64_t rng_;
  std::vector<Candidate> cands_;
};

// Gradient (numerical, central differences) of the smallest angle of the
// worst mesh tetrahedron around v, with respect to v's position.
Vec3 worst_angle_gradient(const Mover& m, VertexId v, double h) {
  const auto& tri = m.tri();
  TetId worst = triangulation::kNoTet;
  double wa = 1e300;
  for (TetId t : m.star(v))
    if (m.in_mesh(t)) {
      const double a = m.angle(t);
      if (a < wa) wa = a, worst = t;
    }
  if (worst == triangulation::kNoTet) return {0, 0, 0};
  Vec3 q[4];
  int iv = 0;
  for (int i = 0; i < 4; ++i) {
    q[i] = tri.point(tri.vertex(worst, i));
    if (tri.vertex(worst, i) == v) iv = i;
  }
  const Vec3 p = q[iv];
  double g[3];
  for (int k = 0; k < 3; ++k) {
    Vec3 d{0, 0, 0};
    (k == 0 ? d.x : k == 1 ? d.y : d.z) = h;
    q[iv] = p + d;
    const double up = fast_min_dihedral(q[0], q[1], q[2], q[3]);
    q[iv] = p - d;
    const double down = fast_min_dihedral(q[0], q[1], q[2], q[3]);
    g[k] = (up - down) / (2 * h);
  }
  return {g[0], g[1], g[2]};
}

void Perturber::candidates_for(VertexId v, bool random, double before,
                               std::vector<Candidate>& out) {
  if (!m_.perturbable(v)) return;
  const double L = m_.shortest_edge(v);
  if (!(L > 0) || !std::isfinite(L)) return;
  const Vec3 p = m_.tri().point(v);
  std::optional<Vec3> n;
  if (m_.on_surface(v)) {
    n = m_.normal(v);
    if (!n) return;
  }
  auto tangent = [&](Vec3 d) { return n ? d - dot(d, *n) * *n : d; };
  // Predicted in the tangent plane (the projection moves the point by the
  // curvature times the step squared); projected when tried.
  auto consider = [&](const Vec3& q) {
    const double predicted = m_.star_min_at(v, q, before);
    if (predicted > before) out.push_back({predicted, v, q});
    return predicted;
  };
  if (!random) {
    Vec3 g = tangent(worst_angle_gradient(m_, v, 1e-3 * L));
    const double gn = norm(g);
    if (!(gn > 0)) return;
    g = g * (1 / gn);
    // Growing steps along the gradient while the prediction improves (it
    // rises, then falls once another tetrahedron of the star gets worse).
    double last = -1;
    for (double s : {0.02, 0.05, 0.1, 0.2, 0.35}) {
      const double predicted = consider(p + (s * L) * g);
      if (predicted <= last) break;
      last = predicted;
    }
    return;
  }
  for (int k = 0; k < random_directions; ++k) {
    Vec3 d = tangent(random_unit());
    const double dn = norm(d);
    if (!(dn > 1e-3)) continue;
    consider(p + ((0.05 + 0.3 * uniform()) * L / dn) * d);
  }
}

// Gradient steps first (cheap, usually enough), random steps when none of
// them works; the best few predictions of each kind are tried for real.
bool Perturber::improve(TetId t) {
  VertexId vs[4];
  double before[4];
  for (int i = 0; i < 4; ++i) {
    vs[i] = m_.tri().vertex(t, i);
    before[i] = m_.star_min(vs[i]);
  }
  for (bool random : {false, true}) {
    cands_.clear();
    for (int i = 0; i < 4; ++i) candidates_for(vs[i], random, before[i], cands_);
    std::sort(cands_.begin(), cands_.end(), [](const Candidate& a, const Candidate& b) {
      return a.predicted > b.predicted || (a.predicted == b.predicted && a.v < b.v);
    });
    int tries = 0;
    for (const Candidate& c : cands_) {
      if (++tries > max_tries) break;
      int i = 0;
      while (vs[i] != c.v) ++i;
      const auto q = placed(c.v, c.p);
      if (q && try_at(c.v, *q, before[i])) return true;
    }
  }
  for (int k = 0; k < blind_tries; ++k) {
    const int i = k % 4;
    if (!m_.perturbable(vs[i])) continue;
    const double length = kBlindShortest * std::pow(kBlindLongest / kBlindShortest, uniform());
    const auto q = step(vs[i], random_unit(), length);
    if (q && try_at(vs[i], *q, before[i])) return true;
  }
  return false;
}

std::optional<Vec3> Perturber::placed(VertexId v, const Vec3& q) const {
  if (!m_.on_surface(v)) return q;
  const auto n = m_.normal(v);
  if (!n) return std::nullopt;
  return m_.project(v, q, *n, 0.5 * m_.shortest_edge(v));
}

std::optional<Vec3> Perturber::step(VertexId v, Vec3 d, double length) const {
  const double L = m_.shortest_edge(v);
  if (!(L > 0) || !std::isfinite(L)) return std::nullopt;
  if (m_.on_surface(v)) {
    const auto n = m_.normal(v);
    if (!n) return std::nullopt;
    d = d - dot(d, *n) * *n;
    const double dn = norm(d);
    if (!(dn > 1e-3)) return std::nullopt;
    d = d * (1 / dn);
  }
  return placed(v, m_.tri().point(v) + (length * L) * d);
}

bool Perturber::try_at(VertexId v, const Vec3& q, double before) {
  // A vertex near a junction of patches drags the other patches' facets
  // along: it may not pass much volume between subdomains.
  const double cap = m_.on_one_patch(v) ? INFINITY : kJunctionExchange;
  return m_.try_move(v, q, m_.tri().weight(v), before, false, nullptr, cap);
}

bool Perturber::split(TetId t) {
  const auto& tri = m_.tri();
  const int label = m_.complex().label(t);
  if (label <= 0) return false;
  const Vec3 c = m_.complex().label_point(t);
  const VertexId a = tri.vertex(t, 0);
  const double r = std::sqrt(std::max(squared_distance(c, tri.point(a)) - tri.weight(a), 0.0));
  for (int k = 0; k < kInsertTries; ++k) {
    const Vec3 q = k == 0 ? c : c + (kInsertSpread * r * std::cbrt(uniform())) * random_unit();
    if (m_.try_insert(q, label, t)) return true;
  }
  return false;
}

}  // namespace

OptimizerReport perturb(Mover& m, const PerturberOptions& o, uint64_t seed,
                        const ProgressCallback& progress) {
  RunClock clock(o.time_limit);
  OptimizerReport rep;
  rep.name = "perturb";
  rep.min_dihedral_before = m.mesh_min();
  Perturber P(m, seed);
  const bool automatic = o.sliver_bound == 0;
  double bound = automatic ? std::floor(rep.min_dihedral_before) + kAutoStep : o.sliver_bound;
  const auto& tri = m.tri();
  // A tetrahedron that could not be improved is tried again only once one of
  // its vertices has seen a change (a kept move around it), or in a pass
  // that tries harder: per slot the version, the move count and the effort
  // at the failure, per vertex the move count of its last change. Without
  // the effort, slivers that failed in the first passes and whose
  // neighbours then stayed were never given the harder passes' tries (on
  // torus + sphere at s = 0.17 that left two slivers, the worst at 13.3
  // degrees, which blind tries fix).
  struct Failure {
    uint32_t version = UINT32_MAX;
    size_t at = 0;
    bool effort = false;
  };
  bool effort = false;  // this pass tries harder (from kEffortPass on)
  std::vector<Failure> failed;
  std::vector<size_t> changed(tri.vertex_capacity(), 0);
  size_t kept_total = 0;
  auto may_retry = [&](TetId t, uint32_t version) {
    if (failed.size() <= t || failed[t].version != version) return true;
    if (effort && !failed[t].effort) return true;
    for (int i = 0; i < 4; ++i)
      if (changed[tri.vertex(t, i)] > failed[t].at) return true;
    return false;
  };
  rep.stop = OptimizeStop::cannot_improve;
  // Passes over the tetrahedra below the bound, worst first; a pass that kept
  // moves is followed by another at the same bound (what failed may succeed
  // now that its neighbours changed), up to kMaxPasses.
  int passes_at_bound = 0, insert_rounds = 0;
  size_t kept_at_bound = 0;
  for (;;) {
    ++rep.iterations;
    // The first passes fix most slivers cheaply; what is left (a few dozen)
    // is worth more candidates: on torus+sphere at sizes 0.16-0.3 this gains
    // 0.1-3.3 degrees (mean 0.9) of minimum at the same time, in all but one.
    effort = passes_at_bound + 1 >= kEffortPass;
    P.max_tries = effort ? 8 : 3;
    P.random_directions = effort ? 16 : 8;
    P.blind_tries = effort ? kBlindTries : 0;
    ++passes_at_bound;
    SliverQueue queue(m);
    queue.offer_all(bound);
    if (queue.empty()) {
      if (!automatic || bound >= kAutoMax) {
        rep.stop = OptimizeStop::bound_reached;
        break;
      }
      bound += kAutoStep;
      passes_at_bound = 0;
      kept_at_bound = 0;
      continue;
    }
    size_t kept = 0;
    bool stopped = false;
    while (!queue.empty()) {
      if (clock.tick(progress, "perturb", tri.number_of_vertices(), rep.stop)) {
        stopped = true;
        break;
      }
      const Sliver s = queue.pop();
      if (!queue.current(s)) continue;
      if (!may_retry(s.t, s.version)) continue;
      if (P.improve(s.t)) {
        ++kept;
        ++kept_total;
        for (TetId c : m.last_created())
          for (int i = 0; i < 4; ++i)
            if (tri.vertex(c, i) < changed.size()) changed[tri.vertex(c, i)] = kept_total;
        queue.offer_created(bound);
      } else {
        if (failed.size() <= s.t) failed.resize(tri.tet_capacity());
        failed[s.t] = {s.version, kept_total, effort};
      }
    }
    rep.moves += kept;
    kept_at_bound += kept;
    if (stopped) break;
    if (kept > 0 && passes_at_bound < kMaxPasses) continue;
    // A cheap pass that kept nothing is followed by the harder ones all the
    // same: after a first exudation only a few slivers are left, and the
    // cheap tries can fail on all of them at once (the ellipsoid at facet
    // size 0.07 stopped at 13.1 degrees after two passes).
    if (!effort) {
      passes_at_bound = kEffortPass - 1;
      continue;
    }
    // Slivers are left below the bound that no move improves: a fixed bound
    // ends here; the automatic one rises while passes still improved
    // something.
    if (automatic && kept_at_bound > 0 && bound < kAutoMax) {
      bound += kAutoStep;
      passes_at_bound = 0;
      kept_at_bound = 0;
      continue;
    }
    // Then volume vertices in what is left, worst first, and the passes again.
    if (insert_rounds < kInsertRounds) {
      ++insert_rounds;
      SliverQueue left(m);
      left.offer_all(bound);
      std::vector<Sliver> slivers;
      while (!left.empty()) slivers.push_back(left.pop());
      size_t inserted = 0;
      bool out_of_time = false;
      for (const Sliver& s : slivers) {
        if ((out_of_time = clock.tick(progress, "perturb", tri.number_of_vertices(), rep.stop)))
          break;
        if (left.current(s)) inserted += P.split(s.t);
      }
      rep.inserted += inserted;
      if (out_of_time) break;
      if (inserted > 0) {
        changed.resize(tri.vertex_capacity(), kept_total);
        failed.clear();  // everything may be tried again
        passes_at_bound = 0;
        kept_at_bound = 0;
        continue;
      }
    }
    rep.stop = m.mesh_min() >= bound ? OptimizeStop::bound_reached : OptimizeStop::cannot_improve;
    break;
  }
  rep.min_dihedral_after = m.mesh_min();
  rep.seconds = clock.seconds();
  return rep;
}

}  // namespace tessa::optimize
