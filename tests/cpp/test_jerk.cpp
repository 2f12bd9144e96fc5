// The optional joint jerk limit: g''' on the grid against finite differences of g'' from IK solutions
// at nearby s (an independent route), the joint jerk of a trajectory against a finite difference in
// time of the direct-mode q'', the 4th quantity of the evaluation, a binding jerk limit in
// optimize(), and the validation of jerk_max.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../examples/paper_problem.hpp"
#include "tetraj/plan.hpp"
#include "tetraj/problem.hpp"

namespace {

using tetraj::Evaluation;
using tetraj::Mode;
using tetraj::Problem;
using tetraj::RobotModel;
using tetraj::RobotSolver;
using tetraj::RobotSpec;
using tetraj::VectorX;

const double kX[3] = {10.498, 8.394, 0.568};
const double kInf = std::numeric_limits<double>::infinity();

// The paper's path and IK seed (examples/paper_problem.hpp).
using tetraj::example::paper_path;
using tetraj::example::paper_seed;

RobotSpec spec_with_jerk(const std::vector<double>& jerk) {
  RobotSpec s = tetraj::example::paper_spec();
  for (size_t i = 0; i < s.joints.size(); ++i) s.joints[i].jerk_max = jerk[i];
  return s;
}

const Problem& plain_problem() {
  static const Problem p(RobotModel(tetraj::example::paper_spec()), paper_path(), paper_seed());
  return p;
}

// Jerk limits on joints 1-3 and 5-6 only (joint 4 does not move on this path; inf = no limit there).
const Problem& jerk_problem() {
  static const Problem p(RobotModel(spec_with_jerk({50.0, 50.0, 50.0, kInf, 50.0, 50.0})), paper_path(),
                         paper_seed());
  return p;
}

TEST(Jerk, ValidationNamesTheField) {
  for (double bad : {0.0, -1.0, std::nan("")}) {
    std::vector<double> jerk(6, 10.0);
    jerk[2] = bad;
    try {
      RobotModel m(spec_with_jerk(jerk));
      FAIL() << "accepted jerk_max = " << bad;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("joints[2].jerk_max"), std::string::npos) << msg;
      EXPECT_NE(msg.find("> 0 [rad/s^3]"), std::string::npos) << msg;
    }
  }
  EXPECT_FALSE(RobotModel(tetraj::example::paper_spec()).has_jerk_limit());
  EXPECT_TRUE(RobotModel(spec_with_jerk({kInf, kInf, kInf, kInf, kInf, 1.0})).has_jerk_limit());
}

TEST(Jerk, QuantitiesAndLimits) {
  EXPECT_EQ(plain_problem().quantities(), 3);
  EXPECT_EQ(plain_problem().limits().size(), 18);
  const Problem& pb = jerk_problem();
  ASSERT_EQ(pb.quantities(), 4);
  ASSERT_EQ(pb.limits().size(), 24);
  EXPECT_EQ(pb.limits()[18], 50.0);
  EXPECT_TRUE(std::isinf(pb.limits()[21]));
  EXPECT_EQ(std::string(tetraj::quantity_name(tetraj::Quantity::qddd)), "qddd");
}

// g''' at grid nodes against a finite difference of g'' computed from IK solutions at s +- delta
// (joint_derivatives at each), never across a segment boundary.
TEST(Jerk, GridThirdDerivativeMatchesFiniteDifferencesOfIk) {
  const Problem& pb = plain_problem();
  const tetraj::JointPath& jp = pb.joint_path();
  RobotSolver solver(pb.robot());
  const auto& nodes = jp.nodes();
  const auto& off = jp.segment_offsets();
  const double delta = 2e-4;
  auto ddq_at = [&](int seg, double s, const VectorX& seed) {
    const tetraj::PathSample ps = pb.path().eval_on(seg, s);
    const tetraj::IkResult ik =
        tetraj::solve_ik(solver, tetraj::Pose{ps.orientation.R, ps.point.p}, seed, pb.options().ik);
    EXPECT_TRUE(ik.converged);
    return VectorX(tetraj::joint_derivatives(solver, ik.q, ps, false).ddq);
  };
  int checked = 0;
  double scale = 0.0;
  for (const auto& nd : nodes) scale = std::max(scale, nd.dddq.cwiseAbs().maxCoeff());
  ASSERT_GT(scale, 1.0);  // the path has a non-trivial g'''
  for (int k = 0; k < pb.path().num_segments(); ++k) {
    const int first = off[static_cast<size_t>(k)], m = off[static_cast<size_t>(k) + 1] - first - 1;
    const double s0 = pb.path().boundaries()[static_cast<size_t>(k)],
                 s1 = pb.path().boundaries()[static_cast<size_t>(k) + 1];
    for (int j : {0, 1, m / 2, m - 1, m}) {
      const tetraj::JointPathNode& nd = nodes[static_cast<size_t>(first + j)];
      VectorX fd;
      if (nd.s - delta < s0) {  // one-sided, 2nd order, inside the segment
        fd = (-3.0 * ddq_at(k, nd.s, nd.q) + 4.0 * ddq_at(k, nd.s + delta, nd.q) -
              ddq_at(k, nd.s + 2 * delta, nd.q)) /
             (2 * delta);
      } else if (nd.s + delta > s1) {
        fd = (3.0 * ddq_at(k, nd.s, nd.q) - 4.0 * ddq_at(k, nd.s - delta, nd.q) +
              ddq_at(k, nd.s - 2 * delta, nd.q)) /
             (2 * delta);
      } else {
        fd = (ddq_at(k, nd.s + delta, nd.q) - ddq_at(k, nd.s - delta, nd.q)) / (2 * delta);
      }
      for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(nd.dddq(i), fd(i), 1e-4 * scale) << "segment " << k << " node " << j << " joint " << i;
      ++checked;
    }
  }
  EXPECT_GE(checked, 5 * pb.path().num_segments());
}

// q''' of a trajectory against the central difference in time of the direct-mode q'' (IK and the
// exact g', g'' at every sample), away from segment boundaries where q'' jumps and from the
// switching times where q'''' jumps.
TEST(Jerk, TrajectoryJerkMatchesFiniteDifferenceOfDirectQdd) {
  const Problem& pb = plain_problem();
  const double dt = 1e-3;  // the central difference's error is ~2e-5 of the peak jerk here
  const tetraj::Trajectory tr = pb.sample(kX[0], kX[1], kX[2], dt, Mode::direct);
  const tetraj::Trajectory st = pb.sample(kX[0], kX[1], kX[2], dt, Mode::structured);
  ASSERT_EQ(tr.qddd.rows(), tr.t.size());
  const double scale = tr.qddd.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 1e-3);
  int checked = 0;
  double worst = 0.0;
  // q'''' jumps at the profile's switching times (s'''' does): the central difference is 2nd order
  // only on stencils that do not straddle one.
  const tetraj::Profile prof(kX[0], kX[1], kX[2], pb.path_length());
  for (Eigen::Index k = 1; k + 2 < tr.t.size(); ++k) {
    if (tr.segment(k - 1) != tr.segment(k + 1)) continue;
    bool straddles = false;
    for (double T : prof.switching_times()) straddles = straddles || (T > tr.t(k - 1) && T < tr.t(k + 1));
    if (straddles) continue;
    for (int i = 0; i < 6; ++i) {
      const double fd = (tr.qdd(k + 1, i) - tr.qdd(k - 1, i)) / (2 * dt);
      worst = std::max(worst, std::abs(fd - tr.qddd(k, i)));
    }
    ++checked;
  }
  EXPECT_GT(checked, tr.t.size() * 9 / 10);
  EXPECT_LT(worst, 1e-4 * scale) << "scale " << scale;
  // Both modes take q''' from the same grid coefficients: they agree closely.
  EXPECT_LT((tr.qddd - st.qddd).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

TEST(Jerk, EvaluationHasAFourthQuantityThatBoundsTheDenseSamples) {
  const Problem& pb = jerk_problem();
  // A dense structured trajectory (100x the evaluation's density) as the oracle of the maxima.
  const tetraj::Trajectory tr = pb.sample(kX[0], kX[1], kX[2], kX[0] / 100000.0, Mode::structured);
  for (Mode mode : {Mode::structured, Mode::direct}) {
    const Evaluation e = pb.evaluate(kX[0], kX[1], kX[2], mode);
    ASSERT_EQ(e.max_abs.rows(), 4);
    ASSERT_EQ(e.h.size(), 24);
    for (int i = 0; i < 6; ++i) {
      const double dense = tr.qddd.col(i).cwiseAbs().maxCoeff();
      if (i == 3) {  // joint 4 does not move and has no limit
        EXPECT_EQ(e.ratio(3, i), 0.0);
        EXPECT_TRUE(std::isinf(e.h[18 + i]) && e.h[18 + i] < 0);
        continue;
      }
      EXPECT_GE(e.max_abs(3, i), dense * (1 - 1e-5)) << to_string(mode) << " joint " << i;
      EXPECT_LE(e.max_abs(3, i), dense * (1 + 1e-3)) << to_string(mode) << " joint " << i;
      EXPECT_NEAR(e.ratio(3, i), e.max_abs(3, i) / 50.0, 1e-15 * e.ratio(3, i));
      EXPECT_EQ(e.h[18 + i], e.max_abs(3, i) - 50.0);
    }
  }
}

TEST(Jerk, WithoutAJerkLimitTheOtherQuantitiesAreUnchanged) {
  // The jerk instantiation of the kernel computes tau, qd, qdd by the same formulas: the first 3 rows,
  // J and J_e agree with the 3-quantity evaluation (to round-off of a different instruction order).
  const Evaluation a = plain_problem().evaluate(kX[0], kX[1], kX[2]);
  const Evaluation b = jerk_problem().evaluate(kX[0], kX[1], kX[2]);
  ASSERT_EQ(a.max_abs.rows(), 3);
  EXPECT_NEAR(a.J, b.J, 1e-14 * a.J);
  EXPECT_NEAR(a.J_e, b.J_e, 1e-13 * a.J_e);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.max_abs(r, i), b.max_abs(r, i), 1e-13 * (1 + a.max_abs(r, i)));
}

TEST(Jerk, BindingJerkLimitSlowsTheOptimum) {
  tetraj::PlanOptions o;
  o.swarm.swarm_size = 30;
  o.swarm.iterations = 60;
  o.swarm.seed = 3;
  o.swarm.threads = 2;
  const tetraj::PlanResult free_plan = tetraj::optimize(plain_problem(), o);
  ASSERT_TRUE(free_plan.feasible);
  const Eigen::Vector3d& x = free_plan.pso.x;
  const tetraj::Trajectory tr = plain_problem().sample(x[0], x[1], x[2], x[0] / 20000.0, Mode::structured);
  const double jerk_free = tr.qddd.cwiseAbs().maxCoeff();
  const double limit = 0.5 * jerk_free;
  const Problem limited(RobotModel(spec_with_jerk(std::vector<double>(6, limit))), paper_path(),
                        paper_seed());
  const tetraj::PlanResult plan = tetraj::optimize(limited, o);
  EXPECT_TRUE(plan.feasible);
  ASSERT_EQ(plan.verification.max_abs.rows(), 4);
  EXPECT_LE(plan.verification.ratio.row(3).maxCoeff(), 1.0);
  EXPECT_GT(plan.verification.ratio.row(3).maxCoeff(), 0.9);  // the jerk limit binds
  EXPECT_GT(plan.best.J_t, free_plan.best.J_t * 1.05);
  // The dense trajectory of the plan stays within the limit (to the margin of a sampled check).
  const Eigen::Vector3d& y = plan.pso.x;
  const tetraj::Trajectory tl = limited.sample(y[0], y[1], y[2], y[0] / 20000.0, Mode::structured);
  EXPECT_LE(tl.qddd.cwiseAbs().maxCoeff(), limit * (1 + 1e-6));
}

}  // namespace

namespace {

TEST(Jerk, SameOptimumForAnyThreadCount) {
  tetraj::PlanOptions o;
  o.swarm.swarm_size = 16;
  o.swarm.iterations = 15;
  o.swarm.seed = 7;
  o.swarm.threads = 1;
  const tetraj::PlanResult a = tetraj::optimize(jerk_problem(), o);
  o.swarm.threads = 2;
  const tetraj::PlanResult b = tetraj::optimize(jerk_problem(), o);
  EXPECT_EQ(a.pso.x, b.pso.x);
  EXPECT_EQ(a.best.J, b.best.J);
  EXPECT_EQ(a.verification.max_abs, b.verification.max_abs);
}

}  // namespace
