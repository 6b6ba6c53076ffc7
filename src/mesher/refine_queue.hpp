// The refinement queues (mesher layer): bad elements, largest first, coarsely.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tessa::mesher {

struct RefineEntry {
  double priority;   // squared radius
  uint32_t id;       // a FacetSlot's packed value for facets, a TetId for cells
  uint32_t version;  // the tetrahedron's version when queued: a stale entry is skipped
  bool forced;       // refine even if the criteria hold (encroached, topology)
};

// Largest-first queue, coarsely: entries go to a bucket by the binary
// logarithm of their priority in steps of 1/16, and each bucket is a stack.
// Push and pop are O(1) (a binary heap's comparisons took a tenth of the
// run), and the last element pushed to a bucket, usually in the region just
// refined, comes out first: its memory is still in cache. Forced entries
// come before every bucket.
class BucketQueue {
 public:
  void push(const RefineEntry& e) {
    ++size_;
    if (e.forced) {
      forced_.push_back(e);
      return;
    }
    int exponent;
    const double m = std::frexp(e.priority, &exponent);  // priority = m * 2^exponent, m in [0.5, 1)
    const int b = std::clamp((exponent + 200) * 16 + int((m - 0.5) * 32.0), 0, kBuckets - 1);
    if (size_t(b) >= buckets_.size()) buckets_.resize(size_t(b) + 1);
    buckets_[b].push_back(e);
    top_ = std::max(top_, b);
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  RefineEntry pop() {
    --size_;
    if (!forced_.empty()) {
      const RefineEntry e = forced_.back();
      forced_.pop_back();
      return e;
    }
    while (buckets_[top_].empty()) --top_;
    const RefineEntry e = buckets_[top_].back();
    buckets_[top_].pop_back();
    return e;
  }

 private:
  static constexpr int kBuckets = 600 * 16;        // exponents -200 .. 400
  std::vector<std::vector<RefineEntry>> buckets_;  // grown up to the highest bucket used
  std::vector<RefineEntry> forced_;
  int top_ = -1;  // highest bucket that may be non-empty
  size_t size_ = 0;
};

}  // namespace tessa::mesher
