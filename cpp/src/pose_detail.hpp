/// @file pose_detail.hpp
/// (internal) The one table builder behind the CSV and JSON pose readers: the columns, the values and
/// the row count are checked here, whichever format they came from.
#pragma once

#include <string>
#include <vector>

#include "tetraj/pose_path.hpp"

namespace tetraj::detail {

/// One value of a pose file: a number (`number` true, `value` as read) or anything else, shown as `text`.
struct PoseCell {
  std::string text;  ///< as written (for messages)
  bool number = false;
  double value = 0.0;
};

/// A pose file as a header and rows of cells, each located for messages.
struct PoseCells {
  std::string source;                       ///< the file name
  std::string header_at;                    ///< "header (line 1 of seam.csv)"
  std::string header_text;                  ///< the header as written
  std::vector<std::string> header;          ///< the column names, in order
  std::vector<std::vector<PoseCell>> rows;  ///< one cell per column
  std::vector<std::string> row_at;          ///< per row: "line 7 of seam.csv", "rows[2], line 9 of seam.json"
  std::vector<int> row_line;                ///< per row: its 1-based line
  PoseUnits declared;                       ///< the units the file declares (unset: none)
  std::string units_at;                     ///< where: "units, line 1 of seam.json"
  std::string declare_hint;                 ///< how this format declares mm: "\"units\": {...} in the file"
};

/// The text of a pose file as UTF-8: a byte-order mark skipped; UTF-16 or UTF-32 (their byte-order
/// marks, or a NUL byte) refused with what to save instead. @throws InputError("PoseFile.path", ...).
std::string utf8_text(const std::string& text, const std::string& source);

/// The file's declaration `name` ("length" or "angle") = `unit` ("m"/"mm", "rad"/"deg"), made at `at`
/// (`shown`: the unit as written, for messages). @throws InputError("PoseFile.units", ...) for another
/// name or unit, or a unit declared twice.
void declare_unit(PoseCells& cells, const std::string& at, const std::string& name, const std::string& unit,
                  const std::string& shown);

/// The poses of the cells in the units of `units` or, where it gives none, the file's declaration (else
/// m and rad). @throws InputError ("PoseFile.header", "PoseFile.rows", "PoseUnits.*") as
/// parse_pose_csv().
PoseTable pose_table(const PoseCells& cells, const PoseUnits& units);

}  // namespace tetraj::detail
