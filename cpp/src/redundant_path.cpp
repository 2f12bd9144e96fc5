/// @file redundant_path.cpp
/// Redundant robots (more joints than the task has dimensions: a 7-DOF arm, or a 6-DOF arm with a tool
/// free about its axis): the velocity-level flow g' = A^+ r + (I - A^+ A) z(q), its exact g'' and g''', and
/// the grid integrated along s from the start (docs/redundancy.md).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "check.hpp"
#include "eval_detail.hpp"
#include "ik_detail.hpp"
#include "joint_path_build.hpp"
#include "path_text.hpp"
#include "redundancy_detail.hpp"
#include "thread_pool.hpp"

namespace tetraj {
namespace detail {
namespace {

Vector3 axis_error(const Vector3& a, const Vector3& a_d) {
  const Vector3 c = a.cross(a_d);
  const double sn = c.norm(), angle = std::atan2(sn, a.dot(a_d));
  if (sn < 1e-300) return Vector3::Zero();  // aligned (anti-aligned: no unique axis, refused by the residual)
  return c * (angle / sn);
}

}  // namespace

void validate_task(const RobotModel& robot, const IkOptions& opt) {
  const int n = robot.dof();
  // (IkTask and RedundancyObjective come from their names, by from_string: only a cast integer is
  // outside the tables)
  check_named(opt.task, "IkOptions.task");
  const int m = opt.task == IkTask::pose ? 6 : 5;
  require(n >= m, "IkOptions.task", [&] {
    return expected("a robot with at least " + std::to_string(m) + " joints for the task \"" +
                        to_string(opt.task) + "\" (" + std::to_string(m) + "-D)",
                    std::to_string(n));
  });
  check_named(opt.redundancy, "IkOptions.redundancy");
  require(opt.redundancy_gain >= 0 && std::isfinite(opt.redundancy_gain), "IkOptions.redundancy_gain", [&] {
    return expected("a finite gain >= 0 [1/m; 1/m^4 for manipulability]", num(opt.redundancy_gain));
  });
  require(opt.rest_posture.size() == 0 || (opt.rest_posture.size() == n && opt.rest_posture.allFinite()),
          "IkOptions.rest_posture", [&] {
            return expected(std::to_string(n) + " finite values [rad] (or none: the start)",
                            vec(opt.rest_posture, 0));
          });
  if (opt.redundancy == RedundancyObjective::joint_limits) {
    bool any = false;
    for (const JointLimits& J : robot.spec().joints)
      any = any || (std::isfinite(J.q_min) && std::isfinite(J.q_max));
    require(any, "IkOptions.redundancy",
            "\"joint_limits\" needs finite position limits on some joint (robot.q_min, q_max), got none");
  }
}

Task make_task(const RobotModel& robot, const IkOptions& opt, const VectorX& start) {
  Task t;
  t.n = robot.dof();
  t.axis = opt.task == IkTask::tool_axis;
  t.m = t.axis ? 5 : 6;
  t.weight = VectorX::Zero(t.n);
  t.centre = VectorX::Zero(t.n);
  if (opt.redundancy == RedundancyObjective::none) return t;
  t.gain = opt.redundancy_gain;
  t.manipulability = opt.redundancy == RedundancyObjective::manipulability;
  if (t.manipulability) return t;
  if (opt.redundancy == RedundancyObjective::rest_posture) {
    t.weight.setOnes();
    t.centre = opt.rest_posture.size() == t.n ? opt.rest_posture : start;
    return t;
  }
  for (int i = 0; i < t.n; ++i) {  // joint_limits: phi = 1/2 sum ((q_i - mid_i) / half range_i)^2
    const JointLimits& J = robot.spec().joints[static_cast<size_t>(i)];
    if (!std::isfinite(J.q_min) || !std::isfinite(J.q_max)) continue;
    const double half = 0.5 * (J.q_max - J.q_min);
    t.weight(i) = 1.0 / (half * half);
    t.centre(i) = 0.5 * (J.q_max + J.q_min);
  }
  return t;
}

void task_frame(RobotSolver& solver, const Task& task, const VectorX& q, const Pose& target, TaskFrame& f) {
  f.J.resize(6, task.n);
  solver.fk_jacobian(q, f.pose, f.J);
  f.A.resize(task.m, task.n);
  f.e.resize(task.m);
  if (!task.axis) {
    f.A = f.J;
    f.e = pose_error(target, f.pose);
    f.residual = f.e.head<3>().norm() + f.e.tail<3>().norm();
    return;
  }
  f.b1 = f.pose.R.col(0);
  f.b2 = f.pose.R.col(1);
  f.A.topRows<3>() = f.J.topRows<3>();
  f.A.row(3) = f.b1.transpose() * f.J.bottomRows<3>();
  f.A.row(4) = f.b2.transpose() * f.J.bottomRows<3>();
  const Vector3 ep = target.p - f.pose.p;
  const Vector3 a = f.pose.R.col(2), a_d = target.R.col(2);
  const Vector3 er = axis_error(a, a_d);
  f.e << ep, f.b1.dot(er), f.b2.dot(er);
  f.residual = ep.norm() + std::atan2(a.cross(a_d).norm(), a.dot(a_d));
}

IkResult project_to_task(RobotSolver& solver, const Task& task, const Pose& target, const VectorX& q0,
                         const IkOptions& opt, TaskFrame& f) {
  IkResult r;
  r.q = q0;
  task_frame(solver, task, r.q, target, f);
  r.residual = f.residual;
  double lambda = 0.0;
  TaskFrame trial;
  for (r.iterations = 0; r.iterations < opt.max_iterations && r.residual > opt.tolerance; ++r.iterations) {
    bool accepted = false;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
      MatrixX AAt = f.A * f.A.transpose();
      AAt.diagonal().array() += lambda * lambda;
      VectorX dq = f.A.transpose() * AAt.ldlt().solve(f.e);
      if (!dq.allFinite()) {
        lambda = lambda == 0.0 ? 1e-4 : lambda * 10.0;
        continue;
      }
      const double big = dq.cwiseAbs().maxCoeff();
      if (big > opt.max_step) dq *= opt.max_step / big;
      const VectorX q_try = r.q + dq;
      task_frame(solver, task, q_try, target, trial);
      if (trial.residual < r.residual) {
        r.q = q_try;
        f = trial;
        r.residual = trial.residual;
        lambda = lambda < 1e-5 ? 0.0 : lambda * 0.1;
        accepted = true;
      } else {
        lambda = lambda == 0.0 ? 1e-4 : lambda * 10.0;
      }
    }
    if (!accepted) break;
  }
  r.converged = r.residual <= opt.tolerance;
  return r;
}

namespace {

// The d-th derivative along s of the task rate r: [P^(d+1); w^(d+1)] for "pose" (w^(d+1): the path's
// omega', omega'', omega'''), [P^(d+1); (b1.w')^(d); (b2.w')^(d)] for "tool_axis", whose rows follow the
// tool's own axes b1, b2 (their derivatives in D; d = 0 needs none).
VectorX task_rate(const Task& task, const TaskFrame& f, const PathSample& ps, const TaskDerivatives* D,
                  int d) {
  const OrientationPoint& o = ps.orientation;
  const Vector3& p = d == 0 ? ps.point.dp : d == 1 ? ps.point.ddp : ps.point.dddp;
  VectorX r(task.m);
  if (!task.axis) {
    r << p, (d == 0 ? o.w1 : d == 1 ? o.w2 : o.w3);
    return r;
  }
  auto row = [&](const Vector3& b, const Vector3& b_1, const Vector3& b_2) {
    if (d == 0) return b.dot(o.w1);
    if (d == 1) return b_1.dot(o.w1) + b.dot(o.w2);
    return b_2.dot(o.w1) + 2.0 * b_1.dot(o.w2) + b.dot(o.w3);
  };
  if (d == 0) {
    r << p, row(f.b1, f.b1, f.b1), row(f.b2, f.b2, f.b2);
    return r;
  }
  r << p, row(f.b1, D->b1_1, D->b1_2), row(f.b2, D->b2_1, D->b2_2);
  return r;
}

// The secondary objective's z and its derivatives along the motion q' = v, q'' = a: the d-th one
// (quadratic: z = -k W (q - c), z' = -k W v, z'' = -k W a; manipulability: flow_kinematics.cpp).
VectorX secondary(const Task& task, const VectorX& q, const TaskFrame& f, const VectorX& v, const VectorX& a,
                  int d) {
  if (task.manipulability) {
    const ObjectiveJet o = manipulability_gradient(task, f, v, a, d);
    return d == 0 ? o.z : d == 1 ? o.z1 : o.z2;
  }
  const VectorX kw = task.gain * task.weight;
  return -kw.cwiseProduct(d == 0 ? VectorX(q - task.centre) : d == 1 ? v : a);
}

}  // namespace

// With G = A A^T: g' = z + A^T lam, lam = G^-1 (r - A z). Once along s: A g'' = r' - A' g' and
// g'' = z' + A'^T lam + A^T mu; twice: A g''' = r'' - 2 A' g'' - A'' g' and
// g''' = z'' + A''^T lam + 2 A'^T mu + A^T nu (each multiplier from its constraint).
JointDerivatives flow(const Task& task, const VectorX& q, const TaskFrame& f, const PathSample& ps, int order,
                      bool with_sigma) {
  const MatrixX& A = f.A;
  const Eigen::LDLT<MatrixX> G(A * A.transpose());
  const VectorX zero = VectorX::Zero(task.n);
  JointDerivatives d;
  const VectorX z = secondary(task, q, f, zero, zero, 0);
  const VectorX lambda = G.solve(task_rate(task, f, ps, nullptr, 0) - A * z);
  d.dq = z + A.transpose() * lambda;
  d.sigma_min = std::numeric_limits<double>::quiet_NaN();
  if (with_sigma) d.sigma_min = Eigen::JacobiSVD<MatrixX>(A).singularValues()(task.m - 1);
  if (order < 2) return d;
  const TaskDerivatives D1 = task_derivatives(task, f, d.dq, zero);  // A' (A'' needs g'')
  const VectorX w = secondary(task, q, f, d.dq, zero, 1) + D1.A1.transpose() * lambda;
  const VectorX mu = G.solve(task_rate(task, f, ps, &D1, 1) - D1.A1 * d.dq - A * w);
  d.ddq = w + A.transpose() * mu;
  if (order < 3) return d;
  const TaskDerivatives D2 = task_derivatives(task, f, d.dq, d.ddq);
  const VectorX u =
      secondary(task, q, f, d.dq, d.ddq, 2) + D2.A2.transpose() * lambda + 2.0 * D2.A1.transpose() * mu;
  const VectorX rho = task_rate(task, f, ps, &D2, 2) - 2.0 * D2.A1 * d.ddq - D2.A2 * d.dq;
  d.dddq = u + A.transpose() * G.solve(rho - A * u);
  return d;
}

}  // namespace detail

namespace {

// One RK4 step of the flow from (q, s0) to s0 + h on segment k (the target pose at each stage).
VectorX rk4_step(RobotSolver& solver, const detail::Task& task, const Path& path, int k, double s0, double h,
                 const VectorX& q) {
  detail::TaskFrame f;
  auto rate = [&](const VectorX& x, double s) {
    const PathSample ps = path.eval_on(k, s);
    detail::task_frame(solver, task, x, Pose{ps.orientation.R, ps.point.p}, f);
    return detail::flow(task, x, f, ps, 1, false).dq;
  };
  const VectorX k1 = rate(q, s0);
  const VectorX k2 = rate(q + 0.5 * h * k1, s0 + 0.5 * h);
  const VectorX k3 = rate(q + 0.5 * h * k2, s0 + 0.5 * h);
  const VectorX k4 = rate(q + h * k3, s0 + h);
  return q + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

[[noreturn]] void flow_failed(const Path& path, const PathSample& ps, int k, const IkResult& r,
                              const IkOptions& opt, bool first) {
  std::ostringstream o;
  o.precision(8);
  o << (first ? "IK failed at the start" : "the redundancy flow left the task") << " at s=" << ps.s
    << " m (segment " << k + 1 << ", " << path.segment(k).kind() << "): pose p=[" << ps.point.p.transpose()
    << "] not reached, residual " << r.residual << " (tolerance " << opt.tolerance << ") after "
    << r.iterations << " iterations" << (first ? " from the seed; the pose is probably out of reach" : "");
  throw PathError(o.str(), ps.s, k);
}

}  // namespace

// The nodes in path order: the start projected onto the task from the seed, then each node the RK4 step
// of the flow from the previous one, projected back onto the task (a correction of the integration
// error, ~1e-12 rad); g', g'', g''' at the node from the flow (into its table rows), a, b, c by RNEA.
void detail::JointPathBuilder::solve_redundant(const VectorX& q_seed, ThreadPool& pool) {
  RobotSolver solver(robot_);
  detail::Task task = detail::make_task(robot_, options_, q_seed);
  detail::TaskFrame f;
  VectorX q = q_seed;
  JointPathNode nd;
  for (size_t idx = 0; idx < num_nodes(); ++idx) {
    const int k = node_segment_[idx];
    const double h = h_[static_cast<size_t>(k)];
    const bool first = idx == 0, segment_start = static_cast<int>(idx) == offsets_[static_cast<size_t>(k)];
    if (segment_start) check_interrupt();
    const PathSample ps = sample(idx);
    const VectorX guess = first || segment_start ? q : rk4_step(solver, task, path_, k, ps.s - h, h, q);
    const IkResult r =
        detail::project_to_task(solver, task, Pose{ps.orientation.R, ps.point.p}, guess, options_, f);
    if (!r.converged) flow_failed(path_, ps, k, r, options_, first);
    if (first && options_.rest_posture.size() == 0) task = detail::make_task(robot_, options_, r.q);
    q = r.q;
    check_limits(q, ps, k);
    keep(idx, r);
    const JointDerivatives d = detail::flow(task, q, f, ps, 3, true);
    nd.dq = d.dq;
    nd.ddq = d.ddq;
    nd.dddq = d.dddq;
    nd.a = nd.b = nd.c = VectorX::Zero(robot_.dof());
    nd.sigma_min = node_sigma_[idx] = d.sigma_min;
    singular_[idx] = detail::singular_node(nd, options_) ? 1 : 0;
    fill_rows(idx, nd);  // (a, b, c below, from the rows' q, g', g'')
  }
  // a, b, c and the table rows need only the node itself: on the workers, in chunks of 64 nodes.
  const int N = static_cast<int>(num_nodes()), chunks = (N + 63) / 64, n = robot_.dof();
  std::vector<std::unique_ptr<RobotSolver>> solvers(static_cast<size_t>(pool.size()));
  auto coefficients = [&](int c, int worker) {
    std::unique_ptr<RobotSolver>& sv = solvers[static_cast<size_t>(worker)];
    if (!sv) sv = std::make_unique<RobotSolver>(robot_);
    check_interrupt();
    JointPathNode node;
    for (int i = 64 * c; i < std::min(N, 64 * (c + 1)); ++i) {
      const size_t idx = static_cast<size_t>(i);
      if (singular_[idx]) continue;  // diagnose() refuses it
      const double* r = row(idx);
      node.q = Eigen::Map<const VectorX>(r, n);
      node.dq = Eigen::Map<const VectorX>(r + n, n);
      node.ddq = Eigen::Map<const VectorX>(r + 2 * n, n);
      node.dddq = Eigen::Map<const VectorX>(r + 6 * n, n);
      detail::structured_coefficients(*sv, node);
      fill_rows(idx, node);
    }
  };
  pool.run(chunks, coefficients);
}

// The same g(s) as the grid, not an independent IK (which could pick another redundant solution): the
// grid's q interpolated at s, projected onto the task (a correction of the interpolation error only).
void detail::redundant_direct_sample(const Problem& P, EvalWorkspace::Impl& ws, const ProfileState& st,
                                     int segment) {
  const JointPath& jp = P.joint_path();
  const int n = ws.n;
  jp.interpolate(segment, st.s, ws.buf.data(), 0);
  for (int i = 0; i < n; ++i) ws.q(i) = ws.buf[static_cast<size_t>(i)];
  const Task task = make_task(jp.robot(), jp.options(), jp.q_start());
  const PathSample ps = P.path().eval_on(segment, st.s);
  IkOptions opt = jp.options();
  opt.tolerance *= 1e-2;
  TaskFrame f;
  const IkResult r = project_to_task(ws.solver, task, Pose{ps.orientation.R, ps.point.p}, ws.q, opt, f);
  if (!(r.residual <= jp.options().tolerance)) flow_failed(P.path(), ps, segment, r, jp.options(), false);
  ws.q = r.q;
  const JointDerivatives d = flow(task, ws.q, f, ps, 2, false);
  const double sd = st.sd, sdd = st.sdd;
  ws.qd = d.dq * sd;
  ws.qdd = d.ddq * (sd * sd) + d.dq * sdd;
  ws.solver.rnea(ws.q, ws.qd, ws.qdd, ws.tau);
  ws.tau += ws.mu.cwiseProduct(ws.qd);
}

}  // namespace tetraj
