// Private helpers shared by the IK and the evaluator.
#pragma once

#include <cmath>
#include <string>
#include <utility>

#include "tetraj/types.hpp"

namespace tetraj::detail {

/// [p_target - p; rotation vector of R_target R^T], base frame.
Vector6 pose_error(const Pose& target, const Pose& current);
std::string fmt_vec(const VectorX& v);

using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// P A = L U of a 6 x 6 matrix by partial pivoting (L unit lower, U upper, packed in one matrix), in
/// fixed size: the IK's Newton step and the joint rates solve J x = t with it. The same algorithm and
/// operation order as Eigen's unblocked PartialPivLU (pivot: the first largest |entry| of the column;
/// the column below the pivot divided by it; a rank-one update), without its run-time sizes. A zero
/// pivot is left in U, so solve() then returns non-finite values (as Eigen's does).
class Lu6 {
 public:
  Lu6() = default;
  template <class Derived>
  explicit Lu6(const Eigen::MatrixBase<Derived>& A) {
    compute(A);
  }

  template <class Derived>
  void compute(const Eigen::MatrixBase<Derived>& A) {
    lu_ = A.template leftCols<6>();
    for (int i = 0; i < 6; ++i) perm_[i] = i;
    step<0>();
  }

  /// x = A^-1 b: the row exchanges, L y = P b forward, U x = y backward (column-oriented, as Eigen).
  Vector6 solve(const Vector6& b) const {
    double x[6];
    for (int i = 0; i < 6; ++i) x[i] = b(perm_[i]);
    forward_step<0>(x);
    backward_step<5>(x);
    return Vector6(x);
  }

  /// The packed factors (unit lower L below the diagonal, U on and above it) and the row exchanges:
  /// at step k rows k and pivot(k) were swapped.
  const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>& packed() const { return lu_; }
  int pivot(int k) const { return pivot_[k]; }

 private:
  // Elimination step K, unrolled at compile time (fixed loop bounds).
  template <int K>
  void step() {
    int p = K;
    double big = std::abs(lu_(K, K));
    for (int i = K + 1; i < 6; ++i)
      if (std::abs(lu_(i, K)) > big) {
        big = std::abs(lu_(i, K));
        p = i;
      }
    pivot_[K] = p;
    if (big != 0.0) {
      if (p != K) {
        lu_.row(K).swap(lu_.row(p));
        std::swap(perm_[K], perm_[p]);
      }
      for (int i = K + 1; i < 6; ++i) lu_(i, K) /= lu_(K, K);
    }
    for (int j = K + 1; j < 6; ++j)
      for (int i = K + 1; i < 6; ++i) lu_(i, j) -= lu_(i, K) * lu_(K, j);
    if constexpr (K < 5) step<K + 1>();
  }

  template <int J>
  void forward_step(double* x) const {
    for (int i = J + 1; i < 6; ++i) x[i] -= x[J] * lu_(i, J);
    if constexpr (J < 4) forward_step<J + 1>(x);
  }
  template <int J>
  void backward_step(double* x) const {
    x[J] /= lu_(J, J);
    for (int i = 0; i < J; ++i) x[i] -= x[J] * lu_(i, J);
    if constexpr (J > 0) backward_step<J - 1>(x);
  }

  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> lu_;  // row-major: a row exchange moves contiguous memory
  int pivot_[6] = {0, 1, 2, 3, 4, 5};
  int perm_[6] = {0, 1, 2, 3, 4, 5};  // row i of P A is row perm_[i] of A
};

}  // namespace tetraj::detail

#include "tetraj/joint_path.hpp"

namespace tetraj::detail {

/// The outcome of refine_ik() (IkResult without q, which is refined in place).
struct IkStatus {
  double residual = 0.0;  ///< |position error| + |rotation error| at q
  int iterations = 0;
  bool converged = false;
};

/// The full-pose IK of a 6-joint robot in place: q from the seed it holds to the solution (damped
/// Newton, as solve_ik(), to `tolerance` instead of options.tolerance), J the Jacobian at the returned q
/// (its last FK gives it), without heap allocation once q and J have their sizes. The caller checks that
/// the robot has 6 joints and q 6 values.
IkStatus refine_ik(RobotSolver& solver, const Pose& target, VectorX& q, const IkOptions& options,
                   double tolerance, Matrix6X& J);
/// solve_ik() that also returns the Jacobian at the returned q (computed by its last FK anyway).
IkResult solve_ik_with_jacobian(RobotSolver& solver, const Pose& target, const VectorX& seed,
                                const IkOptions& options, Matrix6X& J);
/// d^3/dt^3 of the tool position and d^2/dt^2 of the tool's angular velocity of a revolute chain at
/// joint rates qd, qdd and qddd = 0, from its Jacobian J (tool point, base frame) alone; J qddd + this is
/// the full value. *accel (when given) gets [p''; w'] = J qdd + Jdot qd.
Vector6 twist_jerk_bias(const Matrix6X& J, const VectorX& qd, const VectorX& qdd, Vector6* accel = nullptr);
/// Jdot(q, qd) qd = [p''; w'] at qdd = 0 (twist_jerk_bias()'s *accel, without the jerk terms).
Vector6 twist_accel_bias(const Matrix6X& J, const Vector6& qd);
/// g' = J^-1 [P'; w'] and g'' = J^-1 ([P''; w''] - Jdot g' g') at a configuration of a 6-joint robot
/// whose Jacobian J and its factors lu are known (no allocation).
void joint_rates_at(const Matrix6X& J, const Lu6& lu, const PathSample& sample, Vector6& dq, Vector6& ddq);
/// joint_rates_at() into the caller's vectors (sized once), and g''' into *dddq when given.
void joint_rates_into(const Matrix6X& J, const Lu6& lu, const PathSample& sample, VectorX& dq, VectorX& ddq,
                      VectorX* dddq);
/// joint_derivatives() at a configuration whose Jacobian J is already known (no SVD); g''' only when
/// with_jerk (dddq is left empty otherwise).
JointDerivatives joint_derivatives_at(const Matrix6X& J, const PathSample& sample, bool with_jerk = true);
/// sigma_min of a 6 x 6 Jacobian: 1 / sigma_max(J^-1) (an SVD when J is too close to singular for its LU),
/// from J's LU when it is known.
double smallest_singular_value(const Lu6& lu, const Matrix6X& J);
double smallest_singular_value(const Matrix6X& J);
/// A node the grid refuses (JointPath::diagnose()) and leaves without coefficients or table rows: its
/// sigma_min below IkOptions::singular_tol or not a number, or g', g'' not finite. One rule for the IK
/// grid and the redundant flow.
inline bool singular_node(const JointPathNode& node, const IkOptions& opt) {
  return !(node.sigma_min >= opt.singular_tol) || !node.dq.allFinite() || !node.ddq.allFinite();
}
/// The structured coefficients of a node from its q, g', g'': c = G(q), a = M g', b = M g'' + C(q, g') g'
/// (RobotSolver::path_terms).
void structured_coefficients(RobotSolver& solver, JointPathNode& node);

}  // namespace tetraj::detail
