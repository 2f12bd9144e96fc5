// How the path's messages print geometry (internal): points and computed numbers on check.hpp's num().
#pragma once

#include <string>

#include "check.hpp"
#include "tetraj/types.hpp"

namespace tetraj::detail {

inline constexpr double kPi = 3.14159265358979323846;

/// A computed point, "[x, y, z]" at kMessageDigits (a point the caller gave: format_vector(), exact).
inline std::string vec(const Vector3& v) {
  return "[" + num(v.x(), kMessageDigits) + ", " + num(v.y(), kMessageDigits) + ", " +
         num(v.z(), kMessageDigits) + "]";
}

/// A computed number next to one it must be told apart from (a need beside the length it exceeds, the
/// largest radius beside the one refused): kMessageDigits, or more until the two texts differ.
inline std::string num_apart(double v, const std::string& other) {
  for (int digits = kMessageDigits; digits < 17; ++digits)
    if (num(v, digits) != other) return num(v, digits);
  return num(v);
}

}  // namespace tetraj::detail
