/// @file ik.cpp
/// The full-pose IK of a 6-joint robot (damped Newton on the Eigen chain's FK and Jacobian) and the joint
/// rates along the path at its solution: the routine of the grid's nodes and of every direct-mode sample,
/// in fixed size and without heap allocation per call (Lu6 instead of Eigen's run-time sized LU).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ik_detail.hpp"

namespace tetraj {
namespace {
double error_norm(const Vector6& e) { return e.head<3>().norm() + e.tail<3>().norm(); }
}  // namespace

IkResult solve_ik(RobotSolver& solver, const Pose& target, const VectorX& seed, const IkOptions& opt) {
  Matrix6X J(6, solver.dof());
  return detail::solve_ik_with_jacobian(solver, target, seed, opt, J);
}

namespace detail {

// Newton steps J dq = e (Levenberg-Marquardt dq = J^T (J J^T + lambda^2 I)^-1 e when the plain step
// fails to lower the residual), each step at most max_step per joint. J holds the Jacobian at q
// throughout, except while a trial point is tried: the trial's FK overwrites it, and a rejected
// trial puts back the copy J0 taken before.
IkStatus refine_ik(RobotSolver& solver, const Pose& target, VectorX& q, const IkOptions& opt,
                   double tolerance, Matrix6X& J) {
  IkStatus r;
  Pose P;
  solver.fk_jacobian(q, P, J);
  Vector6 e = pose_error(target, P);
  r.residual = error_norm(e);
  double lambda = 0.0;  // Levenberg-Marquardt damping: 0 gives the plain Newton step
  Lu6 lu;
  for (r.iterations = 0; r.iterations < opt.max_iterations && r.residual > tolerance; ++r.iterations) {
    const Vector6 q0 = q;
    const Matrix6 J0 = J.leftCols<6>();
    bool accepted = false;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
      Vector6 dq;
      if (lambda == 0.0) {
        lu.compute(J0);
        dq = lu.solve(e);
        if (!dq.allFinite()) {
          lambda = 1e-6;
          continue;
        }
      } else {
        Matrix6 A = J0 * J0.transpose();
        A.diagonal().array() += lambda * lambda;
        dq = J0.transpose() * A.ldlt().solve(e);
      }
      const double big = dq.cwiseAbs().maxCoeff();
      if (big > opt.max_step) dq *= opt.max_step / big;
      q = q0 + dq;
      solver.fk_jacobian(q, P, J);
      const Vector6 e_try = pose_error(target, P);
      const double res_try = error_norm(e_try);
      if (res_try < r.residual) {
        e = e_try;
        r.residual = res_try;
        lambda = lambda < 1e-5 ? 0.0 : lambda * 0.1;
        accepted = true;
      } else {
        q = q0;
        J.leftCols<6>() = J0;
        lambda = lambda == 0.0 ? 1e-4 : lambda * 10.0;
      }
    }
    if (!accepted) break;  // stuck in a local minimum of the residual: report, do not loop
  }
  r.converged = r.residual <= tolerance;
  return r;
}

IkResult solve_ik_with_jacobian(RobotSolver& solver, const Pose& target, const VectorX& seed,
                                const IkOptions& opt, Matrix6X& J) {
  const int n = solver.dof();
  if (seed.size() != n)
    throw InputError("solve_ik.seed",
                     "expected " + std::to_string(n) + " values, got " + std::to_string(seed.size()));
  if (n != 6)
    throw std::invalid_argument("solve_ik: full-pose IK needs a robot with 6 joints, got " +
                                std::to_string(n));
  IkResult r;
  r.q = seed;
  const IkStatus s = refine_ik(solver, target, r.q, opt, opt.tolerance, J);
  r.residual = s.residual;
  r.iterations = s.iterations;
  r.converged = s.converged;
  return r;
}

// Jdot g' is the tool acceleration at qdd = 0, from J alone (twist_accel_bias: a revolute chain, as the
// grid's g''' assumes too); a fraction of the cost of KDL's ChainJntToJacDotSolver.
void joint_rates_at(const Matrix6X& J, const Lu6& lu, const PathSample& sample, Vector6& dq, Vector6& ddq) {
  Vector6 x1, x2;
  x1 << sample.point.dp, sample.orientation.w1;
  x2 << sample.point.ddp, sample.orientation.w2;
  dq = lu.solve(x1);
  ddq = lu.solve(x2 - twist_accel_bias(J, dq));
}

void joint_rates_into(const Matrix6X& J, const Lu6& lu, const PathSample& sample, VectorX& dq, VectorX& ddq,
                      VectorX* dddq) {
  Vector6 d1, d2;
  joint_rates_at(J, lu, sample, d1, d2);
  dq = d1;
  ddq = d2;
  if (dddq) {
    Vector6 x3;
    x3 << sample.point.dddp, sample.orientation.w3;
    *dddq = lu.solve(x3 - twist_jerk_bias(J, dq, ddq));
  }
}

JointDerivatives joint_derivatives_at(const Matrix6X& J, const PathSample& sample, bool with_jerk) {
  JointDerivatives d;
  joint_rates_into(J, Lu6(J), sample, d.dq, d.ddq, with_jerk ? &d.dddq : nullptr);
  d.sigma_min = std::numeric_limits<double>::quiet_NaN();
  return d;
}

namespace {

// The largest eigenvalue of a symmetric tridiagonal 6 x 6 matrix (diagonal d, off-diagonal e): Newton's
// method on its characteristic polynomial p from an upper bound. Above the largest root of a
// polynomial with real roots the step x - p/p' = x - 1 / sum_i 1/(x - lambda_i) never passes it, so the
// iterates fall to it monotonically (linearly at first, then quadratically). p'/p from the pivots of
// T - x I = L D L^T: p = prod q_k, q_k = d_k - x - e_{k-1}^2 / q_{k-1}.
double largest_eigenvalue(const Eigen::Matrix<double, 6, 1>& d, const Eigen::Matrix<double, 5, 1>& e) {
  // The start: the lower of two upper bounds, Gershgorin's and the Frobenius norm (the closer one when a
  // single eigenvalue dominates, near a singularity).
  double x = 0.0, frobenius = 0.0;
  for (int k = 0; k < 6; ++k) {
    x = std::max(x, d(k) + (k > 0 ? std::abs(e(k - 1)) : 0.0) + (k < 5 ? std::abs(e(k)) : 0.0));
    frobenius += d(k) * d(k) + (k < 5 ? 2.0 * e(k) * e(k) : 0.0);
  }
  x = std::min(x, std::sqrt(frobenius)) * (1.0 + 1e-12);  // strictly above it: no zero pivot at the start
  for (int it = 0; it < 200; ++it) {
    double q = d(0) - x, dq = -1.0, ratio = dq / q;  // q_k and its derivative in x; sum of dq/q = p'/p
    for (int k = 1; k < 6; ++k) {
      const double e2 = e(k - 1) * e(k - 1);
      const double qn = d(k) - x - e2 / q;
      dq = -1.0 + e2 * dq / (q * q);
      q = qn;
      ratio += dq / q;
    }
    const double step = -1.0 / ratio;  // -p / p' < 0 above the largest eigenvalue
    if (!(step < 0.0)) return x;       // at it, to round-off (or NaN: the caller falls back to the SVD)
    x += step;
    if (-step <= 1e-16 * x) return x;
  }
  return x;
}

// The diagonal d and off-diagonal e of a tridiagonal matrix similar to the symmetric A (overwritten):
// Householder reflections H = I - beta v v^T applied from both sides to the trailing block, column by
// column (the eigenvalues only: neither Q nor the sign of e is kept). Fixed-size loops, no temporaries:
// Eigen's Tridiagonalization allocated its Householder vectors on the heap (3.4 k of sigma_min's 5.7 k
// instructions per grid node).
void tridiagonal_form(Matrix6& A, Eigen::Matrix<double, 6, 1>& d, Eigen::Matrix<double, 5, 1>& e) {
  constexpr int n = 6;
  for (int k = 0; k < n - 2; ++k) {
    double v[n], norm2 = 0.0;
    for (int i = k + 1; i < n; ++i) {
      v[i] = A(i, k);
      norm2 += v[i] * v[i];
    }
    const double x0 = v[k + 1], tail2 = norm2 - x0 * x0;
    d(k) = A(k, k);
    if (!(tail2 > 0.0)) {  // already tridiagonal in this column
      e(k) = x0;
      continue;
    }
    const double alpha = x0 > 0.0 ? -std::sqrt(norm2) : std::sqrt(norm2);  // the new e(k), no cancellation
    v[k + 1] = x0 - alpha;
    const double beta = 1.0 / (norm2 - x0 * alpha);  // 2 / v^T v, v^T v = 2 (norm2 - x0 alpha)
    e(k) = alpha;
    double p[n], K = 0.0;  // p = beta A v, K = beta / 2 v^T p
    for (int i = k + 1; i < n; ++i) {
      double sum = 0.0;
      for (int j = k + 1; j < n; ++j) sum += A(i, j) * v[j];
      p[i] = beta * sum;
      K += v[i] * p[i];
    }
    K *= 0.5 * beta;
    for (int i = k + 1; i < n; ++i) p[i] -= K * v[i];  // w = p - K v; A <- A - v w^T - w v^T
    for (int i = k + 1; i < n; ++i)
      for (int j = k + 1; j < n; ++j) A(i, j) -= v[i] * p[j] + p[i] * v[j];
  }
  d(n - 2) = A(n - 2, n - 2);
  d(n - 1) = A(n - 1, n - 1);
  e(n - 2) = A(n - 1, n - 2);
}

}  // namespace

// 1 / sigma_max(J^-1): the largest eigenvalue of J^-T J^-1 is as accurate as an SVD of J (relative
// error ~ eps kappa, against eps kappa^2 for the smallest of J^T J) at a fraction of the cost of
// Eigen's JacobiSVD; the SVD when J is too close to singular for its LU. J^-1 column by column from
// the LU the derivatives use, J^-T J^-1 as a lazy fixed-size product, its Householder tridiagonal
// form (tridiagonal_form()), and the largest eigenvalue of that by Newton (largest_eigenvalue(): only the one
// needed, at a quarter of the implicit QR's instructions).
double smallest_singular_value(const Lu6& lu, const Matrix6X& J) {
  Matrix6 inv;
  for (int j = 0; j < 6; ++j) inv.col(j) = lu.solve(Vector6::Unit(j));
  Matrix6 M = inv.transpose().lazyProduct(inv);
  Eigen::Matrix<double, 6, 1> d;
  Eigen::Matrix<double, 5, 1> e;
  tridiagonal_form(M, d, e);
  const double sigma = 1.0 / std::sqrt(largest_eigenvalue(d, e));
  if (inv.allFinite() && std::isfinite(sigma) && sigma > 0.0) return sigma;
  return Eigen::JacobiSVD<Matrix6>(J.leftCols<6>()).singularValues()(5);
}

double smallest_singular_value(const Matrix6X& J) { return smallest_singular_value(Lu6(J), J); }

}  // namespace detail
}  // namespace tetraj
