// The polyhedral domain (domain layer): the oracle of triangle surfaces, behind
// make_polyhedral_domain (include/tessa/polyhedral.hpp says what the surfaces
// mean). One exact AABB tree over every input triangle answers the crossings
// (first hit of a segment or ray) and, through the perturbed ray of
// TriangleTree::x_crossings, the subdomain of a point by parity.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/triangle_tree.hpp"
#include "tessa/domain.hpp"
#include "tessa/polyhedral.hpp"

namespace tessa::domain {

class PolyhedralDomain final : public Domain {
 public:
  explicit PolyhedralDomain(PolyhedralInput input);

  Bbox bbox() const override { return box_; }
  // Parity of the perturbed ray's crossings: per solid (closed surface) for
  // nested surfaces, the deepest solid containing p winning; per subdomain
  // (the triangles that have it on a side) for a complex. Throws DomainError
  // for a non-finite point; a complex whose parities disagree at p (two
  // subdomains claim it: the pairs given are inconsistent) too.
  int subdomain(const Vec3& p) const override;
  // The tree's first hit from a (smallest parameter, then smallest triangle
  // id) and that triangle's patch, on the part of the segment inside the box.
  // Throws DomainError for a non-finite end.
  std::optional<SurfacePoint> intersect(const Vec3& a, const Vec3& b) const override;
  std::optional<SurfacePoint> intersect_ray(const Vec3& origin,
                                            const Vec3& direction) const override;
  // The closest point of the surfaces when it is on `patch` and within
  // `reach`; else the default search along the normal.
  std::optional<Vec3> project(const Vec3& p, int patch, const Vec3& normal,
                              double reach) const override;
  // Points on the triangles, area-weighted (n in all), and at least
  // kPointsPerComponent on every connected component (through shared points,
  // within a surface), so that no part is missed however small. Deterministic
  // for a seed.
  std::vector<SurfacePoint> initial_points(int n, uint64_t seed) const override;
  std::pair<int, int> patch_sides(int patch) const override;
  // Crossings are exact up to rounding: 1e-9 of the box's diagonal.
  double error_bound() const override { return error_bound_; }

  // For tests and messages.
  size_t triangle_count() const { return triangles_.size(); }
  int subdomain_count() const { return max_label_; }
  int patch_count() const { return static_cast<int>(patch_pairs_.size()); }
  const std::vector<Vec3>& points() const { return points_; }
  const std::vector<std::array<uint32_t, 3>>& triangles() const { return triangles_; }
  int triangle_patch(size_t t) const { return patch_[t]; }
  // What the grid shortcuts answer without it, for the tests.
  int subdomain_by_ray(const Vec3& p) const { return ray_label(p); }
  const geometry::TriangleTree& tree() const { return *tree_; }

  static constexpr int kPointsPerComponent = 6;

 private:
  // check_surface on each (the closed ones where the input needs them), and
  // no two crossing (PolyhedralInput::check).
  void check_surfaces(const std::vector<PolyhedralSurface>& all, bool surface_only) const;
  void merge(const std::vector<PolyhedralSurface>& surfaces);
  void label_solids(const std::vector<PolyhedralSurface>& surfaces, bool bounded);
  void label_complex(const std::vector<PolyhedralSurface>& surfaces);
  void number_patches(const std::vector<int>& source_patch);
  // The label of a point from the set of solids containing it (a list of
  // surface indices).
  int label_of_solids(const std::vector<int>& containing) const;
  // The subdomain by the perturbed ray's parities (what subdomain() answers
  // where the grid cannot).
  int ray_label(const Vec3& p) const;
  // The subdomain of p in cell c (one a triangle comes near) from the
  // crossings up to the next cell of its row that none comes near, within
  // kWalkCells cells and kWalkTriangles triangles; else ray_label.
  int walk_label(const Vec3& p, int64_t c) const;
  static constexpr int64_t kWalkCells = 16;
  static constexpr size_t kWalkTriangles = 256;
  // Toggles in `odd` the closed surfaces (or a complex's subdomains) of the
  // crossed triangles; the label of a complex's odd set (DomainError when
  // two subdomains claim p).
  void toggle_crossed(const std::vector<uint32_t>& crossed, std::vector<int>& odd) const;
  int label_of_odd(std::vector<int>& odd, const Vec3& p) const;
  // The grid over clip_box_: which cells a triangle comes near, and one label
  // per face-connected region of the others.
  void build_grid();
  // The cell containing p, or -1 beyond the grid.
  int64_t cell_of(const Vec3& p) const;
  // The triangles near the cells around the segment's box (every triangle
  // that meets the segment among them, some several times), and true; false
  // when the segment leaves the grid, spans more than kNearCells cells (and
  // blocks of cells near a triangle, or more than kNearCells blocks) or
  // kNearTriangles candidates (the tree is faster then).
  bool near_triangles(const Vec3& a, const Vec3& b, std::vector<uint32_t>& out) const;
  static constexpr int64_t kNearCells = 27;
  static constexpr int64_t kBlock = 8;  // cells per block side
  static constexpr size_t kNearTriangles = 96;

  std::vector<Vec3> points_;                        // merged by exact coordinates
  std::vector<std::array<uint32_t, 3>> triangles_;  // every surface's, in order
  std::vector<int> surface_of_;                     // per triangle: input surface
  std::vector<std::pair<int, int>> sides_;          // per triangle: subdomain pair
  std::vector<int> patch_;                          // per triangle: patch (>= 1)
  std::vector<std::pair<int, int>> patch_pairs_;    // per patch - 1: sorted pair
  std::vector<uint32_t> component_;                 // per triangle: component id
  uint32_t component_count_ = 0;
  std::unique_ptr<geometry::TriangleTree> tree_;

  bool complex_ = false;
  bool bounded_ = false;
  std::vector<char> closed_;  // per surface: a solid (parity closes up)
  std::vector<int> depth_;    // per surface: solids containing it
  std::vector<std::string> names_;
  int max_label_ = 0;
  Bbox box_{};
  Bbox clip_box_{};  // box_ with a margin of 1e-6 of its diagonal
  // A uniform grid over clip_box_ (build_grid): per cell, -2 when a triangle
  // comes within a millionth of a cell of it, else its region of such cells.
  // Most label points and dual segments of a mesh are in such cells, where
  // subdomain() is a lookup and intersect() needs no tree walk.
  Vec3 grid_origin_{};
  double grid_h_ = 1;
  int64_t grid_n_[3] = {1, 1, 1};
  std::vector<int32_t> cell_region_;          // per cell: -2 near a triangle, else its region
  std::vector<int> region_label_;             // per region: the label of its points
  std::vector<std::vector<int>> region_set_;  // per region: its odd solids or subdomains
  std::vector<uint32_t> cell_start_, cell_triangles_;  // CSR: triangles near each cell
  int64_t block_n_[3] = {1, 1, 1};
  std::vector<uint8_t> block_near_;  // per block of kBlock^3 cells: one is near a triangle
  double error_bound_ = 0;
};

}  // namespace tessa::domain
