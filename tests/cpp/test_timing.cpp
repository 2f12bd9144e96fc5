// Tests of the modes of the PSO (required cruise speed, fixed total time) and of evaluate_timing():
// the cost of a timing given on an s-grid, against Problem::evaluate on our own profile and against
// closed forms on the joint-path nodes.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../examples/paper_problem.hpp"
#include "tetraj/plan.hpp"
#include "tetraj/timing.hpp"

namespace {

using Eigen::Vector3d;
using tetraj::BoundHandling;
using tetraj::Objective;
using tetraj::ObjectiveValue;
using Options = tetraj::PlanOptions;  // the swarm's and the box's options together
using tetraj::PsoResult;

// The generic swarm on the swarm's and the box's halves of `o`.
PsoResult run(const Objective& objective, const Options& o) {
  return tetraj::pso_minimize(objective, o.swarm, o.box);
}

const BoundHandling kBounds[] = {BoundHandling::clamp, BoundHandling::reflect, BoundHandling::fraction};

void expect_invalid(const std::function<void()>& f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const std::string& n : needles) EXPECT_NE(what.find(n), std::string::npos) << what << " lacks " << n;
  }
}

// The closed box of pso.hpp with t_b > 0.
bool in_box(const Options& o, const Vector3d& x) {
  const double t_f = x[0], t_u = x[1], t_a = x[2];
  return t_f >= o.box.t_min && t_f <= o.box.t_max && t_u >= o.box.alpha1 * t_f && t_u <= o.box.alpha2 * t_f &&
         t_a >= 0.0 && t_a <= (1.0 - o.box.t_a_margin) * (t_f - t_u) / 2.0 && (t_f - t_u - 2.0 * t_a) > 0.0;
}

Options aggressive(BoundHandling b, int threads) {
  Options o;
  o.swarm.bounds = b;
  o.swarm.threads = threads;
  o.swarm.iterations = 60;
  o.swarm.inertia = 0.95;  // divergent: particles keep hitting the bounds
  o.swarm.c1 = 2.0;
  o.swarm.c2 = 2.5;
  o.swarm.pseudo_time = 1.0;
  return o;
}

// Records every evaluated x (one list per worker) for J(x).
struct Recorder {
  std::vector<std::vector<Vector3d>> seen;
  Objective objective;
  Recorder(int workers, double path_length, std::function<double(const Vector3d&)> J) : seen(workers) {
    objective.path_length = path_length;
    objective.evaluate = [this, J](const Vector3d& x, int worker, ObjectiveValue& out) {
      seen.at(worker).push_back(x);
      out.J = J(x);
      out.p.resize(0);
      out.violation = 0.0;
    };
  }
};

// ---- mode: required cruise speed ----

TEST(Modes, CruiseSpeedHoldsForEveryEvaluatedParticleInEveryBoundMode) {
  const double L = 1.3, v = 0.2;  // t_f + t_u = 2 L / v = 13 s
  for (BoundHandling b : kBounds) {
    SCOPED_TRACE(tetraj::to_string(b));
    Options o = aggressive(b, 2);
    o.box.cruise_speed = v;
    Recorder rec(tetraj::pso_worker_count(o.swarm), L, [](const Vector3d& x) { return x[0] + x[2]; });
    const PsoResult r = run(rec.objective, o);
    int count = 0;
    for (const auto& list : rec.seen)
      for (const Vector3d& x : list) {
        ++count;
        EXPECT_TRUE(in_box(o, x)) << x.transpose();
        EXPECT_NEAR(2.0 * L / (x[0] + x[1]), v, 1e-12) << x.transpose();
        // The profile's own cruise speed (eq. 8) is the required one.
        EXPECT_NEAR(tetraj::Profile(x[0], x[1], x[2], L).sd_max(), v, 1e-12);
      }
    EXPECT_EQ(count, r.evaluations);
    // Shortest t_f with t_u <= alpha2 t_f: t_f = 13 / 1.8; t_a -> 0.
    EXPECT_NEAR(r.x[0], 13.0 / 1.8, 1e-6);
    EXPECT_NEAR(r.x[2], 0.0, 1e-6);
  }
}

TEST(Modes, FixedTotalTimeIsExactAndTheSearchFindsTheInteriorOptimum) {
  const double T = 7.25;
  for (BoundHandling b : kBounds) {
    SCOPED_TRACE(tetraj::to_string(b));
    Options o;
    o.swarm.bounds = b;
    o.swarm.threads = 2;
    o.box.total_time = T;
    Recorder rec(tetraj::pso_worker_count(o.swarm), 0.0,
                 [](const Vector3d& x) { return std::pow(x[1] / x[0] - 0.5, 2) + std::pow(x[2] - 0.3, 2); });
    const PsoResult r = run(rec.objective, o);
    for (const auto& list : rec.seen)
      for (const Vector3d& x : list) {
        EXPECT_EQ(x[0], T);  // exact, not approximately
        EXPECT_TRUE(in_box(o, x)) << x.transpose();
      }
    EXPECT_EQ(r.x[0], T);
    EXPECT_NEAR(r.x[1], 0.5 * T, 1e-4);
    EXPECT_NEAR(r.x[2], 0.3, 1e-4);
  }
}

TEST(Modes, SameSeedIsBitIdenticalForAnyThreadCount) {
  for (int mode = 0; mode < 2; ++mode) {
    for (BoundHandling b : kBounds) {
      std::vector<PsoResult> runs;
      for (int threads : {1, 3}) {
        Options o = aggressive(b, threads);
        o.swarm.iterations = 30;
        (mode == 0 ? o.box.cruise_speed : o.box.total_time) = mode == 0 ? 0.25 : 9.0;
        Recorder rec(tetraj::pso_worker_count(o.swarm), 1.0,
                     [](const Vector3d& x) { return std::sin(3.0 * x[0]) + x[1] * x[2]; });
        runs.push_back(run(rec.objective, o));
      }
      EXPECT_EQ(runs[0].x, runs[1].x) << "mode " << mode << " " << tetraj::to_string(b);
      EXPECT_EQ(runs[0].history, runs[1].history);
    }
  }
}

TEST(Modes, BadOrInfeasibleModeValuesThrowNamingTheField) {
  Options o;
  o.box.cruise_speed = -0.1;
  expect_invalid([&] { tetraj::validate(o); }, {"TimingBox.cruise_speed", "-0.1", "> 0"});
  o.box.cruise_speed = std::numeric_limits<double>::infinity();
  expect_invalid([&] { tetraj::validate(o); }, {"TimingBox.cruise_speed", "inf"});
  o.box.cruise_speed = 0.1;
  o.box.total_time = 5.0;
  expect_invalid([&] { tetraj::validate(o); }, {"total_time", "cruise_speed", "at most one"});
  o.box.cruise_speed.reset();
  o.box.total_time = 25.0;  // > t_max = 20
  expect_invalid([&] { tetraj::validate(o); }, {"TimingBox.total_time", "25", "t_max = 20"});
  o.box.total_time = -1.0;
  expect_invalid([&] { tetraj::validate(o); }, {"TimingBox.total_time", "-1"});
  o.box.total_time.reset();  // unset: free
  EXPECT_NO_THROW(tetraj::validate(o));

  // A cruise speed the box cannot reach on this path: the error gives the reachable range.
  Options c;
  c.swarm.iterations = 1;
  c.swarm.swarm_size = 3;
  c.swarm.threads = 1;
  const double L = 2.0;
  const std::array<double, 2> range = tetraj::cruise_speed_range(c.box, L);
  // By hand: t_f + t_u in [t_min (1 + alpha1), t_max (1 + alpha2)] = [1.1e-3, 36] s.
  EXPECT_NEAR(range[0], 2.0 * L / 36.0, 1e-15);
  EXPECT_NEAR(range[1], 2.0 * L / 1.1e-3, 1e-9);
  Recorder rec(1, L, [](const Vector3d& x) { return x[0]; });
  c.box.cruise_speed = 0.99 * range[0];
  expect_invalid([&] { run(rec.objective, c); }, {"TimingBox.cruise_speed", "<= cruise_speed <="});
  for (double v : {range[0], range[1], 0.5 * (range[0] + range[1])}) {
    c.box.cruise_speed = v;
    const PsoResult r = run(rec.objective, c);
    EXPECT_NEAR(2.0 * L / (r.x[0] + r.x[1]), v, 1e-12 * v);
  }
  rec.objective.path_length = 0.0;
  expect_invalid([&] { run(rec.objective, c); }, {"Objective.path_length", "cruise_speed"});
  // With a transition time floor the range shrinks.
  c.box.t_b_min = 0.5;
  const std::array<double, 2> r2 = tetraj::cruise_speed_range(c.box, L);
  EXPECT_NEAR(r2[1], 2.0 * L / (4.0 * 0.5 * 1.1 / 0.9), 1e-12);
  EXPECT_NEAR(r2[0], 2.0 * L / 36.0, 1e-15);
}

TEST(Modes, OptimizeThePaperProblemWithEachMode) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  Options o;
  o.swarm.swarm_size = 12;
  o.swarm.iterations = 10;
  o.swarm.threads = 2;
  o.box.cruise_speed = 0.08;  // below the free optimum's 0.1002 m/s
  const tetraj::PlanResult rc = tetraj::optimize(problem, o);
  EXPECT_NEAR(rc.best.sd_max, 0.08, 1e-9);
  EXPECT_NEAR(rc.verification.sd_max, 0.08, 1e-9);
  EXPECT_TRUE(rc.feasible);
  o.box.cruise_speed = 0.05;  // slower than t_max = 20 s allows: the error names the reachable range
  expect_invalid([&] { tetraj::optimize(problem, o); }, {"TimingBox.cruise_speed: ", "got 0.05", "0.0526"});
  o.box.cruise_speed.reset();
  o.box.total_time = 12.0;
  const tetraj::PlanResult rt = tetraj::optimize(problem, o);
  EXPECT_EQ(rt.pso.x[0], 12.0);
  EXPECT_EQ(rt.best.t_f, 12.0);
  EXPECT_TRUE(rt.feasible);  // slower than the optimum (10.52 s): feasible
}

TEST(Modes, UniformShareIsTheCruiseDistanceOverThePathLength) {
  const double L = 0.9485;
  for (const Vector3d x :
       {Vector3d(10.5178, 8.4142, 0.75), Vector3d(12.0, 6.932, 0.0), Vector3d(3.0, 0.0, 1.0)}) {
    const tetraj::Profile prof(x[0], x[1], x[2], L);
    // Closed form: sd_max = 2 L / (t_f + t_u), so the share is 2 t_u / (t_f + t_u).
    EXPECT_NEAR(prof.uniform_length(), 2.0 * L * x[1] / (x[0] + x[1]), 1e-14);
    EXPECT_NEAR(prof.uniform_share(), 2.0 * x[1] / (x[0] + x[1]), 1e-14);
    // And it is the distance travelled between the switching times t_3 and t_4.
    const auto& T = prof.switching_times();
    EXPECT_NEAR(prof.at(T[4]).s - prof.at(T[3]).s, prof.uniform_length(), 1e-12);
  }
}

// ---- evaluate_timing ----

TEST(Timing, OurProfileOnAFineGridGivesTheSameCostAsEvaluate) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  const double t_f = 10.5178, t_u = 8.4142, t_a = 0.75;
  const tetraj::Profile prof(t_f, t_u, t_a, problem.path_length());
  const int N = 40000;
  tetraj::VectorX s(N + 1), sd(N + 1);
  // Uniform in time. s ~ t^4 near both ends, which a constant acceleration on the first (last)
  // interval times with a relative error of 1/2 (and the next few with errors ~1/k^2): t_f comes
  // out shorter by less than 2 h, and J_e (dominated by the holding torque) by about as much relative.
  // (Grading the grid does not help: the profile's s(t) is only accurate to ~1e-20 m near t = 0, from cos(w
  // t) - 1.)
  const double h = t_f / N;
  for (int k = 0; k <= N; ++k) {
    const tetraj::ProfileState st = prof.at(k * h);
    s[k] = st.s;
    sd[k] = std::max(0.0, st.sd);  // -3e-19 at t_f from round-off
  }
  s[N] = problem.path_length();
  sd[N] = 0.0;
  const tetraj::TimingEvaluation te = tetraj::evaluate_timing(problem, s, sd, 4);
  const tetraj::Evaluation ev = problem.evaluate(t_f, t_u, t_a, tetraj::Mode::structured, 20000);
  // Away from the ends the timing is exact: t_k - k h is one constant offset (built up over the
  // first intervals, between 0 and h), and t_f is short by twice that.
  const double offset = 1000 * h - te.t[1000];
  EXPECT_GT(offset, 0.0);
  EXPECT_LT(offset, h);
  for (int k = 1000; k < N - 1000; k += 997) EXPECT_NEAR(k * h - te.t[k], offset, 1e-3 * h) << k;
  EXPECT_NEAR(t_f - te.t_f, 2.0 * offset, 0.01 * h);
  EXPECT_NEAR(te.J_e, ev.J_e, 2.0 * h / t_f * ev.J_e);
  EXPECT_NEAR(te.J, ev.J, 2.0 * h / t_f * ev.J);
  EXPECT_NEAR(te.sd_max, ev.sd_max, 1e-9);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(te.ratio(r, i), ev.ratio(r, i), 2e-3) << r << " " << i;
  EXPECT_EQ(te.binding.quantity, ev.binding.quantity);
}

TEST(Timing, ConstantSpeedMatchesClosedFormsOnTheNodes) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  const double L = problem.path_length(), v = 0.05;
  const tetraj::JointPathTable tab = problem.joint_path().table();
  // Gridpoints: the IK nodes (without the duplicated boundary nodes).
  std::vector<double> sv;
  for (Eigen::Index k = 0; k < tab.s.size(); ++k)
    if (sv.empty() || tab.s[k] > sv.back()) sv.push_back(tab.s[k]);
  const tetraj::VectorX s = Eigen::Map<tetraj::VectorX>(sv.data(), static_cast<Eigen::Index>(sv.size()));
  const tetraj::VectorX sd = tetraj::VectorX::Constant(s.size(), v);
  const tetraj::TimingEvaluation te = tetraj::evaluate_timing(problem, s, sd);
  EXPECT_NEAR(te.t_f, L / v, 1e-12 * L / v);
  EXPECT_EQ(te.sdd.cwiseAbs().maxCoeff(), 0.0);
  // qd = g' v and qdd = g'' v^2: the maxima over the nodes bound them from below, and the
  // interpolated maxima exceed them by at most the curvature over 1 mm.
  const tetraj::VectorX mu = problem.robot().viscous();
  for (int i = 0; i < 6; ++i) {
    const double qd_nodes = tab.dq.col(i).cwiseAbs().maxCoeff() * v;
    const double qdd_nodes = tab.ddq.col(i).cwiseAbs().maxCoeff() * v * v;
    EXPECT_GE(te.max_abs(1, i), qd_nodes * (1 - 1e-12));
    EXPECT_LE(te.max_abs(1, i), qd_nodes * (1 + 1e-3) + 1e-12);
    EXPECT_GE(te.max_abs(2, i), qdd_nodes * (1 - 1e-12));
    EXPECT_LE(te.max_abs(2, i), qdd_nodes * (1 + 1e-2) + 1e-12);
  }
  // J_e = int |b v^2 + c + mu g' v|^2 ds / v: trapezoid over the nodes (a different quadrature).
  double Je = 0.0;
  for (Eigen::Index k = 0; k + 1 < tab.s.size(); ++k) {
    const double ds = tab.s[k + 1] - tab.s[k];
    if (ds <= 0) continue;
    auto f = [&](Eigen::Index j) {
      const tetraj::VectorX tau =
          (tab.b.row(j) * v * v + tab.c.row(j)).transpose() + mu.cwiseProduct(tab.dq.row(j).transpose()) * v;
      return tau.squaredNorm();
    };
    Je += 0.5 * (f(k) + f(k + 1)) * ds / v;
  }
  EXPECT_NEAR(te.J_e, Je, 1e-5 * Je);
}

TEST(Timing, PathCoefficientsReproduceNodesAndTakeOneSidedLimits) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  const tetraj::JointPathTable tab = problem.joint_path().table();
  tetraj::VectorX s(3);
  s << tab.s[5], tab.s[17], tab.s[40];
  const tetraj::PathCoefficients pc = tetraj::path_coefficients(problem, s);
  const int idx[3] = {5, 17, 40};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((pc.q.row(k) - tab.q.row(idx[k])).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((pc.ddq.row(k) - tab.ddq.row(idx[k])).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((pc.c.row(k) - tab.c.row(idx[k])).cwiseAbs().maxCoeff(), 1e-9);
  }
  // At the first line/arc boundary g'' jumps: left and right differ, q agrees.
  tetraj::VectorX sb(1);
  sb << problem.path().boundaries()[1];
  const tetraj::PathCoefficients L = tetraj::path_coefficients(problem, sb, tetraj::Side::left);
  const tetraj::PathCoefficients R = tetraj::path_coefficients(problem, sb, tetraj::Side::right);
  EXPECT_EQ(L.segment[0], 0);
  EXPECT_EQ(R.segment[0], 1);
  EXPECT_LT((L.q - R.q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((L.ddq - R.ddq).cwiseAbs().maxCoeff(), 1e-2);
  sb << -1e-3;
  expect_invalid([&] { tetraj::path_coefficients(problem, sb); }, {"s[0]", "-0.001"});
}

TEST(Timing, BadGridsThrowNamingTheArgument) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  const double L = problem.path_length();
  tetraj::VectorX s(3), sd(3);
  s << 0.0, 0.5 * L, L;
  sd << 0.0, 0.1, 0.0;
  EXPECT_NO_THROW(tetraj::evaluate_timing(problem, s, sd));
  expect_invalid([&] { tetraj::evaluate_timing(problem, s, sd.head(2)); }, {"sd has 2", "3"});
  expect_invalid([&] { tetraj::evaluate_timing(problem, s, sd, 3); }, {"evaluate_timing.substeps", "got 3"});
  tetraj::VectorX bad = s;
  bad[1] = 0.0;
  expect_invalid([&] { tetraj::evaluate_timing(problem, bad, sd); }, {"s[1]", "strictly increasing"});
  bad = s;
  bad[2] = 0.9 * L;
  expect_invalid([&] { tetraj::evaluate_timing(problem, bad, sd); }, {"s[2]", "path length"});
  tetraj::VectorX v = sd;
  v[1] = -0.1;
  expect_invalid([&] { tetraj::evaluate_timing(problem, s, v); }, {"sd[1]", "-0.1", ">= 0"});
  v[1] = 0.0;
  expect_invalid([&] { tetraj::evaluate_timing(problem, s, v); }, {"sd[0] = sd[1] = 0", "infinite"});
}

// An absurd path speed (sd^2 overflows) is never feasible and costs J = +inf, never NaN, with the first
// sample that overflowed named; the same at w2 = 0 (0 x inf) and where sd^2 alone overflows while the
// path acceleration of a constant speed (v^2 - v^2) is 0, not inf - inf.
TEST(Timing, AnOverflowingTimingCostsInfinityAndSaysWhy) {
  for (const double w2 : {1.0, 0.0}) {
    tetraj::ProblemOptions o;
    o.w2 = w2;
    const tetraj::Problem problem = tetraj::example::paper_problem(o);
    const double L = problem.path_length();
    tetraj::VectorX s(3), sd(3);
    s << 0.0, 0.5 * L, L;
    sd.setConstant(1e300);
    const tetraj::TimingEvaluation te = tetraj::evaluate_timing(problem, s, sd, 2);
    EXPECT_EQ(te.J, std::numeric_limits<double>::infinity()) << w2;
    EXPECT_FALSE(te.feasible);
    EXPECT_EQ(te.overflow,
              "the torques are not finite at s = 0 m (sd = 1e+300 m/s, sdd = 0 m/s^2: sd^2 or the dynamics "
              "overflow)");
    for (Eigen::Index k = 0; k < te.sdd.size(); ++k) EXPECT_EQ(te.sdd[k], 0.0);
    sd.setConstant(0.05);
    const tetraj::TimingEvaluation ok = tetraj::evaluate_timing(problem, s, sd, 2);
    EXPECT_EQ(ok.overflow, "");
    EXPECT_TRUE(std::isfinite(ok.J));
  }
}

}  // namespace
