/// @file pso.cpp
/// The generic parallel PSO (pso_minimize) and the checks of its options; the box is box.cpp.
#include "tetraj/pso.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <random>
#include <thread>

#include "box.hpp"
#include "check.hpp"
#include "thread_pool.hpp"

namespace tetraj {

namespace {

using detail::expected;
using detail::num;
using detail::require;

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

std::string format_x(const Eigen::Vector3d& x) { return format_vector(x); }

// Checked serially on the calling thread, in particle order, so the reported particle is the same
// for any thread count. The checks run 5050 times in the paper's swarm, serially between its parallel
// steps: the passing path builds no string (each field name and message only on failure; building
// them every time was ~8.6 k instructions a particle, a quarter of an evaluation).
[[noreturn]] __attribute__((noinline)) void bad_value(const ObjectiveValue& val, int num_constraints,
                                                      int particle, const Eigen::Vector3d& x) {
  auto where = [&] { return " (particle " + std::to_string(particle) + ", x = " + format_x(x) + ")"; };
  require(val.p.size() == num_constraints, "ObjectiveValue.p", [&] {
    return expected("size num_constraints = " + std::to_string(num_constraints),
                    std::to_string(val.p.size())) +
           where();
  });
  if (std::isnan(val.J)) throw Error("objective returned J = NaN" + where());
  if (std::isnan(val.violation)) throw Error("objective returned violation = NaN" + where());
  require(val.violation >= 0.0, "ObjectiveValue.violation",
          [&] { return expected(">= 0", num(val.violation)) + where(); });
  for (int k = 0; k < num_constraints; ++k) {
    const double p = val.p[k];
    if (!finite(p)) throw Error("objective returned p[" + std::to_string(k) + "] = " + num(p) + where());
    require(p >= 0.0, "ObjectiveValue.p[" + std::to_string(k) + "]",
            [&] { return expected("max(0, h_k) >= 0", num(p)) + where(); });
  }
  throw Error("objective returned an invalid value" + where());  // (not reached: one check above failed)
}

void check_value(const ObjectiveValue& val, int num_constraints, int particle, const Eigen::Vector3d& x) {
  bool ok = val.p.size() == num_constraints && !std::isnan(val.J) && val.violation >= 0.0;
  for (int k = 0; ok && k < num_constraints; ++k) ok = finite(val.p[k]) && val.p[k] >= 0.0;
  if (!ok) bad_value(val, num_constraints, particle, x);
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

namespace {

std::string field(const char* name) { return std::string("PsoOptions.") + name; }

template <class T>
void check_option(bool ok, const char* name, T value, const std::string& what) {
  require(ok, field(name), [&] {
    if constexpr (std::is_floating_point_v<T>)
      return expected(what, num(value));
    else
      return expected(what, std::to_string(value));
  });
}

// (sizes that would exhaust memory or the machine's threads are refused, not attempted)
void validate_sizes(const PsoOptions& o) {
  check_option(o.swarm_size >= 1 && o.swarm_size <= kMaxSwarmSize, "swarm_size", o.swarm_size,
               "1 ... " + std::to_string(kMaxSwarmSize) + " particles");
  check_option(o.iterations >= 0, "iterations", o.iterations, ">= 0");
  check_option(o.iterations <= kMaxPsoIterations, "iterations", o.iterations,
               "at most " + format_count(kMaxPsoIterations));
  const double evaluations = static_cast<double>(o.swarm_size) * (static_cast<double>(o.iterations) + 1.0);
  if (evaluations > kMaxPsoEvaluations) {
    check_option(false, "iterations", o.iterations,
                 "swarm_size x (iterations + 1) <= " + format_count(kMaxPsoEvaluations) +
                     " evaluations (swarm_size = " + std::to_string(o.swarm_size) + ": iterations <= " +
                     std::to_string(static_cast<long long>(kMaxPsoEvaluations / o.swarm_size) - 1) + ")");
  }
  check_option(o.threads >= 0 && o.threads <= 1024, "threads", o.threads,
               "0 (hardware concurrency) ... 1024");
}

}  // namespace

void validate(const PsoOptions& o) {
  validate_sizes(o);
  check_option(finite(o.inertia), "inertia", o.inertia, "a finite number");
  check_option(finite(o.c1) && o.c1 >= 0.0, "c1", o.c1, "finite and >= 0");
  check_option(finite(o.c2) && o.c2 >= 0.0, "c2", o.c2, "finite and >= 0");
  check_option(finite(o.pseudo_time) && o.pseudo_time > 0.0, "pseudo_time", o.pseudo_time, "finite and > 0");
  if (o.sigma) check_option(finite(*o.sigma) && *o.sigma >= 0.0, "sigma", *o.sigma, "finite and >= 0");
  check_option(is_named(o.bounds), "bounds", static_cast<int>(o.bounds),
               "one of " + enum_names<BoundHandling>());
  check_option(is_named(o.constraints), "constraints", static_cast<int>(o.constraints),
               "one of " + enum_names<ConstraintHandling>());
}

int pso_worker_count(const PsoOptions& o) {
  validate(o);
  int t = o.threads;
  if (t == 0) t = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::min(t, o.swarm_size);
}

namespace {

// The checks of the objective that pso_minimize adds to validate(o).
void check_objective(const Objective& objective, const TimingBox& box) {
  require(static_cast<bool>(objective.evaluate), "Objective.evaluate",
          expected("a callable", "an empty function"));
  require(objective.num_constraints >= 0, "Objective.num_constraints",
          [&] { return expected(">= 0", std::to_string(objective.num_constraints)); });
  detail::check_modes(box, objective.path_length);
}

// Fitness F = J + penalty and the comparison of two particles, for either constraint handling.
struct Scoring {
  bool paper;
  double sigma;
  VectorX W;  // paper weights over the current swarm

  Scoring(const PsoOptions& o, int num_constraints)
      : paper(o.constraints == ConstraintHandling::paper),
        sigma(o.sigma.value_or(1.0)),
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

  Swarm(const PsoOptions& o, const detail::Box& box)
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
  void move(int i, const Eigen::Vector3d& gbest, const PsoOptions& o, const detail::Box& box) {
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

PsoResult pso_minimize(const Objective& objective, const PsoOptions& o, const TimingBox& box_options,
                       const PsoProgress& progress) {
  const int workers = pso_worker_count(o);  // validates o
  validate(box_options);
  check_objective(objective, box_options);
  const int m = o.swarm_size;
  const int N = o.iterations;
  const detail::Box box(box_options, objective.path_length);
  Swarm swarm(o, box);
  Scoring score(o, objective.num_constraints);
  PsoResult result = start_result(o, workers);

  detail::ThreadPool pool(workers);
  // Iterations 1 ... N move each particle on the worker that evaluates it: a move reads only its own
  // particle's state and the iteration's gbest, so the swarm is the same whichever worker runs it.
  Eigen::Vector3d gbest = Eigen::Vector3d::Zero();
  bool moving = false;  // the initial swarm is evaluated where it was drawn
  auto body = [&](int i, int worker) {
    if (moving) swarm.move(i, gbest, o, box);
    objective.evaluate(swarm.x[i], worker, swarm.value[i]);
  };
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
    gbest = swarm.best_y[swarm.g];  // X_g^{j-1}: the same for the whole swarm
    moving = true;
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
