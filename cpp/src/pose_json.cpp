// JSON pose files (docs/cam-paths.md): a small JSON reader (objects, arrays, numbers, strings, true,
// false, null; each value with its line) and the two layouts, turned into the cells of the one table
// builder (pose_detail.hpp) that also serves CSV.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "check.hpp"
#include "pose_detail.hpp"
#include "tetraj/pose_path.hpp"

namespace tetraj {
namespace {

struct Json {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  double number = 0.0;
  std::string text;         // a string's content
  std::string_view source;  // the value's source text (the document outlives every Json)
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;
  int line = 1;

  const Json* member(const std::string& key) const {
    for (const auto& m : members)
      if (m.first == key) return &m.second;
    return nullptr;
  }
};

const char* kind_name(Json::Kind k) {
  static const char* names[] = {"null", "true/false", "a number", "a string", "an array", "an object"};
  return names[k];
}

class Reader {
 public:
  Reader(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  Json document() {
    Json v = value(0);
    skip();
    if (i_ < s_.size()) fail("the end of the document");
    return v;
  }

 private:
  // One line whatever the text: the line and column (in characters) of the error, and at most 12
  // characters of the text there, up to the end of its line.
  [[noreturn]] void fail(const std::string& expected) const {
    const std::string got =
        i_ < s_.size()
            ? "'" + detail::excerpt(s_.substr(i_, std::min<size_t>(12, s_.find('\n', i_) - i_))) + "'"
            : "the end of the text";
    size_t column = 1;
    for (size_t k = line_start_; k < i_ && k < s_.size(); ++k)
      column += (static_cast<unsigned char>(s_[k]) >> 6) != 2;  // (not a UTF-8 continuation byte)
    detail::fail("PoseFile.json", source_ + ": line " + std::to_string(line_) + ", column " +
                                      std::to_string(column) + ": not JSON: expected " + expected + ", got " +
                                      got);
  }

  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) {
      if (s_[i_] == '\n') {
        ++line_;
        line_start_ = i_ + 1;
      }
      ++i_;
    }
  }

  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }

  Json value(int depth) {
    if (depth > 64) fail("at most 64 nested arrays and objects");
    skip();
    Json v;
    v.line = line_;
    const size_t from = i_;
    if (i_ >= s_.size()) fail("a value");
    const char c = s_[i_];
    if (c == '{') {
      object(v, depth);
    } else if (c == '[') {
      array(v, depth);
    } else if (c == '"') {
      v.kind = Json::kString;
      v.text = string();
    } else if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 4, "null") == 0) {
      v.kind = c == 't' ? Json::kBool : Json::kNull;
      i_ += 4;
    } else if (s_.compare(i_, 5, "false") == 0) {
      v.kind = Json::kBool;
      i_ += 5;
    } else {
      number(v);
    }
    v.source = std::string_view(s_).substr(from, i_ - from);
    return v;
  }

  void number(Json& v) {
    const size_t from = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    auto digits = [&] {
      const size_t d = i_;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      return i_ > d;
    };
    bool ok = digits();
    if (ok && i_ < s_.size() && s_[i_] == '.') ok = (++i_, digits());
    if (ok && i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      ok = digits();
    }
    if (!ok) {
      i_ = from;
      fail("a value (an object, an array, a number, a string, true, false or null)");
    }
    v.kind = Json::kNumber;
    v.number = std::strtod(s_.substr(from, i_ - from).c_str(), nullptr);
  }

  std::string string() {
    ++i_;  // the opening quote
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\n') fail("a closing '\"' on the line of the string");
      if (s_[i_] == '\\') {
        ++i_;
        if (i_ >= s_.size()) break;
        const char e = s_[i_];
        const std::string plain = "\"\\/bfnrt", meant = "\"\\/\b\f\n\r\t";
        const size_t k = plain.find(e);
        if (k != std::string::npos) {
          out += meant[k];
        } else if (e == 'u' && i_ + 4 < s_.size()) {
          out += '?';  // (names and units are ASCII; any other character is kept as '?')
          i_ += 4;
        } else {
          fail("a JSON escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
        }
        ++i_;
        continue;
      }
      out += s_[i_++];
    }
    if (i_ >= s_.size()) fail("a closing '\"'");
    ++i_;
    return out;
  }

  void array(Json& v, int depth) {
    v.kind = Json::kArray;
    ++i_;
    if (eat(']')) return;
    do {
      v.items.push_back(value(depth + 1));
    } while (eat(','));
    if (!eat(']')) fail("',' or ']'");
  }

  void object(Json& v, int depth) {
    v.kind = Json::kObject;
    ++i_;
    if (eat('}')) return;
    do {
      skip();
      if (i_ >= s_.size() || s_[i_] != '"') fail("a key in double quotes");
      std::string key = string();
      if (!eat(':')) fail("':' after the key \"" + detail::excerpt(key) + "\"");
      v.members.emplace_back(std::move(key), value(depth + 1));
    } while (eat(','));
    if (!eat('}')) fail("',' or '}'");
  }

  const std::string& s_;
  const std::string& source_;
  size_t i_ = 0;
  size_t line_start_ = 0;  // where line_ starts
  int line_ = 1;
};

// "rows[2], line 9 of seam.json"
std::string located(const std::string& name, const Json& v, const std::string& source) {
  return name + ", line " + std::to_string(v.line) + " of " + source;
}

[[noreturn]] void layout_error(const std::string& at, const std::string& expected, const Json& got) {
  detail::fail("PoseFile.json", at + ": expected " + expected + ", got " + kind_name(got.kind) + " '" +
                                    detail::excerpt(std::string(got.source)) + "'");
}

const std::string kLayouts =
    "an object with \"rows\" (arrays of values named by \"columns\", or objects), or a list of objects";

// "units": {"length": "m" | "mm", "angle": "rad" | "deg"}, the file's declaration.
void read_units(const Json* units, detail::PoseCells& c) {
  if (!units) return;
  const std::string at = located("units", *units, c.source);
  if (units->kind != Json::kObject)
    layout_error(at, "an object {\"length\": \"m\" or \"mm\", \"angle\": \"rad\" or \"deg\"}", *units);
  for (const auto& [name, unit] : units->members) {
    const bool text = unit.kind == Json::kString;
    detail::declare_unit(c, at, name, text ? unit.text : "",
                         text ? "\"" + unit.text + "\"" : std::string(unit.source));
  }
}

detail::PoseCell cell_of(const Json& v) {
  detail::PoseCell c;
  c.text = v.kind == Json::kString ? "\"" + v.text + "\"" : std::string(v.source);
  c.number = v.kind == Json::kNumber;
  c.value = v.number;
  return c;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Rows of values named by "columns".
void array_rows(const Json& rows, const Json* columns, detail::PoseCells& c) {
  if (!columns)
    layout_error(located("rows[0]", rows.items[0], c.source),
                 "\"columns\" naming the values of "
                 "rows of arrays, or rows as objects",
                 rows.items[0]);
  if (columns->kind != Json::kArray)
    layout_error(located("columns", *columns, c.source), "a list of names", *columns);
  for (size_t k = 0; k < columns->items.size(); ++k) {
    const Json& name = columns->items[k];
    if (name.kind != Json::kString)
      layout_error(located("columns[" + std::to_string(k) + "]", name, c.source), "a column name (a string)",
                   name);
    c.header.push_back(name.text);
  }
  c.header_at = "columns (line " + std::to_string(columns->line) + " of " + c.source + ")";
  c.header_text = joined(c.header);
  for (size_t i = 0; i < rows.items.size(); ++i) {
    const Json& row = rows.items[i];
    const std::string at = located("rows[" + std::to_string(i) + "]", row, c.source);
    if (row.kind != Json::kArray)
      layout_error(at, i ? "an array of values, as rows[0]" : "an array of values", row);
    std::vector<detail::PoseCell> cells;
    for (const Json& v : row.items) cells.push_back(cell_of(v));
    c.rows.push_back(std::move(cells));
    c.row_at.push_back(at);
    c.row_line.push_back(row.line);
  }
}

// Rows as objects: the keys of rows[0] are the columns; every row has the same keys.
void object_rows(const Json& rows, detail::PoseCells& c) {
  const Json& first = rows.items[0];
  for (const auto& m : first.members) c.header.push_back(m.first);
  c.header_at = "the keys of rows[0] (line " + std::to_string(first.line) + " of " + c.source + ")";
  c.header_text = joined(c.header);
  for (size_t i = 0; i < rows.items.size(); ++i) {
    const Json& row = rows.items[i];
    const std::string at = located("rows[" + std::to_string(i) + "]", row, c.source);
    if (row.kind != Json::kObject) layout_error(at, "an object, as rows[0]", row);
    std::vector<std::string> keys;
    for (const auto& m : row.members) keys.push_back(m.first);
    std::vector<detail::PoseCell> cells;
    for (const std::string& name : c.header) {
      const Json* v = row.member(name);
      if (!v || keys.size() != c.header.size())
        detail::fail("PoseFile.rows", "row " + std::to_string(i + 1) + " (" + at +
                                          "): expected the keys of rows[0] (" + c.header_text + "), got (" +
                                          joined(keys) + ")");
      cells.push_back(cell_of(*v));
    }
    c.rows.push_back(std::move(cells));
    c.row_at.push_back(at);
    c.row_line.push_back(row.line);
  }
}

}  // namespace

PoseTable parse_pose_json(const std::string& text, const std::string& source, const PoseUnits& units) {
  const std::string utf8 = detail::utf8_text(text, source);
  const Json doc = Reader(utf8, source).document();
  detail::PoseCells c;
  c.source = source;
  c.declare_hint = "add \"units\": {\"length\": \"mm\"} to the file";
  const Json* rows = &doc;
  const Json* columns = nullptr;
  if (doc.kind == Json::kObject) {
    rows = doc.member("rows");
    if (!rows) layout_error(source, kLayouts + " (no \"rows\")", doc);
    columns = doc.member("columns");
    read_units(doc.member("units"), c);
  }
  if (rows->kind != Json::kArray)
    layout_error(located(rows == &doc ? "the document" : "rows", *rows, source), kLayouts, *rows);
  if (rows->items.empty()) detail::fail("PoseFile.rows", source + ": expected at least 2 pose rows, got 0");
  if (rows->items[0].kind == Json::kObject)
    object_rows(*rows, c);
  else
    array_rows(*rows, columns, c);
  return detail::pose_table(c, units);
}

}  // namespace tetraj
