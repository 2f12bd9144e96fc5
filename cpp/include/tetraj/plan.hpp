/// @file plan.hpp
/// optimize(): the PSO of pso.hpp applied to a Problem, and the dense direct-mode verification of its
/// best x. The generic swarm (pso.hpp) knows nothing of Problem; this header joins the two.
#pragma once

#include <array>
#include <string>

#include "tetraj/problem.hpp"
#include "tetraj/pso.hpp"

namespace tetraj {

/// The densest verification grid, in multiples of ProblemOptions::samples.
inline constexpr int kMaxVerifyFactor = 100;

/// The settings of optimize(): the swarm's, the box it searches, and the two of optimize() itself.
struct PlanOptions {
  PsoOptions swarm;  ///< the swarm (PsoOptions::sigma unset: the problem's ProblemOptions::sigma)
  TimingBox box;     ///< the search box and its modes
  /// The swarm plans against the limits scaled by (1 - limit_margin), 0 <= margin < 1.
  /// Why: the optimum sits on an active limit. The evaluation locates peaks between samples, but a
  /// peak its grid fails to bracket (e.g. on a coarse grid, within one interval of a switching time)
  /// can still be underestimated; the margin absorbs that, and the dense direct-mode verification
  /// checks the true limits. It costs ~limit_margin/2 relative in t_f.
  double limit_margin = 1e-5;
  /// The best x is verified in direct mode (IK and RNEA at every sample) on verify_factor x
  /// ProblemOptions::samples intervals, 1 ... 100. Peaks between samples are located exactly in both
  /// evaluations, so a denser grid mostly guards against a narrow peak that the optimiser's grid does
  /// not bracket; 2 gives a grid that shares only every other sample with it.
  int verify_factor = 2;
};

/// validate(options.swarm), validate(options.box), then limit_margin and verify_factor.
/// @throws InputError naming the field ("PlanOptions.limit_margin", "TimingBox.alpha2", ...).
void validate(const PlanOptions& options);

/// Result of optimising a Problem, with the dense direct-mode verification of the best x.
struct PlanResult {
  PsoResult pso;
  bool feasible = false;    ///< pso.feasible (margin-tightened limits) and verification.feasible
  Evaluation best;          ///< structured evaluation at pso.x (the optimiser's grid)
  Evaluation verification;  ///< direct mode, verify_factor x problem.options().samples intervals
};

/// The samples of the dense direct verification of `problem`: verify_factor x problem.options().samples,
/// checked (verify_factor 1 ... kMaxVerifyFactor, at most kMaxEvaluationSamples intervals) as an
/// InputError naming `field` ("PlanOptions.verify_factor", or a caller's argument such as "verify.factor").
int verification_samples(const Problem& problem, int verify_factor,
                         const std::string& field = "PlanOptions.verify_factor");

/// The shorter lead of a path, min(seam_begin, length - seam_end) [m] (0 without leads).
double seam_lead(const Path& path);

/// `box` with TimingBox::seam_lead set from the problem's path (what optimize() searches).
TimingBox plan_box(const Problem& problem, const TimingBox& box);

/// Where the profile of x puts the seam [s_seam_begin, s_seam_end] of the problem's path.
struct SeamWindow {
  double s_begin = 0.0;   ///< Path::seam_begin() [m]
  double s_end = 0.0;     ///< Path::seam_end() [m]
  double ramp = 0.0;      ///< length of each ramp, d = (s_e - sd_max t_u)/2 [m]
  double lead_in = 0.0;   ///< the lead-in's length the acceleration ramp uses, min(d, s_begin) [m]
  double lead_out = 0.0;  ///< the lead-out's length the deceleration ramp uses, min(d, s_e - s_end) [m]
  double share = 0.0;     ///< share of the seam's length at the cruise speed, in [0, 1]
  double t_on = 0.0;      ///< t at s_begin [s] (process on)
  double t_off = 0.0;     ///< t at s_end [s] (process off)
  double speed = 0.0;     ///< cruise speed sd_max [m/s]
};

/// The seam window of x = [t_f, t_u, t_a] on the problem's path. @throws InputError for an invalid x.
SeamWindow seam_window(const Problem& problem, double t_f, double t_u, double t_a);

/// What would plan feasibly on the same path and limits (feasible_limits()).
struct FeasibleLimits {
  double cruise_speed = 0.0;  ///< the fastest required cruise speed found feasible [m/s]; 0: none in the box
  double total_time = 0.0;    ///< the shortest fixed total time found feasible [s]; 0: none in the box
  /// The t_max [s] each suggestion was planned with: the options' t_max, or default_t_max() of the mode
  /// when that is larger (the search is not limited by t_max; plan the suggestion with this t_max).
  double speed_t_max = 0.0;
  double time_t_max = 0.0;
  int plans = 0;  ///< optimize() runs spent
};

/// The fastest cruise speed the cruise alone admits at the grid nodes of [s_a, s_b] [m]: in the cruise
/// sd = v and sdd = sddd = 0, so at a node qd = g' v, qdd = g'' v^2, qddd = g''' v^3 and
/// tau = b v^2 + mu g' v + c (the joint path's g', g'', g''', b, c; mu: the viscous coefficients); the least
/// over the nodes, the joints and the limited quantities (problem.limits()) of the largest v >= 0 that keeps
/// the quantity within its limit (for tau the least of the largest v with tau <= tau_max and the largest with
/// tau >= -tau_max). A plan whose uniform section covers a node of [s_a, s_b] at a faster speed exceeds a
/// limit there. 0 when a node admits no speed v >= 0 (its torque), +inf when nothing limits.
/// @throws InputError ("cruise_speed_cap.s_b") unless 0 <= s_a <= s_b <= path length.
double cruise_speed_cap(const Problem& problem, double s_a, double s_b);

/// The part [d, s_e - d] of a path of length s_e that every x in the box keeps in its uniform section:
/// the uniform section covers v t_u = 2 s_e r / (1 + r), r = t_u / t_f, smallest at r = c =
/// uniform_shares(box, s_e)[0], so d = s_e (1 - c) / (2 (1 + c)) (mode seam: d = L, the shorter lead).
std::array<double, 2> always_cruising(const TimingBox& box, double s_e);

/// The fastest feasible cruise speed and the shortest feasible total time, found by planning: each is a
/// bisection (on a log scale, to rel_tol relative) on the mode's value, with optimize() over the remaining
/// free parameters ((t_f, t_a) at a speed, (t_u, t_a) at a time) as the test, PlanResult::feasible (the
/// verification included) as the answer. The speed is searched from its upper bracket, the least of the
/// box's fastest (cruise_speed_range()[1]) and cruise_speed_cap() over always_cruising(): feasible there, it
/// is the answer (one plan), else down by ratios 1 + 10 rel_tol squared at each step to bracket the limit,
/// then the bisection; the time down from t_max, halving, down to the smallest t_f of the box (stepping the
/// other way first when the start is infeasible, t_max raised as needed). Both keep options (swarm, seed,
/// box, mode "seam"); the options' own mode is ignored. A suggestion is feasible when planned with the same
/// options; 1 + rel_tol beyond it was not. Cost: ~2 log2(range / rel_tol) plans.
/// @throws InputError for bad options or rel_tol outside (0, 1).
FeasibleLimits feasible_limits(const Problem& problem, const PlanOptions& options, double rel_tol = 1e-3);

/// Optimise the timing of a Problem, then verify the best x.
/// The objective is problem.evaluate(t_f, t_u, t_a, Mode::structured) with one EvalWorkspace and one
/// Evaluation per worker (allocation-free after each worker's first call): J = Evaluation::J,
/// p_k = max(0, h_k) (3n constraints, 4n with a joint jerk limit; limits problem.limits()), violation =
/// Evaluation::violation. In the swarm loop the workspaces locate peaks between samples only for quantities
/// whose sampled maximum reaches 0.6 of the limit (EvalWorkspace::set_peak_refinement: the others cannot
/// reach their limit, so J and p are unchanged); `best` and `verification` locate every peak. The
/// verification runs on the same workers (direct mode splits its samples into fixed chunks, so the
/// result does not depend on the thread count).
/// The swarm's penalty uses options.swarm.sigma when set, else problem.options().sigma, which
/// Evaluation::penalty in `best` and `verification` always uses.
/// @throws InputError for bad options, including t_a_margin == 0 (the profile needs t_b > 0);
///         whatever Problem::evaluate or the progress callback throws.
PlanResult optimize(const Problem& problem, const PlanOptions& options, const PsoProgress& progress = {});

}  // namespace tetraj
