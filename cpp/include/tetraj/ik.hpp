/// @file ik.hpp
/// Inverse kinematics of one pose (damped Newton on KDL FK + Jacobian) and the joint derivatives along
/// a path at one configuration; the options of the IK along a path (JointPath).
#pragma once

#include <array>
#include <utility>

#include "tetraj/enum_names.hpp"
#include "tetraj/path.hpp"
#include "tetraj/robot.hpp"

namespace tetraj {

/// What the tool must follow (IkOptions::task).
enum class IkTask {
  pose,       ///< position and orientation, 6-D
  tool_axis,  ///< position and the direction of the tool z axis, 5-D: free about the tool axis (a torch)
};
template <>
struct EnumTable<IkTask> {
  static constexpr const char* field = "IkOptions.task";
  static constexpr std::array<std::pair<IkTask, const char*>, 2> entries{
      {{IkTask::pose, "pose"}, {IkTask::tool_axis, "tool_axis"}}};
};

/// The secondary objective z(q) of a redundant robot (IkOptions::redundancy): -k W (q - c) for
/// rest_posture (W = I, c = IkOptions::rest_posture) and joint_limits (W = diag(1 / range^2), c = the
/// middle of the limits), k grad w(q) for manipulability (w = sqrt(det(A A^T)), A the task matrix),
/// none: the plain pseudo-inverse.
enum class RedundancyObjective { rest_posture, joint_limits, manipulability, none };
template <>
struct EnumTable<RedundancyObjective> {
  static constexpr const char* field = "IkOptions.redundancy";
  static constexpr std::array<std::pair<RedundancyObjective, const char*>, 4> entries{
      {{RedundancyObjective::rest_posture, "rest_posture"},
       {RedundancyObjective::joint_limits, "joint_limits"},
       {RedundancyObjective::manipulability, "manipulability"},
       {RedundancyObjective::none, "none"}}};
};

/// Which branch the automatic choice keeps (IkOptions::branch). The labels are geometric, from the
/// link frames at the start (so independent of the D-H zeros and signs): the elbow is "up" when frame
/// 3's origin (the elbow) lies above the line from frame 2's origin (shoulder) to frame 5's (wrist
/// centre), along the base z; the wrist is "positive" when (z4 x z6) . z5 > 0 (joint 5 bent one way).
/// Meaningful for 6R arms with parallel axes 2 and 3 and a wrist at frame 5 (most industrial arms).
enum class IkBranch { automatic, elbow_up, elbow_down, wrist_positive, wrist_negative };
template <>
struct EnumTable<IkBranch> {
  static constexpr const char* field = "IkOptions.branch";
  static constexpr std::array<std::pair<IkBranch, const char*>, 5> entries{
      {{IkBranch::automatic, "auto"},
       {IkBranch::elbow_up, "elbow_up"},
       {IkBranch::elbow_down, "elbow_down"},
       {IkBranch::wrist_positive, "wrist_positive"},
       {IkBranch::wrist_negative, "wrist_negative"}}};
};

/// The largest IK grid a JointPath accepts, in nodes over the whole path (about 1.6 KB per node for
/// the grid, its tables and the problem's coefficients, measured: 1e6 nodes ~ 1.6 GB and ~30 s; 1 mm
/// spacing on a 1 km path).
/// A larger ik.ds (or fewer ik.min_nodes_per_segment) is asked for instead.
inline constexpr int kMaxIkNodes = 1000000;
/// The most Newton iterations per IK solve (IkOptions.max_iterations).
inline constexpr int kMaxIkIterations = 10000;

/// Options of the IK along the path.
struct IkOptions {
  double ds = 1e-3;                   ///< target node spacing on the s-grid [m]
  int min_nodes_per_segment = 8;      ///< intervals (>= 3) on a curved or turning segment; steady line >= 3
  double tolerance = 1e-10;           ///< convergence on |position error| [m] + |rotation error| [rad]
  int max_iterations = 100;           ///< Newton iterations per node (a cold start may need more)
  double singular_tol = 1e-6;         ///< smallest singular value of J below which the path is refused
  double ill_conditioned_tol = 0.05;  ///< smallest singular value below which a node is flagged
  double max_step = 0.5;              ///< largest joint step of one Newton iteration [rad]
  /// Threads for the grid (its IK in path order on a coarse chain only, the rest on the workers) and for
  /// the Problem's tables built from it; 0: std::thread::hardware_concurrency(), at most one per 64
  /// nodes. The grid and the tables do not depend on it (bit for bit).
  int threads = 0;
  /// What the tool must follow (IkTask, docs/redundancy.md). A robot with more joints than the task has
  /// dimensions is redundant: q = g(s) is then integrated along s from the start by
  /// g' = A^+ r + (I - A^+ A) z(q).
  IkTask task = IkTask::pose;
  /// The secondary objective z(q) of a redundant robot (RedundancyObjective).
  RedundancyObjective redundancy = RedundancyObjective::rest_posture;
  double redundancy_gain = 1.0;  ///< k [1/m]: how strongly z pulls, per metre of path, >= 0
  VectorX rest_posture;          ///< c of "rest_posture" [rad]; empty: the start configuration
  /// The branch chosen when the Problem is given no seed (docs/robots.md; with a seed: automatic only).
  IkBranch branch = IkBranch::automatic;
};

/// Result of one IK solve.
struct IkResult {
  VectorX q;
  double residual = 0.0;  ///< |position error| + |rotation error| at q
  int iterations = 0;
  bool converged = false;
};

/// Solve the full-pose IK (n = 6) by damped Newton iterations on KDL FK + Jacobian, from `seed`.
/// Never throws for an unreachable target: converged = false and the residual tell.
IkResult solve_ik(RobotSolver& solver, const Pose& target, const VectorX& seed,
                  const IkOptions& options = {});

/// Joint derivatives along the path at one configuration:
/// g' = J^-1 [P'; w'], g'' = J^-1 ([P''; w''] - Jdot(q, g') g'), and, differentiating once more (s taken as
/// time), g''' = J^-1 ([P'''; w'''] - b3(q, g', g'')) with b3 the part of the tool's [p'''; w''] that
/// does not depend on g''' (a recursion along the chain, from J alone; docs/smooth-corners.md).
struct JointDerivatives {
  VectorX dq;        ///< g'(s) [rad/m]
  VectorX ddq;       ///< g''(s) [rad/m^2]
  VectorX dddq;      ///< g'''(s) [rad/m^3]
  double sigma_min;  ///< smallest singular value of J(q); NaN when not asked for
};
/// @param with_sigma also compute sigma_min (an SVD of J: about a third of the cost).
JointDerivatives joint_derivatives(RobotSolver& solver, const VectorX& q, const PathSample& sample,
                                   bool with_sigma = true);

}  // namespace tetraj
