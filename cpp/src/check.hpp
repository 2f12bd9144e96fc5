// The core's one check helper and one message format (internal).
//
// Every check of a value throws InputError(field, detail): field() is the structured C++ path of the
// value ("TimingBox.alpha2", "RobotSpec.joints[2].qd_max", "evaluate.samples"), detail() says what was
// expected and what was given ("expected 0 < alpha2 < 1, got 1.5"), and what() is "field: detail". The
// Python configuration layer maps field() onto its key; nothing else parses the message.
#pragma once

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>

#include "tetraj/types.hpp"

namespace tetraj::detail {

/// Significant digits of a derived number in a message (a bound computed from other options, a
/// length along the path); a value the user gave is shown by num(v) exactly as it round-trips.
inline constexpr int kMessageDigits = 6;

/// Significant digits of a time, a length or a path speed the timing checks quote (the profile, the
/// sampled timing, TOPP's rows): enough to tell two values 1e-12 apart.
inline constexpr int kTimingDigits = 12;

/// Significant digits of an option value as the configuration quotes it (-0.0002 rather than -2e-04),
/// of a bound computed from options (4.2 rather than 4.2000000000000002) and of the s and t of a
/// PathError along the sampled trajectory.
inline constexpr int kOptionDigits = 10;

/// The one number formatter of messages: the shortest text that round-trips (digits == 0), or
/// `digits` significant digits.
inline std::string num(double v, int digits = 0) {
  return digits > 0 ? format_number(v, digits) : format_number(v);
}

/// The most characters of a text a message quotes (a cell, a name, a piece of a file); excerpt() cuts there.
inline constexpr size_t kExcerptChars = 40;

/// A text as a message may quote it, on one line: control characters and bytes that are not UTF-8 as
/// escapes (\n, \t, \xNN), cut after `max_chars` characters with the length said ("abc... (1000000
/// characters)"), so a message stays one line of readable size whatever the file holds.
inline std::string excerpt(const std::string& text, size_t max_chars = kExcerptChars) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  size_t chars = 0, i = 0;
  for (; i < text.size(); ++chars) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    bool utf8 = len > 1 && i + len <= text.size();
    for (size_t k = 1; utf8 && k < len; ++k) utf8 = (static_cast<unsigned char>(text[i + k]) >> 6) == 2;
    if (chars == max_chars) break;
    if (len == 1 && c >= 0x20 && c != 0x7F) {
      out += static_cast<char>(c);
    } else if (utf8) {
      out += text.substr(i, len);
      i += len;
      continue;
    } else if (c == '\n' || c == '\r' || c == '\t') {
      out += c == '\n' ? "\\n" : c == '\r' ? "\\r" : "\\t";
    } else {
      out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    }
    ++i;
  }
  if (i < text.size()) {
    size_t total = chars;
    for (; i < text.size(); ++i) total += (static_cast<unsigned char>(text[i]) >> 6) != 2;
    out += "... (" + std::to_string(total) + " characters)";
  }
  return out;
}

/// "expected <what>, got <got>": the detail of a value outside what the core accepts.
inline std::string expected(const std::string& what, const std::string& got) {
  return "expected " + what + ", got " + got;
}

/// Throws InputError(field, detail).
[[noreturn]] inline void fail(const std::string& field, const std::string& detail) {
  throw InputError(field, detail);
}

/// fail(field, detail) unless `ok`. `detail` is a string or a callable returning one (built only on
/// failure, for checks on a hot path).
template <class Detail>
inline void require(bool ok, const std::string& field, Detail&& detail) {
  if (ok) return;
  if constexpr (std::is_invocable_v<Detail>)
    fail(field, std::forward<Detail>(detail)());
  else
    fail(field, std::string(std::forward<Detail>(detail)));
}

}  // namespace tetraj::detail
