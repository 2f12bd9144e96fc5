/// @file path.hpp
/// Cartesian tool paths parameterised by arc length s [m], with a tool orientation along them.
#pragma once

#include <memory>
#include <variant>
#include <vector>

#include "tetraj/blend.hpp"
#include "tetraj/orientation.hpp"
#include "tetraj/segment.hpp"

namespace tetraj {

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

  /// A lead: a length [m] (a line of that length tangent to the seam's end; 0: none) or explicit
  /// segments (at least one, joined tangent-continuously as in a Path).
  using Lead = std::variant<double, std::vector<std::shared_ptr<const Segment>>>;

  /// This path (the seam) with a lead-in ending at its start and a lead-out starting at its end. A length
  /// gives a line tangent to the seam's end; explicit segments must end exactly at the seam's start
  /// (lead-in) / start at its end (lead-out), gap <= kPathMaxGap, and meet it tangentially, angle <=
  /// kPathMaxTurn (the rule between a Path's segments). On a lead the tool orientation is held at the
  /// seam's end orientation (its derivatives zero; a seam whose orientation turns at an end, omega'(s) != 0
  /// there, is refused: the joint speeds would jump). The seam keeps its own orientation law, shifted by
  /// the lead-in's length; waypoint_s() and the seam interval are shifted likewise.
  /// @throws InputError ("Path.lead_in" / "Path.lead_out", "Path.lead_in[k]" for a joint inside a lead)
  ///         for a length not finite or < 0, an empty segment list, a gap or a kink at a join, or a
  ///         turning end.
  Path with_leads(const Lead& lead_in, const Lead& lead_out) const;
  /// The seam: [seam_begin(), seam_end()] (without leads: [0, length()]).
  double seam_begin() const { return seam_begin_; }
  double seam_end() const { return seam_end_ < 0.0 ? length() : seam_end_; }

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
  // The tail of from_waypoints() and rounded_polygon() (blend.cpp): the path of the blended segments,
  // with the waypoints' arc lengths and the blends.
  static Path blended(std::vector<std::shared_ptr<const Segment>> segments, std::vector<double> waypoint_s,
                      std::vector<CornerBlendInfo> corners, std::shared_ptr<const Orientation> orientation);

  std::vector<std::shared_ptr<const Segment>> segments_;
  std::shared_ptr<const Orientation> orientation_;
  std::vector<double> boundaries_;
  std::vector<double> waypoint_s_;
  std::vector<CornerBlendInfo> corner_blends_;
  double seam_begin_ = 0.0;
  double seam_end_ = -1.0;  // < 0: length()
};

}  // namespace tetraj
