// The phases of JointPath's constructor (internal): the grid laid out, solved node by node (the IK by
// continuation, or the redundancy flow), derived and diagnosed, written into the JointPath it builds.
#pragma once

#include <cstddef>
#include <exception>
#include <memory>
#include <vector>

#include "tetraj/joint_path.hpp"

namespace tetraj::detail {

/// The largest change of a joint between adjacent nodes on one IK branch [rad]; more is a jump.
constexpr double kMaxNodeJump = 0.5;

inline bool jumped(const VectorX& q, const VectorX& from) {
  return (q - from).cwiseAbs().maxCoeff() > kMaxNodeJump;
}

/// Builds a JointPath in place: the constructor's phases over its data (the JointPath's own members,
/// by reference, under their names). Every node's values go straight into the JointPath's tables (q in
/// the first block of its interpolation row): no per-node vectors are kept while building.
/// joint_path_build.cpp holds the layout and the diagnostics, joint_path_fill.cpp the IK grid (a coarse
/// chain and its fills), redundant_path.cpp the flow.
class JointPathBuilder {
 public:
  explicit JointPathBuilder(JointPath& jp)
      : robot_(jp.robot_),
        path_(jp.path_),
        options_(jp.options_),
        offsets_(jp.offsets_),
        h_(jp.h_),
        table_(jp.table_),
        node_s_(jp.node_s_),
        node_sigma_(jp.node_sigma_),
        node_residual_(jp.node_residual_),
        node_segment_(jp.node_segment_),
        q_start_(jp.q_start_),
        diag_(jp.diag_),
        redundant_(jp.redundant_) {}

  /// The checks, the layout, the nodes (IK or flow) and the diagnostics, in order; `pool` is made when
  /// null (the workers the grid can use) and left in it.
  void build(const VectorX& q_seed, std::unique_ptr<ThreadPool>& pool);

 private:
  struct Continuation;
  struct Fill;
  struct Round;
  void lay_out_nodes();
  int worker_count() const;
  std::size_t num_nodes() const { return node_s_.size(); }
  PathSample sample(std::size_t idx) const { return path_.eval_on(node_segment_[idx], node_s_[idx]); }
  double* row(std::size_t idx) {
    return &table_[idx * static_cast<std::size_t>(JointPath::kBlocks * robot_.dof())];
  }
  Eigen::Map<VectorX> q_row(std::size_t idx) { return Eigen::Map<VectorX>(row(idx), robot_.dof()); }
  // The IK grid (joint_path_fill.cpp).
  void solve_nodes(const VectorX& q_seed, ThreadPool& pool);
  void solve_first(RobotSolver& solver, const VectorX& q_seed);
  void coarse_chain(RobotSolver& solver, Round& r);
  void fill(RobotSolver& solver, Fill& f, bool end_is_kept);
  std::size_t settle(const Round& r, std::vector<Fill>& fills);
  IkResult continue_ik(RobotSolver& solver, const PathSample& ps, double step, const Continuation& c,
                       Matrix6X& J) const;
  void keep(std::size_t idx, const IkResult& ik);
  void check_ik(const IkResult& ik, const PathSample& sample, int segment, const VectorX& from,
                bool first) const;
  void check_limits(const VectorX& q, const PathSample& ps, int segment) const;
  void derive_node(RobotSolver& solver, const PathSample& sample, const Matrix6X& J, std::size_t idx,
                   JointPathNode& scratch);
  // The redundant path (redundant_path.cpp): the flow integrated node by node from the start.
  void solve_redundant(const VectorX& q_seed, ThreadPool& pool);
  void diagnose();
  // Node idx's values after its q (g', g'', a, b, c, g''') into its table row.
  void fill_rows(std::size_t idx, const JointPathNode& node);

  const RobotModel& robot_;
  const Path& path_;
  const IkOptions& options_;
  std::vector<int>& offsets_;
  std::vector<double>& h_;
  UninitVector<double>& table_;
  std::vector<double>& node_s_;
  std::vector<double>& node_sigma_;
  std::vector<double>& node_residual_;
  std::vector<int>& node_segment_;
  VectorX& q_start_;
  JointPathDiagnostics& diag_;
  bool& redundant_;
  // During the build only: each node's Newton iterations and whether it is singular (diagnose()).
  std::vector<int> iterations_;
  std::vector<unsigned char> singular_;
};

}  // namespace tetraj::detail
