#include "tetraj/joint_path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include "cubic_stencil.hpp"
#include "ik_detail.hpp"
#include "joint_path_build.hpp"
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

JointPath::JointPath(const RobotModel& robot, const Path& path, const VectorX& q_seed, const IkOptions& opt)
    : robot_(robot), path_(path), options_(opt) {
  std::unique_ptr<detail::ThreadPool> pool;
  detail::JointPathBuilder(*this).build(q_seed, pool);
}

JointPath::JointPath(const RobotModel& robot, const Path& path, const VectorX& q_seed, const IkOptions& opt,
                     std::unique_ptr<detail::ThreadPool>& pool)
    : robot_(robot), path_(path), options_(opt) {
  detail::JointPathBuilder(*this).build(q_seed, pool);
}

std::vector<JointPathNode> JointPath::nodes() const {
  const int n = robot_.dof();
  std::vector<JointPathNode> out(num_nodes());
  for (size_t k = 0; k < out.size(); ++k) {
    JointPathNode& nd = out[k];
    nd.s = node_s_[k];
    nd.segment = node_segment_[k];
    nd.sigma_min = node_sigma_[k];
    nd.residual = node_residual_[k];
    const double* row = table_row(k);
    VectorX* parts[6] = {&nd.q, &nd.dq, &nd.ddq, &nd.a, &nd.b, &nd.c};
    for (int p = 0; p < 6; ++p) *parts[p] = Eigen::Map<const VectorX>(row + p * n, n);
    nd.dddq = Eigen::Map<const VectorX>(dddq_row(k), n);
  }
  return out;
}

void JointPath::interpolate(int segment, double s, double* out, int first_block) const {
  const int n = robot_.dof();
  interpolate_columns(segment, s, std::clamp(first_block, 0, 6) * n, 6 * n, out, 0);
}

void JointPath::interpolate_jerk(int segment, double s, double* out) const {
  const int n = robot_.dof();
  interpolate_columns(segment, s, n, 3 * n, out, n);          // g', g''
  interpolate_columns(segment, s, 6 * n, 7 * n, out, 4 * n);  // g'''
}

void JointPath::interpolate_columns(int segment, double s, int first_column, int last_column, double* out,
                                    int shift) const {
  const size_t k = static_cast<size_t>(segment);
  const int first = offsets_[k];
  const int m = offsets_[k + 1] - first - 1;  // intervals on the segment (>= 3)
  const double x = std::clamp((s - path_.boundaries()[k]) / h_[k], 0.0, static_cast<double>(m));
  double w[4];
  const int j0 = detail::cubic_stencil(x, m, w);
  const size_t width = static_cast<size_t>(kBlocks * robot_.dof());
  const double* r0 = &table_[static_cast<size_t>(first + j0) * width];
  const double* r1 = r0 + width;
  const double* r2 = r1 + width;
  const double* r3 = r2 + width;
  for (int i = first_column; i < last_column; ++i)
    out[i - shift] = w[0] * r0[i] + w[1] * r1[i] + w[2] * r2[i] + w[3] * r3[i];
}

Eigen::Map<const VectorX> JointPath::nearest_q(int segment, double s) const {
  const size_t k = static_cast<size_t>(segment);
  const int first = offsets_[k];
  const int m = offsets_[k + 1] - first - 1;
  const int j = std::clamp(static_cast<int>(std::lround((s - path_.boundaries()[k]) / h_[k])), 0, m);
  return Eigen::Map<const VectorX>(table_row(static_cast<size_t>(first + j)), robot_.dof());
}

JointPathTable JointPath::table() const {
  const Eigen::Index K = static_cast<Eigen::Index>(num_nodes());
  const int n = robot_.dof();
  JointPathTable t;
  t.s = Eigen::Map<const VectorX>(node_s_.data(), K);
  t.segment = Eigen::Map<const Eigen::VectorXi>(node_segment_.data(), K);
  t.sigma_min = Eigen::Map<const VectorX>(node_sigma_.data(), K);
  t.residual = Eigen::Map<const VectorX>(node_residual_.data(), K);
  RowMatrixX* parts[7] = {&t.q, &t.dq, &t.ddq, &t.a, &t.b, &t.c, &t.dddq};
  for (RowMatrixX* p : parts) p->resize(K, n);
  for (Eigen::Index i = 0; i < K; ++i) {
    const double* row = table_row(static_cast<size_t>(i));
    for (int p = 0; p < 6; ++p) parts[p]->row(i) = Eigen::Map<const Eigen::RowVectorXd>(row + p * n, n);
    t.dddq.row(i) = Eigen::Map<const Eigen::RowVectorXd>(dddq_row(static_cast<size_t>(i)), n);
  }
  return t;
}

}  // namespace tetraj
