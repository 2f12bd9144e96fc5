/// @file robot.hpp
/// Serial robot model from modified D-H parameters, and a per-thread kinematics/dynamics solver.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tetraj/types.hpp"

namespace tetraj {

/// One modified (Craig) D-H row. Link frame i is reached from frame i-1 by
/// RotX(alpha) * TransX(a) * RotZ(q_i + theta_offset) * TransZ(d).
struct DhRow {
  double alpha = 0.0;         ///< alpha_{i-1} [rad]
  double a = 0.0;             ///< a_{i-1} [m]
  double d = 0.0;             ///< d_i [m]
  double theta_offset = 0.0;  ///< constant added to q_i [rad]
};

/// One revolute joint of a serial chain in general form (as in URDF): link frame i is reached from
/// link frame i-1 (the base for i = 0) by the fixed transform `origin`, then a rotation by q_i about
/// `axis`: T_i = T_{i-1} * origin * Rot(axis, q_i). At q_i = 0 link frame i is the joint frame.
struct JointFrame {
  Pose origin;  ///< joint frame i in link frame i-1 (URDF <origin>, fixed joints folded in)
  Vector3 axis = Vector3::UnitZ();  ///< unit rotation axis in joint frame i (URDF <axis>)
};

/// Mass properties of link i, expressed in link frame i.
struct LinkInertia {
  double mass = 0.0;                  ///< [kg], >= 0
  Vector3 com = Vector3::Zero();      ///< centre of mass in frame i [m]
  Matrix3 inertia = Matrix3::Zero();  ///< inertia about the centre of mass, frame i axes [kg m^2]
};

/// Limits and friction of joint i.
struct JointLimits {
  double qd_max = std::numeric_limits<double>::infinity();   ///< |qd| bound [rad/s], > 0
  double qdd_max = std::numeric_limits<double>::infinity();  ///< |qdd| bound [rad/s^2], > 0
  double tau_max = std::numeric_limits<double>::infinity();  ///< |tau| bound [N m], > 0
  double viscous = 0.0;                                      ///< viscous friction mu_i [N m s/rad], >= 0
  double q_min = -std::numeric_limits<double>::infinity();   ///< position limit [rad]
  double q_max = std::numeric_limits<double>::infinity();    ///< position limit [rad]
  /// |q'''| bound [rad/s^3], > 0; +inf (the default): no jerk limit on this joint. The evaluation
  /// checks joint jerk only when some joint has a finite one (see Problem::quantities()).
  double jerk_max = std::numeric_limits<double>::infinity();
};

/// Everything that defines a robot. Plain values; validated by RobotModel.
/// The kinematics come from exactly one of `dh` (modified D-H rows) and `frames` (general joints,
/// e.g. from robot_from_urdf in urdf.hpp); the other stays empty.
struct RobotSpec {
  std::string name = "robot";
  std::vector<DhRow> dh;             ///< n rows, or empty when `frames` is used
  std::vector<LinkInertia> links;    ///< n links (link i moves with joint i)
  std::vector<JointLimits> joints;   ///< n joints
  Vector3 gravity{0.0, 0.0, -9.81};  ///< gravity acceleration in the base frame [m/s^2]
  Pose tool;                         ///< tool frame in the last link frame (identity: frame n origin)
  std::vector<JointFrame> frames;    ///< n general joints, or empty when `dh` is used
  /// A rigid payload carried by the tool (a spindle, a torch): mass, centre of mass and inertia about it,
  /// all in the TOOL frame (not the link frame). Mass 0 (the default): none. The model composes it onto
  /// the last link (KDL RigidBodyInertia: links[n-1] + tool * payload); links[n-1] itself is unchanged.
  LinkInertia payload;

  /// Number of joints: the size of whichever of dh / frames is used.
  int dof() const { return static_cast<int>(dh.empty() ? frames.size() : dh.size()); }
};

/// Immutable, validated robot model. Cheap to copy (shares the spec).
class RobotModel {
 public:
  /// @throws InputError naming the field, value and expectation.
  explicit RobotModel(RobotSpec spec);
  int dof() const { return spec_->dof(); }
  const RobotSpec& spec() const { return *spec_; }
  /// Column vectors of the limits, length n.
  VectorX qd_max() const;
  VectorX qdd_max() const;
  VectorX tau_max() const;
  /// |q'''| bounds [rad/s^3] (+inf: none).
  VectorX jerk_max() const;
  /// True when some joint has a finite jerk_max.
  bool has_jerk_limit() const;
  VectorX viscous() const;

 private:
  std::shared_ptr<const RobotSpec> spec_;
};

/// Kinematics and dynamics of one RobotModel. Owns its KDL chain and solvers: NOT thread-safe;
/// use one RobotSolver per thread. All vectors have length n; Jacobians are 6 x n.
class RobotSolver {
 public:
  explicit RobotSolver(const RobotModel& model);
  ~RobotSolver();
  RobotSolver(RobotSolver&&) noexcept;
  RobotSolver& operator=(RobotSolver&&) noexcept;
  RobotSolver(const RobotSolver&) = delete;
  RobotSolver& operator=(const RobotSolver&) = delete;

  const RobotModel& model() const { return model_; }
  int dof() const { return model_.dof(); }

  /// Pose of the tool frame in the base frame.
  Pose fk(const VectorX& q);
  /// Pose of link frame i (1..n) in the base frame; i = 0 is the base.
  Pose link_pose(const VectorX& q, int i);
  /// Geometric Jacobian [v; w] of the tool point, base frame.
  Matrix6X jacobian(const VectorX& q);
  /// Tool pose and Jacobian in one pass (no allocation when J is already 6 x n).
  void fk_jacobian(const VectorX& q, Pose& pose, Matrix6X& J);
  /// Jdot(q, qd) * qd, same representation as jacobian().
  Vector6 jdot_qdot(const VectorX& q, const VectorX& qd);
  /// The matrix Jdot(q, qd) = d/dt J(q(t)) along qd (6 x n), same representation as jacobian().
  Matrix6X jacobian_dot(const VectorX& q, const VectorX& qd);
  /// Rigid-body inverse dynamics M(q) qdd + C(q, qd) qd + G(q) (no friction), by RNEA.
  void rnea(const VectorX& q, const VectorX& qd, const VectorX& qdd, VectorX& tau);
  VectorX rnea(const VectorX& q, const VectorX& qd, const VectorX& qdd);
  /// The structured coefficients of a path through q with tangent g1 = dq/ds and curvature
  /// g2 = d2q/ds2, whose torque at path speed sd and acceleration sdd is a sdd + b sd^2 + c (+ mu g1 sd):
  /// c = G(q) [N m], a = M(q) g1 [N m s^2/m], b = M(q) g2 + C(q, g1) g1 [N m s^2/m^2]. One
  /// RNEA pass with three right-hand sides (the rotations once, a and b without gravity): the same as
  /// rnea(q, 0, 0), rnea(q, 0, g1) - c and rnea(q, g1, g2) - c to round-off, at ~60 % of their cost.
  void path_terms(const VectorX& q, const VectorX& g1, const VectorX& g2, VectorX& a, VectorX& b, VectorX& c);
  /// Full joint torque of eq. (1): rnea + mu qd.
  VectorX inverse_dynamics(const VectorX& q, const VectorX& qd, const VectorX& qdd);
  /// Gravity torque G(q) (the holding torque).
  VectorX gravity_torque(const VectorX& q);
  /// Joint-space mass matrix M(q), n x n (n RNEA calls).
  MatrixX mass_matrix(const VectorX& q);

  /// The reference route: fk_jacobian() and rnea() by KDL's own solvers (ChainFkSolverPos_recursive,
  /// ChainJntToJacSolver, ChainIdSolver_RNE) on the same chain. fk_jacobian() and rnea() above are the
  /// chain in plain Eigen, several times cheaper; these are for tests and the benchmark.
  void kdl_fk_jacobian(const VectorX& q, Pose& pose, Matrix6X& J);
  void kdl_rnea(const VectorX& q, const VectorX& qd, const VectorX& qdd, VectorX& tau);

 private:
  struct Impl;
  RobotModel model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tetraj
