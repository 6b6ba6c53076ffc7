// Domains: the oracle the mesher asks about the shape it meshes (public API;
// implemented in src/domain). A domain is a set of subdomains (labelled by
// positive integers; 0 is "outside") bounded by surface patches (labelled by
// positive integers), possibly with sharp features: curves and corners that
// the mesher protects (the features issue). docs/architecture.md sketches how
// polyhedral, image and hybrid domains answer the same questions.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tessa/vec3.hpp"

namespace tessa {

struct Bbox {
  Vec3 min, max;
};

// A point on a surface patch.
struct SurfacePoint {
  Vec3 point;
  int patch = 0;  // surface patch index (>= 1)
};

// Sharp features of a domain: corners, and curves (polylines) with the
// patches each one bounds. Indices are the domain's own (documented per
// domain) so that output labels trace back to the input.
struct FeatureCorner {
  int index = 0;  // >= 1
  Vec3 point;
};
struct FeatureCurve {
  int index = 0;             // >= 1
  std::vector<Vec3> points;  // the polyline, in order along the curve (>= 2 points)
  bool closed = false;       // a loop: the last point joins the first
  std::vector<int> patches;  // the surface patches the curve bounds
};
struct Features {
  std::vector<FeatureCorner> corners;
  std::vector<FeatureCurve> curves;
  bool empty() const { return corners.empty() && curves.empty(); }
};

// The oracle interface (DESIGN.md, "The domain oracle"). Implementations must
// be thread-safe for concurrent const calls and deterministic: the same query
// always gets the same answer.
class Domain {
 public:
  virtual ~Domain() = default;

  // A box that contains the whole domain.
  virtual Bbox bbox() const = 0;

  // 0 outside the domain, else the subdomain index (>= 1) of p.
  virtual int subdomain(const Vec3& p) const = 0;

  // The first crossing of a surface patch along the segment from a to b, as
  // far as the domain can see it: a point within error_bound() of a
  // crossing, and its patch; std::nullopt when it sees none. This answer
  // alone decides whether a facet belongs to the mesh complex (its dual
  // segment is asked). Domains that find crossings between differing labels
  // (implicit, labeled, image) see none on a segment whose ends have one
  // label, and say so with crossings_follow_labels(); others (triangle
  // surfaces, through a tree of their triangles) also see open surfaces and
  // double crossings.
  virtual std::optional<SurfacePoint> intersect(const Vec3& a, const Vec3& b) const = 0;

  // Same for the ray from `origin` along `direction`, clipped to the bbox
  // (the segment query on the clipped part, by default). A zero direction
  // crosses nothing; a non-finite origin or direction throws DomainError.
  virtual std::optional<SurfacePoint> intersect_ray(const Vec3& origin,
                                                    const Vec3& direction) const;

  // True when intersect and intersect_ray see no crossing on a segment whose
  // endpoints have the same subdomain(): the mesher may then skip the query
  // for a facet whose two sides carry one label. The default, false, is right
  // for every domain (each facet's dual is asked); a domain whose crossings
  // are found between labels returns true.
  virtual bool crossings_follow_labels() const { return false; }

  // A point of surface patch `patch` near p, for the optimizers (which keep
  // surface vertices on their patch): the closest one within `reach` of p
  // where the domain can tell it. `normal` is the surface's unit normal near
  // p, or zero when unknown. The default searches the segment
  // p - reach * normal .. p + reach * normal with intersect (no normal: no
  // answer), which suits domains known only through crossings; domains with
  // a closest-point query (triangle surfaces) override it. nullopt when no
  // point of that patch is found.
  virtual std::optional<Vec3> project(const Vec3& p, int patch, const Vec3& normal,
                                      double reach) const;

  // At least about n points on the boundary, with at least one (and a few
  // when it has room for them) on every connected component of it that is
  // larger than the sampling resolution. Deterministic for a given seed (the
  // run's MeshOptions::seed): a domain may use it to vary its sample, so that
  // another seed draws another valid mesh. An empty result means the domain
  // has no boundary at that resolution (it is empty, or smaller than the
  // sampling): the mesher reports it as DomainError.
  virtual std::vector<SurfacePoint> initial_points(int n, uint64_t seed) const = 0;
  // The finest spacing of the sampling behind initial_points: parts of the
  // domain much smaller than it may be missed. 0 when the domain has no such
  // scale; the mesher quotes it when the sample is empty or flat.
  virtual double sampling_resolution() const { return 0.0; }

  // The pair of subdomains a patch separates (first < second; 0 = outside);
  // {0, 0} for an index that is no patch of this domain. Patch indices are
  // stable and documented per domain.
  virtual std::pair<int, int> patch_sides(int patch) const = 0;

  // Distance under which intersection points are accurate.
  virtual double error_bound() const = 0;

  // Corners and curves the mesher must keep (protect with weighted points).
  // The default: none, as for smooth implicit domains.
  virtual const Features& features() const;
};

// f(p) < 0 inside; for multi-function domains, a sign vector such as "+-".
// A function must be safe to call from several threads at once; a NaN result
// makes the query throw DomainError naming the point.
using ImplicitFunction = std::function<double(const Vec3&)>;
using LabelingFunction = std::function<int(const Vec3&)>;

// The region a function domain lives in: points outside it are outside the
// domain (subdomain 0) whatever the function says, and bbox() is its box.
struct BoundingSphere {
  Vec3 center;
  double radius = 1.0;
};

// Patch numbering of the three function domains below: the surface between
// subdomain labels lo < hi has index hi*(hi-1)/2 + lo + 1, i.e. the pairs in
// the order {0,1}, {0,2}, {1,2}, {0,3}, {1,3}, {2,3}, ... numbered 1, 2, 3, ...
// The index depends only on the two labels (never on sampling), and the
// implicit domain's single surface {0,1} is patch 1; patch_sides inverts it.
// Labels are limited to 0..65535 so that every index fits an int.

// The domain {p in sphere : f(p) < 0}: subdomain 1, patch 1 (between 0 and 1).
// relative_error: bisection stops when the bracket is shorter than
// relative_error * sphere radius (default 1e-3, as in the manual's examples).
// Throws DomainError for a non-positive radius or error bound, a non-finite
// centre or an empty function.
std::unique_ptr<Domain> make_implicit_domain(ImplicitFunction f, BoundingSphere sphere,
                                             double relative_error = 1e-3);

// Several functions: a point's sign vector (one '+' or '-' per function, '-'
// when f_i(p) < 0) selects its subdomain. With `sign_vectors` empty, every
// sign vector other than all '+' is a subdomain, numbered by the binary
// number it spells with '-' as a 1 bit and function i as bit i: label =
// sum of 2^i over the i with f_i(p) < 0 (two functions: "-+" is 1, "+-" is 2,
// "--" is 3). Labels are therefore fixed by the sign vector alone; at most 16
// functions. Otherwise only the listed ones are subdomains, numbered 1, 2, ...
// in list order, and every other point is outside (at most 64 functions).
// Throws DomainError for malformed sign vectors (wrong length, a character
// other than '+' or '-', a duplicate), naming the one at fault.
std::unique_ptr<Domain> make_multi_domain(std::vector<ImplicitFunction> functions,
                                          BoundingSphere sphere,
                                          std::vector<std::string> sign_vectors = {},
                                          double relative_error = 1e-3);

// A general labeling function: label(p) is p's subdomain (0 outside), in
// 0..65535; another value makes the query throw DomainError.
std::unique_ptr<Domain> make_labeled_domain(LabelingFunction label, BoundingSphere sphere,
                                            double relative_error = 1e-3);

// One part of a hybrid domain, its subdomains renumbered as label_offset + s.
struct DomainPart {
  std::shared_ptr<const Domain> domain;
  int label_offset = 0;
};

// A domain made of other domains (the manual's "Construction of a Hybrid
// Domain": an implicit sphere and a polyhedral cube). A point belongs to the
// first part, in list order, that has it inside (subdomain > 0), and takes
// that subdomain plus the part's offset; 0 when no part has it. Crossings are
// found between the hybrid's own labels (a segment whose ends have one label
// crosses nothing: crossings_follow_labels() is true), by bisection down to
// relative_error times the half-diagonal of the parts' joint box, and then
// placed on the part surface that the final bracket crosses, when a part
// sees one there. Patches are numbered from the two labels as for the
// function domains (hi*(hi-1)/2 + lo + 1). Initial points: the parts' own,
// kept where the hybrid's label changes across them. Thread-safe when the
// parts are. Throws DomainError for no part, an empty part, a negative offset
// or a relative error that is not positive and finite; a label above 65535
// at a point makes that query throw DomainError.
std::unique_ptr<Domain> make_hybrid_domain(std::vector<DomainPart> parts,
                                           double relative_error = 1e-3);

}  // namespace tessa
