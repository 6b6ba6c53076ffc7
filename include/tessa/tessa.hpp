// Tessa's public API in one header: domains, criteria, options, meshing and
// output.
#pragma once

#include "tessa/criteria.hpp"
#include "tessa/domain.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"
#include "tessa/mesh.hpp"
#include "tessa/options.hpp"
#include "tessa/vec3.hpp"

namespace tessa {

// Meshes the domain: initial points on every boundary component, then
// Delaunay refinement of facets and cells until the criteria hold (or a bound
// of the options stops it), then optimization as the options ask. Throws
// CriteriaError for nonsensical criteria, DomainError when the domain fails
// (NaN, empty).
Mesh make_mesh(const Domain& domain, const MeshCriteria& criteria, const MeshOptions& options = {});

// Continues the refinement of a mesh made by make_mesh for the same domain,
// under new (usually stricter) criteria; no protection stage.
void refine_mesh(Mesh& mesh, const Domain& domain, const MeshCriteria& criteria,
                 const MeshOptions& options = {});

// The optimizers on their own, on a mesh made by make_mesh for the same
// domain (or read back from a .mesh file Tessa wrote): the triangulation of
// the mesh's vertices is rebuilt, its cells labelled again by the domain, the
// optimizer runs, and the mesh is replaced by the result. Each returns what
// it did (also appended to mesh.optimization). Throws InputError for a mesh
// without vertices, CriteriaError for out-of-range parameters.
OptimizerReport odt_optimize_mesh(Mesh& mesh, const Domain& domain,
                                  const SmootherOptions& options = {}, uint64_t seed = 1);
OptimizerReport lloyd_optimize_mesh(Mesh& mesh, const Domain& domain,
                                    const SmootherOptions& options = {}, uint64_t seed = 1);
OptimizerReport perturb_mesh(Mesh& mesh, const Domain& domain, const PerturberOptions& options = {},
                             uint64_t seed = 1);
OptimizerReport exude_mesh(Mesh& mesh, const Domain& domain, const ExuderOptions& options = {},
                           uint64_t seed = 1);
// All that `options` enables, in the order ODT, Lloyd, perturb, exude (with
// a first exudation before the perturber when both run: ExuderOptions).
void optimize_mesh(Mesh& mesh, const Domain& domain, const OptimizeOptions& options,
                   uint64_t seed = 1);

// Checks criteria before a run: throws CriteriaError for a non-positive or
// NaN size, distance or bound; returns warnings (facet angle over 30 degrees,
// radius-edge ratio under 2: termination is no longer guaranteed).
std::vector<std::string> check_criteria(const MeshCriteria& criteria);

}  // namespace tessa
