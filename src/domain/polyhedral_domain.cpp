// The polyhedral domain: merging the input surfaces by exact coordinates,
// finding which of them bound solids, the subdomain pair of every triangle,
// the patches, and the oracle's answers from one triangle tree.
#include "domain/polyhedral_domain.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <unordered_map>

#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa {

std::unique_ptr<Domain> make_polyhedral_domain(PolyhedralInput input) {
  return std::make_unique<domain::PolyhedralDomain>(std::move(input));
}

namespace domain {

namespace {

// splitmix64 (Steele, Lea & Flood 2014): small and fully specified, so that a
// seed gives the same sample everywhere.
uint64_t next_random(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double next_unit(uint64_t& state) { return double(next_random(state) >> 11) * 0x1.0p-53; }

struct PointKey {
  uint64_t x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return size_t(h);
  }
};
uint64_t bits_of(double v) {
  if (v == 0.0) v = 0.0;  // -0.0 and 0.0 are one coordinate
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * norm(cross(b - a, c - a));
}

std::string pair_text(std::pair<int, int> p) {
  return "(" + std::to_string(p.first) + ", " + std::to_string(p.second) + ")";
}

// The edges met by an odd number of triangles of each group (a group: a
// surface, or a subdomain of a complex): (group, first triangle met, edge).
struct OddEdge {
  int group;
  size_t triangle;
  uint32_t a, b;
};
std::vector<OddEdge> odd_edges(const std::vector<std::array<uint32_t, 3>>& triangles,
                               const std::vector<std::pair<size_t, int>>& members) {
  struct Entry {
    int group;
    uint32_t a, b;
    size_t triangle;
  };
  std::vector<Entry> entries;
  entries.reserve(3 * members.size());
  for (const auto& [t, group] : members) {
    const auto& f = triangles[t];
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = f[i], b = f[(i + 1) % 3];
      if (a == b) continue;
      entries.push_back({group, std::min(a, b), std::max(a, b), t});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& l, const Entry& r) {
    return std::tie(l.group, l.a, l.b, l.triangle) < std::tie(r.group, r.a, r.b, r.triangle);
  });
  std::vector<OddEdge> odd;
  for (size_t i = 0; i < entries.size();) {
    size_t j = i;
    while (j < entries.size() && entries[j].group == entries[i].group &&
           entries[j].a == entries[i].a && entries[j].b == entries[i].b)
      ++j;
    if ((j - i) % 2 == 1) odd.push_back({entries[i].group, entries[i].triangle, entries[i].a,
                                         entries[i].b});
    i = j;
  }
  return odd;
}

}  // namespace

PolyhedralDomain::PolyhedralDomain(PolyhedralInput input) : complex_(input.complex) {
  if (input.surfaces.empty() && input.bounding.empty())
    throw InputError("a polyhedral domain needs at least one surface");
  if (input.bounding.size() > 1)
    throw InputError("a polyhedral domain takes at most one bounding surface, not " +
                     std::to_string(input.bounding.size()));
  if (complex_ && !input.bounding.empty())
    throw InputError(
        "a complex gives every surface its subdomain pair: it takes no bounding surface");
  bounded_ = !input.bounding.empty();
  // Bounding surface first: its inside is subdomain 1.
  std::vector<PolyhedralSurface> all = std::move(input.bounding);
  for (auto& s : input.surfaces) all.push_back(std::move(s));
  for (size_t k = 0; k < all.size(); ++k) {
    names_.push_back(all[k].name.empty() ? "surface " + std::to_string(k + 1)
                                         : "'" + all[k].name + "'");
  }
  for (size_t k = 0; k < all.size(); ++k) {
    const auto& s = all[k];
    if (s.surface.triangles.empty()) throw InputError(names_[k] + " has no triangles");
    if (s.surface.patch.size() != s.surface.triangles.size())
      throw InputError(names_[k] + " has " + std::to_string(s.surface.patch.size()) +
                       " patch ids for " + std::to_string(s.surface.triangles.size()) +
                       " triangles");
    if (!s.triangle_sides.empty() && s.triangle_sides.size() != s.surface.triangles.size())
      throw InputError(names_[k] + " has " + std::to_string(s.triangle_sides.size()) +
                       " triangle subdomain pairs for " +
                       std::to_string(s.surface.triangles.size()) + " triangles");
    if (!complex_ && (s.sides != std::pair<int, int>{0, 0} || !s.triangle_sides.empty()))
      throw InputError(names_[k] +
                       " has subdomain pairs, which only a complex takes (PolyhedralInput::complex)");
    for (size_t t = 0; t < s.surface.triangles.size(); ++t) {
      for (uint32_t v : s.surface.triangles[t])
        if (v >= s.surface.points.size())
          throw InputError(names_[k] + ": triangle " + std::to_string(t) + " names point " +
                           std::to_string(v) + " of " + std::to_string(s.surface.points.size()));
    }
    for (size_t i = 0; i < s.surface.points.size(); ++i)
      if (!is_finite(s.surface.points[i]))
        throw InputError(names_[k] + ": point " + std::to_string(i) + " is not finite");
  }
  merge(all);
  std::vector<int> source_patch;
  source_patch.reserve(triangles_.size());
  for (const auto& s : all) source_patch.insert(source_patch.end(), s.surface.patch.begin(),
                                                s.surface.patch.end());
  tree_ = std::make_unique<geometry::TriangleTree>(points_, triangles_);
  // Connected components through shared points, within each surface.
  {
    std::vector<uint32_t> parent(points_.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const auto& f : triangles_) {
      const uint32_t r = find(f[0]);
      parent[find(f[1])] = r;
      parent[find(f[2])] = find(f[0]);
    }
    std::map<std::pair<int, uint32_t>, uint32_t> ids;
    component_.resize(triangles_.size());
    for (size_t t = 0; t < triangles_.size(); ++t) {
      const auto key = std::make_pair(surface_of_[t], find(triangles_[t][0]));
      const auto [it, fresh] = ids.emplace(key, uint32_t(ids.size()));
      component_[t] = it->second;
    }
    component_count_ = uint32_t(ids.size());
  }
  if (complex_)
    label_complex(all);
  else
    label_solids(all, bounded_);
  number_patches(source_patch);
}

void PolyhedralDomain::merge(const std::vector<PolyhedralSurface>& surfaces) {
  std::unordered_map<PointKey, uint32_t, PointKeyHash> index;
  bool first = true;
  for (size_t k = 0; k < surfaces.size(); ++k) {
    const auto& s = surfaces[k].surface;
    std::vector<uint32_t> map(s.points.size(), UINT32_MAX);
    for (const auto& f : s.triangles) {
      std::array<uint32_t, 3> g;
      for (int i = 0; i < 3; ++i) {
        uint32_t& m = map[f[i]];
        if (m == UINT32_MAX) {
          const Vec3& p = s.points[f[i]];
          const auto [it, fresh] =
              index.emplace(PointKey{bits_of(p.x), bits_of(p.y), bits_of(p.z)},
                            uint32_t(points_.size()));
          if (fresh) {
            if (points_.size() >= UINT32_MAX - 1)
              throw LimitError("a polyhedral domain holds at most 2^32 - 2 points");
            points_.push_back(p);
            if (first) {
              box_ = {p, p};
              first = false;
            }
            box_.min = {std::min(box_.min.x, p.x), std::min(box_.min.y, p.y),
                        std::min(box_.min.z, p.z)};
            box_.max = {std::max(box_.max.x, p.x), std::max(box_.max.y, p.y),
                        std::max(box_.max.z, p.z)};
          }
          m = it->second;
        }
        g[i] = m;
      }
      triangles_.push_back(g);
      surface_of_.push_back(int(k));
    }
  }
  const double diagonal = norm(box_.max - box_.min);
  if (!(diagonal > 0)) throw InputError("the surfaces' points all coincide");
  error_bound_ = 1e-9 * diagonal;
  const Vec3 margin{1e-6 * diagonal, 1e-6 * diagonal, 1e-6 * diagonal};
  clip_box_ = {box_.min - margin, box_.max + margin};
}

int PolyhedralDomain::label_of_solids(const std::vector<int>& containing) const {
  if (bounded_ && std::find(containing.begin(), containing.end(), 0) == containing.end())
    return 0;
  int best = -1;
  for (int s : containing)
    if (best < 0 || depth_[s] > depth_[best] || (depth_[s] == depth_[best] && s < best)) best = s;
  return best + 1;
}

void PolyhedralDomain::label_solids(const std::vector<PolyhedralSurface>& surfaces,
                                    bool bounded) {
  const int n = int(surfaces.size());
  if (n > kMaxPolyhedralSubdomains)
    throw InputError("a polyhedral domain takes at most " +
                     std::to_string(kMaxPolyhedralSubdomains) + " surfaces, not " +
                     std::to_string(n));
  // A surface bounds a solid when every edge of it is met by an even number
  // of its triangles: then ray parity is the same for every ray.
  std::vector<std::pair<size_t, int>> members(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) members[t] = {t, surface_of_[t]};
  const auto odd = odd_edges(triangles_, members);
  closed_.assign(n, 1);
  std::vector<size_t> odd_count(n, 0);
  std::vector<const OddEdge*> first_odd(n, nullptr);
  for (const auto& e : odd) {
    closed_[e.group] = 0;
    if (!first_odd[e.group]) first_odd[e.group] = &e;
    ++odd_count[e.group];
  }
  if (bounded && !closed_[0]) {
    const OddEdge& e = *first_odd[0];
    throw InputError(names_[0] + ", the bounding surface, is not closed: " +
                     std::to_string(odd_count[0]) +
                     " edges are met by an odd number of its triangles (first: edge " +
                     util::format_point(points_[e.a]) + " - " + util::format_point(points_[e.b]) +
                     ")");
  }
  // Nesting: a solid's depth is the number of other solids that contain its
  // first triangle's centroid.
  auto containing_at = [&](const Vec3& p, int except, std::vector<int>& out) {
    std::vector<uint32_t> crossed;
    tree_->x_crossings(p, crossed);
    std::vector<char> parity(n, 0);
    for (uint32_t t : crossed) parity[surface_of_[t]] ^= 1;
    out.clear();
    for (int s = 0; s < n; ++s)
      if (s != except && closed_[s] && parity[s]) out.push_back(s);
  };
  std::vector<size_t> first_triangle(n, SIZE_MAX);
  for (size_t t = triangles_.size(); t-- > 0;) first_triangle[surface_of_[t]] = t;
  auto centroid = [&](size_t t) {
    const auto& f = triangles_[t];
    return (1.0 / 3.0) * (points_[f[0]] + points_[f[1]] + points_[f[2]]);
  };
  depth_.assign(n, 0);
  std::vector<int> in;
  for (int s = 0; s < n; ++s) {
    if (!closed_[s]) continue;
    containing_at(centroid(first_triangle[s]), s, in);
    depth_[s] = int(in.size());
  }
  // A component's pair: the label of what contains it, with and without its
  // own surface's solid.
  std::vector<std::pair<int, int>> pair_of(component_count_, {-1, -1});
  for (size_t t = 0; t < triangles_.size(); ++t) {
    auto& pair = pair_of[component_[t]];
    if (pair.first >= 0) continue;
    const int s = surface_of_[t];
    containing_at(centroid(t), s, in);
    const int outer = label_of_solids(in);
    if (!closed_[s]) {
      pair = {outer, outer};
      continue;
    }
    in.push_back(s);
    const int inner = label_of_solids(in);
    pair = {std::min(outer, inner), std::max(outer, inner)};
  }
  sides_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) sides_[t] = pair_of[component_[t]];
  max_label_ = 0;
  for (int s = 0; s < n; ++s)
    if (closed_[s]) max_label_ = s + 1;
}

void PolyhedralDomain::label_complex(const std::vector<PolyhedralSurface>& surfaces) {
  sides_.resize(triangles_.size());
  size_t t = 0;
  max_label_ = 0;
  for (size_t k = 0; k < surfaces.size(); ++k) {
    const auto& s = surfaces[k];
    for (size_t i = 0; i < s.surface.triangles.size(); ++i, ++t) {
      const auto pair = s.triangle_sides.empty() ? s.sides : s.triangle_sides[i];
      const std::string where =
          s.triangle_sides.empty() ? names_[k] : names_[k] + " triangle " + std::to_string(i);
      if (pair.first < 0 || pair.second < 0 || pair.first > kMaxPolyhedralSubdomains ||
          pair.second > kMaxPolyhedralSubdomains)
        throw InputError(where + ": subdomain pair " + pair_text(pair) +
                         " must have labels in 0.." + std::to_string(kMaxPolyhedralSubdomains));
      if (pair.first == pair.second)
        throw InputError(where + ": subdomain pair " + pair_text(pair) +
                         " must name two different subdomains");
      sides_[t] = pair;
      max_label_ = std::max({max_label_, pair.first, pair.second});
    }
  }
  // Every subdomain's triangles must close up, or parity cannot find it.
  std::vector<std::pair<size_t, int>> members;
  members.reserve(2 * triangles_.size());
  for (size_t u = 0; u < triangles_.size(); ++u) {
    if (sides_[u].first > 0) members.push_back({u, sides_[u].first});
    if (sides_[u].second > 0) members.push_back({u, sides_[u].second});
  }
  const auto odd = odd_edges(triangles_, members);
  if (!odd.empty()) {
    const OddEdge& e = odd.front();
    size_t count = 0;
    for (const auto& o : odd) count += o.group == e.group;
    size_t local = e.triangle;
    for (size_t u = 0; u < e.triangle; ++u)
      if (surface_of_[u] != surface_of_[e.triangle]) --local;
    throw InputError("the complex's subdomain " + std::to_string(e.group) +
                     " is not closed: " + std::to_string(count) +
                     " edges are met by an odd number of the triangles that have it on a side "
                     "(first: edge " +
                     util::format_point(points_[e.a]) + " - " + util::format_point(points_[e.b]) +
                     " of " + names_[surface_of_[e.triangle]] + " triangle " +
                     std::to_string(local) + ")");
  }
}

void PolyhedralDomain::number_patches(const std::vector<int>& source_patch) {
  std::map<std::tuple<int, int, int, int>, int> ids;
  patch_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    const auto [a, b] = sides_[t];
    const auto key = std::make_tuple(surface_of_[t], source_patch[t], a, b);
    const auto [it, fresh] = ids.emplace(key, int(patch_pairs_.size()) + 1);
    if (fresh) patch_pairs_.push_back({std::min(a, b), std::max(a, b)});
    patch_[t] = it->second;
  }
}

int PolyhedralDomain::subdomain(const Vec3& p) const {
  if (!is_finite(p))
    throw DomainError("subdomain query at a non-finite point " + util::format_point(p));
  thread_local std::vector<uint32_t> crossed;
  tree_->x_crossings(p, crossed);
  if (!complex_) {
    thread_local std::vector<int> odd;
    odd.clear();
    for (uint32_t t : crossed) {
      const int s = surface_of_[t];
      if (!closed_[s]) continue;
      const auto it = std::find(odd.begin(), odd.end(), s);
      if (it == odd.end())
        odd.push_back(s);
      else
        odd.erase(it);
    }
    return label_of_solids(odd);
  }
  thread_local std::vector<int> odd;
  odd.clear();
  auto toggle = [&](int label) {
    if (label == 0) return;
    const auto it = std::find(odd.begin(), odd.end(), label);
    if (it == odd.end())
      odd.push_back(label);
    else
      odd.erase(it);
  };
  for (uint32_t t : crossed) {
    toggle(sides_[t].first);
    toggle(sides_[t].second);
  }
  if (odd.empty()) return 0;
  if (odd.size() > 1) {
    std::sort(odd.begin(), odd.end());
    throw DomainError("the complex's subdomain pairs disagree at " + util::format_point(p) +
                      ": subdomains " + std::to_string(odd[0]) + " and " +
                      std::to_string(odd[1]) + " both contain it");
  }
  return odd.front();
}

std::optional<SurfacePoint> PolyhedralDomain::intersect(const Vec3& a, const Vec3& b) const {
  if (!is_finite(a) || !is_finite(b))
    throw DomainError("segment query with a non-finite end " + util::format_point(a) + " - " +
                      util::format_point(b));
  // The part of the segment in the box (a little enlarged): a label point
  // can be far away (the circumcentre of a nearly flat tetrahedron outside a
  // planar face is at 1e18), and a hit computed along a segment that long
  // is off by its length times the rounding unit. Each clipped end is
  // computed from the segment's end nearer to it, with its parameter measured
  // from that end, so it is as accurate as the nearer end's distance allows.
  double ta0 = 0, ta1 = 1, tb0 = 0, tb1 = 1;  // from a towards b, from b towards a
  for (int i = 0; i < 3; ++i) {
    const double lo = clip_box_.min[i], hi = clip_box_.max[i];
    const double da = b[i] - a[i];
    if (da == 0) {
      if (a[i] < lo || a[i] > hi) return std::nullopt;
      continue;
    }
    double s0 = (lo - a[i]) / da, s1 = (hi - a[i]) / da;
    if (s0 > s1) std::swap(s0, s1);
    ta0 = std::max(ta0, s0);
    ta1 = std::min(ta1, s1);
    double u0 = (lo - b[i]) / -da, u1 = (hi - b[i]) / -da;
    if (u0 > u1) std::swap(u0, u1);
    tb0 = std::max(tb0, u0);
    tb1 = std::min(tb1, u1);
  }
  if (ta0 > ta1 || tb0 > tb1) return std::nullopt;
  // First box point from a = a + ta0 (b - a) = b + tb1 (a - b); last = a + ta1 (b - a)
  // = b + tb0 (a - b).
  const Vec3 p = ta0 == 0 ? a : ta0 <= 0.5 ? a + ta0 * (b - a) : b + tb1 * (a - b);
  const Vec3 q = tb0 == 0 ? b : tb0 <= 0.5 ? b + tb0 * (a - b) : a + ta1 * (b - a);
  const auto hit = tree_->first_hit(p, q);
  if (!hit) return std::nullopt;
  return SurfacePoint{hit->point, patch_[hit->triangle]};
}

std::optional<SurfacePoint> PolyhedralDomain::intersect_ray(const Vec3& origin,
                                                            const Vec3& direction) const {
  if (!is_finite(origin) || !is_finite(direction))
    throw DomainError("ray query with a non-finite origin " + util::format_point(origin) +
                      " or direction " + util::format_point(direction));
  if (direction == Vec3{}) return std::nullopt;
  const auto hit = tree_->ray_first_hit(origin, direction);
  if (!hit) return std::nullopt;
  return SurfacePoint{hit->point, patch_[hit->triangle]};
}

std::optional<Vec3> PolyhedralDomain::project(const Vec3& p, int patch, const Vec3& normal,
                                              double reach) const {
  if (!is_finite(p) || !(reach > 0)) return std::nullopt;
  const auto c = tree_->closest_point(p);
  if (c && patch_[c->triangle] == patch && c->squared_distance <= reach * reach) return c->point;
  return Domain::project(p, patch, normal, reach);
}

std::vector<SurfacePoint> PolyhedralDomain::initial_points(int n, uint64_t seed) const {
  // Triangles grouped by component, with their cumulative areas.
  std::vector<uint32_t> order(triangles_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t l, uint32_t r) { return component_[l] < component_[r]; });
  std::vector<double> prefix(order.size() + 1, 0.0);
  for (size_t i = 0; i < order.size(); ++i) {
    const auto& f = triangles_[order[i]];
    prefix[i + 1] = prefix[i] + triangle_area(points_[f[0]], points_[f[1]], points_[f[2]]);
  }
  const double total = prefix.back();
  uint64_t state = seed * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull;
  std::vector<SurfacePoint> out;
  size_t begin = 0;
  while (begin < order.size()) {
    size_t end = begin;
    while (end < order.size() && component_[order[end]] == component_[order[begin]]) ++end;
    const double area = prefix[end] - prefix[begin];
    const double share = total > 0 ? double(std::max(n, 0)) * area / total : 0.0;
    const int count = std::max(kPointsPerComponent, int(std::lround(share)));
    for (int i = 0; i < count; ++i) {
      size_t k = begin + size_t(next_random(state) % (end - begin));
      if (area > 0) {
        const double u = prefix[begin] + next_unit(state) * area;
        k = size_t(std::upper_bound(prefix.begin() + begin + 1, prefix.begin() + end + 1, u) -
                   prefix.begin()) -
            1;
        k = std::min(std::max(k, begin), end - 1);
      }
      const uint32_t t = order[k];
      const auto& f = triangles_[t];
      // Uniform on the triangle: (1 - sqrt r1, sqrt r1 (1 - r2), sqrt r1 r2).
      const double r1 = std::sqrt(next_unit(state)), r2 = next_unit(state);
      const Vec3 p = (1 - r1) * points_[f[0]] + (r1 * (1 - r2)) * points_[f[1]] +
                     (r1 * r2) * points_[f[2]];
      out.push_back({p, patch_[t]});
    }
    begin = end;
  }
  return out;
}

std::pair<int, int> PolyhedralDomain::patch_sides(int patch) const {
  if (patch < 1 || patch > int(patch_pairs_.size())) return {0, 0};
  return patch_pairs_[size_t(patch) - 1];
}

}  // namespace domain
}  // namespace tessa
