/// @file topp.hpp
/// The problem's limits as the constraints of a time-optimal path parameteriser (TOPP-RA's canonical
/// linear form), from the same structured coefficients as Problem::evaluate: what tetraj.compare hands
/// to TOPP-RA.
#pragma once

#include "tetraj/timing.hpp"

namespace tetraj {

/// How viscous friction mu g' sd (not of the form a u + b x + c in u = sdd, x = sd^2) enters the
/// torque rows.
enum class ToppFriction {
  bound,   ///< bounded conservatively by linear functions of x (see canonical_rows())
  ignore,  ///< left out (the evaluation of the result still includes it)
};

/// The constraint rows (a u + b x + c) <= 1 at each gridpoint i, in u = sdd on interval i and
/// x = sd^2 at s_i, normalised by the (tightened) limits.
struct ToppRows {
  /// (N+1, 1 + 12 n) each. Columns: the joint-speed row in the middle of the interval, then for each
  /// of the three points of interval i (near end s_i, middle, far end s_{i+1}) the rows qdd <= qdd_max
  /// (n), -qdd <= qdd_max (n), tau <= tau_max (n), -tau <= tau_max (n).
  RowMatrixX a, b, c;
  VectorX x_speed;  ///< (N+1,) joint-speed bound on x at the gridpoints [m^2/s^2] (1e12 where no joint moves)
};

/// TOPP-RA's constraints for the problem on the gridpoints `grid` (0 = s_0 < ... < s_N = s_e [m]),
/// with every limit tightened to (1 - limit_margin) limit. Interval i is checked with its own u at
/// three points: the near end (right-side coefficients at s_i, x_i), the middle (s_i + delta_i / 2,
/// x_i + delta_i u: x is linear in s) and the far end (left-side coefficients at s_{i+1},
/// x_i + 2 delta_i u); the last gridpoint uses its own coefficients. The joint speed enters as the
/// bound x_speed (near) and as the middle row.
///
/// Friction with ToppFriction::bound: where mu g' sd pushes towards the limit it is bounded by the
/// tangent of the concave sqrt(x) at a reference x_0 (sqrt(x) <= sqrt(x_0)/2 + x / (2 sqrt(x_0))),
/// where it pulls away by the chord sqrt(x) >= x / sqrt(x_max) on [0, x_max], x_max the speed bound;
/// both hold for every 0 <= x <= x_max. The reference is `x_ref` (N+1,) at the gridpoints (e.g. the
/// previous parameterisation's sd^2; the middle takes the mean of its ends), or, when x_ref is
/// empty, the speed bound; it is clipped to [1e-9 max finite x_speed, x_speed].
/// @throws InputError for a grid outside [0, s_e] (path_coefficients()), limit_margin outside [0, 1)
///         or an x_ref of the wrong size; std::invalid_argument for fewer than 2 gridpoints.
/// The most gridpoints canonical_rows() accepts (the rows take ~1.8 KB per gridpoint for 6 joints, and
/// TOPP-RA solves one small LP per gridpoint and pass: 1e5 ~ 175 MB of rows and about a minute).
inline constexpr int kMaxToppGridpoints = 100000;
/// InputError naming `field` unless 3 <= count <= kMaxToppGridpoints (canonical_rows() checks its
/// grid with it; `tetraj compare --gridpoints` before building the grid).
void check_topp_gridpoints(double count, const std::string& field = "canonical_rows.grid");

ToppRows canonical_rows(const Problem& problem, const VectorX& grid, double limit_margin,
                        ToppFriction friction = ToppFriction::bound, const VectorX& x_ref = VectorX());

}  // namespace tetraj
