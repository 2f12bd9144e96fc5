/// @file blend.hpp
/// Polylines with their corners blended (tangent arcs or clothoid pairs): the segments of
/// Path::from_waypoints() and Path::rounded_polygon().
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tetraj/enum_names.hpp"
#include "tetraj/segment.hpp"

namespace tetraj {

/// The kind of a corner blend (CornerBlend::kind).
enum class CornerBlendKind {
  arc,  ///< the tangent arc of the corner's radius r (G1: the curvature jumps by 1/r at both ends)
  g2,   ///< a symmetric pair of clothoids (ClothoidSegment), curvature-continuous
};
template <>
struct EnumTable<CornerBlendKind> {
  static constexpr const char* field = "CornerBlend.kind";
  static constexpr std::array<std::pair<CornerBlendKind, const char*>, 2> entries{
      {{CornerBlendKind::arc, "arc"}, {CornerBlendKind::g2, "g2"}}};
};

/// How the corners of rounded_polygon / waypoint paths are blended (config `path.corner_blend`,
/// `path.corner_tolerance`; docs/smooth-corners.md).
struct CornerBlend {
  /// "arc": the tangent arc of the corner's radius r (G1: the curvature jumps by 1/r at both ends).
  /// "g2": a symmetric pair of clothoids (ClothoidSegment, curvature linear in s from 0 at the edges to
  /// its largest at the middle), curvature-continuous; sized by the radius it occupies the same stretch
  /// r tan(theta/2) of each edge as the arc of that radius.
  CornerBlendKind kind = CornerBlendKind::arc;
  /// > 0: every corner's blend is sized so that its deviation from the sharp corner is exactly this [m];
  /// no radius may then be given (a single radius 0, an empty list of radii: a radius or a tolerance,
  /// giving both is refused naming the radius). 0: sized by the radii.
  double tolerance = 0.0;
  /// @throws InputError naming CornerBlend.kind (a value outside the table) or CornerBlend.tolerance.
  void validate() const;
};

/// One blended corner of a waypoint / rounded_polygon path (Path::corner_blends()).
struct CornerBlendInfo {
  int waypoint = 0;  ///< index of the corner point
  CornerBlendKind kind = CornerBlendKind::arc;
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
}  // namespace tetraj
