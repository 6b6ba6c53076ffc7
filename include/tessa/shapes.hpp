// Built-in implicit shapes chosen by name, and implicit functions written as
// text (public API; implemented in src/domain): what the `tessa` command's
// --shape and --function options take, for any client of the library.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tessa/domain.hpp"

namespace tessa {

// A built-in shape: the manual's sphere and torus + sphere multi-domain, and
// classic test surfaces, most scaled to about the unit ball.
struct Shape {
  std::string name;         // what find_shape takes, e.g. "torus_sphere"
  std::string description;  // one line, for a list of the shapes
  // One function: an implicit domain (f < 0 inside). Several: a multi-domain
  // selected by `sign_vectors` (empty = every sign vector but all '+').
  std::vector<ImplicitFunction> functions;
  // Contains the whole shape, with a margin: every function is positive on
  // and near the sphere.
  BoundingSphere sphere;
  std::vector<std::string> sign_vectors;
};

// All built-in shapes, in a fixed order: sphere, ellipsoid, torus, chair,
// tanglecube, klein, torus_sphere, nested_spheres, sphere_pair. Built once,
// on the first call (thread-safe); never throws but std::bad_alloc.
const std::vector<Shape>& builtin_shapes();

// The built-in shape of that name (exact, case-sensitive), or nullptr when
// there is none; the pointer stays valid for the life of the program.
const Shape* find_shape(std::string_view name);

// The shape's domain in its own bounding sphere: make_implicit_domain for one
// function without sign vectors, make_multi_domain otherwise. Throws
// DomainError for a relative_error that is not positive and finite (and for
// a Shape of the caller's making, whatever those two throw for its fields).
std::unique_ptr<Domain> make_shape_domain(const Shape& shape, double relative_error = 1e-3);

// A function of the variables x, y and z in muParser's syntax (operators
// + - * / ^, functions sin, cos, sqrt, abs, exp, log, min, max, ..., the
// constants _pi, _e and pi). The expression is checked by evaluating it once at
// (0, 0, 0); a syntax error, an unknown name or a list of several expressions
// throws InputError("bad expression '<text>': <muParser's message>"). A value
// that is not a number (sqrt(-1) at (0, 0, 0), say) is not an error here.
// Evaluating the result throws DomainError naming the expression and the
// point when muParser fails there.
//
// The result may be called from several threads at once: muParser objects
// are not thread-safe, so each thread evaluates with a parser of its own.
ImplicitFunction parse_expression(const std::string& text);

}  // namespace tessa
