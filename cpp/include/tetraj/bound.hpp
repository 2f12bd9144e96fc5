/// @file bound.hpp
/// A lower bound on the time-energy cost J of any timing of the problem's path: the second-order cone
/// program (SOCP) of Verscheure et al. (2009) in b = sd^2 on an s-grid, assembled from the same
/// structured coefficients as Problem::evaluate, in the form conic solvers take (Clarabel's
/// min q^T z s.t. A z + s = h, s in K). The Python side (tetraj.bound) solves it.
#pragma once

#include <vector>

#include "tetraj/timing.hpp"

namespace tetraj {

/// What the bound covers.
struct BoundOptions {
  /// The uniform-speed section [s_begin, s_end] [m] (both gridpoints; equal: no section): b is one
  /// value at every gridpoint in it (the planned timing's cruise).
  double uniform_begin = 0.0;
  double uniform_end = 0.0;
  double cruise_speed = 0.0;  ///< > 0: b = cruise_speed^2 on the section [m/s]; 0: free
  double total_time = 0.0;    ///< > 0: the time is at most total_time [s] (the fixed-time mode, relaxed)
  /// true: viscous friction mu g' sd enters the torque limits and the energy by the relaxation of
  /// bound_problem(); false: the frictionless problem.
  bool friction = true;
  /// true: the certified relaxation (see bound_problem()), a lower bound on the continuous problem;
  /// false: the Verscheure discretisation, which converges to it from above.
  bool certified = true;
  /// bound_grid(): intervals per IK cell of the certified bound's grid, 1 ... kMaxBoundRefine.
  int refine = 1;
  /// bound_grid(): uniform intervals on [0, s_e] of the discretisation's grid (certified = false),
  /// 2 ... kMaxBoundIntervals.
  int intervals = 400;
};

/// The largest BoundOptions::refine and BoundOptions::intervals.
inline constexpr int kMaxBoundRefine = 64;
inline constexpr int kMaxBoundIntervals = 100000;

/// The SOCP min q^T z + q0 s.t. A z + s = h, s in K (K: `zero` equalities, then `nonnegative`
/// inequalities, then one second-order cone per entry of `soc`, in row order).
struct BoundProblem {
  VectorX s;  ///< the gridpoints (N+1,) [m]
  Eigen::VectorXi A_row, A_col;
  VectorX A_val;  ///< A as triplets (duplicates summed)
  int rows = 0, cols = 0;
  VectorX h;
  int zero = 0, nonnegative = 0;
  std::vector<int> soc;  ///< sizes of the second-order cones
  /// q = w1 q_time + w2 q_energy; J_t = q_time^T z, J_e = q_energy^T z + energy0.
  VectorX q_time, q_energy;
  double energy0 = 0.0;
  /// Where the variables are in z: b_k at b_index + k, sqrt(b_k) (relaxed: <=) at c_index + k.
  int b_index = 0, c_index = 0;
};

/// The bound's SOCP on the gridpoints `grid` (0 = s_0 < ... < s_N = s_e [m]), under the problem's
/// full limits (no limit_margin) and its weights.
///
/// Discretisation (Verscheure et al. 2009): b_k = sd^2 at s_k, piecewise linear in s, so the path
/// acceleration u_k = (b_{k+1} - b_k) / (2 delta_k) is constant on interval k; b_0 = b_N = 0. The
/// joint speed is limited at every gridpoint, the joint acceleration and the torque at both ends of
/// every interval (one-sided coefficients), nowhere in between. Time 2 delta_k / (c_k + c_{k+1}) per
/// interval with c_k <= sqrt(b_k) (exact for constant u); energy: the trapezoid of tau^T tau / sd in s.
///
/// Friction tau = tau0 + k sqrt(b), k = mu g' (BoundOptions::friction): a relaxation, never a
/// restriction. Where k sqrt(b) pulls away from a torque limit the limit is kept exactly (affine <=
/// k c with c <= sqrt(b) is convex); where it pushes towards it, sqrt(b) is replaced by its chord
/// b / sqrt(b_max) <= sqrt(b) on [0, b_max] (b_max the joint-speed bound), which only loosens the
/// limit. The energy tau^T tau / sd = tau0^T tau0 / sd + 2 tau0^T k + k^T k sd is kept exactly except
/// that its last term takes c <= sqrt(b), which only lowers it.
/// Jerk limits are not part of it (dropping them only lowers the bound).
///
/// BoundOptions::certified (the default) assembles instead a relaxation that every continuous timing
/// of the structured model satisfies, so that its optimum is a lower bound on J of any feasible timing
/// with the same section and mode, whatever the grid. Per interval I_k of length delta the variables
/// are b at the ends, the mean B_k of b over I_k and the mean torque T_k:
/// - time >= delta / sqrt(B_k) and energy >= delta T_k^T T_k / sqrt(B_k) (Jensen: b^(-1/2) and
///   tau^T tau / sqrt(b) are convex);
/// - |u| <= U_k on I_k, U_k = min_j (qdd_max_j + max|g''_j| b_max) / min|g'_j| (the joint
///   acceleration limit), so b lies below the tent of slopes +-2 U_k through the ends:
///   B_k <= (b_k + b_{k+1}) / 2 + U_k delta / 2 - (b_{k+1} - b_k)^2 / (8 U_k delta), and
///   |b_{k+1} - b_k| <= 2 U_k delta;
/// - the mean of y = alpha u + beta b + gamma (a joint acceleration or a torque) lies in
///   alpha(mid) (b_{k+1} - b_k) / (2 delta) + [beta_lo, beta_hi] B_k + [gamma_lo, gamma_hi]
///   +- max|alpha - alpha(mid)| U_k, the ranges over I_k; friction adds [k_lo, k_hi] R_k with R_k the
///   mean of sqrt(b), R_k^2 <= B_k, R_k >= B_k / sqrt(b_max); each mean within its limit;
/// - b_k <= the joint-speed bound at the gridpoints, B_k <= its maximum over I_k; on the uniform
///   section b_k = b_{k+1} = B_k (u = 0).
/// The coefficients are cubic polynomials on each IK cell (JointPath::interpolate()), so their ranges
/// are exact when no IK node lies inside an interval: the grid must refine the IK nodes. The bound
/// converges to the continuous optimum from below at O(delta).
/// @throws InputError for fewer than 3 gridpoints, a grid not increasing from 0 to s_e, a uniform
///         section that is not two gridpoints, a negative / non-finite cruise_speed or total_time, or
///         (certified) an IK node strictly inside an interval.
BoundProblem bound_problem(const Problem& problem, const VectorX& grid, const BoundOptions& options = {});

/// The gridpoints [m] of the bound for `options`: certified, the IK nodes with each cell cut into
/// `refine` equal intervals (a grid that refines the IK nodes); otherwise `intervals` equal intervals
/// on [0, s_e] plus the segment boundaries (points closer than 1e-6 s_e merged). Both gain the uniform
/// section's ends (when there is a section) unless a gridpoint lies within 1e-9 s_e of one.
/// @throws InputError for refine or intervals outside their ranges (BoundOptions.refine / .intervals).
VectorX bound_grid(const Problem& problem, const BoundOptions& options = {});

}  // namespace tetraj
