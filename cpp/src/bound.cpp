/// @file bound.cpp
/// bound_problem(): the structured dynamics as the SOCP of the time-energy lower bound (see bound.hpp):
/// the shared rows, the checks and the Verscheure discretisation (the certified relaxation:
/// bound_certified.cpp).
#include "tetraj/bound.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bound_detail.hpp"
#include "check.hpp"

namespace tetraj {
namespace detail {

void Conic::rotated(const Affine& y, const Affine& z, const std::vector<Affine>& w) {
  const double h = std::sqrt(0.5);
  Rows r;
  r.push(y.plus(z).scaled(h));
  for (const Affine& x : w) r.push(x);
  r.push(y.plus(z, -1.0).scaled(h));
  cones.push_back(r);
}

namespace {

struct Triplets {
  std::vector<int> row, col;
  std::vector<double> val;
};

void emit(const Rows& rows, Triplets& t, std::vector<double>& h, int& row) {
  for (const Affine& e : rows.rows) {
    for (const auto& [col, coef] : e.terms) {
      t.row.push_back(row);
      t.col.push_back(col);
      t.val.push_back(-coef);
    }
    h.push_back(e.constant);
    ++row;
  }
}

}  // namespace

BoundProblem finish(const Conic& conic, const VectorX& grid, int cols, int b_index, int c_index) {
  BoundProblem out;
  out.s = grid;
  out.cols = cols;
  Triplets t;
  std::vector<double> h;
  int row = 0;
  emit(conic.zero, t, h, row);
  emit(conic.nonneg, t, h, row);
  for (const Rows& cone : conic.cones) {
    emit(cone, t, h, row);
    out.soc.push_back(static_cast<int>(cone.rows.size()));
  }
  out.rows = row;
  out.zero = static_cast<int>(conic.zero.rows.size());
  out.nonnegative = static_cast<int>(conic.nonneg.rows.size());
  const auto nnz = static_cast<Eigen::Index>(t.val.size());
  out.A_row = Eigen::Map<const Eigen::VectorXi>(t.row.data(), nnz);
  out.A_col = Eigen::Map<const Eigen::VectorXi>(t.col.data(), nnz);
  out.A_val = Eigen::Map<const VectorX>(t.val.data(), nnz);
  out.h = Eigen::Map<const VectorX>(h.data(), static_cast<Eigen::Index>(h.size()));
  out.q_time = conic.q_time;
  out.q_energy = conic.q_energy;
  out.energy0 = conic.energy0;
  out.b_index = b_index;
  out.c_index = c_index;
  return out;
}

void check_bound_args(const Problem& problem, const VectorX& grid, const BoundOptions& o) {
  require(grid.size() >= 3, "bound_problem.grid",
          [&] { return expected(">= 3 gridpoints", std::to_string(grid.size())); });
  const double s_e = problem.path_length();
  for (Eigen::Index k = 0; k + 1 < grid.size(); ++k)
    require(grid[k + 1] > grid[k], "bound_problem.grid", [&] {
      return expected("strictly increasing gridpoints",
                      "s[" + std::to_string(k + 1) + "] = " + num(grid[k + 1]) + " after " + num(grid[k]));
    });
  require(std::abs(grid[0]) <= 1e-9 * s_e && std::abs(grid[grid.size() - 1] - s_e) <= 1e-9 * s_e,
          "bound_problem.grid", [&] {
            return expected("gridpoints from 0 to s_e = " + num(s_e),
                            num(grid[0]) + " ... " + num(grid[grid.size() - 1]));
          });
  require(std::isfinite(o.cruise_speed) && o.cruise_speed >= 0, "BoundOptions.cruise_speed",
          [&] { return expected("a finite cruise speed >= 0 (0: free)", num(o.cruise_speed)); });
  require(std::isfinite(o.total_time) && o.total_time >= 0, "BoundOptions.total_time",
          [&] { return expected("a finite total time >= 0 (0: free)", num(o.total_time)); });
  require(o.uniform_end >= o.uniform_begin, "BoundOptions.uniform_end", [&] {
    return expected("uniform_end >= uniform_begin = " + num(o.uniform_begin), num(o.uniform_end));
  });
}

int gridpoint(const VectorX& grid, double s, const char* field) {
  const double tol = 1e-9 * grid[grid.size() - 1];
  for (Eigen::Index k = 0; k < grid.size(); ++k)
    if (std::abs(grid[k] - s) <= tol) return static_cast<int>(k);
  fail(field, expected("one of the gridpoints", num(s)));
}

double speed_bound(const Eigen::Ref<const VectorX>& abs_g1, const VectorX& qd_max) {
  double m = 1e12;
  for (Eigen::Index i = 0; i < abs_g1.size(); ++i) m = std::min(m, std::pow(qd_max[i] / abs_g1[i], 2));
  return m;
}

}  // namespace detail

namespace {

using detail::Affine;
using detail::constant;
using detail::var;

// The variables of the discretisation: b_k, c_k (k = 0 ... N), then per interval d_k (time) and e_k
// (energy).
struct Layout {
  int N = 0;
  int b(int k) const { return k; }
  int c(int k) const { return N + 1 + k; }
  int d(int k) const { return 2 * (N + 1) + k; }
  int e(int k) const { return 2 * (N + 1) + N + k; }
  int cols() const { return 2 * (N + 1) + 2 * N; }
};

struct Assembly : detail::Conic {
  const BoundOptions& options;
  Layout L;
  VectorX delta, b_max, tau_max, qdd_max, mu;
  double tau_scale = 1.0;

  Assembly(const BoundOptions& o, int N) : options(o), L{N} {}
  // alpha u_k + beta b_node + gamma, u_k = (b_{k+1} - b_k) / (2 delta_k).
  Affine term(int k, int node, double alpha, double beta, double gamma) const {
    const double f = 0.5 * alpha / delta[k];
    Affine out = var(L.b(k + 1), f).add(L.b(k), -f).add(L.b(node), beta);
    out.constant = gamma;
    return out;
  }
};

// The limits at one end of interval k (coefficient row `row` of P, gridpoint `node`): joint
// acceleration and torque (friction relaxed); its scaled torques into `cone`, its friction energy
// into q_energy.
void end_rows(Assembly& A, const PathCoefficients& P, int k, int row, int node, std::vector<Affine>& cone) {
  const double w = 0.5 * A.delta[k];  // trapezoid weight of this end
  const double chord = 1.0 / std::sqrt(A.b_max[node]);
  for (Eigen::Index j = 0; j < P.dq.cols(); ++j) {
    const Affine qdd = A.term(k, node, P.dq(row, j), P.ddq(row, j), 0.0);
    A.nonneg.push(qdd.scaled(-1.0).plus(constant(A.qdd_max[j])));
    A.nonneg.push(qdd.plus(constant(A.qdd_max[j])));
    const Affine tau0 = A.term(k, node, P.a(row, j), P.b(row, j), P.c(row, j));
    const double kf = A.options.friction ? A.mu[j] * P.dq(row, j) : 0.0;
    const double kp = std::max(kf, 0.0), km = std::min(kf, 0.0);
    // tau0 + k sqrt(b) <= tau_max: the chord where k > 0, exact (k c, c <= sqrt(b)) where k < 0
    A.nonneg.push(
        tau0.scaled(-1.0).plus(constant(A.tau_max[j])).add(A.L.b(node), -kp * chord).add(A.L.c(node), -km));
    A.nonneg.push(tau0.plus(constant(A.tau_max[j])).add(A.L.c(node), kp).add(A.L.b(node), km * chord));
    cone.push_back(tau0.scaled(1.0 / A.tau_scale));
    // friction energy w (2 tau0 k + k^2 c): exact but for c <= sqrt(b)
    for (const auto& [col, coef] : tau0.terms) A.q_energy[col] += w * 2.0 * kf * coef;
    A.energy0 += w * 2.0 * kf * tau0.constant;
    A.q_energy[A.L.c(node)] += w * kf * kf;
  }
}

void interval_rows(Assembly& A, const PathCoefficients& R, const PathCoefficients& Lc, int k) {
  std::vector<Affine> torques;
  end_rows(A, R, k, k, k, torques);
  end_rows(A, Lc, k, k + 1, k + 1, torques);
  const Affine half_m = var(A.L.c(k), 0.5).add(A.L.c(k + 1), 0.5);  // (c_k + c_{k+1}) / 2
  // time: d_k (c_k + c_{k+1}) >= 1, J_t += 2 delta_k d_k
  A.rotated(var(A.L.d(k)), half_m, {constant(1.0)});
  A.q_time[A.L.d(k)] = 2.0 * A.delta[k];
  // energy: e_k (c_k + c_{k+1}) >= |tau_near|^2 + |tau_far|^2 (scaled), J_e += delta_k tau_scale^2 e_k
  A.rotated(var(A.L.e(k)), half_m, torques);
  A.q_energy[A.L.e(k)] += A.delta[k] * A.tau_scale * A.tau_scale;
}

void node_rows(Assembly& A, const VectorX& grid) {
  const int N = A.L.N;
  for (int k = 0; k <= N; ++k) {
    A.rotated(var(A.L.b(k), 0.5), constant(1.0), {var(A.L.c(k))});  // c_k^2 <= b_k
    A.nonneg.push(constant(A.b_max[k]).add(A.L.b(k), -1.0));        // joint speed
  }
  A.zero.push(var(A.L.b(0)));  // rest to rest
  A.zero.push(var(A.L.b(N)));
  // and sqrt(b) = 0 there: c^2 <= b alone lets c reach sqrt(tolerance) ~ 1e-5 m/s at the ends, which
  // shortens the first and last intervals' time by ~1e-5 relative
  A.zero.push(var(A.L.c(0)));
  A.zero.push(var(A.L.c(N)));
  const BoundOptions& o = A.options;
  if (o.uniform_end > o.uniform_begin) {
    const int i0 = detail::gridpoint(grid, o.uniform_begin, "BoundOptions.uniform_begin");
    const int i1 = detail::gridpoint(grid, o.uniform_end, "BoundOptions.uniform_end");
    for (int k = i0 + 1; k <= i1; ++k) A.zero.push(var(A.L.b(k)).add(A.L.b(i0), -1.0));
    if (o.cruise_speed > 0) A.zero.push(constant(-o.cruise_speed * o.cruise_speed).add(A.L.b(i0), 1.0));
  }
  if (o.total_time > 0) {
    Affine slack = constant(o.total_time);
    for (int k = 0; k < N; ++k) slack.add(A.L.d(k), -2.0 * A.delta[k]);
    A.nonneg.push(slack);
  }
}

BoundProblem discretised_problem(const Problem& problem, const VectorX& grid, const BoundOptions& options) {
  const int n = problem.robot().dof();
  const int N = static_cast<int>(grid.size()) - 1;
  const PathCoefficients Lc = path_coefficients(problem, grid, Side::left);
  const PathCoefficients R = path_coefficients(problem, grid, Side::right);
  Assembly A(options, N);
  A.delta = grid.tail(N) - grid.head(N);
  const VectorX& lim = problem.limits();
  A.tau_max = lim.segment(0, n);
  A.qdd_max = lim.segment(2 * n, n);
  A.mu = problem.robot().viscous();
  A.tau_scale = std::isfinite(A.tau_max.maxCoeff()) ? A.tau_max.maxCoeff() : 1.0;
  const RowMatrixX g1 = Lc.dq.cwiseAbs().cwiseMax(R.dq.cwiseAbs());
  A.b_max.resize(N + 1);
  for (int k = 0; k <= N; ++k) A.b_max[k] = detail::speed_bound(g1.row(k).transpose(), lim.segment(n, n));
  A.q_time = VectorX::Zero(A.L.cols());
  A.q_energy = VectorX::Zero(A.L.cols());
  node_rows(A, grid);
  for (int k = 0; k < N; ++k) interval_rows(A, R, Lc, k);
  return detail::finish(A, grid, A.L.cols(), A.L.b(0), A.L.c(0));
}

}  // namespace

namespace {

// `points` sorted, a point within `gap` of the one before it dropped, then each of `extra` inside
// (0, s_e) added: with `extra_wins` in place of the inner points within `gap` of it, else only if no
// point lies within `gap`; the ends are exactly 0 and s_e.
VectorX merged(std::vector<double> points, const std::vector<double>& extra, double s_e, double gap,
               bool extra_wins) {
  std::sort(points.begin(), points.end());
  std::vector<double> out;
  for (double x : points)
    if (out.empty() || x - out.back() > gap) out.push_back(x);
  for (double e : extra) {
    if (!(e > 0.0 && e < s_e)) continue;
    auto near = [&](double x) { return std::abs(x - e) <= gap && x > 0.0 && x < s_e; };
    if (!extra_wins && std::any_of(out.begin(), out.end(), [&](double x) { return std::abs(x - e) <= gap; }))
      continue;
    out.erase(std::remove_if(out.begin(), out.end(), near), out.end());
    out.insert(std::upper_bound(out.begin(), out.end(), e), e);
  }
  out.front() = 0.0;
  out.back() = s_e;
  return Eigen::Map<const VectorX>(out.data(), static_cast<Eigen::Index>(out.size()));
}

}  // namespace

VectorX bound_grid(const Problem& problem, const BoundOptions& o) {
  using detail::expected;
  using detail::require;
  require(o.refine >= 1 && o.refine <= kMaxBoundRefine, "BoundOptions.refine", [&] {
    return expected("1 <= refine <= " + std::to_string(kMaxBoundRefine), std::to_string(o.refine));
  });
  require(o.intervals >= 2 && o.intervals <= kMaxBoundIntervals, "BoundOptions.intervals", [&] {
    return expected("2 <= intervals <= " + std::to_string(kMaxBoundIntervals), std::to_string(o.intervals));
  });
  const double s_e = problem.path_length();
  std::vector<double> extra;
  if (o.uniform_end > o.uniform_begin) extra = {o.uniform_begin, o.uniform_end};
  std::vector<double> points;
  if (o.certified) {
    std::vector<double> nodes;
    for (const JointPathNode& node : problem.joint_path().nodes()) nodes.push_back(node.s);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    for (size_t i = 0; i + 1 < nodes.size(); ++i)
      for (int r = 0; r < o.refine; ++r)
        points.push_back(nodes[i] + (nodes[i + 1] - nodes[i]) * r / o.refine);
    points.push_back(s_e);
    return merged(points, extra, s_e, 1e-9 * s_e, false);
  }
  for (int k = 0; k <= o.intervals; ++k) points.push_back(s_e * k / o.intervals);
  const std::vector<double>& bounds = problem.path().boundaries();
  points.insert(points.end(), bounds.begin(), bounds.end());
  return merged(points, extra, s_e, 1e-6 * s_e, true);
}

BoundProblem bound_problem(const Problem& problem, const VectorX& grid, const BoundOptions& options) {
  detail::check_bound_args(problem, grid, options);
  return options.certified ? detail::certified_problem(problem, grid, options)
                           : discretised_problem(problem, grid, options);
}

}  // namespace tetraj
