/// @file joint_path.hpp
/// Inverse kinematics along a path: q = g(s), g'(s), g''(s) on an s-grid, and the structured
/// dynamics coefficients a(s), b(s), c(s) of tau = a sdd + b sd^2 + c + mu g' sd.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "tetraj/ik.hpp"
#include "tetraj/path.hpp"
#include "tetraj/robot.hpp"

namespace tetraj {

namespace detail {
class ThreadPool;        // cpp/src/thread_pool.hpp (private)
class JointPathBuilder;  // cpp/src/joint_path_build.hpp (private)

/// An allocator that leaves new elements uninitialised (resize() without the zero fill): a table that
/// is written whole is then first touched by the workers that write it, so that its pages fault in
/// parallel and once, not in a serial zero fill before.
template <class T>
struct UninitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  UninitAllocator() = default;
  template <class U>
  UninitAllocator(const UninitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using UninitVector = std::vector<T, UninitAllocator<T>>;
}  // namespace detail

/// One node of the s-grid.
struct JointPathNode {
  double s = 0.0;
  int segment = 0;
  VectorX q, dq, ddq;  ///< g, g', g''
  VectorX a, b, c;     ///< M g', M g'' + C(q, g') g', G(q)
  /// g''' [rad/m^3], analytic (JointDerivatives::dddq).
  VectorX dddq;
  double sigma_min = 0.0;
  double residual = 0.0;
};

/// Where the path comes closest to a singularity, and other diagnostics of the IK.
struct JointPathDiagnostics {
  double min_sigma = 0.0;    ///< smallest singular value of J on the grid
  double min_sigma_s = 0.0;  ///< where [m]
  int min_sigma_segment = 0;
  int ill_conditioned_nodes = 0;  ///< nodes with sigma_min < ill_conditioned_tol
  double max_residual = 0.0;      ///< largest IK residual on the grid
  int max_iterations = 0;         ///< most Newton iterations any node needed
  VectorX q_min, q_max;           ///< range of each joint along the path
};

/// The grid as arrays (nodes x joints, row-major).
struct JointPathTable {
  VectorX s;
  Eigen::VectorXi segment;
  RowMatrixX q, dq, ddq, a, b, c;
  VectorX sigma_min, residual;
  RowMatrixX dddq;  ///< g''' (see JointPathNode::dddq)
};

/// q = g(s) on the grid of a path, with the structured coefficients. Built once per problem.
/// Node layout: segment k has nodes_per_segment[k] + 1 uniformly spaced nodes, including both of
/// its ends (the boundary nodes of adjacent segments share q and g' but not g'').
class JointPath {
 public:
  /// @throws PathError (unreachable pose, singular Jacobian, joint position limit crossed),
  ///         naming s, segment, joint and the numbers; InputError for a bad option or
  ///         seed (field "IkOptions.<name>", "JointPath.q_seed").
  JointPath(const RobotModel& robot, const Path& path, const VectorX& q_seed, const IkOptions& options = {});
  /// The same on the workers of `pool` (internal: the Problem's build shares them with its tables);
  /// when null, a pool with the workers the grid can use (IkOptions::threads) is made and left in it.
  JointPath(const RobotModel& robot, const Path& path, const VectorX& q_seed, const IkOptions& options,
            std::unique_ptr<detail::ThreadPool>& pool);

  const Path& path() const { return path_; }
  const RobotModel& robot() const { return robot_; }
  const IkOptions& options() const { return options_; }
  /// The nodes, built from the grid's tables (a copy: the JointPath keeps its nodes only as the tables
  /// that interpolate() reads, so that a long path holds each value once).
  std::vector<JointPathNode> nodes() const;
  /// Number of nodes.
  std::size_t num_nodes() const { return node_s_.size(); }
  /// Node k's arc length s [m] (a segment's last node exactly at its end boundary).
  double node_s(std::size_t k) const { return node_s_[k]; }
  /// Node k's row of the interpolation table: q, g', g'', a, b, c (6 blocks of n), then g''' (one more).
  const double* table_row(std::size_t k) const {
    return &table_[k * static_cast<std::size_t>(kBlocks * robot_.dof())];
  }
  /// Node k's third derivative g''' (n values).
  const double* dddq_row(std::size_t k) const {
    return table_row(k) + static_cast<std::size_t>(6 * robot_.dof());
  }
  /// Index of the first node of each segment (size num_segments()+1; last = nodes().size()).
  const std::vector<int>& segment_offsets() const { return offsets_; }
  const JointPathDiagnostics& diagnostics() const { return diag_; }
  /// The nodes as arrays.
  JointPathTable table() const;
  /// q at the start of the path (the branch selected by the seed).
  const VectorX& q_start() const { return q_start_; }
  /// True when the robot has more joints than the task (IkOptions::task) has dimensions: g(s) is the
  /// integrated flow of docs/redundancy.md, and direct mode follows it (redundant_sample()).
  bool redundant() const { return redundant_; }

  /// Structured coefficients interpolated at global s on `segment` (cubic Lagrange on the
  /// 4 nearest nodes of that segment). out has 6 blocks of n: q, dq, ddq, a, b, c; blocks before
  /// `first_block` are left untouched (the cost needs no q).
  void interpolate(int segment, double s, double* out, int first_block = 0) const;
  /// g', g'', g''' interpolated at global s on `segment` (the same cubic Lagrange as interpolate()):
  /// out has 3 blocks of n. What the joint jerk q''' = g''' sd^3 + 3 g'' sd sdd + g' sddd needs.
  void interpolate_jerk(int segment, double s, double* out) const;
  /// Node spacing on segment k [m] (nodes are uniform on each segment).
  double spacing(int segment) const { return h_.at(static_cast<size_t>(segment)); }
  /// q of the node nearest to s on segment (for warm starts).
  Eigen::Map<const VectorX> nearest_q(int segment, double s) const;

 private:
  RobotModel robot_;
  Path path_;
  IkOptions options_;
  std::vector<double> node_s_, node_sigma_, node_residual_;
  std::vector<int> node_segment_;
  VectorX q_start_;
  std::vector<int> offsets_;
  std::vector<double> h_;  // node spacing per segment
  // Blocks of n in a node's table row: q, g', g'', a, b, c, g''' (each value once).
  static constexpr int kBlocks = 7;
  detail::UninitVector<double> table_;  // nodes x (7 n), row-major: interpolate(), interpolate_jerk()
  // Cubic interpolation at s on `segment` of the table's columns [first, last) into out[first - shift ...].
  void interpolate_columns(int segment, double s, int first, int last, double* out, int shift) const;
  JointPathDiagnostics diag_;
  bool redundant_ = false;
  friend class detail::JointPathBuilder;  // the constructor's phases (cpp/src/joint_path_build.hpp)
};

}  // namespace tetraj
