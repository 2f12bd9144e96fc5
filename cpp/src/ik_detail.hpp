// Private helpers shared by the IK, the joint path and the evaluator.
#pragma once

#include <string>

#include "lu6.hpp"
#include "tetraj/ik.hpp"
#include "tetraj/joint_path.hpp"
#include "tetraj/types.hpp"

namespace tetraj::detail {

/// [p_target - p; rotation vector of R_target R^T], base frame.
Vector6 pose_error(const Pose& target, const Pose& current);

/// The outcome of refine_ik() (IkResult without q, which is refined in place).
struct IkStatus {
  double residual = 0.0;  ///< |position error| + |rotation error| at q
  int iterations = 0;
  bool converged = false;
};

/// The full-pose IK of a 6-joint robot in place: q from the seed it holds to the solution (damped
/// Newton, as solve_ik(), to `tolerance` instead of options.tolerance), J the Jacobian at the returned q
/// (its last FK gives it), without heap allocation once q and J have their sizes. The caller checks that
/// the robot has 6 joints and q 6 values.
IkStatus refine_ik(RobotSolver& solver, const Pose& target, VectorX& q, const IkOptions& options,
                   double tolerance, Matrix6X& J);
/// solve_ik() that also returns the Jacobian at the returned q (computed by its last FK anyway).
IkResult solve_ik_with_jacobian(RobotSolver& solver, const Pose& target, const VectorX& seed,
                                const IkOptions& options, Matrix6X& J);
/// d^3/dt^3 of the tool position and d^2/dt^2 of the tool's angular velocity of a revolute chain at
/// joint rates qd, qdd and qddd = 0, from its Jacobian J (tool point, base frame) alone; J qddd + this is
/// the full value. *accel (when given) gets [p''; w'] = J qdd + Jdot qd.
Vector6 twist_jerk_bias(const Matrix6X& J, const VectorX& qd, const VectorX& qdd, Vector6* accel = nullptr);
/// Jdot(q, qd) qd = [p''; w'] at qdd = 0 (twist_jerk_bias()'s *accel, without the jerk terms).
Vector6 twist_accel_bias(const Matrix6X& J, const Vector6& qd);
/// g' = J^-1 [P'; w'] and g'' = J^-1 ([P''; w''] - Jdot g' g') at a configuration of a 6-joint robot
/// whose Jacobian J and its factors lu are known (no allocation).
void joint_rates_at(const Matrix6X& J, const Lu6& lu, const PathSample& sample, Vector6& dq, Vector6& ddq);
/// joint_rates_at() into the caller's vectors (sized once), and g''' into *dddq when given.
void joint_rates_into(const Matrix6X& J, const Lu6& lu, const PathSample& sample, VectorX& dq, VectorX& ddq,
                      VectorX* dddq);
/// joint_derivatives() at a configuration whose Jacobian J is already known (no SVD); g''' only when
/// with_jerk (dddq is left empty otherwise).
JointDerivatives joint_derivatives_at(const Matrix6X& J, const PathSample& sample, bool with_jerk = true);
/// sigma_min of a 6 x 6 Jacobian: 1 / sigma_max(J^-1) (an SVD when J is too close to singular for its LU),
/// from J's LU when it is known.
double smallest_singular_value(const Lu6& lu, const Matrix6X& J);
double smallest_singular_value(const Matrix6X& J);
/// A node the grid refuses (JointPath::diagnose()) and leaves without coefficients or table rows: its
/// sigma_min below IkOptions::singular_tol or not a number, or g', g'' not finite. One rule for the IK
/// grid and the redundant flow.
inline bool singular_node(const JointPathNode& node, const IkOptions& opt) {
  return !(node.sigma_min >= opt.singular_tol) || !node.dq.allFinite() || !node.ddq.allFinite();
}
/// The structured coefficients of a node from its q, g', g'': c = G(q), a = M g', b = M g'' + C(q, g') g'
/// (RobotSolver::path_terms).
void structured_coefficients(RobotSolver& solver, JointPathNode& node);

}  // namespace tetraj::detail
