// Delaunay refinement of the restricted complex: queues, criteria, insertion
// and the incremental update of the complex from each cavity.
#include "mesher/refiner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "geometry/constructions.hpp"
#include "geometry/predicates.hpp"
#include "tessa/error.hpp"

namespace tessa::mesher {

using triangulation::kFacet;
using triangulation::kNoTet;
using triangulation::kNoVertex;

namespace {

constexpr double kPi = 3.14159265358979323846;

// True when triangle (a, b, c) has an angle below `bound` degrees (< 90),
// without trigonometry: the angle at a vertex with edges u, v is below the
// bound when u.v > 0 and |u x v|^2 < sin^2(bound) |u|^2 |v|^2.
bool has_angle_below(const Vec3& a, const Vec3& b, const Vec3& c, double sin2_bound) {
  const Vec3 p[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    if (dot(u, v) > 0 && squared_norm(cross(u, v)) < sin2_bound * squared_norm(u) * squared_norm(v))
      return true;
  }
  return false;
}

}  // namespace

void Refiner::BucketQueue::push(const Entry& e) {
  ++size_;
  if (e.forced) {  // encroached and topology fixes go first
    forced_.push_back(e);
    return;
  }
  int exponent;
  const double m = std::frexp(e.priority, &exponent);  // priority = m * 2^exponent, m in [0.5, 1)
  const int b = std::clamp((exponent + 200) * 16 + int((m - 0.5) * 32.0), 0, kBuckets - 1);
  if (size_t(b) >= buckets_.size()) buckets_.resize(size_t(b) + 1);
  buckets_[b].push_back(e);
  top_ = std::max(top_, b);
}

Refiner::Entry Refiner::BucketQueue::pop() {
  --size_;
  if (!forced_.empty()) {
    const Entry e = forced_.back();
    forced_.pop_back();
    return e;
  }
  while (buckets_[top_].empty()) --top_;
  const Entry e = buckets_[top_].back();
  buckets_[top_].pop_back();
  return e;
}

Refiner::Refiner(const Domain& domain, const MeshCriteria& criteria, const MeshOptions& options)
    : domain_(domain), criteria_(criteria), options_(options) {
  start_ = std::chrono::steady_clock::now();
  const double s = std::sin(criteria.facet.angle * kPi / 180.0);
  sin2_angle_ = s * s;
  min_facet_radius_ = domain.error_bound();
}

void Refiner::grow_arrays() {
  const size_t nt = tri_.tet_capacity();
  if (tets_.size() < nt) {
    const size_t cap = std::max(nt, tets_.size() + tets_.size() / 2);
    tets_.resize(cap);
  }
  const size_t nv = tri_.vertex_capacity();
  if (vdim_.size() < nv) {
    const size_t cap = std::max(nv, vdim_.size() + vdim_.size() / 2);
    vdim_.resize(cap, 3);
    vindex_.resize(cap, 0);
  }
}

void Refiner::initialize() {
  int n = 24;
  std::vector<SurfacePoint> pts = domain_.initial_points(n);
  if (pts.empty())
    throw DomainError(
        "the domain is empty: no boundary point was found in its bounding box (check the "
        "function's sign: it must be negative inside)");
  std::vector<Vec3> xyz;
  for (const auto& s : pts) xyz.push_back(s.point);
  const auto ids = tri_.insert_bulk(xyz, {}, options_.seed);
  if (tri_.dimension() < 3)
    throw DomainError("the domain's boundary points are all coplanar: cannot start meshing");
  grow_arrays();
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == kNoVertex) continue;
    vdim_[ids[i]] = 2;
    vindex_[ids[i]] = pts[i].patch;
  }
  update_all();
}

void Refiner::initialize_from(const Mesh& mesh) {
  if (mesh.vertices.empty()) throw InputError("refine_mesh: the mesh has no vertices");
  const auto ids = tri_.insert_bulk(mesh.vertices, mesh.vertex_weight, options_.seed);
  if (tri_.dimension() < 3) throw InputError("refine_mesh: the mesh's vertices are coplanar");
  grow_arrays();
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == kNoVertex) continue;
    vdim_[ids[i]] = i < mesh.vertex_dimension.size() ? mesh.vertex_dimension[i] : 3;
    vindex_[ids[i]] = i < mesh.vertex_index.size() ? mesh.vertex_index[i] : 0;
  }
  update_all();
}

// ---------------------------------------------------------------------------
// The complex, updated incrementally

void Refiner::update_all() {
  grow_arrays();
  std::vector<TetId> all;
  tri_.for_each_tet([&](TetId t) { all.push_back(t); });
  for (TetId t : all) {
    ++tets_[t].version;
    tets_[t].rmask = 0;
    update_tet(t);
  }
  facet_info_.clear();
  // Each facet once, from its lower-id side, as after an insertion.
  for (TetId t : all)
    for (int f = 0; f < 4; ++f)
      if (t < tri_.neighbor(t, f)) update_facet(t, f);
}

void Refiner::update_after_insertion(VertexId v) {
  grow_arrays();
  for (TetId t : tri_.last_removed_tets())
    for (int f = 0; f < 4; ++f)
      if (tets_[t].rmask >> f & 1) facet_info_.erase(4 * t + uint32_t(f));
  for (TetId t : tri_.last_removed_tets()) tets_[t].rmask = 0;
  for (TetId t : tri_.last_created_tets()) {
    ++tets_[t].version;
    tets_[t].rmask = 0;
    update_tet(t);
  }
  // Each new tetrahedron has v as a vertex: its facet opposite v is on the
  // cavity's boundary (the neighbour is old), the other three are shared with
  // new tetrahedra and computed once, from the lower id.
  for (TetId t : tri_.last_created_tets()) {
    const int fv = tri_.index_of(t, v);
    for (int f = 0; f < 4; ++f)
      if (f == fv || t < tri_.neighbor(t, f)) update_facet(t, f);
  }
}

void Refiner::relabel_after_move() {
  grow_arrays();
  // Every deleted slot first drops its facets (from its own side: the outer
  // side is rewritten by refacet_after_move from the created side), so that a
  // reused slot starts clean; what it had is kept for restore_after_undo.
  saved_.clear();
  for (TetId t : tri_.last_removed_tets()) {
    Saved& s = saved_.emplace_back();
    s.slot = t;
    s.data = tets_[t];
    for (int f = 0; f < 4; ++f)
      if (tets_[t].rmask >> f & 1) {
        s.facet[f] = *facet_info_.find(4 * t + uint32_t(f));
        facet_info_.erase(4 * t + uint32_t(f));
      }
    tets_[t].rmask = 0;
  }
  std::sort(saved_.begin(), saved_.end(),
            [](const Saved& a, const Saved& b) { return a.slot < b.slot; });
  saved_valid_ = true;
  std::vector<TetId>& created = created_sorted_;
  created.assign(tri_.last_created_tets().begin(), tri_.last_created_tets().end());
  std::sort(created.begin(), created.end());
  for (TetId t : created) {
    ++tets_[t].version;
    tets_[t].rmask = 0;
    update_tet(t);
  }
}

void Refiner::restore_after_undo() {
  if (!saved_valid_)
    throw InternalError("mesher: restore_after_undo without a relabelled move to restore");
  saved_valid_ = false;
  grow_arrays();
  // The move's tetrahedra are gone (they had no facets yet); the old ones
  // come back in the slots the undo gave them.
  for (TetId t : tri_.last_removed_tets()) tets_[t].rmask = 0;
  const auto created = tri_.last_created_tets();
  const auto origin = tri_.last_undo_origins();
  for (size_t i = 0; i < created.size(); ++i) {
    const TetId t = created[i];
    const auto it = std::lower_bound(saved_.begin(), saved_.end(), origin[i],
                                     [](const Saved& s, TetId o) { return s.slot < o; });
    if (it == saved_.end() || it->slot != origin[i])
      throw InternalError("mesher: restore_after_undo found no record of slot " +
                          std::to_string(origin[i]));
    const uint32_t version = std::max(tets_[t].version, it->data.version) + 1;
    tets_[t] = it->data;
    tets_[t].version = version;
    for (int f = 0; f < 4; ++f)
      if (it->data.rmask >> f & 1) facet_info_.set(4 * t + uint32_t(f), it->facet[f]);
  }
}

int Refiner::label_before_move(TetId t) const {
  const auto it = std::lower_bound(saved_.begin(), saved_.end(), t,
                                   [](const Saved& s, TetId o) { return s.slot < o; });
  if (!saved_valid_ || it == saved_.end() || it->slot != t)
    throw InternalError("mesher: no label before the move for slot " + std::to_string(t));
  return it->data.label;
}

void Refiner::refacet_after_move() {
  saved_valid_ = false;
  const std::vector<TetId>& created = created_sorted_;
  // A facet between two created tetrahedra once (from the lower id); one
  // between a created and an old tetrahedron from the created side.
  for (TetId t : created)
    for (int f = 0; f < 4; ++f) {
      const TetId n = tri_.neighbor(t, f);
      if (t < n || !std::binary_search(created.begin(), created.end(), n)) update_facet(t, f);
    }
}

void Refiner::update_tet(TetId t) {
  if (tri_.is_infinite(t)) {
    tets_[t].label = -1;
    return;
  }
  // A point within 2^-24 of the circumradius from the centre is as good a
  // refinement point, label probe and dual endpoint as the centre itself.
  const VertexId* v = tri_.vertices(t);
  const auto z = geometry::weighted_circumcenter(
      tri_.point(v[0]), tri_.weight(v[0]), tri_.point(v[1]), tri_.weight(v[1]), tri_.point(v[2]),
      tri_.weight(v[2]), tri_.point(v[3]), tri_.weight(v[3]), 0x1p-24);
  if (!z) throw InternalError("mesher: flat tetrahedron " + std::to_string(t));
  tets_[t].cc = *z;
  const int sub = subdomain(tets_[t].cc);
  tets_[t].label = sub;
  double priority;
  if (queueing_ && sub > 0 && cell_is_bad(t, priority))
    cell_queue_.push({priority, t, tets_[t].version, false});
}

void Refiner::clear_facet(TetId t, int f) {
  if (tets_[t].rmask >> f & 1) {
    facet_info_.erase(4 * t + uint32_t(f));
    tets_[t].rmask &= uint8_t(~(1u << f));
  }
}

int Refiner::subdomain(const Vec3& p) {
  if (queueing_) return domain_.subdomain(p);
  if (labels_.empty()) labels_.resize(8192);
  uint64_t h = 0;
  for (double x : {p.x, p.y, p.z}) {
    uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    h = (h ^ u) * 0x9E3779B97F4A7C15ull;
  }
  Label& c = labels_[(h >> 40) & (labels_.size() - 1)];
  if (c.label != -2 && c.p == p) return c.label;
  c = {p, domain_.subdomain(p)};
  return c.label;
}

std::optional<SurfacePoint> Refiner::crossing(const Vec3& a, const Vec3& b, bool ray) {
  if (queueing_) return ray ? domain_.intersect_ray(a, b) : domain_.intersect(a, b);
  if (crossings_.empty()) crossings_.resize(4096);
  uint64_t h = ray;
  for (double x : {a.x, a.y, a.z, b.x, b.y, b.z}) {
    uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    h = (h ^ u) * 0x9E3779B97F4A7C15ull;
  }
  Crossing& c = crossings_[(h >> 40) & (crossings_.size() - 1)];
  if (c.used && c.ray == ray && c.a == a && c.b == b) return c.result;
  c = {a, b, ray, true, ray ? domain_.intersect_ray(a, b) : domain_.intersect(a, b)};
  return c.result;
}

void Refiner::update_facet(TetId t, int f) {
  const TetId n = tri_.neighbor(t, f);
  const int g = tri_.mirror_index(t, f);
  clear_facet(t, f);
  clear_facet(n, g);
  const int lt = std::max(tets_[t].label, 0), ln = std::max(tets_[n].label, 0);
  if (lt == ln) return;
  // (A facet through the ghost has two infinite sides, both labelled 0.)
  std::optional<SurfacePoint> s;
  if (tets_[t].label >= 0 && tets_[n].label >= 0) {
    s = crossing(tets_[t].cc, tets_[n].cc, false);
  } else {
    const TetId fin = tets_[t].label >= 0 ? t : n;
    const int ff = fin == t ? f : g;
    const auto d = tri_.dual(fin, ff);
    s = crossing(d.source, d.target_or_direction, true);
  }
  if (!s) return;  // labels differ but the oracle saw no crossing: not restricted
  const FacetInfo info{s->point, s->patch};
  facet_info_.set(4 * t + uint32_t(f), info);
  facet_info_.set(4 * n + uint32_t(g), info);
  tets_[t].rmask |= uint8_t(1u << f);
  tets_[n].rmask |= uint8_t(1u << g);
  double priority;
  if (queueing_ && facet_is_bad(t, f, info, priority))
    facet_queue_.push({priority, 4 * t + uint32_t(f), tets_[t].version, false});
}

// ---------------------------------------------------------------------------
// Criteria

bool Refiner::facet_is_bad(TetId t, int f, const FacetInfo& info, double& priority) const {
  VertexId v[3];
  for (int i = 0; i < 3; ++i) v[i] = tri_.vertex(t, kFacet[f][i]);
  const Vec3 &a = tri_.point(v[0]), &b = tri_.point(v[1]), &c = tri_.point(v[2]);
  const double r2 = squared_distance(info.center, a);
  priority = r2;
  const double r = std::sqrt(r2);
  // Below the oracle's accuracy the surface is not known well enough to
  // refine against; this also bounds refinement that no point can satisfy
  // (the same-patch topology at a curve where patches meet, which needs the
  // feature protection of its own issue).
  if (r <= std::max(criteria_.facet.min_size, min_facet_radius_)) return false;
  // Topology first: a facet of the complex must have its vertices on the
  // surface (and on its own patch, when asked).
  for (VertexId u : v) {
    if (vdim_[u] > 2) return true;
    if (criteria_.facet.topology == FacetTopology::vertices_on_same_surface_patch &&
        vdim_[u] == 2 && vindex_[u] != info.patch)
      return true;
  }
  if (criteria_.facet.size.is_set() && r > criteria_.facet.size(info.center, 2, info.patch))
    return true;
  if (criteria_.facet.angle > 0 && has_angle_below(a, b, c, sin2_angle_)) return true;
  if (criteria_.facet.distance.is_set()) {
    const auto z = geometry::weighted_circumcenter(a, 0, b, 0, c, 0);
    if (z && squared_distance(*z, info.center) >
                 std::pow(criteria_.facet.distance(info.center, 2, info.patch), 2))
      return true;
  }
  return false;
}

bool Refiner::cell_is_bad(TetId t, double& priority) const {
  const Vec3& z = tets_[t].cc;
  const Vec3& a = tri_.point(tri_.vertex(t, 0));
  const double r2 = squared_distance(z, a) - tri_.weight(tri_.vertex(t, 0));
  priority = r2;
  if (r2 <= criteria_.cell.min_size * criteria_.cell.min_size) return false;
  if (criteria_.cell.size.is_set()) {
    const double s = criteria_.cell.size(z, 3, tets_[t].label);
    if (r2 > s * s) return true;
  }
  if (criteria_.cell.radius_edge_ratio > 0) {
    double lmin2 = INFINITY;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        lmin2 = std::min(
            lmin2, squared_distance(tri_.point(tri_.vertex(t, i)), tri_.point(tri_.vertex(t, j))));
    const double q = criteria_.cell.radius_edge_ratio;
    if (r2 > q * q * lmin2) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------
// Refinement

bool Refiner::insert_point(const Vec3& p, int dim, int index, TetId hint) {
  const auto r = tri_.insert(p, 0.0, hint);
  if (r.status != triangulation::InsertStatus::inserted) return false;
  grow_arrays();
  vdim_[r.vertex] = int8_t(dim);
  vindex_[r.vertex] = index;
  ++insertions_;
  update_after_insertion(r.vertex);
  return true;
}

// Inserts the circumcentre of t unless it encroaches a facet of the complex
// that its insertion would destroy (a facet of its conflict zone whose surface
// Delaunay ball contains it); such facets are queued first instead.
bool Refiner::refine_cell(TetId t) {
  const Vec3 z = tets_[t].cc;
  const int sub = tets_[t].label;
  auto accept = [&](std::span<const TetId> cavity) {
    bool encroached = false;
    for (TetId c : cavity) {
      if (!tets_[c].rmask) continue;
      for (int f = 0; f < 4; ++f) {
        if (!(tets_[c].rmask >> f & 1)) continue;
        const FacetInfo& info = *facet_info_.find(4 * c + uint32_t(f));
        const Vec3& a = tri_.point(tri_.vertex(c, kFacet[f][0]));
        const double r2 = squared_distance(info.center, a);
        if (squared_distance(z, info.center) < r2 && std::sqrt(r2) > criteria_.facet.min_size) {
          facet_queue_.push({r2, 4 * c + uint32_t(f), tets_[c].version, true});
          encroached = true;
        }
      }
    }
    return !encroached;
  };
  // A cell whose encroached facets cannot be refined (their refinement point
  // duplicates a vertex, or they are below facet_min_size) would be refused
  // forever: after a few refusals at the same version it is inserted anyway.
  uint32_t& refusals = tets_[t].refusals;
  if (refusals >> 8 != tets_[t].version) refusals = tets_[t].version << 8;
  const bool force = (refusals & 0xff) >= 3;
  const auto r = force ? tri_.insert(z, 0.0, t) : tri_.insert(z, 0.0, t, accept);
  if (r.status == triangulation::InsertStatus::rejected) {
    ++refusals;
    double priority;
    if (cell_is_bad(t, priority)) cell_queue_.push({priority, t, tets_[t].version, false});
    return false;
  }
  if (r.status != triangulation::InsertStatus::inserted) return false;
  grow_arrays();
  vdim_[r.vertex] = 3;
  vindex_[r.vertex] = sub;
  ++insertions_;
  update_after_insertion(r.vertex);
  return true;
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

StopReason Refiner::refine() {
  StopReason why = StopReason::done;
  for (int pass = 0;; ++pass) {
    while (true) {
      if (stop_requested(why)) return why;
      if (!facet_queue_.empty()) {
        const Entry e = facet_queue_.pop();
        const TetId t = e.slot >> 2;
        const int f = int(e.slot & 3);
        if (!tri_.is_tet(t) || tets_[t].version != e.version || !(tets_[t].rmask >> f & 1))
          continue;
        const FacetInfo info = *facet_info_.find(e.slot);
        double priority;
        if (!e.forced && !facet_is_bad(t, f, info, priority)) continue;
        insert_point(info.center, 2, info.patch, t);
        continue;
      }
      if (!cell_queue_.empty()) {
        const Entry e = cell_queue_.pop();
        const TetId t = e.slot;
        if (!tri_.is_tet(t) || tets_[t].version != e.version || tets_[t].label <= 0) continue;
        refine_cell(t);
        continue;
      }
      break;
    }
    if (options_.manifold == Manifold::non_manifold || pass >= 64) break;
    if (enforce_manifold() == 0) break;
  }
  return why;
}

// Queues the facets around non-manifold edges and vertices of the surface
// mesh (and, for Manifold::manifold, around its boundary edges); returns how
// many it queued.
size_t Refiner::enforce_manifold() {
  std::map<std::pair<VertexId, VertexId>, std::vector<uint32_t>> edges;
  std::map<VertexId, std::vector<uint32_t>> around;
  facet_info_.for_each([&](uint32_t slot, const FacetInfo&) {
    const TetId t = slot >> 2;
    const int f = int(slot & 3);
    // Each facet once, from the side with the larger label.
    if (tets_[t].label <= std::max(tets_[tri_.neighbor(t, f)].label, 0)) return;
    VertexId v[3];
    for (int i = 0; i < 3; ++i) v[i] = tri_.vertex(t, kFacet[f][i]);
    for (int i = 0; i < 3; ++i) {
      const VertexId a = std::min(v[i], v[(i + 1) % 3]), b = std::max(v[i], v[(i + 1) % 3]);
      edges[{a, b}].push_back(slot);
      around[v[i]].push_back(slot);
    }
  });
  std::vector<uint32_t> bad;
  for (const auto& [e, fs] : edges) {
    const bool boundary = fs.size() == 1;
    if (fs.size() > 2 || (boundary && options_.manifold == Manifold::manifold))
      bad.insert(bad.end(), fs.begin(), fs.end());
  }
  // A vertex is manifold when its facets form one fan: count the components
  // of the facets around it, linked through shared edges.
  for (const auto& [v, fs] : around) {
    std::vector<int> comp(fs.size());
    for (size_t i = 0; i < fs.size(); ++i) comp[i] = int(i);
    auto find = [&](int i) {
      while (comp[i] != i) i = comp[i] = comp[comp[i]];
      return i;
    };
    auto verts = [&](uint32_t slot, VertexId out[3]) {
      for (int i = 0; i < 3; ++i) out[i] = tri_.vertex(slot >> 2, kFacet[slot & 3][i]);
    };
    for (size_t i = 0; i < fs.size(); ++i)
      for (size_t j = i + 1; j < fs.size(); ++j) {
        VertexId a[3], b[3];
        verts(fs[i], a);
        verts(fs[j], b);
        int shared = 0;
        for (VertexId x : a)
          for (VertexId y : b) shared += x == y;
        if (shared >= 2) comp[find(int(i))] = find(int(j));
      }
    int components = 0;
    for (size_t i = 0; i < fs.size(); ++i) components += find(int(i)) == int(i);
    if (components > 1) bad.insert(bad.end(), fs.begin(), fs.end());
  }
  std::sort(bad.begin(), bad.end());
  bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
  for (uint32_t slot : bad) {
    const FacetInfo& info = *facet_info_.find(slot);
    const TetId t = slot >> 2;
    const double r2 =
        squared_distance(info.center, tri_.point(tri_.vertex(t, kFacet[slot & 3][0])));
    if (std::sqrt(r2) <= criteria_.facet.min_size) continue;
    facet_queue_.push({r2, slot, tets_[t].version, true});
  }
  return facet_queue_.size();
}

// ---------------------------------------------------------------------------
// Output

Mesh Refiner::extract() const {
  Mesh m;
  std::vector<uint32_t> index(tri_.vertex_capacity(), UINT32_MAX);
  auto use = [&](VertexId v) {
    if (index[v] == UINT32_MAX) {
      index[v] = uint32_t(m.vertices.size());
      m.vertices.push_back(tri_.point(v));
      m.vertex_weight.push_back(tri_.weight(v));
      m.vertex_dimension.push_back(vdim_[v]);
      m.vertex_index.push_back(vindex_[v]);
    }
    return index[v];
  };
  tri_.for_each_finite_tet([&](TetId t) {
    if (tets_[t].label <= 0) return;
    std::array<uint32_t, 4> q;
    for (int i = 0; i < 4; ++i) q[i] = use(tri_.vertex(t, i));
    m.tetrahedra.push_back(q);
    m.tetrahedron_subdomain.push_back(tets_[t].label);
  });
  facet_info_.for_each([&](uint32_t slot, const FacetInfo& info) {
    const TetId t = slot >> 2;
    const int f = int(slot & 3);
    const int lt = std::max(tets_[t].label, 0), ln = std::max(tets_[tri_.neighbor(t, f)].label, 0);
    // Each facet once, seen from the side with the larger label; the
    // right-hand normal then points away from t (towards the other side).
    if (lt <= ln) return;
    const VertexId a = tri_.vertex(t, kFacet[f][0]), b = tri_.vertex(t, kFacet[f][1]),
                   c = tri_.vertex(t, kFacet[f][2]);
    m.triangles.push_back({use(a), use(c), use(b)});
    m.triangle_patch.push_back(info.patch);
    m.triangle_sides.push_back({lt, ln});
  });
  // Table order depends on the slots' history: sort the triangles.
  std::vector<size_t> order(m.triangles.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    auto kx = m.triangles[x], ky = m.triangles[y];
    return kx < ky;
  });
  Mesh sorted = m;
  for (size_t i = 0; i < order.size(); ++i) {
    sorted.triangles[i] = m.triangles[order[i]];
    sorted.triangle_patch[i] = m.triangle_patch[order[i]];
    sorted.triangle_sides[i] = m.triangle_sides[order[i]];
  }
  return sorted;
}

}  // namespace tessa::mesher
