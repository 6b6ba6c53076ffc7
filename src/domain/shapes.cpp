// Built-in implicit shapes (domain layer; public API in tessa/shapes.hpp). All
// but the manual's two examples are scaled to about the unit ball, so that one
// set of mesh sizes suits them all; each bounding sphere leaves a margin
// around its shape.
#include "tessa/shapes.hpp"

#include <cmath>
#include <utility>

namespace tessa {

namespace {

double sq(double v) {
  return v * v;
}

// Torus around the z axis, major radius R, minor radius r (distance form).
ImplicitFunction torus_z(double R, double r) {
  return [R, r](const Vec3& p) { return sq(std::hypot(p.x, p.y) - R) + sq(p.z) - sq(r); };
}

ImplicitFunction ball(Vec3 centre, double radius) {
  return [centre, radius](const Vec3& p) { return squared_distance(p, centre) - sq(radius); };
}

// The chair surface (x²+y²+z²−a k²)² − b((z−k)²−2x²)((z+k)²−2y²) with the
// usual k = 5, a = 0.95, b = 0.8, evaluated at scale * p.
ImplicitFunction chair(double scale) {
  return [scale](const Vec3& p) {
    constexpr double k = 5.0, a = 0.95, b = 0.8;
    const Vec3 q = scale * p;
    return sq(squared_norm(q) - a * k * k) -
           b * (sq(q.z - k) - 2 * sq(q.x)) * (sq(q.z + k) - 2 * sq(q.y));
  };
}

// The tanglecube x⁴−5x²+y⁴−5y²+z⁴−5z²+11.8, evaluated at scale * p.
ImplicitFunction tanglecube(double scale) {
  return [scale](const Vec3& p) {
    const Vec3 q = scale * p;
    const auto term = [](double t) { return sq(sq(t)) - 5 * sq(t); };
    return term(q.x) + term(q.y) + term(q.z) + 11.8;
  };
}

// A solid neighbourhood of the figure-8 Klein bottle, the zero set of
//   k(q) = (r²+2y−1)((r²−2y−1)²−8z²) + 16xz(r²−2y−1),   r² = x²+y²+z²,
// evaluated at q = scale * p: the points where |k| < eps |∇k|, i.e. whose
// first-order distance estimate |k|/|∇k| to the surface is under eps (in q
// units). Written without the division so that it is finite where ∇k
// vanishes (on the self-intersection).
ImplicitFunction klein_shell(double scale, double eps) {
  return [scale, eps](const Vec3& p) {
    const Vec3 q = scale * p;
    const double x = q.x, y = q.y, z = q.z;
    const double r2 = squared_norm(q);
    const double a = r2 + 2 * y - 1, b = r2 - 2 * y - 1, c = b * b - 8 * z * z;
    const double k = a * c + 16 * x * z * b;
    // Product rule on a*c and on 16*x*z*b, with da = (2x, 2y+2, 2z),
    // db = (2x, 2y-2, 2z) and dc = 2b db - (0, 0, 16z).
    const double gx = 2 * x * c + a * (4 * b * x) + 16 * (z * b + 2 * x * x * z);
    const double gy = (2 * y + 2) * c + a * (2 * b * (2 * y - 2)) + 16 * x * z * (2 * y - 2);
    const double gz = 2 * z * c + a * (4 * b * z - 16 * z) + 16 * (x * b + 2 * x * z * z);
    return std::abs(k) - eps * std::sqrt(gx * gx + gy * gy + gz * gz);
  };
}

Shape make(std::string name, std::string description, std::vector<ImplicitFunction> functions,
           BoundingSphere sphere, std::vector<std::string> sign_vectors = {}) {
  return Shape{std::move(name), std::move(description), std::move(functions), sphere,
               std::move(sign_vectors)};
}

std::vector<Shape> all_shapes() {
  const Vec3 o{0, 0, 0};
  std::vector<Shape> shapes;
  shapes.push_back(make("sphere", "unit sphere |p|^2 - 1 in a bounding sphere of radius 2",
                        {ball(o, 1.0)}, {o, 2.0}));
  shapes.push_back(make(
      "ellipsoid", "ellipsoid with semi-axes 1, 0.6, 0.4 along x, y, z",
      {[](const Vec3& p) { return sq(p.x) + sq(p.y / 0.6) + sq(p.z / 0.4) - 1.0; }}, {o, 1.25}));
  shapes.push_back(make("torus", "torus around the z axis, major radius 0.7, minor radius 0.3",
                        {torus_z(0.7, 0.3)}, {o, 1.25}));
  shapes.push_back(make("chair", "the chair surface (k = 5, a = 0.95, b = 0.8) scaled by 1/5.5",
                        {chair(5.5)}, {o, 1.25}));
  shapes.push_back(make("tanglecube", "the tanglecube x^4 - 5x^2 + ... + 11.8 scaled by 1/3.5",
                        {tanglecube(3.5)}, {o, 1.25}));
  shapes.push_back(make("klein",
                        "a solid neighbourhood (half-thickness about 0.05) of the figure-8 "
                        "Klein bottle scaled by 1/4",
                        {klein_shell(4.0, 0.2)}, {o, 1.25}));
  // The manual's multi-domain example: a torus around the y axis (major
  // radius 1.5, minor 0.5; in polynomial form) and a sphere of radius sqrt(3)
  // that cuts it, in a bounding sphere of radius 5. Every sign vector but "++"
  // is a subdomain: 1 torus only, 2 sphere only, 3 both.
  shapes.push_back(
      make("torus_sphere",
           "the manual's multi-domain example: torus (radii 1.5, 0.5, axis y) and sphere (radius "
           "sqrt 3); subdomains 1 torus only, 2 sphere only, 3 both",
           {[](const Vec3& p) {
              constexpr double R = 1.5, r = 0.5;
              return sq(squared_norm(p) + R * R - r * r) - 4 * R * R * (sq(p.x) + sq(p.z));
            },
            [](const Vec3& p) { return squared_norm(p) / 3.0 - 1.0; }},
           {o, 5.0}));
  shapes.push_back(make("nested_spheres",
                        "ball of radius 0.5 (subdomain 1) inside a shell out to radius 1 "
                        "(subdomain 2); sign vectors \"--\", \"+-\"",
                        {ball(o, 0.5), ball(o, 1.0)}, {o, 1.25}, {"--", "+-"}));
  shapes.push_back(make("sphere_pair",
                        "two overlapping balls of radius 0.6 centred at (-0.4, 0, 0) and (0.4, 0, "
                        "0); subdomains 1 left only, 2 right only, 3 both",
                        {ball({-0.4, 0, 0}, 0.6), ball({0.4, 0, 0}, 0.6)}, {o, 1.25}));
  return shapes;
}

}  // namespace

const std::vector<Shape>& builtin_shapes() {
  static const std::vector<Shape> shapes = all_shapes();
  return shapes;
}

const Shape* find_shape(std::string_view name) {
  for (const Shape& shape : builtin_shapes()) {
    if (shape.name == name) return &shape;
  }
  return nullptr;
}

std::unique_ptr<Domain> make_shape_domain(const Shape& shape, double relative_error) {
  if (shape.functions.size() == 1 && shape.sign_vectors.empty()) {
    return make_implicit_domain(shape.functions.front(), shape.sphere, relative_error);
  }
  return make_multi_domain(shape.functions, shape.sphere, shape.sign_vectors, relative_error);
}

}  // namespace tessa
