/// @file feasible_limits.cpp
/// feasible_limits() (plan.hpp): the fastest feasible cruise speed and the shortest feasible total time,
/// by bisection with optimize() as the test.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "check.hpp"
#include "tetraj/plan.hpp"

namespace tetraj {

using detail::expected;
using detail::num;
using detail::require;

namespace {

// optimize() in one mode: feasible (the verification included)? t_max is raised to default_t_max() of the
// mode when the options' is smaller, so that the search is not limited by the box's t_max.
struct ModeTest {
  const Problem& problem;
  PlanOptions options;
  double t_max;
  int plans = 0;
  bool operator()(std::optional<double> v, std::optional<double> T) {
    options.box.cruise_speed = v;
    options.box.total_time = T;
    options.box.t_max = t_max;
    options.box.t_max = std::max(t_max, default_t_max(plan_box(problem, options.box), problem.path_length()));
    ++plans;
    return optimize(problem, options).feasible;
  }
};

// The most doublings or halvings that bracket a limit: 2^20 ~ 1e6 around the start.
constexpr int kMaxBracketSteps = 20;

// The bisection of [good, bad] on a log scale down to bad / good <= 1 + rel_tol (good feasible, bad not;
// either may be the larger). Returns the last good value.
template <class F>
double bisect(double good, double bad, double rel_tol, F&& feasible) {
  while (std::max(good, bad) / std::min(good, bad) > 1.0 + rel_tol) {
    const double mid = std::sqrt(good * bad);
    (feasible(mid) ? good : bad) = mid;
  }
  return good;
}

// From `start`, steps by `factor` (up to `limit`, factor > 1 towards larger values) to the first value
// where feasible() changes, then bisects; 0 when none is feasible. `limit` itself is returned when the
// whole way there is feasible. `feasible` is monotone: true on the side of `start` / factor.
template <class F>
double bracket_and_bisect(double start, double factor, double limit, double rel_tol, F&& ok) {
  const auto beyond = [&](double x) { return factor > 1.0 ? x >= limit : x <= limit; };
  if (!ok(start)) {  // step back towards the feasible side
    double bad = start;
    for (int k = 0; k < kMaxBracketSteps; ++k) {
      const double x = bad / factor;
      if (ok(x)) return bisect(x, bad, rel_tol, ok);
      bad = x;
    }
    return 0.0;
  }
  double good = start;
  for (int k = 0; k < kMaxBracketSteps; ++k) {
    if (beyond(good)) return limit;
    const double x = factor > 1.0 ? std::min(good * factor, limit) : std::max(good * factor, limit);
    if (!ok(x)) return bisect(good, x, rel_tol, ok);
    good = x;
  }
  return good;
}

// From an upper bound `cap` of the feasible values (feasible: the answer) down by ratios 1 + 10 rel_tol,
// squared at each step (a limit close below the cap is bracketed in a plan or two, one far below in
// log2 of its log distance), to the first feasible value, then bisects; 0 when none is feasible.
template <class F>
double search_below(double cap, double rel_tol, F&& ok) {
  if (ok(cap)) return cap;
  double bad = cap, ratio = 1.0 + 10.0 * rel_tol;
  for (int k = 0; k < 2 * kMaxBracketSteps; ++k, ratio *= ratio) {
    const double x = cap / ratio;
    if (ok(x)) return bisect(x, bad, rel_tol, ok);
    bad = x;
    if (ratio > 1e6) break;
  }
  return 0.0;
}

// sup{v >= 0 : b v^2 + m v + c <= 0}: +inf when unbounded above, -1 when no v >= 0 qualifies.
double largest_admitted(double b, double m, double c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (b < 0.0) return kInf;
  if (b == 0.0) {
    if (m <= 0.0) return m < 0.0 || c <= 0.0 ? kInf : -1.0;
    return -c / m >= 0.0 ? -c / m : -1.0;
  }
  const double disc = m * m - 4.0 * b * c;
  if (disc < 0.0) return -1.0;
  const double q = -0.5 * (m + std::copysign(std::sqrt(disc), m));  // the roots q / b and c / q
  const double r = q == 0.0 ? 0.0 : std::max(q / b, c / q);
  return r >= 0.0 ? r : -1.0;
}

// The fastest cruise speed node `row` (q, g', g'', a, b, c: 6 blocks of n) admits for joint i (-1: none).
double node_cap(const double* row, const double* jerk, int n, int i, const VectorX& limits, double mu) {
  const double g1 = row[n + i], g2 = row[2 * n + i], b = row[4 * n + i], c = row[5 * n + i];
  const double tau = limits(i), qd = limits(n + i), qdd = limits(2 * n + i);
  double v = std::min(qd / std::abs(g1), std::sqrt(qdd / std::abs(g2)));
  if (jerk) v = std::min(v, std::cbrt(limits(3 * n + i) / std::abs(jerk[i])));
  if (std::isfinite(tau))  // tau = b v^2 + mu g' v + c within [-tau_max, tau_max]
    v = std::min({v, largest_admitted(b, mu * g1, c - tau), largest_admitted(-b, -mu * g1, -c - tau)});
  return v;
}

}  // namespace

double cruise_speed_cap(const Problem& problem, double s_a, double s_b) {
  const double s_e = problem.path_length();
  require(0.0 <= s_a && s_a <= s_b && s_b <= s_e, "cruise_speed_cap.s_b", [&] {
    return expected("0 <= s_a <= s_b <= " + num(s_e) + " m (the path length)",
                    "s_a = " + num(s_a) + ", s_b = " + num(s_b));
  });
  const JointPath& jp = problem.joint_path();
  const int n = problem.robot().dof();
  const bool jerk = problem.quantities() == 4;
  const VectorX mu = problem.robot().viscous();
  double cap = std::numeric_limits<double>::infinity();
  for (std::size_t node = 0; node < jp.num_nodes(); ++node) {
    const double s = jp.node_s(node);
    if (s < s_a || s > s_b) continue;
    for (int i = 0; i < n; ++i)
      cap = std::min(cap, node_cap(jp.table_row(node), jerk ? jp.dddq_row(node) : nullptr, n, i,
                                   problem.limits(), mu(i)));
  }
  return std::max(cap, 0.0);
}

std::array<double, 2> always_cruising(const TimingBox& box, double s_e) {
  const double c = uniform_shares(box, s_e)[0];
  const double d = s_e * (1.0 - c) / (2.0 * (1.0 + c));
  return {d, s_e - d};
}

FeasibleLimits feasible_limits(const Problem& problem, const PlanOptions& options, double rel_tol) {
  validate(options);
  require(rel_tol > 0.0 && rel_tol < 1.0, "feasible_limits.rel_tol",
          [&] { return expected("0 < rel_tol < 1", num(rel_tol)); });
  ModeTest test{problem, options, options.box.t_max};
  TimingBox box = plan_box(problem, options.box);
  box.cruise_speed.reset();
  box.total_time.reset();
  const double s_e = problem.path_length();
  const std::array<double, 2> speeds = cruise_speed_range(box, s_e);
  const std::array<double, 2> shares = uniform_shares(box, s_e);
  const double t_lo =
      box.t_b_min > 0.0 ? std::max(box.t_min, 4.0 * box.t_b_min / (1.0 - shares[0])) : box.t_min;
  FeasibleLimits out;
  // the speed: from its upper bracket, the least of the box's fastest and the cruise's closed form over
  // the part of the path every plan cruises (feasible there: the answer), down when it is infeasible
  const std::array<double, 2> cruising = always_cruising(box, s_e);
  const double cap = std::min(speeds[1] * (1.0 - 1e-9), cruise_speed_cap(problem, cruising[0], cruising[1]));
  if (cap > 0.0)
    out.cruise_speed = search_below(cap, rel_tol, [&](double v) { return test(v, std::nullopt); });
  // the time: from t_max down (or up when that is infeasible), above the box's shortest
  out.total_time =
      bracket_and_bisect(box.t_max, 0.5, t_lo, rel_tol, [&](double T) { return test(std::nullopt, T); });
  const auto t_max_of = [&](std::optional<double> v, std::optional<double> T) {
    TimingBox b = box;
    b.cruise_speed = v;
    b.total_time = T;
    return std::max(options.box.t_max, default_t_max(b, s_e));
  };
  if (out.cruise_speed > 0.0) out.speed_t_max = t_max_of(out.cruise_speed, std::nullopt);
  if (out.total_time > 0.0) out.time_t_max = t_max_of(std::nullopt, out.total_time);
  out.plans = test.plans;
  return out;
}

}  // namespace tetraj
