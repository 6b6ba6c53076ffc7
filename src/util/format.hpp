// Numbers and points in error messages (lowest layer, used by every layer):
// the shortest decimal text that reads back to the same double, whatever the
// C locale ("0.5", "-1", "nan", "inf").
#pragma once

#include <charconv>
#include <string>

#include "tessa/vec3.hpp"

namespace tessa::util {

inline std::string format_number(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// "(x, y, z)".
inline std::string format_point(const Vec3& p) {
  // Built by appending: GCC 12's -Wrestrict misfires on "literal" + string&&.
  std::string text = "(";
  text.append(format_number(p.x)).append(", ");
  text.append(format_number(p.y)).append(", ");
  text.append(format_number(p.z)).append(")");
  return text;
}

}  // namespace tessa::util
