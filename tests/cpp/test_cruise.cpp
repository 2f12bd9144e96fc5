// The closed-form cruise (ProblemOptions::cruise = "closed_form") against the sampled structured
// evaluation (cruise = "sampled", the reference) run densely: the same ramps, the cruise's J_e and
// maxima from the exact integrals and maxima of the interpolated grid instead of samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "../../cpp/src/eval_detail.hpp"
#include "../../cpp/src/kernel_tables.hpp"
#include "../../cpp/src/structured_formula.hpp"
#include "../../cpp/src/thread_pool.hpp"
#include "../../examples/paper_problem.hpp"

using namespace tetraj;

namespace {

Problem with_cruise(const char* cruise, const RobotModel& robot = example::paper_robot(),
                    const Path& path = example::paper_path()) {
  ProblemOptions o;
  o.cruise = from_string<CruiseMode>(cruise);
  return Problem(robot, path, example::paper_seed(), o);
}

// The paper's rectangle traversed `laps` times (8 segments a lap).
Path laps_of_the_paper_path(int laps) {
  const Path base = example::paper_path();
  std::vector<std::shared_ptr<const Segment>> segments;
  for (int k = 0; k < laps; ++k)
    for (const auto& sg : base.segments()) segments.push_back(sg);
  return Path(segments, std::make_shared<ConstantOrientation>(rot_x(3.14159265358979323846)));
}

// J_e to `j_tol` relative, every maximum to `max_tol` relative; quantities at round-off level (below
// 1e-9 of their limit, never located: peaks.cpp) to 1e-9 of the limit absolute.
void expect_same(const Evaluation& a, const Evaluation& b, const VectorX& limits, double j_tol,
                 double max_tol, const std::string& where) {
  EXPECT_LE(std::abs(a.J_e - b.J_e), j_tol * std::abs(b.J_e))
      << where << ": J_e " << a.J_e << " vs " << b.J_e;
  const Eigen::Index n = a.max_abs.cols();
  for (Eigen::Index r = 0; r < a.max_abs.rows(); ++r)
    for (Eigen::Index i = 0; i < n; ++i) {
      const double x = a.max_abs(r, i), y = b.max_abs(r, i), lim = limits(r * n + i);
      const double tol = y < 1e-9 * lim ? 1e-9 * lim : max_tol * y;
      EXPECT_LE(std::abs(x - y), tol)
          << where << ": quantity " << r << " joint " << i << ": " << x << " vs " << y;
    }
  EXPECT_EQ(a.feasible, b.feasible) << where;
}

// Random x = [t_f, t_u, t_a] with t_b > 0: from far too fast (infeasible) to slow (feasible).
std::vector<std::array<double, 3>> random_timings(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> tf(6.0, 20.0), share(0.02, 0.9), split(0.05, 0.95);
  std::vector<std::array<double, 3>> xs;
  for (int k = 0; k < count; ++k) {
    const double t_f = tf(rng), t_u = share(rng) * t_f;
    xs.push_back({t_f, t_u, split(rng) * (t_f - t_u) / 2.0});  // t_b = (t_f - t_u - 2 t_a) / 4 > 0
  }
  return xs;
}

// The swarm's cutoff (peaks located only from a share of the limit) at its sharpest: with the share just
// below a torque's own reference ratio, that torque's maximum must still be located exactly (the
// cruise's search may skip only what provably stays below the cutoff). `ref`: the dense sampled
// evaluation, every peak located.
void expect_torque_found_at_cutoff(const Problem& C, const double x[3], int samples, const Evaluation& ref,
                                   const std::string& where) {
  EvalWorkspace w(C);
  Evaluation c;
  for (int i = 0; i < ref.max_abs.cols(); ++i) {
    if (ref.ratio(0, i) < 1e-9) continue;  // round-off level: never located (see expect_same)
    w.set_peak_refinement(std::min(1.0, 0.999 * ref.ratio(0, i)));
    C.evaluate(x[0], x[1], x[2], Mode::structured, w, c, samples);
    EXPECT_NEAR(c.max_abs(0, i), ref.max_abs(0, i), 1e-8 * ref.max_abs(0, i))
        << where << ": joint " << i << " with the cutoff at " << 0.999 * ref.ratio(0, i) << " of its limit";
  }
}

}  // namespace

TEST(Cruise, OptionIsCheckedByTheCore) {
  try {
    from_string<CruiseMode>("exact");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ProblemOptions.cruise: expected one of closed_form, sampled, got 'exact'");
  }
  EXPECT_STREQ(to_string(CruiseMode::sampled), "sampled");
  EXPECT_EQ(from_string<CruiseMode>("closed_form"), CruiseMode::closed_form);
  ProblemOptions o;
  o.cruise = static_cast<CruiseMode>(7);  // not a value of the table
  try {
    example::paper_problem(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ProblemOptions.cruise");
  }
}

// At the paper's x, 100,000 samples: the cruise's quadrature is the only difference (the ramps are
// sampled alike: Gauss-Lobatto against Simpson, both far below round-off there). At the default 1000 the
// closed form (Gauss-Lobatto on the ramps at a quarter of the density, 79 samples) errs less against the
// dense reference than the sampled evaluation (Simpson, 1028 samples) does (measured: 1.0e-11 against
// 7.4e-11 relative), so
// the two differ by less than twice the sampled evaluation's own quadrature error.
TEST(Cruise, ClosedFormMatchesTheDenselySampledCruiseAtThePapersX) {
  const Problem C = with_cruise("closed_form"), S = with_cruise("sampled");
  const Evaluation c = C.evaluate(10.498, 8.394, 0.568, Mode::structured, 100000);
  const Evaluation s = S.evaluate(10.498, 8.394, 0.568, Mode::structured, 100000);
  expect_same(c, s, S.limits(), 1e-9, 1e-8, "paper x, 1e5 samples");
  EXPECT_LT(c.samples, s.samples / 4);  // the cruise (80 % of the time) holds no samples
  const Evaluation c1 = C.evaluate(10.498, 8.394, 0.568), s1 = S.evaluate(10.498, 8.394, 0.568);
  // the ramps' 7 pieces (phase 4 split where the path's last arc ends): 18 Gauss-Lobatto panels of 4
  // samples, and each piece's end: 79 samples
  EXPECT_EQ(c1.samples, 79);
  const double own_error = std::abs(s1.J_e - s.J_e);  // the sampled mode's quadrature error at 1000
  EXPECT_GT(own_error, 0.0);
  EXPECT_LT(std::abs(c1.J_e - s.J_e), 0.5 * own_error);
  EXPECT_LE(std::abs(c1.J_e - s1.J_e), 2.0 * own_error);
  expect_same(c1, s1, S.limits(), 1e-9, 1e-8, "paper x, 1000 samples");
  EXPECT_EQ(c1.binding.quantity, s1.binding.quantity);
  EXPECT_EQ(c1.binding.joint, s1.binding.joint);
}

// 1000 random feasible and infeasible x, both at 10,000 samples (the sampled cruise's quadrature
// error is then ~1e-13 for J_e and its located peaks ~1e-11: far inside the tolerances), every
// reported quantity located (and, for the first 100, each torque with the cutoff just below its own
// ratio); then as the swarm evaluates (peaks located only from 0.6 of the limit): the same fitness and
// feasibility.
TEST(Cruise, ClosedFormMatchesTheSampledCruiseAtRandomX) {
  const Problem C = with_cruise("closed_form"), S = with_cruise("sampled");
  EvalWorkspace wc(C), ws(S), swarm_c(C), swarm_s(S);
  swarm_c.set_peak_refinement(0.6);
  swarm_s.set_peak_refinement(0.6);
  Evaluation c, s;
  int feasible = 0;
  const std::vector<std::array<double, 3>> xs_all = random_timings(1000, 12);
  for (const auto& x : xs_all) {
    const std::string where =
        "x = [" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) + "]";
    C.evaluate(x[0], x[1], x[2], Mode::structured, wc, c, 10000);
    S.evaluate(x[0], x[1], x[2], Mode::structured, ws, s, 10000);
    expect_same(c, s, S.limits(), 1e-9, 1e-8, where);
    const double xs[3] = {x[0], x[1], x[2]};
    if (&x - &xs_all[0] < 100) expect_torque_found_at_cutoff(C, xs, 10000, s, where);
    feasible += s.feasible;
    C.evaluate(x[0], x[1], x[2], Mode::structured, swarm_c, c);
    S.evaluate(x[0], x[1], x[2], Mode::structured, swarm_s, s);
    EXPECT_NEAR(c.fitness, s.fitness, 1e-8 * s.fitness) << where << " (swarm setting)";
    EXPECT_EQ(c.feasible, s.feasible) << where << " (swarm setting)";
    if (HasFailure()) break;
  }
  EXPECT_GT(feasible, 100);
  EXPECT_LT(feasible, 900);
}

// At the default 1000 intervals, every peak located, over 400 random x: the closed form (Gauss-Lobatto on
// the ramps at a quarter of the density) against the sampled evaluation at 20,000 (the reference, its own
// errors ~1e-13), and beside the sampled evaluation at 1000 (Simpson at the full density). Measured: J_e
// errs 1.3e-11 relative at the median and at most 5.2e-10 (Simpson 1.4e-10 and 3.6e-9), below Simpson's
// error at 373 of the 400 x; the maxima above 1e-9 of their limit err at most 3.4e-12 relative (Simpson
// 6.4e-13). (Boole on half the density, before: 1.7e-11, 5.3e-10, 371 of 400.)
TEST(Cruise, ClosedFormAtTheDefaultDensityIsAsAccurateAsTheSampledOne) {
  const Problem C = with_cruise("closed_form"), S = with_cruise("sampled");
  EvalWorkspace wc(C), ws(S), wr(S);
  Evaluation c, s, ref;
  std::vector<double> err_c, err_s;
  for (const auto& x : random_timings(400, 21)) {
    const std::string where =
        "x = [" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) + "]";
    S.evaluate(x[0], x[1], x[2], Mode::structured, wr, ref, 20000);
    C.evaluate(x[0], x[1], x[2], Mode::structured, wc, c);
    S.evaluate(x[0], x[1], x[2], Mode::structured, ws, s);
    expect_same(c, ref, S.limits(), 3e-9, 1e-9, where + " (closed form)");
    expect_same(s, ref, S.limits(), 1e-8, 1e-9, where + " (sampled)");
    err_c.push_back(std::abs(c.J_e / ref.J_e - 1.0));
    err_s.push_back(std::abs(s.J_e / ref.J_e - 1.0));
    if (HasFailure()) break;
  }
  int better = 0;
  for (std::size_t k = 0; k < err_c.size(); ++k) better += err_c[k] < err_s[k];
  EXPECT_GT(better, 0.8 * static_cast<double>(err_c.size()));
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  EXPECT_LT(median(err_c), 0.3 * median(err_s));
  EXPECT_LT(median(err_c), 1e-10);
}

// The rectangles of bench/bench_batch.py (corner radius 0.02-0.05 m, 0.25-0.35 x 0.2-0.3 m; its problems
// every third, with 45, 37 and 74 at the x where each went wrong), 20 random x each: the closed form at the
// default density against the sampled evaluation at 20,000, every peak located. Peaks 26-63 ms into a phase,
// between the ramps' Gauss-Lobatto nodes, once came out up to 1e-3 low (the parabola through the samples fell
// short of the 1e-3 window; the refinement lost a bound of its bracket, or crept up one side of it:
// peaks.cpp). Measured over 3000 such pairs: 2.5e-11 at worst (Boole at half the density, before: 2.5e-9).
TEST(Cruise, ClosedFormLocatesThePeaksOnOtherRectangles) {
  const double pi = 3.14159265358979323846;
  // Where each of the three went wrong: bench_batch's swarm ended on the first (its verification refused
  // the plan); the other two came from a scan of 1500 random pairs.
  const std::map<int, std::array<double, 3>> found = {
      {45, {10.169236612177235, 7.981269098762941, 1.0928897729504397}},
      {37, {6.412656141648273, 5.483111598155264, 0.11154493010707936}},
      {74, {18.582819893816968, 16.067597518447535, 0.14459317503431318}}};
  std::vector<int> rectangles = {37, 74};
  for (int k = 0; k < 100; k += 3) rectangles.push_back(k);
  for (int k : rectangles) {
    const double u = std::fmod(k * 0.618034, 1.0), w = std::fmod(k * 0.414214, 1.0);
    const double x0 = 0.2, y0 = -0.1 - 0.05 * w, x1 = 0.45 + 0.1 * u, y1 = 0.1 + 0.05 * w;
    const Path path =
        Path::rounded_polygon({{x0, y0, -0.05}, {x1, y0, -0.05}, {x1, y1, -0.05}, {x0, y1, -0.05}},
                              0.02 + 0.03 * u, true, std::make_shared<ConstantOrientation>(rot_x(pi)));
    const Problem C = with_cruise("closed_form", example::paper_robot(), path),
                  S = with_cruise("sampled", example::paper_robot(), path);
    EvalWorkspace wc(C), wr(S);
    Evaluation c, ref;
    std::vector<std::array<double, 3>> xs = random_timings(20, 100 + static_cast<unsigned>(k));
    if (found.count(k)) xs.push_back(found.at(k));
    for (const auto& x : xs) {
      const std::string where = "rectangle " + std::to_string(k) + ", x = [" + std::to_string(x[0]) + ", " +
                                std::to_string(x[1]) + ", " + std::to_string(x[2]) + "]";
      S.evaluate(x[0], x[1], x[2], Mode::structured, wr, ref, 20000);
      C.evaluate(x[0], x[1], x[2], Mode::structured, wc, c);
      expect_same(c, ref, S.limits(), 3e-9, 1e-9, where);
    }
    if (HasFailure()) break;
  }
}

// Short transitions (t_b of 10 to 60 ms, as the weld seam's 50 ms): a peak often sits just inside a
// switching time, in the first or last interval of a piece, where the ramps' coarse nodes can hide it
// from the end triple (peaks.cpp, probe_end), or where the peak is not parabolic at the scale of the
// first bracket (refine_bracket halves it). Closed form at the default density against the sampled
// evaluation at 20,000, every peak located.
TEST(Cruise, ClosedFormFindsPeaksNextToShortTransitions) {
  const Problem C = with_cruise("closed_form"), S = with_cruise("sampled");
  EvalWorkspace wc(C), wr(S);
  Evaluation c, ref;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> tf(6.0, 20.0), share(0.5, 0.9), tb(0.01, 0.06);
  for (int k = 0; k < 400; ++k) {
    const double t_f = tf(rng), t_u = share(rng) * t_f, t_b = tb(rng);
    const double t_a = 0.5 * (t_f - t_u) - 2.0 * t_b;  // t_b = (t_f - t_u - 2 t_a) / 4
    const std::string where =
        "x = [" + std::to_string(t_f) + ", " + std::to_string(t_u) + ", " + std::to_string(t_a) + "]";
    S.evaluate(t_f, t_u, t_a, Mode::structured, wr, ref, 20000);
    C.evaluate(t_f, t_u, t_a, Mode::structured, wc, c);
    expect_same(c, ref, S.limits(), 3e-9, 1e-9, where);
    if (HasFailure()) break;
  }
}

// With a joint jerk limit the cruise's qddd = g''' v^3 comes from the table too.
TEST(Cruise, ClosedFormMatchesWithAJerkLimit) {
  RobotSpec spec = example::paper_spec();
  for (JointLimits& j : spec.joints) j.jerk_max = 5.0;
  const RobotModel robot(spec);
  const Problem C = with_cruise("closed_form", robot), S = with_cruise("sampled", robot);
  ASSERT_EQ(C.quantities(), 4);
  for (const auto& x : random_timings(20, 7)) {
    const Evaluation c = C.evaluate(x[0], x[1], x[2], Mode::structured, 20000);
    const Evaluation s = S.evaluate(x[0], x[1], x[2], Mode::structured, 20000);
    expect_same(c, s, S.limits(), 1e-9, 1e-8, "jerk limit, x = " + std::to_string(x[0]));
  }
}

// A cruise over many segments and blocks (10 laps: 80 segments, ~600 blocks of the torque search):
// the block tables' range queries and the best-first torque search against the densely sampled cruise
// (100,000 samples over ~10 m, the paper's density x 10), every peak located, and as the swarm evaluates.
TEST(Cruise, ClosedFormMatchesOnALongPathOfManySegments) {
  const Path path = laps_of_the_paper_path(10);
  const Problem C = with_cruise("closed_form", example::paper_robot(), path);
  const Problem S = with_cruise("sampled", example::paper_robot(), path);
  ASSERT_EQ(C.path().num_segments(), 80);
  const double f = C.path_length() / example::paper_path().length();
  EvalWorkspace swarm_c(C), swarm_s(S);
  swarm_c.set_peak_refinement(0.6);
  swarm_s.set_peak_refinement(0.6);
  Evaluation c, s;
  int feasible = 0;
  for (const auto& x0 : random_timings(12, 5)) {
    const double x[3] = {x0[0] * f, x0[1] * f, x0[2] * f};
    const std::string where = "10 laps, x = [" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " +
                              std::to_string(x[2]) + "]";
    c = C.evaluate(x[0], x[1], x[2], Mode::structured, 100000);
    s = S.evaluate(x[0], x[1], x[2], Mode::structured, 100000);
    expect_same(c, s, S.limits(), 1e-9, 1e-8, where);
    expect_torque_found_at_cutoff(C, x, 100000, s, where);
    feasible += s.feasible;
    C.evaluate(x[0], x[1], x[2], Mode::structured, swarm_c, c, 10000);
    S.evaluate(x[0], x[1], x[2], Mode::structured, swarm_s, s, 10000);
    EXPECT_NEAR(c.fitness, s.fitness, 1e-8 * s.fitness) << where << " (swarm setting)";
    EXPECT_EQ(c.feasible, s.feasible) << where << " (swarm setting)";
    if (HasFailure()) break;
  }
  EXPECT_GT(feasible, 0);
  EXPECT_LT(feasible, 12);
}

// With gravity reversed the torques' maxima are on the positive side (tau = b v^2 + c + mu g' v at its
// highest rather than its lowest): the other half of the torque bounds, against the dense sampled
// cruise and with the cutoff just below each torque's ratio.
TEST(Cruise, ClosedFormMatchesWithGravityReversed) {
  RobotSpec spec = example::paper_spec();
  spec.gravity = Vector3(0.0, 0.0, 9.81);
  const RobotModel robot(spec);
  const Problem C = with_cruise("closed_form", robot), S = with_cruise("sampled", robot);
  for (const auto& x0 : random_timings(20, 9)) {
    const double x[3] = {x0[0], x0[1], x0[2]};
    const std::string where = "gravity +z, x = [" + std::to_string(x[0]) + ", " + std::to_string(x[1]) +
                              ", " + std::to_string(x[2]) + "]";
    const Evaluation c = C.evaluate(x[0], x[1], x[2], Mode::structured, 100000);
    const Evaluation s = S.evaluate(x[0], x[1], x[2], Mode::structured, 100000);
    expect_same(c, s, S.limits(), 1e-9, 1e-8, where);
    expect_torque_found_at_cutoff(C, x, 100000, s, where);
    if (HasFailure()) break;
  }
}

// Ramps of a few milliseconds: the cruise runs from the path's first block of the tables to its last
// (every block's cubics, maxima and integrals in the closed form), against the densely sampled cruise,
// every peak located and at the swarm's cutoff.
TEST(Cruise, ClosedFormCoversThePathFromEndToEnd) {
  const Problem C = with_cruise("closed_form"), S = with_cruise("sampled");
  const double t_a = 0.005, t_b = 0.01, t_f = 10.5;
  const double x[3] = {t_f, t_f - 2.0 * t_a - 4.0 * t_b, t_a};
  const Evaluation c = C.evaluate(x[0], x[1], x[2], Mode::structured, 100000);
  const Evaluation s = S.evaluate(x[0], x[1], x[2], Mode::structured, 100000);
  ASSERT_LT(c.sd_max * (t_a + 2.0 * t_b), 0.01 * C.path_length());  // ramps over < 1 % of the path
  expect_same(c, s, S.limits(), 1e-9, 1e-8, "short ramps");
  expect_torque_found_at_cutoff(C, x, 100000, s, "short ramps");
}

// The rules against closed-form integrals of t^k on [0, T]: Gauss-Lobatto (its nodes written out here,
// 0, (1 -+ sqrt(3/7)) / 2, 1/2 of each panel) exact to degree 7 and Simpson (equal steps) to degree 3 on
// any admissible count, and each fails one degree higher (so that a swapped or wrong weight is seen);
// the sample times of a Gauss-Lobatto piece are those nodes.
TEST(Quadrature, LobattoIsExactToDegree7AndSimpsonToDegree3) {
  using detail::QuadratureWeights;
  const double T = 0.73, r = std::sqrt(3.0 / 7.0);
  const double node[4] = {0.0, 0.5 * (1.0 - r), 0.5, 0.5 * (1.0 + r)};
  auto rule = [&](const QuadratureWeights& w, int last, int k, bool lobatto) {
    double sum = 0.0;
    for (int j = 0; j <= last; ++j) {
      const double t = lobatto ? (j / 4 + (j == last ? 0.0 : node[j % 4])) * (4.0 * T / last) : j * T / last;
      sum += detail::quadrature_weight(j, last, w) * std::pow(t, k);
    }
    return sum;
  };
  for (int last : {4, 8, 12}) {
    const QuadratureWeights lobatto = detail::lobatto_weights(4.0 * T / last),
                            simpson = detail::simpson_weights(T / last);
    for (int k = 0; k <= 8; ++k) {
      const double exact = std::pow(T, k + 1) / (k + 1);
      const std::string where = "last " + std::to_string(last) + ", t^" + std::to_string(k);
      if (k <= 7)
        EXPECT_NEAR(rule(lobatto, last, k, true), exact, 1e-15) << "Gauss-Lobatto, " << where;
      else
        EXPECT_GT(std::abs(rule(lobatto, last, k, true) - exact), 1e-11) << "Gauss-Lobatto, " << where;
      if (k <= 3)
        EXPECT_NEAR(rule(simpson, last, k, false), exact, 1e-15) << "Simpson, " << where;
      else if (k == 4)
        EXPECT_GT(std::abs(rule(simpson, last, k, false) - exact), 1e-6) << "Simpson, " << where;
    }
    detail::Piece pc{0.25, 0.25 + T, 0, 0, last};
    pc.lobatto = true;
    for (int j = 0; j <= last; ++j)
      EXPECT_NEAR(detail::sample_time(pc, j),
                  0.25 + (j / 4 + (j == last ? 0.0 : node[j % 4])) * (4.0 * T / last), 1e-15)
          << "sample " << j << " of " << last;
  }
}

// The pieces of the closed-form cruise's evaluation: every ramp piece by Gauss-Lobatto on a quarter of
// the sample density (panels of 4, at least 2), the cruise one closed; with the sampled cruise (the
// reference) every piece by Simpson on an even count of at least the density's.
TEST(Quadrature, ClosedFormRampsUseLobattoOnAQuarterOfTheSamples) {
  const Problem P = example::paper_problem();
  EvalWorkspace::Impl ws(P);
  int ramps = 0;
  for (const auto& x : random_timings(200, 3)) {
    const Profile prof(x[0], x[1], x[2], P.path_length());
    for (bool closed : {true, false}) {
      detail::build_pieces(prof, P.path(), 1000, ws, closed);
      for (const detail::Piece& pc : ws.pieces) {
        const double want = std::ceil(1000.0 * (pc.t1 - pc.t0) / x[0] - 1e-9);
        const std::string where = "x = [" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " +
                                  std::to_string(x[2]) + "], piece at " + std::to_string(pc.t0);
        if (closed && pc.phase != detail::kCruisePhase) {
          ++ramps;
          EXPECT_TRUE(pc.lobatto) << where;
          EXPECT_EQ(pc.intervals % 4, 0) << where;
          EXPECT_GE(pc.intervals, 8) << where;
          EXPECT_GE(pc.intervals, 0.25 * want) << where;
          EXPECT_LE(pc.intervals, std::max(8.0, 0.25 * want + 3.75)) << where;
        } else {
          EXPECT_FALSE(pc.lobatto) << where;
          EXPECT_EQ(pc.intervals % 2, 0) << where;
          EXPECT_GE(pc.intervals, std::max(2.0, want)) << where;
        }
      }
    }
    if (HasFailure()) break;
  }
  EXPECT_GT(ramps, 1000);
}

// ---- The cruise table's queries against brute force over the grid's own interpolation ----
// JointPath::interpolate() (g', g'', b, c at any s: the grid's cubic Lagrange interpolation, what the
// sampled cruise evaluates) sampled densely on every node interval of a range and refined around the
// best sample by golden section; the energy by 4-point Gauss-Legendre on each interval's part (exact
// for the degree-6 integrand). None of it calls the table's code.
namespace {

struct CruiseOracle {
  double speed[3][6] = {};  // max |g^(p)| v^p per joint (p = 1, 2, 3)
  double torque[6] = {};    // max |b v^2 + c + mu g' v|
  double energy = 0.0;      // int tau^T tau ds / v
};

// The values of quantity q (0 torque, 1 qd, 2 qdd, 3 qddd) of every joint at s on `segment`.
void oracle_values(const JointPath& jp, const VectorX& mu, int segment, double s, double v,
                   double out[4][6]) {
  const int n = jp.robot().dof();
  std::vector<double> w(6 * static_cast<std::size_t>(n)), j(3 * static_cast<std::size_t>(n));
  jp.interpolate(segment, s, w.data(), 1);
  if (jp.robot().has_jerk_limit()) jp.interpolate_jerk(segment, s, j.data());
  for (int i = 0; i < n; ++i) {
    const double g1 = w[n + i], g2 = w[2 * n + i], b = w[4 * n + i], c = w[5 * n + i];
    out[0][i] = b * v * v + c + mu(i) * g1 * v;
    out[1][i] = g1 * v;
    out[2][i] = g2 * v * v;
    out[3][i] = jp.robot().has_jerk_limit() ? j[2 * n + i] * v * v * v : 0.0;
  }
}

// Max of |f| on [lo, hi] for every (quantity, joint): 64 samples, then golden section around the best.
void oracle_interval(const JointPath& jp, const VectorX& mu, int seg, double lo, double hi, double v,
                     CruiseOracle& o) {
  const int n = jp.robot().dof(), N = 64;
  double vals[4][6];
  std::vector<std::array<double, 24>> y(N + 1);
  for (int k = 0; k <= N; ++k) {
    oracle_values(jp, mu, seg, lo + (hi - lo) * k / N, v, vals);
    for (int q = 0; q < 4; ++q)
      for (int i = 0; i < n; ++i)
        y[static_cast<std::size_t>(k)][static_cast<std::size_t>(q * 6 + i)] = vals[q][i];
  }
  for (int q = 0; q < 4; ++q)
    for (int i = 0; i < n; ++i) {
      const std::size_t c = static_cast<std::size_t>(q * 6 + i);
      int best = 0;
      for (int k = 1; k <= N; ++k)
        if (std::abs(y[static_cast<std::size_t>(k)][c]) > std::abs(y[static_cast<std::size_t>(best)][c]))
          best = k;
      double a = lo + (hi - lo) * std::max(0, best - 1) / N, b = lo + (hi - lo) * std::min(N, best + 1) / N;
      double m = std::abs(y[static_cast<std::size_t>(best)][c]);
      auto f = [&](double s) {
        oracle_values(jp, mu, seg, s, v, vals);
        return std::abs(vals[q][i]);
      };
      const double r = 0.5 * (std::sqrt(5.0) - 1.0);
      double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = f(x1), f2 = f(x2);
      for (int it = 0; it < 80 && b - a > 1e-15 * (1.0 + std::abs(a)); ++it) {
        if (f1 > f2) {
          b = x2, x2 = x1, f2 = f1, x1 = b - r * (b - a), f1 = f(x1);
        } else {
          a = x1, x1 = x2, f1 = f2, x2 = a + r * (b - a), f2 = f(x2);
        }
      }
      m = std::max({m, f1, f2});
      double& slot = q == 0 ? o.torque[i] : o.speed[q - 1][i];
      slot = std::max(slot, m);
    }
  const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  for (int k = 0; k < 4; ++k) {
    oracle_values(jp, mu, seg, 0.5 * (lo + hi) + 0.5 * (hi - lo) * gx[k], v, vals);
    double tt = 0.0;
    for (int i = 0; i < n; ++i) tt += vals[0][i] * vals[0][i];
    o.energy += 0.5 * (hi - lo) * gw[k] * tt / v;
  }
}

// The oracle over [s_a, s_b] (s_a on segment_a, s_b on segment_b): node interval by node interval.
CruiseOracle oracle_range(const JointPath& jp, int seg_a, double s_a, int seg_b, double s_b, double v) {
  CruiseOracle o;
  const VectorX mu = jp.robot().viscous();
  const std::vector<double>& bounds = jp.path().boundaries();
  for (int seg = seg_a; seg <= seg_b; ++seg) {
    const double s0 = bounds[static_cast<std::size_t>(seg)], s1 = bounds[static_cast<std::size_t>(seg) + 1];
    const double lo = seg == seg_a ? s_a : s0, hi = seg == seg_b ? s_b : s1, h = jp.spacing(seg);
    const int m = static_cast<int>(std::lround((s1 - s0) / h));
    for (int j = 0; j < m; ++j) {
      const double a = std::max(lo, s0 + j * h), b = std::min(hi, j == m - 1 ? s1 : s0 + (j + 1) * h);
      if (b > a || (a == b && lo == hi && a == lo)) oracle_interval(jp, mu, seg, a, b, v, o);
    }
  }
  return o;
}

// The segments of s_a <= s_b as the evaluation picks them (s_b at a boundary: the segment on its left).
void range_segments(const Path& path, double s_a, double s_b, int& seg_a, int& seg_b) {
  seg_a = path.segment_index(s_a);
  seg_b = path.segment_index(s_b);
  if (seg_b > seg_a && path.boundaries()[static_cast<std::size_t>(seg_b)] >= s_b) --seg_b;
}

// Random ranges: the whole path, ranges within one node interval (and of zero length), a few intervals,
// and anywhere; random speeds over three decades.
std::vector<std::array<double, 3>> random_ranges(const JointPath& jp, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double L = jp.path().length();
  std::vector<std::array<double, 3>> out;
  for (int k = 0; k < count; ++k) {
    const double v = 0.01 * std::pow(1000.0, U(rng));
    double a = U(rng) * L, b = U(rng) * L;
    if (a > b) std::swap(a, b);
    const double h = jp.spacing(jp.path().segment_index(a));
    if (k == 0) a = 0.0, b = L;
    if (k % 4 == 1) b = std::min(L, a + U(rng) * 0.9 * h);   // within one or two node intervals
    if (k % 4 == 2) b = a;                                   // one point
    if (k % 4 == 3) b = std::min(L, a + U(rng) * 20.0 * h);  // a few
    out.push_back({a, b, v});
  }
  return out;
}

void expect_table_matches_oracle(const Problem& P, const std::string& what, int count) {
  const JointPath& jp = P.joint_path();
  const bool jerk = jp.robot().has_jerk_limit();
  detail::ThreadPool pool(2);
  const auto tables = detail::build_kernel_tables(jp, jerk, true, pool);
  const detail::CruiseTable& T = *tables->cruise;
  std::vector<detail::CruiseSpan> heap;
  const int n = jp.robot().dof();
  for (const auto& r : random_ranges(jp, count, 17)) {
    int seg_a = 0, seg_b = 0;
    range_segments(jp.path(), r[0], r[1], seg_a, seg_b);
    const detail::CruiseRange R = T.range(seg_a, r[0], seg_b, r[1], r[2]);
    const CruiseOracle o = oracle_range(jp, seg_a, r[0], seg_b, r[1], r[2]);
    const std::string where = what + ": s in [" + std::to_string(r[0]) + ", " + std::to_string(r[1]) +
                              "], v = " + std::to_string(r[2]);
    EXPECT_NEAR(T.energy(R), o.energy, 1e-10 * o.energy + 1e-300) << where;
    for (int i = 0; i < n; ++i) {
      for (int p = 1; p <= (jerk ? 3 : 2); ++p) {
        const detail::CruisePeak pk = T.speed_like(p, i, R, 0.0);
        EXPECT_NEAR(pk.value, o.speed[p - 1][i], 1e-11 * o.speed[p - 1][i] + 1e-300)
            << where << ": |g^(" << p << ")| of joint " << i;
        double vals[4][6];  // the peak's place holds its value
        oracle_values(jp, jp.robot().viscous(), pk.segment, pk.s, r[2], vals);
        EXPECT_NEAR(std::abs(vals[p][i]), pk.value, 1e-9 * pk.value + 1e-300) << where << " (where)";
      }
      const detail::CruisePeak pk = T.torque(i, R, 0.0, 0.0, heap);
      EXPECT_NEAR(pk.value, o.torque[i], 1e-11 * o.torque[i]) << where << ": |tau| of joint " << i;
      double vals[4][6];
      oracle_values(jp, jp.robot().viscous(), pk.segment, pk.s, r[2], vals);
      EXPECT_NEAR(std::abs(vals[0][i]), pk.value, 1e-9 * pk.value) << where << " (where)";
    }
    if (::testing::Test::HasFailure()) return;
  }
}

}  // namespace

// Friction (the paper's mu), both signs of the torques (gravity either way), the jerk's g''' and a
// path of 80 segments whose ranges cross many blocks and groups of the block tables.
TEST(CruiseTable, QueriesMatchBruteForceOverTheInterpolatedGrid) {
  expect_table_matches_oracle(with_cruise("closed_form"), "paper", 24);
  RobotSpec up = example::paper_spec();
  up.gravity = Vector3(0.0, 0.0, 9.81);
  expect_table_matches_oracle(with_cruise("closed_form", RobotModel(up)), "gravity +z", 16);
  RobotSpec jerk = example::paper_spec();
  for (JointLimits& j : jerk.joints) j.jerk_max = 5.0;
  expect_table_matches_oracle(with_cruise("closed_form", RobotModel(jerk)), "jerk", 12);
  expect_table_matches_oracle(with_cruise("closed_form", example::paper_robot(), laps_of_the_paper_path(10)),
                              "10 laps", 12);
}

// The table does not depend on the workers that build it: 1 and 3 workers give the same bits.
TEST(CruiseTable, IsTheSameWhateverTheWorkers) {
  const Problem P = with_cruise("closed_form", example::paper_robot(), laps_of_the_paper_path(10));
  const JointPath& jp = P.joint_path();
  detail::ThreadPool one(1), three(3);
  const auto a = detail::build_kernel_tables(jp, false, true, one);
  const auto b = detail::build_kernel_tables(jp, false, true, three);
  std::vector<detail::CruiseSpan> heap;
  for (const auto& r : random_ranges(jp, 40, 23)) {
    int seg_a = 0, seg_b = 0;
    range_segments(jp.path(), r[0], r[1], seg_a, seg_b);
    const detail::CruiseRange R = a->cruise->range(seg_a, r[0], seg_b, r[1], r[2]);
    EXPECT_EQ(a->cruise->energy(R), b->cruise->energy(R));
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(a->cruise->speed_like(1, i, R, 0.0).value, b->cruise->speed_like(1, i, R, 0.0).value);
      EXPECT_EQ(a->cruise->speed_like(2, i, R, 0.0).s, b->cruise->speed_like(2, i, R, 0.0).s);
      EXPECT_EQ(a->cruise->torque(i, R, 0.0, 0.0, heap).value, b->cruise->torque(i, R, 0.0, 0.0, heap).value);
      EXPECT_EQ(a->cruise->torque(i, R, 0.0, 0.0, heap).s, b->cruise->torque(i, R, 0.0, 0.0, heap).s);
    }
  }
}
