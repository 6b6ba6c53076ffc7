// The voxel words of an Image (domain layer): one dispatch on the word type
// and one typed load, for the Image's own accessors and the image domain's
// loops (which dispatch once per query or per pass, not per voxel).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "tessa/image.hpp"

namespace tessa::domain {

// Calls f(T{}) with T the C++ type of the image's words.
template <class F>
decltype(auto) with_word_type(ImageWordType type, F&& f) {
  switch (type) {
    case ImageWordType::u8:
      return f(std::uint8_t{});
    case ImageWordType::i8:
      return f(std::int8_t{});
    case ImageWordType::u16:
      return f(std::uint16_t{});
    case ImageWordType::i16:
      return f(std::int16_t{});
    case ImageWordType::u32:
      return f(std::uint32_t{});
    case ImageWordType::i32:
      return f(std::int32_t{});
    case ImageWordType::u64:
      return f(std::uint64_t{});
    case ImageWordType::i64:
      return f(std::int64_t{});
    case ImageWordType::f32:
      return f(float{});
    case ImageWordType::f64:
      return f(double{});
  }
  return f(std::uint8_t{});
}

// Word v of the voxel data, as T (the data's own type).
template <class T>
T word(const std::byte* data, std::size_t v) {
  T t;
  std::memcpy(&t, data + v * sizeof(T), sizeof(T));
  return t;
}

}  // namespace tessa::domain
