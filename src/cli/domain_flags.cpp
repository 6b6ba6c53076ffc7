// The domain flags and the domain they describe (CLI layer): the built-in
// shapes and expressions come from tessa/shapes.hpp, the domains from
// tessa/domain.hpp.
#include "domain_flags.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <memory>

#include "tessa/error.hpp"
#include "tessa/image.hpp"
#include "tessa/polyhedral.hpp"
#include "tessa/shapes.hpp"
#include "tessa/surface.hpp"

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
  a.relative_error_flag =
      cmd.add_option("--relative-error", a.relative_error,
                     "surface intersection accuracy, relative to the bounding radius (images: "
                     "to the image box's diagonal)")
          ->capture_default_str()
          ->group(group);
  cmd.add_option("--input", a.inputs,
                 "triangle surface (.off, .stl, .obj, .ply); closed ones bound solids "
                 "numbered 1, 2, ... in order, the innermost winning where they nest; repeatable")
      ->group(group);
  cmd.add_option("--bounding", a.bounding,
                 "closed triangle surface bounding the domain (subdomain 1); the --input "
                 "surfaces inside it are numbered from 2, open ones are internal patches")
      ->group(group);
  cmd.add_option("--sides", a.sides,
                 "subdomain pair FRONT,BACK of each --input (in order), front being where its "
                 "normals point: the inputs form a complex; repeatable")
      ->group(group);
  cmd.add_flag("--surface-only", a.surface_only,
               "mesh the surfaces only (no volume, no optimizer): the output holds triangles; "
               "open --input surfaces need it unless they lie inside a --bounding surface")
      ->group(group);
  cmd.add_flag("--repair", a.repair,
               "merge coincident vertices, drop degenerate and duplicate triangles and orient "
               "consistently before meshing, saying what changed (never through a "
               "self-intersection)")
      ->group(group);
  cmd.add_option(
         "--image", a.image,
         "3D image (.inr, .inr.gz, .nii, .nii.gz, .hdr, .mha, .mhd, .nrrd, .nhdr): a "
         "labeled image, each label a subdomain (0 outside), or with --iso-value a gray one")
      ->group(group);
  a.iso_flag = cmd.add_option("--iso-value", a.iso_value,
                              "the image is gray: the domain is where the trilinear "
                              "interpolation of its values is above this value")
                   ->group(group);
  a.iso_inside_flag =
      cmd.add_option("--iso-inside", a.iso_inside,
                     "above | below: which side of --iso-value is inside (default above)")
          ->group(group);
  a.value_outside_flag =
      cmd.add_option("--value-outside", a.value_outside,
                     "gray image: the value beyond the image's voxels (default 0)")
          ->group(group);
  a.outside_label_flag =
      cmd.add_option("--outside-label", a.outside_label,
                     "labeled image: the voxel value that is outside (default 0)")
          ->group(group);
  cmd.add_flag("--label-weights", a.label_weights,
               "labeled image: smooth the label boundaries (a Gaussian-blurred indicator per "
               "label) so that the surfaces show no voxel stairs")
      ->group(group);
  a.sigma_flag = cmd.add_option("--label-weights-sigma", a.label_weights_sigma,
                                "the blur of --label-weights, in voxels, in (0, 2] (default 1)")
                     ->group(group);
  cmd.add_flag("--robust", a.robust,
               "for open, self-intersecting or non-manifold --input surfaces: the solid is where "
               "their generalized winding number exceeds 1/2, meshed as an implicit surface "
               "(after the repairs of --repair, which orient the pieces alike)")
      ->group(group);
}

namespace {

// "a,b" -> {a, b}, both integers >= 0.
std::pair<int, int> parse_sides(const std::string& text) {
  const size_t comma = text.find(',');
  auto number = [&](const std::string& part) {
    size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || v < 0)
      throw InputError("--sides takes two subdomain numbers >= 0 as FRONT,BACK, not '" + text +
                       "'");
    return v;
  };
  if (comma == std::string::npos)
    throw InputError("--sides takes two subdomain numbers >= 0 as FRONT,BACK, not '" + text + "'");
  return {number(text.substr(0, comma)), number(text.substr(comma + 1))};
}

BuiltDomain build_implicit(const DomainArgs& a);

// The image's domain: labeled, or gray with --iso-value; the flags of the
// other kind are refused.
BuiltDomain build_image(const DomainArgs& a) {
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  if (!a.inputs.empty() || !a.bounding.empty() || !a.shape.empty() || !a.functions.empty())
    throw InputError(std::string("--image makes the domain on its own: drop ") +
                     (!a.inputs.empty()     ? "--input"
                      : !a.bounding.empty() ? "--bounding"
                      : !a.shape.empty()    ? "--shape"
                                            : "--function"));
  for (const auto& [on, flag] :
       {std::pair{!a.sign_vectors.empty(), "--sign-vector"}, std::pair{!a.sides.empty(), "--sides"},
        std::pair{!a.center.empty(), "--center"},
        std::pair{given(a.radius_flag), "--bounding-radius"}, std::pair{a.robust, "--robust"},
        std::pair{a.repair, "--repair"}})
    if (on) throw InputError(std::string(flag) + " has no meaning for an --image");
  const bool gray = given(a.iso_flag);
  if (gray && (given(a.outside_label_flag) || a.label_weights || given(a.sigma_flag)))
    throw InputError(std::string(given(a.outside_label_flag) ? "--outside-label"
                                 : a.label_weights           ? "--label-weights"
                                                             : "--label-weights-sigma") +
                     " is for a labeled image; --iso-value makes it gray");
  if (!gray && (given(a.iso_inside_flag) || given(a.value_outside_flag)))
    throw InputError(std::string(given(a.iso_inside_flag) ? "--iso-inside" : "--value-outside") +
                     " is for a gray image: give --iso-value");
  if (!gray && given(a.sigma_flag) && !a.label_weights)
    throw InputError("--label-weights-sigma needs --label-weights");
  if (gray && a.iso_inside != "above" && a.iso_inside != "below")
    throw InputError("--iso-inside must be 'above' or 'below', not '" + a.iso_inside + "'");
  auto image = std::make_shared<Image>(read_image(a.image));
  BuiltDomain d;
  if (gray) {
    GrayImageOptions o;
    o.iso_value = a.iso_value;
    o.value_outside = a.value_outside;
    o.relative_error = a.relative_error;
    o.inside_above = a.iso_inside == "above";
    d.domain = make_gray_image_domain(std::move(image), o);
    return d;
  }
  LabeledImageOptions o;
  o.outside_label = a.outside_label;
  o.label_weights = a.label_weights;
  o.label_weights_sigma = a.label_weights_sigma;
  o.relative_error = a.relative_error;
  d.domain = make_labeled_image_domain(std::move(image), o);
  return d;
}

// The surfaces' domain; with --shape or --function too, the hybrid of the
// surfaces (first) and the functions, whose subdomains are numbered after
// the surfaces'.
BuiltDomain build_polyhedral(const DomainArgs& a) {
  if (!a.sides.empty() && a.sides.size() != a.inputs.size())
    throw InputError(
        "--sides gives the subdomain pair of each --input: " + std::to_string(a.sides.size()) +
        " pairs for " + std::to_string(a.inputs.size()) + " inputs");
  if (!a.sides.empty() && !a.bounding.empty())
    throw InputError("--sides makes the inputs a complex, which takes no --bounding surface");
  const bool hybrid = !a.shape.empty() || !a.functions.empty();
  if (!hybrid && !a.sign_vectors.empty()) throw InputError("--sign-vector needs --function");
  if (!hybrid && (!a.center.empty() || (a.radius_flag && a.radius_flag->count() > 0)))
    throw InputError("--bounding-radius and --center bound functions; a surface bounds itself");
  BuiltDomain d;
  PolyhedralInput in;
  in.complex = !a.sides.empty();
  auto load = [&](const std::string& path) {
    PolyhedralSurface s;
    s.surface = read_surface(path);
    s.name = path;
    // --robust repairs too: the winding number needs the triangles oriented
    // alike (a surface with pieces turned inside out has w near 0 there).
    if (a.repair || a.robust) {
      const SurfaceRepair r = repair_surface(s.surface);
      if (r.changed() || r.unorientable_components)
        std::fprintf(stderr, "tessa: %s: '%s': %s\n", a.repair ? "--repair" : "--robust",
                     path.c_str(), r.summary().c_str());
    }
    d.surfaces.push_back(s.surface);
    return s;
  };
  in.surface_only = a.surface_only;
  if (a.robust) {
    if (!a.bounding.empty() || !a.sides.empty())
      throw InputError("--robust takes the inside of the --input surfaces together: no " +
                       std::string(a.bounding.empty() ? "--sides" : "--bounding"));
    // One soup: the winding number of every input's triangles together.
    std::vector<TriangleSurface> inputs;
    for (const auto& path : a.inputs) inputs.push_back(load(path).surface);
    const TriangleSurface soup = join_surfaces(inputs);
    d.domain = make_robust_surface_domain(soup, a.relative_error);
    if (!hybrid) return d;
    std::vector<DomainPart> parts;
    parts.push_back({std::shared_ptr<const Domain>(std::move(d.domain)), 0});
    parts.push_back({std::shared_ptr<const Domain>(build_implicit(a).domain), 1});
    d.domain = make_hybrid_domain(std::move(parts), a.relative_error);
    d.surfaces.clear();
    return d;
  }
  if (!a.bounding.empty()) in.bounding.push_back(load(a.bounding));
  for (size_t i = 0; i < a.inputs.size(); ++i) {
    in.surfaces.push_back(load(a.inputs[i]));
    if (in.complex) in.surfaces.back().sides = parse_sides(a.sides[i]);
  }
  int labels = int(in.bounding.size() + in.surfaces.size());
  if (in.complex) {
    labels = 0;
    for (const auto& s : in.surfaces) labels = std::max({labels, s.sides.first, s.sides.second});
  }
  try {
    d.domain = make_polyhedral_domain(std::move(in));
  } catch (const InputError& e) {
    // The library's advice in the command's words.
    std::string text = e.what();
    const std::string library = "; repair would ";
    if (const size_t at = text.find(library); at != std::string::npos)
      text.replace(at, library.size(), "; --repair would ");
    throw InputError(text);
  }
  if (!hybrid) return d;
  std::vector<DomainPart> parts;
  parts.push_back({std::shared_ptr<const Domain>(std::move(d.domain)), 0});
  parts.push_back({std::shared_ptr<const Domain>(build_implicit(a).domain), labels});
  d.domain = make_hybrid_domain(std::move(parts), a.relative_error);
  d.surfaces.clear();
  return d;
}

}  // namespace

BuiltDomain build_domain(const DomainArgs& a) {
  if (!a.image.empty()) return build_image(a);
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  for (const auto* o :
       {a.iso_flag, a.iso_inside_flag, a.value_outside_flag, a.outside_label_flag, a.sigma_flag})
    if (given(o)) throw InputError(o->get_name() + " needs --image");
  if (a.label_weights) throw InputError("--label-weights needs --image");
  if (!a.inputs.empty() || !a.bounding.empty()) return build_polyhedral(a);
  if (!a.sides.empty()) throw InputError("--sides needs --input surfaces");
  if (a.robust) throw InputError("--robust needs --input surfaces");
  return build_implicit(a);
}

namespace {

BuiltDomain build_implicit(const DomainArgs& a) {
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
  return d;
}

}  // namespace

}  // namespace tessa::cli
