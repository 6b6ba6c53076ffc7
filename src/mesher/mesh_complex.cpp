// The mesh complex: labels and facets kept up to date from each change's
// lists, the oracle cache, and the moves' relabel / refacet / restore steps.
// Extraction and validation are in mesh_complex_output.cpp.
#include "mesher/mesh_complex.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <tuple>

#include "geometry/constructions.hpp"
#include "tessa/error.hpp"

namespace tessa::mesher {

// ---------------------------------------------------------------------------
// The oracle cache

size_t OracleCache::hash(std::initializer_list<double> xs, uint64_t seed, size_t size) {
  uint64_t h = seed;
  for (double x : xs) {
    uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    h = (h ^ u) * 0x9E3779B97F4A7C15ull;
  }
  return size_t(h >> 40) & (size - 1);
}

const int* OracleCache::subdomain(const Vec3& p) const {
  const Label& c = labels_[hash({p.x, p.y, p.z}, 0, labels_.size())];
  return c.label != -2 && c.p == p ? &c.label : nullptr;
}

void OracleCache::store_subdomain(const Vec3& p, int label) {
  labels_[hash({p.x, p.y, p.z}, 0, labels_.size())] = {p, label};
}

const std::optional<SurfacePoint>* OracleCache::crossing(const Vec3& a, const Vec3& b,
                                                         bool ray) const {
  const Crossing& c = crossings_[hash({a.x, a.y, a.z, b.x, b.y, b.z}, ray, crossings_.size())];
  return c.used && c.ray == ray && c.a == a && c.b == b ? &c.result : nullptr;
}

void OracleCache::store_crossing(const Vec3& a, const Vec3& b, bool ray,
                                 const std::optional<SurfacePoint>& result) {
  crossings_[hash({a.x, a.y, a.z, b.x, b.y, b.z}, ray, crossings_.size())] = {a, b, ray, true,
                                                                              result};
}

int MoveRecord::label_before(TetId t) const {
  const auto it = std::lower_bound(saved_.begin(), saved_.end(), t,
                                   [](const Saved& s, TetId o) { return s.slot < o; });
  if (!valid_ || it == saved_.end() || it->slot != t)
    throw InternalError("mesher: no label before the move for slot " + std::to_string(t));
  return it->data.label;
}

// ---------------------------------------------------------------------------
// Vertices, cells and facets

MeshComplex::MeshComplex(const Domain& domain)
    : domain_(domain), follow_labels_(domain.crossings_follow_labels()) {}

void MeshComplex::grow_arrays() {
  const size_t nt = tri_.tet_capacity();
  if (cells_.size() < nt) cells_.resize(std::max(nt, cells_.size() + cells_.size() / 2));
  const size_t nv = tri_.vertex_capacity();
  if (vdim_.size() < nv) {
    const size_t cap = std::max(nv, vdim_.size() + vdim_.size() / 2);
    vdim_.resize(cap, 3);
    vindex_.resize(cap, 0);
  }
}

void MeshComplex::set_vertex(VertexId v, int dimension, int index) {
  grow_arrays();
  vdim_[v] = int8_t(dimension);
  vindex_[v] = index;
}

bool MeshComplex::owns(TetId t, int f) const {
  const TetId n = tri_.neighbor(t, f);
  const int lt = std::max(cells_[t].label, 0), ln = std::max(cells_[n].label, 0);
  if (lt != ln) return lt > ln;
  return tri_.vertex(t, f) < tri_.vertex(n, tri_.mirror_index(t, f));
}

void MeshComplex::set_curve_edge(VertexId a, VertexId b, int curve) {
  const uint64_t key = a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
  if (curve > 0)
    edges_[key] = curve;
  else
    edges_.erase(key);
}

int MeshComplex::curve_of_edge(VertexId a, VertexId b) const {
  const uint64_t key = a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
  const auto it = edges_.find(key);
  return it == edges_.end() ? 0 : it->second;
}

int MeshComplex::subdomain(const Vec3& p) {
  if (cache_) {
    if (const int* hit = cache_->subdomain(p)) return *hit;
    ++counts_.subdomain;
    const int label = domain_.subdomain(p);
    cache_->store_subdomain(p, label);
    return label;
  }
  ++counts_.subdomain;
  return domain_.subdomain(p);
}

std::optional<SurfacePoint> MeshComplex::crossing(const Vec3& a, const Vec3& b, bool ray) {
  if (cache_)
    if (const auto* hit = cache_->crossing(a, b, ray)) return *hit;
  ++counts_.intersect;
  auto result = ray ? domain_.intersect_ray(a, b) : domain_.intersect(a, b);
  if (cache_) cache_->store_crossing(a, b, ray, result);
  return result;
}

Vec3 MeshComplex::circumcentre(TetId t) const {
  // A point within 2^-24 of the circumradius from the centre is as good a
  // refinement point, label probe and dual endpoint as the centre itself.
  // The corners go in increasing id order, so that the result depends on the
  // tetrahedron alone, not on the order its record happens to list them in
  // (the centre does not depend on the orientation).
  VertexId v[4];
  std::copy_n(tri_.vertices(t), 4, v);
  auto order = [&](int i, int j) {  // a sorting network: five compare-exchanges
    if (v[j] < v[i]) std::swap(v[i], v[j]);
  };
  order(0, 1);
  order(2, 3);
  order(0, 2);
  order(1, 3);
  order(1, 2);
  const auto z = geometry::weighted_circumcenter(
      tri_.point(v[0]), tri_.weight(v[0]), tri_.point(v[1]), tri_.weight(v[1]), tri_.point(v[2]),
      tri_.weight(v[2]), tri_.point(v[3]), tri_.weight(v[3]), 0x1p-24);
  if (!z) throw InternalError("mesher: flat tetrahedron " + std::to_string(t));
  return *z;
}

MeshComplex::DualQuery MeshComplex::dual_query(TetId t, int f, int label_t, int label_n) const {
  DualQuery q;
  if (label_t < 0 && label_n < 0) return q;  // a facet through the ghost: two infinite sides
  if (follow_labels_ && std::max(label_t, 0) == std::max(label_n, 0)) return q;
  const TetId n = tri_.neighbor(t, f);
  q.asked = true;
  if (label_t >= 0 && label_n >= 0) {
    // Between the two label points, from the one farther from the facet's
    // plane (the lexicographically smaller one on a tie), measured with the
    // corners in increasing id order: the answer is the facet's, whichever
    // side asks. Where the segment crosses two patches (near a curve where
    // surfaces meet) the end decides which crossing the oracle reports. A
    // fixed lexicographic start made that choice follow the segment's global
    // direction, one patch on one side of the domain and the other beyond.
    // On torus + sphere (bench case, facet sizes 0.15-0.3) against the
    // history-dependent start before it (from the side that asked): the
    // lexicographic start gave +1.5% vertices over 61 sizes and +9% optimizer
    // instructions over 16 (callgrind geometric mean); the far end gives -1.4%
    // vertices and +0.4% instructions. The near end: +1.6% and +3.6%.
    const Vec3 &a = cells_[t].cc, &b = cells_[n].cc;
    VertexId k[3];
    for (int i = 0; i < 3; ++i) k[i] = tri_.vertex(t, triangulation::kFacet[f][i]);
    std::sort(k, k + 3);
    const Vec3& p0 = tri_.point(k[0]);
    const Vec3 normal = cross(tri_.point(k[1]) - p0, tri_.point(k[2]) - p0);
    const double da = std::abs(dot(a - p0, normal)), db = std::abs(dot(b - p0, normal));
    const bool swap = da != db ? da < db : std::tie(b.x, b.y, b.z) < std::tie(a.x, a.y, a.z);
    q.a = swap ? b : a;
    q.b = swap ? a : b;
    return q;
  }
  // A hull facet: the ray from the finite side's label point along the
  // facet's outward normal, computed from its corners in increasing id order
  // (and negated when that order turns the facet over).
  const TetId fin = label_t >= 0 ? t : n;
  const int ff = fin == t ? f : tri_.mirror_index(t, f);
  VertexId k[3];
  for (int i = 0; i < 3; ++i) k[i] = tri_.vertex(fin, triangulation::kFacet[ff][i]);
  // kFacet order puts the tetrahedron on the positive side: the right-hand
  // normal of (k0, k1, k2) points into it.
  bool odd = false;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2 - i; ++j)
      if (k[j] > k[j + 1]) {
        std::swap(k[j], k[j + 1]);
        odd = !odd;
      }
  const Vec3 &p0 = tri_.point(k[0]), &p1 = tri_.point(k[1]), &p2 = tri_.point(k[2]);
  const Vec3 inward = cross(p1 - p0, p2 - p0);
  q.ray = true;
  q.a = cells_[fin].cc;
  q.b = odd ? inward : -inward;
  return q;
}

int MeshComplex::label_of(TetId t) {
  return tri_.is_infinite(t) ? -1 : subdomain(circumcentre(t));
}

void MeshComplex::reslot(std::span<const TetId> created, std::span<const TetId> origins) {
  if (created.size() != origins.size())
    throw InternalError("mesher: reslot with " + std::to_string(created.size()) + " cells for " +
                        std::to_string(origins.size()) + " origins");
  grow_arrays();
  // Read everything first: a slot may be the origin of one cell and the new
  // place of another.
  std::vector<MoveRecord::Saved>& moved = reslot_scratch_;
  moved.clear();
  for (size_t i = 0; i < created.size(); ++i) {
    // Every restored cell gets a new version, as after restore(): the
    // optimizers' queues and caches see the same history either way.
    if (created[i] == origins[i]) {
      ++cells_[created[i]].version;
      continue;
    }
    MoveRecord::Saved& s = moved.emplace_back();
    s.slot = created[i];
    s.data = cells_[origins[i]];
    for (int f = 0; f < 4; ++f)
      if (s.data.rmask >> f & 1) s.facet[f] = *facets_.find(FacetSlot(origins[i], f));
  }
  for (size_t i = 0; i < created.size(); ++i) {
    if (created[i] == origins[i]) continue;
    for (int f = 0; f < 4; ++f) clear_facet(origins[i], f);
    ++cells_[origins[i]].version;
  }
  for (const MoveRecord::Saved& s : moved) {
    const uint32_t version = std::max(cells_[s.slot].version, s.data.version) + 1;
    cells_[s.slot] = s.data;
    cells_[s.slot].version = version;
    for (int f = 0; f < 4; ++f)
      if (s.data.rmask >> f & 1) facets_.set(FacetSlot(s.slot, f), s.facet[f]);
  }
}

void MeshComplex::label_cell(TetId t) {
  CellData& c = cells_[t];
  ++c.version;
  c.rmask = 0;
  if (tri_.is_infinite(t)) {
    c.label = -1;
    return;
  }
  c.cc = circumcentre(t);
  c.label = subdomain(c.cc);
}

void MeshComplex::clear_facet(TetId t, int f) {
  if (cells_[t].rmask >> f & 1) {
    facets_.erase(FacetSlot(t, f));
    cells_[t].rmask &= uint8_t(~(1u << f));
  }
}

bool MeshComplex::compute_facet(TetId t, int f) {
  const TetId n = tri_.neighbor(t, f);
  const int g = tri_.mirror_index(t, f);
  clear_facet(t, f);
  clear_facet(n, g);
  const DualQuery q = dual_query(t, f, cells_[t].label, cells_[n].label);
  if (!q.asked) return false;
  const std::optional<SurfacePoint> s = crossing(q.a, q.b, q.ray);
  if (!s) return false;
  const FacetInfo info{s->point, s->patch};
  facets_.set(FacetSlot(t, f), info);
  facets_.set(FacetSlot(n, g), info);
  cells_[t].rmask |= uint8_t(1u << f);
  cells_[n].rmask |= uint8_t(1u << g);
  return true;
}

// ---------------------------------------------------------------------------
// Updates

void MeshComplex::rebuild(ComplexDelta* delta) {
  grow_arrays();
  std::vector<TetId> all;
  tri_.for_each_tet([&](TetId t) { all.push_back(t); });
  for (TetId t : all) label_cell(t);
  facets_.clear();
  if (delta) delta->cells.insert(delta->cells.end(), all.begin(), all.end());
  // Each facet once, from its lower-id side, as after an insertion.
  for (TetId t : all)
    for (int f = 0; f < 4; ++f)
      if (t < tri_.neighbor(t, f) && compute_facet(t, f) && delta)
        delta->facets.push_back(FacetSlot(t, f));
}

void MeshComplex::update(std::span<const TetId> removed, std::span<const TetId> created,
                         ComplexDelta* delta) {
  grow_arrays();
  for (TetId t : removed) {
    const uint8_t mask = cells_[t].rmask;
    for (int f = 0; f < 4; ++f)
      if (mask >> f & 1) facets_.erase(FacetSlot(t, f));
    cells_[t].rmask = 0;
  }
  if (++stamp_ == 0) {  // wrapped: no cell may keep an old stamp that matches
    for (CellData& c : cells_) c.stamp = 0;
    stamp_ = 1;
  }
  for (TetId t : created) {
    label_cell(t);
    cells_[t].stamp = stamp_;
  }
  if (delta) delta->cells.insert(delta->cells.end(), created.begin(), created.end());
  // A facet between two created tetrahedra is computed once, from the lower
  // id; one between a created and an old tetrahedron from the created side.
  for (TetId t : created)
    for (int f = 0; f < 4; ++f) {
      const TetId n = tri_.neighbor(t, f);
      if ((t < n || cells_[n].stamp != stamp_) && compute_facet(t, f) && delta)
        delta->facets.push_back(FacetSlot(t, f));
    }
}

triangulation::InsertResult MeshComplex::insert(triangulation::Context& ctx, const Vec3& p,
                                                double w, int dimension, int index, TetId hint,
                                                ComplexDelta* delta,
                                                const Triangulation::CavityFilter* accept,
                                                Triangulation::Hiding hiding) {
  const auto r =
      tri_.insert(ctx, p, w, hint, accept ? *accept : Triangulation::CavityFilter(), hiding);
  if (r.status != triangulation::InsertStatus::inserted) return r;
  set_vertex(r.vertex, dimension, index);
  update(ctx.removed(), ctx.created(), delta);
  return r;
}

void MeshComplex::relabel(std::span<const TetId> removed, std::span<const TetId> created,
                          MoveRecord& record) {
  grow_arrays();
  // Every removed slot first drops its facets (from its own side: the outer
  // side is rewritten by refacet from the created side), so that a reused
  // slot starts clean; what it had is kept for restore.
  record.saved_.clear();
  for (TetId t : removed) {
    MoveRecord::Saved& s = record.saved_.emplace_back();
    s.slot = t;
    s.data = cells_[t];
    for (int f = 0; f < 4; ++f)
      if (cells_[t].rmask >> f & 1) {
        s.facet[f] = *facets_.find(FacetSlot(t, f));
        facets_.erase(FacetSlot(t, f));
      }
    cells_[t].rmask = 0;
  }
  std::sort(record.saved_.begin(), record.saved_.end(),
            [](const MoveRecord::Saved& a, const MoveRecord::Saved& b) { return a.slot < b.slot; });
  record.valid_ = true;
  record.created_.assign(created.begin(), created.end());
  std::sort(record.created_.begin(), record.created_.end());
  for (TetId t : record.created_) label_cell(t);
}

void MeshComplex::refacet(MoveRecord& record) {
  record.valid_ = false;
  const std::vector<TetId>& created = record.created_;
  for (TetId t : created)
    for (int f = 0; f < 4; ++f) {
      const TetId n = tri_.neighbor(t, f);
      if (t < n || !std::binary_search(created.begin(), created.end(), n)) compute_facet(t, f);
    }
}

void MeshComplex::restore(std::span<const TetId> removed, std::span<const TetId> created,
                          std::span<const TetId> origins, MoveRecord& record) {
  if (!record.valid_) throw InternalError("mesher: restore without a relabelled move to restore");
  record.valid_ = false;
  grow_arrays();
  // The move's tetrahedra are gone (they had no facets yet); the old ones
  // come back in the slots the undo gave them.
  for (TetId t : removed) cells_[t].rmask = 0;
  for (size_t i = 0; i < created.size(); ++i) {
    const TetId t = created[i];
    const auto it =
        std::lower_bound(record.saved_.begin(), record.saved_.end(), origins[i],
                         [](const MoveRecord::Saved& s, TetId o) { return s.slot < o; });
    if (it == record.saved_.end() || it->slot != origins[i])
      throw InternalError("mesher: restore found no record of slot " + std::to_string(origins[i]));
    const uint32_t version = std::max(cells_[t].version, it->data.version) + 1;
    cells_[t] = it->data;
    cells_[t].version = version;
    for (int f = 0; f < 4; ++f)
      if (it->data.rmask >> f & 1) facets_.set(FacetSlot(t, f), it->facet[f]);
  }
}

}  // namespace tessa::mesher
