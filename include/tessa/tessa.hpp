// Tessa's public API in one header: domains, criteria, options, meshing and
// output (implemented in src/pipeline and below).
#pragma once

#include "tessa/criteria.hpp"
#include "tessa/domain.hpp"
#include "tessa/error.hpp"
#include "tessa/image.hpp"
#include "tessa/io.hpp"
#include "tessa/mesh.hpp"
#include "tessa/options.hpp"
#include "tessa/polyhedral.hpp"
#include "tessa/shapes.hpp"
#include "tessa/vec3.hpp"

namespace tessa {

// Meshes the domain, in named stages (each timed in mesh.times): check the
// criteria and options, initialize (options.initial_points, and the domain's
// points on every boundary component unless those span a tetrahedron),
// protect (sharp features: none yet), refine (Delaunay refinement of facets
// and cells until the criteria hold or a bound of the options stops it),
// optimize (as the options ask), extract. Throws CriteriaError for
// nonsensical criteria or options (naming the field), DomainError when the
// domain fails (NaN, empty).
Mesh make_mesh(const Domain& domain, const MeshCriteria& criteria, const MeshOptions& options = {});

// Continues the refinement of a mesh made by make_mesh for the same domain,
// under new (usually stricter) criteria, then optimizes it as the options
// ask; no protection stage. The mesh's vertex weights (from an earlier
// exudation) are set back to 0 first, so that the criteria are measured on
// the Delaunay triangulation of its vertices (mesh.refinement.weights_reset
// counts them); the optimization stage exudes again. options.initial_points
// must be empty (CriteriaError): the run starts from the mesh's vertices.
void refine_mesh(Mesh& mesh, const Domain& domain, const MeshCriteria& criteria,
                 const MeshOptions& options = {});

// The optimizers on their own, on a mesh made by make_mesh for the same
// domain (or read back from a .mesh file Tessa wrote): the triangulation of
// the mesh's vertices (with their weights) is rebuilt, its cells labelled
// again by the domain, the optimizer runs, and the mesh is replaced by the
// result. Each returns what it did (also appended to mesh.optimization).
// Throws InputError for a mesh without vertices, CriteriaError for
// out-of-range parameters.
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

// The checks make_mesh and refine_mesh run before any work, for callers that
// want them earlier (a front end reporting warnings before a long run).
// check_criteria: the criteria alone; check_run: the criteria, what they ask
// of the domain (an edge criterion needs sharp features) and the options.
// Both throw CriteriaError naming the field ("facet_size",
// "odt.convergence", ...) for a non-positive or NaN size, a bound or a
// parameter out of its range, a bad initial point (InitialPoint: field
// "initial_points"), and return warnings (facet angle over 30
// degrees, radius-edge ratio under 2: termination is no longer guaranteed;
// no criterion at all).
// check_optimize_options: the parameters of the optimizers that `options`
// enables, as optimize_mesh checks them.
std::vector<std::string> check_criteria(const MeshCriteria& criteria);
std::vector<std::string> check_run(const Domain& domain, const MeshCriteria& criteria,
                                   const MeshOptions& options);
void check_optimize_options(const OptimizeOptions& options);

// Criteria of the manual's examples scaled to the domain, for a caller that
// gives no size: facet angle 30 degrees, facet size and cell size R / 20,
// facet distance R / 200, radius-edge ratio 2, where R is half the largest
// side of the domain's bounding box (the bounding sphere's radius for
// function domains).
MeshCriteria default_criteria(const Domain& domain);

}  // namespace tessa
