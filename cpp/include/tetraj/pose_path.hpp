/// @file pose_path.hpp
/// Paths from CAM / teach-in: a CSV or JSON file of tool poses, one per row, turned into blended lines
/// with the tool orientation interpolated between the rows (see docs/cam-paths.md).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "tetraj/enum_names.hpp"
#include "tetraj/path.hpp"

namespace tetraj {

/// One tool pose of a pose file.
struct PoseRow {
  Pose pose;       ///< tool position [m] and orientation, base frame
  int line = 0;    ///< 1-based line of the file it came from (JSON: where the row starts)
  std::string at;  ///< where it came from, for messages: "line 7 of seam.csv", "rows[2], line 9 of seam.json"
};

/// The rotation columns of a pose file (PoseTable::rotation).
enum class PoseRotation {
  quaternion,  ///< qw qx qy qz
  rpy,         ///< roll pitch yaw [rad]
};
template <>
struct EnumTable<PoseRotation> {
  static constexpr const char* field = "PoseTable.rotation";
  static constexpr std::array<std::pair<PoseRotation, const char*>, 2> entries{
      {{PoseRotation::quaternion, "quaternion"}, {PoseRotation::rpy, "rpy"}}};
};

/// The rows of a pose file, in order.
struct PoseTable {
  std::string source;                                ///< the file name (or "the pose text")
  PoseRotation rotation = PoseRotation::quaternion;  ///< which rotation columns the file has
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

/// Reads JSON text, in one of two layouts (docs/cam-paths.md):
///  - an object {"units": {"length": "m"|"mm", "angle": "rad"|"deg"}, "columns": ["x", ...],
///    "rows": [[...], ...]}: the columns name the values of every row (as the CSV header does);
///  - rows as objects, {"units": ..., "rows": [{"x": ..., "y": ..., ...}, ...]} or a bare list of such
///    objects: the keys of rows[0] are the columns, every row must have the same keys.
/// "units" is optional (default m and rad); mm and deg are converted. Other keys of the top object are
/// ignored. The columns, values and row count are checked by the same rules as parse_pose_csv() (one
/// table builder); messages locate a row as "row 3 (rows[2], line 9 of <source>)".
/// @throws InputError: "PoseFile.json" (not JSON, or not one of the layouts, with the line), "PoseFile.units"
///         (a unit other than m/mm, rad/deg), and those of parse_pose_csv().
PoseTable parse_pose_json(const std::string& text, const std::string& source);

/// A pose file by its extension: parse_pose_json() for ".json" (any case), parse_pose_csv() otherwise.
/// @throws InputError("PoseFile.path", ...) if it cannot be read.
PoseTable read_pose_file(const std::string& path);

/// The path through the rows' positions: lines between them with each corner blended
/// (Path::from_waypoints, open; straight corners need none) as `blend` says: the tangent arc of
/// `blend_radius`, or the clothoid pair (kind "g2") that occupies the same stretch of the edges; with
/// blend.tolerance > 0 every blend passes that far from its row instead (blend_radius must then be 0: a
/// radius or a tolerance). The tool orientation is interpolated between the rows' orientations
/// (InterpolatedOrientation keyed at waypoint_s(): the middle of each corner blend, the row itself at a
/// straight corner and at the ends).
/// @throws InputError naming the 1-based row and where it is in the file: field "PoseFile.rows" for a
///         duplicate point, a reversal, blends that overlap (do not fit on an edge), two rows whose
///         orientations are pi apart or more; the radius ("from_waypoints.radius") or tolerance
///         ("CornerBlend.tolerance", "CornerBlend.kind") fields for their own refusals.
/// With `join_collinear`, runs of rows on one line (within 1e-9 m) holding one orientation (bit for bit)
/// become one line segment through their ends: the same path, with one segment (and its grid) per run
/// instead of one per row (a raster CAM program: docs/cam-paths.md). Messages then name the kept rows.
Path path_from_poses(const PoseTable& table, double blend_radius, const CornerBlend& blend = {},
                     bool join_collinear = false);

}  // namespace tetraj
