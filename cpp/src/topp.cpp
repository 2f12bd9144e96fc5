/// @file topp.cpp
/// canonical_rows(): the structured dynamics as TOPP-RA's canonical linear constraints (see topp.hpp).
#include "tetraj/topp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "check.hpp"

namespace tetraj {
namespace {

std::string num(double v) { return detail::num(v, detail::kTimingDigits); }

// The coefficients at one of the three points of every interval (rows: gridpoints).
struct SidePoint {
  RowMatrixX g1, g2, A, B, C;
  VectorX shift;    // (N+1,) how far the point lies from the near end [m]: 0, delta_i or 2 delta_i (0 at s_N)
  VectorX x_speed;  // joint-speed bound on x at the point
};

// Rows 0 ... N-1 from `rows` shifted by `offset` (0 or 1), row N from `last`'s last row.
RowMatrixX shifted(const RowMatrixX& rows, int offset, const RowMatrixX& last) {
  const Eigen::Index N1 = last.rows();
  RowMatrixX out(N1, last.cols());
  out.topRows(N1 - 1) = rows.middleRows(offset, N1 - 1);
  out.row(N1 - 1) = last.row(N1 - 1);
  return out;
}

// min over joints of (qd_max / |g'|)^2, capped at 1e12 (no finite bound where no joint moves).
VectorX speed_bound(const RowMatrixX& abs_g1, const VectorX& qd_max) {
  VectorX x(abs_g1.rows());
  for (Eigen::Index k = 0; k < abs_g1.rows(); ++k) {
    double m = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < abs_g1.cols(); ++i) {
      const double r = qd_max[i] / abs_g1(k, i);
      m = std::min(m, r * r);
    }
    x[k] = std::min(m, 1e12);
  }
  return x;
}

// x at the points of each interval from x at the gridpoints: near x_i, middle (x_i + x_{i+1}) / 2,
// far x_{i+1}; the last gridpoint its own.
VectorX at_point(const VectorX& x, int point) {
  const Eigen::Index N1 = x.size();
  VectorX out = x;
  for (Eigen::Index k = 0; k + 1 < N1; ++k)
    out[k] = point == 0 ? x[k] : point == 1 ? 0.5 * (x[k] + x[k + 1]) : x[k + 1];
  return out;
}

// The three points of every interval, with the coefficients on their side of a segment boundary.
std::vector<SidePoint> side_points(const Problem& problem, const VectorX& grid, const VectorX& qd_max) {
  const Eigen::Index N1 = grid.size();
  const PathCoefficients L = path_coefficients(problem, grid, Side::left);
  const PathCoefficients R = path_coefficients(problem, grid, Side::right);
  const VectorX mid_s = 0.5 * (grid.head(N1 - 1) + grid.tail(N1 - 1));
  const PathCoefficients M =
      path_coefficients(problem, mid_s, Side::right);  // no boundary inside an interval
  VectorX delta = VectorX::Zero(N1);
  delta.head(N1 - 1) = grid.tail(N1 - 1) - grid.head(N1 - 1);
  std::vector<SidePoint> p(3);
  p[0] = SidePoint{R.dq, R.ddq, R.a, R.b, R.c, VectorX::Zero(N1), {}};
  p[1] = SidePoint{shifted(M.dq, 0, L.dq),
                   shifted(M.ddq, 0, L.ddq),
                   shifted(M.a, 0, L.a),
                   shifted(M.b, 0, L.b),
                   shifted(M.c, 0, L.c),
                   delta,
                   {}};
  p[2] = SidePoint{shifted(L.dq, 1, L.dq),
                   shifted(L.ddq, 1, L.ddq),
                   shifted(L.a, 1, L.a),
                   shifted(L.b, 1, L.b),
                   shifted(L.c, 1, L.c),
                   2.0 * delta,
                   {}};
  const VectorX x_speed = speed_bound(L.dq.cwiseAbs().cwiseMax(R.dq.cwiseAbs()), qd_max);
  p[0].x_speed = x_speed;
  p[1].x_speed = speed_bound(p[1].g1.cwiseAbs(), qd_max);
  p[2].x_speed = at_point(x_speed, 2);
  return p;
}

// The friction term k sqrt(x) (k = mu g') between linear bounds in x on [0, x_max]:
// b_lo x + c_lo <= k sqrt(x) <= b_up x + c_up, the tangent at x0 on the side it bounds, the chord
// on the other.
struct FrictionBounds {
  RowMatrixX b_up, c_up, b_lo, c_lo;
};

FrictionBounds friction_bounds(const RowMatrixX& k, const VectorX& x0, const VectorX& x_max) {
  FrictionBounds f{RowMatrixX(k.rows(), k.cols()), RowMatrixX(k.rows(), k.cols()),
                   RowMatrixX(k.rows(), k.cols()), RowMatrixX(k.rows(), k.cols())};
  for (Eigen::Index r = 0; r < k.rows(); ++r) {
    const double r0 = std::sqrt(x0[r]), rmax = std::sqrt(x_max[r]);
    for (Eigen::Index i = 0; i < k.cols(); ++i) {
      const double kk = k(r, i);
      const double tangent_b = kk / (2.0 * r0), tangent_c = kk * r0 / 2.0, chord_b = kk / rmax;
      const bool pos = kk >= 0;
      f.b_up(r, i) = pos ? tangent_b : chord_b;
      f.c_up(r, i) = pos ? tangent_c : 0.0;
      f.b_lo(r, i) = pos ? chord_b : tangent_b;
      f.c_lo(r, i) = pos ? 0.0 : tangent_c;
    }
  }
  return f;
}

// The rows of one point: qdd <= qdd_max, -qdd <= qdd_max, tau <= tau_max, -tau <= tau_max, n columns
// each from column `col`. x_ref: the friction reference at the point (ToppFriction::bound).
void point_rows(const SidePoint& p, const VectorX& mu, const VectorX& qdd_max, const VectorX& tau_max,
                ToppFriction friction, const VectorX& x_ref, double x_floor, Eigen::Index col,
                ToppRows& out) {
  const Eigen::Index N1 = p.g1.rows(), n = p.g1.cols();
  const RowMatrixX zero = RowMatrixX::Zero(N1, n);
  FrictionBounds f{zero, zero, zero, zero};
  if (friction == ToppFriction::bound) {
    const RowMatrixX k = p.g1 * mu.asDiagonal();
    const VectorX x0 = x_ref.cwiseMax(x_floor).cwiseMin(p.x_speed);
    f = friction_bounds(k, x0, p.x_speed.cwiseMax(x0));
  }
  for (Eigen::Index r = 0; r < N1; ++r)
    for (Eigen::Index i = 0; i < n; ++i) {
      const double sh = p.shift[r], lq = qdd_max[i], lt = tau_max[i];
      const double au = p.g1(r, i) + sh * p.g2(r, i);  // qdd = g' u + g'' x, x = x_i + shift u
      const double bu = p.B(r, i) + f.b_up(r, i), bl = p.B(r, i) + f.b_lo(r, i);
      const double cols[4][3] = {
          {au / lq, p.g2(r, i) / lq, 0.0},
          {-au / lq, -p.g2(r, i) / lq, 0.0},
          {(p.A(r, i) + sh * bu) / lt, bu / lt, (p.C(r, i) + f.c_up(r, i)) / lt},     // tau + friction bound
          {-(p.A(r, i) + sh * bl) / lt, -bl / lt, -(p.C(r, i) + f.c_lo(r, i)) / lt},  // -tau - friction bound
      };
      for (int q = 0; q < 4; ++q) {
        out.a(r, col + q * n + i) = cols[q][0];
        out.b(r, col + q * n + i) = cols[q][1];
        out.c(r, col + q * n + i) = cols[q][2];
      }
    }
}

void check_rows_args(const VectorX& grid, double limit_margin, const VectorX& x_ref) {
  if (grid.size() < 2)
    throw std::invalid_argument("canonical_rows: grid has " + std::to_string(grid.size()) +
                                " gridpoints: expected >= 2");
  if (grid.size() > kMaxToppGridpoints) check_topp_gridpoints(static_cast<double>(grid.size()));
  if (!(limit_margin >= 0.0 && limit_margin < 1.0))
    throw InputError("canonical_rows.limit_margin",
                     "expected 0 <= limit_margin < 1, got " + num(limit_margin));
  if (x_ref.size() != 0 && x_ref.size() != grid.size())
    throw InputError("canonical_rows.x_ref", "expected none or one value per gridpoint (" +
                                                 std::to_string(grid.size()) + "), got " +
                                                 std::to_string(x_ref.size()));
}

}  // namespace

void check_topp_gridpoints(double count, const std::string& field) {
  if (!(count >= 3 && count <= kMaxToppGridpoints))
    throw InputError(field, "expected 3 ... " + format_count(kMaxToppGridpoints) + " gridpoints, got " +
                                (std::abs(count) < 9e18 && count == std::floor(count)
                                     ? std::to_string(static_cast<long long>(count))
                                     : format_number(count)));
}

ToppRows canonical_rows(const Problem& problem, const VectorX& grid, double limit_margin,
                        ToppFriction friction, const VectorX& x_ref) {
  check_rows_args(grid, limit_margin, x_ref);
  const int n = problem.robot().dof();
  const Eigen::Index N1 = grid.size();
  const VectorX lim = problem.limits().head(3 * n) * (1.0 - limit_margin);
  const VectorX tau_max = lim.segment(0, n), qd_max = lim.segment(n, n), qdd_max = lim.segment(2 * n, n);
  const std::vector<SidePoint> points = side_points(problem, grid, qd_max);
  ToppRows out;
  out.x_speed = points[0].x_speed;
  out.a.resize(N1, 1 + 12 * n);
  out.b.resize(N1, 1 + 12 * n);
  out.c.resize(N1, 1 + 12 * n);
  // Joint speed in the middle of the interval: x_i + delta_i u_i <= the bound there.
  out.a.col(0) = points[1].shift.cwiseQuotient(points[1].x_speed);
  out.b.col(0) = points[1].x_speed.cwiseInverse();
  out.c.col(0).setZero();
  double x_max = 0.0;  // the largest finite speed bound: the scale of the reference's floor
  bool any = false;
  for (Eigen::Index k = 0; k < N1; ++k)
    if (out.x_speed[k] < 1e12) {
      x_max = any ? std::max(x_max, out.x_speed[k]) : out.x_speed[k];
      any = true;
    }
  const double x_floor = 1e-9 * (any ? x_max : 1.0);  // keeps the tangent's slope finite
  const VectorX mu = problem.robot().viscous();
  for (int p = 0; p < 3; ++p) {
    const VectorX ref = x_ref.size() ? at_point(x_ref, p) : points[static_cast<size_t>(p)].x_speed;
    point_rows(points[static_cast<size_t>(p)], mu, qdd_max, tau_max, friction, ref, x_floor, 1 + 4 * n * p,
               out);
  }
  return out;
}

}  // namespace tetraj
