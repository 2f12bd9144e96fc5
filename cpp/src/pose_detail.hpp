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
  double length_unit = 1.0;                 ///< metres per length unit of the file
  double angle_unit = 1.0;                  ///< radians per angle unit of the file
};

/// The poses of the cells. @throws InputError ("PoseFile.header", "PoseFile.rows") as parse_pose_csv().
PoseTable pose_table(const PoseCells& cells);

}  // namespace tetraj::detail
