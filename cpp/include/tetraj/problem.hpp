/// @file problem.hpp
/// A planning problem (robot + path + weights) and the evaluation of a timing x = [t_f, t_u, t_a]:
/// sampled trajectory, cost J = w1 J_t + w2 J_e, the 3n constraint values h_k (4n with a joint jerk
/// limit) and the penalty.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tetraj/enum_names.hpp"
#include "tetraj/joint_path.hpp"
#include "tetraj/profile.hpp"

namespace tetraj {

namespace detail {
class Evaluator;      // the stages of Problem::evaluate() (private: cpp/src/eval_detail.hpp)
struct KernelTables;  // the structured evaluation's tables (private: cpp/src/kernel_tables.hpp)
}  // namespace detail

/// How the trajectory is computed from x.
enum class Mode {
  direct,      ///< IK (warm-started Newton) and RNEA at every sample: the reference
  structured,  ///< interpolated path coefficients, tau = a sdd + b sd^2 + c + mu g' sd: the fast path
};

/// "direct", "structured" (a bad name: InputError, field "mode").
template <>
struct EnumTable<Mode> {
  static constexpr const char* field = "mode";
  static constexpr std::array<std::pair<Mode, const char*>, 2> entries{{
      {Mode::direct, "direct"},
      {Mode::structured, "structured"},
  }};
};

/// How structured mode evaluates the uniform-speed (cruise) phase (ProblemOptions::cruise).
enum class CruiseMode {
  /// Exact integrals and maxima of the interpolated grid, no samples there, the ramps by
  /// Gauss-Lobatto (docs/performance.md, "The closed-form cruise").
  closed_form,
  sampled,  ///< Simpson pieces over the whole motion: the reference
};

/// "closed_form", "sampled".
template <>
struct EnumTable<CruiseMode> {
  static constexpr const char* field = "ProblemOptions.cruise";
  static constexpr std::array<std::pair<CruiseMode, const char*>, 2> entries{{
      {CruiseMode::closed_form, "closed_form"},
      {CruiseMode::sampled, "sampled"},
  }};
};

/// Cost and sampling options.
/// Size bounds of the evaluation (checked before anything is allocated; docs/reliability.md#limits).
/// Quadrature intervals of ProblemOptions::samples (cost.samples): 16 ... kMaxQuadratureSamples.
inline constexpr int kMaxQuadratureSamples = 1000000;
/// Intervals of one evaluate() call or of optimize()'s verification grid (verify_factor x samples):
/// about 300 bytes per sample of workspace (measured), ~0.5-1 us per sample in structured mode and
/// ~10-20 us in direct mode (4e6: ~1.2 GB, ~1 minute direct on one core).
inline constexpr int kMaxEvaluationSamples = 4000000;
/// Samples of one sample() or sample_quadrature() trajectory: about 350 bytes each for 6 joints
/// (2e6: ~700 MB, and a CSV of ~700 MB).
inline constexpr int kMaxTrajectorySamples = 2000000;

/// The samples of a trajectory over [0, t_f] at time step dt (t_k = k dt, plus t_f), checked against
/// kMaxTrajectorySamples: InputError naming `field` (e.g. "sample.dt"), with the smallest dt allowed.
double trajectory_samples(double t_f, double dt, const std::string& field = "sample.dt");

struct ProblemOptions {
  /// Quadrature intervals on [0, t_f] (16 ... kMaxQuadratureSamples): at least this many in all, split into
  /// pieces at the switching times and segment boundaries, composite Simpson on each. With the closed-form
  /// cruise the ramps' pieces take composite 5-point Gauss-Lobatto on a quarter of their share (panels of
  /// 4 samples, at least 2 panels), which is the more accurate (docs/performance.md, "The closed-form
  /// cruise").
  int samples = 1000;
  double w1 = 1.0;   ///< weight of J_t [1/s]
  double w2 = 2e-4;  ///< weight of J_e [1/(N^2 m^2 s)]
  /// Penalty factor of eq. (11): the one source of sigma (the configuration's cost.sigma); optimize()'s
  /// swarm uses it too unless PsoOptions::sigma overrides it.
  double sigma = 1.0;
  /// How structured mode evaluates the cruise phase (CruiseMode). Direct mode always samples.
  CruiseMode cruise = CruiseMode::closed_form;
  IkOptions ik;
};

/// Quantity index in the Q x n statistics matrices (Q = Problem::quantities(): 3, or 4 with qddd).
enum Quantity : int { tau = 0, qd = 1, qdd = 2, qddd = 3 };
/// "tau", "qd", "qdd", "qddd".
const char* quantity_name(int quantity);

/// The constraint closest to (or furthest beyond) its limit.
struct Binding {
  int quantity = 0;    ///< Quantity
  int joint = 0;       ///< 0-based
  double ratio = 0.0;  ///< max |value| / limit
  double t = 0.0;      ///< where [s]
  double s = 0.0;      ///< [m]
  int segment = 0;
};

/// Result of evaluating one x. Statistics are Q x n (Q = Problem::quantities()): rows tau, qd, qdd
/// and, only when the robot has a joint jerk limit, qddd (joint jerk [rad/s^3]); columns joints.
struct Evaluation {
  double t_f = 0.0, t_u = 0.0, t_a = 0.0, t_b = 0.0;
  double sdd_max = 0.0;    ///< peak path acceleration, from s_e (after eq. 7) [m/s^2]
  double sd_max = 0.0;     ///< cruise speed [m/s]
  double J_t = 0.0;        ///< t_f [s]
  double J_e = 0.0;        ///< integral of tau^T tau dt [N^2 m^2 s]
  double J = 0.0;          ///< w1 J_t + w2 J_e
  double penalty = 0.0;    ///< eq. (11) with W_k normalised over this evaluation alone
  double fitness = 0.0;    ///< J + penalty (eq. 12)
  double violation = 0.0;  ///< sum_k max(0, h_k) / limit_k (dimensionless)
  bool feasible = false;   ///< every h_k <= 0
  /// max |tau|, |qd|, |qdd| (, |qddd|) per joint over the trajectory: the samples, both one-sided limits at
  /// segment boundaries, and the peaks between samples, located by successive parabolic
  /// interpolation (up to 11 extra evaluations per peak). Always a value the trajectory takes.
  Eigen::MatrixXd max_abs;
  Eigen::MatrixXd ratio;       ///< max_abs / limit (0 for a joint without a jerk limit)
  Eigen::MatrixXd at_t;        ///< time of each maximum [s]
  Eigen::MatrixXd at_s;        ///< arc length of each maximum [m]
  Eigen::MatrixXi at_segment;  ///< segment of each maximum
  VectorX h;                   ///< the Q n values h_k = max|x| - limit (tau, then qd, then qdd, then qddd)
  Binding binding;
  int samples = 0;  ///< number of samples used (including one-sided duplicates)
  Mode mode = Mode::structured;
  /// Conditioning of the path (from the IK grid, the same for every x): the smallest singular value
  /// of J, where it occurs, and how many nodes are below IkOptions::ill_conditioned_tol. Reported, not
  /// refused: near a singularity g' and g'' grow and so do the joint speeds and accelerations.
  double min_sigma = 0.0;
  double min_sigma_s = 0.0;
  int min_sigma_segment = 0;
  int ill_conditioned_nodes = 0;
};

/// A sampled trajectory; arrays are samples x joints (row-major).
struct Trajectory {
  VectorX t, s, sd, sdd, sddd;
  Eigen::VectorXi segment;
  RowMatrixX q, qd, qdd, tau;
  /// Joint jerk q''' = g''' sd^3 + 3 g'' sd sdd + g' sddd [rad/s^3], in both modes from the grid's
  /// g', g'', g''' (interpolated; the IK gives no g''').
  RowMatrixX qddd;
  RowMatrixX tool_position;  ///< FK of q, samples x 3 [m] (the executed path)
  RowMatrixX path_position;  ///< P(s), samples x 3 [m] (the planned path)
  VectorX tool_speed;        ///< |J_v(q) qd| [m/s]
};

/// Per-thread scratch memory of Problem::evaluate(). Reusing one makes an evaluation allocation-free
/// in structured mode. Not thread-safe: one per thread.
class EvalWorkspace {
 public:
  explicit EvalWorkspace(const class Problem& problem);
  ~EvalWorkspace();
  EvalWorkspace(EvalWorkspace&&) noexcept;
  EvalWorkspace& operator=(EvalWorkspace&&) noexcept;

  /// Locate the peaks between samples only for the quantities whose sampled maximum reaches
  /// `min_ratio` x its limit (0, the default: for every quantity, so that every reported maximum is
  /// exact). The others keep their sampled maximum, a lower bound. A peak between samples exceeds the
  /// highest of the three samples around it by at most half their spread, so with min_ratio = 0.6 a
  /// quantity left unrefined stays below 0.9 of its limit: its constraint term is unchanged. The
  /// optimiser uses 0.6 in its swarm loop and 0 for every result it reports.
  /// @throws InputError (field "EvalWorkspace.set_peak_refinement") unless 0 <= min_ratio <= 1.
  void set_peak_refinement(double min_ratio);
  double peak_refinement() const;

  struct Impl;  ///< opaque: defined in cpp/src/eval_detail.hpp

 private:
  friend class Problem;
  std::unique_ptr<Impl> impl_;
};

/// Robot + path + options, with the joint path solved once at construction.
/// Immutable and thread-safe (each thread brings its own EvalWorkspace).
class Problem {
 public:
  /// @throws InputError for a bad option (field "ProblemOptions.samples", "IkOptions.ds", ...) or
  ///         q_seed ("JointPath.q_seed"); PathError when the path cannot be followed.
  Problem(const RobotModel& robot, const Path& path, const VectorX& q_seed,
          const ProblemOptions& options = {});

  const RobotModel& robot() const { return joint_path_->robot(); }
  const Path& path() const { return joint_path_->path(); }
  const JointPath& joint_path() const { return *joint_path_; }
  const ProblemOptions& options() const { return options_; }
  double path_length() const { return path().length(); }

  /// Evaluate x. `samples` overrides options().samples when > 0. `threads` (>= 1) applies to direct
  /// mode: its samples are cut into chunks of 256, each IK warm-started from the nearest grid node,
  /// which the threads share out; the result is the same for any thread count. Structured mode
  /// always runs on the calling thread (the optimiser parallelises over particles instead).
  /// @throws std::invalid_argument for an invalid x (with the reason); InputError for samples or
  ///         threads out of range (fields "evaluate.samples", "evaluate.threads").
  void evaluate(double t_f, double t_u, double t_a, Mode mode, EvalWorkspace& ws, Evaluation& out,
                int samples = 0, int threads = 1) const;
  Evaluation evaluate(double t_f, double t_u, double t_a, Mode mode = Mode::structured, int samples = 0,
                      int threads = 1) const;

  /// The trajectory on a uniform time grid t_k = k dt (plus t_f). Direct mode solves the IK at
  /// every sample; structured mode interpolates.
  Trajectory sample(double t_f, double t_u, double t_a, double dt, Mode mode = Mode::direct) const;
  /// The trajectory on the quadrature grid used by evaluate() (one-sided duplicates included).
  Trajectory sample_quadrature(double t_f, double t_u, double t_a, Mode mode = Mode::structured,
                               int samples = 0) const;

  /// Penalty of eq. (11) for given weights W_k (size 3n or 4n) and violations p_k = max(0, h_k).
  static double penalty(const VectorX& h, const VectorX& W, double sigma);
  /// The Q n limits in h order: tau_max, qd_max, qdd_max (, jerk_max).
  const VectorX& limits() const { return limits_; }
  /// Number of checked quantities: 3 (tau, qd, qdd), or 4 (also qddd) when some joint has a finite
  /// JointLimits::jerk_max. Only then does the evaluation compute the joint jerk.
  int quantities() const { return quantities_; }

 private:
  friend class detail::Evaluator;  // reads the kernel tables
  std::shared_ptr<const JointPath> joint_path_;
  ProblemOptions options_;
  VectorX limits_;
  int quantities_ = 3;
  std::shared_ptr<const detail::KernelTables> kernel_;  // built once by detail::build_kernel_tables()
};

}  // namespace tetraj
