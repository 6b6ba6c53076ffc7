// CGAL Mesh_3 types and helpers shared by the CGAL meshing benchmarks
// (bench_cgal_mesh_implicit, bench_cgal_mesh_optimize,
// bench_cgal_mesh_polyhedral): the implicit-domain triangulation and complex
// on one thread, and for any complex (the polyhedral one too) the count of
// its vertices, its medit output and its dihedral angles (measured with
// bench_implicit.hpp's code, not CGAL's). CGAL (GPL) only: never included by
// a program that links Tessa.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/File_medit.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <unordered_set>

#include "bench_implicit.hpp"

namespace tessa_bench::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Domain = CGAL::Labeled_mesh_domain_3<Kernel>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

// Distinct vertices of the facets and cells in the complex (the triangulation
// may also hold vertices that no element of the mesh uses).
template <class Complex>
uint64_t count_complex_vertices(const Complex& c3t3) {
  std::unordered_set<const void*> seen;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    for (int i = 0; i < 4; ++i) seen.insert(&*c->vertex(i));
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f)
    for (int i = 1; i < 4; ++i) seen.insert(&*f->first->vertex((f->second + i) % 4));
  return seen.size();
}

// Writes the complex as medit; false when the file cannot be written.
// rebind = false, show_patches = true: each boundary facet once, labelled by
// its surface patch (the default writes it twice, once per side).
template <class Complex>
bool write_medit(const std::string& path, const Complex& c3t3) {
  std::ofstream out(path);
  CGAL::IO::output_to_medit(out, c3t3, false, true);
  out.close();
  return bool(out);
}

// The dihedral angles of the cells in the complex, from their corners'
// (unweighted) positions.
template <class Complex>
DihedralStats complex_dihedral_stats(const Complex& c3t3) {
  const auto& tr = c3t3.triangulation();
  const auto point = tr.geom_traits().construct_point_3_object();
  DihedralStats stats;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<Coords, 4> p;
    for (int i = 0; i < 4; ++i) {
      const auto q = point(tr.point(c, i));
      p[i] = {q.x(), q.y(), q.z()};
    }
    stats.add(p);
  }
  return stats;
}

}  // namespace tessa_bench::cgal
