// Criteria the tests share (test helper): the manual's implicit-sphere
// criteria at one size s.
#pragma once

#include "tessa/criteria.hpp"

namespace tessa::test {

// Facet angle 30, facet size s, facet distance s / 10, radius-edge ratio 2,
// cell size s.
inline MeshCriteria sphere_criteria(double s) {
  MeshCriteria c;
  c.facet.angle = 30;
  c.facet.size = s;
  c.facet.distance = s / 10;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = s;
  return c;
}

}  // namespace tessa::test
