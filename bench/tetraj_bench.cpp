// tetraj benchmark: the paper example, measured side by side in one run.
//
//   tetraj_bench [--rounds N] [--json FILE] [--quick] [--no-sweep] [--only CASE ...] [--cam-rows R ...]
//   [--cam-joined] tetraj_bench --list                                                (the cases, in the
//   order they run) tetraj_bench --eval-only CASE [--count K] [--laps L] [--spiral]   (a profiler: K
//   evaluations of a case)
//
// Every figure is a median over N rounds; the two sides of a comparison (structured vs direct, 1 vs 2
// threads) run interleaved (A, B, A, B, ...) so that a slow spell of a shared machine hits both, and
// ratios are taken between medians of the same run. Timings are printed (and written as JSON), never
// asserted by tests. --quick is a tiny setting (1 round, small swarm) that the test suite runs so the
// executable cannot rot; its figures mean nothing. The cases are the table kCases at the end: each is a
// function of the shared Bench state that prints its lines and adds its keys to the JSON report.
#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../cpp/src/sweep_kernel.hpp"  // sweep_kernel_isa(): which clone of the kernel this CPU runs
#include "../examples/paper_problem.hpp"
#include "tetraj/plan.hpp"
#include "tetraj/pose_path.hpp"

using namespace tetraj;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median seconds per call of f, over `rounds` rounds of `reps` calls.
double per_call(int rounds, int reps, const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < reps; ++i) f();
    t.push_back(seconds_since(t0) / reps);
  }
  return median(t);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Median seconds per call of each of fs, interleaved round by round; with `cpu`, also the median
// CPU time of the calling thread per call (what a shared machine's other jobs do not add to).
std::vector<double> interleaved(int rounds, const std::vector<std::pair<int, std::function<void()>>>& fs,
                                std::vector<double>* cpu = nullptr) {
  std::vector<std::vector<double>> t(fs.size()), c(fs.size());
  for (int r = 0; r < rounds; ++r)
    for (size_t k = 0; k < fs.size(); ++k) {
      const auto t0 = Clock::now();
      const double c0 = thread_cpu_seconds();
      for (int i = 0; i < fs[k].first; ++i) fs[k].second();
      c[k].push_back((thread_cpu_seconds() - c0) / fs[k].first);
      t[k].push_back(seconds_since(t0) / fs[k].first);
    }
  std::vector<double> out;
  for (auto& v : t) out.push_back(median(v));
  if (cpu) {
    cpu->clear();
    for (auto& v : c) cpu->push_back(median(v));
  }
  return out;
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      const size_t c = line.find(':');
      return c == std::string::npos ? line : line.substr(c + 2);
    }
  return "unknown";
}

// CPU time of the whole process (all threads) [s]: with wall time it tells whether the threads ran
// at once, which a shared machine does not always allow.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// The JSON report: flat keys, numbers or strings.
struct Report {
  std::vector<std::pair<std::string, std::string>> items;
  void num(const std::string& k, double v) {
    std::ostringstream o;
    o.precision(6);
    o << v;
    items.emplace_back(k, o.str());
  }
  void str(const std::string& k, const std::string& v) {
    std::string e = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') e += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) e += c;
    }
    items.emplace_back(k, e + "\"");
  }
  bool write(const std::string& path) const {
    std::ofstream f(path);
    f << "{\n";
    for (size_t i = 0; i < items.size(); ++i)
      f << "  \"" << items[i].first << "\": " << items[i].second << (i + 1 < items.size() ? ",\n" : "\n");
    f << "}\n";
    return static_cast<bool>(f);
  }
};

// One whole optimisation as a user runs it: build the problem (IK grid), then optimize(); the phases
// are timed from the progress callback (called after the initial swarm and after every iteration).
struct PlanTiming {
  double total = 0, grid = 0, swarm = 0, finish = 0;  // finish: best re-evaluation + verification
  double cpu = 0;                                     // process CPU time of the whole plan
  PlanResult result;
};

PlanTiming plan_once(const PlanOptions& o, ProblemOptions po) {
  PlanTiming t;
  po.ik.threads = o.swarm.threads;  // the grid on as many threads as the swarm (0: all cores, both)
  const double c0 = process_cpu_seconds();
  const auto t0 = Clock::now();
  const Problem P = example::paper_problem(po);
  t.grid = seconds_since(t0);
  Clock::time_point last = Clock::now();
  t.result = optimize(P, o, [&](int, int, double) {
    last = Clock::now();
    return true;
  });
  t.total = seconds_since(t0);
  t.cpu = process_cpu_seconds() - c0;
  t.swarm = std::chrono::duration<double>(last - t0).count() - t.grid;
  t.finish = t.total - t.grid - t.swarm;
  return t;
}

// The paper's rectangle traversed `times` times (about `times` metres, 8 `times` segments).
Path repeated_paper_path(int times) {
  const double pi = 3.14159265358979323846;
  const Path base = example::paper_path();
  std::vector<std::shared_ptr<const Segment>> segments;
  for (int k = 0; k < times; ++k)
    for (const auto& sg : base.segments()) segments.push_back(sg);
  return Path(segments, std::make_shared<ConstantOrientation>(rot_x(pi)));
}

// A long path that never repeats itself: the paper's rectangle (its plane, corners and 0.03 m radius) as
// an inward rectangular spiral of `laps` laps, each inset by 0.5 mm on every side from the one before
// (an open polyline, 4 laps + 1 waypoints; 100 laps end on a 0.2 m x 0.1 m rectangle, 75 m in all).
// Its torque peaks differ from lap to lap, as along any real long path; repeated_paper_path() is the
// worst case of equal peaks in every lap.
Path spiral_paper_path(int laps) {
  const double pi = 3.14159265358979323846, z = -0.05, inset = 5e-4;
  std::vector<Vector3> points;
  for (int k = 0; k < laps; ++k) {
    const double d = k * inset;
    points.push_back({0.2 + d, -0.1 + d, z});
    points.push_back({0.5 - d, -0.1 + d, z});
    points.push_back({0.5 - d, 0.1 - d, z});
    points.push_back({0.2 + d, 0.1 - d, z});
  }
  points.push_back({0.2 + laps * inset, -0.1 + laps * inset, z});
  return Path::from_waypoints(points, 0.03, false, std::make_shared<ConstantOrientation>(rot_x(pi)));
}

// The long paths of the length sweep and --eval-only: `laps` laps of the spiral or of the rectangle.
Path long_path(int laps, bool spiral) { return spiral ? spiral_paper_path(laps) : repeated_paper_path(laps); }

// The paper's ramps (its t_a, t_b and cruise speed v) on a path of length s_e, the cruise lengthened to
// fill it (t_u = s_e / v - t_a - 2 t_b), and the intervals scaled with t_f so that the ramps are sampled
// as densely as at the paper's x.
struct PaperRamps {
  double t_f, t_u, t_a;
  int intervals;
};
PaperRamps paper_ramps(double s_e) {
  const Profile paper(10.498, 8.394, 0.568, example::paper_path().length());
  const double t_a = paper.t_a(), t_b = paper.t_b();
  const double t_u = s_e / paper.sd_max() - t_a - 2.0 * t_b, t_f = t_u + 2.0 * t_a + 4.0 * t_b;
  return {t_f, t_u, t_a, static_cast<int>(std::lround(1000.0 * t_f / paper.t_f()))};
}

// The state the cases share: the settings, the JSON report and the paper's problem (built once).
struct Bench {
  int rounds = 11;
  bool quick = false;
  Report rep;
  const Problem P = example::paper_problem();
  int samples = 0;               // the sampled cruise's samples at the paper's x (the evaluate case sets it)
  volatile double sink = 0;      // keeps the measured calls alive
  std::vector<int> cam_rows;     // the cam case's row counts (--cam-rows; empty: its defaults)
  bool cam_joined_only = false;  // --cam-joined: the joined rows alone (a 100k-row program as given is ~4 GB)
};

constexpr double kPaperX[3] = {10.498, 8.394, 0.568};  // the paper's Table IV solution

// Case "sweep-length": grid and evaluation cost against the path length, on two long paths: the paper's
// rectangle traversed 1, 10, 100 times (8 segments a lap; the worst case of the torque search: the same peak
// in every lap) and the inward spiral of as many laps (spiral_paper_path(): peaks that differ from lap to
// lap). The ramps stay those of the paper's x (t_a, t_b and the cruise speed kept, the cruise lengthened: t_u
// = s_e / v - t_a - 2 t_b) and are sampled as densely as there (the intervals scaled with t_f), so that only
// the cruise grows: in closed form its cost should not.
void sweep_length(Bench& b) {
  const int rounds = b.rounds;
  const bool quick = b.quick;
  Report& rep = b.rep;
  const Profile paper(10.498, 8.394, 0.568, example::paper_path().length());
  const double t_a = paper.t_a(), t_b = paper.t_b(), v = paper.sd_max();
  std::printf(
      "\nsweep: path length (the paper's rectangle traversed 1, 10, 100 times, and an inward spiral of as\n");
  std::printf(
      "many laps, 0.5 mm apart), one evaluation with the paper's ramps (t_a = %.3f s, t_b = %.3f s, cruise\n",
      t_a, t_b);
  std::printf(
      "at %.4f m/s) and a longer cruise, as densely sampled as at the paper's x; swarm setting (medians of\n",
      v);
  std::printf("the thread CPU time)\n");
  std::printf(
      "  path          length  segments    nodes      grid   closed form (samples)   sampled (samples)\n");
  for (const bool spiral : {false, true})
    for (int laps : quick ? std::vector<int>{1} : std::vector<int>{1, 10, 100}) {
      if (spiral && laps == 1) continue;  // the spiral's first lap is the rectangle
      const Path path = long_path(laps, spiral);
      ProblemOptions closed, sampled;
      sampled.cruise = CruiseMode::sampled;
      const auto g0 = Clock::now();
      const Problem C(example::paper_robot(), path, example::paper_seed(), closed);
      const double t_grid = seconds_since(g0);
      const Problem S(example::paper_robot(), path, example::paper_seed(), sampled);
      const PaperRamps r = paper_ramps(C.path_length());
      EvalWorkspace wc(C), ws(S);
      wc.set_peak_refinement(0.6);
      ws.set_peak_refinement(0.6);
      Evaluation ec, es;
      auto closed_form = [&] { C.evaluate(r.t_f, r.t_u, r.t_a, Mode::structured, wc, ec, r.intervals); };
      auto sampled_cruise = [&] { S.evaluate(r.t_f, r.t_u, r.t_a, Mode::structured, ws, es, r.intervals); };
      closed_form();
      sampled_cruise();
      std::vector<double> cpu;
      interleaved(rounds,
                  {{quick ? 2 : 100, closed_form}, {quick ? 1 : std::max(2, 50 / laps), sampled_cruise}},
                  &cpu);
      std::printf("  %-6s %3d  %7.1f m  %8d  %7zu  %7.1f ms  %9.2f us (%5d)   %9.1f us (%6d)\n",
                  spiral ? "spiral" : "laps", laps, C.path_length(), path.num_segments(),
                  C.joint_path().num_nodes(), 1e3 * t_grid, 1e6 * cpu[0], ec.samples, 1e6 * cpu[1],
                  es.samples);
      const std::string key = std::string(spiral ? "sweep_spiral_" : "sweep_length_") + std::to_string(laps);
      rep.num(key + "_m", C.path_length());
      rep.num(key + "_segments", path.num_segments());
      rep.num(key + "_nodes", static_cast<double>(C.joint_path().num_nodes()));
      rep.num(key + "_grid_ms", 1e3 * t_grid);
      rep.num(key + "_closed_form_cpu_us", 1e6 * cpu[0]);
      rep.num(key + "_closed_form_samples", ec.samples);
      rep.num(key + "_sampled_cpu_us", 1e6 * cpu[1]);
      rep.num(key + "_difference_J_e", std::abs(ec.J_e - es.J_e) / es.J_e);
    }
}

// --eval-only: `count` evaluations of one case at the paper's x and nothing else, for a profiler:
//   valgrind --tool=callgrind --toggle-collect='tetraj::Problem::evaluate(*' tetraj_bench --eval-only swarm
// Cases: closed (closed-form cruise, every peak located), swarm (the same as the swarm runs it), sampled,
// sampled-swarm (the sampled cruise), direct. With laps > 1 the rectangle is traversed that many times
// (--spiral: the inward spiral of that many laps) with the paper's ramps and a longer cruise (as in the
// length sweep). Prints the thread CPU time per evaluation; returns 2 for an unknown case.
int eval_only(const std::string& which, int count, int laps, bool spiral) {
  const bool sampled = which.rfind("sampled", 0) == 0;
  const bool swarm = which == "swarm" || which == "sampled-swarm";
  if (!sampled && !swarm && which != "closed" && which != "direct") return 2;
  ProblemOptions po;
  if (sampled) po.cruise = CruiseMode::sampled;
  const Problem P(example::paper_robot(), long_path(laps, spiral), example::paper_seed(), po);
  // One lap of the rectangle: the paper's x itself, at the default sample count.
  const PaperRamps r =
      laps > 1 || spiral ? paper_ramps(P.path_length()) : PaperRamps{10.498, 8.394, 0.568, 0};
  EvalWorkspace ws(P);
  if (swarm) ws.set_peak_refinement(0.6);
  Evaluation e;
  const Mode mode = which == "direct" ? Mode::direct : Mode::structured;
  const double c0 = thread_cpu_seconds();
  for (int k = 0; k < count; ++k) P.evaluate(r.t_f, r.t_u, r.t_a, mode, ws, e, r.intervals);
  std::printf("%s, %d lap(s)%s: %d evaluations, %d samples, J_e = %.12g, %.2f us CPU per evaluation\n",
              which.c_str(), laps, spiral ? " of the spiral" : "", count, e.samples, e.J_e,
              1e6 * (thread_cpu_seconds() - c0) / count);
  return 0;
}

// Seconds per call of each primitive, each call at the next of the grid's joint states: the Eigen chain
// reuses the cos/sin of an unchanged q_i, which one fixed q would time instead of the chain.
struct Primitives {
  double fk, jac, rnea, jac_kdl, rnea_kdl, jdot, ik;
};

Primitives time_primitives(Bench& b) {
  const Problem& P = b.P;
  const JointPath& jp = P.joint_path();
  const std::vector<JointPathNode>& nodes = jp.nodes();
  RobotSolver solver(P.robot());
  const VectorX qd = nodes[nodes.size() / 3].dq, qdd = nodes[nodes.size() / 3].ddq;
  Pose pose;
  Matrix6X J(6, 6);
  VectorX tau(6);
  volatile double& sink = b.sink;
  const int rounds = b.rounds, reps = b.quick ? 10 : 2000;
  size_t k_q = 0;
  auto next_q = [&]() -> const VectorX& {
    k_q = k_q + 1 < nodes.size() ? k_q + 1 : 0;
    return nodes[k_q].q;
  };
  Primitives t{};
  t.fk = per_call(rounds, reps, [&] { sink = sink + solver.fk(next_q()).p(0); });
  t.jac = per_call(rounds, reps, [&] {
    solver.fk_jacobian(next_q(), pose, J);
    sink = sink + J(0, 0);
  });
  t.rnea = per_call(rounds, reps, [&] {
    solver.rnea(next_q(), qd, qdd, tau);
    sink = sink + tau(0);
  });
  t.jac_kdl = per_call(rounds, reps, [&] {
    solver.kdl_fk_jacobian(next_q(), pose, J);
    sink = sink + J(0, 0);
  });
  t.rnea_kdl = per_call(rounds, reps, [&] {
    solver.kdl_rnea(next_q(), qd, qdd, tau);
    sink = sink + tau(0);
  });
  t.jdot = per_call(rounds, reps, [&] { sink = sink + solver.jdot_qdot(next_q(), qd)(0); });
  // IK per node as the grid does it: from the previous node's solution to this node's pose.
  size_t k_ik = 1;
  t.ik = per_call(rounds, reps, [&] {
    const JointPathNode& a = nodes[k_ik - 1];
    const JointPathNode& n = nodes[k_ik];
    const PathSample ps = P.path().eval_on(n.segment, n.s);
    sink = sink + solve_ik(solver, Pose{ps.orientation.R, ps.point.p}, a.q, jp.options()).q(0);
    k_ik = k_ik + 1 < nodes.size() ? k_ik + 1 : 1;
  });
  return t;
}

// Case "primitives": FK, FK + Jacobian and RNEA by the Eigen chain and by KDL's solvers (the reference
// route), J-dot q-dot, and one IK solve per grid node.
void primitives(Bench& b) {
  const Primitives t = time_primitives(b);
  std::printf("\nprimitives                        time/call\n");
  std::printf("  FK (tool pose)                  %8.2f us\n", 1e6 * t.fk);
  std::printf("  FK + Jacobian                   %8.2f us\n", 1e6 * t.jac);
  std::printf("  FK + Jacobian, KDL (reference)  %8.2f us   (%.1f x the Eigen chain's)\n", 1e6 * t.jac_kdl,
              t.jac_kdl / t.jac);
  std::printf("  RNEA (Eigen, link frames)       %8.2f us\n", 1e6 * t.rnea);
  std::printf("  RNEA, KDL ChainIdSolver_RNE     %8.2f us   (%.1f x the Eigen chain's)\n", 1e6 * t.rnea_kdl,
              t.rnea_kdl / t.rnea);
  std::printf("  Jdot qdot (KDL ChainJntToJacDot)%8.2f us\n", 1e6 * t.jdot);
  std::printf("  IK per node (warm-started Newton)%7.2f us\n", 1e6 * t.ik);
  b.rep.num("fk_us", 1e6 * t.fk);
  b.rep.num("jacobian_us", 1e6 * t.jac);
  b.rep.num("jacobian_kdl_us", 1e6 * t.jac_kdl);
  b.rep.num("rnea_kdl_us", 1e6 * t.rnea_kdl);
  b.rep.num("rnea_us", 1e6 * t.rnea);
  b.rep.num("jdot_us", 1e6 * t.jdot);
  b.rep.num("ik_node_us", 1e6 * t.ik);
}

// Case "grid": the `Problem` construction of the paper's example.
void grid(Bench& b) {
  const size_t nodes = b.P.joint_path().num_nodes();
  const double t_grid =
      per_call(b.rounds, 1, [&] { b.sink = b.sink + example::paper_problem().path_length(); });
  std::printf(
      "\njoint path grid (IK, g', g'', sigma_min, a, b, c per node), %zu nodes: %.2f ms (%.2f us/node)\n",
      nodes, 1e3 * t_grid, 1e6 * t_grid / nodes);
  b.rep.num("grid_nodes", static_cast<double>(nodes));
  b.rep.num("grid_ms", 1e3 * t_grid);
}

// Case "evaluate": one evaluation at the paper's x, interleaved: the closed-form cruise and the sampled one
// (the reference), each with every peak located and as the swarm runs it, and direct.
void evaluate(Bench& b) {
  const Problem& P = b.P;
  const auto& x = kPaperX;
  Report& rep = b.rep;
  ProblemOptions sampled_options;
  sampled_options.cruise = CruiseMode::sampled;
  const Problem PS = example::paper_problem(sampled_options);
  EvalWorkspace ws(P), ws_swarm(P), wss(PS), wss_swarm(PS);
  ws_swarm.set_peak_refinement(0.6);
  wss_swarm.set_peak_refinement(0.6);
  Evaluation e, e_swarm, es, es_swarm, e_direct;
  P.evaluate(x[0], x[1], x[2], Mode::structured, ws, e);
  PS.evaluate(x[0], x[1], x[2], Mode::structured, wss, es);
  const int samples = b.samples = es.samples, samples_closed = e.samples;
  const int n_eval = b.quick ? 2 : 400;
  std::vector<double> tc;  // thread CPU time per evaluation
  const auto te = interleaved(
      b.rounds,
      {{n_eval, [&] { P.evaluate(x[0], x[1], x[2], Mode::structured, ws, e); }},
       {n_eval, [&] { P.evaluate(x[0], x[1], x[2], Mode::structured, ws_swarm, e_swarm); }},
       {n_eval / 2, [&] { PS.evaluate(x[0], x[1], x[2], Mode::structured, wss, es); }},
       {n_eval / 2, [&] { PS.evaluate(x[0], x[1], x[2], Mode::structured, wss_swarm, es_swarm); }},
       {1, [&] { P.evaluate(x[0], x[1], x[2], Mode::direct, ws, e_direct); }}},
      &tc);
  std::printf("\nevaluate(x = [%.3f, %.3f, %.3f]), %d samples (closed-form cruise: %d, the ramps)\n", x[0],
              x[1], x[2], samples, samples_closed);
  std::printf("                                           time/eval  CPU time/eval   J_e [N^2 m^2 s]\n");
  std::printf("  structured, closed-form cruise (default)  %9.2f us  %9.2f us    %.12g\n", 1e6 * te[0],
              1e6 * tc[0], e.J_e);
  std::printf("    ... as in the swarm (0.6)               %9.2f us  %9.2f us\n", 1e6 * te[1], 1e6 * tc[1]);
  std::printf("  structured, sampled cruise (reference)    %9.2f us  %9.2f us    %.12g\n", 1e6 * te[2],
              1e6 * tc[2], es.J_e);
  std::printf("    ... as in the swarm (0.6)               %9.2f us  %9.2f us\n", 1e6 * te[3], 1e6 * tc[3]);
  std::printf("  direct (IK + RNEA at every sample)        %9.1f us  %9.1f us    %.12g\n", 1e6 * te[4],
              1e6 * tc[4], e_direct.J_e);
  std::printf("  sampled / closed form %.1f x (swarm %.1f x); direct / closed form %.0f x\n", te[2] / te[0],
              te[3] / te[1], te[4] / te[0]);
  rep.num("samples", samples);
  rep.num("samples_closed_form", samples_closed);
  rep.num("eval_structured_us", 1e6 * te[0]);
  rep.num("eval_structured_swarm_us", 1e6 * te[1]);
  rep.num("eval_sampled_us", 1e6 * te[2]);
  rep.num("eval_sampled_swarm_us", 1e6 * te[3]);
  rep.num("eval_direct_us", 1e6 * te[4]);
  rep.num("ratio_direct_structured", te[4] / te[0]);
  rep.num("ratio_sampled_closed_form", te[2] / te[0]);
  rep.num("eval_structured_cpu_us", 1e6 * tc[0]);
  rep.num("eval_structured_swarm_cpu_us", 1e6 * tc[1]);
  rep.num("eval_sampled_cpu_us", 1e6 * tc[2]);
  rep.num("eval_sampled_swarm_cpu_us", 1e6 * tc[3]);
}

// The optimisation's three rows, round by round: 1 thread, 2 threads, 2 threads with the sampled cruise.
struct Plans {
  PlanOptions o1, o2;
  std::vector<PlanTiming> p1, p2, p2s;
};

Plans run_plans(const Bench& b) {
  Plans p;
  PlanOptions &o1 = p.o1, &o2 = p.o2;
  o1.swarm.threads = 1;
  o2.swarm.threads = 2;
  if (b.quick) {
    o1.swarm.swarm_size = o2.swarm.swarm_size = 8;
    o1.swarm.iterations = o2.swarm.iterations = 4;
  }
  ProblemOptions sampled_options;
  sampled_options.cruise = CruiseMode::sampled;
  for (int r = 0; r < b.rounds; ++r) {
    p.p1.push_back(plan_once(o1, {}));
    p.p2.push_back(plan_once(o2, {}));
    p.p2s.push_back(plan_once(o2, sampled_options));
  }
  return p;
}

// The median over the rounds of one phase's time.
double med(const std::vector<PlanTiming>& v, double PlanTiming::* f) {
  std::vector<double> a;
  for (const PlanTiming& t : v) a.push_back(t.*f);
  return median(a);
}

// Case "optimisation": what a user runs, the `Problem` build and optimize() with Table III (seed 1).
void optimisation(Bench& b) {
  const Plans p = run_plans(b);
  const PlanOptions& o1 = p.o1;
  const std::vector<PlanTiming>&p1 = p.p1, &p2 = p.p2, &p2s = p.p2s;
  Report& rep = b.rep;
  const PsoResult& r1 = p1.back().result.pso;
  const PsoResult& r2 = p2.back().result.pso;
  const bool same = r1.x == r2.x && r1.fitness == r2.fitness;
  std::printf(
      "\noptimisation: Problem build + optimize(), m = %d, N = %d (%d evaluations of %d samples), seed 1\n",
      o1.swarm.swarm_size, o1.swarm.iterations, r1.evaluations, b.samples);
  std::printf(
      "                 wall: total      grid     swarm  best + verification (%dx, direct)   CPU time\n",
      o1.verify_factor);
  for (int k = 0; k < 3; ++k) {
    const auto& v = k == 0 ? p1 : k == 1 ? p2 : p2s;
    static const char* const label[3] = {"1 thread         ", "2 threads        ", "2 threads, sampled"};
    std::printf("  %s %8.1f ms %7.1f ms %7.1f ms %7.1f ms %26.1f ms\n", label[k],
                1e3 * med(v, &PlanTiming::total), 1e3 * med(v, &PlanTiming::grid),
                1e3 * med(v, &PlanTiming::swarm), 1e3 * med(v, &PlanTiming::finish),
                1e3 * med(v, &PlanTiming::cpu));
  }
  const PsoResult& r2s = p2s.back().result.pso;
  std::printf(
      "  sampled cruise (2 threads): x = [%.6f, %.6f, %.6f]; differs from the closed form's by %.1e s\n",
      r2s.x(0), r2s.x(1), r2s.x(2), (r2s.x - r2.x).cwiseAbs().maxCoeff());
  const double speed_total = med(p1, &PlanTiming::total) / med(p2, &PlanTiming::total);
  const double speed_swarm = med(p1, &PlanTiming::swarm) / med(p2, &PlanTiming::swarm);
  std::printf("  speed-up 1 -> 2 threads: total %.2f x, swarm %.2f x\n", speed_total, speed_swarm);
  std::printf("  swarm per evaluation (1 thread): %.2f us\n",
              1e6 * med(p1, &PlanTiming::swarm) / r1.evaluations);
  std::printf("  same result for 1 and 2 threads: %s; x = [%.6f, %.6f, %.6f], feasible %s\n",
              same ? "yes (bit-identical)" : "NO", r1.x(0), r1.x(1), r1.x(2),
              p1.back().result.feasible ? "yes" : "NO");
  rep.num("swarm_size", o1.swarm.swarm_size);
  rep.num("iterations", o1.swarm.iterations);
  rep.num("evaluations", r1.evaluations);
  rep.num("optimize_ms_1_thread", 1e3 * med(p1, &PlanTiming::total));
  rep.num("optimize_ms_2_threads", 1e3 * med(p2, &PlanTiming::total));
  rep.num("swarm_ms_1_thread", 1e3 * med(p1, &PlanTiming::swarm));
  rep.num("swarm_ms_2_threads", 1e3 * med(p2, &PlanTiming::swarm));
  rep.num("verification_ms_1_thread", 1e3 * med(p1, &PlanTiming::finish));
  rep.num("verification_ms_2_threads", 1e3 * med(p2, &PlanTiming::finish));
  rep.num("optimize_cpu_ms_1_thread", 1e3 * med(p1, &PlanTiming::cpu));
  rep.num("optimize_cpu_ms_2_threads", 1e3 * med(p2, &PlanTiming::cpu));
  rep.num("optimize_ms_2_threads_sampled", 1e3 * med(p2s, &PlanTiming::total));
  rep.num("swarm_ms_2_threads_sampled", 1e3 * med(p2s, &PlanTiming::swarm));
  rep.num("optimum_difference_sampled_s", (r2s.x - r2.x).cwiseAbs().maxCoeff());
  rep.num("speedup_total", speed_total);
  rep.num("speedup_swarm", speed_swarm);
  rep.num("deterministic", same ? 1 : 0);
}

// Case "sweep-samples": one structured evaluation at the paper's x (swarm setting) against the intervals.
void sweep_samples(Bench& b) {
  const Problem& P = b.P;
  const auto& x = kPaperX;
  const bool quick = b.quick;
  std::printf("\nsweep: one structured evaluation against the number of samples (swarm setting)\n");
  std::printf("  samples   time/eval   per sample\n");
  for (int K : quick ? std::vector<int>{250, 500} : std::vector<int>{250, 500, 1000, 2000, 4000, 8000}) {
    ProblemOptions po;
    po.samples = K;
    EvalWorkspace w(P);
    w.set_peak_refinement(0.6);
    Evaluation ev;
    P.evaluate(x[0], x[1], x[2], Mode::structured, w, ev, K);
    const double t = per_call(b.rounds, quick ? 2 : std::max(20, 200000 / K),
                              [&] { P.evaluate(x[0], x[1], x[2], Mode::structured, w, ev, K); });
    std::printf("  %7d  %8.1f us  %7.1f ns\n", ev.samples, 1e6 * t, 1e9 * t / ev.samples);
    b.rep.num("sweep_samples_" + std::to_string(K) + "_us", 1e6 * t);
  }
}

// Case "sweep-swarm": the swarm (1 thread) against its size m and iterations N, 1000 samples.
void sweep_swarm(Bench& b) {
  std::printf("\nsweep: the swarm (1 thread) against m x N, 1000 samples\n");
  std::printf("    m     N   evaluations   swarm time   per evaluation\n");
  const std::vector<std::pair<int, int>> sizes =
      b.quick ? std::vector<std::pair<int, int>>{{4, 2}, {8, 2}}
              : std::vector<std::pair<int, int>>{{25, 50}, {50, 50}, {50, 100}, {100, 100}, {100, 200}};
  for (auto [m, N] : sizes) {
    PlanOptions o;
    o.swarm.threads = 1;
    o.swarm.swarm_size = m;
    o.swarm.iterations = N;
    std::vector<double> t;
    int evals = 0;
    for (int r = 0; r < std::max(1, b.rounds / 2); ++r) {
      const PlanTiming pt = plan_once(o, {});
      t.push_back(pt.swarm);
      evals = pt.result.pso.evaluations;
    }
    const double ts = median(t);
    std::printf("  %4d  %4d   %11d   %8.1f ms   %8.1f us\n", m, N, evals, 1e3 * ts, 1e6 * ts / evals);
    b.rep.num("sweep_swarm_" + std::to_string(m) + "x" + std::to_string(N) + "_ms", 1e3 * ts);
  }
}

// The resident set and its high-water mark of this process [kB] (/proc/self/status: VmRSS, VmHWM).
long proc_status_kb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const size_t k = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, k, key) == 0 && line.size() > k && line[k] == ':')
      return std::atol(line.c_str() + k + 1);
  return -1;
}

// Returns freed heap to the system and resets the high-water mark (/proc/self/clear_refs "5"), so that
// VmHWM after a case is that case's peak; false when the kernel does not allow the reset.
// The largest high-water mark seen before a reset [kB] (the whole run's peak is the larger of it and
// the current one).
long& peak_before_reset_kb() {
  static long kb = 0;
  return kb;
}

bool reset_peak_rss() {
  peak_before_reset_kb() = std::max(peak_before_reset_kb(), proc_status_kb("VmHWM"));
  malloc_trim(0);
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  f.close();
  return static_cast<bool>(f);
}

// A raster CAM program as a pose table: zig-zag passes along x over 0.3 m at 1 mm steps (301 rows a pass),
// `passes` passes spread evenly over 0.3 m in y, on the paper's plane z = -0.05 m with its tool
// orientation RotX(pi), so that the paper robot reaches it (x 0.2 ... 0.5 m, y -0.15 ... 0.15 m).
PoseTable raster_poses(int passes) {
  const double pi = 3.14159265358979323846;
  PoseTable t;
  t.source = "the raster";
  const int per_pass = 301;
  const double pitch = passes > 1 ? 0.3 / (passes - 1) : 0.0;
  for (int k = 0; k < passes; ++k)
    for (int j = 0; j < per_pass; ++j) {
      PoseRow r;
      const int i = k % 2 ? per_pass - 1 - j : j;
      r.pose.R = rot_x(pi);
      r.pose.p = Vector3(0.2 + 1e-3 * i, -0.15 + pitch * k, -0.05);
      r.line = static_cast<int>(t.rows.size()) + 1;
      t.rows.push_back(std::move(r));
    }
  return t;
}

// One CAM-scale plan: the raster's path (corners rounded with 0.4 mm arcs; with `join`, each pass one line),
// its Problem, optimize() with
// a 40 x 60 swarm on 2 threads, by phase, and the peak resident memory above what the process held before.
struct CamRun {
  int rows = 0, segments = 0;
  size_t nodes = 0;
  double setup = 0, swarm = 0, finish = 0, total = 0, eval = 0;  // [s]; eval: one swarm evaluation
  double cpu = 0;                                                // process CPU time of the plan [s]
  double peak_mb = 0, kb_per_row = 0;
  // Resident memory each structure added as it was built [MB] (VmRSS after it less before it), and
  // the grid's own tables (nodes x (7 n + 3) doubles and an int: JointPath's interpolation table, q, g',
  // g'', a, b, c, g''' a node, and each node's s, sigma_min, residual, segment).
  double table_mb = 0, path_mb = 0, problem_mb = 0, grid_mb = 0;
  PlanResult result;
};

CamRun cam_plan(int passes, bool join, bool quick) {
  CamRun c;
  const bool reset = reset_peak_rss();
  const long base_kb = proc_status_kb("VmRSS");
  const double c0 = process_cpu_seconds();
  const auto t0 = Clock::now();
  PlanOptions o;
  o.swarm.threads = 2;
  o.swarm.swarm_size = quick ? 8 : 40;
  o.swarm.iterations = quick ? 4 : 60;
  {
    const PoseTable table = raster_poses(passes);
    c.rows = static_cast<int>(table.rows.size());
    const long table_kb = proc_status_kb("VmRSS");
    const Path path = path_from_poses(table, 4e-4, {}, join);
    const long path_kb = proc_status_kb("VmRSS");
    ProblemOptions po;
    po.ik.threads = 2;
    const Problem P(example::paper_robot(), path, example::paper_seed(), po);
    const long problem_kb = proc_status_kb("VmRSS");
    c.table_mb = (table_kb - base_kb) / 1024.0;
    c.path_mb = (path_kb - table_kb) / 1024.0;
    c.problem_mb = (problem_kb - path_kb) / 1024.0;
    c.nodes = P.joint_path().num_nodes();
    const int n = P.robot().dof();
    c.grid_mb = static_cast<double>(c.nodes) * (8.0 * (7 * n + 3) + 4.0) / (1024.0 * 1024.0);
    c.segments = P.path().num_segments();
    c.setup = seconds_since(t0);
    o.box.t_max = std::max(20.0, P.path_length() / 0.005);  // down to 5 mm/s on average
    Clock::time_point last = Clock::now();
    c.result = optimize(P, o, [&](int, int, double) {
      last = Clock::now();
      return true;
    });
    c.total = seconds_since(t0);
    c.cpu = process_cpu_seconds() - c0;
    c.swarm = std::chrono::duration<double>(last - t0).count() - c.setup;
    c.finish = c.total - c.setup - c.swarm;
    EvalWorkspace ws(P);
    ws.set_peak_refinement(0.6);
    Evaluation e;
    const Eigen::VectorXd& x = c.result.pso.x;
    c.eval = per_call(quick ? 1 : 5, quick ? 2 : 200,
                      [&] { P.evaluate(x(0), x(1), x(2), Mode::structured, ws, e); });
  }
  const long peak_kb = reset ? proc_status_kb("VmHWM") : peak_rss_kb();
  c.peak_mb = peak_kb / 1024.0;
  c.kb_per_row = static_cast<double>(peak_kb - base_kb) / c.rows;
  return c;
}

// Case "cam": the raster CAM program at ~2k and ~20k rows (--cam-rows: that many instead), planned as a
// user plans a pose file: set-up (the pose table, the path, the Problem: IK grid and tables), the swarm,
// the best x's re-evaluation + the direct verification; the peak memory and the memory per row.
void cam(Bench& b) {
  std::vector<int> rows = b.cam_rows;
  if (rows.empty()) rows = b.quick ? std::vector<int>{602} : std::vector<int>{2107, 20167};
  std::printf(
      "\ncam: a raster of pose rows (zig-zag over 0.3 x 0.3 m at 1 mm steps, 0.4 mm corner arcs), the "
      "paper\n");
  std::printf(
      "robot, optimize() with a 40 x 60 swarm on 2 threads; each row count with the rows as given (one "
      "segment\n");
  std::printf(
      "a row) and joined (path_from_poses(join_collinear): one line a pass); peak memory above the "
      "process's\n");
  std::printf(
      "    rows  rows as  segments    nodes   set-up    swarm   verif.    total  peak RSS  per row  "
      "set-up/row  1 eval\n");
  for (int r : rows)
    for (const bool join : {false, true}) {
      if (!join && b.cam_joined_only) continue;
      const int passes = std::max(2, static_cast<int>(std::lround(r / 301.0)));
      const CamRun c = cam_plan(passes, join, b.quick);
      std::printf(
          "  %6d  %-7s  %8d  %7zu  %6.2f s %6.2f s %6.2f s %6.2f s  %6.0f MB  %5.1f kB  %7.1f us  %6.1f us\n",
          c.rows, join ? "joined" : "given", c.segments, c.nodes, c.setup, c.swarm, c.finish, c.total,
          c.peak_mb, c.kb_per_row, 1e6 * c.setup / c.rows, 1e6 * c.eval);
      std::printf("          x = [%.6f, %.6f, %.6f], J = %.9g, feasible %s; CPU time %.2f s\n",
                  c.result.pso.x(0), c.result.pso.x(1), c.result.pso.x(2), c.result.best.J,
                  c.result.feasible ? "yes" : "no", c.cpu);
      std::printf(
          "          memory added: pose table %.1f MB, path %.1f MB, Problem %.1f MB (of it the grid's "
          "tables %.1f MB,\n          %.0f B a node; the rest the coefficient and cruise tables)\n",
          c.table_mb, c.path_mb, c.problem_mb, c.grid_mb, 1024.0 * 1024.0 * c.grid_mb / c.nodes);
      const std::string key = "cam_" + std::to_string(c.rows) + (join ? "_joined_" : "_");
      b.rep.num(key + "segments", c.segments);
      b.rep.num(key + "nodes", static_cast<double>(c.nodes));
      b.rep.num(key + "setup_s", c.setup);
      b.rep.num(key + "swarm_s", c.swarm);
      b.rep.num(key + "verification_s", c.finish);
      b.rep.num(key + "total_s", c.total);
      b.rep.num(key + "cpu_s", c.cpu);
      b.rep.num(key + "peak_mb", c.peak_mb);
      b.rep.num(key + "kb_per_row", c.kb_per_row);
      b.rep.num(key + "pose_table_mb", c.table_mb);
      b.rep.num(key + "path_mb", c.path_mb);
      b.rep.num(key + "problem_mb", c.problem_mb);
      b.rep.num(key + "grid_mb", c.grid_mb);
      b.rep.num(key + "eval_us", 1e6 * c.eval);
    }
}

// The benchmark: its cases in the order they run and print. --no-sweep skips the sweeps.
struct Case {
  const char* name;
  const char* description;
  bool sweep;
  void (*run)(Bench&);
};

const Case kCases[] = {
    {"primitives", "FK, FK + Jacobian and RNEA (Eigen chain, KDL), Jdot qdot, IK per grid node", false,
     primitives},
    {"grid", "Problem construction: IK, g', g'', sigma_min, a, b, c per node, the cruise table", false, grid},
    {"evaluate", "one evaluation at the paper's x: closed-form and sampled cruise, direct", false, evaluate},
    {"optimisation", "Problem build + optimize(), Table III, on 1 and 2 threads (and sampled)", false,
     optimisation},
    {"sweep-samples", "one structured evaluation against the number of samples", true, sweep_samples},
    {"sweep-length", "grid and one evaluation against the path length (rectangle laps, spiral)", true,
     sweep_length},
    {"sweep-swarm", "the swarm (1 thread) against m x N", true, sweep_swarm},
    {"cam", "a raster CAM program of ~2k and ~20k pose rows: phases, peak memory, memory per row", true, cam},
};

// The command line.
struct Args {
  int rounds = 11;
  bool quick = false, sweep = true, list = false;
  std::string json, only;          // only: the --eval-only case
  std::vector<std::string> cases;  // --only: these cases alone
  std::vector<int> cam_rows;       // --cam-rows
  bool cam_joined_only = false;    // --cam-joined
  int count = 1000, laps = 1;
  bool spiral = false;
  int plan_threads = 0;  // --plan-only T
};

// The flags into `a`; false for an unknown flag or one without its value.
bool parse_args(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const bool value = i + 1 < argc;  // the flag has an argument after it
    if (!std::strcmp(argv[i], "--rounds") && value) {
      a.rounds = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--json") && value) {
      a.json = argv[++i];
    } else if (!std::strcmp(argv[i], "--quick")) {
      a.quick = true;
    } else if (!std::strcmp(argv[i], "--no-sweep")) {
      a.sweep = false;
    } else if (!std::strcmp(argv[i], "--list")) {
      a.list = true;
    } else if (!std::strcmp(argv[i], "--eval-only") && value) {
      a.only = argv[++i];
    } else if (!std::strcmp(argv[i], "--count") && value) {
      a.count = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--laps") && value) {
      a.laps = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--cam-rows") && value) {
      a.cam_rows.push_back(std::max(602, std::atoi(argv[++i])));
    } else if (!std::strcmp(argv[i], "--cam-joined")) {
      a.cam_joined_only = true;
    } else if (!std::strcmp(argv[i], "--only") && value) {
      a.cases.push_back(argv[++i]);
    } else if (!std::strcmp(argv[i], "--spiral")) {
      a.spiral = true;
    } else if (!std::strcmp(argv[i], "--plan-only") && value) {
      a.plan_threads = std::max(1, std::atoi(argv[++i]));
    } else {
      return false;
    }
  }
  return true;
}

// The run's first lines and the machine in the report.
void header(Bench& b) {
  std::printf("tetraj %s benchmark: the paper example (Tables I-III), medians of %d round(s)%s\n",
              TETRAJ_VERSION, b.rounds, b.quick ? " [--quick: a smoke run, the figures mean nothing]" : "");
  std::printf("machine: %s, %u hardware threads; sweep kernel: %s\n", cpu_model().c_str(),
              std::thread::hardware_concurrency(), detail::sweep_kernel_isa());
  b.rep.str("version", TETRAJ_VERSION);
  b.rep.str("cpu", cpu_model());
  b.rep.num("hardware_threads", std::thread::hardware_concurrency());
  b.rep.str("kernel_isa", detail::sweep_kernel_isa());
  b.rep.num("rounds", b.rounds);
  b.rep.num("quick", b.quick ? 1 : 0);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse_args(argc, argv, a)) {
    std::fprintf(stderr,
                 "usage: %s [--rounds N] [--json FILE] [--quick] [--no-sweep] [--only CASE] [--cam-rows R] "
                 "[--cam-joined] [--list] | --plan-only T | "
                 "--eval-only "
                 "closed|swarm|sampled|sampled-swarm|direct [--count K] [--laps L] [--spiral]\n",
                 argv[0]);
    return 2;
  }
  if (a.list) {
    for (const Case& c : kCases)
      std::printf("%-14s %s%s\n", c.name, c.description, c.sweep ? " (a sweep)" : "");
    return 0;
  }
  if (a.plan_threads > 0) {  // one plan of the optimisation case, for a profiler
    PlanOptions o;
    o.swarm.threads = a.plan_threads;
    const PlanTiming t = plan_once(o, {});
    std::printf(
        "one plan, %d thread(s): grid %.2f ms, swarm %.2f ms, finish %.2f ms, total %.2f ms (CPU %.2f ms); "
        "x = [%.6f, %.6f, %.6f], fitness %.17g\n",
        a.plan_threads, 1e3 * t.grid, 1e3 * t.swarm, 1e3 * t.finish, 1e3 * t.total, 1e3 * t.cpu,
        t.result.pso.x(0), t.result.pso.x(1), t.result.pso.x(2), t.result.pso.fitness);
    return 0;
  }
  if (!a.only.empty()) {
    const int rc = eval_only(a.only, a.count, a.laps, a.spiral);
    if (rc) std::fprintf(stderr, "tetraj_bench: unknown --eval-only case \"%s\"\n", a.only.c_str());
    return rc;
  }
  Bench b{a.quick ? 1 : a.rounds, a.quick};
  b.cam_rows = a.cam_rows;
  b.cam_joined_only = a.cam_joined_only;
  header(b);
  for (const Case& c : kCases)
    if (a.cases.empty() ? a.sweep || !c.sweep
                        : std::find(a.cases.begin(), a.cases.end(), c.name) != a.cases.end())
      c.run(b);
  const long rss = std::max(peak_rss_kb(), peak_before_reset_kb());
  std::printf("\npeak memory (max RSS of this process): %.1f MB\n", rss / 1024.0);
  b.rep.num("peak_rss_mb", rss / 1024.0);
  if (!a.json.empty()) {
    if (!b.rep.write(a.json)) {
      std::fprintf(stderr, "tetraj_bench: cannot write %s\n", a.json.c_str());
      return 1;
    }
    std::printf("wrote %s\n", a.json.c_str());
  }
  return b.sink == 12345.678 ? 3 : 0;  // keeps the measured calls alive
}
