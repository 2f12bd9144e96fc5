// RobotSolver against an explicit modified-D-H matrix product, finite differences and the potential
// energy: FK, link poses, Jacobian, Jdot qd, gravity = dV/dq, kinetic energy = 1/2 qd^T M qd; the
// structured coefficients (path_terms) against KDL's RNEA.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../examples/paper_problem.hpp"
#include "general_chain.hpp"
#include "tetraj/robot.hpp"

namespace {

using tetraj::DhRow;
using tetraj::JointLimits;
using tetraj::LinkInertia;
using tetraj::Matrix3;
using tetraj::Pose;
using tetraj::RobotModel;
using tetraj::RobotSolver;
using tetraj::RobotSpec;
using tetraj::Vector3;
using tetraj::VectorX;
using Matrix4 = Eigen::Matrix4d;

const double kPi = 3.14159265358979323846;

// ---- oracle: T = prod RotX(alpha) TransX(a) RotZ(q + offset) TransZ(d) -------------------------

Matrix4 hrot_x(double a) {
  Matrix4 T = Matrix4::Identity();
  T(1, 1) = std::cos(a);
  T(1, 2) = -std::sin(a);
  T(2, 1) = std::sin(a);
  T(2, 2) = std::cos(a);
  return T;
}
Matrix4 hrot_z(double a) {
  Matrix4 T = Matrix4::Identity();
  T(0, 0) = std::cos(a);
  T(0, 1) = -std::sin(a);
  T(1, 0) = std::sin(a);
  T(1, 1) = std::cos(a);
  return T;
}
Matrix4 htrans(double x, double y, double z) {
  Matrix4 T = Matrix4::Identity();
  T(0, 3) = x;
  T(1, 3) = y;
  T(2, 3) = z;
  return T;
}
Matrix4 hpose(const Matrix3& R, const Vector3& p) {
  Matrix4 T = Matrix4::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

// Frames 0..n.
std::vector<Matrix4> dh_frames(const RobotSpec& spec, const VectorX& q) {
  std::vector<Matrix4> out{Matrix4::Identity()};
  Matrix4 T = Matrix4::Identity();
  for (size_t i = 0; i < spec.dh.size(); ++i) {
    const DhRow& r = spec.dh[i];
    T = T * hrot_x(r.alpha) * htrans(r.a, 0, 0) * hrot_z(q[i] + r.theta_offset) * htrans(0, 0, r.d);
    out.push_back(T);
  }
  return out;
}
Matrix4 dh_fk(const RobotSpec& spec, const VectorX& q) {
  return dh_frames(spec, q).back() * hpose(spec.tool.R, spec.tool.p);
}
Vector3 unskew(const Matrix3& S) {
  return 0.5 * Vector3(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}
double potential(const RobotSpec& spec, const VectorX& q) {
  const auto F = dh_frames(spec, q);
  double V = 0.0;
  for (size_t i = 0; i < spec.links.size(); ++i) {
    const Vector3 c = F[i + 1].topLeftCorner<3, 3>() * spec.links[i].com + F[i + 1].topRightCorner<3, 1>();
    V -= spec.links[i].mass * spec.gravity.dot(c);
  }
  return V;
}
// 1/2 sum m |v_c|^2 + 1/2 w^T R I R^T w, velocities by central differences along qd.
double kinetic(const RobotSpec& spec, const VectorX& q, const VectorX& qd) {
  const double h = 1e-6;
  const auto Fp = dh_frames(spec, q + h * qd), Fm = dh_frames(spec, q - h * qd), F0 = dh_frames(spec, q);
  double T = 0.0;
  for (size_t i = 0; i < spec.links.size(); ++i) {
    const auto& L = spec.links[i];
    auto com = [&](const Matrix4& F) -> Vector3 {
      return F.topLeftCorner<3, 3>() * L.com + F.topRightCorner<3, 1>();
    };
    const Vector3 v = (com(Fp[i + 1]) - com(Fm[i + 1])) / (2 * h);
    const Matrix3 R = F0[i + 1].topLeftCorner<3, 3>();
    const Matrix3 Rd = (Fp[i + 1].topLeftCorner<3, 3>() - Fm[i + 1].topLeftCorner<3, 3>()) / (2 * h);
    const Vector3 w = unskew(Rd * R.transpose());
    T += 0.5 * L.mass * v.squaredNorm() + 0.5 * w.dot(R * L.inertia * R.transpose() * w);
  }
  return T;
}

// ---- robots ------------------------------------------------------------------------------------

using tetraj::example::paper_spec;  // Tables I-II (examples/paper_problem.hpp)

Matrix3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond qt(n(rng), n(rng), n(rng), n(rng));
  qt.normalize();
  return qt.toRotationMatrix();
}

// Non-zero com and full SPD inertia satisfying the triangle inequality on every link of s.
void rigid_links(RobotSpec& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.06, 0.06), pos(0.1, 1.0);
  for (auto& L : s.links) {
    L.com = Vector3(u(rng), u(rng), u(rng));
    const double x = pos(rng) * 0.02 * L.mass, y = pos(rng) * 0.02 * L.mass, z = pos(rng) * 0.02 * L.mass;
    const Matrix3 Q = random_rotation(rng);
    L.inertia = Q * Vector3(y + z, x + z, x + y).asDiagonal() * Q.transpose();
  }
}

// The paper's D-H chain with rigid_links() and a tool offset.
RobotSpec rigid_spec(unsigned seed) {
  RobotSpec s = paper_spec();
  rigid_links(s, seed);
  s.tool.R = Eigen::AngleAxisd(0.4, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  s.tool.p = Vector3(0.01, -0.02, 0.08);
  return s;
}

std::vector<VectorX> random_qs(unsigned seed, int count, double range = kPi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-range, range);
  std::vector<VectorX> out;
  for (int k = 0; k < count; ++k) {
    VectorX q(6);
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    out.push_back(q);
  }
  return out;
}

class RobotOracle : public ::testing::TestWithParam<int> {
 protected:
  RobotSpec spec() const { return GetParam() == 0 ? paper_spec() : rigid_spec(GetParam()); }
};

TEST_P(RobotOracle, FkMatchesModifiedDhProduct) {
  const RobotSpec s = spec();
  RobotSolver solver{RobotModel(s)};
  for (const VectorX& q : random_qs(1, 50)) {
    const Matrix4 T = dh_fk(s, q);
    const Pose P = solver.fk(q);
    EXPECT_LT((P.p - T.topRightCorner<3, 1>()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((P.R - T.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-12);
    const auto F = dh_frames(s, q);
    for (int i = 0; i <= 6; ++i) {
      const Pose L = solver.link_pose(q, i);
      EXPECT_LT((L.p - F[i].topRightCorner<3, 1>()).cwiseAbs().maxCoeff(), 1e-12) << "link " << i;
      EXPECT_LT((L.R - F[i].topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-12) << "link " << i;
    }
  }
}

TEST_P(RobotOracle, JacobianMatchesFiniteDifferences) {
  const RobotSpec s = spec();
  RobotSolver solver{RobotModel(s)};
  const double h = 1e-6;
  for (const VectorX& q : random_qs(2, 20)) {
    const Matrix4 T0 = dh_fk(s, q);
    Eigen::Matrix<double, 6, 6> Jfd;
    for (int j = 0; j < 6; ++j) {
      VectorX e = VectorX::Zero(6);
      e[j] = h;
      const Matrix4 Tp = dh_fk(s, q + e), Tm = dh_fk(s, q - e);
      Jfd.block<3, 1>(0, j) = (Tp.topRightCorner<3, 1>() - Tm.topRightCorner<3, 1>()) / (2 * h);
      const Matrix3 dR = (Tp.topLeftCorner<3, 3>() - Tm.topLeftCorner<3, 3>()) / (2 * h);
      Jfd.block<3, 1>(3, j) = unskew(dR * T0.topLeftCorner<3, 3>().transpose());
    }
    const tetraj::Matrix6X J = solver.jacobian(q);
    ASSERT_EQ(J.cols(), 6);
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-7);
    // fk_jacobian gives the same pose and Jacobian in one pass
    Pose P;
    tetraj::Matrix6X J2(6, 6);
    solver.fk_jacobian(q, P, J2);
    EXPECT_LT((J2 - J).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((P.p - T0.topRightCorner<3, 1>()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_P(RobotOracle, JdotQdotMatchesFiniteDifferenceAlongQd) {
  const RobotSpec s = spec();
  RobotSolver solver{RobotModel(s)};
  const auto qds = random_qs(30, 10, 1.5);
  const auto qs = random_qs(3, 10);
  const double h = 1e-6;
  for (size_t k = 0; k < qs.size(); ++k) {
    const VectorX &q = qs[k], &qd = qds[k];
    const tetraj::Vector6 expected =
        (solver.jacobian(q + h * qd) - solver.jacobian(q - h * qd)) * qd / (2 * h);
    EXPECT_LT((solver.jdot_qdot(q, qd) - expected).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST_P(RobotOracle, GravityIsGradientOfPotentialEnergy) {
  const RobotSpec s = spec();
  RobotSolver solver{RobotModel(s)};
  const double h = 1e-6;
  for (const VectorX& q : random_qs(4, 20)) {
    VectorX expected(6);
    for (int j = 0; j < 6; ++j) {
      VectorX e = VectorX::Zero(6);
      e[j] = h;
      expected[j] = (potential(s, q + e) - potential(s, q - e)) / (2 * h);
    }
    EXPECT_LT((solver.gravity_torque(q) - expected).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((solver.rnea(q, VectorX::Zero(6), VectorX::Zero(6)) - expected).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST_P(RobotOracle, KineticEnergyAndMassMatrix) {
  const RobotSpec s = spec();
  RobotSolver solver{RobotModel(s)};
  const auto qds = random_qs(50, 20, 1.5);
  const auto qs = random_qs(5, 20);
  for (size_t k = 0; k < qs.size(); ++k) {
    const Eigen::MatrixXd M = solver.mass_matrix(qs[k]);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    const double T = 0.5 * qds[k].dot(M * qds[k]);
    const double expected = kinetic(s, qs[k], qds[k]);
    EXPECT_NEAR(T, expected, 1e-8 * std::abs(expected) + 1e-12);
    if (GetParam() != 0) {  // point masses leave joint 6 without inertia
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()));
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    }
  }
}

TEST_P(RobotOracle, InverseDynamicsAddsViscousFriction) {
  const RobotSpec s = spec();
  RobotSolver solver{RobotModel(s)};
  const auto qs = random_qs(6, 5), qds = random_qs(60, 5, 1.0), qdds = random_qs(61, 5, 2.0);
  for (size_t k = 0; k < qs.size(); ++k) {
    VectorX mu(6);
    for (int i = 0; i < 6; ++i) mu[i] = s.joints[i].viscous;
    const VectorX expected = solver.rnea(qs[k], qds[k], qdds[k]) + mu.cwiseProduct(qds[k]);
    EXPECT_LT((solver.inverse_dynamics(qs[k], qds[k], qdds[k]) - expected).cwiseAbs().maxCoeff(), 1e-12);
    // power identity along q(t) = q + t qd + t^2/2 qdd: d/dt(T + V) = qd^T rnea
    auto energy = [&](double t) {
      const VectorX qq = qs[k] + t * qds[k] + 0.5 * t * t * qdds[k], vv = qds[k] + t * qdds[k];
      return 0.5 * vv.dot(solver.mass_matrix(qq) * vv) + potential(s, qq);
    };
    const double h = 1e-4;
    const double dE = (-energy(2 * h) + 8 * energy(h) - 8 * energy(-h) + energy(-2 * h)) / (12 * h);
    const double power = qds[k].dot(solver.rnea(qs[k], qds[k], qdds[k]));
    EXPECT_NEAR(dE, power, 1e-7 * std::max(1.0, std::abs(power)));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotOracle, ::testing::Values(0, 7, 21));

// path_terms' one pass with three right-hand sides against KDL's ChainIdSolver_RNE (an independent
// recursion) by the affinity of the RNEA in qdd and gravity: c = RNEA(q, 0, 0), a = RNEA(q, 0, g1) - c,
// b = RNEA(q, g1, g2) - c; and a = M(q) g1. On rigid links (the paper's point masses at the frame origins
// leave the recursions' centre-of-mass and inertia terms at zero), of the D-H chain and of the general
// chain (tilted joint axes).
TEST(RobotSolver, PathTermsEqualThreeKdlRneaCallsAndTheMassMatrix) {
  RobotSpec general = tetraj::testing::general_chain_spec();
  rigid_links(general, 21);
  for (const RobotSpec& spec : {rigid_spec(7), general}) {
    RobotSolver solver{RobotModel(spec)};
    const auto qs = random_qs(8, 30), g1s = random_qs(80, 30, 2.0), g2s = random_qs(81, 30, 2.0);
    for (size_t k = 0; k < qs.size(); ++k) {
      const VectorX &q = qs[k], &g1 = g1s[k], &g2 = g2s[k];
      VectorX a, b, c;
      solver.path_terms(q, g1, g2, a, b, c);
      const VectorX zero = VectorX::Zero(6);
      VectorX t0, t1, t2;
      solver.kdl_rnea(q, zero, zero, t0);
      solver.kdl_rnea(q, zero, g1, t1);
      solver.kdl_rnea(q, g1, g2, t2);
      const double scale = 1.0 + t0.norm() + t1.norm() + t2.norm();
      EXPECT_LT((c - t0).norm(), 1e-12 * scale) << spec.name << " trial " << k;
      EXPECT_LT((a - (t1 - t0)).norm(), 1e-12 * scale) << spec.name << " trial " << k;
      EXPECT_LT((b - (t2 - t0)).norm(), 1e-12 * scale) << spec.name << " trial " << k;
      const Eigen::MatrixXd M = solver.mass_matrix(q);
      EXPECT_LT((a - M * g1).norm(), 1e-12 * (1.0 + M.norm() * g1.norm())) << spec.name;
    }
  }
}

TEST(RobotModel, BadSpecThrows) {
  {
    RobotSpec s = paper_spec();
    s.dh.pop_back();
    EXPECT_THROW(RobotModel{s}, std::invalid_argument);
  }
  {
    RobotSpec s = paper_spec();
    s.links[1].mass = -1.0;
    EXPECT_THROW(RobotModel{s}, std::invalid_argument);
  }
  {
    RobotSpec s = paper_spec();
    s.joints[2].qd_max = 0.0;
    EXPECT_THROW(RobotModel{s}, std::invalid_argument);
  }
  {
    RobotSpec s = paper_spec();
    s.joints[3].viscous = -0.5;
    EXPECT_THROW(RobotModel{s}, std::invalid_argument);
  }
}

// Each bad field is refused with a message naming it (what the Python config maps to its keys).
TEST(RobotModel, BadSpecNamesTheField) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    std::function<void(RobotSpec&)> set;
  };
  const std::vector<Case> cases = {
      {"RobotSpec.links[1].mass", [nan](RobotSpec& s) { s.links[1].mass = nan; }},
      {"RobotSpec.links[0].inertia", [](RobotSpec& s) { s.links[0].inertia << 1, 2, 0, 0, 1, 0, 0, 0, 1; }},
      {"RobotSpec.links[0].inertia", [](RobotSpec& s) { s.links[0].inertia << 1, 2, 0, 2, 1, 0, 0, 0, 1; }},
      {"RobotSpec.links[2].inertia",
       [](RobotSpec& s) { s.links[2].inertia = Eigen::Vector3d(0.1, 0.1, 0.5).asDiagonal(); }},
      {"RobotSpec.joints[0].tau_max", [nan](RobotSpec& s) { s.joints[0].tau_max = nan; }},
      {"RobotSpec.joints[5].qdd_max", [](RobotSpec& s) { s.joints[5].qdd_max = -1.5; }},
      {"RobotSpec.joints[1].viscous", [inf](RobotSpec& s) { s.joints[1].viscous = inf; }},
      {"RobotSpec.dh[3].d", [inf](RobotSpec& s) { s.dh[3].d = inf; }},
      {"RobotSpec.joints", [](RobotSpec& s) { s.joints.pop_back(); }},
      {"RobotSpec.joints[0].qd_max", [](RobotSpec& s) { s.joints[0].qd_max = 0.0; }},
      {"RobotSpec.joints[4].q_min/q_max", [](RobotSpec& s) { s.joints[4].q_min = s.joints[4].q_max = 1.0; }},
      {"RobotSpec.joints[2].jerk_max", [](RobotSpec& s) { s.joints[2].jerk_max = 0.0; }},
      {"RobotSpec.tool.R", [](RobotSpec& s) { s.tool.R(0, 0) = 2.0; }},
      {"RobotSpec.tool.p", [nan](RobotSpec& s) { s.tool.p.x() = nan; }},
      {"RobotSpec.gravity", [inf](RobotSpec& s) { s.gravity.z() = inf; }},
      {"RobotSpec.dh[1].alpha", [nan](RobotSpec& s) { s.dh[1].alpha = nan; }},
      {"RobotSpec.links[3].com", [nan](RobotSpec& s) { s.links[3].com.y() = nan; }},
  };
  for (const Case& c : cases) {
    RobotSpec s = paper_spec();
    c.set(s);
    try {
      RobotModel model(s);
      ADD_FAILURE() << "no exception for " << c.field;
    } catch (const tetraj::InputError& e) {
      // field() structured, detail() the message without it, what() both (docs/errors.md quotes it).
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_EQ(std::string(e.what()), e.field() + ": " + e.detail());
      EXPECT_EQ(e.detail().rfind("expected ", 0), 0u) << e.detail();
    }
  }
  // A massless link (mass 0) and an unlimited joint (inf) are accepted.
  RobotSpec s = paper_spec();
  s.links[5].mass = 0.0;
  s.joints[5].tau_max = inf;
  EXPECT_NO_THROW(RobotModel{s});
}

TEST(RobotSolver, BadArgumentsNameTheArgument) {
  RobotSolver solver{RobotModel(paper_spec())};
  try {
    solver.fk(VectorX::Zero(5));
    ADD_FAILURE() << "no exception";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.field(), "RobotSolver.q");
    EXPECT_EQ(e.detail(), "expected 6 values (one per joint), got 5");
    EXPECT_STREQ(e.what(), "RobotSolver.q: expected 6 values (one per joint), got 5");
  }
  try {
    solver.rnea(VectorX::Zero(6), VectorX::Zero(7), VectorX::Zero(6));
    ADD_FAILURE() << "no exception";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.field(), "RobotSolver.qd");
  }
  try {
    VectorX a, b, c;
    solver.path_terms(VectorX::Zero(6), VectorX::Zero(5), VectorX::Zero(6), a, b, c);
    ADD_FAILURE() << "no exception";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.field(), "RobotSolver.g1");
    EXPECT_EQ(e.detail(), "expected 6 values (one per joint), got 5");
  }
  try {
    solver.link_pose(VectorX::Zero(6), 7);
    ADD_FAILURE() << "no exception";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.field(), "RobotSolver.link_pose.i");
    EXPECT_STREQ(e.what(), "RobotSolver.link_pose.i: expected in [0, 6], got 7");
  }
}

TEST(RobotModel, LimitVectors) {
  const RobotModel model(paper_spec());
  EXPECT_EQ(model.dof(), 6);
  EXPECT_DOUBLE_EQ(model.tau_max()[1], 65.0);
  EXPECT_DOUBLE_EQ(model.viscous()[0], 10.0);
  EXPECT_DOUBLE_EQ(model.qdd_max()[5], 1.5);
  EXPECT_DOUBLE_EQ(model.qd_max()[4], 1.0);
}

// rpy_angles() inverts rpy(): random angles in the principal ranges come back to 1e-12, and a
// rotation built another way (an axis-angle) gives angles whose rpy() is that rotation.
TEST(Rotations, RpyAnglesInvertRpy) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> full(-3.1, 3.1), half(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double r = full(rng), p = half(rng), y = full(rng);
    const Vector3 a = tetraj::rpy_angles(tetraj::rpy(r, p, y));
    EXPECT_NEAR(a.x(), r, 1e-12);
    EXPECT_NEAR(a.y(), p, 1e-12);
    EXPECT_NEAR(a.z(), y, 1e-12);
    const Matrix3 R = Eigen::AngleAxisd(full(rng), Vector3(full(rng), full(rng), full(rng)).normalized())
                          .toRotationMatrix();
    const Vector3 b = tetraj::rpy_angles(R);
    EXPECT_LT((tetraj::rpy(b.x(), b.y(), b.z()) - R).norm(), 1e-12);
  }
  // Closed forms: a pure pitch of 90 deg, and Rz(y) alone.
  EXPECT_NEAR(tetraj::rpy_angles(tetraj::rot_y(kPi / 2)).y(), kPi / 2, 1e-15);
  EXPECT_NEAR(tetraj::rpy_angles(tetraj::rot_z(-2.5)).z(), -2.5, 1e-15);
  EXPECT_TRUE(tetraj::is_rotation(tetraj::rpy(0.1, 0.2, 0.3)));
  EXPECT_FALSE(tetraj::is_rotation(Matrix3(Vector3(1, 1, -1).asDiagonal())));  // a reflection
  EXPECT_FALSE(tetraj::is_rotation(2.0 * Matrix3::Identity()));
}

// Pose composition equals the product of the homogeneous 4x4 matrices.
TEST(Rotations, PoseProductIsTheMatrixProduct) {
  auto homogeneous = [](const Pose& x) {
    Matrix4 T = Matrix4::Identity();
    T.topLeftCorner<3, 3>() = x.R;
    T.topRightCorner<3, 1>() = x.p;
    return T;
  };
  Pose a, b;
  a.R = tetraj::rpy(0.3, -0.7, 1.9);
  a.p = Vector3(0.1, -0.2, 0.35);
  b.R = tetraj::rpy(-1.2, 0.4, -0.5);
  b.p = Vector3(-0.05, 0.6, 0.02);
  const Pose c = a * b;
  EXPECT_LT((homogeneous(c) - homogeneous(a) * homogeneous(b)).norm(), 1e-15);
  const Vector3 x(0.3, 0.2, -0.1);
  EXPECT_LT((c.R * x + c.p - (a.R * (b.R * x + b.p) + a.p)).norm(), 1e-15);
}

// The inertia and rotation messages show the value, numbers in their shortest form.
TEST(RobotModel, BadMatricesAreShown) {
  auto detail = [](const std::function<void(RobotSpec&)>& set) {
    RobotSpec s = paper_spec();
    set(s);
    try {
      RobotModel model(s);
    } catch (const tetraj::InputError& e) {
      return e.detail();
    }
    return std::string("no exception");
  };
  EXPECT_EQ(detail([](RobotSpec& s) { s.links[0].inertia << 1, 2, 3, 4, 5, 6, 7, 8, 9; }),
            "expected a symmetric 3x3 inertia [kg m^2], got [[1, 2, 3], [4, 5, 6], [7, 8, 9]]");
  EXPECT_EQ(detail([](RobotSpec& s) { s.links[0].inertia = Vector3(1, -0.5, 1).asDiagonal(); }),
            "expected a positive semi-definite inertia [kg m^2], got [[1, 0, 0], [0, -0.5, 0], [0, 0, 1]] "
            "(smallest eigenvalue -0.5)");
  EXPECT_EQ(
      detail([](RobotSpec& s) { s.links[2].inertia = Vector3(0.1, 0.1, 0.5).asDiagonal(); }),
      "expected a physical inertia, got principal moments [0.1, 0.1, 0.5] violating the triangle inequality");
  EXPECT_EQ(
      detail([](RobotSpec& s) { s.tool.R(0, 0) = 2.0; }),
      "expected a rotation matrix (orthonormal to 1e-9, det +1), got [[2, 0, 0], [0, 1, 0], [0, 0, 1]]");
}

}  // namespace
