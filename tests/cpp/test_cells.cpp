// Real cells from C++: the payload against the same body lumped into the last link by hand (the
// parallel-axis theorem written out), pose files (parsing, the blended path's closed-form length, the
// refusals naming the row), and the redundancy flow on the paper's robot with a free tool axis.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "../../examples/paper_problem.hpp"
#include "tetraj/joint_path.hpp"
#include "tetraj/pose_path.hpp"
#include "tetraj/robot.hpp"

namespace {

using namespace tetraj;
using namespace tetraj::example;

const double kPi = 3.14159265358979323846;

// The payload (tool frame) lumped into link n by hand: m, com and inertia about the new com in frame n.
LinkInertia lumped(const LinkInertia& L, const Pose& tool, const LinkInertia& P) {
  const Vector3 c_p = tool.R * P.com + tool.p;
  const double m = L.mass + P.mass;
  const Vector3 c = (L.mass * L.com + P.mass * c_p) / m;
  auto shift = [](double mass, const Vector3& d) {
    return Matrix3(mass * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose()));
  };
  LinkInertia out;
  out.mass = m;
  out.com = c;
  out.inertia =
      L.inertia + shift(L.mass, L.com - c) + tool.R * P.inertia * tool.R.transpose() + shift(P.mass, c_p - c);
  return out;
}

TEST(Payload, EqualsTheBodyLumpedIntoTheLastLink) {
  RobotSpec spec = paper_spec();
  spec.tool = Pose{rpy(0.3, -0.2, 0.5), Vector3(0.01, -0.02, 0.08)};
  spec.payload.mass = 1.7;
  spec.payload.com = Vector3(0.02, 0.01, -0.04);
  spec.payload.inertia = Vector3(0.003, 0.004, 0.002).asDiagonal();
  RobotSpec by_hand = spec;
  by_hand.payload = LinkInertia{};
  by_hand.links.back() = lumped(spec.links.back(), spec.tool, spec.payload);
  RobotSolver a{RobotModel(spec)}, b{RobotModel(by_hand)};
  const VectorX q = (VectorX(6) << 0.3, -1.1, 0.7, 0.2, -0.5, 1.3).finished();
  const VectorX qd = (VectorX(6) << 0.2, -0.4, 0.3, 0.5, -0.1, 0.6).finished();
  const VectorX qdd = (VectorX(6) << -0.7, 0.2, 0.9, -0.3, 0.4, 0.1).finished();
  EXPECT_LT((a.rnea(q, qd, qdd) - b.rnea(q, qd, qdd)).norm(), 1e-12);
  EXPECT_GT((a.rnea(q, qd, qdd) - RobotSolver(paper_robot()).rnea(q, qd, qdd)).norm(), 1.0);
}

TEST(Payload, RefusalsNameTheField) {
  RobotSpec spec = paper_spec();
  spec.payload.mass = -1.0;
  try {
    RobotModel m(spec);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "RobotSpec.payload.mass");
  }
  spec.payload.mass = 1.0;
  spec.payload.inertia = Vector3(0.1, 0.1, 0.5).asDiagonal();
  EXPECT_THROW(RobotModel{spec}, InputError);
}

TEST(PoseFile, ParsesAndBlends) {
  const std::string text =
      "# a comment\n\nx, y, z, roll, pitch, yaw\n0,0,0,3.14159265358979,0,0\n1,0,0,3.14159265358979,0,0\n"
      "1,1,0,3.14159265358979,0,0.5\n";
  const PoseTable t = parse_pose_csv(text, "t.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rotation, tetraj::PoseRotation::rpy);
  EXPECT_EQ(t.rows[0].line, 4);
  const double r = 0.1;
  const Path path = path_from_poses(t, r);
  EXPECT_NEAR(path.length(), 2.0 - 2.0 * r + r * kPi / 2.0, 1e-12);  // two edges minus r tan(45 deg) each
  const PathSample end = path.eval(path.length());
  EXPECT_LT((end.orientation.R - rpy(kPi, 0, 0.5)).norm(), 1e-9);
}

TEST(PoseFile, RefusalsNameTheRow) {
  const std::string head = "x,y,z,qw,qx,qy,qz\n";
  try {
    path_from_poses(parse_pose_csv(head + "0,0,0,1,0,0,0\n1,0,0,1,0,0,0\n1,0,0,1,0,0,0\n", "t.csv"), 0.1);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "PoseFile.rows");
    EXPECT_EQ(e.detail().rfind("row 3 (line 4 of t.csv): ", 0), 0u) << e.detail();
  }
  try {
    parse_pose_csv(head + "0,0,0,1,0,0,0\n1,0,0,2,0,0,0\n", "t.csv");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "PoseFile.rows: row 2 (line 3 of t.csv): expected a unit quaternion (norm 1 to 1e-3), got (qw, qx, "
        "qy, qz) = (2, 0, 0, 0) of norm 2");
  }
}

TEST(Redundancy, ToolAxisTaskHoldsPositionAndAxis) {
  RobotSpec spec = paper_spec();
  spec.tool = Pose{rot_y(0.3), Vector3(0, 0, 0.05)};
  const RobotModel robot(spec);
  IkOptions opt;
  opt.task = tetraj::IkTask::tool_axis;
  const Path path = paper_path();
  const JointPath jp(robot, path, paper_seed(), opt);
  ASSERT_TRUE(jp.redundant());
  RobotSolver solver(robot);
  double worst = 0.0;
  for (const JointPathNode& node : jp.nodes()) {
    const Pose T = solver.fk(node.q);
    const PathSample ps = path.eval_on(node.segment, node.s);
    const Vector3 a = T.R.col(2), a_d = ps.orientation.R.col(2);
    worst = std::max(worst, (T.p - ps.point.p).norm() + std::atan2(a.cross(a_d).norm(), a.dot(a_d)));
  }
  EXPECT_LE(worst, 1e-10);
  try {
    (void)tetraj::from_string<tetraj::IkTask>("axis");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "IkOptions.task: expected one of pose, tool_axis, got 'axis'");
  }
}

}  // namespace
