// Every check of criteria and options, in one place and one message style
// (pipeline layer): "<field> must be <condition>, not <value>", thrown as
// CriteriaError with the field as the library spells it. make_mesh,
// refine_mesh and the standalone optimizers call these before any work.
#pragma once

#include <string>
#include <vector>

#include "tessa/criteria.hpp"
#include "tessa/domain.hpp"
#include "tessa/options.hpp"

namespace tessa::pipeline {

// The criteria alone; returns the warnings (termination not guaranteed, no
// criterion at all).
std::vector<std::string> check_criteria(const MeshCriteria& criteria);
// The criteria against the domain: an edge criterion needs features.
void check_criteria_for(const MeshCriteria& criteria, const Domain& domain);
// One optimizer's parameters; `name` is its field prefix ("odt", "lloyd").
void check_smoother(const SmootherOptions& options, const std::string& name);
void check_perturber(const PerturberOptions& options);
void check_exuder(const ExuderOptions& options);
// The parameters of the optimizers that are enabled.
void check_optimize(const OptimizeOptions& options);
// The run's bounds and the enabled optimizers.
void check_options(const MeshOptions& options);
// MeshOptions::initial_points against the domain (the rules and messages of
// InitialPoint): returns them with every index 0 replaced by the domain's
// answer. `refining`: refine_mesh, which takes none.
std::vector<InitialPoint> check_initial_points(const MeshOptions& options, const Domain& domain,
                                               bool refining);

}  // namespace tessa::pipeline
