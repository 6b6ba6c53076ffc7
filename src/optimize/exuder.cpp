// The sliver exuder (Cheng, Dey, Edelsbrunner, Facello and Teng, "Sliver
// exudation", 2000): raises the weight of a vertex of each sliver, worst
// first, so that the regular triangulation flips the sliver away.
//
// As the weight w of vertex v grows, v's star grows too: a tetrahedron o
// outside the star, across a facet of its boundary, joins when w passes
// o's critical weight |p - c_o|^2 - W_o (c_o, W_o: centre and squared radius
// of o's orthogonal sphere), i.e. when (p, w) comes in conflict with o. The
// exuder walks these events in increasing order up to the largest weight
// allowed (0.3 times the squared shortest edge at v, which keeps every
// vertex a vertex: no point can hide another), predicts the smallest angle
// of the star (a cone from v over the boundary) in every interval, and tries
// the best interval's middle weight for real (mover.hpp keeps the complex up
// to date and undoes the change when it is not an improvement).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>

#include "geometry/constructions.hpp"
#include "geometry/predicates.hpp"
#include "optimize/optimizers.hpp"
#include "optimize/run_clock.hpp"
#include "optimize/slivers.hpp"

namespace tessa::optimize {

namespace {

constexpr double kMaxWeightRatio = 0.3;  // of the squared shortest edge
constexpr double kAutoBound = 30.0;      // sliver_bound 0: tetrahedra below this are worked on

class Exuder {
 public:
  explicit Exuder(Mover& m) : m_(m), tri_(m.tri()) {}

  // Best weight for v and the predicted smallest angle of its star with it;
  // false when no weight is predicted to beat `current`.
  bool best_weight(VertexId v, double current, double& weight, double& predicted);
  bool improve(TetId t);

 private:
  struct BFacet {
    VertexId a, b, c;    // (a, b, c, v) is positively oriented
    TetId outer, inner;  // the tetrahedra across and inside (in the prestar)
    int label;           // subdomain of the star tetrahedron on this facet (predicted)
    bool alive;
    bool visible;  // (a, b, c, v) positive, or through the ghost
    double angle;  // of the cone tetrahedron (a, b, c, v): v does not move
  };
  double critical_weight(TetId o, const Vec3& p) const;
  double evaluate(const Vec3& p, double w, double beat) const;
  bool in_prestar(TetId t) const { return std::find(pre_.begin(), pre_.end(), t) != pre_.end(); }

  Mover& m_;
  const triangulation::Triangulation& tri_;
  std::vector<BFacet> facets_;
  std::vector<TetId> pre_;
  // A vertex whose pumping found nothing is not tried again until a kept
  // change touches it: per vertex the count of kept changes at its last
  // change and at its last fruitless try (the answer would be the same).
  std::vector<size_t> changed_, fruitless_;
  size_t kept_ = 0;
};

// The orthogonal sphere's centre is the one the complex keeps per
// tetrahedron (its label point).
double Exuder::critical_weight(TetId o, const Vec3& p) const {
  const Vec3& z = m_.complex().label_point(o);
  const VertexId a = tri_.vertex(o, 0);
  const double W = squared_distance(z, tri_.point(a)) - tri_.weight(a);
  return squared_distance(p, z) - W;
}

// Smallest angle of the cone from (p, w) over the boundary, stopping as soon
// as it is <= beat. A cone tetrahedron over a facet of an outside
// tetrahedron is predicted outside, unless it would be the worst: then the
// oracle is asked where its power centre lies (next to the boundary the
// centres cross the surface as weights change).
double Exuder::evaluate(const Vec3& p, double w, double beat) const {
  double m = 180;
  for (const BFacet& f : facets_) {
    if (!f.alive || f.label < 0) continue;
    const double angle = f.angle;
    if (angle >= m) continue;
    if (f.label == 0) {
      const Vec3 &a = tri_.point(f.a), &b = tri_.point(f.b), &c = tri_.point(f.c);
      const auto z = geometry::weighted_circumcenter(a, tri_.weight(f.a), b, tri_.weight(f.b), c,
                                                     tri_.weight(f.c), p, w, 0x1p-24);
      if (!z || m_.domain().subdomain(*z) <= 0) continue;
    }
    m = angle;
    if (m <= beat) return m;
  }
  return m;
}

bool Exuder::best_weight(VertexId v, double current, double& weight, double& predicted) {
  const Vec3 p = tri_.point(v);
  const double w0 = tri_.weight(v);
  const double L = m_.shortest_edge(v);
  const double w_max = kMaxWeightRatio * L * L;
  if (!(w_max > w0)) return false;
  facets_.clear();
  pre_.clear();
  using Event = std::pair<double, TetId>;
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events;
  for (TetId t : m_.star(v)) pre_.push_back(t);
  for (TetId t : pre_) {
    const int iv = tri_.index_of(t, v);
    const TetId o = tri_.neighbor(t, iv);
    const auto& k = triangulation::kFacet[iv];
    facets_.push_back({tri_.vertex(t, k[0]), tri_.vertex(t, k[1]), tri_.vertex(t, k[2]), o, t,
                       m_.complex().label(t), true, true, tri_.is_infinite(t) ? 0.0 : m_.angle(t)});
    if (!tri_.is_infinite(o)) events.push({critical_weight(o, p), o});
  }
  // Tetrahedra with nearly equal critical weights (the cospherical points of
  // a sliver) join one by one here, and the cone over the intermediate
  // boundary need not be a triangulation: only configurations whose every
  // boundary facet faces v are evaluated.
  size_t invisible = 0;
  bool found = false;
  predicted = current;
  while (!events.empty()) {
    const auto [c, o] = events.top();
    events.pop();
    if (c >= w_max) break;
    if (in_prestar(o)) continue;
    // o joins: its facets toward the prestar close, the others open.
    pre_.push_back(o);
    const int lo = m_.complex().label(o);
    for (int g = 0; g < 4; ++g) {
      const TetId n = tri_.neighbor(o, g);
      if (in_prestar(n)) {
        for (BFacet& f : facets_)
          if (f.alive && f.outer == o && f.inner == n) {
            f.alive = false;
            invisible -= !f.visible;
          }
        continue;
      }
      // The new star fills the region from v: v must lie on o's side of the
      // facet, like o's own apex (kFacet order).
      const auto& k = triangulation::kFacet[g];
      const VertexId a = tri_.vertex(o, k[0]), b = tri_.vertex(o, k[1]), cc = tri_.vertex(o, k[2]);
      const bool ghost =
          a == triangulation::kGhost || b == triangulation::kGhost || cc == triangulation::kGhost;
      const bool visible =
          ghost || geometry::orient3d(tri_.point(a), tri_.point(b), tri_.point(cc), p) > 0;
      invisible += !visible;
      const double angle =
          lo < 0 ? 0 : fast_min_dihedral(tri_.point(a), tri_.point(b), tri_.point(cc), p);
      facets_.push_back({a, b, cc, n, o, lo, true, visible, angle});
      if (!tri_.is_infinite(n)) events.push({critical_weight(n, p), n});
    }
    if (invisible) continue;
    // Entries for tetrahedra already in the prestar (a tetrahedron is queued
    // once per facet it shows) are stale: the interval ends at the next
    // live event.
    while (!events.empty() && in_prestar(events.top().second)) events.pop();
    const double low = std::max(c, w0);
    const double next = events.empty() ? w_max : std::min(events.top().first, w_max);
    if (!(next > low)) continue;  // an empty interval
    const double w = 0.5 * (low + next);
    const double value = evaluate(p, w, predicted);
    if (value > predicted) {
      predicted = value;
      weight = w;
      found = true;
    }
  }
  return found;
}

bool Exuder::improve(TetId t) {
  struct Option {
    double predicted, weight;
    VertexId v;
    double before;
  };
  std::vector<Option> opts;
  if (changed_.size() < tri_.vertex_capacity()) {
    changed_.resize(tri_.vertex_capacity(), 0);
    fruitless_.resize(tri_.vertex_capacity(), SIZE_MAX);
  }
  for (int i = 0; i < 4; ++i) {
    const VertexId v = tri_.vertex(t, i);
    if (fruitless_[v] != SIZE_MAX && fruitless_[v] >= changed_[v]) continue;
    const double before = m_.star_min(v);
    double w = 0, pred = 0;
    if (best_weight(v, before, w, pred))
      opts.push_back({pred, w, v, before});
    else
      fruitless_[v] = kept_;
  }
  std::sort(opts.begin(), opts.end(), [](const Option& a, const Option& b) {
    return a.predicted > b.predicted || (a.predicted == b.predicted && a.v < b.v);
  });
  for (const Option& o : opts) {
    if (m_.try_move(o.v, tri_.point(o.v), o.weight, o.before)) {
      ++kept_;
      for (TetId c : m_.last_created())
        for (int i = 0; i < 4; ++i)
          if (tri_.vertex(c, i) < changed_.size()) changed_[tri_.vertex(c, i)] = kept_;
      return true;
    }
    fruitless_[o.v] = kept_;
  }
  return false;
}

}  // namespace

OptimizerReport exude(Mover& m, const ExuderOptions& o, const ProgressCallback& progress) {
  RunClock clock(o.time_limit);
  OptimizerReport rep;
  rep.name = "exude";
  rep.min_dihedral_before = m.mesh_min();
  const double bound = o.sliver_bound > 0 ? o.sliver_bound : kAutoBound;
  const auto& tri = m.tri();
  Exuder E(m);
  SliverQueue queue(m);
  queue.offer_all(bound);
  rep.iterations = 1;
  rep.stop = OptimizeStop::bound_reached;
  bool stopped = false;
  bool failures = false;
  while (!queue.empty()) {
    if (clock.tick(progress, "exude", tri.number_of_vertices(), rep.stop)) {
      stopped = true;
      break;
    }
    const Sliver s = queue.pop();
    if (!queue.current(s)) continue;
    if (E.improve(s.t)) {
      ++rep.moves;
      queue.offer_created(bound);
    } else {
      failures = true;
    }
  }
  rep.min_dihedral_after = m.mesh_min();
  if (!stopped && failures) rep.stop = OptimizeStop::cannot_improve;
  if (!stopped && o.sliver_bound > 0 && rep.min_dihedral_after >= o.sliver_bound)
    rep.stop = OptimizeStop::bound_reached;
  rep.seconds = clock.seconds();
  return rep;
}

}  // namespace tessa::optimize
