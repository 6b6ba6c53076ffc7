// Moves on the mesh complex with update and undo (see mover.hpp).
#include "optimize/mover.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "geometry/constructions.hpp"
#include "mesher/unseen.hpp"
#include "tessa/error.hpp"

namespace tessa::optimize {

using triangulation::kFacet;
using triangulation::kGhost;
using triangulation::kNoVertex;

// arccos in degrees to about 1e-6 degrees, with one square root: the
// polynomial approximation of Abramowitz & Stegun 4.4.46 (|error| <= 2e-8
// radians on [0, 1]), mirrored for negative arguments. A third of the cost of
// std::acos, which dominated the optimizers' angle computations.
double fast_acos_degrees(double x) {
  const double a = std::fabs(x);
  double p = -0.0012624911;
  p = p * a + 0.0066700901;
  p = p * a - 0.0170881256;
  p = p * a + 0.0308918810;
  p = p * a - 0.0501743046;
  p = p * a + 0.0889789874;
  p = p * a - 0.2145988016;
  p = p * a + 1.5707963050;
  const double r = std::sqrt(1 - a) * p;
  return (x >= 0 ? r : std::numbers::pi - r) * (180.0 / std::numbers::pi);
}

double fast_min_dihedral(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Outward area normals of the faces opposite a, b, c, d; the dihedral angle
  // at the edge two faces share is pi minus the angle of their normals.
  const Vec3 ab = b - a, ac = c - a, ad = d - a, bc = c - b, bd = d - b;
  Vec3 n[4] = {cross(bd, bc), cross(ac, ad), cross(ad, ab), cross(ab, ac)};
  double len[4];
  for (int i = 0; i < 4; ++i) {
    len[i] = norm(n[i]);
    if (!(len[i] > 0)) return 0;
  }
  double best = -1;  // largest cosine of an interior angle = smallest angle
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) best = std::max(best, -dot(n[i], n[j]) / (len[i] * len[j]));
  return fast_acos_degrees(std::clamp(best, -1.0, 1.0));
}

Mover::Mover(mesher::MeshComplex& complex)
    : c_(complex), tri_(complex.mutable_triangulation()), domain_(complex.domain()) {
  c_.set_oracle_cache(std::make_unique<mesher::OracleCache>());
  const std::vector<VertexId> facetless = mesher::orphan_surface_vertices(c_);
  facetless_.assign(tri_.vertex_capacity(), 0);
  for (VertexId v : facetless) facetless_[v] = 1;
  facetless_count_ = facetless.size();
}

Mover::~Mover() {
  c_.set_oracle_cache(nullptr);
}

double Mover::compute_angle(TetId t, uint32_t version) const {
  const VertexId* q = tri_.vertices(t);
  const double a =
      fast_min_dihedral(tri_.point(q[0]), tri_.point(q[1]), tri_.point(q[2]), tri_.point(q[3]));
  if (cache_version_.size() <= t) {
    const size_t n = std::max(tri_.tet_capacity(), size_t(t) + 1);
    cache_version_.resize(n, 0);
    cache_angle_.resize(n, 0);
  }
  cache_version_[t] = version;
  cache_angle_[t] = a;
  return a;
}

Mover::CachedStar& Mover::cached_star(VertexId v) const {
  for (CachedStar& c : stars_)
    if (c.v == v) return c;
  // The perturber asks about the four corners of a sliver in turn: room for
  // four, the oldest replaced.
  CachedStar& c = stars_[next_star_];
  next_star_ = (next_star_ + 1) % stars_.size();
  c.v = v;
  c.tets.clear();
  tri_.incident_tets(ctx_, v, c.tets);
  c.geometry_valid = false;
  return c;
}

void Mover::forget_stars() {
  for (CachedStar& c : stars_) c.v = kNoVertex;
}

double Mover::star_min(VertexId v) const {
  double m = 180;
  for (TetId t : star(v))
    if (in_mesh(t)) m = std::min(m, angle(t));
  return m;
}

// The mesh tetrahedra of v's star with v first (an even permutation keeps
// the orientation), their fixed face (opposite v) normal and its inverse
// length: star_min_at computes only the three faces through v.
const std::vector<Mover::StarTet>& Mover::star_geometry(VertexId v) const {
  CachedStar& cs = cached_star(v);
  if (cs.geometry_valid) return cs.geometry;
  static constexpr int kEven[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};
  std::vector<StarTet>& geometry = cs.geometry;
  geometry.clear();
  for (TetId t : cs.tets) {
    if (!in_mesh(t)) continue;
    const int iv = tri_.index_of(t, v);
    StarTet g;
    g.t = t;
    for (int j = 0; j < 4; ++j) g.ids[j] = tri_.vertex(t, kEven[iv][j]);
    g.a = tri_.point(g.ids[1]);
    g.b = tri_.point(g.ids[2]);
    g.c = tri_.point(g.ids[3]);
    g.n0 = cross(g.c - g.a, g.b - g.a);  // as fast_min_dihedral's n[0]
    const double len = norm(g.n0);
    g.inv0 = len > 0 ? 1.0 / len : 0.0;
    g.boundary = boundary_only(t);
    geometry.push_back(g);
  }
  cs.geometry_valid = true;
  return geometry;
}

double Mover::star_min_at(VertexId v, const Vec3& p, double beat) const {
  // In cosines of the smallest angle (larger = worse), converted once.
  double worst = -1;  // cos 180
  const double beat_cos = beat >= 0 ? std::cos(beat * (std::numbers::pi / 180.0)) : 2.0;
  for (const StarTet& g : star_geometry(v)) {
    // fast_min_dihedral's normals with v = q0: n[0] fixed, the others
    // through v.
    const Vec3 ab = g.a - p, ac = g.b - p, ad = g.c - p;
    const Vec3 n1 = cross(ac, ad), n2 = cross(ad, ab), n3 = cross(ab, ac);
    // An inverted tetrahedron is worse than any: the prediction says no.
    if (dot(ab, n1) <= 0 || !(g.inv0 > 0)) return 0;
    const double l1 = norm(n1), l2 = norm(n2), l3 = norm(n3);
    if (!(l1 > 0) || !(l2 > 0) || !(l3 > 0)) return 0;
    const double i1 = 1 / l1, i2 = 1 / l2, i3 = 1 / l3;
    double c = -dot(g.n0, n1) * (g.inv0 * i1);
    c = std::max(c, -dot(g.n0, n2) * (g.inv0 * i2));
    c = std::max(c, -dot(g.n0, n3) * (g.inv0 * i3));
    c = std::max(c, -dot(n1, n2) * (i1 * i2));
    c = std::max(c, -dot(n1, n3) * (i1 * i3));
    c = std::max(c, -dot(n2, n3) * (i2 * i3));
    if (c <= worst) continue;
    // A bad tetrahedron whose corners are all on the boundary may leave the
    // mesh with the move (its circumcentre crosses the surface): ask the
    // oracle where its new centre is.
    if (g.boundary) {
      const auto z = geometry::weighted_circumcenter(
          p, tri_.weight(g.ids[0]), g.a, tri_.weight(g.ids[1]), g.b, tri_.weight(g.ids[2]), g.c,
          tri_.weight(g.ids[3]), 0x1p-24);
      if (z && domain_.subdomain(*z) <= 0) continue;
    }
    worst = c;
    if (worst >= beat_cos) return fast_acos_degrees(std::clamp(worst, -1.0, 1.0));
  }
  return worst < -0.5 ? 180.0 : fast_acos_degrees(std::clamp(worst, -1.0, 1.0));
}

bool Mover::boundary_only(TetId t) const {
  for (int i = 0; i < 4; ++i)
    if (c_.vertex_dimension(tri_.vertex(t, i)) > 2) return false;
  return true;
}

double Mover::shortest_edge(VertexId v) const {
  double best = INFINITY;
  for (TetId t : star(v))
    for (int i = 0; i < 4; ++i) {
      const VertexId u = tri_.vertex(t, i);
      if (u != v && u != kGhost)
        best = std::min(best, squared_distance(tri_.point(u), tri_.point(v)));
    }
  return std::sqrt(best);
}

double Mover::mesh_min() const {
  double m = 180;
  tri_.for_each_finite_tet([&](TetId t) {
    if (in_mesh(t)) m = std::min(m, angle(t));
  });
  return m;
}

bool Mover::on_one_patch(VertexId v) const {
  const int patch = c_.vertex_index(v);
  for (TetId t : star(v)) {
    const uint8_t mask = c_.complex_mask(t);
    if (!mask) continue;
    for (int f = 0; f < 4; ++f)
      if ((mask >> f & 1) && tri_.vertex(t, f) != v && c_.facet(t, f).patch != patch) return false;
  }
  return true;
}

std::optional<Vec3> Mover::normal(VertexId v) const {
  const int patch = c_.vertex_index(v);
  Vec3 sum{0, 0, 0};
  bool any = false;
  for (int pass = 0; pass < 2 && !any; ++pass) {
    for (TetId t : star(v)) {
      if (!c_.complex_mask(t)) continue;
      for (int f = 0; f < 4; ++f) {
        if (!c_.in_complex(t, f) || tri_.vertex(t, f) == v) continue;  // facet must contain v
        if (pass == 0 && c_.facet(t, f).patch != patch) continue;
        if (!c_.owns(t, f)) continue;  // each facet once, from its owner
        // kFacet order puts vertex f on the positive side: the right-hand
        // normal of (k0, k1, k2) points into t; we want it pointing out of t.
        const Vec3& a = tri_.point(tri_.vertex(t, kFacet[f][0]));
        const Vec3& b = tri_.point(tri_.vertex(t, kFacet[f][1]));
        const Vec3& c = tri_.point(tri_.vertex(t, kFacet[f][2]));
        sum = sum - cross(b - a, c - a);
        any = true;
      }
    }
  }
  const double len = norm(sum);
  if (!any || !(len > 0)) return std::nullopt;
  return sum * (1.0 / len);
}

std::optional<Vec3> Mover::project(VertexId v, const Vec3& p, const Vec3& n, double reach) const {
  return domain_.project(p, c_.vertex_index(v), n, reach);
}

bool Mover::apply(VertexId v, const Vec3& p, double w) {
  // With weights a move may hide a vertex (the moved one, or one it comes
  // close to): such a move is refused, the triangulation unchanged.
  const auto status = tri_.move(ctx_, v, p, w, triangulation::Triangulation::Hiding::refuse);
  if (status == triangulation::InsertStatus::rejected) return false;
  forget_stars();
  if (status != triangulation::InsertStatus::inserted)
    throw InternalError("optimizer: vertex " + std::to_string(v) +
                        " left the triangulation when moved (hidden or duplicate)");
  return true;
}

bool Mover::fails_before_labels(double must_beat, bool allow_equal) {
  for (TetId t : ctx_.created()) {
    if (tri_.is_infinite(t)) continue;
    const VertexId* q = tri_.vertices(t);
    // The value angle(t) gives once t is labelled (same corners, same order).
    const double a =
        fast_min_dihedral(tri_.point(q[0]), tri_.point(q[1]), tri_.point(q[2]), tri_.point(q[3]));
    if (allow_equal ? a >= must_beat : a > must_beat) continue;
    if (c_.label_of(t) > 0) return true;
  }
  return false;
}

double Mover::created_min() const {
  double m = 180;
  for (TetId t : ctx_.created())
    if (!tri_.is_infinite(t) && in_mesh(t)) m = std::min(m, angle(t));
  return m;
}

// The complex stays a surface mesh of the domain's surfaces: its facets only
// join surface vertices, and no surface vertex around the change lost all its
// facets. A vertex that had none when the Mover was made is not asked to
// have one: refinement leaves such vertices on components smaller than its
// sample (a ball of radius 0.12 at facet size 0.1 among 300 has one or two
// boundary points and no facet), and asking it refused every move near one
// (the 300 balls ended at 0.16 degrees, 17.1 without it).
bool Mover::region_sound(VertexId v) const {
  const auto created = ctx_.created();
  scratch_.clear();
  for (TetId t : created) {
    const uint8_t mask = c_.complex_mask(t);
    for (int i = 0; i < 4; ++i) {
      const VertexId u = tri_.vertex(t, i);
      if (u == kGhost) continue;
      if (mask & ~(1u << i) & 0xf)  // a facet of the complex through u
        if (c_.vertex_dimension(u) > 2) return false;
      if (c_.vertex_dimension(u) <= 2) scratch_.push_back(u);
    }
  }
  std::sort(scratch_.begin(), scratch_.end());
  scratch_.erase(std::unique(scratch_.begin(), scratch_.end()), scratch_.end());
  for (VertexId u : scratch_) {
    if (u < facetless_.size() && facetless_[u]) continue;
    bool has = false;
    for (TetId t : created) {
      const int i = tri_.index_of(t, u);
      if (i >= 0 && (c_.complex_mask(t) & ~(1u << i) & 0xf)) {
        has = true;
        break;
      }
    }
    if (has) continue;
    for (TetId t : star(u)) {
      const int i = tri_.index_of(t, u);
      if (c_.complex_mask(t) & ~(1u << i) & 0xf) {
        has = true;
        break;
      }
    }
    if (!has) return false;
  }
  (void)v;
  return true;
}

double Mover::exchanged_share(VertexId moved) const {
  auto& lv = label_volume_;
  lv.clear();
  auto add = [&](int label, double volume) {
    for (auto& e : lv)
      if (e.first == label) {
        e.second += volume;
        return;
      }
    lv.push_back({label, volume});
  };
  auto volume = [](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return dot(b - a, cross(c - a, d - a)) / 6.0;
  };
  const Vec3 before = tri_.point_before_move(ctx_);
  tri_.tets_before_move(ctx_, old_slots_, old_vertices_);
  double region = 0;
  for (size_t i = 0; i < old_slots_.size(); ++i) {
    const VertexId* q = &old_vertices_[4 * i];
    if (q[0] == kGhost || q[1] == kGhost || q[2] == kGhost || q[3] == kGhost) continue;
    Vec3 x[4];
    for (int j = 0; j < 4; ++j) x[j] = q[j] == moved ? before : tri_.point(q[j]);
    const double vol = volume(x[0], x[1], x[2], x[3]);
    region += vol;
    add(std::max(record_.label_before(old_slots_[i]), 0), -vol);
  }
  for (TetId t : ctx_.created()) {
    if (tri_.is_infinite(t)) continue;
    const VertexId* q = tri_.vertices(t);
    add(std::max(c_.label(t), 0),
        volume(tri_.point(q[0]), tri_.point(q[1]), tri_.point(q[2]), tri_.point(q[3])));
  }
  double moved_volume = 0;
  for (const auto& e : lv) moved_volume += std::fabs(e.second);
  return region > 0 ? 0.5 * moved_volume / region : 0.0;
}

bool Mover::try_move(VertexId v, const Vec3& p, double w, double must_beat, bool allow_equal,
                     double* created_min_out, double max_exchange) {
  ++attempts_;
  if (c_.vertex_dimension(v) == 3 && domain_.subdomain(p) != c_.vertex_index(v)) return false;
  // The angles need the labels only: a move they refuse is undone before the
  // facets are computed (most refusals), and restoring the labels costs no
  // oracle call.
  if (!apply(v, p, w)) {
    ++undone_;
    return false;
  }
  // Most refusals are decided by one bad tetrahedron of the mesh: found from
  // the geometry and the labels of the few bad ones, they are undone before
  // the complex sees the move, with the same outcome as after relabelling
  // (torus + sphere at facet size 0.2: 1307 of 2242 tries end so; this saves
  // 4.6% of the optimizers' instructions there, 2.6% over sizes 0.15-0.3,
  // same meshes byte for byte).
  if (!created_min_out && fails_before_labels(must_beat, allow_equal)) {
    ++undone_;
    tri_.undo_move(ctx_);
    forget_stars();
    c_.reslot(ctx_.created(), ctx_.undo_origins());
    return false;
  }
  c_.relabel(ctx_.removed(), ctx_.created(), record_);
  const double m = created_min();
  if (created_min_out) *created_min_out = m;
  bool good = allow_equal ? m >= must_beat : m > must_beat;
  if (good && max_exchange < INFINITY) good = exchanged_share(v) <= max_exchange;
  if (!good) {
    ++undone_;
    tri_.undo_move(ctx_);
    forget_stars();
    c_.restore(ctx_.removed(), ctx_.created(), ctx_.undo_origins(), record_);
    return false;
  }
  c_.refacet(record_);
  if (region_sound(v)) return true;
  ++undone_;
  tri_.undo_move(ctx_);
  forget_stars();
  c_.update(ctx_.removed(), ctx_.created());
  return false;
}

bool Mover::try_insert(const Vec3& p, int subdomain, TetId hint) {
  ++attempts_;
  if (domain_.subdomain(p) != subdomain) return false;
  double replaced_min = 180;
  const triangulation::Triangulation::CavityFilter accept = [&](std::span<const TetId> cavity) {
    for (TetId t : cavity)
      if (!tri_.is_infinite(t) && in_mesh(t)) replaced_min = std::min(replaced_min, angle(t));
    return true;
  };
  // A hidden vertex would not come back with the new vertex's removal.
  const auto r = c_.insert(ctx_, p, 0.0, 3, subdomain, hint, nullptr, &accept,
                           triangulation::Triangulation::Hiding::refuse);
  forget_stars();
  if (r.status != triangulation::InsertStatus::inserted) {
    ++undone_;
    return false;
  }
  if (created_min() > replaced_min && region_sound(r.vertex)) return true;
  ++undone_;
  tri_.remove(ctx_, r.vertex);
  forget_stars();
  c_.update(ctx_.removed(), ctx_.created());
  return false;
}

}  // namespace tessa::optimize
