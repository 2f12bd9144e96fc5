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

// "row 3 (line 4 of weld.csv)": the 1-based data row and the 1-based line of the file.
std::string where(const PoseTable& t, int row, int line) {
  return "row " + std::to_string(row) + " (line " + std::to_string(line) + " of " + t.source + ")";
}

// The column index of each name of the header; the rotation kind from which set is present.
struct Header {
  std::map<std::string, size_t> column;
  std::vector<std::string> names;  // the columns read, in order: x y z + qw qx qy qz or roll pitch yaw
  size_t width = 0;
};

Header read_header(const std::string& line, int line_no, PoseTable& t) {
  Header h;
  const std::vector<std::string> cells = split(line);
  h.width = cells.size();
  for (size_t i = 0; i < cells.size(); ++i) h.column.emplace(lower(cells[i]), i);
  const bool quat = h.column.count("qw") || h.column.count("qx");
  const bool rpy = h.column.count("roll") || h.column.count("yaw");
  const std::string at = "header (line " + std::to_string(line_no) + " of " + t.source + ")";
  if (quat && rpy)
    throw InputError("PoseFile.header",
                     at + ": expected one rotation per row, qw qx qy qz or roll pitch yaw, got both");
  if (!quat && !rpy)
    throw InputError("PoseFile.header", at +
                                            ": expected columns x, y, z and qw, qx, qy, qz (or roll, pitch, "
                                            "yaw), got '" +
                                            line + "'");
  t.rotation = quat ? "quaternion" : "rpy";
  h.names = quat ? std::vector<std::string>{"x", "y", "z", "qw", "qx", "qy", "qz"}
                 : std::vector<std::string>{"x", "y", "z", "roll", "pitch", "yaw"};
  for (const std::string& name : h.names)
    if (!h.column.count(name))
      throw InputError("PoseFile.header", at + ": expected a column '" + name + "', got '" + line + "'");
  return h;
}

PoseRow read_row(const std::string& line, int line_no, int row, const Header& h, const PoseTable& t) {
  const std::vector<std::string> cells = split(line);
  if (cells.size() != h.width)
    throw InputError("PoseFile.rows", where(t, row, line_no) + ": expected " + std::to_string(h.width) +
                                          " values (as many as the header), got " +
                                          std::to_string(cells.size()));
  double v[7];
  for (size_t k = 0; k < h.names.size(); ++k) {
    const std::string& text = cells[h.column.at(h.names[k])];
    char* end = nullptr;
    v[k] = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v[k]))
      throw InputError("PoseFile.rows", where(t, row, line_no) + ": " + h.names[k] +
                                            " expected a finite number, got '" + text + "'");
  }
  PoseRow r;
  r.line = line_no;
  r.pose.p = Vector3(v[0], v[1], v[2]);
  if (t.rotation == "rpy") {
    r.pose.R = tetraj::rpy(v[3], v[4], v[5]);
    return r;
  }
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (!(std::abs(q.norm() - 1.0) <= 1e-3))
    throw InputError("PoseFile.rows", where(t, row, line_no) + ": the quaternion (qw, qx, qy, qz) = (" +
                                          format_number(v[3]) + ", " + format_number(v[4]) + ", " +
                                          format_number(v[5]) + ", " + format_number(v[6]) + ") has norm " +
                                          format_number(q.norm(), 10) +
                                          " (expected a unit quaternion, norm 1 to 1e-3)");
  r.pose.R = q.normalized().toRotationMatrix();
  return r;
}

// The 0-based index in "<prefix>[i]" of an InputError field, or -1.
int index_in(const std::string& field, const std::string& prefix) {
  const size_t at = field.find(prefix + "[");
  if (at == std::string::npos) return -1;
  return std::atoi(field.c_str() + at + prefix.size() + 1);
}

}  // namespace

PoseTable parse_pose_csv(const std::string& text, const std::string& source) {
  PoseTable t;
  t.source = source;
  std::istringstream in(text);
  std::string line;
  Header h;
  bool have_header = false;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    if (!have_header) {
      h = read_header(s, line_no, t);
      have_header = true;
      continue;
    }
    t.rows.push_back(read_row(s, line_no, static_cast<int>(t.rows.size()) + 1, h, t));
  }
  if (!have_header)
    throw InputError("PoseFile.header", source + ": expected a header line naming the columns, got none");
  if (t.rows.size() < 2)
    throw InputError("PoseFile.rows",
                     source + ": expected at least 2 pose rows, got " + std::to_string(t.rows.size()));
  return t;
}

PoseTable read_pose_csv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("PoseFile.path", "expected a readable pose file, got '" + path + "'");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_pose_csv(text.str(), path);
}

// The geometry's and the orientation's refusals name a point or key index (0-based): they are
// repeated with the row (1-based) and its line in front.
Path path_from_poses(const PoseTable& t, double blend_radius) {
  if (!(blend_radius > 0.0) || !std::isfinite(blend_radius))
    throw InputError("PoseFile.blend_radius",
                     "expected a corner blend radius > 0 m, got " + format_number(blend_radius));
  std::vector<Vector3> points;
  std::vector<Matrix3> rotations;
  for (const PoseRow& r : t.rows) {
    points.push_back(r.pose.p);
    rotations.push_back(r.pose.R);
  }
  const std::vector<double> radii(points.size() >= 2 ? points.size() - 2 : 0, blend_radius);
  auto rethrow = [&](const InputError& e, int i) {
    const int k = std::clamp(i, 0, static_cast<int>(t.rows.size()) - 1);
    throw InputError("PoseFile.rows",
                     where(t, k + 1, t.rows[static_cast<size_t>(k)].line) + ": " + e.detail() +
                         " (points[i] and keys[i] are row i+1, radii[i] the blend at row i+2)");
  };
  std::unique_ptr<Path> geometry;
  try {
    geometry = std::make_unique<Path>(Path::from_waypoints(
        points, radii, false, std::make_shared<ConstantOrientation>(Matrix3::Identity())));
  } catch (const InputError& e) {
    const int p = index_in(e.field(), "points");
    const int c = index_in(e.field(), "radii");
    rethrow(e, p >= 0 ? p : c + 1);
  }
  try {
    return geometry->with_orientation(
        std::make_shared<InterpolatedOrientation>(geometry->waypoint_s(), rotations));
  } catch (const InputError& e) {
    rethrow(e, index_in(e.field(), "keys"));
  }
  throw InputError("PoseFile.rows", "unreachable");
}

}  // namespace tetraj
