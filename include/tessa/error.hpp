// Errors thrown by the Tessa library. The library never aborts or exits: bad
// input, bad criteria, domain failures and exhausted limits are reported as
// exceptions whose message names the file, line, parameter or element at fault.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace tessa {

// Base class of every error the library throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Unusable input: unreadable or malformed file, non-finite or out-of-range
// coordinates, degenerate point sets.
class InputError : public Error {
 public:
  using Error::Error;
};

// Nonsensical meshing criteria or options (a non-positive size, a NaN bound,
// a parameter out of its range, a criterion the domain gives no meaning).
// field() names the parameter as the library spells it: a field of
// MeshCriteria ("facet_size", "cell_radius_edge_ratio", "edge_size", ...) or
// of MeshOptions ("time_limit", "odt.convergence", "perturb.sliver_bound",
// ...); problem() says what is wrong with it; what() is the two joined by a
// space. Front ends print the field in their own spelling (the CLI names its
// flag). A sizing function's bad value has no field.
class CriteriaError : public Error {
 public:
  CriteriaError(std::string field, const std::string& problem)
      : Error(field + " " + problem), field_(std::move(field)), problem_(problem) {}
  explicit CriteriaError(const std::string& message) : Error(message), problem_(message) {}
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_, problem_;
};

// The domain oracle failed (NaN from a function, empty domain, ...).
class DomainError : public Error {
 public:
  using Error::Error;
};

// A bound (max vertices, time limit, memory) was reached where the caller asked
// for an error rather than a partial result.
class LimitError : public Error {
 public:
  using Error::Error;
};

// A broken internal invariant: a bug in Tessa. The message says what failed.
class InternalError : public Error {
 public:
  using Error::Error;
};

}  // namespace tessa
