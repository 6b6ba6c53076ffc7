// Meshing criteria (public API): facet, cell and edge bounds, with sizes as
// constants, functions of (point, dimension, index) or per-subdomain tables.
// The manual's parameter names are kept.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "tessa/vec3.hpp"

namespace tessa {

// A size (or distance) field: a value at point p of an element of dimension
// `dim` (2 facet, 3 cell, 1 edge) whose index is `index` (surface patch or
// subdomain).
using SizingFunction = std::function<double(const Vec3& p, int dim, int index)>;

class Sizing {
 public:
  Sizing() = default;        // unset: the criterion is off
  Sizing(double constant);   // NOLINT(google-explicit-constructor): sizes read as numbers
  Sizing(SizingFunction f);  // NOLINT(google-explicit-constructor)
  // One value per index (subdomain for cells), `fallback` for other indices.
  static Sizing per_index(std::map<int, double> table, double fallback);

  bool is_set() const { return kind_ != Kind::unset; }
  bool is_constant() const { return kind_ == Kind::constant; }
  double constant() const { return value_; }
  // The values known before meshing: the constant, or a table's values and
  // its fallback (none for a function, which is checked where it is called).
  std::vector<double> known_values() const;
  double operator()(const Vec3& p, int dim, int index) const;

 private:
  enum class Kind { unset, constant, function, table } kind_ = Kind::unset;
  double value_ = 0;
  SizingFunction f_;
  std::shared_ptr<const std::map<int, double>> table_;
};

enum class FacetTopology {
  vertices_on_surface,             // every facet vertex lies on the surface
  vertices_on_same_surface_patch,  // ... and on the facet's own patch
};

struct FacetCriteria {
  double angle = 0;  // lower bound on the facet's angles, degrees (0: off; > 30 warns)
  Sizing size;       // upper bound on the facet's surface Delaunay ball radius
  Sizing distance;   // upper bound on centre-to-circumcentre distance
  FacetTopology topology = FacetTopology::vertices_on_surface;
  double min_size = 0;  // facets smaller than this are never refined
};

struct CellCriteria {
  double radius_edge_ratio = 0;  // upper bound (0: off; < 2 warns)
  Sizing size;                   // upper bound on the circumradius
  double min_size = 0;           // cells smaller than this are never refined
};

struct EdgeCriteria {
  Sizing size;  // protecting-ball spacing along sharp features (feature issue)
  double min_size = 0;
};

struct MeshCriteria {
  FacetCriteria facet;
  CellCriteria cell;
  EdgeCriteria edge;
};

}  // namespace tessa
