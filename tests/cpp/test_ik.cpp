// The fixed-size IK kernel (ik.cpp, ik_detail.hpp) and the Eigen chain's shared cos/sin (robot.cpp)
// against independent oracles: Lu6 against Eigen's FullPivLU and the reconstruction P A = L U; the
// in-place IK against KDL's FK and Jacobian at its result (also when its trial steps are rejected);
// Jdot g' and the joint rates against KDL's ChainJntToJacDotSolver; the RNEA with reused cos/sin against
// a fresh solver (bit for bit) and KDL's ChainIdSolver_RNE; direct-mode samples against the path's pose.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../../cpp/src/ik_detail.hpp"
#include "../../examples/paper_problem.hpp"
#include "general_chain.hpp"
#include "tetraj/problem.hpp"

namespace {

using tetraj::IkOptions;
using tetraj::Matrix6X;
using tetraj::Pose;
using tetraj::RobotModel;
using tetraj::RobotSolver;
using tetraj::RobotSpec;
using tetraj::Vector3;
using tetraj::Vector6;
using tetraj::VectorX;
using tetraj::detail::Lu6;
using tetraj::detail::Matrix6;

// A random 6 x 6 matrix with entries in [-1, 1] (well conditioned with high probability) plus `shift` I.
Matrix6 random_matrix(std::mt19937& rng, double shift = 0.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6 A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = u(rng);
  return A + shift * Matrix6::Identity();
}

Vector6 random_vector(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector6 b;
  for (int i = 0; i < 6; ++i) b(i) = u(rng);
  return b;
}

// P A = L U rebuilt from the packed factors and the row exchanges, relative to |A|.
double reconstruction_error(const Matrix6& A, const Lu6& lu) {
  Matrix6 PA = A;
  for (int k = 0; k < 6; ++k) PA.row(k).swap(PA.row(lu.pivot(k)));
  const Matrix6 packed = lu.packed();
  Matrix6 L = packed.triangularView<Eigen::StrictlyLower>();
  L.diagonal().setOnes();
  const Matrix6 U = packed.triangularView<Eigen::Upper>();
  return (L * U - PA).norm() / A.norm();
}

void expect_solves_like_full_pivoting(const Matrix6& A, const Vector6& b, const char* what) {
  const Lu6 lu(A);
  const Vector6 x = lu.solve(b);
  const Eigen::FullPivLU<Matrix6> full(A);
  const Vector6 x_ref = full.solve(b);
  // Forward error bound ~ cond(A) eps; the matrices here have cond(A) < 1e4.
  const double cond = A.norm() * full.inverse().norm();
  ASSERT_LT(cond, 1e4) << what;
  EXPECT_LT((x - x_ref).norm(), 1e-14 * cond * x_ref.norm()) << what;
  EXPECT_LT((A * x - b).norm(), 1e-14 * A.norm() * x.norm()) << what;
  EXPECT_LT(reconstruction_error(A, lu), 1e-15) << what;
}

TEST(Lu6, SolvesLikeFullPivotingOnWellConditionedMatrices) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Matrix6 A = random_matrix(rng, trial % 2 ? 3.0 : 0.0);
    const Eigen::FullPivLU<Matrix6> full(A);
    if (A.norm() * full.inverse().norm() > 1e4) continue;  // (rarely a random matrix is ill-conditioned)
    expect_solves_like_full_pivoting(A, random_vector(rng), "random");
  }
}

// Zero and tiny diagonal entries, pivots off the diagonal, and a permutation matrix.
TEST(Lu6, PivotsWhereTheDiagonalIsZeroOrSmall) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    Matrix6 A = random_matrix(rng);
    A(0, 0) = 0.0;
    A(1, 1) = 1e-12;
    expect_solves_like_full_pivoting(A, random_vector(rng), "zero / tiny diagonal");
    // A strong diagonal (|A_ii| >= 2 > |A_ij|) with the rows in reverse order: the pivots sit off the
    // diagonal, the first one in the last row.
    const Matrix6 B = random_matrix(rng, 3.0).colwise().reverse();
    const Lu6 lu(B);
    EXPECT_EQ(lu.pivot(0), 5);
    expect_solves_like_full_pivoting(B, random_vector(rng), "rows reversed");
  }
  Matrix6 P = Matrix6::Zero();
  const int perm[6] = {3, 5, 0, 4, 1, 2};
  for (int i = 0; i < 6; ++i) P(i, perm[i]) = 1.0;
  const Vector6 b = random_vector(rng);
  const Vector6 x = Lu6(P).solve(b);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(x(perm[i]), b(i)) << "a permutation is solved exactly";
}

// An exactly singular matrix (a zero column) leaves a zero pivot: the solve is not finite, which is how
// the IK notices that it must damp its step.
TEST(Lu6, ASingularMatrixGivesANonFiniteSolution) {
  std::mt19937 rng(13);
  Matrix6 A = random_matrix(rng);
  A.col(2).setZero();
  EXPECT_FALSE(Lu6(A).solve(random_vector(rng)).allFinite());
}

// A D-H robot with theta offsets and a tool, and a general (URDF-like) chain: both of the Eigen chain's
// rotation shortcuts (z axis, x-rotation F0) and their general forms.
RobotSpec dh_with_offsets() {
  RobotSpec s = tetraj::example::paper_spec();
  for (size_t i = 0; i < s.dh.size(); ++i) s.dh[i].theta_offset = 0.15 * static_cast<double>(i) - 0.3;
  s.tool.R = Eigen::AngleAxisd(-0.4, Vector3(1, 0, 1).normalized()).toRotationMatrix();
  s.tool.p = Vector3(0.0, 0.03, 0.08);
  return s;
}

std::vector<RobotSpec> robots() {
  return {tetraj::example::paper_spec(), dh_with_offsets(), tetraj::testing::general_chain_spec()};
}

double pose_distance(const Pose& a, const Pose& b) {
  const Eigen::AngleAxisd d(a.R * b.R.transpose());
  return (a.p - b.p).norm() + std::abs(d.angle());
}

// The IK from seeds near and far: the returned q reaches the target by KDL's FK, and the returned J is
// KDL's Jacobian at that q (the kernel's J travels with its trial steps).
TEST(RefineIk, ReachesTheTargetAndReturnsTheJacobianAtItsSolution) {
  for (const RobotSpec& spec : robots()) {
    RobotSolver solver{RobotModel(spec)};
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    IkOptions opt;
    for (int trial = 0; trial < 40; ++trial) {
      VectorX q_true(6);
      for (int i = 0; i < 6; ++i) q_true(i) = 1.2 * u(rng);
      Pose target;
      Matrix6X J_true(6, 6);
      solver.kdl_fk_jacobian(q_true, target, J_true);
      const double spread = trial < 20 ? 0.02 : 0.4;  // one Newton step away / a cold start
      VectorX q(6);
      for (int i = 0; i < 6; ++i) q(i) = q_true(i) + spread * u(rng);
      Matrix6X J;
      const tetraj::detail::IkStatus st = tetraj::detail::refine_ik(solver, target, q, opt, 1e-12, J);
      if (!st.converged) continue;  // (a far seed may fall into another branch's basin: still checked below)
      Pose reached;
      Matrix6X J_kdl(6, 6);
      solver.kdl_fk_jacobian(q, reached, J_kdl);
      EXPECT_LT(pose_distance(reached, target), 1e-11) << spec.name << " trial " << trial;
      EXPECT_NEAR(st.residual, pose_distance(reached, target), 1e-11);
      EXPECT_LT((J - J_kdl).norm(), 1e-13) << spec.name << " trial " << trial;
      Pose at;
      Matrix6X J_at;
      solver.fk_jacobian(q, at, J_at);
      EXPECT_EQ(J, J_at) << spec.name << " trial " << trial;
    }
  }
}

// A target out of reach: the IK stops where no trial step lowers the residual, and J is still the
// Jacobian at the q it returns (bit for bit the chain's own at that q: the copy taken before the
// rejected trials). Restarted there (the damping from 0 again), it ends after rejected trials of
// every size, from the plain Newton step to the most damped one.
TEST(RefineIk, AnUnreachableTargetKeepsTheJacobianOfTheReturnedQ) {
  for (const RobotSpec& spec : robots()) {
    RobotSolver solver{RobotModel(spec)};
    VectorX q = tetraj::example::paper_seed();
    Pose far;
    far.R = Eigen::Matrix3d::Identity();
    far.p = Vector3(5.0, 0.0, 0.0);  // beyond the reach of every robot here
    for (int run = 0; run < 2; ++run) {
      Matrix6X J;
      const tetraj::detail::IkStatus st = tetraj::detail::refine_ik(solver, far, q, IkOptions{}, 1e-12, J);
      EXPECT_FALSE(st.converged);
      ASSERT_TRUE(q.allFinite());
      Pose at, at_kdl;
      Matrix6X J_at, J_kdl(6, 6);
      solver.fk_jacobian(q, at, J_at);
      solver.kdl_fk_jacobian(q, at_kdl, J_kdl);
      EXPECT_EQ(J, J_at) << spec.name << " run " << run;
      EXPECT_LT((J - J_kdl).norm(), 1e-13) << spec.name;
      EXPECT_NEAR(st.residual, pose_distance(at_kdl, far), 1e-9 * st.residual) << spec.name;
    }
  }
}

// Jdot g' from J alone against KDL's ChainJntToJacDotSolver, and the same bits as the jerk recursion's
// acceleration at qdd = 0; the joint rates satisfy J g' = [P'; w'] and J g'' + Jdot g' = [P''; w''].
TEST(JointRates, MatchKdlsJdotAndTheTaskDerivatives) {
  const tetraj::Path path = tetraj::example::paper_path();
  for (const RobotSpec& spec : robots()) {
    RobotSolver solver{RobotModel(spec)};
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
      VectorX q(6);
      for (int i = 0; i < 6; ++i) q(i) = 1.5 * u(rng);
      Pose P;
      Matrix6X J(6, 6);
      solver.fk_jacobian(q, P, J);
      Vector6 qd;
      for (int i = 0; i < 6; ++i) qd(i) = u(rng);
      const Vector6 kdl = solver.jdot_qdot(q, qd);
      const Vector6 bias = tetraj::detail::twist_accel_bias(J, qd);
      EXPECT_LT((bias - kdl).norm(), 1e-12 * (1.0 + kdl.norm())) << spec.name << " trial " << trial;
      Vector6 accel;
      tetraj::detail::twist_jerk_bias(J, qd, VectorX::Zero(6), &accel);
      EXPECT_EQ(bias, accel);

      const tetraj::PathSample ps = path.eval(path.length() * (trial + 0.5) / 20.0);
      const Lu6 lu(J);
      Vector6 dq, ddq;
      tetraj::detail::joint_rates_at(J, lu, ps, dq, ddq);
      Vector6 x1, x2;
      x1 << ps.point.dp, ps.orientation.w1;
      x2 << ps.point.ddp, ps.orientation.w2;
      EXPECT_LT((J * dq - x1).norm(), 1e-12 * (1.0 + J.norm() * dq.norm())) << spec.name;
      EXPECT_LT((J * ddq + solver.jdot_qdot(q, dq) - x2).norm(), 1e-11 * (1.0 + J.norm() * ddq.norm()))
          << spec.name;
    }
  }
}

// The RNEA reuses the cos/sin of the last FK or RNEA when q_i is bit-equal. Whatever the solver did
// before (an FK at the same q, at another q, at q with one joint one ulp away), its torques equal a
// fresh solver's bit for bit, and KDL's ChainIdSolver_RNE to round-off.
TEST(SharedAngles, TheRneaDoesNotDependOnWhatTheSolverComputedBefore) {
  for (const RobotSpec& spec : robots()) {
    RobotSolver warm{RobotModel(spec)};
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int trial = 0; trial < 30; ++trial) {
      VectorX q(6), qd(6), qdd(6);
      for (int i = 0; i < 6; ++i) {
        q(i) = u(rng);
        qd(i) = u(rng);
        qdd(i) = u(rng);
      }
      VectorX other = q;
      other(trial % 6) = std::nextafter(q(trial % 6), 10.0);  // one joint one ulp away
      Pose P;
      Matrix6X J;
      switch (trial % 3) {
        case 0:
          warm.fk_jacobian(q, P, J);
          break;  // the IK's last FK at this q
        case 1:
          warm.fk_jacobian(other, P, J);
          break;  // all but one angle reusable
        default:
          warm.rnea(other, qd, qdd);
          break;  // the previous RNEA nearly here
      }
      const VectorX tau = warm.rnea(q, qd, qdd);
      RobotSolver cold{RobotModel(spec)};
      EXPECT_EQ(tau, cold.rnea(q, qd, qdd)) << spec.name << " trial " << trial;
      VectorX tau_kdl;
      warm.kdl_rnea(q, qd, qdd, tau_kdl);
      EXPECT_LT((tau - tau_kdl).norm(), 1e-12 * (1.0 + tau_kdl.norm())) << spec.name;
      // and the FK after an RNEA at another q
      Pose P_warm, P_cold;
      Matrix6X J_warm, J_cold;
      warm.fk_jacobian(other, P_warm, J_warm);
      cold.fk_jacobian(other, P_cold, J_cold);
      EXPECT_EQ(J_warm, J_cold);
      EXPECT_EQ(P_warm.p, P_cold.p);
    }
  }
}

// Every direct-mode sample (the IK warm-started from the previous sample's Taylor polynomial) reaches
// the path's pose within the IK tolerance, and its qd is the central difference of q in time.
TEST(DirectSamples, ReachThePathAndMoveAtTheirJointRates) {
  const tetraj::Problem P = tetraj::example::paper_problem();
  const double dt = 2e-3;
  const tetraj::Trajectory tr = P.sample(10.498, 8.394, 0.568, dt, tetraj::Mode::direct);
  RobotSolver solver(P.robot());
  const double tol = P.options().ik.tolerance;
  const int m = static_cast<int>(tr.t.size());
  ASSERT_GT(m, 1000);
  for (int k = 0; k < m; ++k) {
    const tetraj::PathSample ps = P.path().eval_on(tr.segment(k), tr.s(k));
    const Pose at = solver.fk(tr.q.row(k).transpose());
    ASSERT_LT(pose_distance(at, Pose{ps.orientation.R, ps.point.p}), tol) << "sample " << k;
  }
  double worst = 0.0, scale = 0.0;
  for (int k = 1; k + 1 < m; ++k) {
    if (std::abs((tr.t(k + 1) - tr.t(k)) - (tr.t(k) - tr.t(k - 1))) > 1e-12) continue;  // (a short last one)
    const VectorX fd = (tr.q.row(k + 1) - tr.q.row(k - 1)).transpose() / (tr.t(k + 1) - tr.t(k - 1));
    worst = std::max(worst, (fd - tr.qd.row(k).transpose()).cwiseAbs().maxCoeff());
    scale = std::max(scale, tr.qd.row(k).cwiseAbs().maxCoeff());
  }
  // central difference error ~ dt^2 q''' / 6 (a profile switch between samples: dt qdd jump / 2)
  EXPECT_LT(worst, 2e-3 * scale);
}

}  // namespace
