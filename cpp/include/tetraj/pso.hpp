/// @file pso.hpp
/// Parallel particle swarm optimisation of x = [t_f, t_u, t_a] (the paper's Section II-B).
///
/// The algorithm (pso_minimize):
///  - Search box (closed, coupled):
///      t_min <= t_f <= t_max,
///      alpha1 * t_f <= t_u <= alpha2 * t_f,
///      0 <= t_a <= (1 - t_a_margin) * (t_f - t_u) / 2,
///    so t_b = (t_f - t_u - 2 t_a)/4 >= t_a_margin (t_f - t_u)/4 > 0 when t_a_margin > 0. The paper's
///    open bounds (0 < t_f, alpha1 t_f < t_u < alpha2 t_f, 0 < t_a < (t_f - t_u)/2) are closed by t_min
///    and t_a_margin so that a projection onto the box always exists.
///  - Box-fraction coordinates u in [0,1]^3 map onto the box by
///      t_f = t_min + u0 (t_max - t_min), t_u = (alpha1 + u1 (alpha2 - alpha1)) t_f,
///      t_a = u2 (1 - t_a_margin)(t_f - t_u)/2.
///  - Initial swarm (iteration 0): u uniform in (0,1)^3 per particle, x = x(u); velocity zero.
///  - Iteration j = 1..N (synchronous: every particle moves with the global best of iteration j-1):
///      v = w v + c1 r1 (pbest - x) + c2 r2 (gbest - x),   x = x + v p_t,
///    r1, r2 drawn per particle and per dimension, uniform in the open interval (0,1); then the bound
///    handling below; then the whole swarm is evaluated in parallel; then personal and global bests
///    are updated serially in particle order.
///  - Random numbers: particle i owns a std::mt19937_64 seeded from splitmix64 of (seed, i) and draws
///    u (3 numbers) once, then r1 (3) and r2 (3) per iteration. Evaluations run on a dynamic schedule
///    into per-particle slots and every reduction is serial and index-ordered, so a seed gives
///    bit-identical results for any thread count (provided the objective is a pure function of x).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tetraj/problem.hpp"

namespace tetraj {

/// What happens to a particle that leaves the coupled box (see the file comment). Coordinates are
/// handled in the order t_f, t_u, t_a, because the bounds of t_u depend on t_f and those of t_a on both.
enum class BoundHandling {
  clamp,     ///< project onto the box (t_f first, then t_u, then t_a); zero each clipped velocity component
  reflect,   ///< mirror the coordinate back about the violated bound and reverse its velocity component;
             ///< when the mirror image is still outside (overshoot larger than the box), clamp and zero it
  fraction,  ///< positions, velocities and bests live in u in [0,1]^3 (x = x(u)); clamp u to [0,1] and
             ///< zero each clipped velocity component. Velocities are then in box fractions.
};

/// How limits enter the comparison of particles.
enum class ConstraintHandling {
  /// The paper's eq. (11)-(12): F_i = J_i + sigma sum_k W_k p_k(x_i) with
  /// W_k = sum_i p_k(x_i) / sum_k sum_i p_k(x_i) over the CURRENT swarm, recomputed every iteration
  /// (W = 0 when no particle violates anything). Personal and global bests keep their J and p vector
  /// and are re-scored with the current iteration's W before being compared with the new positions,
  /// so every comparison of one iteration uses one W. The best-so-far fitness is therefore not
  /// necessarily monotone in this mode.
  paper,
  /// Deb's rules: a feasible particle (violation == 0) beats an infeasible one; two feasible ones
  /// compare by J; two infeasible ones by ObjectiveValue::violation (normalised).
  feasibility_first,
};

/// "clamp", "reflect", "fraction".
const char* to_string(BoundHandling bounds);
/// "paper", "feasibility_first".
const char* to_string(ConstraintHandling constraints);
/// Inverse of to_string(BoundHandling). @throws InputError naming the accepted values.
BoundHandling bound_handling_from_string(const std::string& name);
/// Inverse of to_string(ConstraintHandling). @throws InputError naming the accepted values.
ConstraintHandling constraint_handling_from_string(const std::string& name);

/// PSO settings; defaults from the paper's Table III (t_min, alpha1, alpha2, t_a_margin, bounds,
/// constraints, seed and threads are ours: the paper gives no values).
/// Size bounds of the swarm (checked by validate(PsoOptions) before anything is allocated): the history
/// keeps 5 doubles per iteration, and each evaluation takes ~0.1-1 ms (1e8: hours on a few cores).
inline constexpr int kMaxSwarmSize = 1000000;
inline constexpr int kMaxPsoIterations = 1000000;
inline constexpr double kMaxPsoEvaluations = 1e8;
/// The densest verification grid, in multiples of ProblemOptions::samples.
inline constexpr int kMaxVerifyFactor = 100;

struct PsoOptions {
  int swarm_size = 50;        ///< m, 1 ... 1e6
  int iterations = 100;       ///< N, >= 0 (0: only the initial swarm is evaluated)
  double inertia = 0.7298;    ///< w (finite)
  double c1 = 1.4962;         ///< individual factor (finite)
  double c2 = 1.4962;         ///< social factor (finite)
  double pseudo_time = 0.55;  ///< p_t, > 0 (multiplies the velocity in the position update)
  double t_max = 20.0;        ///< largest t_f [s], > t_min
  double t_min = 1e-3;        ///< smallest t_f kept in the box [s], > 0 (the paper's 0 < t_f)
  double alpha1 = 0.1;        ///< t_u >= alpha1 t_f; 0 < alpha1 < alpha2
  double alpha2 = 0.8;        ///< t_u <= alpha2 t_f; alpha2 < 1
  double t_a_margin = 1e-3;   ///< keeps t_b > 0: t_a <= (1 - margin)(t_f - t_u)/2; 0 <= margin < 1
  /// Shortest transition t_b [s], >= 0 (0: the paper's box). The paper's box lets t_b shrink to ~0,
  /// i.e. near-instant jerk transitions, whenever that lowers J; t_b_min > 0 adds t_b >= t_b_min to
  /// the box: t_f >= 4 t_b_min / (1 - alpha1), t_u <= t_f - 4 t_b_min, t_a <= (t_f - t_u - 4 t_b_min)/2,
  /// and t_u = t_u_lo + u1 (t_u_hi - t_u_lo) in box-fraction coordinates.
  double t_b_min = 0.0;
  BoundHandling bounds = BoundHandling::clamp;
  ConstraintHandling constraints = ConstraintHandling::feasibility_first;
  double sigma = 1.0;  ///< penalty factor sigma of eq. (11) (Table III), finite, >= 0
  /// optimize() only: the swarm plans against the limits scaled by (1 - limit_margin), 0 <= margin < 1.
  /// Why: the optimum sits on an active limit. The evaluation locates peaks between samples, but a
  /// peak its grid fails to bracket (e.g. on a coarse grid, within one interval of a switching time)
  /// can still be underestimated; the margin absorbs that, and the dense direct-mode verification
  /// checks the true limits. It costs ~limit_margin/2 relative in t_f.
  double limit_margin = 1e-5;
  /// optimize() only: the best x is verified in direct mode (IK and RNEA at every sample) on
  /// verify_factor x ProblemOptions::samples intervals, 1 ... 100. Peaks between samples are located
  /// exactly in both evaluations, so a denser grid mostly guards against a narrow peak that the
  /// optimiser's grid does not bracket; 2 gives a grid that shares only every other sample with it.
  int verify_factor = 2;
  std::uint64_t seed = 1;  ///< the only source of randomness
  int threads = 0;         ///< worker threads, 0 ... 1024; 0: std::thread::hardware_concurrency()
  /// Mode "required cruise speed" [m/s]: 0 or NaN = free (the default), else finite > 0.
  /// The cruise speed of the profile is sd_max = 2 s_e / (t_f + t_u) (from eq. 7 and s_e, whatever t_a), so a
  /// required speed v fixes t_u = 2 s_e / v - t_f: the search runs over (t_f, t_a) with t_f limited
  /// to the values that keep t_u inside the box, and every particle has sd_max = v exactly (not a
  /// penalty). Needs Objective::path_length; optimize() sets it. Exclusive with total_time.
  double cruise_speed = 0.0;
  /// Mode "fixed total time" [s]: 0 or NaN = free (the default), else t_min <= total_time <= t_max
  /// (and >= 4 t_b_min / (1 - alpha1)). The search runs over (t_u, t_a) with t_f = total_time exactly.
  /// Exclusive with cruise_speed.
  double total_time = 0.0;
};

/// Whether a mode value means "free" (0 or NaN).
inline bool mode_free(double value) { return value == 0.0 || std::isnan(value); }

/// @throws InputError naming the field, its value and what was expected.
void validate(const PsoOptions& options);

/// Cruise speeds [m/s] the box of `options` allows on a path of length s_e [m] (mode cruise_speed):
/// {v_min, v_max}, from t_f + t_u = 2 s_e / v with t_f in [t_min, t_max] and
/// alpha1 t_f <= t_u <= alpha2 t_f (and t_b >= t_b_min). Ignores options.cruise_speed.
/// @throws InputError for bad options or s_e <= 0.
std::array<double, 2> cruise_speed_range(const PsoOptions& options, double path_length);

/// Why x = [t_f, t_u, t_a] lies outside the closed search box of `options` (see the file comment),
/// or "" when it is inside. Each bound is relaxed by `rtol` relative (default 1e-9) so that a mean
/// of points on a face, or an x printed to 10 digits, still counts as inside. The reason names the
/// violated bound, its value and the options it comes from, e.g. "t_u = 9 s is above alpha2 t_f =
/// 8 s (alpha2 = 0.8)". Problem::evaluate accepts any x that defines a profile; this tells whether
/// the x also meets the uniform-section and duration bounds the optimiser searches within.
/// @throws InputError for bad options (see validate()) or rtol < 0.
std::string box_violation(const PsoOptions& options, double t_f, double t_u, double t_a, double rtol = 1e-9);

/// Number of workers pso_minimize() will use: `threads` (hardware concurrency when 0), capped at
/// swarm_size. Worker indices passed to Objective::evaluate are in [0, pso_worker_count(options)).
/// @throws InputError for bad options (see validate()).
int pso_worker_count(const PsoOptions& options);

/// What an objective returns for one x.
struct ObjectiveValue {
  double J = 0.0;          ///< cost (not NaN; +inf ranks last)
  VectorX p;               ///< violations p_k = max(0, h_k) >= 0, finite, size num_constraints (raw units)
  double violation = 0.0;  ///< sum_k p_k / limit_k (dimensionless), >= 0; 0 iff feasible (the PSO's test)
};

/// A generic objective over the box. evaluate(x, worker, out) is called concurrently from the
/// workers, each with its own worker index in [0, pso_worker_count(options)), so the objective can
/// keep one workspace per worker. `out` is the particle's slot and still holds that particle's
/// previous value (so p can be refilled without allocating): every field must be written.
/// An exception thrown by evaluate is rethrown by pso_minimize() on the calling thread; when several
/// particles throw, the one of the lowest particle index wins (whatever the thread count).
struct Objective {
  int num_constraints = 0;   ///< size of ObjectiveValue::p, >= 0
  double path_length = 0.0;  ///< s_e [m]; needed (> 0) only with PsoOptions::cruise_speed
  std::function<void(const Eigen::Vector3d& x, int worker, ObjectiveValue& out)> evaluate;
};

/// Result of one PSO run. "Iteration 0" is the evaluation of the initial swarm.
struct PsoResult {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  ///< the global best [t_f, t_u, t_a] [s]
  double J = 0.0;                               ///< cost at x
  /// paper: sigma sum_k W_k p_k(x) with the W of the last evaluated swarm (eq. 11);
  /// feasibility_first: the single-particle eq. (11), sigma sum_k p_k^2 / sum_k p_k (0 when feasible).
  double penalty = 0.0;
  double fitness = 0.0;                   ///< J + penalty (eq. 12)
  double violation = 0.0;                 ///< ObjectiveValue::violation at x
  bool feasible = false;                  ///< violation == 0
  std::vector<double> history;            ///< global-best fitness after iteration 0..N (size N+1)
  std::vector<double> history_violation;  ///< global-best violation after iteration 0..N
  RowMatrixX history_x;                   ///< global best after iteration 0..N, (N+1) x 3 [s]
  int evaluations = 0;                    ///< objective calls: swarm_size x (iterations run + 1)
  int threads = 1;                        ///< workers used (pso_worker_count)
  std::uint64_t seed = 0;                 ///< PsoOptions::seed
};

/// Called on the calling thread after iteration 0 (the initial swarm) and after every iteration
/// j = 1..N with (j, N, global-best fitness). Return false to stop: the result is then the best
/// after iteration j and the histories have j + 1 entries.
using PsoProgress = std::function<bool(int iteration, int iterations, double best_fitness)>;

/// Run the PSO on a generic objective (see the file comment for the exact algorithm).
/// Options and the objective are checked before any thread is started.
/// @throws InputError for bad options (naming the field), an empty objective, or an
///         objective value whose p has the wrong size or a negative entry;
///         tetraj::Error when the objective returns NaN (J, p or violation) or an infinite p;
///         any exception thrown by the objective or the progress callback, unchanged.
PsoResult pso_minimize(const Objective& objective, const PsoOptions& options,
                       const PsoProgress& progress = {});

/// Result of optimising a Problem, with the dense direct-mode verification of the best x.
struct PlanResult {
  PsoResult pso;
  bool feasible = false;    ///< pso.feasible (margin-tightened limits) and verification.feasible
  Evaluation best;          ///< structured evaluation at pso.x (the optimiser's grid)
  Evaluation verification;  ///< direct mode, verify_factor x problem.options().samples intervals
};

/// Optimise the timing of a Problem, then verify the best x.
/// The objective is problem.evaluate(t_f, t_u, t_a, Mode::structured) with one EvalWorkspace and one
/// Evaluation per worker (allocation-free after each worker's first call): J = Evaluation::J,
/// p_k = max(0, h_k) (3n constraints, 4n with a joint jerk limit; limits problem.limits()), violation =
/// Evaluation::violation. In the swarm loop the workspaces locate peaks between samples only for quantities
/// whose sampled maximum reaches 0.6 of the limit (EvalWorkspace::set_peak_refinement: the others cannot
/// reach their limit, so J and p are unchanged); `best` and `verification` locate every peak. The
/// The samples of the dense direct verification of `problem`: verify_factor x problem.options().samples,
/// checked (verify_factor 1 ... kMaxVerifyFactor, at most kMaxEvaluationSamples intervals) as an
/// InputError naming `field` ("PsoOptions.verify_factor", or a caller's argument such as "verify.factor").
int verification_samples(const Problem& problem, int verify_factor,
                         const std::string& field = "PsoOptions.verify_factor");

/// verification runs on the same workers (direct mode splits its samples into fixed chunks, so the
/// result does not depend on the thread count).
/// The swarm's penalty uses options.sigma; Evaluation::penalty in `best` and `verification` uses
/// problem.options().sigma (both 1 by default).
/// @throws std::invalid_argument for bad options, including t_a_margin == 0 (the profile needs t_b > 0);
///         whatever Problem::evaluate or the progress callback throws.
PlanResult optimize(const Problem& problem, const PsoOptions& options, const PsoProgress& progress = {});

}  // namespace tetraj
