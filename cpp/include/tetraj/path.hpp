/// @file path.hpp
/// Cartesian tool paths parameterised by arc length s [m], with a tool orientation along them.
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

/// Tool orientation along the path and its derivatives with respect to s.
struct OrientationPoint {
  Matrix3 R = Matrix3::Identity();  ///< orientation of the tool frame in the base frame
  Vector3 w1 = Vector3::Zero();     ///< omega'(s): angular velocity per unit path speed [rad/m]
  Vector3 w2 = Vector3::Zero();     ///< omega''(s) [rad/m^2]
  Vector3 w3 = Vector3::Zero();     ///< omega'''(s) [rad/m^3] (what the joint jerk needs)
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
  /// @throws InputError if R is not a rotation matrix (to 1e-9).
  explicit ConstantOrientation(const Matrix3& R);
  OrientationPoint eval(double, int) const override { return point_; }
  std::string kind() const override { return "constant"; }
  const Matrix3& rotation() const { return point_.R; }

 private:
  OrientationPoint point_;
};

/// Tool orientation interpolated between key orientations R_i at arc lengths s_0 < s_1 < ... < s_m.
///
/// On [s_i, s_i+1]: R(s) = R_i Exp(lambda(sigma) phi_i), with phi_i = Log(R_i^T R_i+1) (the body-frame
/// rotation vector of the shortest rotation from key i to key i+1, |phi_i| < pi), sigma = (s - s_i) /
/// (s_i+1 - s_i) and the quintic smoothstep lambda = 10 sigma^3 - 15 sigma^4 + 6 sigma^5. The tool turns
/// about the fixed base-frame axis a_i = R_i phi_i, so omega'(s) = a_i lambda'(sigma) / ds_i and
/// omega''(s) = a_i lambda''(sigma) / ds_i^2 exactly. lambda' and lambda'' vanish at both ends, so R, omega'
/// and omega'' are continuous in s everywhere (C2; the tool comes to rest in rotation at every key). Before
/// s_0 and after s_m the orientation is constant (R_0, R_m).
class InterpolatedOrientation final : public Orientation {
 public:
  /// @param s  key arc lengths [m], strictly increasing, at least 1 (one key = constant orientation).
  /// @param R  key orientations (rotation matrices, orthonormal to 1e-9, det +1), one per key.
  /// @throws InputError naming the key index: sizes differ, s not finite or not increasing
  ///         (by > 1e-9 m), R not a rotation, or consecutive keys more than pi - 1e-6 rad apart (the
  ///         shortest rotation is ambiguous: insert an intermediate key).
  InterpolatedOrientation(std::vector<double> s, std::vector<Matrix3> R);
  OrientationPoint eval(double s, int segment) const override;
  std::string kind() const override { return "interpolated"; }
  const std::vector<double>& key_s() const { return s_; }
  const std::vector<Matrix3>& key_rotations() const { return R_; }
  /// Rotation angle between key i and key i+1 [rad] (size keys - 1).
  std::vector<double> key_angles() const;

 private:
  std::vector<double> s_;
  std::vector<Matrix3> R_;
  std::vector<Vector3> axis_;  // a_i = R_i phi_i (base frame) [rad]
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

/// How the corners of rounded_polygon / waypoint paths are blended (config `path.corner_blend`,
/// `path.corner_tolerance`; docs/smooth-corners.md).
struct CornerBlend {
  /// "arc": the tangent arc of the corner's radius r (G1: the curvature jumps by 1/r at both ends).
  /// "g2": a symmetric pair of clothoids (ClothoidSegment, curvature linear in s from 0 at the edges to
  /// its largest at the middle), curvature-continuous; sized by the radius it occupies the same stretch
  /// r tan(theta/2) of each edge as the arc of that radius.
  std::string kind = "arc";
  /// > 0: every corner's blend is sized so that its deviation from the sharp corner is exactly this [m];
  /// no radius may then be given (a single radius 0, an empty list of radii: a radius or a tolerance,
  /// giving both is refused naming the radius). 0: sized by the radii.
  double tolerance = 0.0;
  /// @throws InputError naming CornerBlend.kind or CornerBlend.tolerance.
  void validate() const;
};

/// One blended corner of a waypoint / rounded_polygon path (Path::corner_blends()).
struct CornerBlendInfo {
  int waypoint = 0;             ///< index of the corner point
  std::string kind;             ///< "arc" or "g2"
  double turn = 0.0;            ///< turn angle theta [rad]
  double tangent_length = 0.0;  ///< from the corner point to where the blend leaves each edge [m]
  double deviation = 0.0;       ///< from the corner point to the blend (its middle) [m]
  double max_curvature = 0.0;   ///< [1/m]: 1/r for an arc, theta/L at the middle of a clothoid pair
  double length = 0.0;          ///< arc length of the blend [m]
};

/// A polyline through `points` with a tangent arc at every corner: the segments of Path::from_waypoints.
/// Corner i (an inner point of an open polyline: i = 1..k-2; every point of a closed one: i = 0..k-1) is
/// rounded by the arc of radius radii[c] (c = i - 1 open, c = i closed) tangent to both adjoining edges, in
/// their plane; its tangent points lie r tan(theta/2) from the corner on each edge (theta: the turn angle).
/// A straight corner (theta < 1e-9) takes no arc (its radius is ignored, 0 allowed). A closed polyline
/// starts at the tangent point after points[0] on the edge points[0] -> points[1] and ends there after the
/// arc at points[0]; an open one runs from points[0] to points.back().
/// @throws InputError naming the waypoint indices and the numbers: fewer than 2 (open) / 3
///         (closed) points, non-finite points, repeated points (edge < 1e-9 m), a reversing corner (turn >
///         pi - 1e-6), radii of the wrong count, a radius < 0 or non-finite, radius 0 at a real corner, a
///         radius (a non-zero single one, a non-empty list) together with blend.tolerance > 0, or two
///         tangent lengths that do not fit on their edge (with the largest radius that would fit).
/// `blend` chooses the corner blend (default: arcs; a clothoid pair with kind "g2").
std::vector<std::shared_ptr<const Segment>> blend_waypoints(const std::vector<Vector3>& points,
                                                            const std::vector<double>& radii, bool closed,
                                                            const CornerBlend& blend = {});
/// The same with one radius for every corner (InputError fields name it `radius`).
std::vector<std::shared_ptr<const Segment>> blend_waypoints(const std::vector<Vector3>& points, double radius,
                                                            bool closed, const CornerBlend& blend = {});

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
  /// @throws InputError if there is no segment, consecutive segments do not meet
  ///         (gap > 1e-9 m) or the tangent turns at a joint (angle > 1e-6 rad): a corner needs an
  ///         infinite joint acceleration at any non-zero speed.
  Path(std::vector<std::shared_ptr<const Segment>> segments, std::shared_ptr<const Orientation> orientation);

  /// Closed or open polygon with its corners rounded by tangent arcs of radius `radius`
  /// (the paper's Fig. 3). A closed path starts at the tangent point after corners[0] on the
  /// edge corners[0] -> corners[1] (the paper's P11) and ends there after the arc at corners[0].
  /// An open path runs from corners[0] to corners.back(), rounding the inner corners.
  /// @throws InputError if fewer than 2 (open) / 3 (closed) corners, repeated corners,
  ///         a corner collinear with its neighbours (no turn: remove it) or reversing the path,
  ///         radius < 0, radius 0 without blend.tolerance > 0 (0: no radius, the blends sized by the
  ///         tolerance), radius > 0 with a tolerance > 0 (both), or an arc that does not fit on an edge.
  static Path rounded_polygon(const std::vector<Vector3>& corners, double radius, bool closed,
                              std::shared_ptr<const Orientation> orientation, const CornerBlend& blend = {});

  /// A 3-D polyline through `points` with a blend radius per corner (see blend_waypoints(): radii has
  /// k - 2 entries for an open path, k for a closed one). rounded_polygon() is the case of equal radii.
  /// waypoint_s() gives the arc length of each waypoint.
  static Path from_waypoints(const std::vector<Vector3>& points, const std::vector<double>& radii,
                             bool closed, std::shared_ptr<const Orientation> orientation,
                             const CornerBlend& blend = {});
  /// The same with one blend radius for every corner (InputError fields name it `radius`). Note that a
  /// braced {r} selects this overload; write std::vector<double>{r} for a list of one radius.
  static Path from_waypoints(const std::vector<Vector3>& points, double radius, bool closed,
                             std::shared_ptr<const Orientation> orientation, const CornerBlend& blend = {});

  /// The same geometry with another orientation law (e.g. one keyed on waypoint_s()).
  Path with_orientation(std::shared_ptr<const Orientation> orientation) const;

  /// For paths made by from_waypoints() / rounded_polygon(): the arc length [m] of each waypoint, i.e.
  /// of the point of the path closest to it (the middle of its corner arc; the point itself when its
  /// corner is straight or at the ends of an open path; for a closed path points[0] is at the middle of
  /// the last arc, or at s = 0 if that corner is straight). Empty for a path built from segments.
  const std::vector<double>& waypoint_s() const { return waypoint_s_; }
  /// For paths made by from_waypoints() / rounded_polygon(): each blended corner, in path order (the
  /// deviation and curvature actually used). Empty for a path built from segments.
  const std::vector<CornerBlendInfo>& corner_blends() const { return corner_blends_; }

  double length() const { return boundaries_.back(); }
  int num_segments() const { return static_cast<int>(segments_.size()); }
  const Segment& segment(int k) const { return *segments_.at(k); }
  /// The segments (shared, immutable).
  const std::vector<std::shared_ptr<const Segment>>& segments() const { return segments_; }
  const Orientation& orientation() const { return *orientation_; }
  /// Arc length at the start of each segment, plus the total length (size num_segments()+1).
  const std::vector<double>& boundaries() const { return boundaries_; }
  /// Segment containing s: the last k with boundaries[k] <= s (s = length() -> last segment).
  int segment_index(double s) const;
  /// Sample at global s on segment k (s is clamped to that segment, giving one-sided limits
  /// at the boundaries). @throws InputError for a segment out of range or s = NaN.
  PathSample eval_on(int segment, double s) const;
  /// Sample at global s, on segment_index(s).
  PathSample eval(double s) const { return eval_on(segment_index(s), s); }

 private:
  // The tail of from_waypoints() and rounded_polygon(): blend the corners (`who`, `pts` and
  // `one_radius` name the caller's fields in its errors), keep the waypoints' arc lengths and blends.
  static Path blended(const std::vector<Vector3>& points, std::vector<double> radii, bool closed,
                      const char* who, const char* pts, const char* one_radius, const CornerBlend& how,
                      std::shared_ptr<const Orientation> orientation);

  std::vector<std::shared_ptr<const Segment>> segments_;
  std::shared_ptr<const Orientation> orientation_;
  std::vector<double> boundaries_;
  std::vector<double> waypoint_s_;
  std::vector<CornerBlendInfo> corner_blends_;
};

}  // namespace tetraj
