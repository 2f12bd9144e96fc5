/// @file pso.cpp
/// The generic parallel PSO (pso_minimize) and the enum <-> string conversions.
#include "tetraj/pso.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <random>
#include <sstream>
#include <thread>

#include "thread_pool.hpp"

namespace tetraj {

const char* to_string(BoundHandling bounds) {
  switch (bounds) {
    case BoundHandling::clamp:
      return "clamp";
    case BoundHandling::reflect:
      return "reflect";
    case BoundHandling::fraction:
      return "fraction";
  }
  return "unknown";
}

const char* to_string(ConstraintHandling constraints) {
  switch (constraints) {
    case ConstraintHandling::paper:
      return "paper";
    case ConstraintHandling::feasibility_first:
      return "feasibility_first";
  }
  return "unknown";
}

BoundHandling bound_handling_from_string(const std::string& name) {
  for (BoundHandling b : {BoundHandling::clamp, BoundHandling::reflect, BoundHandling::fraction}) {
    if (name == to_string(b)) return b;
  }
  throw InputError("PsoOptions.bounds", "expected one of clamp, reflect, fraction, got '" + name + "'",
                   "unknown bound handling '" + name + "': expected one of clamp, reflect, fraction");
}

ConstraintHandling constraint_handling_from_string(const std::string& name) {
  for (ConstraintHandling c : {ConstraintHandling::paper, ConstraintHandling::feasibility_first}) {
    if (name == to_string(c)) return c;
  }
  throw InputError("PsoOptions.constraints", "expected one of paper, feasibility_first, got '" + name + "'",
                   "unknown constraint handling '" + name + "': expected one of paper, feasibility_first");
}

namespace {

std::string text(double v) { return format_number(v); }
std::string text(int v) { return std::to_string(v); }
std::string text(const std::string& v) { return v; }

// The message reads "<shown> = <value>: expected <expected>" (quoted by docs/errors.md); field() is
// the field path and detail() "expected <expected>, got <value>".
template <class T>
[[noreturn]] void bad_value(const std::string& field, const std::string& shown, const T& value,
                            const std::string& expected) {
  const std::string v = text(value);
  throw InputError(field, "expected " + expected + ", got " + v,
                   shown + " = " + v + ": expected " + expected);
}

template <class T>
[[noreturn]] void bad_option(const char* field, const T& value, const std::string& expected) {
  const std::string path = std::string("PsoOptions.") + field;
  bad_value(path, path, value, expected);
}

bool finite(double v) { return std::isfinite(v); }

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The stream of particle i depends on (seed, i) only; mixing twice keeps nearby seeds and nearby
// particle indices from giving correlated mt19937_64 states.
std::uint64_t particle_seed(std::uint64_t seed, int particle) {
  return splitmix64(splitmix64(seed) + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(particle) + 1));
}

// Uniform in the open interval (0, 1): 52 random bits k give (k + 0.5) 2^-52, which is exact in a
// double, so neither 0 nor 1 can come out (with 53 bits the top value would round to 1).
double open_unit(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 12) + 0.5) * 0x1.0p-52; }

// The closed coupled box. Every bound is computed by exactly these expressions, so a point clamped
// here passes a check written with the same formulas bit for bit.
// Smallest t_f of the box (t_min, or more when t_b_min > 0).
double box_t_f_lo(const PsoOptions& o) {
  return o.t_b_min > 0.0 ? std::max(o.t_min, 4.0 * o.t_b_min / (1.0 - o.alpha1)) : o.t_min;
}

// Range of t_f for which t_u = S - t_f stays in the box (mode cruise_speed, S = 2 s_e / v);
// empty (lo > hi) when no t_f does.
std::array<double, 2> cruise_t_f_range(const PsoOptions& o, double S) {
  double lo = std::max(box_t_f_lo(o), S / (1.0 + o.alpha2));
  if (o.t_b_min > 0.0) lo = std::max(lo, 0.5 * (S + 4.0 * o.t_b_min));  // t_u <= t_f - 4 t_b_min
  const double hi = std::min(o.t_max, S / (1.0 + o.alpha1));
  return {lo, hi};
}

struct Box {
  double t_min, t_max, alpha1, alpha2, margin, tb4, t_f_lo;
  double t_f_hi;        // largest t_f: t_max, or less in the modes
  double cruise = 0.0;  // mode cruise_speed: t_f + t_u = cruise (> 0), t_u is derived from t_f
  explicit Box(const PsoOptions& o, double path_length = 0.0)
      : t_min(o.t_min),
        t_max(o.t_max),
        alpha1(o.alpha1),
        alpha2(o.alpha2),
        margin(o.t_a_margin),
        tb4(4.0 * o.t_b_min),
        t_f_lo(box_t_f_lo(o)),
        t_f_hi(o.t_max) {
    if (!mode_free(o.total_time)) {
      t_f_lo = t_f_hi = o.total_time;
    } else if (!mode_free(o.cruise_speed)) {
      cruise = 2.0 * path_length / o.cruise_speed;
      const std::array<double, 2> r = cruise_t_f_range(o, cruise);
      t_f_lo = r[0];
      t_f_hi = r[1];
    }
  }
  bool derived_t_u() const { return cruise > 0.0; }
  // Mode cruise_speed: t_u = cruise - t_f, kept in the box against round-off at the ends of the range.
  double t_u_of(double t_f) const { return std::clamp(cruise - t_f, t_u_lo(t_f), t_u_hi(t_f)); }
  // With t_b_min > 0 the box also keeps t_b = (t_f - t_u - 2 t_a)/4 >= t_b_min; with t_b_min = 0 the
  // expressions are exactly the paper's box.
  double t_u_lo(double t_f) const { return alpha1 * t_f; }
  // (The max() absorb round-off at the corners t_f = t_f_lo and t_u = t_f - 4 t_b_min, so that
  // lo <= hi always holds for std::clamp.)
  double t_u_hi(double t_f) const {
    return tb4 > 0.0 ? std::max(t_u_lo(t_f), std::min(alpha2 * t_f, t_f - tb4)) : alpha2 * t_f;
  }
  double t_a_hi(double t_f, double t_u) const {
    const double hi = (1.0 - margin) * (t_f - t_u) / 2.0;
    return tb4 > 0.0 ? std::max(0.0, std::min(hi, (t_f - t_u - tb4) / 2.0)) : hi;
  }

  // Projects x onto the box in the order t_f, t_u, t_a; clipped[d] tells which coordinates moved.
  void clamp(Eigen::Vector3d& x, std::array<bool, 3>& clipped) const {
    auto clip = [](double& value, double lo, double hi) {
      const double c = std::clamp(value, lo, hi);
      const bool moved = c != value;
      value = c;
      return moved;
    };
    clipped[0] = clip(x[0], t_f_lo, t_f_hi);
    if (derived_t_u()) {
      x[1] = t_u_of(x[0]);
      clipped[1] = true;  // not a search coordinate: its velocity stays zero
    } else {
      clipped[1] = clip(x[1], t_u_lo(x[0]), t_u_hi(x[0]));
    }
    clipped[2] = clip(x[2], 0.0, t_a_hi(x[0], x[1]));
  }

  // x(u) of the file comment, followed by a projection that only absorbs rounding at u = 0 or 1.
  Eigen::Vector3d from_fraction(const Eigen::Vector3d& u) const {
    Eigen::Vector3d x;
    x[0] = t_f_lo + u[0] * (t_f_hi - t_f_lo);
    x[0] = std::clamp(x[0], t_f_lo, t_f_hi);
    if (derived_t_u()) {
      x[1] = t_u_of(x[0]);
    } else {
      x[1] = tb4 > 0.0 ? t_u_lo(x[0]) + u[1] * (t_u_hi(x[0]) - t_u_lo(x[0]))
                       : (alpha1 + u[1] * (alpha2 - alpha1)) * x[0];
      x[1] = std::clamp(x[1], t_u_lo(x[0]), t_u_hi(x[0]));
    }
    x[2] = u[2] * t_a_hi(x[0], x[1]);
    x[2] = std::clamp(x[2], 0.0, t_a_hi(x[0], x[1]));
    return x;
  }

  // Mirror about the violated bound, reverse the velocity; clamp and stop when still outside.
  void reflect(Eigen::Vector3d& x, Eigen::Vector3d& v) const {
    auto mirror = [](double& value, double& velocity, double lo, double hi) {
      if (value > hi) {
        value = 2.0 * hi - value;
      } else if (value < lo) {
        value = 2.0 * lo - value;
      } else {
        return;
      }
      velocity = -velocity;
      if (!(value >= lo && value <= hi)) {
        value = std::clamp(value, lo, hi);
        velocity = 0.0;
      }
    };
    mirror(x[0], v[0], t_f_lo, t_f_hi);
    if (derived_t_u()) {
      x[1] = t_u_of(x[0]);
      v[1] = 0.0;
    } else {
      mirror(x[1], v[1], t_u_lo(x[0]), t_u_hi(x[0]));
    }
    mirror(x[2], v[2], 0.0, t_a_hi(x[0], x[1]));
  }
};

std::string format_x(const Eigen::Vector3d& x) { return format_vector(x); }

// Checked serially on the calling thread, in particle order, so the reported particle is the same
// for any thread count.
void check_value(const ObjectiveValue& val, int num_constraints, int particle, const Eigen::Vector3d& x) {
  auto where = [&] { return " (particle " + std::to_string(particle) + ", x = " + format_x(x) + ")"; };
  if (val.p.size() != num_constraints) {
    const std::string expected = "num_constraints = " + std::to_string(num_constraints);
    throw InputError(
        "ObjectiveValue.p", "expected size " + expected + ", got " + std::to_string(val.p.size()) + where(),
        "objective returned p of size " + std::to_string(val.p.size()) + ": expected " + expected + where());
  }
  if (std::isnan(val.J)) throw Error("objective returned J = NaN" + where());
  if (std::isnan(val.violation)) throw Error("objective returned violation = NaN" + where());
  if (val.violation < 0.0) {
    throw InputError(
        "ObjectiveValue.violation", "expected >= 0, got " + format_number(val.violation) + where(),
        "objective returned violation = " + format_number(val.violation) + ": expected >= 0" + where());
  }
  for (int k = 0; k < num_constraints; ++k) {
    const double p = val.p[k];
    if (!finite(p)) {
      throw Error("objective returned p[" + std::to_string(k) + "] = " + format_number(p) + where());
    }
    if (p < 0.0) {
      const std::string pk = "p[" + std::to_string(k) + "]";
      throw InputError(
          "ObjectiveValue." + pk, "expected max(0, h_k) >= 0, got " + format_number(p) + where(),
          "objective returned " + pk + " = " + format_number(p) + ": expected max(0, h_k) >= 0" + where());
    }
  }
}

bool is_feasible(const ObjectiveValue& val) { return val.violation == 0.0; }

// Deb's rules; false on ties so the incumbent (or the lower index) is kept.
bool deb_better(const ObjectiveValue& a, const ObjectiveValue& b) {
  const bool fa = is_feasible(a), fb = is_feasible(b);
  if (fa != fb) return fa;
  if (fa) return a.J < b.J;
  return a.violation < b.violation;
}

// sigma sum_k W_k p_k, summed in k order.
double weighted_penalty(const VectorX& W, const VectorX& p, double sigma) {
  double s = 0.0;
  for (Eigen::Index k = 0; k < p.size(); ++k) s += W[k] * p[k];
  return sigma * s;
}

// eq. (11) with W_k = p_k / sum_k p_k, i.e. the weights of a swarm made of this particle alone.
double single_penalty(const VectorX& p, double sigma) {
  double sum = 0.0, sum_sq = 0.0;
  for (Eigen::Index k = 0; k < p.size(); ++k) {
    sum += p[k];
    sum_sq += p[k] * p[k];
  }
  return sum > 0.0 ? sigma * (sum_sq / sum) : 0.0;
}

}  // namespace

std::string box_violation(const PsoOptions& o, double t_f, double t_u, double t_a, double rtol) {
  validate(o);
  if (!(rtol >= 0.0)) bad_value("box_violation.rtol", "PsoOptions.(box_violation) rtol", rtol, ">= 0");
  // (10 digits, not format_number: these are computed bounds, 4.2 reads better than 4.2000000000000002)
  std::ostringstream os;
  os.precision(10);
  if (!(std::isfinite(t_f) && std::isfinite(t_u) && std::isfinite(t_a))) {
    os << "x = " << format_x(Eigen::Vector3d(t_f, t_u, t_a)) << " is not finite";
    return os.str();
  }
  const Box box(o);
  auto below = [rtol](double v, double lo, double scale) { return v < lo - rtol * scale; };
  auto above = [rtol](double v, double hi, double scale) { return v > hi + rtol * scale; };
  if (below(t_f, box.t_f_lo, box.t_f_lo)) {
    os << "t_f = " << t_f << " s is below the smallest t_f " << box.t_f_lo << " s ("
       << (box.t_f_lo > o.t_min ? "4 t_b_min / (1 - alpha1), t_b_min = " : "t_min = ")
       << (box.t_f_lo > o.t_min ? o.t_b_min : o.t_min) << " s)";
    return os.str();
  }
  if (above(t_f, o.t_max, o.t_max)) {
    os << "t_f = " << t_f << " s is above t_max = " << o.t_max << " s";
    return os.str();
  }
  const double u_lo = box.t_u_lo(t_f), u_hi = box.t_u_hi(t_f);
  if (below(t_u, u_lo, t_f)) {
    os << "t_u = " << t_u << " s is below alpha1 t_f = " << u_lo << " s (alpha1 = " << o.alpha1
       << ", t_u / t_f = " << t_u / t_f << ")";
    return os.str();
  }
  if (above(t_u, u_hi, t_f)) {
    os << "t_u = " << t_u << " s is above ";
    if (u_hi < o.alpha2 * t_f) {
      os << "t_f - 4 t_b_min = " << u_hi << " s (t_b_min = " << o.t_b_min << " s)";
    } else {
      os << "alpha2 t_f = " << u_hi << " s (alpha2 = " << o.alpha2 << ", t_u / t_f = " << t_u / t_f << ")";
    }
    return os.str();
  }
  const double a_hi = box.t_a_hi(t_f, t_u);
  if (below(t_a, 0.0, t_f)) {
    os << "t_a = " << t_a << " s is below 0 s";
    return os.str();
  }
  if (above(t_a, a_hi, t_f)) {
    const double margin_hi = (1.0 - o.t_a_margin) * (t_f - t_u) / 2.0;
    os << "t_a = " << t_a << " s is above ";
    if (a_hi < margin_hi) {
      os << "(t_f - t_u - 4 t_b_min)/2 = " << a_hi << " s (t_b_min = " << o.t_b_min
         << " s: t_b = " << (t_f - t_u - 2.0 * t_a) / 4.0 << " s)";
    } else {
      os << "(1 - t_a_margin)(t_f - t_u)/2 = " << a_hi << " s (t_a_margin = " << o.t_a_margin << ")";
    }
    return os.str();
  }
  return "";
}

void validate(const PsoOptions& o) {
  // (sizes that would exhaust memory or the machine's threads are refused, not attempted)
  if (o.swarm_size < 1 || o.swarm_size > kMaxSwarmSize)
    bad_option("swarm_size", o.swarm_size, "1 ... " + std::to_string(kMaxSwarmSize) + " particles");
  if (o.iterations < 0) bad_option("iterations", o.iterations, ">= 0");
  if (o.iterations > kMaxPsoIterations)
    bad_option("iterations", o.iterations, "at most " + format_count(kMaxPsoIterations));
  const double evaluations = static_cast<double>(o.swarm_size) * (static_cast<double>(o.iterations) + 1.0);
  if (evaluations > kMaxPsoEvaluations) {
    bad_option("iterations", o.iterations,
               "swarm_size x (iterations + 1) <= " + format_count(kMaxPsoEvaluations) +
                   " evaluations (swarm_size = " + std::to_string(o.swarm_size) + ": iterations <= " +
                   std::to_string(static_cast<long long>(kMaxPsoEvaluations / o.swarm_size) - 1) + ")");
  }
  if (!finite(o.inertia)) bad_option("inertia", o.inertia, "a finite number");
  if (!(finite(o.c1) && o.c1 >= 0.0)) bad_option("c1", o.c1, "finite and >= 0");
  if (!(finite(o.c2) && o.c2 >= 0.0)) bad_option("c2", o.c2, "finite and >= 0");
  if (!(finite(o.pseudo_time) && o.pseudo_time > 0.0)) {
    bad_option("pseudo_time", o.pseudo_time, "finite and > 0");
  }
  if (!(finite(o.t_min) && o.t_min > 0.0)) bad_option("t_min", o.t_min, "finite and > 0 [s]");
  if (!(finite(o.t_max) && o.t_max > o.t_min)) bad_option("t_max", o.t_max, "finite and > t_min [s]");
  if (!(o.alpha1 > 0.0 && o.alpha1 < 1.0)) bad_option("alpha1", o.alpha1, "0 < alpha1 < alpha2 < 1");
  if (!(o.alpha2 > o.alpha1 && o.alpha2 < 1.0))
    bad_option("alpha2", o.alpha2, "alpha1 = " + format_number(o.alpha1) + " < alpha2 < 1");
  if (!(finite(o.t_b_min) && o.t_b_min >= 0.0)) bad_option("t_b_min", o.t_b_min, "finite and >= 0 [s]");
  if (o.t_b_min > 0.0 && !(4.0 * o.t_b_min / (1.0 - o.alpha1) < o.t_max)) {
    bad_option("t_b_min", o.t_b_min, "4 t_b_min / (1 - alpha1) < t_max (room for the transitions) [s]");
  }
  if (o.verify_factor < 1 || o.verify_factor > kMaxVerifyFactor) {
    bad_option("verify_factor", o.verify_factor, "an integer 1 ... " + std::to_string(kMaxVerifyFactor));
  }
  if (!(o.limit_margin >= 0.0 && o.limit_margin < 1.0)) {
    bad_option("limit_margin", o.limit_margin, "0 <= limit_margin < 1");
  }
  if (!(o.t_a_margin >= 0.0 && o.t_a_margin < 1.0)) {
    bad_option("t_a_margin", o.t_a_margin, "0 <= t_a_margin < 1");
  }
  if (!(finite(o.sigma) && o.sigma >= 0.0)) bad_option("sigma", o.sigma, "finite and >= 0");
  if (o.threads < 0 || o.threads > 1024)
    bad_option("threads", o.threads, "0 (hardware concurrency) ... 1024");
  if (!mode_free(o.cruise_speed) && !(finite(o.cruise_speed) && o.cruise_speed > 0.0)) {
    bad_option("cruise_speed", o.cruise_speed, "0 or NaN (free) or a finite speed > 0 [m/s]");
  }
  if (!mode_free(o.total_time)) {
    if (!mode_free(o.cruise_speed)) {
      const std::string got =
          format_number(o.total_time) + " with cruise_speed = " + format_number(o.cruise_speed);
      bad_option("total_time", got, "at most one of cruise_speed and total_time (0 = free)");
    }
    const double lo = box_t_f_lo(o);
    if (!(finite(o.total_time) && o.total_time >= lo && o.total_time <= o.t_max)) {
      bad_option("total_time", o.total_time,
                 "0 or NaN (free) or a time in the box, " + format_number(lo) +
                     " <= total_time <= t_max = " + format_number(o.t_max) + " [s]");
    }
  }
  switch (o.bounds) {
    case BoundHandling::clamp:
    case BoundHandling::reflect:
    case BoundHandling::fraction:
      break;
    default:
      bad_option("bounds", static_cast<int>(o.bounds), "clamp, reflect or fraction");
  }
  switch (o.constraints) {
    case ConstraintHandling::paper:
    case ConstraintHandling::feasibility_first:
      break;
    default:
      bad_option("constraints", static_cast<int>(o.constraints), "paper or feasibility_first");
  }
}

std::array<double, 2> cruise_speed_range(const PsoOptions& options, double path_length) {
  PsoOptions o = options;
  o.cruise_speed = 0.0;
  o.total_time = 0.0;
  validate(o);
  if (!(finite(path_length) && path_length > 0.0)) {
    throw InputError(
        "cruise_speed_range.path_length", "expected a length > 0 [m], got " + format_number(path_length),
        "cruise_speed_range: path_length = " + format_number(path_length) + ": expected a length > 0 [m]");
  }
  // t_f + t_u = S is feasible iff cruise_t_f_range(S) is not empty; the conditions are linear in S:
  // S >= t_f_lo (1 + alpha1), S <= t_max (1 + alpha2), and with t_b_min > 0
  // S >= 4 t_b_min (1 + alpha1) / (1 - alpha1), S <= 2 t_max - 4 t_b_min.
  double S_lo = box_t_f_lo(o) * (1.0 + o.alpha1);
  double S_hi = o.t_max * (1.0 + o.alpha2);
  if (o.t_b_min > 0.0) {
    S_lo = std::max(S_lo, 4.0 * o.t_b_min * (1.0 + o.alpha1) / (1.0 - o.alpha1));
    S_hi = std::min(S_hi, 2.0 * o.t_max - 4.0 * o.t_b_min);
  }
  return {2.0 * path_length / S_hi, 2.0 * path_length / S_lo};
}

int pso_worker_count(const PsoOptions& o) {
  validate(o);
  int t = o.threads;
  if (t == 0) t = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::min(t, o.swarm_size);
}

namespace {

// The checks of the objective that pso_minimize adds to validate(o).
void check_objective(const Objective& objective, const PsoOptions& o) {
  if (!objective.evaluate)
    throw InputError("Objective.evaluate", "expected a callable, got an empty function",
                     "Objective.evaluate is empty: expected a callable");
  if (objective.num_constraints < 0)
    bad_value("Objective.num_constraints", "Objective.num_constraints",
              std::to_string(objective.num_constraints), ">= 0");
  if (mode_free(o.cruise_speed)) return;
  if (!(finite(objective.path_length) && objective.path_length > 0.0)) {
    bad_value("Objective.path_length", "Objective.path_length", format_number(objective.path_length),
              "the path length s_e > 0 [m] (needed by PsoOptions.cruise_speed)");
  }
  const std::array<double, 2> r = cruise_t_f_range(o, 2.0 * objective.path_length / o.cruise_speed);
  if (!(r[0] <= r[1])) {
    const std::array<double, 2> v = cruise_speed_range(o, objective.path_length);
    bad_option("cruise_speed", o.cruise_speed,
               "a speed the box allows on this path (s_e = " + format_number(objective.path_length) +
                   " m): " + format_number(v[0]) + " <= cruise_speed <= " + format_number(v[1]) +
                   " [m/s] (sd_max = 2 s_e / (t_f + t_u) with t_f <= t_max = " + format_number(o.t_max) +
                   " s, alpha1 t_f <= t_u <= alpha2 t_f)");
  }
}

// Fitness F = J + penalty and the comparison of two particles, for either constraint handling.
struct Scoring {
  bool paper;
  double sigma;
  VectorX W;  // paper weights over the current swarm

  Scoring(const PsoOptions& o, int num_constraints)
      : paper(o.constraints == ConstraintHandling::paper),
        sigma(o.sigma),
        W(VectorX::Zero(num_constraints)) {}

  // Paper weights over the current swarm, summed serially in (particle, constraint) order.
  void update_weights(const std::vector<ObjectiveValue>& value) {
    if (!paper) return;
    const Eigen::Index K = W.size();
    W.setZero();
    for (const ObjectiveValue& val : value) {
      for (Eigen::Index k = 0; k < K; ++k) W[k] += val.p[k];
    }
    double total = 0.0;
    for (Eigen::Index k = 0; k < K; ++k) total += W[k];
    if (total > 0.0) {
      for (Eigen::Index k = 0; k < K; ++k) W[k] /= total;
    }
  }
  double penalty(const ObjectiveValue& val) const {
    return paper ? weighted_penalty(W, val.p, sigma) : single_penalty(val.p, sigma);
  }
  double fitness(const ObjectiveValue& val) const { return val.J + penalty(val); }
  bool better(const ObjectiveValue& a, double Fa, const ObjectiveValue& b, double Fb) const {
    return paper ? Fa < Fb : deb_better(a, b);
  }
};

// The swarm: search state y (= x, or u in fraction mode) and velocity v per particle, the x that
// gets evaluated, current and personal-best values, and the index g of the global best.
struct Swarm {
  std::vector<std::mt19937_64> rng;
  std::vector<Eigen::Vector3d> y, v, x, best_y, best_x;
  std::vector<ObjectiveValue> value, best;
  std::vector<double> value_F, best_F;
  int g = 0;

  Swarm(const PsoOptions& o, const Box& box)
      : rng(o.swarm_size),
        y(o.swarm_size),
        v(o.swarm_size),
        x(o.swarm_size),
        best_y(o.swarm_size),
        best_x(o.swarm_size),
        value(o.swarm_size),
        best(o.swarm_size),
        value_F(o.swarm_size),
        best_F(o.swarm_size) {
    const bool in_fraction = o.bounds == BoundHandling::fraction;
    for (int i = 0; i < o.swarm_size; ++i) {
      rng[i].seed(particle_seed(o.seed, i));
      Eigen::Vector3d u;
      for (int d = 0; d < 3; ++d) u[d] = open_unit(rng[i]);
      x[i] = box.from_fraction(u);
      y[i] = in_fraction ? u : x[i];
      v[i].setZero();
    }
  }
  int size() const { return static_cast<int>(x.size()); }

  // Iteration 0: the initial swarm is everybody's personal best.
  void adopt_initial(const Scoring& score) {
    for (int i = 0; i < size(); ++i) {
      best[i] = value[i];
      best_y[i] = y[i];
      best_x[i] = x[i];
      best_F[i] = score.fitness(value[i]);
    }
  }

  // Re-scores the personal bests with this iteration's W (so that every comparison uses one W),
  // then keeps each particle's better of personal best and current value.
  void update_personal_bests(const Scoring& score) {
    for (int i = 0; i < size(); ++i) {
      value_F[i] = score.fitness(value[i]);
      if (score.paper) best_F[i] = score.fitness(best[i]);
    }
    for (int i = 0; i < size(); ++i) {
      if (score.better(value[i], value_F[i], best[i], best_F[i])) {
        best[i] = value[i];  // same-size copy: no allocation
        best_F[i] = value_F[i];
        best_y[i] = y[i];
        best_x[i] = x[i];
      }
    }
  }

  void update_global_best(const Scoring& score) {
    g = 0;
    for (int i = 1; i < size(); ++i) {
      if (score.better(best[i], best_F[i], best[g], best_F[g])) g = i;
    }
  }

  // One velocity and position update of particle i towards its best and gbest, then the bound
  // handling of o.bounds.
  void move(int i, const Eigen::Vector3d& gbest, const PsoOptions& o, const Box& box) {
    double r1[3], r2[3];
    for (double& r : r1) r = open_unit(rng[i]);
    for (double& r : r2) r = open_unit(rng[i]);
    for (int d = 0; d < 3; ++d) {
      v[i][d] =
          o.inertia * v[i][d] + o.c1 * r1[d] * (best_y[i][d] - y[i][d]) + o.c2 * r2[d] * (gbest[d] - y[i][d]);
      y[i][d] += v[i][d] * o.pseudo_time;
    }
    std::array<bool, 3> clipped{};
    switch (o.bounds) {
      case BoundHandling::clamp:
        box.clamp(y[i], clipped);
        for (int d = 0; d < 3; ++d) {
          if (clipped[d]) v[i][d] = 0.0;
        }
        x[i] = y[i];
        break;
      case BoundHandling::reflect:
        box.reflect(y[i], v[i]);
        x[i] = y[i];
        break;
      case BoundHandling::fraction:
        for (int d = 0; d < 3; ++d) {
          const double c = std::clamp(y[i][d], 0.0, 1.0);
          if (c != y[i][d]) v[i][d] = 0.0;
          y[i][d] = c;
        }
        x[i] = box.from_fraction(y[i]);
        if (box.derived_t_u()) y[i][1] = v[i][1] = 0.0;  // u1 is not a search coordinate
        break;
    }
  }
};

PsoResult start_result(const PsoOptions& o, int workers) {
  PsoResult result;
  result.threads = workers;
  result.seed = o.seed;
  result.history.reserve(static_cast<std::size_t>(o.iterations) + 1);
  result.history_violation.reserve(static_cast<std::size_t>(o.iterations) + 1);
  result.history_x.resize(o.iterations + 1, 3);
  return result;
}

void finish_result(PsoResult& result, const Swarm& swarm, const Scoring& score, int done, int N) {
  const int g = swarm.g;
  if (done < N) result.history_x.conservativeResize(done + 1, 3);
  result.x = swarm.best_x[g];
  result.J = swarm.best[g].J;
  result.penalty = score.penalty(swarm.best[g]);
  result.fitness = result.J + result.penalty;
  result.violation = swarm.best[g].violation;
  result.feasible = is_feasible(swarm.best[g]);
}

}  // namespace

PsoResult pso_minimize(const Objective& objective, const PsoOptions& o, const PsoProgress& progress) {
  const int workers = pso_worker_count(o);  // validates o
  check_objective(objective, o);
  const int m = o.swarm_size;
  const int N = o.iterations;
  const Box box(o, objective.path_length);
  Swarm swarm(o, box);
  Scoring score(o, objective.num_constraints);
  PsoResult result = start_result(o, workers);

  detail::ThreadPool pool(workers);
  auto body = [&](int i, int worker) { objective.evaluate(swarm.x[i], worker, swarm.value[i]); };
  auto evaluate_swarm = [&] {
    pool.run(m, body);
    for (int i = 0; i < m; ++i) check_value(swarm.value[i], objective.num_constraints, i, swarm.x[i]);
    result.evaluations += m;
    score.update_weights(swarm.value);
  };
  auto record = [&](int j) {
    result.history.push_back(swarm.best_F[swarm.g]);
    result.history_violation.push_back(swarm.best[swarm.g].violation);
    result.history_x.row(j) = swarm.best_x[swarm.g].transpose();
    return !progress || progress(j, N, swarm.best_F[swarm.g]);
  };

  evaluate_swarm();
  swarm.adopt_initial(score);
  swarm.update_global_best(score);
  bool keep_going = record(0);
  int done = 0;
  for (int j = 1; j <= N && keep_going; ++j) {
    const Eigen::Vector3d gbest = swarm.best_y[swarm.g];  // X_g^{j-1}: the same for the whole swarm
    for (int i = 0; i < m; ++i) swarm.move(i, gbest, o, box);
    evaluate_swarm();
    swarm.update_personal_bests(score);
    swarm.update_global_best(score);
    done = j;
    keep_going = record(j);
  }
  finish_result(result, swarm, score, done, N);
  return result;
}

}  // namespace tetraj
