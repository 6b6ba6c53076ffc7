// The domain flags and the domain they describe (CLI layer): the built-in
// shapes and expressions come from tessa/shapes.hpp, the domains from
// tessa/domain.hpp.
#include "domain_flags.hpp"

#include <CLI/CLI.hpp>

#include "tessa/error.hpp"
#include "tessa/shapes.hpp"

namespace tessa::cli {

void add_domain_options(CLI::App& cmd, DomainArgs& a) {
  const char* group = "Domain";
  cmd.add_option("--shape", a.shape,
                 "built-in shape (see tessa mesh --list-shapes); default sphere")
      ->group(group);
  cmd.add_option("--function", a.functions,
                 "implicit function of x, y, z (muParser syntax), negative inside; repeatable")
      ->group(group);
  cmd.add_option("--sign-vector", a.sign_vectors,
                 "with several functions: a subdomain's sign vector, e.g. +-; repeatable")
      ->group(group);
  a.radius_flag =
      cmd.add_option("--bounding-radius", a.radius, "radius of the bounding sphere (default 2)")
          ->group(group);
  cmd.add_option("--center", a.center, "centre of the bounding sphere: x y z")
      ->expected(3)
      ->group(group);
  cmd.add_option("--relative-error", a.relative_error,
                 "surface intersection accuracy, relative to the bounding radius")
      ->capture_default_str()
      ->group(group);
}

BuiltDomain build_domain(const DomainArgs& a) {
  std::vector<ImplicitFunction> fs;
  std::vector<std::string> signs = a.sign_vectors;
  BoundingSphere sphere{{0, 0, 0}, 2.0};
  if (!a.functions.empty()) {
    if (!a.shape.empty()) throw InputError("give either --shape or --function, not both");
    for (const auto& e : a.functions) fs.push_back(parse_expression(e));
  } else {
    const std::string name = a.shape.empty() ? "sphere" : a.shape;
    const Shape* s = find_shape(name);
    if (!s) throw InputError("unknown shape '" + name + "' (see tessa mesh --list-shapes)");
    fs = s->functions;
    sphere = s->sphere;
    if (signs.empty()) signs = s->sign_vectors;
  }
  if (a.radius_flag && a.radius_flag->count() > 0) sphere.radius = a.radius;
  if (!a.center.empty()) {
    if (a.center.size() != 3) throw InputError("--center takes three numbers: x y z");
    sphere.center = {a.center[0], a.center[1], a.center[2]};
  }
  BuiltDomain d;
  d.domain = fs.size() == 1 && signs.empty()
                 ? make_implicit_domain(fs[0], sphere, a.relative_error)
                 : make_multi_domain(fs, sphere, signs, a.relative_error);
  d.sphere = sphere;
  return d;
}

}  // namespace tessa::cli
