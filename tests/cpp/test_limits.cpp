// Issue #11 in C++: the size bounds are refused before anything is allocated, naming the field and the
// largest value; check_interrupt() stops every long loop once the host's check asks, on every thread;
// a result that overflowed is never feasible.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>

#include "../../examples/paper_problem.hpp"
#include "tetraj/plan.hpp"
#include "tetraj/timing.hpp"
#include "tetraj/topp.hpp"

namespace {

using tetraj::InputError;
using tetraj::Problem;
using tetraj::ProblemOptions;
using tetraj::example::paper_path;
using tetraj::example::paper_problem;
using tetraj::example::paper_robot;
using tetraj::example::paper_seed;

const double kX[3] = {10.498, 8.394, 0.568};

const Problem& paper() {
  static const Problem p = paper_problem();
  return p;
}

// The field and the message of the InputError fn throws.
template <class Fn>
std::pair<std::string, std::string> input_error(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(Limits, IkGridIsBoundedBeforeItIsAllocated) {
  ProblemOptions o;
  o.ik.ds = 1e-9;  // ~9.5e8 nodes: bad_alloc (or minutes) without the bound
  const auto [field, what] = input_error([&] { Problem(paper_robot(), paper_path(), paper_seed(), o); });
  EXPECT_EQ(field, "IkOptions.ds");
  EXPECT_NE(what.find("at most 1e6 IK nodes"), std::string::npos) << what;
  o.ik.ds = 1e-3;
  o.ik.min_nodes_per_segment = tetraj::kMaxIkNodes + 1;
  EXPECT_EQ(input_error([&] { Problem(paper_robot(), paper_path(), paper_seed(), o); }).first,
            "IkOptions.min_nodes_per_segment");
  o.ik.min_nodes_per_segment = 8;
  o.ik.max_iterations = tetraj::kMaxIkIterations + 1;
  EXPECT_EQ(input_error([&] { Problem(paper_robot(), paper_path(), paper_seed(), o); }).first,
            "IkOptions.max_iterations");
}

TEST(Limits, SwarmEvaluationsAndVerificationAreBounded) {
  tetraj::PsoOptions o;  // (the swarm's options)
  o.iterations = tetraj::kMaxPsoIterations + 1;
  EXPECT_EQ(input_error([&] { tetraj::validate(o); }).first, "PsoOptions.iterations");
  o.swarm_size = 1000;
  o.iterations = static_cast<int>(tetraj::kMaxPsoEvaluations / 1000);  // (iterations + 1) x 1000 > 1e8
  EXPECT_EQ(input_error([&] { tetraj::validate(o); }).first, "PsoOptions.iterations");
  o.iterations -= 1;  // exactly 1e8 evaluations: allowed
  EXPECT_NO_THROW(tetraj::validate(o));
  EXPECT_EQ(tetraj::verification_samples(paper(), 2), 2 * paper().options().samples);
  EXPECT_EQ(input_error([&] { tetraj::verification_samples(paper(), 0, "verify.factor"); }).first,
            "verify.factor");
}

TEST(Limits, TrajectoryAndTimingSizesAreBounded) {
  // samples of [0, t_f] every dt, t_f among them: 0, 0.5, ..., 10 (21); 0, 0.3, ..., 9.9 and 10 (35)
  EXPECT_EQ(tetraj::trajectory_samples(10.0, 0.5), 21.0);
  EXPECT_EQ(tetraj::trajectory_samples(10.0, 0.3), 35.0);
  const auto [field, what] = input_error([] { tetraj::trajectory_samples(20.0, 1e-9, "output.rate"); });
  EXPECT_EQ(field, "output.rate");
  EXPECT_NE(what.find("at most 2e6 samples"), std::string::npos) << what;
  EXPECT_EQ(input_error([] { paper().sample(kX[0], kX[1], kX[2], 1e-9); }).first, "sample.dt");
  tetraj::VectorX s = tetraj::VectorX::LinSpaced(11, 0.0, paper().path_length());
  tetraj::VectorX sd = tetraj::VectorX::Constant(11, 0.1);
  EXPECT_EQ(
      input_error([&] { tetraj::evaluate_timing(paper(), s, sd, tetraj::kMaxTimingSubsteps + 2); }).first,
      "evaluate_timing.substeps");
  EXPECT_EQ(input_error([] { tetraj::check_topp_gridpoints(1e12, "compare.gridpoints"); }).first,
            "compare.gridpoints");
  EXPECT_NO_THROW(tetraj::check_topp_gridpoints(tetraj::kMaxToppGridpoints));
}

TEST(Limits, OverflowedResultsAreNeverFeasible) {
  const tetraj::Evaluation e = paper().evaluate(1e-300, 0.0, 0.0);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.fitness, HUGE_VAL);
  tetraj::VectorX s = tetraj::VectorX::LinSpaced(11, 0.0, paper().path_length());
  const tetraj::TimingEvaluation te =
      tetraj::evaluate_timing(paper(), s, tetraj::VectorX::Constant(11, 1e300));
  EXPECT_FALSE(te.feasible);
}

TEST(Interrupt, TheStructuredSweepInChunksKeepsSimpsonAndTheMaxima) {
  // 4e5 intervals: the uniform-speed pieces hold more than one chunk of 32768 intervals each, so the
  // sweep is cut into chunks (with an interrupt check between them). Oracle: the same evaluation on the
  // default 1000 intervals (one chunk per piece): Simpson's J_e converges (the two agree to ~1e-10; a
  // chunk seam with a wrong weight would be off by ~1e-6 each), and the maxima are located exactly
  // between samples in both.
  // The sampled cruise: the uniform-speed piece is swept too (the closed form only samples the ramps).
  tetraj::ProblemOptions options;
  options.cruise = tetraj::CruiseMode::sampled;
  const Problem sampled = tetraj::example::paper_problem(options);
  const tetraj::Evaluation coarse = sampled.evaluate(kX[0], kX[1], kX[2]);
  const tetraj::Evaluation fine = sampled.evaluate(kX[0], kX[1], kX[2], tetraj::Mode::structured, 400000);
  EXPECT_GT(fine.samples, 400000);
  EXPECT_NEAR(fine.J_e, coarse.J_e, 1e-8 * coarse.J_e);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(fine.max_abs(r, i), coarse.max_abs(r, i), 1e-7 * coarse.max_abs(r, i) + 1e-12)
          << r << "," << i;
}

// The host's check: asks to stop once `armed` is set (counts its calls).
std::atomic<bool> armed{false};
std::atomic<int> calls{0};
bool host_check() {
  ++calls;
  return armed.load();
}

struct InterruptHook {
  InterruptHook() {
    armed = false;
    calls = 0;
    tetraj::clear_interrupt();
    tetraj::set_interrupt_check(&host_check);
  }
  ~InterruptHook() {
    tetraj::set_interrupt_check(nullptr);
    tetraj::clear_interrupt();
  }
};

TEST(Interrupt, EveryLongLoopStopsOnceTheHostAsks) {
  InterruptHook hook;
  armed = true;
  // Each call would run for seconds; each stops at its first poll of the host (<= 20 ms).
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(paper().evaluate(kX[0], kX[1], kX[2], tetraj::Mode::direct, 4000000, 2), tetraj::Interrupted);
  tetraj::clear_interrupt();
  EXPECT_THROW(paper().sample(kX[0], kX[1], kX[2], 1e-5), tetraj::Interrupted);
  tetraj::clear_interrupt();
  ProblemOptions o;
  o.ik.ds = 5e-6;
  o.ik.threads = 2;
  EXPECT_THROW(Problem(paper_robot(), paper_path(), paper_seed(), o), tetraj::Interrupted);
  tetraj::clear_interrupt();
  tetraj::PlanOptions po;
  po.swarm.swarm_size = 2000;
  po.swarm.threads = 2;
  EXPECT_THROW(tetraj::optimize(paper(), po), tetraj::Interrupted);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(calls.load(), 0);
  // (a generous bound: each call alone takes seconds to a minute; stopped, all four take well under that)
  EXPECT_LT(seconds, 30.0);
  // Disarmed and cleared, the same work runs to the end.
  armed = false;
  tetraj::clear_interrupt();
  EXPECT_NO_THROW(paper().evaluate(kX[0], kX[1], kX[2], tetraj::Mode::direct, 2000, 2));
}

}  // namespace
