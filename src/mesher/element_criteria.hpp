// Whether one facet or one cell of the complex meets the meshing criteria
// (mesher layer): pure functions of the element's geometry and the criteria,
// used by the refiner to queue bad elements and by tests to check a finished
// mesh. Sizes are measured in power distance, so that weighted vertices
// (protecting balls) count with their weight; for unweighted ones it is the
// plain distance.
#pragma once

#include <cmath>

#include "tessa/criteria.hpp"
#include "tessa/vec3.hpp"

namespace tessa::mesher {

// The facet criteria, with what can be computed once.
class FacetTest {
 public:
  // `min_radius`: facets whose surface Delaunay ball is this small are never
  // refined (the larger of facet.min_size and the oracle's error bound: below
  // it the surface is not known well enough to refine against).
  FacetTest(const FacetCriteria& criteria, double min_radius);

  // One facet of the complex: its corners (a, b, c) with their weights and
  // the dimension and index of the feature each lies on, its surface centre
  // and patch. `priority` gets the squared radius of its surface Delaunay
  // ball (the queue's order). Bad when its ball is above the minimum and a
  // corner is off the surface (or, with vertices_on_same_surface_patch, off
  // its patch), or it is too big, has too small an angle, or is too far from
  // the surface.
  bool is_bad(const Vec3 corners[3], const double weights[3], const int dimensions[3],
              const int indices[3], const Vec3& center, int patch, double& priority) const;

  // Whether a point at squared distance d2 from `center` lies inside the
  // surface Delaunay ball of squared radius r2 (a cell centre that would
  // destroy the facet encroaches it), counting only balls above the minimum.
  bool encroached_by(double d2, double r2) const {
    return d2 < r2 && std::sqrt(r2) > criteria_.min_size;
  }
  double min_size() const { return criteria_.min_size; }

 private:
  const FacetCriteria& criteria_;
  double min_radius_;
  double sin2_angle_;
};

class CellTest {
 public:
  explicit CellTest(const CellCriteria& criteria) : criteria_(criteria) {}
  // A cell in subdomain `label`: its corners, the weight of corners[0], its
  // weighted circumcentre. `priority` gets its squared orthoradius.
  bool is_bad(const Vec3 corners[4], double weight0, const Vec3& center, int label,
              double& priority) const;

 private:
  const CellCriteria& criteria_;
};

}  // namespace tessa::mesher
