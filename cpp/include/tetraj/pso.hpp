/// @file pso.hpp
/// Parallel particle swarm optimisation of x = [t_f, t_u, t_a] (the paper's Section II-B).
///
/// The algorithm (pso_minimize; the box is TimingBox, its code cpp/src/box.cpp):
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
#include <optional>
#include <string>
#include <vector>

#include "tetraj/enum_names.hpp"
#include "tetraj/types.hpp"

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

/// "clamp", "reflect", "fraction".
template <>
struct EnumTable<BoundHandling> {
  static constexpr const char* field = "PsoOptions.bounds";
  static constexpr std::array<std::pair<BoundHandling, const char*>, 3> entries{{
      {BoundHandling::clamp, "clamp"},
      {BoundHandling::reflect, "reflect"},
      {BoundHandling::fraction, "fraction"},
  }};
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

/// "paper", "feasibility_first".
template <>
struct EnumTable<ConstraintHandling> {
  static constexpr const char* field = "PsoOptions.constraints";
  static constexpr std::array<std::pair<ConstraintHandling, const char*>, 2> entries{{
      {ConstraintHandling::paper, "paper"},
      {ConstraintHandling::feasibility_first, "feasibility_first"},
  }};
};

// ---- the search box (cpp/src/box.cpp) ------------------------------------------------------------

/// What the uniform-speed section of the profile covers (TimingBox::uniform).
enum class UniformMode {
  /// The paper's time shares: alpha1 t_f <= t_u <= alpha2 t_f, whatever the path.
  shares,
  /// The whole seam [L_in, s_e - L_out] of a path with leads (Path::seam_begin/seam_end): the ramps are
  /// symmetric, each covers d = (s_e - v t_u)/2 with v = 2 s_e / (t_f + t_u), so the seam is at constant
  /// speed iff d <= L = min(L_in, L_out), i.e. t_u >= c t_f with c = (s_e - 2 L)/(s_e + 2 L) (clamped at 0).
  /// That bound replaces alpha1's; alpha2 applies to the room left above it: t_u <= (c + (1 - c) alpha2) t_f
  /// (>= alpha2 t_f, so alpha2 never caps it). Needs TimingBox::seam_lead > 0 and Objective::path_length.
  seam,
};

/// "shares", "seam".
template <>
struct EnumTable<UniformMode> {
  static constexpr const char* field = "TimingBox.uniform";
  static constexpr std::array<std::pair<UniformMode, const char*>, 2> entries{{
      {UniformMode::shares, "shares"},
      {UniformMode::seam, "seam"},
  }};
};

/// The closed coupled box of x = [t_f, t_u, t_a] the swarm searches (see the file comment) and its
/// modes; defaults from the paper's Table III (t_min, alpha1, alpha2 and t_a_margin are ours).
/// The modes are std::optional: unset is free. The Python binding and the configuration take 0 or NaN
/// for unset as well (mode.cruise_speed = 0), and the messages name the free value that way.
struct TimingBox {
  double t_min = 1e-3;       ///< smallest t_f kept in the box [s], > 0 (the paper's 0 < t_f)
  double t_max = 20.0;       ///< largest t_f [s], > t_min
  double alpha1 = 0.1;       ///< t_u >= alpha1 t_f; 0 < alpha1 < alpha2
  double alpha2 = 0.8;       ///< t_u <= alpha2 t_f; alpha2 < 1
  double t_a_margin = 1e-3;  ///< keeps t_b > 0: t_a <= (1 - margin)(t_f - t_u)/2; 0 <= margin < 1
  /// Shortest transition t_b [s], >= 0 (0: the paper's box). The paper's box lets t_b shrink to ~0,
  /// i.e. near-instant jerk transitions, whenever that lowers J; t_b_min > 0 adds t_b >= t_b_min to
  /// the box: t_f >= 4 t_b_min / (1 - alpha1), t_u <= t_f - 4 t_b_min, t_a <= (t_f - t_u - 4 t_b_min)/2,
  /// and t_u = t_u_lo + u1 (t_u_hi - t_u_lo) in box-fraction coordinates.
  double t_b_min = 0.0;
  /// Mode "required cruise speed" [m/s]: unset = free (the default), else finite > 0.
  /// The cruise speed of the profile is sd_max = 2 s_e / (t_f + t_u) (from eq. 7 and s_e, whatever t_a), so a
  /// required speed v fixes t_u = 2 s_e / v - t_f: the search runs over (t_f, t_a) with t_f limited
  /// to the values that keep t_u inside the box, and every particle has sd_max = v exactly (not a
  /// penalty). Needs Objective::path_length; optimize() sets it. Exclusive with total_time.
  std::optional<double> cruise_speed;
  /// Mode "fixed total time" [s]: unset = free (the default), else t_min <= total_time <= t_max
  /// (and >= 4 t_b_min / (1 - alpha1)). The search runs over (t_u, t_a) with t_f = total_time exactly.
  /// Exclusive with cruise_speed.
  std::optional<double> total_time;
  /// What the uniform section covers: the paper's time shares (default) or the whole seam.
  UniformMode uniform = UniformMode::shares;
  /// Mode seam: L = min(L_in, L_out) [m], the shorter lead of the path (optimize() sets it from
  /// Path::seam_begin() and Path::seam_end()); ignored in mode shares.
  double seam_lead = 0.0;
};

/// @throws InputError naming the field ("TimingBox.alpha2"), its value and what was expected.
void validate(const TimingBox& box);

/// Cruise speeds [m/s] the box allows on a path of length s_e [m] (mode cruise_speed):
/// {v_min, v_max}, from t_f + t_u = 2 s_e / v with t_f in [t_min, t_max] and
/// alpha1 t_f <= t_u <= alpha2 t_f (and t_b >= t_b_min). Ignores the modes.
/// @throws InputError for a bad box or s_e <= 0.
std::array<double, 2> cruise_speed_range(const TimingBox& box, double path_length);

/// Why x = [t_f, t_u, t_a] lies outside the closed search box (see the file comment), or "" when it
/// is inside. Each bound is relaxed by `rtol` relative (default 1e-9) so that a mean of points on a
/// face, or an x printed to 10 digits, still counts as inside. The reason names the violated bound,
/// its value and the options it comes from, e.g. "t_u = 9 s is above alpha2 t_f = 8 s (alpha2 = 0.8)".
/// Problem::evaluate accepts any x that defines a profile; this tells whether the x also meets the
/// uniform-section and duration bounds the optimiser searches within (with total_time set, the
/// smallest t_f is total_time).
/// @throws InputError for a bad box (see validate()) or rtol < 0.
/// The default of t_max when the user gives none (the configuration's pso.t_max unset): the box's own
/// default, 20 s (TimingBox{}.t_max, the paper's Table III), raised to total_time when that is set and, with
/// a required cruise speed v, to the largest t_f that gives v, 2 s_e / (v (1 + a1)) (a1: the lower share of
/// uniform_shares(), alpha1 or the seam's c), so that any speed v > 0 lies in the default box.
/// @throws InputError for a bad box (other than t_max), a bad mode or (with cruise_speed / mode seam)
///         a path length <= 0.
double default_t_max(const TimingBox& box, double path_length);

/// path_length: s_e [m], needed (> 0) in mode seam only.
std::string box_violation(const TimingBox& box, double t_f, double t_u, double t_a, double rtol = 1e-9,
                          double path_length = 0.0);

/// The box bounds t_u must keep in shares of t_f, {lower, upper}: {alpha1, alpha2} in mode shares,
/// {c, c + (1 - c) alpha2} in mode seam (see UniformMode::seam; path_length s_e > 0 needed there).
std::array<double, 2> uniform_shares(const TimingBox& box, double path_length);

/// A bound of the box that x = [t_f, t_u, t_a] sits on, within rtol relative: what it is, its
/// configuration key and its value. Empty key when x is inside, away from every bound.
struct ActiveBound {
  std::string bound;   ///< "t_u = alpha2 t_f", "t_f = t_max", "t_f = t_min", "t_u = c t_f (seam)", ...
  std::string key;     ///< the key that moves it: "pso.alpha2", "pso.t_max", "path.lead_in", ...
  double value = 0.0;  ///< the bound's value [s]
};

/// The active bound of x (see ActiveBound), in the order t_f, t_u, t_a; in the modes the bounds the mode
/// fixes (t_f = total_time, t_f + t_u = 2 s_e / v) are not reported. path_length as in box_violation.
ActiveBound active_box_bound(const TimingBox& box, double t_f, double t_u, double t_a, double path_length,
                             double rtol = 1e-6);

// ---- the swarm -----------------------------------------------------------------------------------

/// Size bounds of the swarm (checked by validate(PsoOptions) before anything is allocated): the history
/// keeps 5 doubles per iteration, and each evaluation takes ~0.1-1 ms (1e8: hours on a few cores).
inline constexpr int kMaxSwarmSize = 1000000;
inline constexpr int kMaxPsoIterations = 1000000;
inline constexpr double kMaxPsoEvaluations = 1e8;

/// The swarm's settings; defaults from the paper's Table III (bounds, constraints, seed and threads
/// are ours: the paper gives no values).
struct PsoOptions {
  int swarm_size = 50;        ///< m, 1 ... 1e6
  int iterations = 100;       ///< N, >= 0 (0: only the initial swarm is evaluated)
  double inertia = 0.7298;    ///< w (finite)
  double c1 = 1.4962;         ///< individual factor (finite)
  double c2 = 1.4962;         ///< social factor (finite)
  double pseudo_time = 0.55;  ///< p_t, > 0 (multiplies the velocity in the position update)
  BoundHandling bounds = BoundHandling::clamp;
  ConstraintHandling constraints = ConstraintHandling::feasibility_first;
  /// Penalty factor sigma of eq. (11) used by the swarm (Table III: 1), finite, >= 0. Unset (the
  /// default): optimize() takes ProblemOptions::sigma, the one source of sigma (the configuration's
  /// cost.sigma), so the swarm and the evaluations it reports agree; pso_minimize() takes 1. Set: the
  /// swarm's penalty only (an override for one run; the evaluations keep ProblemOptions::sigma).
  std::optional<double> sigma;
  std::uint64_t seed = 1;  ///< the only source of randomness
  int threads = 0;         ///< worker threads, 0 ... 1024; 0: std::thread::hardware_concurrency()
};

/// @throws InputError naming the field ("PsoOptions.c1"), its value and what was expected.
void validate(const PsoOptions& options);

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
  double path_length = 0.0;  ///< s_e [m]; needed (> 0) only with TimingBox::cruise_speed or mode seam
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

/// Run the PSO on a generic objective over `box` (see the file comment for the exact algorithm).
/// Options, box and the objective are checked before any thread is started.
/// @throws InputError for bad options or box (naming the field), an empty objective, or an
///         objective value whose p has the wrong size or a negative entry;
///         tetraj::Error when the objective returns NaN (J, p or violation) or an infinite p;
///         any exception thrown by the objective or the progress callback, unchanged.
PsoResult pso_minimize(const Objective& objective, const PsoOptions& options, const TimingBox& box,
                       const PsoProgress& progress = {});

}  // namespace tetraj
