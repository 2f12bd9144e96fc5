/// @file pose_path.hpp
/// Paths from CAM / teach-in: a CSV file of tool poses, one per row, turned into blended lines with the
/// tool orientation interpolated between the rows (see docs/cam-paths.md).
#pragma once

#include <string>
#include <vector>

#include "tetraj/path.hpp"

namespace tetraj {

/// One tool pose of a pose file.
struct PoseRow {
  Pose pose;     ///< tool position [m] and orientation, base frame
  int line = 0;  ///< 1-based line of the file it came from
};

/// The rows of a pose file, in order.
struct PoseTable {
  std::string source;         ///< the file name (or "the pose text")
  std::string rotation;       ///< "quaternion" (qw qx qy qz) or "rpy" (roll pitch yaw)
  std::vector<PoseRow> rows;  ///< the data rows; row i (0-based) is "row i+1" in messages
};

/// Reads CSV text: blank lines and lines starting with '#' are skipped; the first other line is the
/// header, naming the columns (any order, case-insensitive, extra columns ignored): x, y, z [m] and
/// either qw, qx, qy, qz (a unit quaternion: normalised when its norm is within 1e-3 of 1) or roll,
/// pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)); separators: commas (spaces around them allowed).
/// @throws InputError (field "PoseFile.header" or "PoseFile.rows") naming the row, the line, the
///         column and the value: a missing column, both rotation kinds, a non-number, a wrong count of
///         values, a quaternion that is not of unit norm, fewer than 2 rows.
PoseTable parse_pose_csv(const std::string& text, const std::string& source);

/// parse_pose_csv() of a file. @throws InputError("PoseFile.path", ...) if it cannot be read.
PoseTable read_pose_csv(const std::string& path);

/// The path through the rows' positions: lines between them with each corner rounded by a tangent arc of
/// `blend_radius` (Path::from_waypoints, open; straight corners need none), and the tool orientation
/// interpolated between the rows' orientations (InterpolatedOrientation keyed at waypoint_s(): the middle
/// of each corner arc, the row itself at a straight corner and at the ends).
/// @throws InputError (field "PoseFile.rows", or "PoseFile.blend_radius") naming the 1-based row and
///         its line: a duplicate point, a reversal, blends that overlap (do not fit on an edge), two rows
///         whose orientations are pi apart or more.
Path path_from_poses(const PoseTable& table, double blend_radius);

}  // namespace tetraj
