// Private helpers shared by the IK and the evaluator.
#pragma once

#include <string>

#include "tetraj/types.hpp"

namespace tetraj::detail {

/// [p_target - p; rotation vector of R_target R^T], base frame.
Vector6 pose_error(const Pose& target, const Pose& current);
std::string fmt_vec(const VectorX& v);

}  // namespace tetraj::detail

#include "tetraj/joint_path.hpp"

namespace tetraj::detail {

/// solve_ik() that also returns the Jacobian at the returned q (computed by its last FK anyway).
IkResult solve_ik_with_jacobian(RobotSolver& solver, const Pose& target, const VectorX& seed,
                                const IkOptions& options, Matrix6X& J);
/// d^3/dt^3 of the tool position and d^2/dt^2 of the tool's angular velocity of a revolute chain at
/// joint rates qd, qdd and qddd = 0, from its Jacobian J (tool point, base frame) alone; J qddd + this is
/// the full value. *accel (when given) gets [p''; w'] = J qdd + Jdot qd.
Vector6 twist_jerk_bias(const Matrix6X& J, const VectorX& qd, const VectorX& qdd, Vector6* accel = nullptr);
/// joint_derivatives() at a configuration whose Jacobian J is already known (no SVD); g''' only when
/// with_jerk (dddq is left empty otherwise).
JointDerivatives joint_derivatives_at(const Matrix6X& J, const PathSample& sample, bool with_jerk = true);
/// sigma_min of a 6 x 6 Jacobian: 1 / sigma_max(J^-1) (an SVD when J is too close to singular for its LU).
double smallest_singular_value(const Matrix6X& J);
/// The structured coefficients of a node from its q, g', g'': c = G(q), a = M g', b = M g'' + C(q, g') g'
/// (three RNEA calls).
void structured_coefficients(RobotSolver& solver, JointPathNode& node);

}  // namespace tetraj::detail
