/// @file flow_kinematics.cpp
/// The geometry a redundant robot's flow needs beyond the Jacobian (docs/redundancy.md): the task
/// matrix A and its first two derivatives along the motion (for g'' and g'''), and the manipulability
/// objective's z = k grad w with its first two derivatives along the motion, all from the Jacobian's own
/// columns (revolute chain, tool point, base frame).
#include <Eigen/Cholesky>
#include <cmath>

#include "redundancy_detail.hpp"

namespace tetraj::detail {
namespace {

// A vector and its first two derivatives along s (a truncated Taylor series); products by Leibniz.
struct Jet {
  Vector3 v = Vector3::Zero(), d1 = Vector3::Zero(), d2 = Vector3::Zero();
};
struct ScalarJet {
  double v = 0.0, d1 = 0.0, d2 = 0.0;
};

Jet cross(const Jet& a, const Jet& b) {
  return {a.v.cross(b.v), a.d1.cross(b.v) + a.v.cross(b.d1),
          a.d2.cross(b.v) + 2.0 * a.d1.cross(b.d1) + a.v.cross(b.d2)};
}
ScalarJet dot(const Jet& a, const Jet& b) {
  return {a.v.dot(b.v), a.d1.dot(b.v) + a.v.dot(b.d1), a.d2.dot(b.v) + 2.0 * a.d1.dot(b.d1) + a.v.dot(b.d2)};
}
Jet operator+(const Jet& a, const Jet& b) { return {a.v + b.v, a.d1 + b.d1, a.d2 + b.d2}; }

// A vector fixed in a link of angular velocity w and acceleration al: e' = w x e, e'' = al x e + w x e'.
Jet fixed_in(const Vector3& e, const Vector3& w, const Vector3& al) {
  const Vector3 d1 = w.cross(e);
  return {e, d1, al.cross(e) + w.cross(d1)};
}

// The chain along the motion q' = v, q'' = a: the unit axis z_i of each joint (fixed in link i-1), the
// tool point seen from axis i, R_i (the perpendicular from the axis: R_i = -z_i x (z_i x r_i) from the
// column [z_i x r_i; z_i] of J; R_i = sum_j>=i d_j with d_j = R_j - R_j+1 fixed in link j, as both ends
// lie on axes fixed in it), and the tool's x and y axes b1, b2 (fixed in the last link).
struct Chain {
  std::vector<Jet> z, R;
  Jet b1, b2;
};

Chain chain_along(const TaskFrame& f, const VectorX& v, const VectorX& a) {
  const int n = static_cast<int>(f.J.cols());
  Chain c;
  c.z.resize(static_cast<size_t>(n));
  c.R.resize(static_cast<size_t>(n));
  std::vector<Vector3> perp(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vector3 z = f.J.block<3, 1>(3, i);
    perp[static_cast<size_t>(i)] = -z.cross(Vector3(f.J.block<3, 1>(0, i)));
  }
  Vector3 w = Vector3::Zero(), al = Vector3::Zero();
  std::vector<Jet> d(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    c.z[k] = fixed_in(f.J.block<3, 1>(3, i), w, al);  // w, al of link i-1
    al += a(i) * c.z[k].v + v(i) * c.z[k].d1;
    w += v(i) * c.z[k].v;
    d[k] = fixed_in(i + 1 < n ? Vector3(perp[k] - perp[k + 1]) : perp[k], w, al);
  }
  Jet sum;
  for (int i = n - 1; i >= 0; --i) {
    sum = sum + d[static_cast<size_t>(i)];
    c.R[static_cast<size_t>(i)] = sum;
  }
  c.b1 = fixed_in(f.pose.R.col(0), w, al);
  c.b2 = fixed_in(f.pose.R.col(1), w, al);
  return c;
}

// A matrix and its first two derivatives along s.
struct MatrixJet {
  MatrixX v, d1, d2;
  MatrixJet(int rows, int cols)
      : v(MatrixX::Zero(rows, cols)), d1(MatrixX::Zero(rows, cols)), d2(MatrixX::Zero(rows, cols)) {}
  void put(int row, int col, const Jet& x) {
    v.block<3, 1>(row, col) = x.v;
    d1.block<3, 1>(row, col) = x.d1;
    d2.block<3, 1>(row, col) = x.d2;
  }
  void put(int row, int col, const ScalarJet& x) {
    v(row, col) = x.v;
    d1(row, col) = x.d1;
    d2(row, col) = x.d2;
  }
};

// One column of a task matrix from the linear and angular parts (t, u) of a Jacobian column: [t; u]
// for "pose", [t; b1.u; b2.u] for "tool_axis".
void put_column(MatrixJet& M, int col, const Task& task, const Chain& c, const Jet& t, const Jet& u) {
  M.put(0, col, t);
  if (!task.axis) {
    M.put(3, col, u);
    return;
  }
  M.put(3, col, dot(c.b1, u));
  M.put(4, col, dot(c.b2, u));
}

MatrixJet task_matrix(const Task& task, const Chain& c) {
  MatrixJet A(task.m, task.n);
  for (int j = 0; j < task.n; ++j) {
    const size_t k = static_cast<size_t>(j);
    put_column(A, j, task, c, cross(c.z[k], c.R[k]), c.z[k]);
  }
  return A;
}

// dA/dq_i along the motion. For a revolute chain, turning joint i rotates everything after it about
// z_i: column j >= i of J becomes z_i x [z_j x R_j; z_j] (R_j and z_j both turn; Jacobi identity), and
// for j < i only the tool point moves, by z_i x R_i, so the column's linear part becomes
// z_j x (z_i x R_i) and its angular part 0. The tool axes turn with every joint, db/dq_i = z_i x b: the
// rows b.z_j get 0 for j >= i (both turn alike) and (z_i x b).z_j for j < i.
MatrixJet task_matrix_partial(const Task& task, const Chain& c, int i) {
  MatrixJet D(task.m, task.n);
  const Jet& zi = c.z[static_cast<size_t>(i)];
  const Jet pi = cross(zi, c.R[static_cast<size_t>(i)]);
  const Jet db1 = cross(zi, c.b1), db2 = cross(zi, c.b2);
  for (int j = 0; j < task.n; ++j) {
    const Jet& zj = c.z[static_cast<size_t>(j)];
    if (j >= i) {
      D.put(0, j, cross(zi, cross(zj, c.R[static_cast<size_t>(j)])));
      if (!task.axis) D.put(3, j, cross(zi, zj));
    } else {
      D.put(0, j, cross(zj, pi));
      if (task.axis) {
        D.put(3, j, dot(db1, zj));
        D.put(4, j, dot(db2, zj));
      }
    }
  }
  return D;
}

}  // namespace

TaskDerivatives task_derivatives(const Task& task, const TaskFrame& f, const VectorX& v, const VectorX& a) {
  const Chain c = chain_along(f, v, a);
  const MatrixJet A = task_matrix(task, c);
  return {A.d1, A.d2, c.b1.d1, c.b1.d2, c.b2.d1, c.b2.d2};
}

ObjectiveJet manipulability_gradient(const Task& task, const TaskFrame& f, const VectorX& v, const VectorX& a,
                                     int order) {
  const Chain c = chain_along(f, v, a);
  const MatrixJet A = task_matrix(task, c);
  // G = A A^T, H = G^-1 and their derivatives; w = sqrt(det G), w' = w tau, tau = 1/2 tr(H G').
  const int m = task.m;
  const Eigen::LDLT<MatrixX> ldlt(A.v * A.v.transpose());
  const MatrixX H = ldlt.solve(MatrixX::Identity(m, m));
  MatrixX G1 = MatrixX::Zero(m, m), G2 = MatrixX::Zero(m, m);
  if (order >= 1) G1 = A.d1 * A.v.transpose() + A.v * A.d1.transpose();
  if (order >= 2) G2 = A.d2 * A.v.transpose() + 2.0 * A.d1 * A.d1.transpose() + A.v * A.d2.transpose();
  const MatrixX H1 = -H * G1 * H;
  const MatrixX H2 = -H * G2 * H + 2.0 * H * G1 * H * G1 * H;
  const double w = std::sqrt(std::max(0.0, ldlt.vectorD().prod()));
  const double tau = 0.5 * (H * G1).trace(), tau1 = 0.5 * (H1 * G1 + H * G2).trace();
  const double w1 = w * tau, w2 = w1 * tau + w * tau1;
  // dw/dq_i = w t_i, t_i = tr(H D_i A^T) with D_i = dA/dq_i, and tr(X D Y^T) = sum((X Y) o D) for a
  // symmetric X: t = sum(P0 o D), t' = sum(P1 o D + P0 o D'), t'' = sum(P2 o D + 2 P1 o D' + P0 o D'').
  const MatrixX P0 = H * A.v;
  const MatrixX P1 = H1 * A.v + H * A.d1;
  const MatrixX P2 = H2 * A.v + 2.0 * H1 * A.d1 + H * A.d2;
  ObjectiveJet out;
  out.value = w;
  out.z = VectorX::Zero(task.n);
  out.z1 = VectorX::Zero(task.n);
  out.z2 = VectorX::Zero(task.n);
  for (int i = 0; i < task.n; ++i) {
    const MatrixJet D = task_matrix_partial(task, c, i);
    const double t = P0.cwiseProduct(D.v).sum();
    const double t1 = (P1.cwiseProduct(D.v) + P0.cwiseProduct(D.d1)).sum();
    const double t2 = (P2.cwiseProduct(D.v) + 2.0 * P1.cwiseProduct(D.d1) + P0.cwiseProduct(D.d2)).sum();
    out.z(i) = task.gain * w * t;
    out.z1(i) = task.gain * (w1 * t + w * t1);
    out.z2(i) = task.gain * (w2 * t + 2.0 * w1 * t1 + w * t2);
  }
  return out;
}

}  // namespace tetraj::detail
