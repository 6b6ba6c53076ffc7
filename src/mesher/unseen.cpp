// Seeds for parts of the domain that the complex does not see: see unseen.hpp.
#include "mesher/unseen.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace tessa::mesher {

using triangulation::kFacet;
using triangulation::kGhost;

namespace {

// A fixed rotation (about the axis (1, 2, 3) by one radian): probe
// directions and seed corners off the coordinate planes, on which shapes
// (and their grid samples) often have exact symmetries.
Vec3 rotate(const Vec3& v) {
  const Vec3 k = Vec3{1, 2, 3} / std::sqrt(14.0);
  const double c = std::cos(1.0), s = std::sin(1.0);
  return c * v + s * cross(k, v) + (1 - c) * dot(k, v) * k;
}

// The 26 directions to the neighbours of a cube's centre, rotated.
std::array<Vec3, 26> probe_directions() {
  std::array<Vec3, 26> d;
  int n = 0;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        if (x || y || z)
          d[n++] = rotate(Vec3{double(x), double(y), double(z)} /
                          std::sqrt(double(x * x + y * y + z * z)));
  return d;
}

// Halvings of the probe radius, from half the distance to the nearest
// neighbour down.
constexpr int kProbeLevels = 8;

struct Seed {
  Vec3 centre;
  double radius = 0;
  int label = 0;
  double reach = 0;  // half the distance from the orphan to its nearest neighbour
};

// A seed near orphan v, or radius 0 when no point of an unseen subdomain is
// found near it.
Seed find_seed(MeshComplex& complex, triangulation::Context& ctx, VertexId v,
               std::vector<TetId>& tets, std::vector<VertexId>& adjacent) {
  const Triangulation& tri = complex.triangulation();
  const Domain& domain = complex.domain();
  const Vec3 p = tri.point(v);
  tets.clear();
  tri.incident_tets(ctx, v, tets);
  std::vector<int> seen;
  for (TetId t : tets) seen.push_back(std::max(complex.label(t), 0));
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  adjacent.clear();
  tri.adjacent_vertices(ctx, v, adjacent);
  double nearest = std::numeric_limits<double>::infinity();
  for (VertexId u : adjacent)
    if (u != kGhost) nearest = std::min(nearest, norm(tri.point(u) - p));
  if (!std::isfinite(nearest)) return {};
  // Points within nearest / 2 of v are closer to v than to any other vertex.
  const double reach = 0.5 * nearest;
  static const std::array<Vec3, 26> directions = probe_directions();
  for (int level = 0; level < kProbeLevels; ++level) {
    const double s = reach * std::ldexp(1.0, -level);
    if (s <= 2 * domain.error_bound()) break;
    for (const Vec3& u : directions) {
      const Vec3 probe = p + s * u;
      const int label = complex.subdomain(probe);
      if (std::binary_search(seen.begin(), seen.end(), label)) continue;
      // The stretch of the ray from v through the probe that has the probe's
      // label, up to the reach: its middle is the seed's centre, and the
      // ball around it of a quarter of its length stays inside it (for a
      // straight stretch) and inside the reach.
      double t_in = 0, t_out = reach;
      if (const auto c = domain.intersect(probe, p)) t_in = std::max(0.0, dot(c->point - p, u));
      if (const auto c = domain.intersect(probe, p + reach * u))
        t_out = std::min(reach, dot(c->point - p, u));
      Seed seed{p + 0.5 * (t_in + t_out) * u, 0.25 * (t_out - t_in), label, reach};
      if (!(seed.radius > 0) || complex.subdomain(seed.centre) != label) {
        // A curved stretch: the probe itself, with a ball inside its part.
        seed = {probe, 0.5 * std::min(s - t_in, t_out - s), label, reach};
      }
      if (seed.radius > 0) return seed;
    }
  }
  return {};
}

}  // namespace

std::vector<VertexId> orphan_surface_vertices(const MeshComplex& complex) {
  const Triangulation& tri = complex.triangulation();
  std::vector<char> used(tri.vertex_capacity(), 0);
  complex.for_each_facet([&](TetId t, int f, const FacetInfo&) {
    for (int i = 0; i < 3; ++i) used[tri.vertex(t, kFacet[f][i])] = 1;
  });
  std::vector<VertexId> orphans;
  for (VertexId v = 0; v < tri.vertex_capacity(); ++v)
    if (v != kGhost && tri.is_active(v) && complex.vertex_dimension(v) == 2 && !used[v])
      orphans.push_back(v);
  return orphans;
}

size_t seed_unseen_parts(MeshComplex& complex, triangulation::Context& ctx,
                         std::span<const VertexId> orphans, bool allow_surface,
                         std::vector<char>& surface_tried, ComplexDelta& delta) {
  const Triangulation& tri = complex.triangulation();
  std::vector<char> waiting(tri.vertex_capacity(), 0);
  std::vector<TetId> tets;
  std::vector<VertexId> adjacent;
  // The corners of a regular tetrahedron on the unit sphere, rotated.
  const Vec3 corners[4] = {
      rotate(Vec3{1, 1, 1} / std::sqrt(3.0)), rotate(Vec3{1, -1, -1} / std::sqrt(3.0)),
      rotate(Vec3{-1, 1, -1} / std::sqrt(3.0)), rotate(Vec3{-1, -1, 1} / std::sqrt(3.0))};
  size_t seeds = 0;
  for (VertexId v : orphans) {
    if (waiting[v] || !tri.is_active(v)) continue;
    const Seed seed = find_seed(complex, ctx, v, tets, adjacent);
    if (!(seed.radius > 0)) continue;
    for (VertexId u : adjacent)
      if (u != kGhost && u < waiting.size()) waiting[u] = 1;
    TetId hint = tri.incident_tet(v);
    if (surface_tried.size() <= v) surface_tried.resize(tri.vertex_capacity(), 0);
    if (allow_surface && !surface_tried[v]) {
      surface_tried[v] = 1;
      // Where the rays leave the seed's subdomain: segments of 2, 4, ... 32
      // times the distance from v to its nearest neighbour (4 reaches), the
      // first that ends outside (the part is about that small, or
      // refinement would have seen it).
      const double first = 4 * seed.reach;
      bool placed = false;
      for (const Vec3& corner : corners) {
        std::optional<SurfacePoint> exit;
        for (double r = first; r <= 16 * first && !exit; r *= 2)
          exit = complex.domain().intersect(seed.centre, seed.centre + r * corner);
        if (!exit) continue;
        const auto r = complex.insert(ctx, exit->point, 0.0, 2, exit->patch, hint, &delta);
        if (r.status == triangulation::InsertStatus::inserted) {
          hint = tri.incident_tet(r.vertex);
          placed = true;
        }
      }
      if (placed) {
        ++seeds;
        continue;
      }
    }
    for (const Vec3& corner : corners) {
      const Vec3 x = seed.centre + seed.radius * corner;
      const auto r =
          complex.insert(ctx, x, 0.0, 3, std::max(complex.subdomain(x), 0), hint, &delta);
      if (r.status == triangulation::InsertStatus::inserted) hint = tri.incident_tet(r.vertex);
    }
    ++seeds;
  }
  // What the later insertions destroyed of what the earlier ones brought
  // leaves the list (a slot reused since holds a new element, which stays).
  std::erase_if(delta.cells, [&](TetId t) { return !tri.is_tet(t); });
  std::erase_if(delta.facets, [&](FacetSlot slot) {
    return !tri.is_tet(slot.tet()) || !complex.in_complex(slot.tet(), slot.facet());
  });
  return seeds;
}

}  // namespace tessa::mesher
