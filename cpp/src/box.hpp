// The closed coupled search box of the swarm (internal: pso.cpp moves particles in it, box.cpp
// checks and explains it). Every bound is computed by exactly these expressions, so a point clamped
// here passes a check written with the same formulas bit for bit.
#pragma once

#include <algorithm>
#include <array>

#include "tetraj/pso.hpp"

namespace tetraj::detail {

// Smallest t_f of the box (t_min, or more when t_b_min > 0), with the lower share a1 of t_u (alpha1, or
// the seam's c).
inline double box_t_f_lo(const TimingBox& o, double a1) {
  return o.t_b_min > 0.0 ? std::max(o.t_min, 4.0 * o.t_b_min / (1.0 - a1)) : o.t_min;
}

// Range of t_f for which t_u = S - t_f stays in the box (mode cruise_speed, S = 2 s_e / v) with the
// shares a = uniform_shares(); empty (lo > hi) when no t_f does.
inline std::array<double, 2> cruise_t_f_range(const TimingBox& o, double S, const std::array<double, 2>& a) {
  double lo = std::max(box_t_f_lo(o, a[0]), S / (1.0 + a[1]));
  if (o.t_b_min > 0.0) lo = std::max(lo, 0.5 * (S + 4.0 * o.t_b_min));  // t_u <= t_f - 4 t_b_min
  const double hi = std::min(o.t_max, S / (1.0 + a[0]));
  return {lo, hi};
}

struct Box {
  double t_min, t_max, alpha1, alpha2, margin, tb4, t_f_lo;
  double t_f_hi;        // largest t_f: t_max, or less in the modes
  double cruise = 0.0;  // mode cruise_speed: t_f + t_u = cruise (> 0), t_u is derived from t_f
  // With the modes on a path of length path_length (mode cruise_speed: t_f in the range that gives
  // the speed; mode total_time: t_f = total_time).
  // alpha1, alpha2 are the shares of t_u (uniform_shares(): the seam's in mode seam).
  explicit Box(const TimingBox& o, double path_length = 0.0)
      : Box(o, path_length, uniform_shares(o, path_length)) {}
  Box(const TimingBox& o, double path_length, const std::array<double, 2>& a)
      : t_min(o.t_min),
        t_max(o.t_max),
        alpha1(a[0]),
        alpha2(a[1]),
        margin(o.t_a_margin),
        tb4(4.0 * o.t_b_min),
        t_f_lo(box_t_f_lo(o, a[0])),
        t_f_hi(o.t_max) {
    if (o.total_time) {
      t_f_lo = t_f_hi = *o.total_time;
    } else if (o.cruise_speed) {
      cruise = 2.0 * path_length / *o.cruise_speed;
      const std::array<double, 2> r = cruise_t_f_range(o, cruise, a);
      t_f_lo = r[0];
      t_f_hi = r[1];
    }
  }
  bool derived_t_u() const { return cruise > 0.0; }
  // Mode cruise_speed: t_u = cruise - t_f, kept in the box against round-off at the ends of the range.
  double t_u_of(double t_f) const { return std::clamp(cruise - t_f, t_u_lo(t_f), t_u_hi(t_f)); }
  // With t_b_min > 0 the box also keeps t_b = (t_f - t_u - 2 t_a)/4 >= t_b_min; with t_b_min = 0 the
  // expressions are exactly the paper's box.
  double t_u_lo(double t_f) const { return alpha1 * t_f; }
  // (The max() absorb round-off at the corners t_f = t_f_lo and t_u = t_f - 4 t_b_min, so that
  // lo <= hi always holds for std::clamp.)
  double t_u_hi(double t_f) const {
    return tb4 > 0.0 ? std::max(t_u_lo(t_f), std::min(alpha2 * t_f, t_f - tb4)) : alpha2 * t_f;
  }
  double t_a_hi(double t_f, double t_u) const {
    const double hi = (1.0 - margin) * (t_f - t_u) / 2.0;
    return tb4 > 0.0 ? std::max(0.0, std::min(hi, (t_f - t_u - tb4) / 2.0)) : hi;
  }

  // Projects x onto the box in the order t_f, t_u, t_a; clipped[d] tells which coordinates moved.
  void clamp(Eigen::Vector3d& x, std::array<bool, 3>& clipped) const {
    auto clip = [](double& value, double lo, double hi) {
      const double c = std::clamp(value, lo, hi);
      const bool moved = c != value;
      value = c;
      return moved;
    };
    clipped[0] = clip(x[0], t_f_lo, t_f_hi);
    if (derived_t_u()) {
      x[1] = t_u_of(x[0]);
      clipped[1] = true;  // not a search coordinate: its velocity stays zero
    } else {
      clipped[1] = clip(x[1], t_u_lo(x[0]), t_u_hi(x[0]));
    }
    clipped[2] = clip(x[2], 0.0, t_a_hi(x[0], x[1]));
  }

  // x(u) of the file comment of pso.hpp, followed by a projection that only absorbs rounding at u = 0 or 1.
  Eigen::Vector3d from_fraction(const Eigen::Vector3d& u) const {
    Eigen::Vector3d x;
    x[0] = t_f_lo + u[0] * (t_f_hi - t_f_lo);
    x[0] = std::clamp(x[0], t_f_lo, t_f_hi);
    if (derived_t_u()) {
      x[1] = t_u_of(x[0]);
    } else {
      x[1] = tb4 > 0.0 ? t_u_lo(x[0]) + u[1] * (t_u_hi(x[0]) - t_u_lo(x[0]))
                       : (alpha1 + u[1] * (alpha2 - alpha1)) * x[0];
      x[1] = std::clamp(x[1], t_u_lo(x[0]), t_u_hi(x[0]));
    }
    x[2] = u[2] * t_a_hi(x[0], x[1]);
    x[2] = std::clamp(x[2], 0.0, t_a_hi(x[0], x[1]));
    return x;
  }

  // Mirror about the violated bound, reverse the velocity; clamp and stop when still outside.
  void reflect(Eigen::Vector3d& x, Eigen::Vector3d& v) const {
    auto mirror = [](double& value, double& velocity, double lo, double hi) {
      if (value > hi) {
        value = 2.0 * hi - value;
      } else if (value < lo) {
        value = 2.0 * lo - value;
      } else {
        return;
      }
      velocity = -velocity;
      if (!(value >= lo && value <= hi)) {
        value = std::clamp(value, lo, hi);
        velocity = 0.0;
      }
    };
    mirror(x[0], v[0], t_f_lo, t_f_hi);
    if (derived_t_u()) {
      x[1] = t_u_of(x[0]);
      v[1] = 0.0;
    } else {
      mirror(x[1], v[1], t_u_lo(x[0]), t_u_hi(x[0]));
    }
    mirror(x[2], v[2], 0.0, t_a_hi(x[0], x[1]));
  }
};

// The checks of the modes against a path of length s_e that pso_minimize adds to validate(box):
// Objective::path_length when cruise_speed is set, and a cruise speed some t_f of the box gives.
void check_modes(const TimingBox& box, double path_length);

}  // namespace tetraj::detail
