/// @file pose_path.hpp
/// Paths from CAM / teach-in: a CSV or JSON file of tool poses, one per row, turned into blended lines
/// with the tool orientation interpolated between the rows (see docs/cam-paths.md).
#pragma once

#include <array>
#include <optional>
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

/// The units of a pose file as its caller gives them (the configuration's path.units), by the names of a
/// JSON file's "units": length "m" or "mm", angle "rad" or "deg" (applied to roll, pitch, yaw); "" leaves
/// the unit to the file's own declaration (JSON "units", CSV "# units: ..."), else m and rad. A unit given
/// here and a different one declared in the file is refused (field "PoseUnits.length" / ".angle").
enum class LengthUnit { m, mm };
enum class AngleUnit { rad, deg };

template <>
struct EnumTable<LengthUnit> {
  static constexpr const char* field = "PoseUnits.length";
  static constexpr std::array<std::pair<LengthUnit, const char*>, 2> entries{
      {{LengthUnit::m, "m"}, {LengthUnit::mm, "mm"}}};
};
template <>
struct EnumTable<AngleUnit> {
  static constexpr const char* field = "PoseUnits.angle";
  static constexpr std::array<std::pair<AngleUnit, const char*>, 2> entries{
      {{AngleUnit::rad, "rad"}, {AngleUnit::deg, "deg"}}};
};

struct PoseUnits {
  std::optional<LengthUnit> length;  ///< unset: as the file declares, else m
  std::optional<AngleUnit> angle;    ///< unset: as the file declares, else rad
};

/// PoseUnits from the names "m" / "mm" and "rad" / "deg" ("" leaves a unit unset), as the binding and
/// the configuration's path.units give them.
/// @throws InputError ("PoseUnits.length" / ".angle") for another name.
PoseUnits pose_units(const std::string& length, const std::string& angle);

/// The farthest a row's point may lie from the base frame's origin [m]: beyond it the file is taken to
/// be in other units than read (a millimetre file read as metres puts a 350 mm point 350 m away) and
/// refused, with the keys that declare its units. 10 m is beyond the reach of any industrial arm.
inline constexpr double kMaxPoseDistance = 10.0;

/// Reads CSV text: blank lines and lines starting with '#' are skipped; the first other line is the
/// header, naming the columns (any order, case-insensitive, extra columns ignored): x, y, z [m] and
/// either qw, qx, qy, qz (a unit quaternion: normalised when its norm is within 1e-3 of 1) or roll,
/// pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)); separators: commas (spaces around them allowed;
/// a cell in double quotes, as spreadsheets write text, is read without them). A UTF-8 byte-order mark
/// is skipped. A comment line "# units: length = mm, angle = deg" (either or both, or just "mm", "deg")
/// declares the file's units, as a JSON file's "units" does; `units` may give them instead.
/// @throws InputError (field "PoseFile.header", "PoseFile.rows", "PoseFile.units", "PoseFile.path",
///         "PoseUnits.*") naming the row, the line, the column and the value (cut to a readable length):
///         a missing column, a column given twice (names are case-insensitive: "X" and "x"), both
///         rotation kinds, a non-number, a wrong count of values, a quaternion that is not of unit norm,
///         a point farther than kMaxPoseDistance from the base (in millimetres?), fewer than 2 rows,
///         text that is not UTF-8 (a UTF-16 byte-order mark, a NUL byte), a unit other than m/mm,
///         rad/deg or declared twice.
PoseTable parse_pose_csv(const std::string& text, const std::string& source, const PoseUnits& units = {});

/// parse_pose_csv() of a file. @throws InputError("PoseFile.path", ...) if it cannot be read or is a
///         directory.
PoseTable read_pose_csv(const std::string& path, const PoseUnits& units = {});

/// Reads JSON text, in one of two layouts (docs/cam-paths.md):
///  - an object {"units": {"length": "m"|"mm", "angle": "rad"|"deg"}, "columns": ["x", ...],
///    "rows": [[...], ...]}: the columns name the values of every row (as the CSV header does);
///  - rows as objects, {"units": ..., "rows": [{"x": ..., "y": ..., ...}, ...]} or a bare list of such
///    objects: the keys of rows[0] are the columns, every row must have the same keys.
/// "units" is optional (default m and rad); mm and deg are converted. Other keys of the top object are
/// ignored. The columns, values and row count are checked by the same rules as parse_pose_csv() (one
/// table builder); messages locate a row as "row 3 (rows[2], line 9 of <source>)".
/// @throws InputError: "PoseFile.json" (not JSON, or not one of the layouts, with the line and column),
///         "PoseFile.units" (a unit other than m/mm, rad/deg), and those of parse_pose_csv().
PoseTable parse_pose_json(const std::string& text, const std::string& source, const PoseUnits& units = {});

/// A pose file by its extension: parse_pose_json() for ".json" (any case), parse_pose_csv() otherwise.
/// @throws InputError("PoseFile.path", ...) if it cannot be read or is a directory.
PoseTable read_pose_file(const std::string& path, const PoseUnits& units = {});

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
