// The paper example as a Problem: structured vs direct evaluation, the cost identities, the power
// identity qd^T (tau - G - mu qd) = dT/dt along a sampled trajectory, and PathError when unreachable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../cpp/src/eval_detail.hpp"
#include "../../cpp/src/sweep_kernel.hpp"
#include "../../examples/paper_problem.hpp"
#include "tetraj/problem.hpp"

namespace {

using tetraj::Evaluation;
using tetraj::Mode;
using tetraj::Path;
using tetraj::PathError;
using tetraj::Problem;
using tetraj::RobotModel;
using tetraj::RobotSolver;
using tetraj::RobotSpec;
using tetraj::Vector3;
using tetraj::VectorX;

const double kPi = 3.14159265358979323846;
const double kX[3] = {10.498, 8.394, 0.568};

using tetraj::example::paper_spec;  // Tables I-II (examples/paper_problem.hpp)

std::shared_ptr<const tetraj::ConstantOrientation> down() {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return std::make_shared<tetraj::ConstantOrientation>(R);
}

Path paper_path(const Vector3& shift = Vector3::Zero()) {
  std::vector<Vector3> c = {Vector3(0.2, -0.1, -0.05), Vector3(0.5, -0.1, -0.05), Vector3(0.5, 0.1, -0.05),
                            Vector3(0.2, 0.1, -0.05)};
  for (auto& v : c) v += shift;
  return Path::rounded_polygon(c, 0.03, true, down());
}

VectorX paper_seed() {
  VectorX q(6);
  q << -23.5, -75.0, 70.6, 0.0, 4.4, -23.5;
  return q * kPi / 180.0;
}

const Problem& paper_problem() {
  static const Problem problem(RobotModel(paper_spec()), paper_path(), paper_seed());
  return problem;
}

TEST(PaperProblem, StructuredAndDirectAgree) {
  const Problem& pb = paper_problem();
  const Evaluation s = pb.evaluate(kX[0], kX[1], kX[2], Mode::structured);
  const Evaluation d = pb.evaluate(kX[0], kX[1], kX[2], Mode::direct);
  EXPECT_NEAR(d.J_e, s.J_e, 1e-6 * s.J_e);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double floor = 1e-9 * pb.limits()[6 * i + j];  // joint 4 does not move on this path
      EXPECT_NEAR(d.max_abs(i, j), s.max_abs(i, j), 1e-6 * s.max_abs(i, j) + floor) << i << "," << j;
    }
  }
  EXPECT_EQ(d.feasible, s.feasible);
}

TEST(PaperProblem, CostAndConstraintIdentities) {
  const Problem& pb = paper_problem();
  const Evaluation e = pb.evaluate(kX[0], kX[1], kX[2], Mode::structured);
  const double t_b = (kX[0] - kX[1] - 2 * kX[2]) / 4;
  EXPECT_NEAR(e.t_b, t_b, 1e-15);
  EXPECT_NEAR(e.sdd_max, pb.path_length() / ((kX[2] + t_b) * (kX[2] + 2 * t_b + kX[1])), 1e-14);
  EXPECT_EQ(e.J_t, kX[0]);
  EXPECT_NEAR(e.J, 1.0 * e.J_t + 2e-4 * e.J_e, 1e-12 * e.J);
  EXPECT_NEAR(e.fitness, e.J + e.penalty, 1e-12 * e.fitness);
  bool all_le = true;
  double best = -1;
  int bi = -1, bj = -1;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double lim = pb.limits()[6 * i + j];
      EXPECT_NEAR(e.h[6 * i + j], e.max_abs(i, j) - lim, 1e-12 * lim);
      EXPECT_NEAR(e.ratio(i, j), e.max_abs(i, j) / lim, 1e-14 * std::max(1.0, e.ratio(i, j)));
      all_le = all_le && e.h[6 * i + j] <= 0;
      if (e.ratio(i, j) > best) {
        best = e.ratio(i, j);
        bi = i;
        bj = j;
      }
    }
  }
  EXPECT_EQ(e.feasible, all_le);
  EXPECT_EQ(e.binding.quantity, bi);
  EXPECT_EQ(e.binding.joint, bj);
  if (e.feasible) EXPECT_EQ(e.penalty, 0.0);
}

TEST(PaperProblem, ObviouslyInfeasibleTiming) {
  const Evaluation e = paper_problem().evaluate(2.0, 1.2, 0.2, Mode::structured);
  EXPECT_FALSE(e.feasible);
  EXPECT_GT(e.penalty, 0.0);
  EXPECT_GT(e.binding.ratio, 1.0);
}

TEST(PaperProblem, QuadratureConverges) {
  const Problem& pb = paper_problem();
  const double a = pb.evaluate(kX[0], kX[1], kX[2], Mode::structured, 1000).J_e;
  const double b = pb.evaluate(kX[0], kX[1], kX[2], Mode::structured, 8000).J_e;
  EXPECT_NEAR(a, b, 1e-7 * b);
}

TEST(PaperProblem, PowerIdentityAlongSampledTrajectory) {
  const Problem& pb = paper_problem();
  const double dt = 1e-3;
  const tetraj::Trajectory tr = pb.sample(kX[0], kX[1], kX[2], dt, Mode::direct);
  RobotSolver solver(pb.robot());
  const VectorX mu = pb.robot().viscous();
  auto T = [&](int k) {
    const VectorX q = tr.q.row(k).transpose(), qd = tr.qd.row(k).transpose();
    return 0.5 * qd.dot(solver.mass_matrix(q) * qd);
  };
  int checked = 0;
  double max_kinetic_power = 0.0;
  const int K = static_cast<int>(tr.t.size());
  for (int k = 2; k + 2 < K - 1; k += 301) {
    if (tr.segment[k - 2] != tr.segment[k + 2]) continue;  // qdd jumps at segment boundaries
    bool near_switch = false;
    const tetraj::Profile prof(kX[0], kX[1], kX[2], pb.path_length());
    for (double Ts : prof.switching_times()) near_switch = near_switch || std::abs(tr.t[k] - Ts) < 3 * dt;
    if (near_switch) continue;
    const VectorX q = tr.q.row(k).transpose(), qd = tr.qd.row(k).transpose(), tau = tr.tau.row(k).transpose();
    const double lhs = qd.dot(tau - solver.gravity_torque(q) - mu.cwiseProduct(qd));
    const double dT = (-T(k + 2) + 8 * T(k + 1) - 8 * T(k - 1) + T(k - 2)) / (12 * dt);
    EXPECT_NEAR(lhs, dT, 1e-6) << "t=" << tr.t[k];
    max_kinetic_power = std::max(max_kinetic_power, std::abs(dT));
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(max_kinetic_power, 1e-3);
}

TEST(PaperProblem, DirectTrajectoryStaysOnThePath) {
  const Problem& pb = paper_problem();
  const tetraj::Trajectory tr = pb.sample(kX[0], kX[1], kX[2], 0.01, Mode::direct);
  for (int k = 0; k < tr.t.size(); ++k) {
    EXPECT_LT((tr.tool_position.row(k) - tr.path_position.row(k)).norm(), 1e-9) << k;
    EXPECT_NEAR(tr.tool_speed[k], tr.sd[k], 1e-9) << k;
  }
}

TEST(PaperProblem, UnreachablePathThrowsPathError) {
  try {
    Problem pb(RobotModel(paper_spec()), paper_path(Vector3(2.0, 0.0, 0.0)), paper_seed());
    FAIL() << "no PathError";
  } catch (const PathError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("s="), std::string::npos) << msg;
    EXPECT_NE(msg.find("segment"), std::string::npos) << msg;
    EXPECT_GE(e.s, 0.0);
    EXPECT_GE(e.segment, 0);
    EXPECT_LT(e.segment, 8);
  }
}

TEST(PaperProblem, BadArgumentsThrow) {
  EXPECT_THROW(Problem(RobotModel(paper_spec()), paper_path(), paper_seed().head(5)), std::invalid_argument);
  tetraj::ProblemOptions o;
  o.samples = 3;
  EXPECT_THROW(Problem(RobotModel(paper_spec()), paper_path(), paper_seed(), o), std::invalid_argument);
  EXPECT_THROW(paper_problem().evaluate(10.0, 8.0, 1.0, Mode::structured), std::invalid_argument);
}

// The grid is built by the IK in path order pipelined with the per-node derivatives on a thread
// pool: every thread count gives the same grid, bit for bit, and the same PathError.
TEST(PaperProblem, GridDoesNotDependOnTheThreadCount) {
  auto grid = [](int threads) {
    tetraj::IkOptions o;
    o.threads = threads;
    return tetraj::JointPath(RobotModel(paper_spec()), paper_path(), paper_seed(), o).table();
  };
  const tetraj::JointPathTable one = grid(1);
  for (int threads : {2, 3, 5}) {
    const tetraj::JointPathTable t = grid(threads);
    const tetraj::RowMatrixX* a[7] = {&one.q, &one.dq, &one.ddq, &one.a, &one.b, &one.c, &one.dddq};
    const tetraj::RowMatrixX* b[7] = {&t.q, &t.dq, &t.ddq, &t.a, &t.b, &t.c, &t.dddq};
    for (int k = 0; k < 7; ++k) EXPECT_TRUE(*a[k] == *b[k]) << "block " << k << ", threads " << threads;
    EXPECT_TRUE(one.sigma_min == t.sigma_min) << threads;
    EXPECT_TRUE(one.s == t.s) << threads;
  }
  for (int threads : {1, 3}) {
    tetraj::IkOptions o;
    o.threads = threads;
    try {
      tetraj::JointPath(RobotModel(paper_spec()), paper_path(Vector3(2.0, 0.0, 0.0)), paper_seed(), o);
      ADD_FAILURE() << "no PathError with " << threads << " threads";
    } catch (const PathError& e) {
      EXPECT_EQ(e.segment, 0) << e.what();
      EXPECT_NE(std::string(e.what()).find("IK failed at s=0 m"), std::string::npos) << e.what();
    }
  }
}

// A check about one value throws InputError naming that value's field; what() is field: detail.
TEST(PaperProblem, BadInputNamesItsField) {
  auto field_of = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const tetraj::InputError& e) {
      EXPECT_EQ(std::string(e.what()), e.field() + ": " + e.detail());
      return e.field();
    }
    return "(no InputError)";
  };
  const RobotModel robot(paper_spec());
  auto with = [&](auto set) {
    return [&, set] {
      tetraj::ProblemOptions o;
      set(o);
      Problem(robot, paper_path(), paper_seed(), o);
    };
  };
  EXPECT_EQ(field_of(with([](tetraj::ProblemOptions& o) { o.samples = 3; })), "ProblemOptions.samples");
  EXPECT_EQ(field_of(with([](tetraj::ProblemOptions& o) { o.w1 = -1.0; })), "ProblemOptions.w1");
  EXPECT_EQ(field_of(with([](tetraj::ProblemOptions& o) { o.w2 = NAN; })), "ProblemOptions.w2");
  EXPECT_EQ(field_of(with([](tetraj::ProblemOptions& o) { o.sigma = -2.0; })), "ProblemOptions.sigma");
  EXPECT_EQ(field_of(with([](tetraj::ProblemOptions& o) { o.ik.ds = 0.0; })), "IkOptions.ds");
  EXPECT_EQ(field_of(with([](tetraj::ProblemOptions& o) { o.ik.threads = -1; })), "IkOptions.threads");
  EXPECT_EQ(field_of([&] { Problem(robot, paper_path(), paper_seed().head(5)); }), "JointPath.q_seed");
  const Problem& pb = paper_problem();
  EXPECT_EQ(field_of([&] { pb.evaluate(kX[0], kX[1], kX[2], Mode::structured, -5); }), "evaluate.samples");
  EXPECT_EQ(field_of([&] { pb.evaluate(kX[0], kX[1], kX[2], Mode::direct, 0, 0); }), "evaluate.threads");
  EXPECT_EQ(field_of([&] { pb.sample(kX[0], kX[1], kX[2], 0.0); }), "sample.dt");
  EXPECT_EQ(field_of([&] { pb.sample_quadrature(kX[0], kX[1], kX[2], Mode::structured, -1); }),
            "sample_quadrature.samples");
  EXPECT_EQ(field_of([] { tetraj::from_string<tetraj::Mode>("fast"); }), "mode");
  tetraj::EvalWorkspace ws(pb);
  EXPECT_EQ(field_of([&] { ws.set_peak_refinement(1.5); }), "EvalWorkspace.set_peak_refinement");
}

}  // namespace

// The sweep kernel exists in one version per instruction set (SSE2, AVX2, AVX-512); every version
// this CPU can run gives the same evaluation as the direct (IK + RNEA) reference, and the versions
// agree with each other to round-off (FMA pairing differs between them).
// The peak search's bound on a block (block_reach) against the vertices of the parabolas it stands for:
// random samples of one column in three pieces of blocks, every triple of consecutive samples of a piece
// whose parabola has its vertex between the first and the last sample (the brackets collect_brackets may
// take, centred or not); then the sharpest case, a piece of the three samples (0, 1, 1), whose vertex lies
// 1/8 of the spread above the highest sample.
// The peak search's per-triple screen: any three samples whose bracket reaches above a threshold (the
// vertex of their parabola, between the first and the last sample, plus half their spread; computed
// here from the Lagrange form at the steps of Gauss-Lobatto's panels and at equal steps), or whose
// highest sample is above it, pass; triples far below it do not.
TEST(PeakSearch, TripleScreenPassesEveryBracketThatCanReachTheThreshold) {
  using tetraj::detail::triple_may_reach;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double a = 0.17267316464601142810, b = 0.5 - a;  // Gauss-Lobatto's steps in a panel
  const double steps[5][2] = {{a, b}, {b, b}, {b, a}, {a, a}, {1.0, 1.0}};
  int brackets = 0;
  double worst = 0.0;  // the largest (reach - highest) / spread seen
  for (int k = 0; k < 200000; ++k) {
    const double* h = steps[k % 5];
    const double t0 = -h[0], t2 = h[1], y0 = u(rng), y1 = u(rng), y2 = u(rng);
    // y(t) = y1 + B t + A t^2 through (t0, y0), (0, y1), (t2, y2)
    const double A = ((y0 - y1) / t0 - (y2 - y1) / t2) / (t0 - t2), B = (y2 - y1) / t2 - A * t2;
    const double hi = std::max({y0, y1, y2}), spread = hi - std::min({y0, y1, y2});
    EXPECT_TRUE(triple_may_reach(y0, y1, y2, hi * (1.0 - 1e-15)));
    if (!(A < 0.0)) continue;
    const double tv = -B / (2.0 * A);
    if (tv < t0 || tv > t2) continue;
    const double reach = y1 - B * B / (4.0 * A) + 0.5 * spread;
    ++brackets;
    worst = std::max(worst, (reach - hi) / spread);
    ASSERT_TRUE(triple_may_reach(y0, y1, y2, reach * (1.0 - 1e-15))) << y0 << " " << y1 << " " << y2;
  }
  EXPECT_GT(brackets, 50000);
  EXPECT_GT(worst, 0.78);  // the 0.81 of the bound is nearly reached
  EXPECT_LT(worst, 0.82);
  EXPECT_FALSE(triple_may_reach(0.30, 0.31, 0.30, 0.34));  // 0.31 + 2 * 0.01 = 0.33 < 0.34
  EXPECT_TRUE(triple_may_reach(0.30, 0.31, 0.30, 0.32));
}

TEST(PeakSearch, BlockReachBoundsEveryParabolaThroughThreeSamples) {
  using tetraj::detail::block_reach;
  using tetraj::detail::kBlock;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int pieces = 3, per_piece = 2 * kBlock + 5;  // two full blocks and a short one each
  const std::size_t C = 3;                           // three columns, the middle one tested
  std::vector<double> y(static_cast<std::size_t>(pieces * per_piece));
  for (double& v : y) v = u(rng);
  const int blocks_per_piece = (per_piece + kBlock - 1) / kBlock, blocks = pieces * blocks_per_piece;
  std::vector<double> bmax(static_cast<std::size_t>(blocks) * C, 0.0), bmin(bmax.size(), 9.0);
  std::vector<int> bpiece(static_cast<std::size_t>(blocks));
  auto block_of = [&](int p, int j) { return p * blocks_per_piece + j / kBlock; };
  for (int p = 0; p < pieces; ++p)
    for (int j = 0; j < per_piece; ++j) {
      const std::size_t b = static_cast<std::size_t>(block_of(p, j));
      const double v = y[static_cast<std::size_t>(p * per_piece + j)];
      bpiece[b] = p;
      bmax[b * C + 1] = std::max(bmax[b * C + 1], v);
      bmin[b * C + 1] = std::min(bmin[b * C + 1], v);
    }
  // the vertex of the parabola through t[0], t[1], t[2] at -1, 0, 1, when it lies in [-1, 1]
  auto vertex = [](const double* t, double& v) {
    const double c = t[0] - 2.0 * t[1] + t[2], b = 0.5 * (t[2] - t[0]);
    if (!(c < 0.0) || std::abs(b) > -c) return false;
    v = t[1] - b * b / (2.0 * c);
    return true;
  };
  int checked = 0;
  for (int p = 0; p < pieces; ++p)
    for (int j = 1; j + 1 < per_piece; ++j) {
      double v = 0.0;
      if (!vertex(&y[static_cast<std::size_t>(p * per_piece + j - 1)], v)) continue;
      EXPECT_LE(v, block_reach(bmax.data(), bmin.data(), bpiece.data(), blocks, C, block_of(p, j), 1))
          << p << j;
      ++checked;
    }
  EXPECT_GT(checked, 20);
  const double sharp[3] = {0.0, 1.0, 1.0}, one_max[1] = {1.0}, one_min[1] = {0.0};
  const int one_piece[1] = {0};
  double v = 0.0;
  ASSERT_TRUE(vertex(sharp, v));
  EXPECT_DOUBLE_EQ(v, 1.125);
  EXPECT_LE(v, block_reach(one_max, one_min, one_piece, 1, 1, 0, 0));
  // ... and straddling two blocks of one piece, the other two samples in a flat block of ones: the bound
  // needs the neighbour's minimum (0), before and after.
  const double two_max[2] = {1.0, 1.0}, zero_first[2] = {0.0, 1.0}, zero_last[2] = {1.0, 0.0};
  const int two_pieces[2] = {0, 0};
  EXPECT_LE(v, block_reach(two_max, zero_first, two_pieces, 2, 1, 1, 0));  // (0 | 1, 1): block 1
  EXPECT_LE(v, block_reach(two_max, zero_last, two_pieces, 2, 1, 0, 0));   // (1, 1 | 0): block 0
}

TEST(SweepKernel, EveryInstructionSetVersionAgrees) {
  const Problem P = tetraj::example::paper_problem();
  const Evaluation ref = P.evaluate(10.498, 8.394, 0.568, Mode::direct);
  std::vector<Evaluation> got;
  for (int v = 0; v <= 2; ++v) {
    if (!tetraj::detail::sweep_version_supported(v)) continue;
    tetraj::detail::set_sweep_version(v);
    got.push_back(P.evaluate(10.498, 8.394, 0.568, Mode::structured));
    SCOPED_TRACE(tetraj::detail::sweep_kernel_isa());
    EXPECT_NEAR(got.back().J_e, ref.J_e, 1e-8 * ref.J_e);
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(got.back().max_abs(r, i), ref.max_abs(r, i), 1e-6 * P.limits()(r * 6 + i));
  }
  tetraj::detail::set_sweep_version(-1);
  ASSERT_GE(got.size(), 1u);
  for (const Evaluation& e : got) {
    EXPECT_NEAR(e.J_e, got[0].J_e, 1e-12 * got[0].J_e);
    EXPECT_LE((e.max_abs - got[0].max_abs).cwiseAbs().maxCoeff(), 1e-12 * got[0].max_abs.maxCoeff());
  }
}

// The kernel against the scalar route: with the cruise sampled, evaluate()'s J_e is the composite
// Simpson sum over the pieces of tau^T tau, and sample_quadrature() gives tau at the same samples
// through JointPath::interpolate (not the kernel). The sample counts give pieces of every length
// modulo 4 (the kernel takes its per-sample inputs four at a time, the rest one by one), and the
// segments' end stencils; the sums agree to round-off, and no sample exceeds the maxima.
TEST(SweepKernel, MatchesTheScalarInterpolation) {
  tetraj::ProblemOptions po;
  po.cruise = tetraj::CruiseMode::sampled;
  const Problem P(RobotModel(paper_spec()), paper_path(), paper_seed(), po);
  for (int samples : {1028, 333, 67, 16}) {
    SCOPED_TRACE(samples);
    const Evaluation ev = P.evaluate(kX[0], kX[1], kX[2], Mode::structured, samples);
    const tetraj::Trajectory tr = P.sample_quadrature(kX[0], kX[1], kX[2], Mode::structured, samples);
    ASSERT_EQ(tr.t.size(), ev.samples);
    double J = 0.0;
    int pieces = 0;
    for (Eigen::Index a = 0; a < tr.t.size();) {  // a piece: up to the next repeated time (its end)
      Eigen::Index b = a + 1;
      while (b + 1 < tr.t.size() && tr.t(b + 1) != tr.t(b)) ++b;
      const Eigen::Index m = b - a;  // intervals, even
      ASSERT_EQ(m % 2, 0);
      const double h = (tr.t(b) - tr.t(a)) / static_cast<double>(m);
      for (Eigen::Index k = a; k <= b; ++k) {
        const double w = (k == a || k == b) ? 1.0 : ((k - a) % 2 ? 4.0 : 2.0);
        J += w * h / 3.0 * tr.tau.row(k).squaredNorm();
      }
      ++pieces;
      a = b + 1;
    }
    EXPECT_EQ(pieces, 14);  // 7 phases; the cruise crosses 7 segment boundaries
    EXPECT_NEAR(ev.J_e, J, 1e-13 * J);
    for (int i = 0; i < 6; ++i) {
      EXPECT_GE(ev.max_abs(0, i), tr.tau.col(i).cwiseAbs().maxCoeff() * (1 - 1e-14));
      EXPECT_GE(ev.max_abs(1, i), tr.qd.col(i).cwiseAbs().maxCoeff() * (1 - 1e-14));
      EXPECT_GE(ev.max_abs(2, i), tr.qdd.col(i).cwiseAbs().maxCoeff() * (1 - 1e-14));
    }
  }
}

namespace {

// The automatic IK branch (no seed; ik_branch.hpp): every candidate reaches the start pose, the chosen
// one is followed inside the limits with the largest margin, and the choice does not depend on the
// thread count.
TEST(IkBranch, WithoutSeedEveryBranchReachesTheStartAndTheBestMarginIsKept) {
  RobotSpec spec = paper_spec();
  for (auto& j : spec.joints) {
    j.q_min = -kPi;
    j.q_max = kPi;
  }
  const RobotModel robot(spec);
  EXPECT_EQ(tetraj::detail::branch_seeds(robot).size(), 216u);
  tetraj::ProblemOptions one, two;
  one.ik.threads = 1;
  two.ik.threads = 2;
  const Problem p1(robot, paper_path(), VectorX(), one), p2(robot, paper_path(), VectorX(), two);
  ASSERT_NE(p1.ik_branch(), nullptr);
  const tetraj::BranchChoice& c = *p1.ik_branch();
  ASSERT_GE(c.chosen, 0);
  RobotSolver solver(robot);
  const tetraj::PathSample start = paper_path().eval_on(0, 0.0);
  for (const tetraj::BranchCandidate& b : c.candidates) {
    const tetraj::Pose pose = solver.fk(b.q_start);
    EXPECT_LT((pose.p - start.point.p).norm(), 1e-9);
    EXPECT_LT((pose.R - start.orientation.R).norm(), 1e-9);
  }
  const tetraj::BranchCandidate& win = c.candidates[static_cast<size_t>(c.chosen)];
  EXPECT_TRUE(win.feasible);
  for (const tetraj::BranchCandidate& b : c.candidates)
    if (b.feasible && b.min_sigma >= 0.05 && win.min_sigma >= 0.05) EXPECT_LE(b.margin, win.margin);
  EXPECT_EQ(p1.ik_branch()->chosen, p2.ik_branch()->chosen);
  EXPECT_EQ(p1.joint_path().q_start(), p2.joint_path().q_start());
  EXPECT_EQ(Problem(robot, paper_path(), VectorX(), one).joint_path().q_start(), p1.joint_path().q_start());
}

}  // namespace

// A long structured evaluation holds its samples a window of pieces at a time and sweeps a piece again
// when the peak search reads it (eval_detail.hpp, kResidentSamples): the same bits as with every sample
// held. Here the window is forced down to one piece (the least size 16 < any piece) against one that
// holds every sample; feasible and infeasible x, with the cruise in closed form and sampled, and with a
// jerk limit (a fourth quantity, the path jerk per sample), at 1000 and 4000 samples, with and without a
// peak refinement ratio.
TEST(Evaluation, AWindowOfSamplesGivesTheSameBitsAsEverySampleHeld) {
  const double xs[4][3] = {{10.498, 8.394, 0.568}, {9.0, 6.0, 1.2}, {14.0, 12.0, 0.3}, {6.0, 2.0, 1.5}};
  int feasible = 0, evaluations = 0;
  std::vector<Problem> problems;
  for (const auto cruise : {tetraj::CruiseMode::closed_form, tetraj::CruiseMode::sampled}) {
    tetraj::ProblemOptions po;
    po.cruise = cruise;
    problems.push_back(tetraj::example::paper_problem(po));
  }
  RobotSpec spec = paper_spec();
  for (tetraj::JointLimits& j : spec.joints) j.jerk_max = 5.0;
  problems.emplace_back(RobotModel(spec), paper_path(), paper_seed());
  ASSERT_EQ(problems.back().quantities(), 4);
  for (const Problem& P : problems) {
    for (const double ratio : {0.0, 0.6})
      for (const int samples : {0, 4000})
        for (const auto& x : xs) {
          tetraj::EvalWorkspace ws(P), windowed(P);
          ws.set_peak_refinement(ratio);
          windowed.set_peak_refinement(ratio);
          Evaluation a, b;
          tetraj::detail::set_resident_samples(1 << 30);
          P.evaluate(x[0], x[1], x[2], Mode::structured, ws, a, samples);
          tetraj::detail::set_resident_samples(16);
          P.evaluate(x[0], x[1], x[2], Mode::structured, windowed, b, samples);
          tetraj::detail::set_resident_samples(0);
          SCOPED_TRACE(testing::Message()
                       << "x = " << x[0] << ", samples " << samples << ", ratio " << ratio);
          EXPECT_EQ(a.J_e, b.J_e);
          EXPECT_EQ(a.fitness, b.fitness);
          EXPECT_EQ(a.samples, b.samples);
          EXPECT_EQ(a.binding.quantity, b.binding.quantity);
          EXPECT_EQ(a.binding.joint, b.binding.joint);
          EXPECT_EQ(a.binding.ratio, b.binding.ratio);
          EXPECT_TRUE(a.max_abs == b.max_abs);
          EXPECT_TRUE(a.at_t == b.at_t);
          EXPECT_TRUE(a.at_s == b.at_s);
          EXPECT_TRUE(a.at_segment == b.at_segment);
          feasible += a.feasible;
          ++evaluations;
        }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_LT(feasible, evaluations);
}
