/// @file path.hpp
/// Cartesian tool paths parameterised by arc length s [m], with a tool orientation along them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tetraj/types.hpp"

namespace tetraj {

/// Position of a path point and its first two derivatives with respect to arc length.
struct PathPoint {
  Vector3 p = Vector3::Zero();    ///< P(s) [m]
  Vector3 dp = Vector3::Zero();   ///< P'(s), unit tangent
  Vector3 ddp = Vector3::Zero();  ///< P''(s) [1/m], curvature vector
};

/// A geometric path segment, parameterised by its own arc length u in [0, length()].
/// New segment kinds derive from this class.
class Segment {
 public:
  virtual ~Segment() = default;
  virtual double length() const = 0;
  /// P, P', P'' at local arc length u (clamped to [0, length()]).
  virtual PathPoint eval(double u) const = 0;
  /// "line", "arc", ...
  virtual std::string kind() const = 0;
};

/// Straight line from `start` to `end` (eq. 13).
class LineSegment final : public Segment {
 public:
  /// @throws std::invalid_argument if the points coincide.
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
  /// @throws std::invalid_argument if the radius is zero, W is not perpendicular to start - C,
  ///         or angle is not in (0, 2 pi].
  ArcSegment(const Vector3& centre, const Vector3& start, const Vector3& normal, double angle);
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

/// Tool orientation along the path and its derivatives with respect to s.
struct OrientationPoint {
  Matrix3 R = Matrix3::Identity();  ///< orientation of the tool frame in the base frame
  Vector3 w1 = Vector3::Zero();     ///< omega'(s): angular velocity per unit path speed [rad/m]
  Vector3 w2 = Vector3::Zero();     ///< omega''(s) [rad/m^2]
};

/// Orientation law along the path. New laws (interpolation) derive from this class.
class Orientation {
 public:
  virtual ~Orientation() = default;
  /// Orientation at global arc length s on segment `segment`.
  virtual OrientationPoint eval(double s, int segment) const = 0;
  virtual std::string kind() const = 0;
};

/// A constant orientation.
class ConstantOrientation final : public Orientation {
 public:
  /// @throws std::invalid_argument if R is not a rotation matrix (to 1e-9).
  explicit ConstantOrientation(const Matrix3& R);
  OrientationPoint eval(double, int) const override { return point_; }
  std::string kind() const override { return "constant"; }
  const Matrix3& rotation() const { return point_.R; }

 private:
  OrientationPoint point_;
};

/// Full path sample: position, orientation and derivatives at s.
struct PathSample {
  double s = 0.0;
  int segment = 0;
  PathPoint point;
  OrientationPoint orientation;
};

/// A chain of segments joined end to start, tangent-continuous, with an orientation law.
/// Immutable; cheap to copy; thread-safe to evaluate.
class Path {
 public:
  /// @throws std::invalid_argument if there is no segment, consecutive segments do not meet
  ///         (gap > 1e-9 m) or the tangent turns at a joint (angle > 1e-6 rad): a corner needs an
  ///         infinite joint acceleration at any non-zero speed.
  Path(std::vector<std::shared_ptr<const Segment>> segments, std::shared_ptr<const Orientation> orientation);

  /// Closed or open polygon with its corners rounded by tangent arcs of radius `radius`
  /// (the paper's Fig. 3). A closed path starts at the tangent point after corners[0] on the
  /// edge corners[0] -> corners[1] (the paper's P11) and ends there after the arc at corners[0].
  /// An open path runs from corners[0] to corners.back(), rounding the inner corners.
  /// @throws std::invalid_argument if fewer than 2 (open) / 3 (closed) corners, repeated corners,
  ///         a corner collinear with its neighbours (no turn: remove it) or reversing the path,
  ///         radius <= 0, or an arc that does not fit on an edge.
  static Path rounded_polygon(const std::vector<Vector3>& corners, double radius, bool closed,
                              std::shared_ptr<const Orientation> orientation);

  double length() const { return boundaries_.back(); }
  int num_segments() const { return static_cast<int>(segments_.size()); }
  const Segment& segment(int k) const { return *segments_.at(k); }
  const Orientation& orientation() const { return *orientation_; }
  /// Arc length at the start of each segment, plus the total length (size num_segments()+1).
  const std::vector<double>& boundaries() const { return boundaries_; }
  /// Segment containing s: the last k with boundaries[k] <= s (s = length() -> last segment).
  int segment_index(double s) const;
  /// Sample at global s on segment k (s is clamped to that segment, giving one-sided limits
  /// at the boundaries). @throws std::invalid_argument for a segment out of range or s = NaN.
  PathSample eval_on(int segment, double s) const;
  /// Sample at global s, on segment_index(s).
  PathSample eval(double s) const { return eval_on(segment_index(s), s); }

 private:
  std::vector<std::shared_ptr<const Segment>> segments_;
  std::shared_ptr<const Orientation> orientation_;
  std::vector<double> boundaries_;
};

}  // namespace tetraj
