/// @file structured_formula.hpp (private)
/// The structured dynamics along the path, once for every caller: the sweep kernel (on GCC vector
/// types), the peak refinement, Problem::sample and evaluate_timing (on doubles). Plain templates and
/// no Eigen, so that the kernel's translation unit, compiled for several instruction sets, can
/// include it and inline it into its vector loop.
///
/// With the path state s(t) (sd = ds/dt, sdd, sddd) and the interpolated coefficients g', g'', g''',
/// a = M g', b = M g'' + C(q, g') g', c = G(q) of the JointPath:
///   qd   = g' sd
///   qdd  = g'' sd^2 + g' sdd
///   qddd = g''' sd^3 + 3 g'' sd sdd + g' sddd
///   tau  = a sdd + b sd^2 + c + mu qd          (mu: viscous friction)
/// The powers of sd are taken by the caller (`sd2` = sd sd, `sd3` = sd^3, `sdsdd3` = 3 sd sdd): the
/// kernel computes them once per sample for all joints.
#pragma once

namespace tetraj::detail {

/// qd = g' sd.
template <class T>
inline __attribute__((always_inline)) T joint_speed(T g1, double sd) {
  return g1 * sd;
}

/// qdd = g'' sd^2 + g' sdd (Cruise: the caller knows sdd == 0, see joint_torque()).
template <bool Cruise = false, class T>
inline __attribute__((always_inline)) T joint_acceleration(T g1, T g2, double sd2, double sdd) {
  if constexpr (Cruise)
    return g2 * sd2;
  else
    return g2 * sd2 + g1 * sdd;
}

/// qddd = g''' sd^3 + 3 g'' sd sdd + g' sddd.
template <class T>
inline __attribute__((always_inline)) T joint_jerk(T g1, T g2, T g3, double sd3, double sdsdd3, double sddd) {
  return g3 * sd3 + g2 * sdsdd3 + g1 * sddd;
}

/// tau = a sdd + b sd^2 + c + mu qd. Cruise: the caller knows sdd == 0 (the uniform-speed phase), so
/// `a` is not needed (pass anything); the value differs from the general one only in rounding (with
/// FMA the terms pair differently).
template <bool Cruise = false, class T>
inline __attribute__((always_inline)) T joint_torque(T a, T b, T c, T mu, T qd, double sd2, double sdd) {
  if constexpr (Cruise)
    return b * sd2 + c + mu * qd;
  else
    return a * sdd + b * sd2 + c + mu * qd;
}

}  // namespace tetraj::detail
