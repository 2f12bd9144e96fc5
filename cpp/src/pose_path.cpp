#include "tetraj/pose_path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <utility>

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

// A cell in double quotes (as spreadsheets write text cells): its content, "" read as one quote.
std::string unquote(const std::string& cell) {
  if (cell.size() < 2 || cell.front() != '"' || cell.back() != '"') return cell;
  std::string out;
  for (size_t i = 1; i + 1 < cell.size(); ++i) {
    out += cell[i];
    if (cell[i] == '"' && cell[i + 1] == '"') ++i;
  }
  return out;
}

// The cells of a CSV line, trimmed and unquoted: split at the commas outside double quotes.
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (const char ch : line) {
    if (ch == ',' && !quoted) {
      out.emplace_back();
      continue;
    }
    if (ch == '"') quoted = !quoted;  // ("" inside quotes toggles twice)
    out.back() += ch;
  }
  for (std::string& cell : out) cell = unquote(trim(cell));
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

// A header is quoted longer than a cell (its names are the point), but not whole.
constexpr size_t kHeaderChars = 3 * detail::kExcerptChars;

bool is_pose_column(const std::string& name) {
  static const char* names[] = {"x", "y", "z", "qw", "qx", "qy", "qz", "roll", "pitch", "yaw"};
  return std::find(std::begin(names), std::end(names), name) != std::end(names);
}

// The column of each (lower-case) name; a pose column named twice, in any case, is refused.
void index_columns(const detail::PoseCells& c, Header& h) {
  for (size_t i = 0; i < c.header.size(); ++i) {
    const auto [it, fresh] = h.column.emplace(lower(c.header[i]), i);
    if (!fresh && is_pose_column(it->first))
      detail::fail("PoseFile.header",
                   c.header_at + ": expected each column once (names are case-insensitive), got '" +
                       detail::excerpt(c.header[it->second]) + "' (column " + std::to_string(it->second + 1) +
                       ") and '" + detail::excerpt(c.header[i]) + "' (column " + std::to_string(i + 1) + ")");
  }
}

// A header of one cell holding ';' or a tab: a spreadsheet's export in another list separator.
std::string separator_hint(const detail::PoseCells& c) {
  if (c.header.size() != 1) return "";
  for (const auto& [ch, name] : {std::pair<char, const char*>{';', "';'"}, {'\t', "tabs"}})
    if (c.header_text.find(ch) != std::string::npos)
      return std::string(" (one cell: separated by ") + name +
             "? expected commas; save the file as CSV with commas)";
  return "";
}

Header read_header(const detail::PoseCells& c, PoseTable& t) {
  Header h;
  h.width = c.header.size();
  index_columns(c, h);
  const bool quat = h.column.count("qw") || h.column.count("qx");
  const bool rpy = h.column.count("roll") || h.column.count("yaw");
  const std::string& at = c.header_at;
  const std::string header = detail::excerpt(c.header_text, kHeaderChars);
  if (quat && rpy)
    detail::fail("PoseFile.header",
                 at + ": expected one rotation per row, qw qx qy qz or roll pitch yaw, got both");
  if (!quat && !rpy)
    detail::fail("PoseFile.header", at +
                                        ": expected columns x, y, z and qw, qx, qy, qz (or roll, pitch, "
                                        "yaw), got '" +
                                        header + "'" + separator_hint(c));
  t.rotation = quat ? PoseRotation::quaternion : PoseRotation::rpy;
  h.names = quat ? std::vector<std::string>{"x", "y", "z", "qw", "qx", "qy", "qz"}
                 : std::vector<std::string>{"x", "y", "z", "roll", "pitch", "yaw"};
  for (const std::string& name : h.names)
    if (!h.column.count(name))
      detail::fail("PoseFile.header", at + ": expected a column '" + name + "', got '" + header + "'");
  return h;
}

// Metres and radians per unit of the file, and whether its lengths are read in millimetres.
struct Scale {
  double length = 1.0, angle = 1.0;
  bool mm = false;
};

// A point farther than kMaxPoseDistance from the base: a file in other units than read.
void check_reach(const detail::PoseCells& c, const std::string& at, const Vector3& p, const Scale& u) {
  const double d = p.norm();
  if (d <= kMaxPoseDistance) return;
  const std::string why =
      u.mm ? "the lengths are read in mm"
           : "millimetres? set path.units.length = \"mm\" (PoseUnits), or " + c.declare_hint;
  detail::fail("PoseFile.rows", at + ": the point " + format_vector(p) + " is " +
                                    detail::num(d, detail::kMessageDigits) +
                                    " m from the base (expected at most " + detail::num(kMaxPoseDistance) +
                                    " m: " + why + ")");
}

PoseRow read_row(const detail::PoseCells& c, size_t i, const Header& h, const PoseTable& t, const Scale& u) {
  const std::vector<detail::PoseCell>& cells = c.rows[i];
  const std::string at = where(static_cast<int>(i) + 1, c.row_at[i]);
  if (cells.size() != h.width)
    detail::fail("PoseFile.rows", at + ": expected " + std::to_string(h.width) +
                                      " values (as many as the header), got " + std::to_string(cells.size()));
  double v[7];
  for (size_t k = 0; k < h.names.size(); ++k) {
    const detail::PoseCell& cell = cells[h.column.at(h.names[k])];
    if (!cell.number || !std::isfinite(cell.value))
      detail::fail("PoseFile.rows", at + ": " + h.names[k] + " expected a finite number, got '" +
                                        detail::excerpt(cell.text) + "'");
    v[k] = cell.value * (k < 3 ? u.length : (t.rotation == PoseRotation::rpy ? u.angle : 1.0));
  }
  PoseRow r;
  r.line = c.row_line[i];
  r.at = c.row_at[i];
  r.pose.p = Vector3(v[0], v[1], v[2]);
  check_reach(c, at, r.pose.p, u);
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

// The unit of `name` ("length" or "angle"): the caller's (`given`) or the file's declaration, not two
// different ones; `fallback` when neither gives one.
template <class U>
U unit_of(const detail::PoseCells& c, const std::string& name, const std::optional<U>& given,
          const std::optional<U>& declared, U fallback) {
  if (given && declared && *given != *declared)
    detail::fail("PoseUnits." + name,
                 detail::expected(std::string("the unit the file declares (\"") + to_string(*declared) +
                                      "\", " + c.units_at + ") or none",
                                  std::string("\"") + to_string(*given) + "\""));
  return given ? *given : declared ? *declared : fallback;
}

// A unit name of the caller ("": unset), refused naming what it may be.
template <class U>
std::optional<U> unit_named(const std::string& name, const char* expected_names) {
  if (name.empty()) return std::nullopt;
  const std::optional<U> u = find_named<U>(name);
  if (!u)
    detail::fail(EnumTable<U>::field,
                 detail::expected(std::string(expected_names) + " (or \"\": as the file declares)",
                                  "\"" + detail::excerpt(name) + "\""));
  return u;
}

Scale scale_of(const detail::PoseCells& c, const PoseUnits& units) {
  Scale u;
  u.mm = unit_of(c, "length", units.length, c.declared.length, LengthUnit::m) == LengthUnit::mm;
  u.length = u.mm ? 1e-3 : 1.0;
  u.angle = unit_of(c, "angle", units.angle, c.declared.angle, AngleUnit::rad) == AngleUnit::deg
                ? std::acos(-1.0) / 180.0
                : 1.0;
  return u;
}

// "# units: length = mm, angle = deg" (either or both; or just "mm", "deg"): the file's units.
// Any other comment declares nothing.
void read_units_comment(const std::string& comment, int line_no, detail::PoseCells& c) {
  const std::string body = trim(comment.substr(1));
  if (lower(body.substr(0, 6)) != "units:") return;
  const std::string at = "units (line " + std::to_string(line_no) + " of " + c.source + ")";
  for (const std::string& item : split(body.substr(6))) {
    const size_t eq = item.find('=');
    const std::string unit = trim(eq == std::string::npos ? item : item.substr(eq + 1));
    std::string name = eq == std::string::npos ? "" : lower(trim(item.substr(0, eq)));
    if (name.empty()) name = find_named<AngleUnit>(unit) ? "angle" : "length";
    detail::declare_unit(c, at, name, unit, "\"" + unit + "\"");
  }
}

}  // namespace

namespace detail {

std::string utf8_text(const std::string& text, const std::string& source) {
  const std::string save = ": save it as UTF-8 (a spreadsheet's \"CSV UTF-8\") or plain text";
  for (const char* bom : {"\xFF\xFE", "\xFE\xFF"})
    if (text.rfind(bom, 0) == 0)
      fail("PoseFile.path", source + ": expected UTF-8 text, got UTF-16 (the byte-order mark " +
                                std::string(bom[0] == '\xFF' ? "FF FE" : "FE FF") + ")" + save);
  const size_t nul = text.find('\0');
  if (nul != std::string::npos)
    fail("PoseFile.path",
         source + ": expected UTF-8 text, got a NUL byte on line " +
             std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n')) +
             " (UTF-16, UTF-32 or not text)" + save);
  return text.rfind("\xEF\xBB\xBF", 0) == 0 ? text.substr(3) : text;  // the UTF-8 byte-order mark
}

// One unit of the file's declaration into c.declared (refused when unknown or declared twice).
template <class U>
void declare(PoseCells& c, const std::string& at, const std::string& name, const std::string& unit,
             const std::string& shown, const char* expected_names, std::optional<U>& slot) {
  const std::optional<U> u = find_named<U>(unit);
  if (!u)
    fail("PoseFile.units", at + ": " + name + " expected " + expected_names + ", got " + excerpt(shown));
  if (slot)
    fail("PoseFile.units", at + ": expected one " + name + " unit, got a second: \"" + to_string(*slot) +
                               "\", then \"" + unit + "\"");
  slot = u;
  if (c.units_at.empty()) c.units_at = at;
}

void declare_unit(PoseCells& c, const std::string& at, const std::string& name, const std::string& unit,
                  const std::string& shown) {
  if (name == "length")
    declare(c, at, name, unit, shown, "\"m\" or \"mm\"", c.declared.length);
  else if (name == "angle")
    declare(c, at, name, unit, shown, "\"rad\" or \"deg\"", c.declared.angle);
  else
    fail("PoseFile.units",
         at + ": expected the keys \"length\" and \"angle\", got \"" + excerpt(name) + "\"");
}

PoseTable pose_table(const PoseCells& c, const PoseUnits& units) {
  PoseTable t;
  t.source = c.source;
  const Scale u = scale_of(c, units);
  const Header h = read_header(c, t);
  for (size_t i = 0; i < c.rows.size(); ++i) t.rows.push_back(read_row(c, i, h, t, u));
  if (t.rows.size() < 2)
    detail::fail("PoseFile.rows",
                 c.source + ": expected at least 2 pose rows, got " + std::to_string(t.rows.size()));
  return t;
}

}  // namespace detail

PoseUnits pose_units(const std::string& length, const std::string& angle) {
  return {unit_named<LengthUnit>(length, "\"m\" or \"mm\""),
          unit_named<AngleUnit>(angle, "\"rad\" or \"deg\"")};
}

PoseTable parse_pose_csv(const std::string& text, const std::string& source, const PoseUnits& units) {
  detail::PoseCells c;
  c.source = source;
  c.declare_hint = "write \"# units: length = mm\" above the header";
  std::istringstream in(detail::utf8_text(text, source));
  std::string line;
  bool have_header = false;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string s = trim(line);
    if (!s.empty() && s[0] == '#') read_units_comment(s, line_no, c);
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
  return detail::pose_table(c, units);
}

namespace {

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    detail::fail("PoseFile.path",
                 "'" + path + "' is a directory; expected a pose file (CSV, or JSON by its .json extension)");
  std::ifstream f(path, std::ios::binary);
  if (!f)
    detail::fail("PoseFile.path",
                 "expected a readable pose file, got '" + path + "'" +
                     (std::filesystem::exists(path, ec) ? " (not readable)" : " (no such file)"));
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

}  // namespace

PoseTable read_pose_csv(const std::string& path, const PoseUnits& units) {
  return parse_pose_csv(read_text(path), path, units);
}

PoseTable read_pose_file(const std::string& path, const PoseUnits& units) {
  const std::string text = read_text(path);
  return has_suffix(path, ".json") ? parse_pose_json(text, path, units) : parse_pose_csv(text, path, units);
}

namespace {

// Whether row x lies on the line through p along the unit direction d, ahead of p (to 1e-9 m).
bool on_line(const Vector3& p, const Vector3& d, const Vector3& x) {
  const Vector3 r = x - p;
  return r.dot(d) > 0.0 && (r - r.dot(d) * d).norm() <= 1e-9;
}

// The rows that stay waypoints (0-based, in order). With `join`, an interior row is dropped when it and
// both its neighbours hold the same orientation (bit for bit) and it lies on the line of its run (the
// direction from the run's first row to the next, within 1e-9 m): the path through the rest is the
// same line with the same constant orientation, in one segment instead of one per row.
std::vector<int> kept_rows(const PoseTable& t, bool join) {
  const int n = static_cast<int>(t.rows.size());
  std::vector<int> kept{0};
  Vector3 d = Vector3::Zero();
  for (int i = 1; i < n; ++i) {
    const Pose &a = t.rows[static_cast<size_t>(kept.back())].pose, &x = t.rows[static_cast<size_t>(i)].pose;
    if (kept.back() == i - 1) d = (x.p - a.p).normalized();  // a new run starts at its first edge
    const bool drop = join && i + 1 < n && x.R == a.R && x.R == t.rows[static_cast<size_t>(i + 1)].pose.R &&
                      on_line(a.p, d, x.p) && on_line(a.p, d, t.rows[static_cast<size_t>(i + 1)].pose.p);
    if (!drop) kept.push_back(i);
  }
  return kept;
}

}  // namespace

// The geometry's and the orientation's refusals name a point or key index (0-based): they are
// repeated with the row (1-based) and where it is in the file in front. Refusals of the radius or the
// tolerance keep their field (they name a configuration key) with the row in front when they name a
// point.
Path path_from_poses(const PoseTable& t, double blend_radius, const CornerBlend& blend, bool join_collinear) {
  const std::vector<int> kept = kept_rows(t, join_collinear);
  std::vector<Vector3> points;
  std::vector<Matrix3> rotations;
  for (int r : kept) {
    points.push_back(t.rows[static_cast<size_t>(r)].pose.p);
    rotations.push_back(t.rows[static_cast<size_t>(r)].pose.R);
  }
  const int n = static_cast<int>(kept.size());
  auto row_at = [&](int i) {
    const int k = kept[static_cast<size_t>(std::clamp(i, 0, n - 1))];
    return where(k + 1, t.rows[static_cast<size_t>(k)].at);
  };
  const std::string legend = n == static_cast<int>(t.rows.size())
                                 ? " (points[i] and keys[i] are row i+1)"
                                 : " (points[i] and keys[i] are the rows left after joining collinear ones)";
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
