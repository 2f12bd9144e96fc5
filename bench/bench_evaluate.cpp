// tetraj benchmark: the paper example, fast path vs reference path, measured side by side in one run.
//
//   tetraj_bench [--reps N] [--pso]     (build with -DTETRAJ_BUILD_BENCH=ON; Release)
//
// Prints wall times (median of repetitions) and ratios. Timings are never asserted by tests.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "paper_problem.hpp"
#include "tetraj/pso.hpp"

using namespace tetraj;
using Clock = std::chrono::steady_clock;

template <class F>
double median_seconds(int reps, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

int main(int argc, char** argv) {
  int reps = 200;
  bool pso = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--no-pso")) pso = false;
    else {
      std::fprintf(stderr, "usage: %s [--reps N] [--no-pso]\n", argv[0]);
      return 2;
    }
  }
  const double x[3] = {10.498, 8.394, 0.568};
  std::printf("tetraj %s benchmark: paper example, x = [%.3f, %.3f, %.3f]\n", TETRAJ_VERSION, x[0], x[1], x[2]);

  const double t_build = median_seconds(5, [] { (void)example::paper_problem(); });
  const Problem P = example::paper_problem();
  std::printf("joint path (IK + g', g'' + 3 RNEA per node, %zu nodes): %.3f ms  (%.2f us/node)\n",
              P.joint_path().nodes().size(), 1e3 * t_build, 1e6 * t_build / P.joint_path().nodes().size());

  EvalWorkspace ws(P);
  Evaluation e;
  P.evaluate(x[0], x[1], x[2], Mode::structured, ws, e);
  const int samples = e.samples;
  const double t_struct = median_seconds(reps, [&] { P.evaluate(x[0], x[1], x[2], Mode::structured, ws, e); });
  const double t_direct = median_seconds(std::max(3, reps / 20), [&] { P.evaluate(x[0], x[1], x[2], Mode::direct, ws, e); });
  std::printf("\nevaluate, %d samples            time/eval     per sample\n", samples);
  std::printf("  structured (optimiser path)   %9.1f us   %7.1f ns\n", 1e6 * t_struct, 1e9 * t_struct / samples);
  std::printf("  direct (IK + RNEA, reference) %9.1f us   %7.1f ns\n", 1e6 * t_direct, 1e9 * t_direct / samples);
  std::printf("  ratio direct / structured     %9.1f x\n", t_direct / t_struct);

  if (pso) {
    // optimize() = swarm (parallel) + one serial direct-mode verification on a 10x denser grid.
    const double t_verify = median_seconds(3, [&] {
      P.evaluate(x[0], x[1], x[2], Mode::direct, ws, e, 10 * P.options().samples);
    });
    std::printf("\nPSO (Table III: m = 50, N = 100), seed 1; of each run, %.1f ms is the serial verification\n",
                1e3 * t_verify);
    double t1 = 0.0, s1 = 0.0;
    Eigen::Vector3d x1;
    for (int threads : {1, 2}) {
      PsoOptions o;
      o.threads = threads;
      PlanResult r;
      const double t = median_seconds(5, [&] { r = optimize(P, o); });
      const double swarm = t - t_verify;
      if (threads == 1) {
        t1 = t;
        s1 = swarm;
        x1 = r.pso.x;
      }
      std::printf("  threads %d: %7.1f ms total, swarm %7.1f ms (%d evaluations)  speed-up total %.2f, swarm %.2f"
                  "  x = [%.6f, %.6f, %.6f]%s\n",
                  threads, 1e3 * t, 1e3 * swarm, r.pso.evaluations, t1 / t, s1 / swarm, r.pso.x(0), r.pso.x(1),
                  r.pso.x(2), threads > 1 ? (r.pso.x == x1 ? "  (identical to 1 thread)" : "  (DIFFERS from 1 thread)") : "");
    }
  }
  return 0;
}
