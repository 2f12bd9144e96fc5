// Fixed-size 6 x 6 LU of the IK's Newton step and the joint rates (internal).
#pragma once

#include <cmath>
#include <utility>

#include "tetraj/types.hpp"

namespace tetraj::detail {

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
