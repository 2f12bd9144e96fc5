#include "tetraj/joint_path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include "check.hpp"
#include "cubic_stencil.hpp"
#include "ik_detail.hpp"
#include "redundancy_detail.hpp"
#include "thread_pool.hpp"

namespace tetraj {
namespace detail {

Vector6 pose_error(const Pose& target, const Pose& current) {
  Vector6 e;
  e.head<3>() = target.p - current.p;
  // Rotation error as the rotation vector of R_target R^T (base frame); via the quaternion, which is
  // accurate down to round-off (KDL's GetRot is capped by KDL::epsilon).
  Eigen::Quaterniond qe(target.R * current.R.transpose());
  if (qe.w() < 0) qe.coeffs() = -qe.coeffs();
  const double n = qe.vec().norm();
  const double angle = 2.0 * std::atan2(n, qe.w());
  e.tail<3>() = n > 1e-300 ? Vector3(qe.vec() * (angle / n)) : Vector3(2.0 * qe.vec());
  return e;
}

std::string fmt_vec(const VectorX& v) {
  std::ostringstream o;
  o.precision(8);
  o << "[";
  for (int i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v(i);
  o << "]";
  return o.str();
}

}  // namespace detail

JointDerivatives joint_derivatives(RobotSolver& solver, const VectorX& q, const PathSample& sample,
                                   bool with_sigma) {
  const int n = solver.dof();
  if (n != 6)
    throw std::invalid_argument("joint_derivatives: needs a robot with 6 joints, got " + std::to_string(n));
  Pose P;
  Matrix6X J(6, n);
  solver.fk_jacobian(q, P, J);
  JointDerivatives d = detail::joint_derivatives_at(J, sample);
  if (with_sigma) d.sigma_min = detail::smallest_singular_value(J);
  return d;
}

namespace {

// The checks of the constructor's arguments, each about one field.
void validate(const RobotModel& robot, const VectorX& q_seed, const IkOptions& opt) {
  using detail::num;
  using detail::require;
  const int n = robot.dof();
  detail::validate_task(robot,
                        opt);  // a robot other than 6 joints for the pose: the flow (redundant_path.cpp)
  require(q_seed.size() == n && q_seed.allFinite(), "JointPath.q_seed", [&] {
    return detail::expected(std::to_string(n) + " finite values [rad]", detail::fmt_vec(q_seed));
  });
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
    detail::fail("IkOptions.min_nodes_per_segment",
                 "expected at most " + limit + " IK nodes in all on this path of " +
                     std::to_string(path.num_segments()) + " segments (min_nodes_per_segment <= " +
                     std::to_string(kMaxIkNodes / path.num_segments() - 1) + "), got " +
                     std::to_string(opt.min_nodes_per_segment) + " (" + detail::num(fixed) + " nodes)");
  // (each segment has at most min + L_k / ds + 2 nodes: this ds_min guarantees the bound)
  const double ds_min = path.length() / std::max(1.0, kMaxIkNodes - fixed - path.num_segments());
  detail::fail("IkOptions.ds",
               "expected a node spacing giving at most " + limit + " IK nodes on this path of length " +
                   detail::num(path.length(), detail::kMessageDigits) +
                   " m (ds >= " + detail::num(ds_min * 1.000001, 3) + " m), got " + detail::num(opt.ds) +
                   " (" + detail::num(nodes, detail::kMessageDigits) + " nodes)");
}

}  // namespace

/// The continuation state of the IK in path order: the last three solutions and the steps between them.
struct JointPath::Continuation {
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

JointPath::JointPath(const RobotModel& robot, const Path& path, const VectorX& q_seed, const IkOptions& opt)
    : robot_(robot), path_(path), options_(opt) {
  std::unique_ptr<detail::ThreadPool> pool;
  build(q_seed, pool);
}

JointPath::JointPath(const RobotModel& robot, const Path& path, const VectorX& q_seed, const IkOptions& opt,
                     std::unique_ptr<detail::ThreadPool>& pool)
    : robot_(robot), path_(path), options_(opt) {
  build(q_seed, pool);
}

void JointPath::build(const VectorX& q_seed, std::unique_ptr<detail::ThreadPool>& pool) {
  validate(robot_, q_seed, options_);
  check_grid_size(path_, options_);
  lay_out_nodes();
  if (!pool) pool = std::make_unique<detail::ThreadPool>(worker_count());
  std::vector<PathSample> samples(nodes_.size());
  redundant_ = detail::uses_flow(robot_.dof(), options_);
  if (redundant_)
    solve_redundant(q_seed, samples, *pool);
  else
    solve_nodes(q_seed, samples, *pool);
  diagnose(samples);
}

// Uniform nodes on every segment, at least min_nodes_per_segment intervals and at most ds apart.
void JointPath::lay_out_nodes() {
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
int JointPath::worker_count() const {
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
void JointPath::solve_nodes(const VectorX& q_seed, std::vector<PathSample>& samples,
                            detail::ThreadPool& pool) {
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
void JointPath::solve_in_path_order(RobotSolver& solver, const VectorX& q_seed,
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
void JointPath::solve_node(RobotSolver& solver, const PathSample& ps, double step, const VectorX& q_seed,
                           Continuation& c, JointPathNode& node, Matrix6X& J) {
  const Pose target{ps.orientation.R, ps.point.p};
  IkResult ik = detail::solve_ik_with_jacobian(solver, target, c.first ? q_seed : c.guess(step), options_, J);
  if (!ik.converged && !c.first) ik = detail::solve_ik_with_jacobian(solver, target, c.q_prev, options_, J);
  check_ik(ik, ps, node.segment, c.first ? q_seed : c.q_prev, c.first);
  node.q = ik.q;
  node.residual = ik.residual;
  record_node(node, ps, ik.iterations);
  c.push(node.q, step);
}

// PathError unless the IK converged and (after the first node) stayed on the branch of the previous one.
void JointPath::check_ik(const IkResult& ik, const PathSample& ps, int k, const VectorX& from,
                         bool first) const {
  if (!ik.converged) {
    std::ostringstream o;
    o.precision(8);
    o << "IK failed at s=" << ps.s << " m (segment " << k + 1 << ", " << path_.segment(k).kind()
      << "): pose p=[" << ps.point.p.transpose() << "] R=[" << ps.orientation.R.row(0) << "; "
      << ps.orientation.R.row(1) << "; " << ps.orientation.R.row(2) << "] not reached, residual "
      << ik.residual << " (tolerance " << options_.tolerance << ") after " << ik.iterations
      << " iterations from q=" << detail::fmt_vec(from) << (first ? " (the seed)" : "")
      << "; the pose is probably out of reach";
    throw PathError(o.str(), ps.s, k);
  }
  if (!first && (ik.q - from).cwiseAbs().maxCoeff() > 0.5) {
    std::ostringstream o;
    o.precision(8);
    o << "IK jumped by " << (ik.q - from).cwiseAbs().maxCoeff() << " rad between adjacent nodes at s=" << ps.s
      << " m (segment " << k + 1 << ", " << path_.segment(k).kind() << "), pose p=[" << ps.point.p.transpose()
      << "]: the path passes through or near a singularity or a branch change; q before "
      << detail::fmt_vec(from) << ", after " << detail::fmt_vec(ik.q);
    throw PathError(o.str(), ps.s, k);
  }
}

// The IK diagnostics of a solved node, and a PathError when a joint leaves its position limits.
void JointPath::record_node(const JointPathNode& node, const PathSample& ps, int iterations) {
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
        << "), pose p=[" << ps.point.p.transpose() << "]";
      throw PathError(o.str(), ps.s, k, i);
    }
    diag_.q_min(i) = std::min(diag_.q_min(i), qi);
    diag_.q_max(i) = std::max(diag_.q_max(i), qi);
  }
}

// g', g'', g''', sigma_min from the IK's Jacobian J at the node's q (one LU of J for all four), then
// a, b, c by three RNEA calls and the node's table rows; a singular node is left for diagnose().
void JointPath::derive_node(RobotSolver& solver, const PathSample& sample, const Matrix6X& J, size_t idx) {
  JointPathNode& node = nodes_[idx];
  const detail::Lu6 lu(J);
  detail::joint_rates_into(J, lu, sample, node.dq, node.ddq, &node.dddq);
  node.sigma_min = detail::smallest_singular_value(lu, J);
  if (detail::singular_node(node, options_)) return;
  detail::structured_coefficients(solver, node);
  fill_rows(idx);
}

void detail::structured_coefficients(RobotSolver& solver, JointPathNode& node) {
  solver.path_terms(node.q, node.dq, node.ddq, node.a, node.b, node.c);
}

// The first singular node (in path order) is a PathError; the conditioning diagnostics otherwise.
void JointPath::diagnose(const std::vector<PathSample>& samples) {
  for (size_t idx = 0; idx < nodes_.size(); ++idx) {
    const JointPathNode& node = nodes_[idx];
    const int k = node.segment;
    if (detail::singular_node(node, options_)) {
      std::ostringstream o;
      o.precision(8);
      o << "Jacobian numerically singular at s=" << node.s << " m (segment " << k + 1 << ", "
        << path_.segment(k).kind() << "), pose p=[" << samples[idx].point.p.transpose()
        << "]: smallest singular value " << node.sigma_min << " (singular_tol " << options_.singular_tol
        << "), q=" << detail::fmt_vec(node.q);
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
void JointPath::fill_rows(size_t idx) {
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

void JointPath::interpolate(int segment, double s, double* out, int first_block) const {
  const int n = robot_.dof();
  interpolate_rows(table_, 6 * n, segment, s, out, std::clamp(first_block, 0, 6) * n);
}

void JointPath::interpolate_jerk(int segment, double s, double* out) const {
  interpolate_rows(jerk_table_, 3 * robot_.dof(), segment, s, out, 0);
}

void JointPath::interpolate_rows(const detail::UninitVector<double>& table, int width, int segment, double s,
                                 double* out, int first_column) const {
  const size_t k = static_cast<size_t>(segment);
  const int first = offsets_[k];
  const int m = offsets_[k + 1] - first - 1;  // intervals on the segment (>= 3)
  const double x = std::clamp((s - path_.boundaries()[k]) / h_[k], 0.0, static_cast<double>(m));
  double w[4];
  const int j0 = detail::cubic_stencil(x, m, w);
  const double* r0 = &table[static_cast<size_t>(first + j0) * static_cast<size_t>(width)];
  const double* r1 = r0 + width;
  const double* r2 = r1 + width;
  const double* r3 = r2 + width;
  for (int i = first_column; i < width; ++i)
    out[i] = w[0] * r0[i] + w[1] * r1[i] + w[2] * r2[i] + w[3] * r3[i];
}

const JointPathNode& JointPath::nearest_node(int segment, double s) const {
  const size_t k = static_cast<size_t>(segment);
  const int first = offsets_[k];
  const int m = offsets_[k + 1] - first - 1;
  const int j = std::clamp(static_cast<int>(std::lround((s - path_.boundaries()[k]) / h_[k])), 0, m);
  return nodes_[static_cast<size_t>(first + j)];
}

JointPathTable JointPath::table() const {
  const Eigen::Index K = static_cast<Eigen::Index>(nodes_.size());
  const int n = robot_.dof();
  JointPathTable t;
  t.s.resize(K);
  t.segment.resize(K);
  t.sigma_min.resize(K);
  t.residual.resize(K);
  RowMatrixX* parts[7] = {&t.q, &t.dq, &t.ddq, &t.a, &t.b, &t.c, &t.dddq};
  for (RowMatrixX* p : parts) p->resize(K, n);
  for (Eigen::Index i = 0; i < K; ++i) {
    const JointPathNode& nd = nodes_[static_cast<size_t>(i)];
    t.s(i) = nd.s;
    t.segment(i) = nd.segment;
    t.sigma_min(i) = nd.sigma_min;
    t.residual(i) = nd.residual;
    const VectorX* src[7] = {&nd.q, &nd.dq, &nd.ddq, &nd.a, &nd.b, &nd.c, &nd.dddq};
    for (int p = 0; p < 7; ++p) parts[p]->row(i) = src[p]->transpose();
  }
  return t;
}

}  // namespace tetraj
