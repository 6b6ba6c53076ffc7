// The hybrid domain (domain layer): parts of any kind, the first part that has
// a point inside labelling it. Crossings are bracketed on the hybrid's labels
// and then placed on the part surface the bracket crosses (make_hybrid_domain
// in include/tessa/domain.hpp says what it answers).
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "domain/labeled_domain.hpp"
#include "tessa/domain.hpp"
#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa {

namespace {

class HybridDomain final : public Domain {
 public:
  HybridDomain(std::vector<DomainPart> parts, double relative_error) : parts_(std::move(parts)) {
    if (parts_.empty()) throw DomainError("a hybrid domain needs at least one part");
    if (!(relative_error > 0) || !std::isfinite(relative_error))
      throw DomainError("a hybrid domain's relative error must be positive and finite, not " +
                        util::format_number(relative_error));
    for (size_t k = 0; k < parts_.size(); ++k) {
      if (!parts_[k].domain)
        throw DomainError("part " + std::to_string(k + 1) + " of the hybrid domain is empty");
      if (parts_[k].label_offset < 0)
        throw DomainError("part " + std::to_string(k + 1) +
                          " of the hybrid domain has a negative label offset " +
                          std::to_string(parts_[k].label_offset));
      const Bbox b = parts_[k].domain->bbox();
      if (k == 0) box_ = b;
      for (int i = 0; i < 3; ++i) {
        box_.min[i] = std::min(box_.min[i], b.min[i]);
        box_.max[i] = std::max(box_.max[i], b.max[i]);
      }
      resolution_ = std::max(resolution_, parts_[k].domain->sampling_resolution());
    }
    error_bound_ = relative_error * 0.5 * norm(box_.max - box_.min);
  }

  Bbox bbox() const override { return box_; }

  int subdomain(const Vec3& p) const override {
    for (size_t k = 0; k < parts_.size(); ++k) {
      const int s = parts_[k].domain->subdomain(p);
      if (s <= 0) continue;
      const long label = long(s) + parts_[k].label_offset;
      if (label > domain::kMaxLabel)
        throw DomainError("the hybrid domain's label " + std::to_string(label) + " at " +
                          util::format_point(p) + " is above " + std::to_string(domain::kMaxLabel) +
                          " (part " + std::to_string(k + 1) + "'s subdomain " + std::to_string(s) +
                          " plus its offset)");
      return int(label);
    }
    return 0;
  }

  bool crossings_follow_labels() const override { return true; }

  std::optional<SurfacePoint> intersect(const Vec3& a, const Vec3& b) const override {
    if (!is_finite(a) || !is_finite(b))
      throw DomainError("segment query with a non-finite end " + util::format_point(a) + " - " +
                        util::format_point(b));
    const int la = subdomain(a);
    int lq = subdomain(b);
    if (la == lq) return std::nullopt;
    Vec3 p = a, q = b;
    while (norm(q - p) > error_bound_) {
      const Vec3 m = 0.5 * (p + q);
      if (m == p || m == q) break;
      const int lm = subdomain(m);
      if (lm == la) {
        p = m;
      } else {
        q = m;
        lq = lm;
      }
    }
    SurfacePoint out{0.5 * (p + q), domain::patch_index(la, lq)};
    // The part whose inside changes across the bracket owns the surface
    // there: its own crossing is more accurate than the bracket's middle.
    for (const DomainPart& part : parts_) {
      if (part.domain->subdomain(p) == part.domain->subdomain(q)) continue;
      if (const auto s = part.domain->intersect(p, q)) out.point = s->point;
      break;
    }
    return out;
  }

  std::vector<SurfacePoint> initial_points(int n, uint64_t seed) const override {
    std::vector<SurfacePoint> out;
    for (const DomainPart& part : parts_) {
      const double reach = 4 * std::max(error_bound_, part.domain->error_bound());
      for (const SurfacePoint& s : part.domain->initial_points(n, seed)) {
        // Kept where the hybrid's label changes across the point: a part's
        // surface inside an earlier part is no surface of the hybrid.
        for (int axis = 0; axis < 3; ++axis) {
          Vec3 d{};
          d[axis] = reach;
          const int l1 = subdomain(s.point - d), l2 = subdomain(s.point + d);
          if (l1 == l2) continue;
          out.push_back({s.point, domain::patch_index(l1, l2)});
          break;
        }
      }
    }
    return out;
  }

  double sampling_resolution() const override { return resolution_; }
  std::pair<int, int> patch_sides(int patch) const override { return domain::patch_labels(patch); }
  double error_bound() const override { return error_bound_; }

 private:
  std::vector<DomainPart> parts_;
  Bbox box_{};
  double error_bound_ = 0, resolution_ = 0;
};

}  // namespace

std::unique_ptr<Domain> make_hybrid_domain(std::vector<DomainPart> parts, double relative_error) {
  return std::make_unique<HybridDomain>(std::move(parts), relative_error);
}

}  // namespace tessa
