// Delaunay refinement: the queues, the loop, and the insertion of refinement
// points into the complex.
#include "mesher/refiner.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/constructions.hpp"
#include "mesher/manifold.hpp"
#include "mesher/unseen.hpp"

namespace tessa::mesher {

using triangulation::InsertStatus;
using triangulation::kFacet;

namespace {

// Rounds of seeds for unseen parts of the domain: each seeds every orphan
// surface vertex but those next to one seeded in it, so a handful is the
// most a domain needs. Seeding stops when a round leaves as many orphans as
// the one before: the orphans are then no unseen component that a seed
// brings in, but a feature thinner than the criteria resolve (a shell
// thinner than the facet distance), where more seeds only add vertices.
constexpr int kSeedingRounds = 8;
// Surface seeds first (unseen.hpp) unless orphans are more than this share
// of the vertices: then the domain is thinner than the criteria nearly
// everywhere (a shell under its sample's spacing), and surface points on
// both walls only add vertices (the shell between radii 0.99 and 1 at the
// default sizes: 6 times as many, 243k, and 4216 pieces instead of 1463).
// Measured, not derived: the Klein bottle's shell at facet and cell size 0.2
// has between a tenth and a fifth of its vertices orphaned at the first
// seeding and needs the surface seeds to reach 15 degrees (seeds 1-3: 11.4,
// 2.5 and 7.9 degrees without), the thin shell more than a fifth.
constexpr double kSurfaceSeedShare = 0.2;

}  // namespace

Refiner::Refiner(MeshComplex& complex, const MeshCriteria& criteria, const MeshOptions& options)
    : c_(complex),
      tri_(complex.triangulation()),
      criteria_(criteria),
      options_(options),
      facet_test_(criteria.facet, complex.domain().error_bound()),
      cell_test_(criteria.cell),
      start_(std::chrono::steady_clock::now()) {
  const Bbox box = complex.domain().bbox();
  const double d = kMinSeparation * norm(box.max - box.min);
  min_separation2_ = d * d;
}

namespace {

// The criteria's verdict on facet f of t (in the complex) and on cell t (in
// the domain), from what the complex holds.
bool facet_fails(const MeshComplex& c, const FacetTest& test, TetId t, int f, const FacetInfo& info,
                 double& priority) {
  const Triangulation& tri = c.triangulation();
  Vec3 p[3];
  double w[3];
  int dim[3], index[3];
  for (int i = 0; i < 3; ++i) {
    const VertexId v = tri.vertex(t, kFacet[f][i]);
    p[i] = tri.point(v);
    w[i] = tri.weight(v);
    dim[i] = c.vertex_dimension(v);
    index[i] = c.vertex_index(v);
  }
  return test.is_bad(p, w, dim, index, info.center, info.patch, priority);
}

bool cell_fails(const MeshComplex& c, const CellTest& test, TetId t, double& priority) {
  const Triangulation& tri = c.triangulation();
  Vec3 p[4];
  for (int i = 0; i < 4; ++i) p[i] = tri.point(tri.vertex(t, i));
  return test.is_bad(p, tri.weight(tri.vertex(t, 0)), c.label_point(t), c.label(t), priority);
}

}  // namespace

BadElements count_bad_elements(const MeshComplex& complex, const MeshCriteria& criteria) {
  const FacetTest facet_test(criteria.facet, complex.domain().error_bound());
  const CellTest cell_test(criteria.cell);
  const Triangulation& tri = complex.triangulation();
  BadElements bad;
  double priority;
  tri.for_each_tet([&](TetId t) {
    if (complex.label(t) > 0 && cell_fails(complex, cell_test, t, priority)) ++bad.cells;
  });
  complex.for_each_facet([&](TetId t, int f, const FacetInfo& info) {
    if (facet_fails(complex, facet_test, t, f, info, priority)) ++bad.facets;
  });
  return bad;
}

bool Refiner::facet_is_bad(TetId t, int f, const FacetInfo& info, double& priority) const {
  return facet_fails(c_, facet_test_, t, f, info, priority);
}

bool Refiner::cell_is_bad(TetId t, double& priority) const {
  return cell_fails(c_, cell_test_, t, priority);
}

// Every bad element of the complex, in slot order: cells first, then facets
// from the side each was computed from.
void Refiner::queue_all() {
  ComplexDelta all;
  tri_.for_each_tet([&](TetId t) {
    all.cells.push_back(t);
    for (int f = 0; f < 4; ++f)
      if (c_.in_complex(t, f) && t < tri_.neighbor(t, f)) all.facets.push_back(FacetSlot(t, f));
  });
  queue(all);
}

void Refiner::queue(const ComplexDelta& delta) {
  double priority;
  for (TetId t : delta.cells)
    if (c_.label(t) > 0 && cell_is_bad(t, priority))
      cell_queue_.push({priority, t, c_.version(t), false});
  for (const FacetSlot slot : delta.facets) {
    const TetId t = slot.tet();
    if (facet_is_bad(t, slot.facet(), c_.facet(t, slot.facet()), priority))
      facet_queue_.push({priority, slot.packed, c_.version(t), false});
  }
}

void Refiner::refine_facet(TetId t, const FacetInfo& info, RefinementStats& stats) {
  delta_.clear();
  // A surface centre closer to a vertex than kMinSeparation of the domain's
  // size is no refinement: it comes from circumcentres of elements whose
  // vertices are that close already (where a sharp crease of a triangle
  // surface attracts the points), and inserting it starts a chain of points
  // an ulp apart. The nearest vertex of the new point is a vertex of its
  // cavity (it is joined to the point in the new Delaunay triangulation).
  const Triangulation::CavityFilter apart = [&](std::span<const TetId> cavity) {
    for (TetId c : cavity) {
      for (int k = 0; k < 4; ++k) {
        const VertexId v = tri_.vertex(c, k);
        if (v != triangulation::kGhost &&
            squared_distance(tri_.point(v), info.center) < min_separation2_)
          return false;
      }
    }
    return true;
  };
  const auto r = c_.insert(ctx_, info.center, 0.0, 2, info.patch, t, &delta_, &apart);
  switch (r.status) {
    case InsertStatus::inserted:
      ++insertions_;
      ++stats.facet_centres;
      stats.hidden_vertices += r.hidden_vertices;
      queue(delta_);
      break;
    case InsertStatus::duplicate:
    case InsertStatus::rejected:
      ++stats.duplicate_facet_centres;
      break;
    default:
      ++stats.hidden_points;
  }
}

// Inserts the circumcentre of t unless it encroaches a facet of the complex
// that its insertion would destroy (a facet of its conflict zone whose surface
// Delaunay ball contains it); such facets are queued first instead.
void Refiner::refine_cell(TetId t, RefinementStats& stats) {
  const Vec3 z = c_.label_point(t);
  const int sub = c_.label(t);
  const Triangulation::CavityFilter accept = [&](std::span<const TetId> cavity) {
    bool encroached = false;
    for (TetId c : cavity) {
      const uint8_t mask = c_.complex_mask(c);
      if (!mask) continue;
      for (int f = 0; f < 4; ++f) {
        if (!(mask >> f & 1)) continue;
        const FacetInfo& info = c_.facet(c, f);
        const VertexId a = tri_.vertex(c, kFacet[f][0]);
        const double r2 = geometry::power_radius2(info.center, tri_.point(a), tri_.weight(a));
        if (facet_test_.encroached_by(squared_distance(z, info.center), r2)) {
          facet_queue_.push({r2, FacetSlot(c, f).packed, c_.version(c), true});
          encroached = true;
        }
      }
    }
    return !encroached;
  };
  // A cell whose encroached facets cannot be refined (their refinement point
  // duplicates a vertex, or they are below facet_min_size) would be refused
  // forever: after a few refusals at the same version it is inserted anyway.
  if (refusals_.size() <= t) refusals_.resize(tri_.tet_capacity());
  Refusals& refusals = refusals_[t];
  if (refusals.version != c_.version(t)) refusals = {c_.version(t), 0};
  const bool force = refusals.count >= 3;
  delta_.clear();
  const auto r = c_.insert(ctx_, z, 0.0, 3, sub, t, &delta_, force ? nullptr : &accept);
  switch (r.status) {
    case InsertStatus::inserted:
      ++insertions_;
      ++stats.cell_centres;
      stats.forced_cell_centres += force;
      stats.hidden_vertices += r.hidden_vertices;
      queue(delta_);
      break;
    case InsertStatus::rejected: {
      ++refusals_[t].count;
      ++stats.encroachment_refusals;
      double priority;
      if (cell_is_bad(t, priority)) cell_queue_.push({priority, t, c_.version(t), false});
      break;
    }
    case InsertStatus::duplicate:
      ++stats.duplicate_cell_centres;
      break;
    default:
      ++stats.hidden_points;
  }
}

bool Refiner::stop_requested(StopReason& why) {
  if (options_.max_vertices && tri_.number_of_vertices() >= options_.max_vertices) {
    why = StopReason::max_vertices;
    return true;
  }
  if ((insertions_ & 255) == 0) {
    if (options_.time_limit > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >
            options_.time_limit) {
      why = StopReason::time_limit;
      return true;
    }
    if (options_.progress && !options_.progress("refine", tri_.number_of_vertices(), -1.0)) {
      why = StopReason::cancelled;
      return true;
    }
  }
  return false;
}

StopReason Refiner::refine(RefinementStats& stats) {
  queue_all();
  StopReason why = StopReason::done;
  size_t orphans_before = SIZE_MAX;
  for (int seeding = 0;; ++seeding) {
    for (int pass = 0;; ++pass) {
      while (true) {
        if (stop_requested(why)) return why;
        if (!facet_queue_.empty()) {
          const RefineEntry e = facet_queue_.pop();
          const FacetSlot slot = FacetSlot::from_packed(e.id);
          const TetId t = slot.tet();
          const int f = slot.facet();
          if (!tri_.is_tet(t) || c_.version(t) != e.version || !c_.in_complex(t, f)) continue;
          const FacetInfo info = c_.facet(t, f);
          double priority;
          if (!e.forced && !facet_is_bad(t, f, info, priority)) continue;
          refine_facet(t, info, stats);
          continue;
        }
        if (!cell_queue_.empty()) {
          const RefineEntry e = cell_queue_.pop();
          const TetId t = e.id;
          if (!tri_.is_tet(t) || c_.version(t) != e.version || c_.label(t) <= 0) continue;
          refine_cell(t, stats);
          continue;
        }
        break;
      }
      if (options_.manifold == Manifold::non_manifold || pass >= 64) break;
      // The facets around non-manifold edges and vertices (and boundary edges,
      // for a closed surface) are refined, as long as that finds any.
      size_t queued = 0;
      for (const FacetSlot slot : non_manifold_facets(c_, options_.manifold)) {
        const TetId t = slot.tet();
        const FacetInfo& info = c_.facet(t, slot.facet());
        const VertexId a = tri_.vertex(t, kFacet[slot.facet()][0]);
        const double r2 = geometry::power_radius2(info.center, tri_.point(a), tri_.weight(a));
        if (std::sqrt(r2) <= facet_test_.min_size()) continue;
        facet_queue_.push({r2, slot.packed, c_.version(t), true});
        ++queued;
      }
      if (queued == 0) break;
    }
    // Nothing left to refine: the parts of the domain that the complex does
    // not see (surface vertices of no facet show where) get seeds, and
    // refinement goes on from their facets (unseen.hpp).
    const std::vector<VertexId> orphans = orphan_surface_vertices(c_);
    stats.unseen_vertices = orphans.size();
    // A round that left as many orphans is followed by one more only when
    // some of them get volume seeds for the first time (after surface seeds).
    const bool new_kind = std::any_of(orphans.begin(), orphans.end(), [&](VertexId v) {
      return v < surface_tried_.size() && surface_tried_[v] && !volume_tried_[v];
    });
    if (orphans.empty() || seeding >= kSeedingRounds ||
        (orphans.size() >= orphans_before && !new_kind))
      break;
    orphans_before = orphans.size();
    for (VertexId v : orphans)
      if (v < surface_tried_.size() && surface_tried_[v]) volume_tried_[v] = 1;
    delta_.clear();
    const bool allow_surface =
        double(orphans.size()) <= kSurfaceSeedShare * double(tri_.number_of_vertices());
    const size_t seeds =
        seed_unseen_parts(c_, ctx_, orphans, allow_surface, surface_tried_, delta_);
    volume_tried_.resize(surface_tried_.size(), 0);
    if (seeds == 0) break;
    stats.unseen_part_seeds += seeds;
    queue(delta_);
  }
  return why;
}

}  // namespace tessa::mesher
