#include "tetraj/pose_path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "check.hpp"
#include "pose_detail.hpp"

namespace tetraj {
namespace {

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// "row 3 (line 4 of weld.csv)": the 1-based data row and where it is in the file.
std::string where(int row, const std::string& at) { return "row " + std::to_string(row) + " (" + at + ")"; }

// The column index of each name of the header; the rotation kind from which set is present.
struct Header {
  std::map<std::string, size_t> column;
  std::vector<std::string> names;  // the columns read, in order: x y z + qw qx qy qz or roll pitch yaw
  size_t width = 0;
};

Header read_header(const detail::PoseCells& c, PoseTable& t) {
  Header h;
  h.width = c.header.size();
  for (size_t i = 0; i < c.header.size(); ++i) h.column.emplace(lower(c.header[i]), i);
  const bool quat = h.column.count("qw") || h.column.count("qx");
  const bool rpy = h.column.count("roll") || h.column.count("yaw");
  const std::string& at = c.header_at;
  if (quat && rpy)
    detail::fail("PoseFile.header",
                 at + ": expected one rotation per row, qw qx qy qz or roll pitch yaw, got both");
  if (!quat && !rpy)
    detail::fail("PoseFile.header", at +
                                        ": expected columns x, y, z and qw, qx, qy, qz (or roll, pitch, "
                                        "yaw), got '" +
                                        c.header_text + "'");
  t.rotation = quat ? PoseRotation::quaternion : PoseRotation::rpy;
  h.names = quat ? std::vector<std::string>{"x", "y", "z", "qw", "qx", "qy", "qz"}
                 : std::vector<std::string>{"x", "y", "z", "roll", "pitch", "yaw"};
  for (const std::string& name : h.names)
    if (!h.column.count(name))
      detail::fail("PoseFile.header", at + ": expected a column '" + name + "', got '" + c.header_text + "'");
  return h;
}

PoseRow read_row(const detail::PoseCells& c, size_t i, const Header& h, const PoseTable& t) {
  const std::vector<detail::PoseCell>& cells = c.rows[i];
  const std::string at = where(static_cast<int>(i) + 1, c.row_at[i]);
  if (cells.size() != h.width)
    detail::fail("PoseFile.rows", at + ": expected " + std::to_string(h.width) +
                                      " values (as many as the header), got " + std::to_string(cells.size()));
  double v[7];
  for (size_t k = 0; k < h.names.size(); ++k) {
    const detail::PoseCell& cell = cells[h.column.at(h.names[k])];
    if (!cell.number || !std::isfinite(cell.value))
      detail::fail("PoseFile.rows",
                   at + ": " + h.names[k] + " expected a finite number, got '" + cell.text + "'");
    v[k] = cell.value * (k < 3 ? c.length_unit : (t.rotation == PoseRotation::rpy ? c.angle_unit : 1.0));
  }
  PoseRow r;
  r.line = c.row_line[i];
  r.at = c.row_at[i];
  r.pose.p = Vector3(v[0], v[1], v[2]);
  if (t.rotation == PoseRotation::rpy) {
    r.pose.R = tetraj::rpy(v[3], v[4], v[5]);
    return r;
  }
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (!(std::abs(q.norm() - 1.0) <= 1e-3))
    detail::fail("PoseFile.rows",
                 at + ": " +
                     detail::expected("a unit quaternion (norm 1 to 1e-3)",
                                      "(qw, qx, qy, qz) = (" + detail::num(v[3]) + ", " + detail::num(v[4]) +
                                          ", " + detail::num(v[5]) + ", " + detail::num(v[6]) + ") of norm " +
                                          detail::num(q.norm(), detail::kOptionDigits)));
  r.pose.R = q.normalized().toRotationMatrix();
  return r;
}

// A CSV cell: a number if strtod reads all of it.
detail::PoseCell csv_cell(const std::string& text) {
  detail::PoseCell c;
  c.text = text;
  char* end = nullptr;
  c.value = std::strtod(text.c_str(), &end);
  c.number = !text.empty() && end == text.c_str() + text.size();
  return c;
}

bool has_suffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && lower(s.substr(s.size() - suffix.size())) == suffix;
}

// The 0-based index in "<prefix>[i]" of an InputError field, or -1.
int index_in(const std::string& field, const std::string& prefix) {
  const size_t at = field.find(prefix + "[");
  if (at == std::string::npos) return -1;
  return std::atoi(field.c_str() + at + prefix.size() + 1);
}

}  // namespace

namespace detail {

PoseTable pose_table(const PoseCells& c) {
  PoseTable t;
  t.source = c.source;
  const Header h = read_header(c, t);
  for (size_t i = 0; i < c.rows.size(); ++i) t.rows.push_back(read_row(c, i, h, t));
  if (t.rows.size() < 2)
    detail::fail("PoseFile.rows",
                 c.source + ": expected at least 2 pose rows, got " + std::to_string(t.rows.size()));
  return t;
}

}  // namespace detail

PoseTable parse_pose_csv(const std::string& text, const std::string& source) {
  detail::PoseCells c;
  c.source = source;
  std::istringstream in(text);
  std::string line;
  bool have_header = false;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    if (!have_header) {
      c.header = split(s);
      c.header_text = s;
      c.header_at = "header (line " + std::to_string(line_no) + " of " + source + ")";
      have_header = true;
      continue;
    }
    std::vector<detail::PoseCell> cells;
    for (const std::string& cell : split(s)) cells.push_back(csv_cell(cell));
    c.rows.push_back(std::move(cells));
    c.row_at.push_back("line " + std::to_string(line_no) + " of " + source);
    c.row_line.push_back(line_no);
  }
  if (!have_header)
    detail::fail("PoseFile.header", source + ": expected a header line naming the columns, got none");
  return detail::pose_table(c);
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) detail::fail("PoseFile.path", "expected a readable pose file, got '" + path + "'");
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

}  // namespace

PoseTable read_pose_csv(const std::string& path) { return parse_pose_csv(read_text(path), path); }

PoseTable read_pose_file(const std::string& path) {
  const std::string text = read_text(path);
  return has_suffix(path, ".json") ? parse_pose_json(text, path) : parse_pose_csv(text, path);
}

// The geometry's and the orientation's refusals name a point or key index (0-based): they are
// repeated with the row (1-based) and where it is in the file in front. Refusals of the radius or the
// tolerance keep their field (they name a configuration key) with the row in front when they name a
// point.
Path path_from_poses(const PoseTable& t, double blend_radius, const CornerBlend& blend) {
  std::vector<Vector3> points;
  std::vector<Matrix3> rotations;
  for (const PoseRow& r : t.rows) {
    points.push_back(r.pose.p);
    rotations.push_back(r.pose.R);
  }
  const int n = static_cast<int>(t.rows.size());
  auto row_at = [&](int i) {
    const int k = std::clamp(i, 0, n - 1);
    return where(k + 1, t.rows[static_cast<size_t>(k)].at);
  };
  const std::string legend = " (points[i] and keys[i] are row i+1)";
  auto rethrow = [&](const InputError& e, int i) {
    detail::fail("PoseFile.rows", row_at(i) + ": " + e.detail() + legend);
  };
  std::unique_ptr<Path> geometry;
  try {
    geometry = std::make_unique<Path>(Path::from_waypoints(
        points, blend_radius, false, std::make_shared<ConstantOrientation>(Matrix3::Identity()), blend));
  } catch (const InputError& e) {
    const int p = index_in(e.field(), "points");
    if (p >= 0) rethrow(e, p);
    const int at = index_in(e.detail(), "points");  // a radius or tolerance refusal at a corner
    if (at < 0) throw;
    detail::fail(e.field(), row_at(at) + ": " + e.detail() + legend);
  }
  try {
    return geometry->with_orientation(
        std::make_shared<InterpolatedOrientation>(geometry->waypoint_s(), rotations));
  } catch (const InputError& e) {
    rethrow(e, index_in(e.field(), "keys"));
  }
  detail::fail("PoseFile.rows", "unreachable");
}

}  // namespace tetraj
