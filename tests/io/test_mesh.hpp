// A small, valid mesh made by hand for the io tests: a 2x2x2 block of cubes
// on a 3x3x3 grid (one interior vertex), each cube split into six tetrahedra
// around its main diagonal (Kuhn; 48 in all), subdomain 1 for x below the
// middle plane and 2 above, with the 48 boundary triangles (patch 1..6 by box
// side) and the 8 interface triangles on the middle plane (patch 7). Every other
// boundary triangle is stored the other way round (reversed, sides {0, s}) so
// that writers must honour triangle_sides rather than assume [1] == 0. Its
// eight box corners have dimension 0, so the writers see corners, though the
// mesh has no curve edges; cube_block_curves_mesh below adds curves.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "tessa/mesh.hpp"

namespace tessa::test {

inline double det3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return dot(a, cross(b, c));
}

// Grid coordinates are offset and scaled so that they are not short decimals
// (a writer that rounds them is caught).
inline Mesh cube_block_mesh() {
  Mesh m;
  constexpr int nx = 3, ny = 3, nz = 3;
  auto id = [](int i, int j, int k) { return uint32_t(i + nx * (j + ny * k)); };
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        m.vertices.push_back({1.0 / 3 + 0.1 * i, -2.0 / 7 + 0.1 * j, 1e-3 / 3 + 0.1 * k});
        m.vertex_weight.push_back(0);
        // Dimension of the box feature the vertex lies on: 3 minus the number
        // of extreme grid coordinates.
        const int extreme = (i != 1) + (j != 1) + (k != 1);
        m.vertex_dimension.push_back(int8_t(3 - extreme));
        m.vertex_index.push_back(int32_t(id(i, j, k) % 5) + 1);
      }
    }
  }
  const std::array<std::array<int, 3>, 6> perms{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (int cube = 0; cube < 8; ++cube) {
    for (const auto& p : perms) {
      std::array<int, 3> g{cube % 2, cube / 2 % 2, cube / 4};
      std::array<uint32_t, 4> t{};
      t[0] = id(g[0], g[1], g[2]);
      for (int s = 0; s < 3; ++s) {
        ++g[p[s]];
        t[s + 1] = id(g[0], g[1], g[2]);
      }
      const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]],
                 &d = m.vertices[t[3]];
      if (det3(b - a, c - a, d - a) < 0) std::swap(t[2], t[3]);
      m.tetrahedra.push_back(t);
      m.tetrahedron_subdomain.push_back(cube % 2 + 1);
    }
  }
  // Faces oriented away from their tetrahedron, keyed by sorted vertices.
  struct Face {
    std::array<uint32_t, 3> v;
    int32_t subdomain;
  };
  std::map<std::array<uint32_t, 3>, std::vector<Face>> faces;
  for (size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& tet = m.tetrahedra[t];
    for (int k = 0; k < 4; ++k) {
      std::array<uint32_t, 3> f{};
      for (int j = 0, n = 0; j < 4; ++j) {
        if (j != k) f[n++] = tet[j];
      }
      const Vec3& a = m.vertices[f[0]];
      if (det3(m.vertices[f[1]] - a, m.vertices[f[2]] - a, m.vertices[tet[k]] - a) > 0) {
        std::swap(f[1], f[2]);  // now the apex is behind the face
      }
      auto key = f;
      std::sort(key.begin(), key.end());
      faces[key].push_back({f, m.tetrahedron_subdomain[t]});
    }
  }
  auto side_patch = [&](const std::array<uint32_t, 3>& f) {
    for (int axis = 0; axis < 3; ++axis) {
      const int extent[3] = {nx - 1, ny - 1, nz - 1};
      for (int end = 0; end < 2; ++end) {
        bool all = true;
        for (uint32_t v : f) {
          const int g[3] = {int(v % nx), int(v / nx % ny), int(v / (nx * ny))};
          all = all && g[axis] == end * extent[axis];
        }
        if (all) return 1 + 2 * axis + end;
      }
    }
    return 0;
  };
  int boundary = 0;
  for (const auto& [key, list] : faces) {
    if (list.size() == 1) {
      std::array<uint32_t, 3> f = list[0].v;
      std::array<int32_t, 2> sides{list[0].subdomain, 0};
      if (boundary++ % 2 == 1) {
        std::swap(f[1], f[2]);
        sides = {0, list[0].subdomain};
      }
      m.triangles.push_back(f);
      m.triangle_patch.push_back(side_patch(f));
      m.triangle_sides.push_back(sides);
    } else if (list[0].subdomain != list[1].subdomain) {
      m.triangles.push_back(list[0].v);
      m.triangle_patch.push_back(7);
      m.triangle_sides.push_back({list[0].subdomain, list[1].subdomain});
    }
  }
  m.stop_reason = StopReason::max_vertices;
  m.times.protect = 0.25;
  m.times.initialize = 0.5;
  m.times.refine = 1.5;
  m.times.optimize = 0.75;
  m.times.extract = 0.125;
  m.times.total = 3.125;
  return m;
}

// The same block with sharp features: two curves along box edges that start
// at the grid origin, curve 2 along x (ending at a second corner) and curve 5
// along y, stored interleaved and some edges reversed; corners 3 (the origin)
// and 8 (the far end of curve 2). Labels are not 1, 2, ... so that a writer
// that numbers them instead of keeping them is caught. Every other vertex is a
// surface vertex (each lies on a triangle), so that a medit round trip gives
// back every vertex array as it is.
inline Mesh cube_block_curves_mesh() {
  Mesh m = cube_block_mesh();
  std::fill(m.vertex_dimension.begin(), m.vertex_dimension.end(), int8_t(2));
  // Grid ids: i + 3 j + 9 k.
  m.edges = {{0, 1}, {0, 3}, {2, 1}, {6, 3}};
  m.edge_curve = {2, 5, 2, 5};
  for (const auto& [v, curve] : {std::pair<uint32_t, int32_t>{1, 2}, {3, 5}, {6, 5}}) {
    m.vertex_dimension[v] = 1;
    m.vertex_index[v] = curve;
  }
  for (const auto& [v, corner] : {std::pair<uint32_t, int32_t>{0, 3}, {2, 8}}) {
    m.vertex_dimension[v] = 0;
    m.vertex_index[v] = corner;
  }
  return m;
}

}  // namespace tessa::test
