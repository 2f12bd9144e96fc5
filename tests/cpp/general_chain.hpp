// A general-form chain (URDF-like) for the C++ tests: the paper robot's links on tilted joint axes,
// rotated and offset joint frames, and a rotated tool. Shared by test_grid.cpp and test_ik.cpp.
#pragma once

#include "../../examples/paper_problem.hpp"
#include "tetraj/robot.hpp"

namespace tetraj::testing {

inline RobotSpec general_chain_spec() {
  RobotSpec s = tetraj::example::paper_spec();
  s.dh.clear();
  const double axes[6][3] = {{0, 0, 1}, {0, 1, 0}, {0.6, 0, 0.8}, {1, 0, 0}, {0, 0.8, -0.6}, {0, 0, 1}};
  for (int i = 0; i < 6; ++i) {
    JointFrame f;
    f.origin.R = Eigen::AngleAxisd(0.3 * (i + 1), Vector3(1, 2, 3 - i).normalized()).toRotationMatrix();
    f.origin.p = Vector3(0.05 * i, -0.02 * i, 0.1 + 0.01 * i);
    f.axis = Vector3(axes[i][0], axes[i][1], axes[i][2]);
    s.frames.push_back(f);
  }
  s.tool.R = Eigen::AngleAxisd(0.7, Vector3(0, 1, 1).normalized()).toRotationMatrix();
  s.tool.p = Vector3(0.01, 0.02, 0.12);
  return s;
}

}  // namespace tetraj::testing
