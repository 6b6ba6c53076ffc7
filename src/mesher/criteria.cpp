// Sizing fields: constants, functions and per-index tables (mesher layer). The
// criteria are checked by the pipeline (src/pipeline/checks.cpp).
#include <cmath>
#include <string>

#include "tessa/criteria.hpp"
#include "tessa/error.hpp"

namespace tessa {

Sizing::Sizing(double constant) : kind_(Kind::constant), value_(constant) {}
Sizing::Sizing(SizingFunction f) : kind_(f ? Kind::function : Kind::unset), f_(std::move(f)) {}

Sizing Sizing::per_index(std::map<int, double> table, double fallback) {
  Sizing s;
  s.kind_ = Kind::table;
  s.value_ = fallback;
  s.table_ = std::make_shared<const std::map<int, double>>(std::move(table));
  return s;
}

std::vector<double> Sizing::known_values() const {
  std::vector<double> v;
  if (kind_ == Kind::constant || kind_ == Kind::table) v.push_back(value_);
  if (kind_ == Kind::table)
    for (const auto& [index, value] : *table_) v.push_back(value);
  return v;
}

double Sizing::operator()(const Vec3& p, int dim, int index) const {
  switch (kind_) {
    case Kind::unset:
      return INFINITY;
    case Kind::constant:
      return value_;
    case Kind::table: {
      const auto it = table_->find(index);
      return it == table_->end() ? value_ : it->second;
    }
    case Kind::function: {
      const double v = f_(p, dim, index);
      if (!(v > 0))  // also catches NaN
        throw CriteriaError("sizing function returned " + std::to_string(v) + " at (" +
                            std::to_string(p.x) + ", " + std::to_string(p.y) + ", " +
                            std::to_string(p.z) + "): sizes must be positive");
      return v;
    }
  }
  return INFINITY;
}

}  // namespace tessa
