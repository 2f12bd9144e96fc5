/// @file limit_tally.hpp (private)
/// From the maxima to the constraint values, once for Problem::evaluate and evaluate_timing:
/// h_k = max|x| - limit_k, the ratios max|x| / limit_k, the binding constraint and the violation.
#pragma once

#include <cmath>

#include "tetraj/problem.hpp"

namespace tetraj::detail {

/// What the penalty and the feasibility need from the violated constraints (p_k = max(0, h_k)).
struct LimitTally {
  double sum_p = 0.0;       ///< sum p_k
  double sum_p2 = 0.0;      ///< sum p_k^2
  double violation = 0.0;   ///< sum p_k / limit_k
  bool non_finite = false;  ///< some maximum is NaN (an overflow): never feasible
  bool feasible() const { return !(sum_p > 0) && !non_finite; }
};

/// For the Q x n maxima `max_abs` (rows in h order) and the Q n `limits`: fills h (Q n), ratio (Q x n)
/// and binding (the largest ratio, the first one on ties; segment_of(r, i) names its segment), and
/// returns the tally of the violated constraints.
template <class Stats, class Ratio, class SegmentOf>
LimitTally tally_limits(const Stats& max_abs, const Stats& at_t, const Stats& at_s, const VectorX& limits,
                        SegmentOf&& segment_of, VectorX& h, Ratio& ratio, Binding& binding) {
  const int Q = static_cast<int>(max_abs.rows()), n = static_cast<int>(max_abs.cols());
  h.resize(Q * n);
  ratio.resize(Q, n);
  binding = Binding{};
  binding.ratio = -1.0;
  LimitTally t;
  for (int r = 0; r < Q; ++r)
    for (int i = 0; i < n; ++i) {
      const double lim = limits(r * n + i);
      const double hk = max_abs(r, i) - lim;
      h(r * n + i) = hk;
      ratio(r, i) = max_abs(r, i) / lim;
      if (std::isnan(hk)) t.non_finite = true;
      if (hk > 0) {
        t.sum_p += hk;
        t.sum_p2 += hk * hk;
        t.violation += hk / lim;
      }
      if (ratio(r, i) > binding.ratio)
        binding = Binding{r, i, ratio(r, i), at_t(r, i), at_s(r, i), segment_of(r, i)};
    }
  return t;
}

}  // namespace tetraj::detail
