// A flat hash map from facet slots (triangulation::FacetSlot, 4 * tet +
// facet) to the facet's surface data (mesher layer). Open addressing with linear probing and
// backward-shift deletion: one array, no allocation per entry; the facets of
// the restricted complex are a few percent of all facets, so the table stays
// small and in cache where a node-based map took a tenth of the run.
#pragma once

#include <cstdint>
#include <vector>

#include "tessa/vec3.hpp"
#include "triangulation/triangulation.hpp"

namespace tessa::mesher {

struct FacetInfo {
  Vec3 center;  // surface centre: where the facet's dual crosses the boundary
  int patch;
};

class FacetMap {
 public:
  using FacetSlot = triangulation::FacetSlot;
  static constexpr uint32_t kEmpty = FacetSlot::kNone;  // a packed slot never is

  FacetMap() : slots_(64) {}

  size_t size() const { return size_; }
  void clear() {
    for (auto& s : slots_) s.key = kEmpty;
    size_ = 0;
  }

  // The entry of `key`, or nullptr.
  const FacetInfo* find(FacetSlot slot) const {
    const uint32_t key = slot.packed;
    for (size_t i = home(key);; i = (i + 1) & mask()) {
      if (slots_[i].key == key) return &slots_[i].value;
      if (slots_[i].key == kEmpty) return nullptr;
    }
  }

  void set(FacetSlot slot, const FacetInfo& value) {
    const uint32_t key = slot.packed;
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (size_t i = home(key);; i = (i + 1) & mask()) {
      if (slots_[i].key == key) {
        slots_[i].value = value;
        return;
      }
      if (slots_[i].key == kEmpty) {
        slots_[i] = {key, value};
        ++size_;
        return;
      }
    }
  }

  void erase(FacetSlot slot) {
    const uint32_t key = slot.packed;
    size_t i = home(key);
    while (slots_[i].key != key) {
      if (slots_[i].key == kEmpty) return;
      i = (i + 1) & mask();
    }
    // Backward shift: move later entries of the probe run into the hole when
    // their home position allows it, so that no tombstones are needed.
    for (size_t j = (i + 1) & mask();; j = (j + 1) & mask()) {
      if (slots_[j].key == kEmpty) break;
      const size_t h = home(slots_[j].key);
      // Entry j may move to i when i lies cyclically in [h, j).
      if (((j - h) & mask()) >= ((j - i) & mask())) {
        slots_[i] = slots_[j];
        i = j;
      }
    }
    slots_[i].key = kEmpty;
    --size_;
  }

  // Calls f(slot, value) for every entry, in table order.
  template <class F>
  void for_each(F&& f) const {
    for (const auto& s : slots_)
      if (s.key != kEmpty) f(FacetSlot::from_packed(s.key), s.value);
  }

 private:
  struct Slot {
    uint32_t key = kEmpty;
    FacetInfo value{};
  };
  size_t mask() const { return slots_.size() - 1; }
  size_t home(uint32_t key) const {
    return size_t((uint64_t(key) * 0x9E3779B97F4A7C15ull) >> 32) & mask();
  }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    size_ = 0;
    for (const auto& s : old)
      if (s.key != kEmpty) set(FacetSlot::from_packed(s.key), s.value);
  }

  std::vector<Slot> slots_;
  size_t size_ = 0;
};

}  // namespace tessa::mesher
