// The queue of slivers the perturber and the exuder work through, worst
// first (optimize layer).
#pragma once

#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

#include "optimize/mover.hpp"

namespace tessa::optimize {

struct Sliver {
  double angle;  // smallest dihedral angle, degrees
  TetId t;
  uint32_t version;  // the slot's version when queued: a stale entry is skipped
  bool operator>(const Sliver& o) const { return angle > o.angle || (angle == o.angle && t > o.t); }
};

class SliverQueue {
 public:
  explicit SliverQueue(const Mover& m) : m_(m) {}

  bool empty() const { return q_.empty(); }
  Sliver pop() {
    const Sliver s = q_.top();
    q_.pop();
    return s;
  }
  // Whether the entry still names the tetrahedron it was queued for.
  bool current(const Sliver& s) const {
    return m_.tri().is_tet(s.t) && m_.complex().version(s.t) == s.version;
  }
  // Queues t when it is a mesh tetrahedron with an angle below `bound`.
  void offer(TetId t, double bound) {
    if (m_.tri().is_infinite(t) || !m_.in_mesh(t)) return;
    const double a = m_.angle(t);
    if (a < bound) q_.push({a, t, m_.complex().version(t)});
  }
  // Every mesh tetrahedron below the bound; the ones the last move created.
  void offer_all(double bound) {
    m_.tri().for_each_finite_tet([&](TetId t) { offer(t, bound); });
  }
  void offer_created(double bound) {
    for (TetId t : m_.last_created()) offer(t, bound);
  }

 private:
  const Mover& m_;
  std::priority_queue<Sliver, std::vector<Sliver>, std::greater<>> q_;
};

}  // namespace tessa::optimize
