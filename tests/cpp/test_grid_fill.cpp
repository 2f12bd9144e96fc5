// The IK grid of a long path of short segments: its layout (steady lines at ik.ds, at least 3
// intervals; curved segments at least ik.min_nodes_per_segment), the coarse chain with its parallel
// fills (the same grid bit for bit on 1, 2 and 3 threads; every node the continuation's solution from
// its neighbour; a chain node on another branch than its fill gives way to the fill's), and the first
// failure in path order whatever the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "../../examples/paper_problem.hpp"
#include "tetraj/joint_path.hpp"
#include "tetraj/pose_path.hpp"

namespace {

using tetraj::JointPath;
using tetraj::Path;
using tetraj::RobotModel;
using tetraj::VectorX;

constexpr double kPi = 3.14159265358979323846;

// A raster of pose rows as a CAM program exports it: `passes` zig-zag passes along x of `per_pass` rows
// 1 mm apart, 10 mm between passes, on the paper's plane with its tool orientation (one 1 mm line a
// row, the corners rounded by 0.4 mm arcs).
Path raster(int passes, int per_pass) {
  tetraj::PoseTable t;
  t.source = "the raster";
  for (int k = 0; k < passes; ++k)
    for (int j = 0; j < per_pass; ++j) {
      tetraj::PoseRow r;
      const int i = k % 2 ? per_pass - 1 - j : j;
      r.pose.R = tetraj::rot_x(kPi);
      r.pose.p = tetraj::Vector3(0.25 + 1e-3 * i, -0.08 + 0.01 * k, -0.05);
      r.line = static_cast<int>(t.rows.size()) + 1;
      t.rows.push_back(r);
    }
  return tetraj::path_from_poses(t, 4e-4);
}

JointPath grid(const Path& path, int threads, const RobotModel& robot = tetraj::example::paper_robot()) {
  tetraj::IkOptions o;
  o.threads = threads;
  return JointPath(robot, path, tetraj::example::paper_seed(), o);
}

// Every table of the grid and its diagnostics, as doubles.
std::vector<double> digest(const JointPath& jp) {
  std::vector<double> d;
  auto add = [&](const auto& m) { d.insert(d.end(), m.data(), m.data() + m.size()); };
  const tetraj::JointPathTable t = jp.table();
  for (const auto* m : {&t.q, &t.dq, &t.ddq, &t.a, &t.b, &t.c, &t.dddq}) add(*m);
  add(t.s);
  add(t.sigma_min);
  add(t.residual);
  const tetraj::JointPathDiagnostics& g = jp.diagnostics();
  d.insert(d.end(), {g.min_sigma, g.min_sigma_s, g.max_residual, static_cast<double>(g.max_iterations)});
  add(g.q_min);
  add(g.q_max);
  return d;
}

// 1 mm rows get 3 intervals (ik.ds is 1 mm: ceil(1) = 1, raised to the cubic stencil's 3), the 0.4 mm
// corner arcs ik.min_nodes_per_segment (8); every segment's ends are nodes (a node at each junction,
// where g'' jumps), shared in s by the two segments.
TEST(GridFill, SteadyRowsAtTheSpacingCurvedSegmentsAtTheMinimum) {
  const Path path = raster(6, 41);
  const JointPath jp = grid(path, 2);
  const std::vector<int>& off = jp.segment_offsets();
  int rows = 0, arcs = 0;
  const std::vector<tetraj::JointPathNode> nodes = jp.nodes();
  for (int k = 0; k < path.num_segments(); ++k) {
    const int m = off[static_cast<size_t>(k) + 1] - off[static_cast<size_t>(k)] - 1;
    const double L = path.segment(k).length();
    if (path.segment(k).kind() == "line") {
      ++rows;
      EXPECT_EQ(m, std::max(3, static_cast<int>(std::ceil(L / 1e-3 - 1e-9)))) << k;
    } else {
      ++arcs;
      EXPECT_EQ(m, 8) << k << " " << path.segment(k).kind();
    }
    EXPECT_DOUBLE_EQ(nodes[static_cast<size_t>(off[static_cast<size_t>(k)])].s, path.boundaries()[k]);
    EXPECT_DOUBLE_EQ(nodes[static_cast<size_t>(off[static_cast<size_t>(k) + 1] - 1)].s,
                     path.boundaries()[static_cast<size_t>(k) + 1]);
  }
  EXPECT_EQ(arcs, 2 * 5);
  EXPECT_GT(rows, 6 * 38);
}

// The coarse chain, its fills (in rounds of 128) and their order do not depend on the workers: 1, 2
// and 3 threads give the same grid, bit for bit, on a path of ~1300 segments and ~5500 nodes.
TEST(GridFill, ARasterDoesNotDependOnTheThreadCount) {
  const Path path = raster(16, 81);
  const std::vector<double> one = digest(grid(path, 1));
  ASSERT_GT(grid(path, 1).num_nodes(), 2u * 16u * 128u);
  for (int threads : {2, 3}) {
    const std::vector<double> other = digest(grid(path, threads));
    ASSERT_EQ(one.size(), other.size());
    size_t differ = 0;
    for (size_t k = 0; k < one.size(); ++k) differ += std::memcmp(&one[k], &other[k], sizeof(double)) != 0;
    EXPECT_EQ(differ, 0u) << threads << " threads";
  }
}

// Every node is the solution the continuation reaches from its neighbour (a fresh IK from the previous
// node's q, to 1e-13, moves it by < 1e-9 rad): the fills and the chain are on one branch throughout, and
// each node took at most 4 Newton steps (1-2 for a fill's node; a chain node, 16 nodes on from the
// parabola through the chain's last three, up to 4 where that stride crosses a corner arc).
TEST(GridFill, EveryNodeIsTheContinuationFromItsNeighbour) {
  const Path path = raster(12, 61);
  const JointPath jp = grid(path, 2);
  const RobotModel robot = tetraj::example::paper_robot();
  tetraj::RobotSolver solver(robot);
  tetraj::IkOptions tight;
  tight.tolerance = 1e-13;
  const std::vector<tetraj::JointPathNode> nodes = jp.nodes();
  double worst = 0.0;
  for (size_t i = 1; i < nodes.size(); ++i) {
    const tetraj::PathSample ps = path.eval_on(nodes[i].segment, nodes[i].s);
    const tetraj::IkResult ik =
        tetraj::solve_ik(solver, {ps.orientation.R, ps.point.p}, nodes[i - 1].q, tight);
    ASSERT_TRUE(ik.converged) << i;
    worst = std::max(worst, (ik.q - nodes[i].q).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LE(jp.diagnostics().max_iterations, 4);
}

// A joint limit crossed on a stretch in the middle of the path: the error names the first node past it
// in path order (found on the grid without the limit), whatever the thread count, though the fills
// after it fail too.
TEST(GridFill, TheFirstLimitCrossingInPathOrderIsTheError) {
  const Path path = tetraj::example::paper_path();
  const JointPath free = grid(path, 2);
  const std::vector<tetraj::JointPathNode> nodes = free.nodes();
  const int j = 0;
  // (a level halfway up joint 1's range on this path, between two adjacent nodes' values)
  const double mid = 0.5 * (free.diagnostics().q_min(j) + free.diagnostics().q_max(j));
  size_t first = 0;
  while (nodes[first].q(j) <= mid) ++first;
  ASSERT_GT(first, 100u);
  size_t past = 0;
  for (const tetraj::JointPathNode& nd : nodes) past += nd.q(j) > mid;
  ASSERT_GT(past, 100u);  // many fills fail
  tetraj::RobotSpec spec = tetraj::example::paper_spec();
  spec.joints[j].q_max = 0.5 * (nodes[first - 1].q(j) + nodes[first].q(j));
  for (int threads : {1, 2}) {
    try {
      grid(path, threads, RobotModel(spec));
      ADD_FAILURE() << "no error on " << threads << " threads";
    } catch (const tetraj::PathError& e) {
      EXPECT_EQ(e.s, nodes[first].s) << threads << " threads: " << e.what();
      EXPECT_EQ(e.segment, nodes[first].segment);
      EXPECT_EQ(e.joint, j);
    }
  }
}

// A line from the paper's start out of the robot's reach: the error is at the first unreachable node,
// whatever the thread count; the same line up to one node before it builds.
TEST(GridFill, AnUnreachablePoseIsReportedAtTheFirstFailingNode) {
  const Path paper = tetraj::example::paper_path();
  const tetraj::PathSample start = paper.eval(0.0);
  auto line = [&](double length) {
    return Path(
        {std::make_shared<tetraj::LineSegment>(start.point.p, start.point.p + length * start.point.dp)},
        std::make_shared<tetraj::ConstantOrientation>(start.orientation.R));
  };
  double s_fail[2] = {-1.0, -1.0};
  for (int threads : {1, 2}) {
    try {
      grid(line(2.0), threads);
      ADD_FAILURE() << "no error on " << threads << " threads";
    } catch (const tetraj::PathError& e) {
      s_fail[threads - 1] = e.s;
      EXPECT_NE(std::string(e.what()).find("IK failed at s="), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(s_fail[0], s_fail[1]);
  ASSERT_GT(s_fail[0], 0.05);
  EXPECT_NO_THROW(grid(line(s_fail[0] - 1e-3), 2));
}

// An arc in the arm's plane (q1 = 0) whose distance from the shoulder peaks 10 um short of the
// stretched arm's reach (a2 + |(a3, d4)|, the wrist centre being the flange): the elbow nearly
// straightens at the arc's middle, where the two elbow branches are ~0.05 rad apart. The bend's
// |q3 - q3_stretched| follows ~sqrt(10 um + k s^2): a V rounded over a few mm, which the 1 mm nodes
// resolve but the coarse chain's parabola over 16 mm strides extrapolates past its tip, onto the other
// elbow.
Path past_the_stretched_elbow() {
  const double reach = 0.295 + std::hypot(0.0973, 0.3435) - 1e-5, off = 0.3, half = 0.25;
  const tetraj::Vector3 centre(0.051 + off, 0.0, 0.0);  // 0.3 m out from the shoulder (joint 2's axis)
  const tetraj::Vector3 start = centre + (reach - off) * tetraj::Vector3(std::cos(half), 0.0, std::sin(half));
  return Path({std::make_shared<tetraj::ArcSegment>(centre, start, tetraj::Vector3(0, 1, 0), 2 * half)},
              std::make_shared<tetraj::ConstantOrientation>(tetraj::rot_x(kPi)));
}

// A coarse chain node on the other branch than its fill reaches (the fill's own is kept, the chain
// starts again from it): the grid is the continuation node by node along the path (each node's IK from
// the previous one, walked here from node 0 on its own), and the same bit for bit on 1, 2 and 3 threads.
TEST(GridFill, AChainNodeOnTheOtherElbowGivesWayToItsFill) {
  const Path path = past_the_stretched_elbow();
  const JointPath jp = grid(path, 2);
  const std::vector<tetraj::JointPathNode> nodes = jp.nodes();
  tetraj::RobotSolver solver(tetraj::example::paper_robot());
  tetraj::IkOptions tight;
  tight.tolerance = 1e-13;
  auto ik_at = [&](size_t i, const VectorX& from) {
    const tetraj::PathSample ps = path.eval_on(nodes[i].segment, nodes[i].s);
    const tetraj::IkResult ik = tetraj::solve_ik(solver, {ps.orientation.R, ps.point.p}, from, tight);
    EXPECT_TRUE(ik.converged) << i;
    return ik.q;
  };
  // The other elbow at the arc's middle: q3 mirrored about the stretch (-atan2(d4, a3)), within a
  // chain step's reach (< 0.5 rad, no jump) but not the same solution.
  const size_t mid = nodes.size() / 2;
  VectorX mirrored = nodes[mid].q;
  mirrored(2) = -2.0 * std::atan2(0.3435, 0.0973) - mirrored(2);
  const double apart = (ik_at(mid, mirrored) - nodes[mid].q).cwiseAbs().maxCoeff();
  EXPECT_GT(apart, 1e-2);
  EXPECT_LT(apart, 0.5);
  VectorX q = ik_at(0, nodes[0].q);
  double worst = 0.0;
  for (size_t i = 1; i < nodes.size(); ++i) {
    q = ik_at(i, q);
    worst = std::max(worst, (q - nodes[i].q).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);  // (the IK's 1e-10 over sigma_min ~1.5e-3; the other elbow is > 1e-2 away)
  const std::vector<double> one = digest(grid(path, 1));
  for (int threads : {2, 3}) {
    const std::vector<double> other = digest(grid(path, threads));
    ASSERT_EQ(one.size(), other.size());
    EXPECT_EQ(std::memcmp(one.data(), other.data(), one.size() * sizeof(double)), 0) << threads << " threads";
  }
}

}  // namespace
