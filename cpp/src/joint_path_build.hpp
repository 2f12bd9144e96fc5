// The phases of JointPath's constructor (internal): the grid laid out, solved node by node (the IK by
// continuation, or the redundancy flow), derived and diagnosed, written into the JointPath it builds.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

#include "tetraj/joint_path.hpp"

namespace tetraj::detail {

/// Builds a JointPath in place: the constructor's phases over its data (the JointPath's own members,
/// by reference, under their names). joint_path_build.cpp holds the IK grid, redundant_path.cpp the flow.
class JointPathBuilder {
 public:
  explicit JointPathBuilder(JointPath& jp)
      : robot_(jp.robot_),
        path_(jp.path_),
        options_(jp.options_),
        nodes_(jp.nodes_),
        offsets_(jp.offsets_),
        h_(jp.h_),
        table_(jp.table_),
        jerk_table_(jp.jerk_table_),
        diag_(jp.diag_),
        redundant_(jp.redundant_) {}

  /// The checks, the layout, the nodes (IK or flow) and the diagnostics, in order; `pool` is made when
  /// null (the workers the grid can use) and left in it.
  void build(const VectorX& q_seed, std::unique_ptr<ThreadPool>& pool);

 private:
  struct Continuation;
  void lay_out_nodes();
  int worker_count() const;
  void solve_nodes(const VectorX& q_seed, std::vector<PathSample>& samples, ThreadPool& pool);
  void solve_in_path_order(RobotSolver& solver, const VectorX& q_seed, std::vector<PathSample>& samples,
                           std::vector<Matrix6X>& jacobians, std::atomic<std::size_t>& solved);
  void solve_node(RobotSolver& solver, const PathSample& sample, double step, const VectorX& q_seed,
                  Continuation& continuation, JointPathNode& node, Matrix6X& J);
  void check_ik(const IkResult& ik, const PathSample& sample, int segment, const VectorX& from,
                bool first) const;
  void record_node(const JointPathNode& node, const PathSample& sample, int iterations);
  void derive_node(RobotSolver& solver, const PathSample& sample, const Matrix6X& J, std::size_t idx);
  // The redundant path (redundant_path.cpp): the flow integrated node by node from the start.
  void solve_redundant(const VectorX& q_seed, std::vector<PathSample>& samples, ThreadPool& pool);
  void diagnose(const std::vector<PathSample>& samples);
  // The rows of node idx in the interpolation tables.
  void fill_rows(std::size_t idx);

  const RobotModel& robot_;
  const Path& path_;
  const IkOptions& options_;
  std::vector<JointPathNode>& nodes_;
  std::vector<int>& offsets_;
  std::vector<double>& h_;
  UninitVector<double>& table_;
  UninitVector<double>& jerk_table_;
  JointPathDiagnostics& diag_;
  bool& redundant_;
};

}  // namespace tetraj::detail
