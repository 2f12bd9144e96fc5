// JointPath's construction (joint_path_build.hpp): the checks of its arguments, the grid's layout, the
// IK in path order and the derived quantities of each node on the workers, the diagnostics.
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

// The grid's size before anything is allocated: at most kMaxIkNodes nodes (the option to change is
// named: ik.ds, or ik.min_nodes_per_segment when it alone exceeds the bound).
void check_grid_size(const Path& path, const IkOptions& opt) {
  double nodes = 0.0, fixed = 0.0;
  for (int k = 0; k < path.num_segments(); ++k) {
    nodes +=
        std::max<double>(opt.min_nodes_per_segment, std::ceil(path.segment(k).length() / opt.ds - 1e-9)) + 1;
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

// The largest change of a joint between adjacent nodes on one IK branch [rad]; more is a jump.
constexpr double kMaxNodeJump = 0.5;

bool jumped(const VectorX& q, const VectorX& from) { return (q - from).cwiseAbs().maxCoeff() > kMaxNodeJump; }

}  // namespace

/// The continuation state of the IK in path order: the last three solutions and the steps between them.
struct JointPathBuilder::Continuation {
  VectorX q_prev, q_prev2, q_prev3;
  double h_prev2 = 0.0, h_prev3 = 0.0;  // |s_prev - s_prev2|, |s_prev2 - s_prev3| (0: not known yet)
  bool first = true;
  // The guess at `step` past the last solution: the parabola through the last three (error O(h^3)),
  // the secant while only two are known.
  VectorX guess(double step) const {
    if (first || step <= 0.0 || h_prev2 <= 0.0) return q_prev;
    const double a = h_prev2, b = h_prev3, x = step;
    if (b <= 0.0) return q_prev + (q_prev - q_prev2) * (x / a);
    const double l0 = (x + a) * (x + a + b) / (a * (a + b)), l1 = -x * (x + a + b) / (a * b),
                 l2 = x * (x + a) / ((a + b) * b);
    return l0 * q_prev + l1 * q_prev2 + l2 * q_prev3;
  }
  void push(const VectorX& q, double step) {
    if (step > 0.0) {
      q_prev3 = q_prev2;
      h_prev3 = h_prev2;
      q_prev2 = q_prev;
      h_prev2 = step;
    }
    q_prev = q;
    first = false;
  }
};

void JointPathBuilder::build(const VectorX& q_seed, std::unique_ptr<ThreadPool>& pool) {
  validate(robot_, q_seed, options_);
  check_grid_size(path_, options_);
  lay_out_nodes();
  if (!pool) pool = std::make_unique<ThreadPool>(worker_count());
  std::vector<PathSample> samples(nodes_.size());
  redundant_ = uses_flow(robot_.dof(), options_);
  if (redundant_)
    solve_redundant(q_seed, samples, *pool);
  else
    solve_nodes(q_seed, samples, *pool);
  diagnose(samples);
}

// Uniform nodes on every segment, at least min_nodes_per_segment intervals and at most ds apart.
void JointPathBuilder::lay_out_nodes() {
  offsets_.assign(1, 0);
  h_.clear();
  for (int k = 0; k < path_.num_segments(); ++k) {
    const double L = path_.segment(k).length();
    const int m =
        std::max(options_.min_nodes_per_segment, static_cast<int>(std::ceil(L / options_.ds - 1e-9)));
    h_.push_back(L / m);
    offsets_.push_back(offsets_.back() + m + 1);
  }
  nodes_.resize(static_cast<size_t>(offsets_.back()));
  const int n = robot_.dof();
  // (uninitialised: fill_rows() writes every row, on the worker that derives the node)
  jerk_table_.resize(nodes_.size() * static_cast<size_t>(3 * n));
  table_.resize(nodes_.size() * static_cast<size_t>(6 * n));
  diag_.min_sigma = std::numeric_limits<double>::infinity();
  diag_.q_min = VectorX::Constant(n, std::numeric_limits<double>::infinity());
  diag_.q_max = VectorX::Constant(n, -std::numeric_limits<double>::infinity());
}

// Workers for the grid: IkOptions::threads (0: the hardware's), at most one per 64 nodes.
int JointPathBuilder::worker_count() const {
  const int cores =
      options_.threads > 0 ? options_.threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min<int>(cores, static_cast<int>(nodes_.size() / 64 + 1)));
}

// Two phases, pipelined on the pool. Phase 1 (task 0, whichever worker takes it): the IK at every node
// in path order, publishing each solved node. Phase 2 (every task; task 0 once its phase 1 is done):
// g', g'', sigma_min, the structured coefficients and the node's table rows, node by node in order (an
// atomic counter) as soon as phase 1 has solved them. Each node's result depends on nothing else, so
// the grid does not depend on the thread count; a PathError of phase 1 stops phase 2 and is the
// error rethrown (task 0 is the lowest index).
void JointPathBuilder::solve_nodes(const VectorX& q_seed, std::vector<PathSample>& samples,
                                   ThreadPool& pool) {
  const size_t N = nodes_.size();
  const int threads = std::min(worker_count(), pool.size());
  std::atomic<size_t> solved{0}, next{0};
  std::atomic<bool> stop{false};
  std::vector<Matrix6X> jacobians(N);  // J at each node's q, from its IK (phase 2 reuses it)
  std::vector<std::unique_ptr<RobotSolver>> solvers(static_cast<size_t>(pool.size()));  // one per worker
  auto body = [&](int task, int worker) {
    std::unique_ptr<RobotSolver>& sv = solvers[static_cast<size_t>(worker)];
    if (!sv) sv = std::make_unique<RobotSolver>(robot_);
    if (task == 0) {
      try {
        solve_in_path_order(*sv, q_seed, samples, jacobians, solved);
      } catch (...) {
        stop.store(true);
        throw;
      }
    }
    for (size_t idx = next.fetch_add(1); idx < N; idx = next.fetch_add(1)) {
      while (solved.load(std::memory_order_acquire) <= idx) {
        if (stop.load(std::memory_order_relaxed)) return;
        check_interrupt();
        std::this_thread::yield();
      }
      check_interrupt();
      derive_node(*sv, samples[idx], jacobians[idx], idx);
    }
  };
  pool.run(threads, body);
}

// IK at every node by continuation. The guess extrapolates the last three solutions (a parabola,
// third-order accurate: one Newton step then usually meets the tolerance; it does not need g'). The
// first node of a segment repeats the last one of the previous segment (same pose) and starts from it.
void JointPathBuilder::solve_in_path_order(RobotSolver& solver, const VectorX& q_seed,
                                           std::vector<PathSample>& samples, std::vector<Matrix6X>& jacobians,
                                           std::atomic<size_t>& solved) {
  Continuation c{q_seed, q_seed, q_seed};
  for (int k = 0; k < path_.num_segments(); ++k) {
    const size_t ks = static_cast<size_t>(k);
    const int m = offsets_[ks + 1] - offsets_[ks] - 1;
    for (int j = 0; j <= m; ++j) {
      check_interrupt();
      const size_t idx = static_cast<size_t>(offsets_[ks] + j);
      JointPathNode& node = nodes_[idx];
      const double s = path_.boundaries()[ks] + j * h_[ks];
      const PathSample ps = path_.eval_on(k, j == m ? path_.boundaries()[ks + 1] : s);
      samples[idx] = ps;
      node.s = ps.s;
      node.segment = k;
      const double step = j == 0 ? 0.0 : h_[ks];
      solve_node(solver, ps, step, q_seed, c, node, jacobians[idx]);
      solved.store(idx + 1, std::memory_order_release);  // node idx is ready for phase 2
    }
  }
}

// One node of the continuation: the IK from the extrapolated guess (from the previous solution when
// that fails), its checks and diagnostics, and the continuation moved on.
void JointPathBuilder::solve_node(RobotSolver& solver, const PathSample& ps, double step,
                                  const VectorX& q_seed, Continuation& c, JointPathNode& node, Matrix6X& J) {
  const Pose target{ps.orientation.R, ps.point.p};
  IkResult ik = solve_ik_with_jacobian(solver, target, c.first ? q_seed : c.guess(step), options_, J);
  // (the extrapolated guess may lead elsewhere, e.g. a long step after the short ones of a tiny corner
  // blend extrapolates a parabola far out: then from the last solution, and only that one can jump)
  if (!c.first && (!ik.converged || jumped(ik.q, c.q_prev)))
    ik = solve_ik_with_jacobian(solver, target, c.q_prev, options_, J);
  check_ik(ik, ps, node.segment, c.first ? q_seed : c.q_prev, c.first);
  node.q = ik.q;
  node.residual = ik.residual;
  record_node(node, ps, ik.iterations);
  c.push(node.q, step);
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

// The IK diagnostics of a solved node, and a PathError when a joint leaves its position limits.
void JointPathBuilder::record_node(const JointPathNode& node, const PathSample& ps, int iterations) {
  diag_.max_residual = std::max(diag_.max_residual, node.residual);
  diag_.max_iterations = std::max(diag_.max_iterations, iterations);
  const RobotSpec& spec = robot_.spec();
  const int k = node.segment;
  for (int i = 0; i < robot_.dof(); ++i) {
    const JointLimits& lim = spec.joints[static_cast<size_t>(i)];
    const double qi = node.q(i);
    if (qi < lim.q_min || qi > lim.q_max) {
      std::ostringstream o;
      o.precision(8);
      o << "joint " << i + 1 << " position q=" << qi << " rad leaves its limits [" << lim.q_min << ", "
        << lim.q_max << "] at s=" << ps.s << " m (segment " << k + 1 << ", " << path_.segment(k).kind()
        << "), pose p=[" << ps.point.p.transpose() << "], configuration q=" << vec(node.q, 8) << " rad";
      throw PathError(o.str(), ps.s, k, i);
    }
    diag_.q_min(i) = std::min(diag_.q_min(i), qi);
    diag_.q_max(i) = std::max(diag_.q_max(i), qi);
  }
}

// g', g'', g''', sigma_min from the IK's Jacobian J at the node's q (one LU of J for all four), then
// a, b, c by three RNEA calls and the node's table rows; a singular node is left for diagnose().
void JointPathBuilder::derive_node(RobotSolver& solver, const PathSample& sample, const Matrix6X& J,
                                   size_t idx) {
  JointPathNode& node = nodes_[idx];
  const Lu6 lu(J);
  joint_rates_into(J, lu, sample, node.dq, node.ddq, &node.dddq);
  node.sigma_min = smallest_singular_value(lu, J);
  if (singular_node(node, options_)) return;
  structured_coefficients(solver, node);
  fill_rows(idx);
}

void structured_coefficients(RobotSolver& solver, JointPathNode& node) {
  solver.path_terms(node.q, node.dq, node.ddq, node.a, node.b, node.c);
}

// The first singular node (in path order) is a PathError; the conditioning diagnostics otherwise.
void JointPathBuilder::diagnose(const std::vector<PathSample>& samples) {
  for (size_t idx = 0; idx < nodes_.size(); ++idx) {
    const JointPathNode& node = nodes_[idx];
    const int k = node.segment;
    if (singular_node(node, options_)) {
      std::ostringstream o;
      o.precision(8);
      o << "Jacobian numerically singular at s=" << node.s << " m (segment " << k + 1 << ", "
        << path_.segment(k).kind() << "), pose p=[" << samples[idx].point.p.transpose()
        << "]: smallest singular value " << node.sigma_min << " (singular_tol " << options_.singular_tol
        << "), q=" << vec(node.q, 8);
      throw PathError(o.str(), node.s, k);
    }
    if (node.sigma_min < diag_.min_sigma) {
      diag_.min_sigma = node.sigma_min;
      diag_.min_sigma_s = node.s;
      diag_.min_sigma_segment = k;
    }
    if (node.sigma_min < options_.ill_conditioned_tol) ++diag_.ill_conditioned_nodes;
  }
}

// The rows of node idx in the interpolation tables: g', g'', g''' (interpolate_jerk) and q, g', g'',
// a, b, c (interpolate).
void JointPathBuilder::fill_rows(size_t idx) {
  const int n = robot_.dof();
  const JointPathNode& nd = nodes_[idx];
  double* jrow = &jerk_table_[idx * static_cast<size_t>(3 * n)];
  for (int j = 0; j < n; ++j) {
    jrow[j] = nd.dq(j);
    jrow[n + j] = nd.ddq(j);
    jrow[2 * n + j] = nd.dddq(j);
  }
  double* row = &table_[idx * static_cast<size_t>(6 * n)];
  const VectorX* parts[6] = {&nd.q, &nd.dq, &nd.ddq, &nd.a, &nd.b, &nd.c};
  for (int p = 0; p < 6; ++p)
    for (int j = 0; j < n; ++j) row[p * n + j] = (*parts[p])(j);
}

}  // namespace tetraj::detail
