// Private helpers shared by the IK and the evaluator.
#pragma once

#include <string>

#include "tetraj/types.hpp"

namespace tetraj::detail {

/// [p_target - p; rotation vector of R_target R^T], base frame.
Vector6 pose_error(const Pose& target, const Pose& current);
std::string fmt_vec(const VectorX& v);

}  // namespace tetraj::detail
