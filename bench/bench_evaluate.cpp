// tetraj benchmark: the paper example, fast path vs reference path, measured side by side in one run.
//
//   tetraj_bench [--rounds N] [--no-pso]     (built with -DTETRAJ_BUILD_BENCH=ON, Release)
//
// The two sides of each comparison run interleaved (A, B, A, B, ...) and the medians are compared, so
// that a slow spell of a shared machine hits both. Timings are printed, never asserted by tests.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#include "../examples/paper_problem.hpp"
#include "tetraj/pso.hpp"

using namespace tetraj;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median wall time per call of a and of b over `rounds` interleaved rounds of (reps_a calls of a,
// reps_b calls of b).
template <class A, class B>
std::pair<double, double> interleaved(int rounds, int reps_a, A&& a, int reps_b, B&& b) {
  std::vector<double> ta, tb;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = Clock::now();
    for (int i = 0; i < reps_a; ++i) a();
    ta.push_back(seconds(t0) / reps_a);
    t0 = Clock::now();
    for (int i = 0; i < reps_b; ++i) b();
    tb.push_back(seconds(t0) / reps_b);
  }
  return {median(ta), median(tb)};
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 15;
  bool pso = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--no-pso")) {
      pso = false;
    } else {
      std::fprintf(stderr, "usage: %s [--rounds N] [--no-pso]\n", argv[0]);
      return 2;
    }
  }
  const double x[3] = {10.498, 8.394, 0.568};
  std::printf("tetraj %s benchmark: paper example, x = [%.3f, %.3f, %.3f], medians of %d interleaved rounds\n",
              TETRAJ_VERSION, x[0], x[1], x[2], rounds);

  const auto t0 = Clock::now();
  const Problem P = example::paper_problem();
  const double t_build = seconds(t0);
  std::printf("joint path (IK + g', g'' + 3 RNEA per node, %zu nodes): %.2f ms  (%.2f us/node)\n",
              P.joint_path().nodes().size(), 1e3 * t_build, 1e6 * t_build / P.joint_path().nodes().size());

  EvalWorkspace ws(P);
  Evaluation e;
  P.evaluate(x[0], x[1], x[2], Mode::structured, ws, e);
  const int samples = e.samples;
  const auto [t_struct, t_direct] = interleaved(
      rounds, 50, [&] { P.evaluate(x[0], x[1], x[2], Mode::structured, ws, e); }, 1,
      [&] { P.evaluate(x[0], x[1], x[2], Mode::direct, ws, e); });
  std::printf("\nevaluate, %d samples            time/eval     per sample\n", samples);
  std::printf("  structured (optimiser path)   %9.1f us   %7.1f ns\n", 1e6 * t_struct, 1e9 * t_struct / samples);
  std::printf("  direct (IK + RNEA, reference) %9.1f us   %7.1f ns\n", 1e6 * t_direct, 1e9 * t_direct / samples);
  std::printf("  ratio direct / structured     %9.1f x\n", t_direct / t_struct);

  if (pso) {
    // optimize() = swarm (parallel) + one serial direct-mode verification on a 10x denser grid.
    PsoOptions o1, o2;
    o1.threads = 1;
    o2.threads = 2;
    PlanResult r1, r2;
    const int pso_rounds = std::max(3, rounds / 3);
    const auto [t1, t2] = interleaved(
        pso_rounds, 1, [&] { r1 = optimize(P, o1); }, 1, [&] { r2 = optimize(P, o2); });
    std::vector<double> tv;
    for (int i = 0; i < 3; ++i) {
      const auto a = Clock::now();
      P.evaluate(r1.pso.x(0), r1.pso.x(1), r1.pso.x(2), Mode::direct, ws, e, 10 * P.options().samples);
      tv.push_back(seconds(a));
    }
    const double t_verify = median(tv);
    std::printf("\noptimize(), Table III (m = 50, N = 100, %d evaluations), seed 1, medians of %d rounds\n",
                r1.pso.evaluations, pso_rounds);
    std::printf("  threads 1: %7.1f ms   (swarm %7.1f ms + serial verification %.1f ms)\n", 1e3 * t1,
                1e3 * (t1 - t_verify), 1e3 * t_verify);
    std::printf("  threads 2: %7.1f ms   (swarm %7.1f ms)\n", 1e3 * t2, 1e3 * (t2 - t_verify));
    std::printf("  speed-up 2 vs 1 thread: total %.2f, swarm %.2f\n", t1 / t2, (t1 - t_verify) / (t2 - t_verify));
    std::printf("  same x for 1 and 2 threads: %s  x = [%.6f, %.6f, %.6f]\n",
                r1.pso.x == r2.pso.x && r1.pso.fitness == r2.pso.fitness ? "yes (bit-identical)" : "NO",
                r1.pso.x(0), r1.pso.x(1), r1.pso.x(2));
  }
  return 0;
}
