// The Image type (domain layer: the domains read it, the readers in src/io
// fill it): its word types, voxel access and world mapping. See include/tessa/image.hpp.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "domain/image_bytes.hpp"
#include "domain/image_words.hpp"
#include "tessa/error.hpp"
#include "tessa/image.hpp"

namespace tessa {

std::size_t word_size(ImageWordType type) {
  switch (type) {
    case ImageWordType::u8:
    case ImageWordType::i8:
      return 1;
    case ImageWordType::u16:
    case ImageWordType::i16:
      return 2;
    case ImageWordType::u32:
    case ImageWordType::i32:
    case ImageWordType::f32:
      return 4;
    case ImageWordType::u64:
    case ImageWordType::i64:
    case ImageWordType::f64:
      return 8;
  }
  return 1;
}

const char* word_type_name(ImageWordType type) {
  switch (type) {
    case ImageWordType::u8:
      return "uint8";
    case ImageWordType::i8:
      return "int8";
    case ImageWordType::u16:
      return "uint16";
    case ImageWordType::i16:
      return "int16";
    case ImageWordType::u32:
      return "uint32";
    case ImageWordType::i32:
      return "int32";
    case ImageWordType::u64:
      return "uint64";
    case ImageWordType::i64:
      return "int64";
    case ImageWordType::f32:
      return "float32";
    case ImageWordType::f64:
      return "float64";
  }
  return "unknown";
}

bool is_integer(ImageWordType type) {
  return type != ImageWordType::f32 && type != ImageWordType::f64;
}

Image::Image(std::array<std::size_t, 3> dims, ImageWordType type, std::size_t max_bytes)
    : dims_(dims), type_(type) {
  data_.resize(domain::checked_image_bytes(dims, type, max_bytes, "image"));
}

namespace {

// v rounded to nearest and clamped to T's range (NaN: 0).
template <class T>
T to_integer(double v) {
  if (std::isnan(v)) return 0;
  const double r = std::round(v);
  // The bounds as doubles: lo exactly, hi + 1 exactly (a power of two).
  const double lo = double(std::numeric_limits<T>::min());
  const double hi_plus_one = 2.0 * double(std::numeric_limits<T>::max() / 2 + 1);
  if (r <= lo) return std::numeric_limits<T>::min();
  if (r >= hi_plus_one) return std::numeric_limits<T>::max();
  return T(r);
}

}  // namespace

double Image::value(std::size_t voxel) const {
  return domain::with_word_type(type_, [&](auto t) {
    return static_cast<double>(domain::word<decltype(t)>(data_.data(), voxel));
  });
}

void Image::set(std::size_t voxel, double v) {
  domain::with_word_type(type_, [&](auto t) {
    using T = decltype(t);
    T x;
    if constexpr (std::is_integral_v<T>) {
      x = to_integer<T>(v);
    } else if constexpr (std::is_same_v<T, float>) {
      // Beyond float's range: the infinity IEEE conversion would give (the
      // cast itself is undefined there).
      const double big = double(std::numeric_limits<float>::max());
      x = v > big    ? std::numeric_limits<float>::infinity()
          : v < -big ? -std::numeric_limits<float>::infinity()
                     : float(v);
    } else {
      x = v;
    }
    std::memcpy(data_.data() + voxel * sizeof(T), &x, sizeof(T));
  });
}

Vec3 Image::world(double i, double j, double k) const {
  const Vec3 a{i * spacing.x, j * spacing.y, k * spacing.z};
  const auto& d = direction;
  return origin + Vec3{d[0] * a.x + d[1] * a.y + d[2] * a.z, d[3] * a.x + d[4] * a.y + d[5] * a.z,
                       d[6] * a.x + d[7] * a.y + d[8] * a.z};
}

}  // namespace tessa

namespace tessa::domain {

std::size_t checked_image_bytes(const std::array<std::size_t, 3>& dims, ImageWordType type,
                                std::size_t max_bytes, const std::string& context) {
  const std::string shape = std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                            std::to_string(dims[2]) + " voxels of " + word_type_name(type);
  if (dims[0] == 0 || dims[1] == 0 || dims[2] == 0) {
    throw InputError(context + ": a dimension is 0 (" + shape + ")");
  }
  std::size_t bytes = word_size(type);
  for (const std::size_t d : dims) {
    if (bytes > std::numeric_limits<std::size_t>::max() / d) {
      throw InputError(context + ": the image is too large (" + shape + ")");
    }
    bytes *= d;
  }
  if (bytes > max_bytes) {
    throw InputError(context + ": the image needs " + std::to_string(bytes) + " bytes (" + shape +
                     "), more than the limit of " + std::to_string(max_bytes));
  }
  return bytes;
}

}  // namespace tessa::domain
