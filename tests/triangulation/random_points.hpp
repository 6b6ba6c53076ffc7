// Random point sets for the triangulation tests: uniform in the unit cube,
// and uniform on the unit sphere (normalized Gaussians), from a seed.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "geometry/vec3.hpp"

namespace tessa::triangulation::test {

inline std::vector<geometry::Vec3> random_cube(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<geometry::Vec3> p(n);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

inline std::vector<geometry::Vec3> random_sphere(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<geometry::Vec3> p(n);
  for (auto& q : p) {
    const geometry::Vec3 v{g(rng), g(rng), g(rng)};
    q = v / norm(v);
  }
  return p;
}

}  // namespace tessa::triangulation::test
