// JointPath's construction (joint_path_build.hpp): the checks of its arguments, the grid's layout, the
// checks of each node's IK, its derived quantities, the diagnostics (the IK: joint_path_fill.cpp).
#include "joint_path_build.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "check.hpp"
#include "ik_detail.hpp"
#include "path_text.hpp"
#include "redundancy_detail.hpp"
#include "thread_pool.hpp"

namespace tetraj::detail {

namespace {

// The checks of the constructor's arguments, each about one field.
void validate(const RobotModel& robot, const VectorX& q_seed, const IkOptions& opt) {
  const int n = robot.dof();
  validate_task(robot,
                opt);  // a robot other than 6 joints for the pose: the flow (redundant_path.cpp)
  require(q_seed.size() == n && q_seed.allFinite(), "JointPath.q_seed",
          [&] { return expected(std::to_string(n) + " finite values [rad]", vec(q_seed, 0)); });
  require(opt.ds > 0 && std::isfinite(opt.ds), "IkOptions.ds",
          [&] { return "expected a node spacing > 0 m, got " + num(opt.ds); });
  require(opt.min_nodes_per_segment >= 3 && opt.min_nodes_per_segment <= kMaxIkNodes,
          "IkOptions.min_nodes_per_segment", [&] {
            return "expected 3 ... " + format_count(kMaxIkNodes) + ", got " +
                   std::to_string(opt.min_nodes_per_segment);
          });
  require(opt.tolerance > 0, "IkOptions.tolerance",
          [&] { return "expected > 0, got " + num(opt.tolerance); });
  require(opt.max_iterations >= 1 && opt.max_iterations <= kMaxIkIterations, "IkOptions.max_iterations", [&] {
    return "expected 1 ... " + format_count(kMaxIkIterations) + ", got " + std::to_string(opt.max_iterations);
  });
  require(opt.singular_tol > 0 && std::isfinite(opt.singular_tol), "IkOptions.singular_tol",
          [&] { return "expected a finite sigma_min > 0, got " + num(opt.singular_tol); });
  require(opt.ill_conditioned_tol >= 0 && std::isfinite(opt.ill_conditioned_tol),
          "IkOptions.ill_conditioned_tol",
          [&] { return "expected a finite sigma_min >= 0, got " + num(opt.ill_conditioned_tol); });
  require(opt.max_step > 0, "IkOptions.max_step",
          [&] { return "expected > 0 rad, got " + num(opt.max_step); });
  check_named(opt.branch, "IkOptions.branch");
  require(opt.threads >= 0 && opt.threads <= 1024, "IkOptions.threads",
          [&] { return "expected 0 (all cores) ... 1024, got " + std::to_string(opt.threads); });
}

// A line along which the tool's orientation holds (no curvature and no turn of the tool, to 1e-12 over
// the segment, at five points of it): g(s) there changes on the robot's scale, not on the segment's, and
// the grid's spacing ds is enough however short the line is (a raster row, a pose row of a CAM program).
bool steady_line(const Path& path, int k) {
  const double s0 = path.boundaries()[static_cast<size_t>(k)], L = path.segment(k).length();
  for (int i = 0; i <= 4; ++i) {
    const PathSample ps = path.eval_on(k, s0 + L * (i / 4.0));
    const double turn = (ps.point.ddp * L).norm() + (ps.point.dddp * (L * L)).norm() +
                        (ps.orientation.w1 * L).norm() + (ps.orientation.w2 * (L * L)).norm() +
                        (ps.orientation.w3 * (L * L * L)).norm();
    if (!(turn <= 1e-12)) return false;
  }
  return true;
}

// The grid's intervals on every segment: ceil(L / ds), and at least ik.min_nodes_per_segment on a
// segment whose shape or tool orientation changes along it (an arc, a clothoid, a turning tool), at
// least 3 (the cubic stencil's four nodes) on a steady line. As doubles, so that a tiny ds cannot
// overflow before check_grid_size() refuses it.
std::vector<double> segment_intervals(const Path& path, const IkOptions& opt) {
  std::vector<double> m(static_cast<size_t>(path.num_segments()));
  for (int k = 0; k < path.num_segments(); ++k) {
    const double by_ds = std::ceil(path.segment(k).length() / opt.ds - 1e-9);
    const double least =
        by_ds >= opt.min_nodes_per_segment || !steady_line(path, k) ? opt.min_nodes_per_segment : 3.0;
    m[static_cast<size_t>(k)] = std::max(least, by_ds);
  }
  return m;
}

// The grid's size before anything is allocated: at most kMaxIkNodes nodes (the option to change is
// named: ik.ds, or ik.min_nodes_per_segment when it alone exceeds the bound).
void check_grid_size(const Path& path, const IkOptions& opt, const std::vector<double>& intervals) {
  double nodes = 0.0, fixed = 0.0;
  for (int k = 0; k < path.num_segments(); ++k) {
    nodes += intervals[static_cast<size_t>(k)] + 1;
    fixed += opt.min_nodes_per_segment + 1.0;
  }
  if (nodes <= kMaxIkNodes) return;
  const std::string limit = format_count(kMaxIkNodes);
  if (fixed > kMaxIkNodes)
    fail("IkOptions.min_nodes_per_segment",
         "expected at most " + limit + " IK nodes in all on this path of " +
             std::to_string(path.num_segments()) +
             " segments (min_nodes_per_segment <= " + std::to_string(kMaxIkNodes / path.num_segments() - 1) +
             "), got " + std::to_string(opt.min_nodes_per_segment) + " (" + num(fixed) + " nodes)");
  // (each segment has at most min + L_k / ds + 2 nodes: this ds_min guarantees the bound)
  const double ds_min = path.length() / std::max(1.0, kMaxIkNodes - fixed - path.num_segments());
  fail("IkOptions.ds", "expected a node spacing giving at most " + limit +
                           " IK nodes on this path of length " + num(path.length(), kMessageDigits) +
                           " m (ds >= " + num(ds_min * 1.000001, 3) + " m), got " + num(opt.ds) + " (" +
                           num(nodes, kMessageDigits) + " nodes)");
}

}  // namespace

void JointPathBuilder::build(const VectorX& q_seed, std::unique_ptr<ThreadPool>& pool) {
  validate(robot_, q_seed, options_);
  const std::vector<double> intervals = segment_intervals(path_, options_);
  check_grid_size(path_, options_, intervals);
  offsets_.assign(1, 0);
  h_.clear();
  for (int k = 0; k < path_.num_segments(); ++k) {
    const int m = static_cast<int>(intervals[static_cast<size_t>(k)]);
    h_.push_back(path_.segment(k).length() / m);
    offsets_.push_back(offsets_.back() + m + 1);
  }
  lay_out_nodes();
  if (!pool) pool = std::make_unique<ThreadPool>(worker_count());
  redundant_ = uses_flow(robot_.dof(), options_);
  if (redundant_)
    solve_redundant(q_seed, *pool);
  else
    solve_nodes(q_seed, *pool);
  q_start_ = q_row(0);
  diagnose();
}

// Each node's s and segment (uniform on every segment, both ends included) and the tables, sized.
void JointPathBuilder::lay_out_nodes() {
  const size_t N = static_cast<size_t>(offsets_.back());
  node_s_.resize(N);
  node_segment_.resize(N);
  for (int k = 0; k < path_.num_segments(); ++k) {
    const size_t ks = static_cast<size_t>(k);
    const int m = offsets_[ks + 1] - offsets_[ks] - 1;
    for (int j = 0; j <= m; ++j) {
      const size_t idx = static_cast<size_t>(offsets_[ks] + j);
      node_s_[idx] = j == m ? path_.boundaries()[ks + 1] : path_.boundaries()[ks] + j * h_[ks];
      node_segment_[idx] = k;
    }
  }
  node_sigma_.assign(N, 0.0);
  node_residual_.assign(N, 0.0);
  iterations_.assign(N, 0);
  singular_.assign(N, 0);
  const int n = robot_.dof();
  // (uninitialised: each row is written by the worker that solves and derives its node, q first)
  table_.resize(N * static_cast<size_t>(JointPath::kBlocks * n));
}

// Workers for the grid: IkOptions::threads (0: the hardware's), at most one per 64 nodes.
int JointPathBuilder::worker_count() const {
  const int cores =
      options_.threads > 0 ? options_.threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min<int>(cores, static_cast<int>(num_nodes() / 64 + 1)));
}

// PathError unless the IK converged and (after the first node) stayed on the branch of the previous one.
void JointPathBuilder::check_ik(const IkResult& ik, const PathSample& ps, int k, const VectorX& from,
                                bool first) const {
  if (!ik.converged) {
    std::ostringstream o;
    o.precision(8);
    o << "IK failed at s=" << ps.s << " m (segment " << k + 1 << ", " << path_.segment(k).kind()
      << "): pose p=[" << ps.point.p.transpose() << "] R=[" << ps.orientation.R.row(0) << "; "
      << ps.orientation.R.row(1) << "; " << ps.orientation.R.row(2) << "] not reached, residual "
      << ik.residual << " (tolerance " << options_.tolerance << ") after " << ik.iterations
      << " iterations from q=" << vec(from, 8) << (first ? " (the seed)" : "")
      << "; the pose is probably out of reach";
    throw PathError(o.str(), ps.s, k);
  }
  if (!first && jumped(ik.q, from)) {
    std::ostringstream o;
    o.precision(8);
    o << "IK jumped by " << (ik.q - from).cwiseAbs().maxCoeff() << " rad between adjacent nodes at s=" << ps.s
      << " m (segment " << k + 1 << ", " << path_.segment(k).kind() << "), pose p=[" << ps.point.p.transpose()
      << "]: the path passes through or near a singularity or a branch change; q before " << vec(from, 8)
      << ", after " << vec(ik.q, 8);
    throw PathError(o.str(), ps.s, k);
  }
}

// A PathError when a joint of the node's q leaves its position limits.
void JointPathBuilder::check_limits(const VectorX& q, const PathSample& ps, int k) const {
  const RobotSpec& spec = robot_.spec();
  for (int i = 0; i < robot_.dof(); ++i) {
    const JointLimits& lim = spec.joints[static_cast<size_t>(i)];
    const double qi = q(i);
    if (qi < lim.q_min || qi > lim.q_max) {
      std::ostringstream o;
      o.precision(8);
      o << "joint " << i + 1 << " position q=" << qi << " rad leaves its limits [" << lim.q_min << ", "
        << lim.q_max << "] at s=" << ps.s << " m (segment " << k + 1 << ", " << path_.segment(k).kind()
        << "), pose p=[" << ps.point.p.transpose() << "], configuration q=" << vec(q, 8) << " rad";
      throw PathError(o.str(), ps.s, k, i);
    }
  }
}

// g', g'', g''', sigma_min from the Jacobian J at the node's q (one LU of J for all four), then a, b, c
// by three RNEA calls into the node's table rows; a singular node is left for diagnose(). `node` is
// the caller's scratch (its vectors keep their sizes from node to node).
void JointPathBuilder::derive_node(RobotSolver& solver, const PathSample& sample, const Matrix6X& J,
                                   size_t idx, JointPathNode& node) {
  node.q = q_row(idx);
  const Lu6 lu(J);
  joint_rates_into(J, lu, sample, node.dq, node.ddq, &node.dddq);
  node.sigma_min = smallest_singular_value(lu, J);
  node_sigma_[idx] = node.sigma_min;
  singular_[idx] = singular_node(node, options_) ? 1 : 0;
  if (singular_[idx]) return;
  structured_coefficients(solver, node);
  fill_rows(idx, node);
}

void structured_coefficients(RobotSolver& solver, JointPathNode& node) {
  solver.path_terms(node.q, node.dq, node.ddq, node.a, node.b, node.c);
}

// The first singular node (in path order) is a PathError; the diagnostics otherwise (conditioning,
// residuals, iterations, the joints' ranges).
void JointPathBuilder::diagnose() {
  const int n = robot_.dof();
  diag_.min_sigma = std::numeric_limits<double>::infinity();
  diag_.q_min = VectorX::Constant(n, std::numeric_limits<double>::infinity());
  diag_.q_max = VectorX::Constant(n, -std::numeric_limits<double>::infinity());
  for (size_t idx = 0; idx < num_nodes(); ++idx) {
    const int k = node_segment_[idx];
    const double sigma = node_sigma_[idx];
    if (singular_[idx]) {
      std::ostringstream o;
      o.precision(8);
      o << "Jacobian numerically singular at s=" << node_s_[idx] << " m (segment " << k + 1 << ", "
        << path_.segment(k).kind() << "), pose p=[" << sample(idx).point.p.transpose()
        << "]: smallest singular value " << sigma << " (singular_tol " << options_.singular_tol
        << "), q=" << vec(q_row(idx), 8);
      throw PathError(o.str(), node_s_[idx], k);
    }
    if (sigma < diag_.min_sigma) {
      diag_.min_sigma = sigma;
      diag_.min_sigma_s = node_s_[idx];
      diag_.min_sigma_segment = k;
    }
    if (sigma < options_.ill_conditioned_tol) ++diag_.ill_conditioned_nodes;
    diag_.max_residual = std::max(diag_.max_residual, node_residual_[idx]);
    diag_.max_iterations = std::max(diag_.max_iterations, iterations_[idx]);
    diag_.q_min = diag_.q_min.cwiseMin(q_row(idx));
    diag_.q_max = diag_.q_max.cwiseMax(q_row(idx));
  }
  std::vector<int>().swap(iterations_);
  std::vector<unsigned char>().swap(singular_);
}

// Node idx's table row after its q: g', g'', a, b, c, g'''.
void JointPathBuilder::fill_rows(size_t idx, const JointPathNode& nd) {
  const int n = robot_.dof();
  double* r = row(idx);
  const VectorX* parts[6] = {&nd.dq, &nd.ddq, &nd.a, &nd.b, &nd.c, &nd.dddq};
  for (int p = 0; p < 6; ++p)
    for (int j = 0; j < n; ++j) r[(p + 1) * n + j] = (*parts[p])(j);
}

}  // namespace tetraj::detail
