// The task, the secondary objective and the flow of a redundant robot (docs/redundancy.md), shared by
// the grid (redundant_path.cpp) and direct mode (problem.cpp); the task matrix's derivatives along the
// motion and the manipulability gradient in flow_kinematics.cpp.
#pragma once

#include "tetraj/joint_path.hpp"

namespace tetraj::detail {

/// IkOptions' task and secondary objective resolved for one robot.
struct Task {
  int n = 0;                    ///< joints
  int m = 6;                    ///< task dimension: 6 ("pose") or 5 ("tool_axis")
  bool axis = false;            ///< "tool_axis": the rotation about the tool z axis is free
  double gain = 0.0;            ///< k [1/m] (0 for "none")
  bool manipulability = false;  ///< z = k grad w(q), w = sqrt(det(A A^T)); else the quadratic z below
  VectorX weight;               ///< W (diagonal)
  VectorX centre;               ///< c [rad]
};

/// Whether IkOptions ask for the flow (anything but the 6-D pose on 6 joints).
inline bool uses_flow(int n, const IkOptions& opt) { return !(n == 6 && opt.task == IkTask::pose); }

/// Checks the task options against the robot (InputError "IkOptions.<field>").
void validate_task(const RobotModel& robot, const IkOptions& opt);

/// The task of `opt` for `robot`; the rest posture defaults to `start`.
Task make_task(const RobotModel& robot, const IkOptions& opt, const VectorX& start);

/// The task at one configuration: FK, the Jacobian, the task matrix A (m x n), the task error e to
/// `target` (m) and its size |e_p| + the rotation (or tool-axis) angle [m + rad].
struct TaskFrame {
  Pose pose;
  Matrix6X J;
  MatrixX A;
  VectorX e;
  double residual = 0.0;
  Vector3 b1, b2;  ///< tool x and y axes (base frame): the rows of the axis task
};
void task_frame(RobotSolver& solver, const Task& task, const VectorX& q, const Pose& target, TaskFrame& f);

/// Damped minimum-norm Newton from q0 onto the task at `target` (moves q across the task only, to first
/// order: the null-space motion of the flow is kept). f holds the frame at the returned q.
IkResult project_to_task(RobotSolver& solver, const Task& task, const Pose& target, const VectorX& q0,
                         const IkOptions& opt, TaskFrame& f);

/// g' = A^+ r + (I - A^+ A) z(q) at q (f: task_frame at q) and, up to `order` (1, 2 or 3), its exact
/// derivatives along the path g'' and g''' (the KKT system of min |g' - z|^2 subject to A g' = r
/// differentiated once and twice along s; docs/redundancy.md). sigma_min: the smallest singular value
/// of A when with_sigma, else NaN.
JointDerivatives flow(const Task& task, const VectorX& q, const TaskFrame& f, const PathSample& sample,
                      int order, bool with_sigma);

/// dA/ds and d^2A/ds^2 along the motion q' = v, q'' = a (A1 depends on v only), and the tool axes'
/// db1/ds, d^2b1/ds^2, db2/ds, d^2b2/ds^2 (what the "tool_axis" task rate r = [P'; b1.w'; b2.w']
/// needs), from the Jacobian's own columns (flow_kinematics.cpp).
struct TaskDerivatives {
  MatrixX A1, A2;
  Vector3 b1_1, b1_2, b2_1, b2_2;
};
TaskDerivatives task_derivatives(const Task& task, const TaskFrame& f, const VectorX& v, const VectorX& a);

/// The manipulability w = sqrt(det(A A^T)) at q and z = k grad w with, up to `order` (0, 1, 2; the
/// rest 0), dz/ds (needs v) and d^2z/ds^2 (needs v and a) along the motion q' = v, q'' = a.
struct ObjectiveJet {
  double value = 0.0;
  VectorX z, z1, z2;
};
ObjectiveJet manipulability_gradient(const Task& task, const TaskFrame& f, const VectorX& v, const VectorX& a,
                                     int order);

}  // namespace tetraj::detail
