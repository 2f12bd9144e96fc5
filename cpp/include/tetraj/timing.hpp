/// @file timing.hpp
/// Any timing of the problem's path, not only the 7-phase profile: the path coefficients at given
/// arc lengths, and the cost and limits of a timing given as path speeds on an s-grid with constant
/// path acceleration between gridpoints (the form time-optimal parameterisers such as TOPP-RA
/// return). One dynamics model: the structured coefficients of the problem's JointPath.
#pragma once

#include <string>

#include "tetraj/problem.hpp"

namespace tetraj {

/// The structured coefficients of the path at arbitrary arc lengths, arrays points x joints:
/// qd = dq sd, qdd = dq sdd + ddq sd^2, tau = a sdd + b sd^2 + c + mu dq sd.
struct PathCoefficients {
  VectorX s;                ///< arc length [m]
  Eigen::VectorXi segment;  ///< 0-based segment whose formulas were used
  RowMatrixX q, dq, ddq, a, b, c;
};

/// Which one-sided limit to take at a segment boundary (g'' and b jump there).
enum class Side { left = -1, right = 1 };

/// Interpolate the JointPath coefficients (cubic, as Problem::evaluate's structured mode) at each s.
/// At a segment boundary s_k, Side::left uses segment k-1 and Side::right segment k; elsewhere the
/// side does not matter.
/// @throws std::invalid_argument when an s is not finite or outside [0, s_e].
PathCoefficients path_coefficients(const Problem& problem, const VectorX& s, Side side = Side::right);

/// Cost and constraint statistics of a timing given on an s-grid (see evaluate_timing()).
/// Statistics are 3 x n (rows tau, qd, qdd), as in Evaluation.
struct TimingEvaluation {
  VectorX s;   ///< the gridpoints s_0 = 0 < ... < s_N = s_e [m]
  VectorX sd;  ///< path speed at the gridpoints [m/s]
  VectorX
      sdd;  ///< constant path acceleration on each interval, (sd_{i+1}^2 - sd_i^2) / (2 ds) (size N) [m/s^2]
  VectorX t;                                         ///< time at the gridpoints, t_0 = 0 [s]
  double t_f = 0.0;                                  ///< t_N [s]
  double J_t = 0.0;                                  ///< t_f [s]
  double J_e = 0.0;                                  ///< integral of tau^T tau dt [N^2 m^2 s]
  double J = 0.0;                                    ///< w1 J_t + w2 J_e (problem.options())
  double violation = 0.0;                            ///< sum_k max(0, h_k) / limit_k
  bool feasible = false;                             ///< every h_k <= 0
  double sd_max = 0.0;                               ///< largest path speed [m/s]
  Eigen::Matrix<double, 3, Eigen::Dynamic> max_abs;  ///< max |tau|, |qd|, |qdd| per joint over the samples
  Eigen::Matrix<double, 3, Eigen::Dynamic> ratio;    ///< max_abs / limit
  Eigen::Matrix<double, 3, Eigen::Dynamic> at_t;     ///< time of each maximum [s]
  Eigen::Matrix<double, 3, Eigen::Dynamic> at_s;     ///< arc length of each maximum [m]
  VectorX h;                                         ///< 3n values max|x| - limit (tau, then qd, then qdd)
  Binding binding;                                   ///< the largest ratio
  int samples = 0;                                   ///< evaluated samples
  /// Why J is +inf when the timing overflowed ("" otherwise): the first sample whose torques are not
  /// finite (its s, sd, sdd), or the cost that is not; such a timing is never feasible.
  std::string overflow;
};

/// The most Simpson steps per interval evaluate_timing() accepts.
inline constexpr int kMaxTimingSubsteps = 1000;
/// The most samples one evaluate_timing() call evaluates, (gridpoints - 1) x (substeps + 1) (about
/// 0.1 us each: ~1 s; nothing is allocated per sample).
inline constexpr double kMaxTimingSamples = 1e7;

/// Evaluate the timing s(t) that has path speed sd_i at gridpoint s_i and constant path
/// acceleration u_i = (sd_{i+1}^2 - sd_i^2) / (2 (s_{i+1} - s_i)) in between, so interval i lasts
/// 2 (s_{i+1} - s_i) / (sd_i + sd_{i+1}). Each interval (split at segment boundaries) is sampled at
/// `substeps` (even, >= 2) equal time steps: J_e by composite Simpson, maxima over the samples, both
/// one-sided values at gridpoints (sdd jumps there) and at segment boundaries. Torques include the
/// viscous friction mu g' sd, as in Problem::evaluate.
/// @throws std::invalid_argument naming the argument, the index and the value: sizes differ or
///         < 2, s not strictly increasing from 0 to s_e (to 1e-9 s_e), sd negative or not finite, an
///         interval with zero speed at both ends (infinite time), substeps odd, < 2 or above
///         kMaxTimingSubsteps, more than kMaxTimingSamples samples. A timing whose cost or maxima are
///         not finite (sd so large that sd^2 overflows) is infeasible, with J = +inf (never NaN) and
///         the reason in `overflow`.
TimingEvaluation evaluate_timing(const Problem& problem, const VectorX& s, const VectorX& sd,
                                 int substeps = 8);

}  // namespace tetraj
