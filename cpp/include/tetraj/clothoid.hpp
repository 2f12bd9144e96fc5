/// @file clothoid.hpp
/// Clothoids (Euler spirals) and the curvature-continuous (G2) corner blend made of two of them.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "tetraj/blend.hpp"
#include "tetraj/segment.hpp"

namespace tetraj {

/// A planar clothoid: curvature linear in its own arc length u, kappa(u) = kappa0 + rate u, in the plane
/// spanned by the unit tangent t and unit normal n at its start. Heading phi(u) = kappa0 u + rate u^2 / 2,
/// P(u) = start + int_0^u (cos phi t + sin phi n), so |P'| = 1 and u is the exact arc length;
/// P'' = kappa N, P''' = rate N - kappa^2 P' (N = -sin phi t + cos phi n). The two Fresnel-type integrals
/// are computed by composite 10-point Gauss-Legendre quadrature, one panel per 0.5 rad of heading change
/// (error far below 1e-15 of the length).
class ClothoidSegment final : public Segment {
 public:
  /// @throws InputError (ClothoidSegment.<field>) for non-finite values, length <= 1e-12 m, t or n not
  ///         unit, or t not perpendicular to n (to 1e-9).
  ClothoidSegment(const Vector3& start, const Vector3& tangent, const Vector3& normal, double kappa0,
                  double rate, double length);
  double length() const override { return length_; }
  PathPoint eval(double u) const override;
  std::string kind() const override { return "clothoid"; }
  double kappa0() const { return kappa0_; }
  double rate() const { return rate_; }
  /// Curvature at local arc length u (clamped) [1/m].
  double curvature(double u) const;
  /// The same curve traversed from its end to its start.
  ClothoidSegment reversed() const;

 private:
  Vector3 start_, t_, n_;
  double kappa0_, rate_, length_;
};

/// int_0^1 (cos, sin)(theta sigma^2 / 2) d sigma: the end point of the unit-length clothoid of total turn
/// theta / 2 that starts straight, in its start frame (the Fresnel integrals in scaled form).
std::pair<double, double> unit_clothoid_end(double theta);

/// The symmetric clothoid pair that rounds a corner: the two segments and what they measure.
struct ClothoidCorner {
  std::shared_ptr<const Segment> first, second;
  CornerBlendInfo info;  ///< waypoint left 0 (the caller knows it)
};

/// The G2 blend of the corner at `corner` between incoming direction din and outgoing dout (unit, turn
/// theta in (0, pi)): two clothoids of length L each, curvature 0 -> theta / L -> 0, leaving the edges at
/// tangent_length T = L (F_C + F_S tan(theta/2)) from the corner (F_C, F_S = unit_clothoid_end(theta)); its
/// middle lies at deviation L F_S / cos(theta/2) from the corner point. Give either the tangent length
/// (deviation <= 0) or the deviation (tangent_length <= 0).
ClothoidCorner clothoid_corner(const Vector3& corner, const Vector3& din, const Vector3& dout,
                               double tangent_length, double deviation);

/// The G2 transitions of line/arc junctions (`type = "segments"` paths, config `path.junction_blend`).
///
/// Where a line and an arc meet tangentially (curvature 0 | 1/R, or the reverse), the transition leaves
/// the line `length` before the junction and joins the circle at angle beta after it, through two
/// clothoids of equal length L with curvature 0 -> kappa_m -> 1/R (kappa_m < 0: the transition dips
/// outwards slightly, which any G2 blend between a line and a circle tangent to it must do). L, kappa_m and
/// beta solve the three end conditions (position on the circle, heading) by Newton's method; about L =
/// 0.634 length, kappa_m = -0.077 / R, beta = 0.268 length / R for length << R.
struct JunctionBlendInfo {
  int junction = 0;        ///< k: between input segments k and k+1
  double length = 0.0;     ///< of line replaced [m]
  double beta = 0.0;       ///< of arc replaced [rad]
  double kappa_min = 0.0;  ///< kappa_m [1/m]
  double deviation = 0.0;  ///< largest distance of the transition from the line and circle [m] (sampled)
};

/// The segments with every line/arc junction (tangent, curvature jump > 1e-9 1/m) replaced by a G2
/// transition of the given line length (> 0); other junctions are left as they are. `info` (when given)
/// gets one entry per transition.
/// @throws InputError (JunctionBlend.length) for a length not finite and > 0, or a transition that does
///         not fit on its line or arc (with the largest length that fits).
std::vector<std::shared_ptr<const Segment>> blend_line_arc_junctions(
    const std::vector<std::shared_ptr<const Segment>>& segments, double length,
    std::vector<JunctionBlendInfo>* info = nullptr);

}  // namespace tetraj
