// Tests of the generic PSO (pso_minimize) on objectives with known optima; no robot code needed.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../../cpp/src/thread_pool.hpp"
#include "../../examples/paper_problem.hpp"
#include "tetraj/plan.hpp"

namespace {

using Eigen::Vector3d;
using tetraj::BoundHandling;
using tetraj::ConstraintHandling;
using tetraj::Objective;
using tetraj::ObjectiveValue;
using tetraj::PsoResult;
using Options = tetraj::PlanOptions;  // the swarm's and the box's options together

const BoundHandling kBounds[] = {BoundHandling::clamp, BoundHandling::reflect, BoundHandling::fraction};
const ConstraintHandling kConstraints[] = {ConstraintHandling::paper, ConstraintHandling::feasibility_first};

std::string label(BoundHandling b, ConstraintHandling c) {
  return std::string(tetraj::to_string(b)) + "/" + tetraj::to_string(c);
}

// Upper bound of t_a, written like the header's box definition.
double t_a_hi(const Options& o, double t_f, double t_u) {
  return (1.0 - o.box.t_a_margin) * (t_f - t_u) / 2.0;
}

// The closed box of pso.hpp, checked exactly (no tolerance), plus t_b > 0.
bool in_box(const Options& o, const Vector3d& x) {
  const double t_f = x[0], t_u = x[1], t_a = x[2];
  return t_f >= o.box.t_min && t_f <= o.box.t_max && t_u >= o.box.alpha1 * t_f && t_u <= o.box.alpha2 * t_f &&
         t_a >= 0.0 && t_a <= t_a_hi(o, t_f, t_u) && (t_f - t_u - 2.0 * t_a) > 0.0;
}

// Box-fraction coordinates of x (the inverse of the header's x(u)).
Vector3d fraction_of(const Options& o, const Vector3d& x) {
  return {(x[0] - o.box.t_min) / (o.box.t_max - o.box.t_min),
          (x[1] / x[0] - o.box.alpha1) / (o.box.alpha2 - o.box.alpha1), x[2] / t_a_hi(o, x[0], x[1])};
}

// The generic swarm on the swarm's and the box's halves of `o`.
PsoResult run(const Objective& objective, const Options& o, const tetraj::PsoProgress& progress = {}) {
  return tetraj::pso_minimize(objective, o.swarm, o.box, progress);
}

Objective unconstrained(std::function<double(const Vector3d&)> J) {
  Objective obj;
  obj.num_constraints = 0;
  obj.evaluate = [J](const Vector3d& x, int, ObjectiveValue& out) {
    out.J = J(x);
    out.p.resize(0);
    out.violation = 0.0;
  };
  return obj;
}

Options base_options(BoundHandling b, ConstraintHandling c, int threads = 2) {
  Options o;
  o.swarm.bounds = b;
  o.swarm.constraints = c;
  o.swarm.threads = threads;
  return o;
}

// ---- (1) a smooth convex objective with a known interior optimum ----
TEST(Pso, FindsInteriorOptimumOfConvexObjective) {
  for (BoundHandling b : kBounds) {
    for (ConstraintHandling c : kConstraints) {
      Options o = base_options(b, c);
      o.swarm.iterations = 200;
      // Convex in (t_f, t_u/t_f, t_a/t_a_hi); minimum at t_f = 7, t_u = 3.5, t_a = 0.3 t_a_hi.
      Objective obj = unconstrained([o](const Vector3d& x) {
        const double a = x[0] - 7.0, r = x[1] / x[0] - 0.5, q = x[2] / t_a_hi(o, x[0], x[1]) - 0.3;
        return a * a + r * r + q * q;
      });
      const PsoResult r = run(obj, o);
      SCOPED_TRACE(label(b, c));
      EXPECT_NEAR(r.x[0], 7.0, 1e-6);
      EXPECT_NEAR(r.x[1], 3.5, 1e-5);
      EXPECT_NEAR(r.x[2], 0.3 * t_a_hi(o, 7.0, 3.5), 1e-5);
      EXPECT_LT(r.fitness, 1e-11);
      EXPECT_TRUE(r.feasible);
      EXPECT_EQ(r.penalty, 0.0);
      EXPECT_EQ(r.history.size(), 201u);
      EXPECT_EQ(r.history_x.rows(), 201);
      EXPECT_EQ(r.evaluations, 50 * 201);
      EXPECT_EQ(r.history.back(), r.fitness);
      // Without constraints both modes keep the best ever seen: the history cannot go up.
      for (std::size_t j = 1; j < r.history.size(); ++j) EXPECT_LE(r.history[j], r.history[j - 1]);
    }
  }
}

// ---- (2) a constrained optimum on a known boundary ----
// minimise t_f + (alpha2 - t_u/t_f) + (t_a/t_a_hi - 0.5)^2 subject to h = c/t_f - 1 <= 0:
// optimum t_f = c (the constraint is active), t_u = alpha2 t_f (a box bound), t_a = 0.5 t_a_hi.
Objective boundary_objective(const Options& o, double c) {
  Objective obj;
  obj.num_constraints = 1;
  obj.evaluate = [o, c](const Vector3d& x, int, ObjectiveValue& out) {
    const double q = x[2] / t_a_hi(o, x[0], x[1]) - 0.5;
    out.J = x[0] + (o.box.alpha2 - x[1] / x[0]) + q * q;
    out.p.resize(1);
    out.p[0] = std::max(0.0, c / x[0] - 1.0);
    out.violation = out.p[0] / 1.0;  // the limit of h is 1
  };
  return obj;
}

TEST(Pso, FeasibilityFirstFindsActiveConstraintBoundary) {
  const double c = 5.0;
  for (BoundHandling b : kBounds) {
    Options o = base_options(b, ConstraintHandling::feasibility_first);
    o.swarm.iterations = 200;
    const PsoResult r = run(boundary_objective(o, c), o);
    SCOPED_TRACE(tetraj::to_string(b));
    EXPECT_TRUE(r.feasible);
    EXPECT_EQ(r.violation, 0.0);
    EXPECT_GE(r.x[0], c);  // Deb's rules never prefer an infeasible point once a feasible one exists
    EXPECT_NEAR(r.x[0], c, 1e-6);
    EXPECT_NEAR(r.x[1] / r.x[0], o.box.alpha2, 1e-6);
    EXPECT_NEAR(r.x[2] / t_a_hi(o, r.x[0], r.x[1]), 0.5, 1e-3);
  }
}

TEST(Pso, PaperPenaltyFindsActiveConstraintWhenSigmaIsExact) {
  // With one constraint W = 1 whenever a particle violates it, so F = t_f + sigma (c/t_f - 1) + ...
  // for t_f < c: F decreases up to t_f = c when sigma > c (an exact penalty).
  const double c = 5.0;
  for (BoundHandling b : kBounds) {
    Options o = base_options(b, ConstraintHandling::paper);
    o.swarm.iterations = 200;
    o.swarm.sigma = 20.0;
    const PsoResult r = run(boundary_objective(o, c), o);
    SCOPED_TRACE(tetraj::to_string(b));
    EXPECT_NEAR(r.x[0], c, 1e-4);
    EXPECT_NEAR(r.x[1] / r.x[0], o.box.alpha2, 1e-6);
    EXPECT_LT(r.violation, 1e-4);
    EXPECT_NEAR(r.fitness,
                c + r.penalty + std::pow(r.x[2] / t_a_hi(o, r.x[0], r.x[1]) - 0.5, 2) +
                    (o.box.alpha2 - r.x[1] / r.x[0]) + (r.x[0] - c),
                1e-12);
  }
}

TEST(Pso, PaperPenaltyWithSmallSigmaSettlesInsideTheViolatedRegion) {
  // The same problem with the Table III sigma = 1 < c: the minimum of t_f + (c/t_f - 1) is at
  // t_f = sqrt(sigma c), infeasible. This pins down the eq. (11) weighting (W = 1, P = sigma p).
  const double c = 5.0;
  Options o = base_options(BoundHandling::clamp, ConstraintHandling::paper);
  o.swarm.iterations = 200;
  ASSERT_FALSE(o.swarm.sigma);  // unset: pso_minimize takes 1
  const PsoResult r = run(boundary_objective(o, c), o);
  EXPECT_NEAR(r.x[0], std::sqrt(c), 1e-4);
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR(r.penalty, c / r.x[0] - 1.0, 1e-12);
}

// ---- (3) determinism across thread counts ----
struct Recorder {
  std::atomic<bool> worker_seen[8];
  Recorder() {
    for (auto& w : worker_seen) w = false;
  }
};

Objective rugged_objective(Recorder* rec) {
  Objective obj;
  obj.num_constraints = 2;
  obj.evaluate = [rec](const Vector3d& x, int worker, ObjectiveValue& out) {
    if (rec) rec->worker_seen[worker] = true;
    out.J = std::sin(3.0 * x[0]) + x[1] * x[1] / x[0] + std::cos(17.0 * x[2]) + 0.05 * x[0];
    out.p.resize(2);
    out.p[0] = std::max(0.0, 2.0 - x[0]);
    out.p[1] = std::max(0.0, x[2] - 0.3);
    out.violation = out.p[0] / 2.0 + out.p[1] / 0.3;
  };
  return obj;
}

TEST(Pso, SameSeedIsBitIdenticalForAnyThreadCount) {
  for (BoundHandling b : kBounds) {
    for (ConstraintHandling c : kConstraints) {
      SCOPED_TRACE(label(b, c));
      Options o = base_options(b, c, 1);
      o.swarm.swarm_size = 37;  // not a multiple of the thread counts
      o.swarm.iterations = 40;
      o.swarm.seed = 12345;
      Recorder rec1;
      const PsoResult r1 = run(rugged_objective(&rec1), o);
      EXPECT_EQ(r1.threads, 1);
      for (int threads : {2, 4}) {
        o.swarm.threads = threads;
        Recorder rec;
        const PsoResult r = run(rugged_objective(&rec), o);
        EXPECT_EQ(r.threads, threads);
        // Dynamic schedule: which worker takes which particle varies from run to run (a worker may
        // even stay idle on a busy machine); only the worker indices are bounded.
        for (int w = threads; w < 8; ++w) EXPECT_FALSE(rec.worker_seen[w]) << "worker index " << w;
        // Exact comparisons on purpose: the result must not depend on the schedule at all.
        EXPECT_EQ(r.x, r1.x);
        EXPECT_EQ(r.J, r1.J);
        EXPECT_EQ(r.fitness, r1.fitness);
        EXPECT_EQ(r.penalty, r1.penalty);
        EXPECT_EQ(r.violation, r1.violation);
        EXPECT_EQ(r.history, r1.history);
        EXPECT_EQ(r.history_violation, r1.history_violation);
        EXPECT_TRUE(r.history_x == r1.history_x);
        EXPECT_EQ(r.evaluations, r1.evaluations);
      }
      o.swarm.seed = 12346;
      const PsoResult other = run(rugged_objective(nullptr), o);
      EXPECT_NE(other.history[0], r1.history[0]);
      EXPECT_FALSE(other.history_x == r1.history_x);
    }
  }
}

TEST(Pso, ThreadsZeroAndMoreThreadsThanParticles) {
  Options o = base_options(BoundHandling::clamp, ConstraintHandling::feasibility_first, 0);
  o.swarm.iterations = 5;
  const PsoResult r0 = run(rugged_objective(nullptr), o);
  EXPECT_GE(r0.threads, 1);
  EXPECT_EQ(r0.threads, tetraj::pso_worker_count(o.swarm));
  o.swarm.swarm_size = 3;
  o.swarm.threads = 8;
  EXPECT_EQ(tetraj::pso_worker_count(o.swarm), 3);
  Recorder rec;
  const PsoResult r = run(rugged_objective(&rec), o);
  EXPECT_EQ(r.threads, 3);
  EXPECT_FALSE(rec.worker_seen[3]);
  o.swarm.threads = 1;
  EXPECT_EQ(run(rugged_objective(nullptr), o).history, r.history);
}

// ---- (4) every bound mode keeps every evaluated x inside the closed box ----
TEST(Pso, EveryBoundModeKeepsEvaluatedPointsInTheClosedBox) {
  for (BoundHandling b : kBounds) {
    for (bool aggressive : {true, false}) {
      for (double direction : {+1.0, -1.0}) {
        SCOPED_TRACE(std::string(tetraj::to_string(b)) + (direction > 0 ? " min" : " max") +
                     (aggressive ? " aggressive" : " Table III"));
        Options o = base_options(b, ConstraintHandling::feasibility_first, 2);
        if (aggressive) {
          // Divergent coefficients: particles keep overshooting the bounds by large amounts.
          o.swarm.iterations = 60;
          o.swarm.inertia = 0.95;
          o.swarm.c1 = 2.0;
          o.swarm.c2 = 2.5;
          o.swarm.pseudo_time = 1.0;
        }
        const int workers = tetraj::pso_worker_count(o.swarm);
        std::vector<std::vector<Vector3d>> seen(workers);  // one list per worker: no locking needed
        Objective obj;
        obj.evaluate = [&](const Vector3d& x, int worker, ObjectiveValue& out) {
          seen.at(worker).push_back(x);
          // Linear in box fractions: the optimum is a corner (all-lower or all-upper bounds).
          out.J = direction * (x[0] + 10.0 * x[1] / x[0] + 10.0 * x[2] / t_a_hi(o, x[0], x[1]));
          out.p.resize(0);
          out.violation = 0.0;
        };
        const PsoResult r = run(obj, o);
        std::size_t count = 0;
        int outside = 0;
        for (const auto& list : seen) {
          count += list.size();
          for (const Vector3d& x : list) outside += in_box(o, x) ? 0 : 1;
        }
        EXPECT_EQ(count, static_cast<std::size_t>(r.evaluations));
        EXPECT_EQ(outside, 0);
        if (!aggressive) {
          // With the paper's coefficients the search also reaches the corner.
          const Vector3d u = fraction_of(o, r.x);
          const double target = direction > 0 ? 0.0 : 1.0;
          for (int d = 0; d < 3; ++d) EXPECT_NEAR(u[d], target, 1e-4) << "coordinate " << d;
        }
      }
    }
  }
}

// With t_b_min > 0 every evaluated x keeps t_b = (t_f - t_u - 2 t_a)/4 >= t_b_min (to round-off),
// and a cost that rewards short transitions drives t_b onto that bound.
TEST(Pso, MinimumTransitionTimeIsKeptByEveryBoundMode) {
  for (BoundHandling b : kBounds) {
    SCOPED_TRACE(tetraj::to_string(b));
    Options o = base_options(b, ConstraintHandling::feasibility_first, 2);
    o.box.t_b_min = 0.4;
    o.swarm.inertia = 0.95;  // overshooting particles exercise the bound handling
    o.swarm.c2 = 2.5;
    const int workers = tetraj::pso_worker_count(o.swarm);
    std::vector<double> lowest(static_cast<std::size_t>(workers), 1e300);
    std::vector<double> lowest_t_f(static_cast<std::size_t>(workers), 1e300);
    Objective obj;
    obj.evaluate = [&](const Vector3d& x, int worker, ObjectiveValue& out) {
      const double t_b = (x[0] - x[1] - 2.0 * x[2]) / 4.0;
      lowest[static_cast<std::size_t>(worker)] = std::min(lowest[static_cast<std::size_t>(worker)], t_b);
      lowest_t_f[static_cast<std::size_t>(worker)] =
          std::min(lowest_t_f[static_cast<std::size_t>(worker)], x[0]);
      out.J = t_b + 0.01 * std::abs(x[0] - 8.0);  // prefers the shortest transitions, t_f near 8 s
      out.p.resize(0);
      out.violation = 0.0;
    };
    const PsoResult r = run(obj, o);
    for (double t_b : lowest) EXPECT_GE(t_b, o.box.t_b_min - 1e-12);
    for (double t_f : lowest_t_f) EXPECT_GE(t_f, 4.0 * o.box.t_b_min / (1.0 - o.box.alpha1) - 1e-12);
    EXPECT_NEAR((r.x[0] - r.x[1] - 2.0 * r.x[2]) / 4.0, o.box.t_b_min, 1e-6);
  }
  Options bad = base_options(BoundHandling::clamp, ConstraintHandling::feasibility_first, 1);
  bad.box.t_b_min = bad.box.t_max;  // no room for four transitions
  EXPECT_THROW(tetraj::validate(bad.box), std::invalid_argument);
  EXPECT_THROW(run(Objective{}, bad), std::invalid_argument);
}

TEST(Pso, InitialSwarmIsUniformInBoxFractionsAndSharedByAllBoundModes) {
  std::vector<double> first_fitness;
  for (BoundHandling b : kBounds) {
    Options o = base_options(b, ConstraintHandling::feasibility_first, 2);
    o.swarm.swarm_size = 4000;
    o.swarm.iterations = 0;
    std::mutex mutex;
    std::vector<Vector3d> seen;
    Objective obj;
    obj.evaluate = [&](const Vector3d& x, int, ObjectiveValue& out) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        seen.push_back(x);
      }
      out.J = x[0] + x[1] + x[2];
      out.p.resize(0);
      out.violation = 0.0;
    };
    const PsoResult r = run(obj, o);
    SCOPED_TRACE(tetraj::to_string(b));
    ASSERT_EQ(seen.size(), 4000u);
    EXPECT_EQ(r.history.size(), 1u);
    first_fitness.push_back(r.history[0]);
    Vector3d mean = Vector3d::Zero(), lo = Vector3d::Constant(2.0), hi = Vector3d::Constant(-1.0);
    for (const Vector3d& x : seen) {
      EXPECT_TRUE(in_box(o, x));
      const Vector3d u = fraction_of(o, x);
      mean += u / 4000.0;
      lo = lo.cwiseMin(u);
      hi = hi.cwiseMax(u);
    }
    for (int d = 0; d < 3; ++d) {
      // The standard error of the mean of U(0,1) with 4000 samples is 0.0046.
      EXPECT_NEAR(mean[d], 0.5, 0.02) << d;
      EXPECT_LT(lo[d], 0.01) << d;
      EXPECT_GT(hi[d], 0.99) << d;
    }
  }
  EXPECT_EQ(first_fitness[0], first_fitness[1]);
  EXPECT_EQ(first_fitness[0], first_fitness[2]);
}

// ---- (5) an infeasible problem ----
TEST(Pso, InfeasibleProblemIsReportedWithItsViolation) {
  for (ConstraintHandling c : kConstraints) {
    SCOPED_TRACE(tetraj::to_string(c));
    Options o = base_options(BoundHandling::clamp, c);
    o.swarm.iterations = 50;
    o.swarm.sigma = 2.0;
    Objective obj;
    obj.num_constraints = 2;
    obj.evaluate = [](const Vector3d& x, int, ObjectiveValue& out) {
      out.J = -x[0];  // pulls towards t_max, while the violation pulls towards t_min
      out.p.resize(2);
      out.p[0] = 1.0 + x[0];  // can never be met
      out.p[1] = 3.0;         // a constant violation in other units
      out.violation = out.p[0] / 1.0 + out.p[1] / 3.0;
    };
    const PsoResult r = run(obj, o);
    EXPECT_FALSE(r.feasible);
    EXPECT_GT(r.violation, 0.0);
    EXPECT_GT(r.penalty, 0.0);
    EXPECT_EQ(r.fitness, r.J + r.penalty);
    EXPECT_EQ(r.history_violation.back(), r.violation);
    if (c == ConstraintHandling::feasibility_first) {
      // Infeasible particles compare by violation only, whose minimum is at t_min.
      EXPECT_NEAR(r.x[0], o.box.t_min, 1e-6);
      // Single-particle eq. (11): sigma sum p^2 / sum p.
      const double p0 = 1.0 + r.x[0];
      EXPECT_NEAR(r.penalty, 2.0 * (p0 * p0 + 9.0) / (p0 + 3.0), 1e-12);
    }
  }
}

TEST(Pso, PaperWeightsAreNormalisedOverTheSwarm) {
  // Constant violations p = (1, 3) everywhere: W = (1/4, 3/4), P = sigma (1/4 + 9/4) = 2.5 sigma.
  Options o = base_options(BoundHandling::clamp, ConstraintHandling::paper);
  o.swarm.iterations = 3;
  o.swarm.sigma = 2.0;
  Objective obj;
  obj.num_constraints = 2;
  obj.evaluate = [](const Vector3d& x, int, ObjectiveValue& out) {
    out.J = x[0];
    out.p.resize(2);
    out.p << 1.0, 3.0;
    out.violation = 2.0;
  };
  const PsoResult r = run(obj, o);
  EXPECT_NEAR(r.penalty, 5.0, 1e-12);
  EXPECT_NEAR(r.fitness, r.x[0] + 5.0, 1e-12);
}

TEST(Pso, PaperModeScoresTheGlobalBestWithTheCurrentSwarmWeights) {
  // threads = 1 evaluates particles in index order, so the recorded calls split into iterations.
  Options o = base_options(BoundHandling::clamp, ConstraintHandling::paper, 1);
  o.swarm.swarm_size = 20;
  o.swarm.iterations = 15;
  o.swarm.sigma = 3.0;
  struct Call {
    Vector3d x;
    double J;
    tetraj::VectorX p;
  };
  std::vector<Call> calls;
  auto f = [](const Vector3d& x, ObjectiveValue& out) {
    out.J = x[0] + 0.3 * x[1];
    out.p.resize(2);
    out.p[0] = std::max(0.0, 4.0 - x[0]);         // pulls t_f up
    out.p[1] = 10.0 * std::max(0.0, x[1] - 2.0);  // pulls t_u down
    out.violation = out.p[0] / 4.0 + out.p[1] / 20.0;
  };
  Objective obj;
  obj.num_constraints = 2;
  obj.evaluate = [&](const Vector3d& x, int, ObjectiveValue& out) {
    f(x, out);
    calls.push_back({x, out.J, out.p});
  };
  const PsoResult r = run(obj, o);
  ASSERT_EQ(calls.size(), static_cast<std::size_t>(o.swarm.swarm_size * (o.swarm.iterations + 1)));
  int weight_changes = 0;
  Eigen::Vector2d previous_W(-1.0, -1.0);
  for (int j = 0; j <= o.swarm.iterations; ++j) {
    // eq. (11) weights of iteration j, computed here from the recorded swarm.
    Eigen::Vector2d W = Eigen::Vector2d::Zero();
    for (int i = 0; i < o.swarm.swarm_size; ++i) W += calls[j * o.swarm.swarm_size + i].p;
    if (W.sum() > 0.0) W /= W.sum();
    if ((W - previous_W).norm() > 1e-9) ++weight_changes;
    previous_W = W;
    auto F = [&](const Vector3d& x) {
      ObjectiveValue v;
      f(x, v);
      return v.J + *o.swarm.sigma * (W[0] * v.p[0] + W[1] * v.p[1]);
    };
    SCOPED_TRACE(j);
    // The reported best fitness is the best's F under THIS iteration's W...
    EXPECT_NEAR(r.history[j], F(r.history_x.row(j).transpose()), 1e-12);
    // ...and no particle of this iteration is better under that W.
    for (int i = 0; i < o.swarm.swarm_size; ++i)
      EXPECT_LE(r.history[j], F(calls[j * o.swarm.swarm_size + i].x) + 1e-12);
  }
  EXPECT_GT(weight_changes, 3);  // otherwise the test would not exercise the re-scoring
  EXPECT_NEAR(r.penalty, r.history.back() - r.J, 1e-12);
}

TEST(Pso, FirstMoveIsTheSocialTermWithPerDimensionRandomFactors) {
  // Iteration 1 from zero velocity with pbest = x: u1 - u0 = p_t c2 r2 (g - u0), r2 per dimension.
  // In fraction mode u is linear in the stored state, so r2 can be read back from the positions.
  Options o = base_options(BoundHandling::fraction, ConstraintHandling::feasibility_first, 1);
  o.swarm.swarm_size = 30;
  o.swarm.iterations = 1;
  o.swarm.inertia = 5.0;  // would show up if the initial velocity were not zero
  std::vector<Vector3d> xs;
  Objective obj = unconstrained([](const Vector3d& x) { return std::abs(x[0] - 9.0) + x[1] + x[2]; });
  auto evaluate = obj.evaluate;
  obj.evaluate = [&](const Vector3d& x, int w, ObjectiveValue& out) {
    xs.push_back(x);
    evaluate(x, w, out);
  };
  run(obj, o);
  ASSERT_EQ(xs.size(), 60u);
  auto J = [](const Vector3d& x) { return std::abs(x[0] - 9.0) + x[1] + x[2]; };
  int g = 0;
  for (int i = 1; i < 30; ++i) {
    if (J(xs[i]) < J(xs[g])) g = i;
  }
  const Vector3d ug = fraction_of(o, xs[g]);
  int distinct = 0;
  for (int i = 0; i < 30; ++i) {
    if (i == g) continue;
    const Vector3d u0 = fraction_of(o, xs[i]), u1 = fraction_of(o, xs[30 + i]);
    Vector3d r2;
    for (int d = 0; d < 3; ++d) {
      r2[d] = (u1[d] - u0[d]) / (o.swarm.pseudo_time * o.swarm.c2 * (ug[d] - u0[d]));
      EXPECT_GT(r2[d], 0.0) << i << " " << d;
      EXPECT_LT(r2[d], 1.0) << i << " " << d;
    }
    if (std::abs(r2[0] - r2[1]) > 1e-6 && std::abs(r2[1] - r2[2]) > 1e-6) ++distinct;
  }
  EXPECT_GT(distinct, 25);  // one r2 per dimension, not one per particle
}

// ---- (6) bad options and a bad objective ----
// f throws a std::invalid_argument whose message mentions `needle`; when `field` is given, a
// tetraj::InputError whose field() is `field`; detail() is "expected ..., got ..." (what the Python layer
// prints after its key).
template <class F>
void expect_invalid(F&& f, const std::string& needle, const std::string& field = "") {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << needle;
  } catch (const tetraj::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    if (!field.empty()) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.detail().rfind("expected ", 0), 0u) << e.detail();
    }
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(field.empty()) << "not an InputError: " << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// The field path of an option: the struct that holds it, then its name.
std::string field_path(const std::string& name) {
  for (const char* box :
       {"t_min", "t_max", "alpha1", "alpha2", "t_a_margin", "t_b_min", "cruise_speed", "total_time"})
    if (name == box) return "TimingBox." + name;
  if (name == "limit_margin" || name == "verify_factor") return "PlanOptions." + name;
  return "PsoOptions." + name;
}

TEST(Pso, BadOptionsThrowNamingTheField) {
  int calls = 0;
  Objective obj;
  obj.evaluate = [&calls](const Vector3d&, int, ObjectiveValue& out) {
    ++calls;
    out.J = 0.0;
  };
  struct Case {
    const char* field;
    std::function<void(Options&)> set;
  };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"swarm_size", [](Options& o) { o.swarm.swarm_size = 0; }},
      {"iterations", [](Options& o) { o.swarm.iterations = -1; }},
      {"inertia", [nan](Options& o) { o.swarm.inertia = nan; }},
      {"c1", [inf](Options& o) { o.swarm.c1 = inf; }},
      {"c2", [nan](Options& o) { o.swarm.c2 = nan; }},
      {"c1", [](Options& o) { o.swarm.c1 = -1.0; }},
      {"c2", [](Options& o) { o.swarm.c2 = -0.5; }},
      {"pseudo_time", [](Options& o) { o.swarm.pseudo_time = 0.0; }},
      {"t_min", [](Options& o) { o.box.t_min = 0.0; }},
      {"t_max", [](Options& o) { o.box.t_max = o.box.t_min; }},
      {"t_max", [inf](Options& o) { o.box.t_max = inf; }},
      {"alpha1", [](Options& o) { o.box.alpha1 = 0.0; }},
      {"alpha2", [](Options& o) { o.box.alpha2 = o.box.alpha1; }},
      {"alpha2", [](Options& o) { o.box.alpha2 = 1.0; }},
      {"alpha1", [](Options& o) { o.box.alpha1 = -0.1; }},
      {"alpha1", [nan](Options& o) { o.box.alpha1 = nan; }},
      {"alpha1", [](Options& o) { o.box.alpha1 = 1.0; }},
      {"alpha2",
       [](Options& o) {
         o.box.alpha1 = 0.9;
         o.box.alpha2 = 0.8;
       }},  // alpha1 >= alpha2
      {"alpha2", [nan](Options& o) { o.box.alpha2 = nan; }},
      {"t_a_margin", [](Options& o) { o.box.t_a_margin = 1.0; }},
      {"t_a_margin", [](Options& o) { o.box.t_a_margin = -0.1; }},
      {"sigma", [](Options& o) { o.swarm.sigma = -1.0; }},
      {"threads", [](Options& o) { o.swarm.threads = -1; }},
      {"threads", [](Options& o) { o.swarm.threads = 1025; }},
      {"swarm_size",
       [](Options& o) {
         o.swarm.swarm_size = 1000001;
         o.swarm.iterations = 0;
       }},
      {"bounds", [](Options& o) { o.swarm.bounds = static_cast<BoundHandling>(7); }},
      {"constraints", [](Options& o) { o.swarm.constraints = static_cast<ConstraintHandling>(7); }},
      {"t_b_min", [](Options& o) { o.box.t_b_min = -0.1; }},
      {"t_b_min", [](Options& o) { o.box.t_b_min = o.box.t_max; }},
      {"verify_factor", [](Options& o) { o.verify_factor = 0; }},
      {"limit_margin", [](Options& o) { o.limit_margin = 1.0; }},
      {"cruise_speed", [](Options& o) { o.box.cruise_speed = -1.0; }},
      {"total_time", [](Options& o) { o.box.total_time = 2 * o.box.t_max; }},
      {"total_time",
       [](Options& o) {
         o.box.total_time = o.box.t_max;
         o.box.cruise_speed = 0.1;
       }},  // two modes
  };
  for (const Case& c : cases) {
    Options o;
    c.set(o);
    SCOPED_TRACE(c.field);
    const std::string field = field_path(c.field);
    if (field.rfind("PlanOptions.", 0) != 0)  // (limit_margin and verify_factor are optimize()'s)
      expect_invalid([&] { run(obj, o); }, field, field);
    expect_invalid([&] { tetraj::validate(o); }, field, field);
  }
  EXPECT_EQ(calls, 0);  // validation happens before any evaluation

  expect_invalid([] { run(Objective{}, Options{}); }, "Objective.evaluate", "Objective.evaluate");
  expect_invalid([] { tetraj::from_string<BoundHandling>("clip"); }, "clamp, reflect, fraction",
                 "PsoOptions.bounds");
  expect_invalid([] { tetraj::from_string<ConstraintHandling>("deb"); }, "paper, feasibility_first",
                 "PsoOptions.constraints");
  expect_invalid([] { tetraj::cruise_speed_range(tetraj::TimingBox{}, 0.0); }, "path_length",
                 "cruise_speed_range.path_length");
  expect_invalid([] { tetraj::box_violation(tetraj::TimingBox{}, 10.0, 8.0, 0.5, -1.0); }, "rtol",
                 "box_violation.rtol");
  Objective no_length = obj;
  Options cruise;
  cruise.box.cruise_speed = 0.1;
  expect_invalid([&] { run(no_length, cruise); }, "Objective.path_length", "Objective.path_length");
  no_length.path_length = 1.0;
  cruise.box.cruise_speed = 1e6;  // no t_f in the box gives this speed
  expect_invalid([&] { run(no_length, cruise); }, "TimingBox.cruise_speed", "TimingBox.cruise_speed");
  try {
    Options o;
    o.box.alpha2 = 1.0;
    tetraj::validate(o);
    ADD_FAILURE() << "alpha2 = 1 accepted";
  } catch (const tetraj::InputError& e) {
    EXPECT_STREQ(e.what(), "TimingBox.alpha2: expected alpha1 = 0.1 < alpha2 < 1, got 1");  // docs/errors.md
    EXPECT_EQ(e.detail(), "expected alpha1 = 0.1 < alpha2 < 1, got 1");
  }
  try {  // numbers in the shortest form that reads back exactly (0.8, not 0.80000000000000004)
    Options o;
    o.box.alpha1 = 0.9;
    o.box.alpha2 = 0.8;
    tetraj::validate(o);
    ADD_FAILURE() << "alpha1 > alpha2 accepted";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.detail(), "expected alpha1 = 0.9 < alpha2 < 1, got 0.8");
  }
  EXPECT_EQ(tetraj::from_string<BoundHandling>("reflect"), BoundHandling::reflect);
  EXPECT_EQ(tetraj::from_string<ConstraintHandling>("paper"), ConstraintHandling::paper);
  EXPECT_STREQ(tetraj::to_string(BoundHandling::fraction), "fraction");
  EXPECT_STREQ(tetraj::to_string(ConstraintHandling::feasibility_first), "feasibility_first");
  for (BoundHandling b : kBounds) EXPECT_EQ(tetraj::from_string<BoundHandling>(tetraj::to_string(b)), b);
  for (ConstraintHandling c : kConstraints) {
    EXPECT_EQ(tetraj::from_string<ConstraintHandling>(tetraj::to_string(c)), c);
  }
}

TEST(Pso, MalformedObjectiveValuesAreRejected) {
  Options o;
  o.swarm.iterations = 2;
  Objective wrong_size;
  wrong_size.num_constraints = 2;
  wrong_size.evaluate = [](const Vector3d&, int, ObjectiveValue& out) {
    out.J = 0.0;
    out.p = tetraj::VectorX::Zero(1);
  };
  expect_invalid([&] { run(wrong_size, o); }, "num_constraints = 2", "ObjectiveValue.p");

  Objective nan_cost = unconstrained([](const Vector3d& x) { return x[0] > 10.0 ? std::nan("") : x[0]; });
  EXPECT_THROW(run(nan_cost, o), tetraj::Error);
}

// Each malformation is reported with its own message and the first particle that has it, whatever
// the others hold (the checks' fast path tests everything at once; the message is built only then).
TEST(Pso, EachMalformedFieldIsNamedWithItsParticle) {
  Options o;
  o.swarm.iterations = 1;
  o.swarm.swarm_size = 6;
  struct Case {
    std::function<void(ObjectiveValue&)> spoil;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {[](ObjectiveValue& v) { v.J = std::nan(""); }, "objective returned J = NaN (particle 0, x = "},
      {[](ObjectiveValue& v) { v.violation = std::nan(""); },
       "objective returned violation = NaN (particle 0"},
      {[](ObjectiveValue& v) { v.violation = -1.0; }, "expected >= 0, got -1 (particle 0"},
      {[](ObjectiveValue& v) { v.p[1] = std::nan(""); }, "objective returned p[1] = nan (particle 0"},
      {[](ObjectiveValue& v) { v.p[1] = INFINITY; }, "objective returned p[1] = inf (particle 0"},
      {[](ObjectiveValue& v) { v.p[1] = -0.5; }, "ObjectiveValue.p[1]: expected max(0, h_k) >= 0, got -0.5"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.needle);
    for (int threads : {1, 2}) {
      o.swarm.threads = threads;
      Objective obj;
      obj.num_constraints = 2;
      obj.evaluate = [&c](const Vector3d& x, int, ObjectiveValue& out) {
        out.J = x[0];
        out.p = tetraj::VectorX::Zero(2);
        out.violation = 0.0;
        if (x[0] > 0.0) c.spoil(out);  // every particle (t_f > 0)
      };
      try {
        run(obj, o);
        ADD_FAILURE() << "no exception";
      } catch (const std::exception& e) {  // tetraj::Error, or InputError for a field's range
        EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
      }
    }
  }
}

// The pool under the PSO: every index exactly once whatever the count and the workers (its guided
// schedule takes runs of indices), and the lowest failing index's exception, however the runs fell.
TEST(ThreadPool, EachIndexOnceAndTheLowestFailureWins) {
  for (int workers : {1, 2, 3, 4}) {
    tetraj::detail::ThreadPool pool(workers);
    for (int n : {0, 1, 2, 3, 7, 8, 9, 50, 1000}) {
      SCOPED_TRACE("workers " + std::to_string(workers) + ", n " + std::to_string(n));
      std::vector<std::atomic<int>> seen(static_cast<std::size_t>(n));
      std::vector<std::atomic<int>> by(static_cast<std::size_t>(workers));
      auto count = [&](int i, int w) {
        seen[static_cast<std::size_t>(i)].fetch_add(1);
        by[static_cast<std::size_t>(w)].fetch_add(1);
      };
      pool.run(n, count);
      for (int i = 0; i < n; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)].load(), 1) << i;
      int total = 0;
      for (auto& b : by) total += b.load();
      EXPECT_EQ(total, n);
      for (int round = 0; round < 20 && n >= 50; ++round) {
        auto fail = [&](int i, int) {
          if (i % 17 == 16 || i == n - 1) throw std::runtime_error(std::to_string(i));
        };
        try {
          pool.run(n, fail);
          ADD_FAILURE() << "no exception";
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "16");
        }
      }
    }
  }
}

// ---- (7) exceptions from the objective and the callback; early stop ----
struct ObjectiveFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

TEST(Pso, ObjectiveExceptionPropagatesUnchangedFromAnyThread) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    Options o = base_options(BoundHandling::clamp, ConstraintHandling::feasibility_first, threads);
    o.swarm.iterations = 10;
    std::atomic<bool> armed{false};
    Objective obj;
    obj.evaluate = [&armed](const Vector3d& x, int, ObjectiveValue& out) {
      // Several particles fail; the report must be the lowest-index one for every thread count.
      if (armed && x[0] > 5.0) throw ObjectiveFailure("failed at t_f = " + std::to_string(x[0]));
      out.J = std::abs(x[0] - 8.0);
      out.p.resize(0);
      out.violation = 0.0;
    };
    // Fails in the initial swarm (evaluated on every worker).
    armed = true;
    std::string first_message;
    try {
      run(obj, o);
      ADD_FAILURE() << "no exception";
    } catch (const ObjectiveFailure& e) {
      first_message = e.what();
    }
    static std::string reference;
    if (threads == 1) reference = first_message;
    EXPECT_EQ(first_message, reference);

    // Fails in a later iteration, armed from the progress callback.
    armed = false;
    int last_iteration = -1;
    auto progress = [&](int j, int, double) {
      last_iteration = j;
      if (j == 3) armed = true;
      return true;
    };
    EXPECT_THROW(run(obj, o, progress), ObjectiveFailure);
    EXPECT_EQ(last_iteration, 3);

    // An exception from the callback itself.
    armed = false;
    auto throwing_progress = [](int j, int, double) -> bool {
      if (j == 2) throw std::out_of_range("stop");
      return true;
    };
    EXPECT_THROW(run(obj, o, throwing_progress), std::out_of_range);
  }
}

TEST(Pso, ProgressRunsOnCallingThreadAndCanStopEarly) {
  Options o = base_options(BoundHandling::clamp, ConstraintHandling::feasibility_first, 4);
  o.swarm.iterations = 20;
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<int> iterations;
  std::vector<double> reported;
  auto progress = [&](int j, int n, double best) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(n, 20);
    iterations.push_back(j);
    reported.push_back(best);
    return j < 3;
  };
  const PsoResult r = run(rugged_objective(nullptr), o, progress);
  EXPECT_EQ(iterations, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(r.history.size(), 4u);
  EXPECT_EQ(r.history_violation.size(), 4u);
  EXPECT_EQ(r.history_x.rows(), 4);
  EXPECT_EQ(r.evaluations, 4 * o.swarm.swarm_size);
  EXPECT_EQ(reported, r.history);
  EXPECT_EQ(r.fitness, r.history.back());
  EXPECT_TRUE(r.x == r.history_x.row(3).transpose());

  // Stopping after the initial swarm.
  const PsoResult r0 = run(rugged_objective(nullptr), o, [](int, int, double) { return false; });
  EXPECT_EQ(r0.history.size(), 1u);
  EXPECT_EQ(r0.history_x.rows(), 1);
  EXPECT_EQ(r0.evaluations, o.swarm.swarm_size);

  // The stopped run is a prefix of the full run with the same seed.
  const PsoResult full = run(rugged_objective(nullptr), o);
  ASSERT_EQ(full.history.size(), 21u);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(full.history[j], r.history[j]);
}

// ---- optimize(): the PSO on the paper's Problem ----
TEST(Optimize, PaperProblemSmallSwarmIsDeterministicAndVerified) {
  tetraj::ProblemOptions po;
  po.samples = 200;
  const tetraj::Problem problem = tetraj::example::paper_problem(po);
  Options o;
  o.swarm.swarm_size = 12;
  o.swarm.iterations = 8;
  o.swarm.seed = 7;
  o.swarm.threads = 1;
  int calls = 0;
  const tetraj::PlanResult r1 = tetraj::optimize(problem, o, [&](int, int, double) { return ++calls > 0; });
  EXPECT_EQ(calls, 9);
  EXPECT_TRUE(in_box(o, r1.pso.x));
  EXPECT_EQ(r1.pso.evaluations, 12 * 9);
  // `best` is the structured evaluation the swarm saw at its best x.
  EXPECT_EQ(r1.best.mode, tetraj::Mode::structured);
  EXPECT_EQ(r1.best.t_f, r1.pso.x[0]);
  EXPECT_EQ(r1.best.t_u, r1.pso.x[1]);
  EXPECT_EQ(r1.best.t_a, r1.pso.x[2]);
  EXPECT_EQ(r1.best.J, r1.pso.J);
  EXPECT_EQ(r1.best.violation, r1.pso.violation);
  EXPECT_EQ(r1.best.feasible, r1.pso.feasible);
  // The verification is a direct evaluation at the same x on a verify_factor x denser grid.
  EXPECT_EQ(o.verify_factor, 2);
  EXPECT_EQ(r1.verification.mode, tetraj::Mode::direct);
  EXPECT_EQ(r1.verification.t_f, r1.pso.x[0]);
  EXPECT_GE(r1.verification.samples, o.verify_factor * po.samples);
  EXPECT_NEAR(r1.verification.J, r1.best.J, 1e-3 * std::abs(r1.best.J));

  o.swarm.threads = 2;
  const tetraj::PlanResult r2 = tetraj::optimize(problem, o);
  EXPECT_EQ(r2.pso.threads, 2);
  EXPECT_EQ(r2.pso.x, r1.pso.x);
  EXPECT_EQ(r2.pso.history, r1.pso.history);

  o.box.t_a_margin = 0.0;  // fine for a generic objective, but t_b = 0 is not a valid profile
  expect_invalid([&] { tetraj::optimize(problem, o); }, "t_a_margin");
  o.box.t_a_margin = 1e-3;
  o.box.alpha2 = 1.5;
  expect_invalid([&] { tetraj::optimize(problem, o); }, "TimingBox.alpha2");
}

}  // namespace

// box_violation() against the box written out by hand (the header's formulas): points inside give
// "", each bound broken by 1 % is named, and every point the swarm evaluates lies inside.
TEST(BoxViolation, NamesTheBrokenBound) {
  Options o;  // t_min 1e-3, t_max 20, alpha 0.1 .. 0.8, t_a_margin 1e-3
  using tetraj::box_violation;
  EXPECT_EQ(box_violation(o.box, 10.498, 8.394, 0.568), "");
  EXPECT_EQ(box_violation(o.box, 20.0, 16.0, 0.0), "");  // corners of the box are inside
  EXPECT_EQ(box_violation(o.box, 10.0, 1.0, (1 - 1e-3) * 9.0 / 2), "");
  auto names = [&](double t_f, double t_u, double t_a, const std::string& what) {
    const std::string r = box_violation(o.box, t_f, t_u, t_a);
    EXPECT_NE(r.find(what), std::string::npos) << "[" << t_f << ", " << t_u << ", " << t_a << "]: " << r;
  };
  names(20.2, 16.0, 1.0, "t_f = 20.2 s is above t_max = 20 s");
  names(5e-4, 2e-4, 1e-5, "below the smallest t_f 0.001 s (t_min");
  names(10.0, 8.08, 0.5, "t_u = 8.08 s is above alpha2 t_f = 8 s");
  names(10.0, 0.99, 0.5, "t_u = 0.99 s is below alpha1 t_f = 1 s");
  names(10.0, 5.0, 2.5 * 1.01, "is above (1 - t_a_margin)(t_f - t_u)/2");
  names(10.0, 5.0, -0.01, "t_a = -0.01 s is below 0 s");
  names(std::nan(""), 5.0, 1.0, "is not finite");
  // within the relative tolerance of a face: inside
  EXPECT_EQ(box_violation(o.box, 10.0, 8.0 * (1 + 1e-12), 0.5), "");
  o.box.t_b_min = 0.05;
  names(3.1171, 2.3888, 0.2642, "(t_f - t_u - 4 t_b_min)/2");
  o.box.alpha1 = 0.0;
  EXPECT_THROW(box_violation(o.box, 10.0, 8.0, 0.5), std::invalid_argument);

  // Every position the PSO evaluates (any bound mode) is inside its box.
  for (BoundHandling b : {BoundHandling::clamp, BoundHandling::reflect, BoundHandling::fraction}) {
    Options p;
    p.swarm.swarm_size = 12;
    p.swarm.iterations = 20;
    p.swarm.bounds = b;
    p.swarm.threads = 1;
    p.box.t_b_min = 0.02;
    std::vector<std::string> reasons;
    Objective obj;
    obj.evaluate = [&](const Vector3d& x, int, ObjectiveValue& out) {
      const std::string r = tetraj::box_violation(p.box, x[0], x[1], x[2]);
      if (!r.empty()) reasons.push_back(r);
      out.J = (x - Vector3d(3.0, 2.0, 0.5)).squaredNorm();  // optimum near the t_a face
      out.p.resize(0);
      out.violation = 0.0;
    };
    run(obj, p);
    EXPECT_TRUE(reasons.empty()) << tetraj::to_string(b) << ": " << reasons.front();
  }
}

// The shortest round-trip text: against literals, and every printed value parses back to its bits.
TEST(FormatNumber, ShortestTextThatReadsBackExactly) {
  EXPECT_EQ(tetraj::format_number(0.8), "0.8");
  EXPECT_EQ(tetraj::format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(tetraj::format_number(1.0), "1");
  EXPECT_EQ(tetraj::format_number(-25.0), "-25");
  EXPECT_EQ(tetraj::format_number(1e20), "1e+20");
  EXPECT_EQ(tetraj::format_number(1e-10), "1e-10");
  EXPECT_EQ(tetraj::format_number(std::nan("")), "nan");
  EXPECT_EQ(tetraj::format_number(-std::numeric_limits<double>::infinity()), "-inf");
  for (double v : {1.0 / 3.0, 2.0 / 3.0, 0.052694197734188195, 1e-300, 6.02214076e23, -0.0}) {
    const std::string text = tetraj::format_number(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    EXPECT_EQ(std::signbit(std::strtod(text.c_str(), nullptr)), std::signbit(v)) << text;
  }
  tetraj::Matrix3 M;
  M << 1, 2, 3, 4, 5, 6, 7, 8, 0.5;
  EXPECT_EQ(tetraj::format_matrix(M), "[[1, 2, 3], [4, 5, 6], [7, 8, 0.5]]");
}

// Mode seam (UniformMode::seam): the bound t_u >= c t_f with c = (s_e - 2L)/(s_e + 2L) is where the profile's
// acceleration ramp, computed by Profile (not by the box), ends exactly at the lead's length L.
TEST(SeamBox, TheSeamBoundIsWhereTheRampFillsTheLead) {
  tetraj::TimingBox o;
  o.uniform = tetraj::UniformMode::seam;
  o.seam_lead = 0.01;
  const double s_e = 0.5, c = (0.5 - 0.02) / (0.5 + 0.02);
  const std::array<double, 2> a = tetraj::uniform_shares(o, s_e);
  EXPECT_NEAR(a[0], c, 1e-15);
  EXPECT_NEAR(a[1], c + (1.0 - c) * 0.8, 1e-15);
  const double t_f = 10.0, t_u = c * t_f, t_a = 0.2;
  const tetraj::Profile p(t_f, t_u, t_a, s_e);
  EXPECT_NEAR(p.at(p.switching_times()[3]).s, 0.01, 1e-12);
  EXPECT_EQ(tetraj::box_violation(o, t_f, t_u, t_a, 1e-9, s_e), "");
  EXPECT_NE(tetraj::box_violation(o, t_f, t_u * (1 - 1e-6), t_a, 1e-9, s_e).find("below c t_f"),
            std::string::npos);
  EXPECT_EQ(tetraj::active_box_bound(o, t_f, t_u, t_a, s_e).key, "path.lead_in, path.lead_out");
  o.seam_lead = 0.0;
  expect_invalid([&] { tetraj::uniform_shares(o, s_e); }, "path.lead_in", "TimingBox.seam_lead");
}

TEST(SeamBox, TheActiveBoundNamesItsKey) {
  const tetraj::TimingBox paper;
  EXPECT_EQ(tetraj::active_box_bound(paper, 10.0, 8.0, 0.5, 1.0).key, "pso.alpha2");
  EXPECT_EQ(tetraj::active_box_bound(paper, 10.0, 1.0, 0.5, 1.0).key, "pso.alpha1");
  EXPECT_EQ(tetraj::active_box_bound(paper, 20.0, 10.0, 0.5, 1.0).key, "pso.t_max");
  EXPECT_EQ(tetraj::active_box_bound(paper, 10.0, 5.0, 0.5, 1.0).key, "");
  // the default t_max admits the required speed: 2 s_e / (v (1 + alpha1))
  tetraj::TimingBox slow;
  slow.cruise_speed = 0.001;
  EXPECT_DOUBLE_EQ(tetraj::default_t_max(slow, 5.0), 2.0 * 5.0 / (0.001 * 1.1));
}
