// The core's one check helper and one message format (internal).
//
// Every check of a value throws InputError(field, detail): field() is the structured C++ path of the
// value ("TimingBox.alpha2", "RobotSpec.joints[2].qd_max", "evaluate.samples"), detail() says what was
// expected and what was given ("expected 0 < alpha2 < 1, got 1.5"), and what() is "field: detail". The
// Python configuration layer maps field() onto its key; nothing else parses the message.
#pragma once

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
