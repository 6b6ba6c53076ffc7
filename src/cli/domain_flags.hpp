// The domain flags of `tessa mesh` and `tessa optimize` (CLI layer): a
// built-in shape or implicit functions given as expressions, sign vectors,
// the bounding sphere; and the domain they describe.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tessa/domain.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace tessa::cli {

// The flags' values (several functions: sign vectors), as parsed.
struct DomainArgs {
  std::string shape;
  std::vector<std::string> functions, sign_vectors;
  double radius = 0, relative_error = 1e-3;
  std::vector<double> center;
  const CLI::Option* radius_flag = nullptr;  // given: the radius replaces the shape's
};

// Adds the domain flags, bound to `a`, to the command (group "Domain").
void add_domain_options(CLI::App& cmd, DomainArgs& a);

struct BuiltDomain {
  std::unique_ptr<Domain> domain;
  BoundingSphere sphere;  // the domain's; default sizes are relative to it
};

// The domain the flags describe: the shape (default: the built-in sphere) or
// the functions, in the shape's bounding sphere (for functions: radius 2 at
// the origin) unless --bounding-radius or --center say otherwise. Throws
// InputError for both --shape and --function, an unknown shape, a bad
// expression or a --center that is not three numbers; DomainError (from the
// library) for bad sign vectors, sphere or relative error.
BuiltDomain build_domain(const DomainArgs& a);

}  // namespace tessa::cli
