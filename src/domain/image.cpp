// The Image type (domain layer: the domains read it, the readers in src/io
// fill it): its word types, voxel access and world mapping. See include/tessa/image.hpp.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "domain/image_bytes.hpp"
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

template <class T>
T load(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class T>
void store(std::byte* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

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
  const std::byte* p = data_.data() + voxel * word_size(type_);
  switch (type_) {
    case ImageWordType::u8:
      return load<std::uint8_t>(p);
    case ImageWordType::i8:
      return load<std::int8_t>(p);
    case ImageWordType::u16:
      return load<std::uint16_t>(p);
    case ImageWordType::i16:
      return load<std::int16_t>(p);
    case ImageWordType::u32:
      return load<std::uint32_t>(p);
    case ImageWordType::i32:
      return load<std::int32_t>(p);
    case ImageWordType::u64:
      return double(load<std::uint64_t>(p));
    case ImageWordType::i64:
      return double(load<std::int64_t>(p));
    case ImageWordType::f32:
      return load<float>(p);
    case ImageWordType::f64:
      return load<double>(p);
  }
  return 0;
}

void Image::set(std::size_t voxel, double v) {
  std::byte* p = data_.data() + voxel * word_size(type_);
  switch (type_) {
    case ImageWordType::u8:
      return store(p, to_integer<std::uint8_t>(v));
    case ImageWordType::i8:
      return store(p, to_integer<std::int8_t>(v));
    case ImageWordType::u16:
      return store(p, to_integer<std::uint16_t>(v));
    case ImageWordType::i16:
      return store(p, to_integer<std::int16_t>(v));
    case ImageWordType::u32:
      return store(p, to_integer<std::uint32_t>(v));
    case ImageWordType::i32:
      return store(p, to_integer<std::int32_t>(v));
    case ImageWordType::u64:
      return store(p, to_integer<std::uint64_t>(v));
    case ImageWordType::i64:
      return store(p, to_integer<std::int64_t>(v));
    case ImageWordType::f32:
      // Beyond float's range: the infinity IEEE conversion would give (the
      // cast itself is undefined there).
      if (v > double(std::numeric_limits<float>::max())) {
        return store(p, std::numeric_limits<float>::infinity());
      }
      if (v < -double(std::numeric_limits<float>::max())) {
        return store(p, -std::numeric_limits<float>::infinity());
      }
      return store(p, float(v));
    case ImageWordType::f64:
      return store(p, v);
  }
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
