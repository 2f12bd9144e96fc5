// The grid's cheaper steps against independent routes: the Eigen FK + Jacobian against KDL's chain
// (RobotSolver::link_pose) and finite differences, Jdot qd from the Jacobian alone against KDL's
// ChainJntToJacDotSolver (RobotSolver::jdot_qdot), sigma_min against an SVD, and the IK continuation
// (parabolic predictor) against the pose it must reach and a cold solve to round-off.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "../../cpp/src/ik_detail.hpp"
#include "../../examples/paper_problem.hpp"
#include "general_chain.hpp"
#include "tetraj/joint_path.hpp"

namespace {

using tetraj::Matrix3;
using tetraj::Matrix6X;
using tetraj::Pose;
using tetraj::RobotModel;
using tetraj::RobotSolver;
using tetraj::RobotSpec;
using tetraj::Vector3;
using tetraj::Vector6;
using tetraj::VectorX;

using tetraj::testing::general_chain_spec;

RobotSpec dh_spec_with_tool() {
  RobotSpec s = tetraj::example::paper_spec();
  for (size_t i = 0; i < s.dh.size(); ++i) s.dh[i].theta_offset = 0.1 * static_cast<double>(i) - 0.2;
  s.tool.R = Eigen::AngleAxisd(-0.4, Vector3(1, 0, 1).normalized()).toRotationMatrix();
  s.tool.p = Vector3(0.0, 0.03, 0.08);
  return s;
}

Vector3 rotation_vector(const Matrix3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

TEST(GridKinematics, FkAndJacobianAgreeWithKdlAndFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.5, 2.5);
  for (const RobotSpec& spec : {dh_spec_with_tool(), general_chain_spec()}) {
    RobotSolver solver{RobotModel(spec)};
    for (int trial = 0; trial < 40; ++trial) {
      VectorX q(6);
      for (int i = 0; i < 6; ++i) q(i) = U(rng);
      Pose P;
      Matrix6X J(6, 6);
      solver.fk_jacobian(q, P, J);
      // KDL's chain up to the last link (ChainFkSolverPos_recursive), then the tool.
      const Pose L = solver.link_pose(q, 6);
      EXPECT_LT((P.p - (L.p + L.R * spec.tool.p)).norm(), 1e-14);
      EXPECT_LT((P.R - L.R * spec.tool.R).norm(), 1e-14);
      const Pose F = solver.fk(q);
      EXPECT_LT((F.p - P.p).norm() + (F.R - P.R).norm(), 1e-15);
      // Central differences of the pose: dp/dq_i and the rotation vector of R(q + h e_i) R(q - h e_i)^T.
      const double h = 1e-6;
      for (int i = 0; i < 6; ++i) {
        VectorX qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        const Pose Pp = solver.fk(qp), Pm = solver.fk(qm);
        const Vector3 v = (Pp.p - Pm.p) / (2 * h);
        const Vector3 w = rotation_vector(Pp.R * Pm.R.transpose()) / (2 * h);
        EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-8) << "joint " << i;
        EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-8) << "joint " << i;
      }
    }
  }
}

TEST(GridKinematics, JdotQdFromTheJacobianEqualsKdl) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (const RobotSpec& spec : {dh_spec_with_tool(), general_chain_spec()}) {
    RobotSolver solver{RobotModel(spec)};
    for (int trial = 0; trial < 40; ++trial) {
      VectorX q(6), qd(6);
      for (int i = 0; i < 6; ++i) {
        q(i) = U(rng);
        qd(i) = U(rng);
      }
      Pose P;
      Matrix6X J(6, 6);
      solver.fk_jacobian(q, P, J);
      Vector6 accel;
      tetraj::detail::twist_jerk_bias(J, qd, VectorX::Zero(6), &accel);
      const Vector6 kdl = solver.jdot_qdot(q, qd);
      EXPECT_LT((accel - kdl).norm(), 1e-12 * (1.0 + kdl.norm())) << "trial " << trial;
    }
  }
}

TEST(GridKinematics, SmallestSingularValueEqualsTheSvd) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 6, 6> A;
    for (int i = 0; i < 36; ++i) A(i) = N(rng);
    Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix<double, 6, 1> sv = svd.singularValues();
    if (trial < 100) {
      sv(5) = std::pow(10.0, -1.0 - 6.0 * (trial % 50) / 50.0);  // sigma_min 1e-1 ... 1e-7
    } else if (trial < 150) {        // the three smallest within 1e-3 of each other: no dominant
      sv(4) = sv(3) * (1.0 - 1e-3);  // eigenvalue of J^-T J^-1, every entry of its tridiagonal form counts
      sv(5) = sv(3) * (1.0 - 2e-3);
    }  // else the Gaussian matrix's own
    const Matrix6X J = svd.matrixU() * sv.asDiagonal() * svd.matrixV().transpose();
    const double kappa = sv(0) / sv(5);
    EXPECT_NEAR(tetraj::detail::smallest_singular_value(J) / sv(5), 1.0, 1e-14 * kappa) << trial;
  }
  // A diagonal J (J^-T J^-1 diagonal: every reflection skipped), its exact 0.5; and one off-diagonal
  // entry (a single 2 x 2 block), against the SVD.
  Matrix6X D = Matrix6X::Zero(6, 6);
  for (int k = 0; k < 6; ++k) D(k, k) = 0.5 + k;
  EXPECT_NEAR(tetraj::detail::smallest_singular_value(D), 0.5, 1e-15);
  Matrix6X B = D;
  B(0, 1) = 1.0;  // J^-T J^-1 is then tridiagonal, its largest eigenvalue in the 2 x 2 block
  const double sb = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(B.leftCols<6>()).singularValues()(5);
  EXPECT_NEAR(tetraj::detail::smallest_singular_value(B) / sb, 1.0, 1e-14);
  // Exactly singular: 0 (the SVD fallback), not NaN.
  Matrix6X J = Matrix6X::Identity(6, 6);
  J(4, 4) = 0.0;
  EXPECT_EQ(tetraj::detail::smallest_singular_value(J), 0.0);
}

// Every grid node reaches its pose to the IK tolerance, equals a fresh solve from it to 1e-12 tolerance
// (the same branch, to round-off), and carries sigma_min of an SVD of its Jacobian.
TEST(GridContinuation, NodesReachThePoseAndTheConvergedSolution) {
  const RobotModel robot = tetraj::example::paper_robot();
  const tetraj::Path path = tetraj::example::paper_path();
  const tetraj::JointPath jp(robot, path, tetraj::example::paper_seed());
  RobotSolver solver(robot);
  tetraj::IkOptions tight;
  tight.tolerance = 1e-13;
  double worst_move = 0.0;
  for (const tetraj::JointPathNode& node : jp.nodes()) {
    const tetraj::PathSample ps = path.eval_on(node.segment, node.s);
    const Pose target{ps.orientation.R, ps.point.p};
    Pose P;
    Matrix6X J(6, 6);
    solver.fk_jacobian(node.q, P, J);
    const Vector6 e = tetraj::detail::pose_error(target, P);
    EXPECT_LE(e.head<3>().norm() + e.tail<3>().norm(), jp.options().tolerance) << node.s;
    const tetraj::IkResult ik = tetraj::solve_ik(solver, target, node.q, tight);
    ASSERT_TRUE(ik.converged) << node.s;
    worst_move = std::max(worst_move, (ik.q - node.q).cwiseAbs().maxCoeff());
    const double sigma = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(J).singularValues()(5);
    EXPECT_NEAR(node.sigma_min / sigma, 1.0, 1e-12) << node.s;
  }
  EXPECT_LT(worst_move, 1e-9);
  // (a node between two of the coarse chain's, from its neighbour, takes 1 or 2 Newton steps; a chain
  // node, from the parabola through the chain's last three, 16 nodes back, up to 3)
  EXPECT_LE(jp.diagnostics().max_iterations, 3);
}

}  // namespace

namespace {

// RNEA (Eigen) on the general chain with off-diagonal inertias, offset centres of mass and a payload:
// G(q) = tau(q, 0, 0) against dV/dq of the potential V = -sum m_i g . p_ci (link poses from KDL's
// chain, the payload's centre in the tool frame), and the velocity terms against the power identity
// qd^T (tau(q, qd, qdd) - G) = d/dt (1/2 qd^T M qd) along a smooth trajectory (central differences).
TEST(GridDynamics, RneaSatisfiesThePowerIdentityOnAGeneralChain) {
  RobotSpec spec = general_chain_spec();
  for (size_t i = 0; i < spec.links.size(); ++i) {
    const double d = 0.01 * static_cast<double>(i + 1);
    spec.links[i].com = Vector3(0.05 - d, 0.02 + d, -0.03 + 2 * d);
    spec.links[i].inertia << 0.02 + d, 0.003, -0.002, 0.003, 0.03, 0.001 * static_cast<double>(i), -0.002,
        0.001 * static_cast<double>(i), 0.025 + d;
  }
  spec.payload.mass = 1.2;
  spec.payload.com = Vector3(0.01, -0.02, 0.05);
  spec.payload.inertia = Eigen::Vector3d(0.004, 0.005, 0.006).asDiagonal();
  RobotSolver solver{RobotModel(spec)};
  auto q_of = [](double t) {
    VectorX q(6);
    for (int i = 0; i < 6; ++i) q(i) = 0.3 * (i + 1) * std::sin(0.7 * t + i) - 0.2;
    return q;
  };
  auto potential = [&](const VectorX& q) {
    double V = 0.0;
    for (int i = 0; i < 6; ++i) {
      const Pose L = solver.link_pose(q, i + 1);
      V -= spec.links[static_cast<size_t>(i)].mass *
           spec.gravity.dot(L.p + L.R * spec.links[static_cast<size_t>(i)].com);
    }
    const Pose L = solver.link_pose(q, 6);
    V -= spec.payload.mass * spec.gravity.dot(L.p + L.R * (spec.tool.p + spec.tool.R * spec.payload.com));
    return V;
  };
  for (double t : {0.4, 1.7}) {
    const VectorX q = q_of(t), zero = VectorX::Zero(6), G = solver.rnea(q, zero, zero);
    for (int i = 0; i < 6; ++i) {
      VectorX qp = q, qm = q;
      qp(i) += 1e-6;
      qm(i) -= 1e-6;
      EXPECT_NEAR(G(i), (potential(qp) - potential(qm)) / 2e-6, 1e-6) << "joint " << i;
    }
  }
  auto kinetic = [&](double t) {
    const double h = 1e-5;
    const VectorX q = q_of(t), qd = (q_of(t + h) - q_of(t - h)) / (2 * h);
    const VectorX zero = VectorX::Zero(6), G = solver.rnea(q, zero, zero);
    return 0.5 * qd.dot(solver.rnea(q, zero, qd) - G);  // 1/2 qd^T M qd, M qd = tau(q, 0, qd) - G
  };
  for (double t : {0.1, 0.9, 2.3}) {
    const double h = 1e-4, e = 1e-5;
    const VectorX q = q_of(t), qd = (q_of(t + e) - q_of(t - e)) / (2 * e);
    const VectorX qdd = (q_of(t + e) - 2.0 * q + q_of(t - e)) / (e * e);
    const VectorX zero = VectorX::Zero(6);
    const double power = qd.dot(solver.rnea(q, qd, qdd) - solver.rnea(q, zero, zero));
    const double dTdt = (kinetic(t + h) - kinetic(t - h)) / (2 * h);
    EXPECT_NEAR(power, dTdt, 1e-4 * (1.0 + std::abs(power))) << t;
  }
}

// The Eigen chain (fk_jacobian, rnea) against KDL's own solvers on the same chain (kdl_fk_jacobian,
// kdl_rnea: ChainJntToJacSolver, ChainIdSolver_RNE), on the D-H robot with a tool and on the general
// chain with off-diagonal inertias and a payload, at random q, qd, qdd.
TEST(GridDynamics, EigenChainEqualsKdlSolvers) {
  RobotSpec general = general_chain_spec();
  for (size_t i = 0; i < general.links.size(); ++i) {
    general.links[i].com = Vector3(0.03, -0.01 * static_cast<double>(i), 0.02);
    general.links[i].inertia << 0.02, 0.003, -0.002, 0.003, 0.03, 0.001, -0.002, 0.001, 0.025;
  }
  general.payload.mass = 0.8;
  general.payload.com = Vector3(0.0, 0.01, 0.04);
  general.payload.inertia = Eigen::Vector3d(0.002, 0.003, 0.001).asDiagonal();
  for (const RobotSpec& spec : {dh_spec_with_tool(), general}) {
    RobotSolver solver{RobotModel(spec)};
    std::srand(7);
    for (int trial = 0; trial < 20; ++trial) {
      const VectorX q = 2.0 * VectorX::Random(6), qd = VectorX::Random(6), qdd = 3.0 * VectorX::Random(6);
      Pose P, Pk;
      Matrix6X J(6, 6), Jk(6, 6);
      solver.fk_jacobian(q, P, J);
      solver.kdl_fk_jacobian(q, Pk, Jk);
      EXPECT_LT((P.p - Pk.p).norm(), 1e-14) << "trial " << trial;
      EXPECT_LT((P.R - Pk.R).norm(), 1e-14) << "trial " << trial;
      EXPECT_LT((J - Jk).norm(), 1e-13) << "trial " << trial;
      VectorX tau, tau_k;
      solver.rnea(q, qd, qdd, tau);
      solver.kdl_rnea(q, qd, qdd, tau_k);
      EXPECT_LT((tau - tau_k).norm(), 1e-12 * (1.0 + tau_k.norm())) << "trial " << trial;
    }
  }
}

}  // namespace

namespace {

using tetraj::Problem;
using tetraj::ProblemOptions;

// The cases of the build: the paper's problem, its robot with a free tool axis (the redundancy flow),
// with a joint jerk limit (the g''' tables), and its rectangle three times at a finer spacing (more
// blocks of the cruise table than workers).
Problem build_case(int which, int threads) {
  RobotSpec spec = tetraj::example::paper_spec();
  ProblemOptions po;
  po.ik.threads = threads;
  tetraj::Path path = tetraj::example::paper_path();
  if (which == 1) {
    spec.tool = Pose{tetraj::rot_y(0.3), Vector3(0, 0, 0.05)};
    po.ik.task = tetraj::IkTask::tool_axis;
  }
  if (which == 2)
    for (tetraj::JointLimits& j : spec.joints) j.jerk_max = 50.0;
  if (which == 3) {
    std::vector<std::shared_ptr<const tetraj::Segment>> laps;
    for (int r = 0; r < 3; ++r)
      for (const auto& sg : path.segments()) laps.push_back(sg);
    path = tetraj::Path(laps,
                        std::make_shared<tetraj::ConstantOrientation>(tetraj::rot_x(3.14159265358979323846)));
    po.ik.ds = 7e-4;
  }
  return Problem(RobotModel(spec), path, tetraj::example::paper_seed(), po);
}

// Everything the build makes, as the evaluation sees it: the grid, its diagnostics and closed-form
// evaluations (the kernel and cruise tables) at a few x, with the default and a fixed sample count.
std::vector<double> build_digest(const Problem& P) {
  std::vector<double> d;
  auto add = [&](const auto& m) { d.insert(d.end(), m.data(), m.data() + m.size()); };
  const tetraj::JointPathTable t = P.joint_path().table();
  for (const auto* m : {&t.q, &t.dq, &t.ddq, &t.a, &t.b, &t.c, &t.dddq}) add(*m);
  add(t.s);
  add(t.sigma_min);
  add(t.residual);
  const tetraj::JointPathDiagnostics& g = P.joint_path().diagnostics();
  d.insert(d.end(),
           {g.min_sigma, g.min_sigma_s, g.max_residual, static_cast<double>(g.ill_conditioned_nodes)});
  add(g.q_min);
  add(g.q_max);
  const double scale = P.path_length() / tetraj::example::paper_path().length();
  const double xs[3][3] = {{10.498, 8.394, 0.568}, {12.0, 9.0, 0.8}, {11.0, 10.2, 0.3}};
  for (const auto& x : xs)
    for (int samples : {0, 400}) {
      const tetraj::Evaluation e =
          P.evaluate(x[0] * scale, x[1] * scale, x[2], tetraj::Mode::structured, samples);
      d.insert(d.end(), {e.J_e, e.J, e.fitness});
      add(e.max_abs);
      add(e.at_s);
    }
  return d;
}

// The grid's derivatives, the cruise table's blocks and the kernel tables are shared out over the
// workers: 1, 2 and 4 threads build the same problem, bit for bit (the 1-thread build runs every step
// in order on the calling thread).
TEST(ProblemBuild, DoesNotDependOnTheThreadCount) {
  for (int which = 0; which < 4; ++which) {
    const std::vector<double> one = build_digest(build_case(which, 1));
    for (int threads : {2, 4}) {
      const std::vector<double> other = build_digest(build_case(which, threads));
      ASSERT_EQ(one.size(), other.size()) << "case " << which;
      size_t differ = 0;
      for (size_t k = 0; k < one.size(); ++k)
        differ += std::memcmp(&one[k], &other[k], sizeof(double)) != 0 ? 1 : 0;
      EXPECT_EQ(differ, 0u) << "case " << which << ", " << threads << " threads";
    }
  }
}

// The interpolation tables are written node by node on the workers: at a node's own s they give back
// that node's q, g', g'', a, b, c and g''' (the cubic stencil's weights there are 0, 1, 0, 0).
TEST(ProblemBuild, InterpolationTablesHoldTheNodes) {
  for (int which : {0, 1}) {
    const Problem P = build_case(which, 2);
    const tetraj::JointPath& jp = P.joint_path();
    const int n = P.robot().dof();
    std::vector<double> out(static_cast<size_t>(6 * n)), jerk(static_cast<size_t>(3 * n));
    double worst = 0.0;
    for (const tetraj::JointPathNode& node : jp.nodes()) {
      jp.interpolate(node.segment, node.s, out.data());
      jp.interpolate_jerk(node.segment, node.s, jerk.data());
      const VectorX* parts[6] = {&node.q, &node.dq, &node.ddq, &node.a, &node.b, &node.c};
      for (int p = 0; p < 6; ++p)
        for (int i = 0; i < n; ++i)
          worst = std::max(worst, std::abs(out[static_cast<size_t>(p * n + i)] - (*parts[p])(i)) /
                                      (1.0 + std::abs((*parts[p])(i))));
      const VectorX* jparts[3] = {&node.dq, &node.ddq, &node.dddq};
      for (int p = 0; p < 3; ++p)
        for (int i = 0; i < n; ++i)
          worst = std::max(worst, std::abs(jerk[static_cast<size_t>(p * n + i)] - (*jparts[p])(i)) /
                                      (1.0 + std::abs((*jparts[p])(i))));
    }
    EXPECT_LT(worst, 1e-12) << "case " << which;
  }
}

}  // namespace
