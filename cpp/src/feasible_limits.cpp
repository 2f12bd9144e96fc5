/// @file feasible_limits.cpp
/// feasible_limits() (plan.hpp): the fastest feasible cruise speed and the shortest feasible total time,
/// by bisection with optimize() as the test.
#include <algorithm>
#include <cmath>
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

}  // namespace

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
  // the speed: from the box's slowest up (or down when that is infeasible), below the box's fastest
  out.cruise_speed = bracket_and_bisect(speeds[0], 2.0, speeds[1] * (1.0 - 1e-9), rel_tol,
                                        [&](double v) { return test(v, std::nullopt); });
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
