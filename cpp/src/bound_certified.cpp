/// @file bound_certified.cpp
/// The certified relaxation of bound_problem() (see bound.hpp): interval means, exact coefficient
/// ranges of the cubic interpolation, and the tent of the path acceleration bound.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bound_detail.hpp"
#include "check.hpp"

namespace tetraj::detail {
namespace {

// A coefficient on one interval: its range, its value in the middle and the largest deviation from it.
struct Range {
  double lo = 0.0, hi = 0.0, mid = 0.0, dev = 0.0;
};

// The cubic through f(0), f(1/3), f(2/3), f(1) (exact: the coefficient is a cubic on an IK cell) and
// its exact range on [0, 1], padded by 1e-9 of its size against rounding.
Range cubic_range(double f0, double f1, double f2, double f3) {
  // power basis p(t) = c0 + c1 t + c2 t^2 + c3 t^3 (the inverse Vandermonde of 0, 1/3, 2/3, 1)
  const double c0 = f0, c1 = (-11.0 * f0 + 18.0 * f1 - 9.0 * f2 + 2.0 * f3) / 2.0,
               c2 = 9.0 * (2.0 * f0 - 5.0 * f1 + 4.0 * f2 - f3) / 2.0,
               c3 = 9.0 * (-f0 + 3.0 * f1 - 3.0 * f2 + f3) / 2.0;
  auto p = [&](double t) { return c0 + t * (c1 + t * (c2 + t * c3)); };
  Range r;
  r.lo = std::min(f0, f3);
  r.hi = std::max(f0, f3);
  auto visit = [&](double t) {
    if (t > 0.0 && t < 1.0) {
      r.lo = std::min(r.lo, p(t));
      r.hi = std::max(r.hi, p(t));
    }
  };
  const double qa = 3.0 * c3, qb = 2.0 * c2, qc = c1;  // p'(t) = qa t^2 + qb t + qc
  if (std::abs(qa) < 1e-14 * (std::abs(qb) + std::abs(qc))) {
    if (qb != 0.0) visit(-qc / qb);
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      visit((-qb + std::sqrt(disc)) / (2.0 * qa));
      visit((-qb - std::sqrt(disc)) / (2.0 * qa));
    }
  }
  const double pad = 1e-9 * (std::abs(f0) + std::abs(f1) + std::abs(f2) + std::abs(f3)) + 1e-300;
  r.lo -= pad;
  r.hi += pad;
  r.mid = p(0.5);
  r.dev = std::max(r.hi - r.mid, r.mid - r.lo);
  return r;
}

// The ranges of g', g'', a, b, c of every joint on every interval: (N, n) each.
struct IntervalRanges {
  std::vector<std::vector<Range>> g1, g2, a, b, c;  // [interval][joint]
};

IntervalRanges interval_ranges(const Problem& problem, const VectorX& grid) {
  const Eigen::Index N = grid.size() - 1;
  const VectorX s0 = grid.head(N), delta = grid.tail(N) - grid.head(N);
  const PathCoefficients P0 = path_coefficients(problem, s0, Side::right);
  const PathCoefficients P1 = path_coefficients(problem, VectorX(s0 + delta / 3.0), Side::right);
  const PathCoefficients P2 = path_coefficients(problem, VectorX(s0 + 2.0 * delta / 3.0), Side::right);
  const PathCoefficients P3 = path_coefficients(problem, grid.tail(N), Side::left);
  IntervalRanges out;
  auto fill = [&](std::vector<std::vector<Range>>& dst, const RowMatrixX PathCoefficients::* f) {
    dst.assign(static_cast<size_t>(N), std::vector<Range>(static_cast<size_t>(P0.dq.cols())));
    for (Eigen::Index k = 0; k < N; ++k)
      for (Eigen::Index j = 0; j < P0.dq.cols(); ++j)
        dst[static_cast<size_t>(k)][static_cast<size_t>(j)] =
            cubic_range((P0.*f)(k, j), (P1.*f)(k, j), (P2.*f)(k, j), (P3.*f)(k, j));
  };
  fill(out.g1, &PathCoefficients::dq);
  fill(out.g2, &PathCoefficients::ddq);
  fill(out.a, &PathCoefficients::a);
  fill(out.b, &PathCoefficients::b);
  fill(out.c, &PathCoefficients::c);
  return out;
}

// InputError unless every interval lies inside one IK cell (the ranges above are exact only there).
void check_refines_nodes(const Problem& problem, const VectorX& grid) {
  const JointPath& jp = problem.joint_path();
  const std::vector<double>& bounds = problem.path().boundaries();
  const PathCoefficients mid =
      path_coefficients(problem, VectorX(0.5 * (grid.head(grid.size() - 1) + grid.tail(grid.size() - 1))));
  for (Eigen::Index k = 0; k + 1 < grid.size(); ++k) {
    const int seg = mid.segment[k];
    const double h = jp.spacing(seg), x0 = (grid[k] - bounds[static_cast<size_t>(seg)]) / h,
                 x1 = (grid[k + 1] - bounds[static_cast<size_t>(seg)]) / h;
    require(std::ceil(x0 + 1e-9) >= x1 - 1e-9, "bound_problem.grid", [&] {
      return expected("gridpoints that refine the IK nodes (spacing " + num(h, kMessageDigits) +
                          " m) for the certified bound",
                      "an IK node inside [" + num(grid[k]) + ", " + num(grid[k + 1]) + "]");
    });
  }
}

// The variables: b_k (k = 0 ... N), then per interval B (mean b), rho (<= sqrt B), R (mean sqrt b),
// d (time / delta), e (energy), T (n mean torques).
struct Layout {
  int N = 0, n = 0;
  int b(int k) const { return k; }
  int at(int k, int i) const { return N + 1 + k * (5 + n) + i; }
  int B(int k) const { return at(k, 0); }
  int rho(int k) const { return at(k, 1); }
  int R(int k) const { return at(k, 2); }
  int d(int k) const { return at(k, 3); }
  int e(int k) const { return at(k, 4); }
  int T(int k, int j) const { return at(k, 5 + j); }
  int cols() const { return N + 1 + N * (5 + n); }
};

struct Assembly : Conic {
  const BoundOptions& options;
  Layout L;
  VectorX delta, tau_max, qd_max, qdd_max, mu;
  double tau_scale = 1.0;
  IntervalRanges r;
  std::vector<char> in_section;  // per interval

  Assembly(const BoundOptions& o, int N, int n) : options(o), L{N, n} {}
  // The joint-speed bound's maximum on interval k and the bound U_k on |u| there from the joint
  // acceleration and torque limits (inf: none).
  std::pair<double, double> speed_and_u(int k) const;
};

std::pair<double, double> Assembly::speed_and_u(int k) const {
  const auto& g1 = r.g1[static_cast<size_t>(k)];
  const auto& g2 = r.g2[static_cast<size_t>(k)];
  double b_max = 1e12, U = std::numeric_limits<double>::infinity();
  std::vector<double> m(g1.size());
  for (size_t j = 0; j < g1.size(); ++j) {
    m[j] = g1[j].lo > 0 ? g1[j].lo : g1[j].hi < 0 ? -g1[j].hi : 0.0;  // min |g'_j| on the interval
    if (m[j] > 0) b_max = std::min(b_max, std::pow(qd_max[static_cast<Eigen::Index>(j)] / m[j], 2));
  }
  auto largest = [](const Range& f) { return std::max(std::abs(f.lo), std::abs(f.hi)); };
  auto smallest = [](const Range& f) { return f.lo > 0 ? f.lo : f.hi < 0 ? -f.hi : 0.0; };
  for (size_t j = 0; j < g1.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    if (m[j] > 0) U = std::min(U, (qdd_max[jj] + largest(g2[j]) * b_max) / m[j]);  // joint acceleration
    const Range& a = r.a[static_cast<size_t>(k)][j];
    const double fr = options.friction ? mu[jj] * largest(g1[j]) * std::sqrt(b_max) : 0.0;
    const double ma = smallest(a);  // torque: |a u| <= tau_max + |b| b_max + |c| + |k| sqrt(b_max)
    if (ma > 0)
      U = std::min(U, (tau_max[jj] + largest(r.b[static_cast<size_t>(k)][j]) * b_max +
                       largest(r.c[static_cast<size_t>(k)][j]) + fr) /
                          ma);
  }
  return {b_max, U};
}

// The tent and the V: B <= (b_k + b_{k+1}) / 2 + U delta / 2 - (b_{k+1} - b_k)^2 / (8 U delta), |b_{k+1} -
// b_k| <= 2 U delta.
void tent_rows(Assembly& A, int k, double U) {
  const double D = A.delta[k];
  const Affine diff = var(A.L.b(k + 1)).add(A.L.b(k), -1.0);
  A.nonneg.push(diff.scaled(-1.0).plus(constant(2.0 * U * D)));
  A.nonneg.push(diff.plus(constant(2.0 * U * D)));
  const Affine room =
      var(A.L.b(k), 0.5).add(A.L.b(k + 1), 0.5).add(A.L.B(k), -1.0).plus(constant(0.5 * U * D));
  A.rotated(constant(0.5), room, {diff.scaled(1.0 / std::sqrt(8.0 * U * D))});
  // and above the V of the same slopes: B >= (b_k + b_{k+1}) / 2 - U delta / 2 + (b_{k+1} - b_k)^2 / (8 U
  // delta)
  const Affine above = var(A.L.B(k)).add(A.L.b(k), -0.5).add(A.L.b(k + 1), -0.5).plus(constant(0.5 * U * D));
  A.rotated(constant(0.5), above, {diff.scaled(1.0 / std::sqrt(8.0 * U * D))});
}

// The means of the joint accelerations and torques on interval k within their limits; U: the bound on |u|.
void mean_rows(Assembly& A, int k, double U) {
  const double D = A.delta[k];
  const Affine diff = var(A.L.b(k + 1)).add(A.L.b(k), -1.0);
  const size_t kk = static_cast<size_t>(k);
  for (int j = 0; j < A.L.n; ++j) {
    const size_t jj = static_cast<size_t>(j);
    const Range &g1 = A.r.g1[kk][jj], &g2 = A.r.g2[kk][jj], &a = A.r.a[kk][jj], &b = A.r.b[kk][jj],
                &c = A.r.c[kk][jj];
    if (std::isfinite(U)) {  // mean qdd in diff g'(mid) / (2 delta) + [g''_lo, g''_hi] B +- dev(g') U
      const Affine base = diff.scaled(0.5 * g1.mid / D);
      A.nonneg.push(base.scaled(-1.0).add(A.L.B(k), -g2.lo).plus(constant(A.qdd_max[j] + g1.dev * U)));
      A.nonneg.push(Affine(base).add(A.L.B(k), g2.hi).plus(constant(A.qdd_max[j] + g1.dev * U)));
      const Affine tb = diff.scaled(0.5 * a.mid / D);
      const double klo = A.options.friction ? A.mu[j] * g1.lo : 0.0,
                   khi = A.options.friction ? A.mu[j] * g1.hi : 0.0;
      // T >= tb + b_lo B + c_lo + k_lo R - dev(a) U and T <= tb + b_hi B + c_hi + k_hi R + dev(a) U
      A.nonneg.push(var(A.L.T(k, j))
                        .plus(tb, -1.0)
                        .add(A.L.B(k), -b.lo)
                        .add(A.L.R(k), -klo)
                        .plus(constant(a.dev * U - c.lo)));
      A.nonneg.push(Affine(tb)
                        .add(A.L.B(k), b.hi)
                        .add(A.L.R(k), khi)
                        .add(A.L.T(k, j), -1.0)
                        .plus(constant(a.dev * U + c.hi)));
    }
    A.nonneg.push(constant(A.tau_max[j]).add(A.L.T(k, j), -1.0));
    A.nonneg.push(constant(A.tau_max[j]).add(A.L.T(k, j), 1.0));
  }
}

void interval_rows(Assembly& A, int k) {
  const auto [b_max, U_path] = A.speed_and_u(k);
  const bool section = A.in_section[static_cast<size_t>(k)] != 0;
  const double U = section ? 0.0 : U_path < 1e9 ? U_path : std::numeric_limits<double>::infinity();
  if (section)
    A.zero.push(var(A.L.B(k)).add(A.L.b(k), -1.0));
  else if (std::isfinite(U))
    tent_rows(A, k, U);
  A.nonneg.push(constant(b_max).add(A.L.B(k), -1.0));
  mean_rows(A, k, U);
  A.rotated(var(A.L.B(k), 0.5), constant(1.0), {var(A.L.rho(k))});      // rho^2 <= B
  A.rotated(var(A.L.B(k), 0.5), constant(1.0), {var(A.L.R(k))});        // R^2 <= B (mean sqrt b <= sqrt B)
  A.nonneg.push(var(A.L.R(k)).add(A.L.B(k), -1.0 / std::sqrt(b_max)));  // R >= B / sqrt(b_max)
  A.rotated(var(A.L.d(k)), var(A.L.rho(k), 0.5), {constant(1.0)});      // d rho >= 1
  A.q_time[A.L.d(k)] = A.delta[k];
  std::vector<Affine> torques;
  for (int j = 0; j < A.L.n; ++j) torques.push_back(var(A.L.T(k, j), 1.0 / A.tau_scale));
  A.rotated(var(A.L.e(k)), var(A.L.rho(k), 0.5), torques);  // e rho >= |T|^2 (scaled)
  A.q_energy[A.L.e(k)] = A.delta[k] * A.tau_scale * A.tau_scale;
}

void node_rows(Assembly& A, const Problem& problem, const VectorX& grid) {
  const int N = A.L.N;
  const PathCoefficients P = path_coefficients(problem, grid);  // g' is continuous at the gridpoints
  for (int k = 0; k <= N; ++k)
    A.nonneg.push(constant(speed_bound(P.dq.row(k).cwiseAbs().transpose(), A.qd_max)).add(A.L.b(k), -1.0));
  A.zero.push(var(A.L.b(0)));
  A.zero.push(var(A.L.b(N)));
  A.in_section.assign(static_cast<size_t>(N), 0);
  const BoundOptions& o = A.options;
  if (o.uniform_end > o.uniform_begin) {
    const int i0 = gridpoint(grid, o.uniform_begin, "BoundOptions.uniform_begin");
    const int i1 = gridpoint(grid, o.uniform_end, "BoundOptions.uniform_end");
    for (int k = i0 + 1; k <= i1; ++k) A.zero.push(var(A.L.b(k)).add(A.L.b(i0), -1.0));
    for (int k = i0; k < i1; ++k) A.in_section[static_cast<size_t>(k)] = 1;
    if (o.cruise_speed > 0) A.zero.push(constant(-o.cruise_speed * o.cruise_speed).add(A.L.b(i0), 1.0));
  }
  if (o.total_time > 0) {
    Affine slack = constant(o.total_time);
    for (int k = 0; k < N; ++k) slack.add(A.L.d(k), -A.delta[k]);
    A.nonneg.push(slack);
  }
}

}  // namespace

BoundProblem certified_problem(const Problem& problem, const VectorX& grid, const BoundOptions& options) {
  check_refines_nodes(problem, grid);
  const int n = problem.robot().dof();
  const int N = static_cast<int>(grid.size()) - 1;
  Assembly A(options, N, n);
  A.delta = grid.tail(N) - grid.head(N);
  const VectorX& lim = problem.limits();
  A.tau_max = lim.segment(0, n);
  A.qd_max = lim.segment(n, n);
  A.qdd_max = lim.segment(2 * n, n);
  A.mu = problem.robot().viscous();
  A.tau_scale = std::isfinite(A.tau_max.maxCoeff()) ? A.tau_max.maxCoeff() : 1.0;
  A.r = interval_ranges(problem, grid);
  A.q_time = VectorX::Zero(A.L.cols());
  A.q_energy = VectorX::Zero(A.L.cols());
  node_rows(A, problem, grid);
  for (int k = 0; k < N; ++k) interval_rows(A, k);
  return finish(A, grid, A.L.cols(), A.L.b(0), -1);
}

}  // namespace tetraj::detail
