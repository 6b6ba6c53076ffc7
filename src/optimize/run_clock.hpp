// Time limit and cancellation of an optimizer run (optimize layer).
#pragma once

#include <chrono>
#include <cstddef>

#include "tessa/mesh.hpp"
#include "tessa/options.hpp"

namespace tessa::optimize {

class RunClock {
 public:
  explicit RunClock(double time_limit)
      : limit_(time_limit), start_(std::chrono::steady_clock::now()) {}

  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  // Called once per unit of work: true when the run must stop, with `why`
  // set (time limit, or the progress callback cancelled). Looks at the clock
  // at the first call and every 16 calls after it, or at every call with
  // `now` (a limit already spent stops the run before any work).
  bool tick(const ProgressCallback& progress, const char* stage, size_t vertices, OptimizeStop& why,
            bool now = false) {
    const size_t n = calls_++;
    if (!now && (n & 15) != 0) return false;
    if (limit_ > 0 && seconds() > limit_) {
      why = OptimizeStop::time_limit;
      return true;
    }
    if (progress && (now || (n & 255) == 0) && !progress(stage, vertices, -1.0)) {
      why = OptimizeStop::cancelled;
      return true;
    }
    return false;
  }

 private:
  double limit_;
  std::chrono::steady_clock::time_point start_;
  size_t calls_ = 0;
};

}  // namespace tessa::optimize
