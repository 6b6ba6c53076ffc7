// Triangle surfaces the tests and benchmarks build (test helper): an
// icosphere, a torus, a grid-faced cube and a box as TriangleSurface,
// oriented outwards, and the volume a closed one encloses.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "tessa/surface.hpp"

namespace tessa::test {

// Icosahedron subdivided `levels` times (20 * 4^levels triangles), vertices
// pushed to the sphere of `radius` around `centre`, normals outwards.
inline TriangleSurface icosphere(int levels, double radius = 1.0, Vec3 centre = {0, 0, 0}) {
  const double f = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSurface s;
  s.points = {{-1, f, 0},  {1, f, 0},  {-1, -f, 0}, {1, -f, 0}, {0, -1, f},  {0, 1, f},
              {0, -1, -f}, {0, 1, -f}, {f, 0, -1},  {f, 0, 1},  {-f, 0, -1}, {-f, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Vec3& p : s.points) p = p / norm(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const Vec3 m = s.points[a] + s.points[b];
      s.points.push_back(m / norm(m));
      return mid[key] = static_cast<uint32_t>(s.points.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& t : s.triangles) {
      const uint32_t a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    s.triangles = std::move(next);
  }
  // Outwards: the centre (the origin here) behind every triangle.
  for (auto& t : s.triangles) {
    const Vec3 a = s.points[t[0]], b = s.points[t[1]], c = s.points[t[2]];
    if (dot(cross(b - a, c - a), a + b + c) < 0) std::swap(t[1], t[2]);
  }
  for (Vec3& p : s.points) p = centre + radius * p;
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

// The torus of radii R (centre circle, in the xy plane) and r (tube), as an
// nu x nv grid of quads cut in two (2 nu nv triangles), normals outwards.
inline TriangleSurface torus(int nu, int nv, double R = 1.0, double r = 0.4) {
  const double pi = 3.14159265358979323846;
  TriangleSurface s;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      s.points.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                          r * std::sin(v)});
    }
  }
  auto id = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      // u then v: (cos v, sin v) turns the tube's outward normal ahead.
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

// The unit cube's surface, each face an n x n grid of squares cut in two,
// outward: every candidate pair of a face is coplanar.
inline TriangleSurface grid_cube(int n) {
  TriangleSurface s;
  std::map<std::array<int, 3>, uint32_t> ids;
  auto id = [&](std::array<int, 3> g) {
    const auto [it, fresh] = ids.emplace(g, static_cast<uint32_t>(s.points.size()));
    if (fresh) s.points.push_back({g[0] / double(n), g[1] / double(n), g[2] / double(n)});
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto g = [&](int a, int b) {
            std::array<int, 3> p{};
            p[axis] = side * n;
            p[(axis + 1) % 3] = a;
            p[(axis + 2) % 3] = b;
            return id(p);
          };
          const uint32_t a = g(i, j), b = g(i + 1, j), c = g(i + 1, j + 1), d = g(i, j + 1);
          if (side == 1) {
            s.triangles.push_back({a, b, c});
            s.triangles.push_back({a, c, d});
          } else {
            s.triangles.push_back({a, c, b});
            s.triangles.push_back({a, d, c});
          }
        }
      }
    }
  }
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

// The box [lo, hi], each face two triangles, normals outwards.
inline TriangleSurface box_surface(Vec3 lo, Vec3 hi) {
  TriangleSurface s;
  for (int i = 0; i < 8; ++i)
    s.points.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  // Each face as four corners in cyclic order.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const Vec3 centre = 0.5 * (lo + hi);
  for (const auto& q : faces) {
    for (int k : {1, 2}) {
      std::array<uint32_t, 3> t{uint32_t(q[0]), uint32_t(q[k]), uint32_t(q[k + 1])};
      const Vec3 a = s.points[t[0]], b = s.points[t[1]], c = s.points[t[2]];
      if (dot(cross(b - a, c - a), a - centre) < 0) std::swap(t[1], t[2]);
      s.triangles.push_back(t);
    }
  }
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

// Volume enclosed by a closed, outward surface (divergence theorem).
inline double enclosed_volume(const TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles) {
    v += dot(s.points[t[0]], cross(s.points[t[1]], s.points[t[2]])) / 6.0;
  }
  return v;
}

}  // namespace tessa::test
