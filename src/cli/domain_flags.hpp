// The domain flags of `tessa mesh` and `tessa optimize` (CLI layer): a
// built-in shape or implicit functions given as expressions, sign vectors,
// the bounding sphere, or triangle surfaces (inputs, a bounding surface,
// subdomain pairs of a complex); and the domain they describe.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tessa/domain.hpp"
#include "tessa/surface.hpp"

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
  std::vector<std::string> inputs;           // triangle surfaces
  std::string bounding;                      // a bounding triangle surface
  std::vector<std::string> sides;            // "a,b" per input: a complex
  bool surface_only = false, robust = false, repair = false;
  // A 3D image: labeled, or gray with --iso-value.
  std::string image;
  double iso_value = 0, value_outside = 0, label_weights_sigma = 1;
  std::string iso_inside = "above";
  int outside_label = 0;
  bool label_weights = false;
  const CLI::Option *iso_flag = nullptr, *iso_inside_flag = nullptr, *value_outside_flag = nullptr,
                    *outside_label_flag = nullptr, *sigma_flag = nullptr,
                    *relative_error_flag = nullptr;
};

// Adds the domain flags, bound to `a`, to the command (group "Domain").
void add_domain_options(CLI::App& cmd, DomainArgs& a);

struct BuiltDomain {
  std::unique_ptr<Domain> domain;
  // The surfaces read (bounding first), for the report's distance to them
  // (empty when functions take part too: the distance would not say much).
  std::vector<TriangleSurface> surfaces;
};

// The domain the flags describe: the shape (default: the built-in sphere) or
// the functions, in the shape's bounding sphere (for functions: radius 2 at
// the origin) unless --bounding-radius or --center say otherwise; or the
// polyhedral domain of the --input and --bounding surfaces (a complex with
// --sides); or the labeled image of --image (gray with --iso-value). Throws InputError for both
// --shape and --function, an unknown shape, a bad expression, a --center that is not three numbers,
// an unreadable surface, --sides that do not match the inputs, a bounding surface without inputs'
// flags that make sense; DomainError (from the library) for bad sign vectors, sphere or relative
// error.
BuiltDomain build_domain(const DomainArgs& a);

}  // namespace tessa::cli
