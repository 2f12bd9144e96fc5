/// @file redundant_path.cpp
/// Redundant robots (more joints than the task has dimensions: a 7-DOF arm, or a 6-DOF arm with a tool
/// free about its axis): the velocity-level flow g' = A^+ r + (I - A^+ A) z(q), its exact g'', and the
/// grid integrated along s from the start (docs/redundancy.md).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <sstream>

#include "eval_detail.hpp"
#include "ik_detail.hpp"
#include "redundancy_detail.hpp"

namespace tetraj {
namespace detail {
namespace {

[[noreturn]] void bad(const std::string& name, const std::string& detail) {
  throw InputError("IkOptions." + name, detail);
}

Vector3 axis_error(const Vector3& a, const Vector3& a_d) {
  const Vector3 c = a.cross(a_d);
  const double sn = c.norm(), angle = std::atan2(sn, a.dot(a_d));
  if (sn < 1e-300) return Vector3::Zero();  // aligned (anti-aligned: no unique axis, refused by the residual)
  return c * (angle / sn);
}

}  // namespace

void validate_task(const RobotModel& robot, const IkOptions& opt) {
  const int n = robot.dof();
  if (opt.task != "pose" && opt.task != "tool_axis")
    bad("task", "expected \"pose\" or \"tool_axis\", got \"" + opt.task + "\"");
  const int m = opt.task == "pose" ? 6 : 5;
  if (n < m)
    bad("task", "expected a robot with at least " + std::to_string(m) + " joints for the task \"" + opt.task +
                    "\" (" + std::to_string(m) + "-D), got " + std::to_string(n));
  if (opt.redundancy != "rest_posture" && opt.redundancy != "joint_limits" && opt.redundancy != "none")
    bad("redundancy",
        "expected \"rest_posture\", \"joint_limits\" or \"none\", got \"" + opt.redundancy + "\"");
  if (!(opt.redundancy_gain >= 0) || !std::isfinite(opt.redundancy_gain))
    bad("redundancy_gain", "expected a finite gain >= 0 [1/m], got " + format_number(opt.redundancy_gain));
  if (opt.rest_posture.size() != 0 && (opt.rest_posture.size() != n || !opt.rest_posture.allFinite()))
    bad("rest_posture", "expected " + std::to_string(n) + " finite values [rad] (or none: the start), got " +
                            fmt_vec(opt.rest_posture));
  if (opt.redundancy == "joint_limits") {
    bool any = false;
    for (const JointLimits& J : robot.spec().joints)
      any = any || (std::isfinite(J.q_min) && std::isfinite(J.q_max));
    if (!any)
      bad("redundancy",
          "\"joint_limits\" needs finite position limits on some joint (robot.q_min, q_max), got none");
  }
}

Task make_task(const RobotModel& robot, const IkOptions& opt, const VectorX& start) {
  Task t;
  t.n = robot.dof();
  t.axis = opt.task == "tool_axis";
  t.m = t.axis ? 5 : 6;
  t.weight = VectorX::Zero(t.n);
  t.centre = VectorX::Zero(t.n);
  if (opt.redundancy == "none") return t;
  t.gain = opt.redundancy_gain;
  if (opt.redundancy == "rest_posture") {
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

double objective(const Task& task, const VectorX& q) {
  const VectorX d = q - task.centre;
  return 0.5 * d.dot(task.weight.cwiseProduct(d));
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

JointDerivatives flow(RobotSolver& solver, const Task& task, const VectorX& q, const TaskFrame& f,
                      const PathSample& ps, bool with_ddq, bool with_sigma) {
  const Vector3& w1 = ps.orientation.w1;
  VectorX r(task.m);
  if (task.axis)
    r << ps.point.dp, f.b1.dot(w1), f.b2.dot(w1);
  else
    r << ps.point.dp, w1;
  const VectorX kw = task.gain * task.weight;
  const VectorX z = -kw.cwiseProduct(q - task.centre);
  const Eigen::LDLT<MatrixX> AAt(f.A * f.A.transpose());
  const VectorX lambda = AAt.solve(r - f.A * z);
  JointDerivatives d;
  d.dq = z + f.A.transpose() * lambda;
  d.sigma_min = std::numeric_limits<double>::quiet_NaN();
  if (with_sigma) d.sigma_min = Eigen::JacobiSVD<MatrixX>(f.A).singularValues()(task.m - 1);
  if (!with_ddq) return d;
  // A v' = rho (the constraint differentiated along s) and v' = w + A^T mu, w = z' + A'^T lambda.
  const Matrix6X Jd = solver.jacobian_dot(q, d.dq);
  const Vector6 Jdv = Jd * d.dq;
  VectorX rho(task.m);
  MatrixX Ad(task.m, task.n);
  if (task.axis) {
    const Vector3 w = f.J.bottomRows<3>() * d.dq;  // the tool's angular velocity per unit s
    const Vector3 wb1 = w.cross(f.b1), wb2 = w.cross(f.b2);
    rho << ps.point.ddp - Jdv.head<3>(), f.b1.dot(ps.orientation.w2 - Jdv.tail<3>()) - wb1.dot(w - w1),
        f.b2.dot(ps.orientation.w2 - Jdv.tail<3>()) - wb2.dot(w - w1);
    Ad.topRows<3>() = Jd.topRows<3>();
    Ad.row(3) = wb1.transpose() * f.J.bottomRows<3>() + f.b1.transpose() * Jd.bottomRows<3>();
    Ad.row(4) = wb2.transpose() * f.J.bottomRows<3>() + f.b2.transpose() * Jd.bottomRows<3>();
  } else {
    rho << ps.point.ddp - Jdv.head<3>(), ps.orientation.w2 - Jdv.tail<3>();
    Ad = Jd;
  }
  const VectorX w = -kw.cwiseProduct(d.dq) + Ad.transpose() * lambda;
  d.ddq = w + f.A.transpose() * AAt.solve(rho - f.A * w);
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
    return detail::flow(solver, task, x, f, ps, false, false).dq;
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

namespace {

// g''' of a redundant robot's grid (its flow gives g' and g'' exactly, not g'''): a finite difference of
// g'' along each segment's own nodes (g'' jumps at the boundaries, so a stencil never crosses one): the
// 5-point 4th-order stencil, central inside and one-sided at the two nodes next to each end; on a
// segment of 3 intervals, the derivative of the cubic through its 4 nodes (3rd order).
void finite_difference_jerk(std::vector<JointPathNode>& nodes, const std::vector<int>& offsets,
                            const std::vector<double>& h) {
  for (size_t k = 0; k + 1 < offsets.size(); ++k) {
    const int first = offsets[k];
    const int m = offsets[k + 1] - first - 1;
    const double hk = h[k];
    auto f = [&](int j) -> const VectorX& { return nodes[static_cast<size_t>(first + j)].ddq; };
    for (int j = 0; j <= m; ++j) {
      VectorX& out = nodes[static_cast<size_t>(first + j)].dddq;
      if (m >= 4) {
        if (j >= 2 && j <= m - 2)
          out = (f(j - 2) - 8.0 * f(j - 1) + 8.0 * f(j + 1) - f(j + 2)) / (12.0 * hk);
        else if (j == 0)
          out = (-25.0 * f(0) + 48.0 * f(1) - 36.0 * f(2) + 16.0 * f(3) - 3.0 * f(4)) / (12.0 * hk);
        else if (j == 1)
          out = (-3.0 * f(0) - 10.0 * f(1) + 18.0 * f(2) - 6.0 * f(3) + f(4)) / (12.0 * hk);
        else if (j == m - 1)
          out = (3.0 * f(m) + 10.0 * f(m - 1) - 18.0 * f(m - 2) + 6.0 * f(m - 3) - f(m - 4)) / (12.0 * hk);
        else
          out = (25.0 * f(m) - 48.0 * f(m - 1) + 36.0 * f(m - 2) - 16.0 * f(m - 3) + 3.0 * f(m - 4)) /
                (12.0 * hk);
      } else {  // m == 3
        static const double c[4][4] = {{-11, 18, -9, 2}, {-2, -3, 6, -1}, {1, -6, 3, 2}, {-2, 9, -18, 11}};
        out = (c[j][0] * f(0) + c[j][1] * f(1) + c[j][2] * f(2) + c[j][3] * f(3)) / (6.0 * hk);
      }
    }
  }
}

}  // namespace

// The nodes in path order: the start projected onto the task from the seed, then each node the RK4 step
// of the flow from the previous one, projected back onto the task (a correction of the integration
// error, ~1e-12 rad); g', g'' at the node from the flow, a, b, c by RNEA; g''' by differences of g''.
void JointPath::solve_redundant(const VectorX& q_seed, std::vector<PathSample>& samples) {
  RobotSolver solver(robot_);
  detail::Task task = detail::make_task(robot_, options_, q_seed);
  detail::TaskFrame f;
  VectorX q = q_seed;
  for (int k = 0; k < path_.num_segments(); ++k) {
    const size_t ks = static_cast<size_t>(k);
    const int m = offsets_[ks + 1] - offsets_[ks] - 1;
    check_interrupt();
    for (int j = 0; j <= m; ++j) {
      const size_t idx = static_cast<size_t>(offsets_[ks] + j);
      JointPathNode& node = nodes_[idx];
      const double s = j == m ? path_.boundaries()[ks + 1] : path_.boundaries()[ks] + j * h_[ks];
      const PathSample ps = path_.eval_on(k, s);
      samples[idx] = ps;
      node.s = ps.s;
      node.segment = k;
      const bool first = idx == 0;
      const VectorX guess =
          first || j == 0 ? q : rk4_step(solver, task, path_, k, node.s - h_[ks], h_[ks], q);
      const IkResult r =
          detail::project_to_task(solver, task, Pose{ps.orientation.R, ps.point.p}, guess, options_, f);
      if (!r.converged) flow_failed(path_, ps, k, r, options_, first);
      if (first && options_.rest_posture.size() == 0) task = detail::make_task(robot_, options_, r.q);
      q = r.q;
      node.q = q;
      node.residual = r.residual;
      record_node(node, ps, r.iterations);
      const JointDerivatives d = detail::flow(solver, task, q, f, ps, true, true);
      node.dq = d.dq;
      node.ddq = d.ddq;
      node.sigma_min = d.sigma_min;
      if (node.sigma_min >= options_.singular_tol && node.dq.allFinite() && node.ddq.allFinite())
        detail::structured_coefficients(solver, node);
    }
  }
  finite_difference_jerk(nodes_, offsets_, h_);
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
  const JointDerivatives d = flow(ws.solver, task, ws.q, f, ps, true, false);
  const double sd = st.sd, sdd = st.sdd;
  ws.qd = d.dq * sd;
  ws.qdd = d.ddq * (sd * sd) + d.dq * sdd;
  ws.solver.rnea(ws.q, ws.qd, ws.qdd, ws.tau);
  ws.tau += ws.mu.cwiseProduct(ws.qd);
}

}  // namespace tetraj
