/// @file segment.hpp
/// Geometric path segments parameterised by their own arc length (lines, arcs; clothoid.hpp adds
/// clothoids), and how consecutive segments meet.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tetraj/types.hpp"

namespace tetraj {

/// Position of a path point and its first three derivatives with respect to arc length.
struct PathPoint {
  Vector3 p = Vector3::Zero();     ///< P(s) [m]
  Vector3 dp = Vector3::Zero();    ///< P'(s), unit tangent
  Vector3 ddp = Vector3::Zero();   ///< P''(s) [1/m], curvature vector
  Vector3 dddp = Vector3::Zero();  ///< P'''(s) [1/m^2] (what the joint jerk needs)
};

/// A geometric path segment, parameterised by its own arc length u in [0, length()].
/// New segment kinds derive from this class.
class Segment {
 public:
  virtual ~Segment() = default;
  virtual double length() const = 0;
  /// P, P', P'', P''' at local arc length u (clamped to [0, length()]).
  virtual PathPoint eval(double u) const = 0;
  /// "line", "arc", ...
  virtual std::string kind() const = 0;
};

/// Straight line from `start` to `end` (eq. 13).
class LineSegment final : public Segment {
 public:
  /// @throws InputError if the points coincide.
  LineSegment(const Vector3& start, const Vector3& end);
  double length() const override { return length_; }
  PathPoint eval(double u) const override;
  std::string kind() const override { return "line"; }
  const Vector3& start() const { return start_; }
  const Vector3& end() const { return end_; }

 private:
  Vector3 start_, end_, dir_;
  double length_;
};

/// Circular arc (eq. 14): centre C, radius r = |start - C|, in the plane with unit normal W,
/// turning by `angle` (> 0) right-handed about W: P(u) = C + r (cos(u/r) U + sin(u/r) V),
/// U = (start - C)/r, V = W x U.
class ArcSegment final : public Segment {
 public:
  /// @throws InputError if the radius is zero, W is not perpendicular to start - C,
  ///         or angle is not in (0, 2 pi].
  ArcSegment(const Vector3& centre, const Vector3& start, const Vector3& normal, double angle);
  /// The arc of the circle through three points that starts at p0, passes through p1 and ends at p2
  /// (centre = circumcentre, normal W = (p1 - p0) x (p2 - p1) normalised, angle in (0, 2 pi) from p0 to
  /// p2 about W; the arc is longer than a half circle when p1 lies beyond the chord's midpoint arc).
  /// @throws InputError if two of the points coincide (closer than 1e-9 m) or the three are
  ///         collinear (|sin| of the angle at p1 below 1e-9): the message gives the distances / angle.
  static ArcSegment through(const Vector3& p0, const Vector3& p1, const Vector3& p2);
  double length() const override { return radius_ * angle_; }
  PathPoint eval(double u) const override;
  std::string kind() const override { return "arc"; }
  const Vector3& centre() const { return centre_; }
  double radius() const { return radius_; }
  double angle() const { return angle_; }
  const Vector3& normal() const { return w_; }

 private:
  Vector3 centre_, u_, v_, w_;
  double radius_, angle_;
};
/// How two consecutive segments k and k+1 meet (see tangent_continuity()).
struct SegmentJoint {
  int index = 0;       ///< k: the joint between segments k and k+1 (0-based)
  double s = 0.0;      ///< arc length of the joint [m] (end of segment k)
  double gap = 0.0;    ///< |end of k - start of k+1| [m]
  double angle = 0.0;  ///< angle between the tangents P' at the end of k and at the start of k+1 [rad]
  /// curvature jump |P''(end of k) - P''(start of k+1)| [1/m] (e.g. 1/r between a line and an arc: allowed;
  /// it makes the joint accelerations jump, not the speeds).
  double curvature_jump = 0.0;
};

/// Tolerances that Path applies to every SegmentJoint.
constexpr double kPathMaxGap = 1e-9;   ///< [m]
constexpr double kPathMaxTurn = 1e-6;  ///< [rad]

/// Whether Path accepts the joint: gap <= kPathMaxGap and angle <= kPathMaxTurn (the one test; Path
/// refuses a list with any joint that fails it, naming which bound).
inline bool accepted(const SegmentJoint& j) { return j.gap <= kPathMaxGap && j.angle <= kPathMaxTurn; }

/// How consecutive segments meet, as data (for reports): one SegmentJoint per pair (size segments - 1).
/// Path refuses a list with any gap > kPathMaxGap or angle > kPathMaxTurn.
/// @throws InputError if an element is empty.
std::vector<SegmentJoint> tangent_continuity(const std::vector<std::shared_ptr<const Segment>>& segments);
}  // namespace tetraj
