// robot_from_urdf on tests/data/arm3.urdf against a hand-written product of the file's transforms
// (typed in below from the XML, not parsed), the gravity torque against the gradient of the potential
// energy of the unlumped URDF links, the lumping of fixed links, the limits, and the refusals.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../examples/paper_problem.hpp"
#include "tetraj/robot.hpp"
#include "tetraj/urdf.hpp"

namespace {

using tetraj::Matrix3;
using tetraj::Pose;
using tetraj::RobotModel;
using tetraj::RobotSolver;
using tetraj::UrdfChain;
using tetraj::UrdfOptions;
using tetraj::Vector3;
using tetraj::VectorX;
using Matrix4 = Eigen::Matrix4d;

const std::string kArm3 = std::string(TETRAJ_SOURCE_DIR) + "/tests/data/arm3.urdf";
const double kPi = 3.14159265358979323846;

// ---- oracle: the URDF's transforms, typed in from tests/data/arm3.urdf -------------------------

// URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z: R = Rz Ry Rx.
Matrix3 urdf_rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Vector3::UnitZ()) * Eigen::AngleAxisd(p, Vector3::UnitY()) *
          Eigen::AngleAxisd(r, Vector3::UnitX()))
      .toRotationMatrix();
}
Matrix4 origin(double x, double y, double z, double r, double p, double yw) {
  Matrix4 T = Matrix4::Identity();
  T.topLeftCorner<3, 3>() = urdf_rpy(r, p, yw);
  T.topRightCorner<3, 1>() = Vector3(x, y, z);
  return T;
}
Matrix4 rot(const Vector3& axis, double q) {
  Matrix4 T = Matrix4::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
  return T;
}

// One URDF link with its <inertial>, and its pose in the base_link frame at q.
struct OracleLink {
  double mass;
  Matrix4 inertial_origin;
  Matrix3 I;  // about the centre of mass, in the inertial frame
};

Matrix3 inertia(double xx, double xy, double xz, double yy, double yz, double zz) {
  Matrix3 I;
  I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return I;
}

// Poses of link1, link2, link2b, link3, sensor, tool_link in the base_link frame.
std::vector<Matrix4> arm3_poses(const VectorX& q) {
  const Matrix4 T1 = origin(0, 0, 0.2, 0, 0, 0.1) * rot(Vector3(0, 0, 1), q(0));
  const Matrix4 T2 = T1 * origin(0.05, 0, 0.15, 1.2, -0.4, 0.25) * rot(Vector3(0, 1, 1), q(1));
  const Matrix4 T2b = T2 * origin(0.3, 0, 0, 0, 0.5, 0);
  const Matrix4 T3 = T2b * origin(0, 0.02, 0.1, -0.3, 0, 0.7) * rot(Vector3(1, 0, 0), q(2));
  const Matrix4 Ts = T3 * origin(0.02, 0.04, 0, 0.5, 0.5, 0);
  const Matrix4 Tt = T3 * origin(0.12, 0, 0, kPi, 0.2, 0);
  return {T1, T2, T2b, T3, Ts, Tt};
}

std::vector<OracleLink> arm3_links() {
  return {
      {1.5, origin(0.01, 0.02, 0.1, 0.2, 0.1, -0.3), inertia(0.010, 0.001, -0.0005, 0.012, 0.0008, 0.008)},
      {1.2, origin(0.15, -0.01, 0.02, -0.1, 0.3, 0.2),
       inertia(0.002, 0.0002, 0.0001, 0.011, -0.0003, 0.0105)},
      {0.4, origin(0.02, 0.01, -0.03, 0.4, 0, 0.1), inertia(0.0006, 0, 0.00005, 0.0005, 0, 0.0007)},
      {0.8, origin(0.05, 0, 0.01, 0, 0, 0.5), inertia(0.0008, 0.0001, 0, 0.0015, 0.0001, 0.0012)},
      {0.2, origin(0, 0, 0.01, 0, 0, 0), inertia(0.0001, 0, 0, 0.0001, 0, 0.00015)},
      {0.1, origin(0, 0, 0.02, 0, 0, 0), inertia(0.00002, 0, 0, 0.00002, 0, 0.00001)},
  };
}

double potential(const VectorX& q, const Vector3& g) {
  const auto T = arm3_poses(q);
  const auto L = arm3_links();
  double V = 0;
  for (size_t k = 0; k < L.size(); ++k)
    V -= L[k].mass * g.dot((T[k] * L[k].inertial_origin).topRightCorner<3, 1>());
  return V;
}

Matrix4 to4(const Pose& P) {
  Matrix4 T = Matrix4::Identity();
  T.topLeftCorner<3, 3>() = P.R;
  T.topRightCorner<3, 1>() = P.p;
  return T;
}

UrdfChain load_arm3() { return tetraj::robot_from_urdf_file(kArm3, UrdfOptions{"base_link", "tool_link"}); }

// The chain's spec with the acceleration limits URDF does not have.
RobotModel arm3_model() {
  UrdfChain c = load_arm3();
  for (auto& j : c.spec.joints) j.qdd_max = 5.0;
  return RobotModel(c.spec);
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// f throws a tetraj::InputError whose message mentions `needle` and, when `field` is given, whose
// field() is `field`.
void expect_throws_with(const std::function<void()>& f, const std::string& needle,
                        const std::string& field = "") {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning: " << needle;
  } catch (const tetraj::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    if (!field.empty()) EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(e.detail()), std::string::npos) << e.what();
  }
}

// ---- tests -----------------------------------------------------------------------------------

TEST(Urdf, ChainStructureAndLimits) {
  const UrdfChain c = load_arm3();
  ASSERT_EQ(c.spec.dof(), 3);
  EXPECT_TRUE(c.spec.dh.empty());
  EXPECT_EQ(c.spec.name, "arm3");
  EXPECT_EQ(c.joint_names, (std::vector<std::string>{"j1", "j2", "j3"}));
  EXPECT_EQ(c.link_names, (std::vector<std::string>{"link1", "link2", "link3"}));
  EXPECT_EQ(c.dropped_links, (std::vector<std::string>{"finger"}));
  const auto& J = c.spec.joints;
  EXPECT_EQ(J[0].qd_max, 2.0);
  EXPECT_EQ(J[0].tau_max, 40.0);
  EXPECT_EQ(J[0].q_min, -3.0);
  EXPECT_EQ(J[0].q_max, 3.0);
  EXPECT_EQ(J[0].viscous, 0.5);
  EXPECT_EQ(J[1].qd_max, 1.5);
  EXPECT_EQ(J[1].q_min, -2.0);
  EXPECT_EQ(J[1].q_max, 2.5);
  EXPECT_EQ(J[1].viscous, 0.3);
  // continuous: velocity and effort from <limit>, no position limits
  EXPECT_EQ(J[2].qd_max, 3.0);
  EXPECT_EQ(J[2].tau_max, 10.0);
  EXPECT_TRUE(std::isinf(J[2].q_min) && J[2].q_min < 0);
  EXPECT_TRUE(std::isinf(J[2].q_max) && J[2].q_max > 0);
  EXPECT_EQ(J[2].viscous, 0.1);
  for (const auto& j : J) EXPECT_TRUE(std::isinf(j.qdd_max));  // not in URDF
  // the non-unit <axis xyz="0 1 1"> is normalised
  EXPECT_NEAR((c.spec.frames[1].axis - Vector3(0, 1, 1).normalized()).norm(), 0.0, 1e-15);
}

TEST(Urdf, FkMatchesProductOfUrdfTransforms) {
  RobotSolver solver(arm3_model());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    VectorX q(3);
    for (int i = 0; i < 3; ++i) q(i) = u(rng);
    const auto T = arm3_poses(q);
    EXPECT_LT((to4(solver.fk(q)) - T[5]).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((to4(solver.link_pose(q, 1)) - T[0]).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((to4(solver.link_pose(q, 2)) - T[1]).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((to4(solver.link_pose(q, 3)) - T[3]).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Urdf, FixedLinksAreLumpedIntoTheMovingLink) {
  // Link 2 = link2 + link2b (fixed on the chain); link 3 = link3 + sensor + tool_link (the finger,
  // behind a prismatic joint, is dropped). Mass and first moment by hand, in the joint frame.
  const UrdfChain c = load_arm3();
  const VectorX q0 = VectorX::Zero(3);
  const auto T = arm3_poses(q0);
  const auto L = arm3_links();
  auto com_in = [&](int frame, int k) {
    const Matrix4 rel = T[static_cast<size_t>(frame)].inverse() * T[static_cast<size_t>(k)] *
                        L[static_cast<size_t>(k)].inertial_origin;
    return Vector3(rel.topRightCorner<3, 1>());
  };
  EXPECT_NEAR(c.spec.links[0].mass, 1.5, 1e-15);
  EXPECT_NEAR(c.spec.links[1].mass, 1.6, 1e-15);
  EXPECT_NEAR(c.spec.links[2].mass, 1.1, 1e-15);
  const Vector3 c1 = com_in(0, 0);
  const Vector3 c2 = (1.2 * com_in(1, 1) + 0.4 * com_in(1, 2)) / 1.6;
  const Vector3 c3 = (0.8 * com_in(3, 3) + 0.2 * com_in(3, 4) + 0.1 * com_in(3, 5)) / 1.1;
  EXPECT_LT((c.spec.links[0].com - c1).norm(), 1e-14);
  EXPECT_LT((c.spec.links[1].com - c2).norm(), 1e-14);
  EXPECT_LT((c.spec.links[2].com - c3).norm(), 1e-14);
  // A single link: its inertia is the <inertial> rotated into the link frame.
  const Matrix3 R1 = L[0].inertial_origin.topLeftCorner<3, 3>();
  EXPECT_LT((c.spec.links[0].inertia - R1 * L[0].I * R1.transpose()).norm(), 1e-15);
  // The tool is tool_link's frame in link3's frame.
  EXPECT_LT((to4(c.spec.tool) - origin(0.12, 0, 0, kPi, 0.2, 0)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Urdf, GravityTorqueIsGradientOfUnlumpedPotential) {
  RobotSolver solver(arm3_model());
  const Vector3 g(0, 0, -9.81);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 10; ++trial) {
    VectorX q(3);
    for (int i = 0; i < 3; ++i) q(i) = u(rng);
    const VectorX G = solver.gravity_torque(q);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      VectorX qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const double dV = (potential(qp, g) - potential(qm, g)) / (2 * h);
      EXPECT_NEAR(G(j), dV, 1e-7 * (1 + std::abs(dV))) << "joint " << j;
    }
  }
}

TEST(Urdf, ViscousFrictionFromDamping) {
  RobotSolver solver(arm3_model());
  VectorX q(3), qd(3), z = VectorX::Zero(3);
  q << 0.3, -0.2, 0.5;
  qd << 0.7, -1.1, 0.4;
  const VectorX diff = solver.inverse_dynamics(q, qd, z) - solver.rnea(q, qd, z);
  EXPECT_NEAR(diff(0), 0.5 * 0.7, 1e-12);
  EXPECT_NEAR(diff(1), 0.3 * -1.1, 1e-12);
  EXPECT_NEAR(diff(2), 0.1 * 0.4, 1e-12);
}

TEST(Urdf, StringAndFileAgree) {
  const UrdfChain a = load_arm3();
  const UrdfChain b = tetraj::robot_from_urdf_string(read(kArm3), UrdfOptions{"base_link", "tool_link"});
  ASSERT_EQ(a.spec.dof(), b.spec.dof());
  for (int i = 0; i < a.spec.dof(); ++i) {
    EXPECT_EQ(a.spec.frames[i].origin.p, b.spec.frames[i].origin.p);
    EXPECT_EQ(a.spec.links[i].inertia, b.spec.links[i].inertia);
  }
}

TEST(Urdf, ShorterChainsAndTip) {
  // base_link -> link2b: two joints, the fixed link2b becomes the tool.
  const UrdfChain c = tetraj::robot_from_urdf_file(kArm3, UrdfOptions{"base_link", "link2b"});
  ASSERT_EQ(c.spec.dof(), 2);
  EXPECT_LT((to4(c.spec.tool) - origin(0.3, 0, 0, 0, 0.5, 0)).cwiseAbs().maxCoeff(), 1e-15);
  // link 2's body: link2 and link2b; everything below j3 is off the chain behind a moving joint.
  EXPECT_NEAR(c.spec.links[1].mass, 1.6, 1e-15);
  EXPECT_EQ(c.dropped_links.size(), 4u);  // link3, sensor, tool_link, finger
  // From the root: the fixed world_to_base joint is folded into j1's origin.
  const UrdfChain w = tetraj::robot_from_urdf_file(kArm3, UrdfOptions{"world", "tool_link"});
  const Matrix4 expect = origin(0.1, 0, 0.05, 0, 0, 0.3) * origin(0, 0, 0.2, 0, 0, 0.1);
  EXPECT_LT((to4(w.spec.frames[0].origin) - expect).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Urdf, GeneralFormOfDhRowsMatchesDh) {
  // The same robot written as D-H rows and as general joints (origin = the D-H transform, axis z)
  // gives the same FK and RNEA: the general path through KDL adds nothing of its own.
  tetraj::RobotSpec dh = tetraj::example::paper_spec();
  tetraj::RobotSpec gen = dh;
  gen.dh.clear();
  for (const auto& r : dh.dh) {
    tetraj::JointFrame f;
    f.origin.R =
        (Eigen::AngleAxisd(r.alpha, Vector3::UnitX()) * Eigen::AngleAxisd(r.theta_offset, Vector3::UnitZ()))
            .toRotationMatrix();
    f.origin.p = Eigen::AngleAxisd(r.alpha, Vector3::UnitX()) * Vector3(0, 0, r.d) + Vector3(r.a, 0, 0);
    gen.frames.push_back(f);
  }
  RobotSolver a{RobotModel(dh)}, b{RobotModel(gen)};
  VectorX q(6), qd(6), qdd(6);
  q << 0.3, -1.1, 0.9, 0.2, 0.5, -0.4;
  qd << 0.5, -0.3, 0.2, 0.8, -0.6, 0.1;
  qdd << 1.0, 0.5, -0.7, 0.2, 0.3, -0.9;
  EXPECT_LT((to4(a.fk(q)) - to4(b.fk(q))).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((a.inverse_dynamics(q, qd, qdd) - b.inverse_dynamics(q, qd, qdd)).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(Urdf, BadInputThrowsNamingTheProblem) {
  const std::string xml = read(kArm3);
  auto from = [](const std::string& text, const std::string& base, const std::string& tip) {
    return [=]() { tetraj::robot_from_urdf_string(text, UrdfOptions{base, tip}); };
  };
  expect_throws_with([] { tetraj::robot_from_urdf_file("/nonexistent/x.urdf", UrdfOptions{"a", "b"}); },
                     "cannot read the file '/nonexistent/x.urdf'", "robot_from_urdf_file.path");
  expect_throws_with(from("<robot name='x'><link", "a", "b"), "not a valid URDF", "urdf");
  expect_throws_with(from(xml, "nope", "tool_link"), "base_link: no link 'nope'", "UrdfOptions.base_link");
  expect_throws_with(from(xml, "base_link", "nope"), "tip_link: no link 'nope'", "UrdfOptions.tip_link");
  expect_throws_with(from(xml, "", "tool_link"), "base_link: expected the name of a link",
                     "UrdfOptions.base_link");
  expect_throws_with(from(xml, "link3", "link1"), "tip_link: 'link1' is not below base_link 'link3'",
                     "UrdfOptions.tip_link");
  expect_throws_with(from(xml, "link3", "finger"), "joint 'finger_joint': type prismatic is not supported",
                     "urdf.joints[finger_joint].type");
  expect_throws_with(from(xml, "link3", "tool_link"), "no revolute or continuous joint between",
                     "UrdfOptions.base_link/tip_link");
  expect_throws_with(from(replaced(xml, "<dynamics damping=\"0.5\" friction=\"0.0\"/>",
                                   "<dynamics damping=\"0.5\" friction=\"1.5\"/>"),
                          "base_link", "tool_link"),
                     "joint 'j1': <dynamics friction> = 1.5", "urdf.joints[j1].dynamics.friction");
  expect_throws_with(from(replaced(xml, "lower=\"-3.0\" upper=\"3.0\"", "lower=\"1.0\" upper=\"1.0\""),
                          "base_link", "tool_link"),
                     "joint 'j1': <limit lower upper> = [1, 1]", "urdf.joints[j1].limit");
  expect_throws_with(from(replaced(xml, "<dynamics damping=\"0.5\" friction=\"0.0\"/>",
                                   "<dynamics damping=\"-0.5\" friction=\"0.0\"/>"),
                          "base_link", "tool_link"),
                     "joint 'j1': <dynamics damping> = -0.5: expected >= 0 [N m s/rad]",
                     "urdf.joints[j1].dynamics.damping");
  // Coulomb friction can be dropped explicitly.
  UrdfOptions o{"base_link", "tool_link", true};
  const UrdfChain c =
      tetraj::robot_from_urdf_string(replaced(xml, "<dynamics damping=\"0.5\" friction=\"0.0\"/>",
                                              "<dynamics damping=\"0.5\" friction=\"1.5\"/>"),
                                     o);
  EXPECT_EQ(c.spec.joints[0].viscous, 0.5);
}

TEST(Urdf, GeneralSpecValidation) {
  UrdfChain c = load_arm3();
  for (auto& j : c.spec.joints) j.qdd_max = 1.0;
  tetraj::RobotSpec both = c.spec;
  both.dh.resize(3);
  expect_throws_with([&] { RobotModel m(both); }, "RobotSpec.dh/frames", "RobotSpec.dh/frames");
  tetraj::RobotSpec axis = c.spec;
  axis.frames[1].axis = Vector3(0, 1, 1);
  expect_throws_with([&] { RobotModel m(axis); }, "RobotSpec.frames[1].axis", "RobotSpec.frames[1].axis");
  tetraj::RobotSpec R = c.spec;
  R.frames[2].origin.R(0, 0) = 2.0;
  expect_throws_with([&] { RobotModel m(R); }, "RobotSpec.frames[2].origin.R",
                     "RobotSpec.frames[2].origin.R");
  tetraj::RobotSpec links = c.spec;
  links.links.pop_back();
  expect_throws_with([&] { RobotModel m(links); }, "RobotSpec.links: expected 3 (one per frame)",
                     "RobotSpec.links");
}

}  // namespace
