// How the path's and the IK's messages print vectors and computed numbers (internal), on check.hpp's
// num(): what check.hpp's vocabulary lacks for geometry (it holds no Eigen types).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "check.hpp"
#include "tetraj/segment.hpp"
#include "tetraj/types.hpp"

namespace tetraj::detail {

inline constexpr double kPi = 3.14159265358979323846;

/// A vector as "[a, b, ...]" of num(v_i, digits): a computed point or configuration at kOptionDigits,
/// one the caller gave (a seed, a rest posture) with digits = 0, exactly.
template <class Derived>
std::string vec(const Eigen::MatrixBase<Derived>& v, int digits = kOptionDigits) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + num(v(i), digits);
  return out + "]";
}

/// A computed number next to one it must be told apart from (a need beside the length it exceeds, the
/// largest radius beside the one refused): kOptionDigits, or more until the two texts differ.
inline std::string num_apart(double v, const std::string& other) {
  for (int digits = kOptionDigits; digits < 17; ++digits)
    if (num(v, digits) != other) return num(v, digits);
  return num(v);
}

/// Refuses a joint that !accepted(j) between segments j.index and j.index + 1 of a list (path.cpp): the
/// field is `list` + "[j.index + 1]" (e.g. "Path.segments[2]"), the message gives the gap or the turn.
[[noreturn]] void refuse_joint(const std::vector<std::shared_ptr<const Segment>>& segments,
                               const SegmentJoint& j, const std::string& list);

}  // namespace tetraj::detail
