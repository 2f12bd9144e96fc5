// The paper's example (Tables I-II, Section III) built in C++, with the documented defaults of
// examples/paper.toml: point masses at the link frame origins, r = 0.03 m, R = RotX(pi), the
// elbow-up branch from the seed (-23.5, -75, 70.6, 0, 4.4, -23.5) deg.
#pragma once

#include <memory>

#include "tetraj/problem.hpp"

namespace tetraj::example {

/// Tables I-II: modified D-H rows, masses as point masses at the link frame origins, limits, friction.
inline RobotSpec paper_spec() {
  const double pi = 3.14159265358979323846;
  const double alpha[6] = {0, -pi / 2, 0, -pi / 2, pi / 2, -pi / 2};
  const double a[6] = {0, 0.051, 0.295, 0.0973, 0, 0};
  const double d[6] = {0, 0, 0, 0.3435, 0, 0};
  const double mass[6] = {1.5, 3.5, 1.5, 3.0, 2.5, 0.5};
  const double tau_max[6] = {10, 65, 45, 25, 10, 5};
  const double mu[6] = {10, 8, 6, 5, 2, 1};
  RobotSpec s;
  s.name = "paper-6dof";
  for (int i = 0; i < 6; ++i) {
    s.dh.push_back(DhRow{alpha[i], a[i], d[i], 0.0});
    LinkInertia L;
    L.mass = mass[i];
    s.links.push_back(L);
    JointLimits J;
    J.qd_max = 1.0;
    J.qdd_max = 1.5;
    J.tau_max = tau_max[i];
    J.viscous = mu[i];
    s.joints.push_back(J);
  }
  return s;
}

inline RobotModel paper_robot() { return RobotModel(paper_spec()); }

inline Path paper_path(double radius = 0.03) {
  const double pi = 3.14159265358979323846;
  return Path::rounded_polygon({{0.2, -0.1, -0.05}, {0.5, -0.1, -0.05}, {0.5, 0.1, -0.05}, {0.2, 0.1, -0.05}},
                               radius, true, std::make_shared<ConstantOrientation>(rot_x(pi)));
}

inline VectorX paper_seed() {
  const double pi = 3.14159265358979323846;
  VectorX q(6);
  q << -23.5, -75.0, 70.6, 0.0, 4.4, -23.5;
  return q * (pi / 180.0);
}

inline Problem paper_problem(const ProblemOptions& options = {}) {
  return Problem(paper_robot(), paper_path(), paper_seed(), options);
}

}  // namespace tetraj::example
