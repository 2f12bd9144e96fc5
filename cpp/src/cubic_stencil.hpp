/// @file cubic_stencil.hpp (private)
/// The cubic interpolation of the grid along one path segment, shared by JointPath::interpolate(),
/// the sweep kernel and the peak refinement (plain doubles: the kernel's translation unit includes
/// it too).
#pragma once

#include <algorithm>

namespace tetraj::detail {

/// For x, a node coordinate in [0, m] on a segment of m >= 3 intervals (x = (s - s_0) / h): the first
/// of the 4 nodes j0 ... j0 + 3 that centre x without crossing the segment's ends (g'' jumps there),
/// and their cubic Lagrange weights in w.
/// An x outside [0, m] or not finite (e.g. at an absurd t_f of 1e-300) picks an end stencil: the index
/// is always in range (a cast of a non-finite or huge x to int would be undefined), and the weights keep
/// x, so a non-finite x gives non-finite values (an infeasible evaluation), never a wrong read.
/// The cubic Lagrange weights of the nodes 0, 1, 2, 3 at t (a double, or a vector of them: the sweep
/// kernel computes four samples' at once with these same operations).
template <class T>
inline void cubic_weights(T t, T w[4]) {
  w[0] = -(t - 1.0) * (t - 2.0) * (t - 3.0) * (1.0 / 6.0);
  w[1] = t * (t - 2.0) * (t - 3.0) * 0.5;
  w[2] = -t * (t - 1.0) * (t - 3.0) * 0.5;
  w[3] = t * (t - 1.0) * (t - 2.0) * (1.0 / 6.0);
}

inline int cubic_stencil(double x, int m, double w[4]) {
  const double xi = x > 0.0 ? (x < m ? x : static_cast<double>(m)) : 0.0;  // NaN -> 0
  const int j0 = std::clamp(static_cast<int>(xi) - 1, 0, m - 3);
  cubic_weights(x - j0, w);
  return j0;
}

}  // namespace tetraj::detail
