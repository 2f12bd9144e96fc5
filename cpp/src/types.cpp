#include "tetraj/types.hpp"

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <sstream>

namespace tetraj {

namespace {
std::atomic<InterruptCheck> g_interrupt_check{nullptr};
std::atomic<bool> g_interrupted{false};
}  // namespace

void set_interrupt_check(InterruptCheck check) { g_interrupt_check.store(check); }

void clear_interrupt() { g_interrupted.store(false); }

std::string format_count(double count) {
  if (count >= 1e5 && count < 1e18) {
    const int e = static_cast<int>(std::floor(std::log10(count)));
    const double d = count / std::pow(10.0, e);
    if (std::abs(d - std::round(d)) < 1e-12)
      return std::to_string(static_cast<int>(std::round(d))) + "e" + std::to_string(e);
  }
  std::ostringstream o;
  o.precision(17);
  o << count;
  return o.str();
}

void check_interrupt() {
  if (g_interrupted.load(std::memory_order_relaxed)) throw Interrupted();
  thread_local std::chrono::steady_clock::time_point last{};
  const auto now = std::chrono::steady_clock::now();
  if (now - last < std::chrono::milliseconds(kInterruptPollMs)) return;
  last = now;
  const InterruptCheck check = g_interrupt_check.load();
  if (!check) return;
  try {
    if (!check()) return;
  } catch (...) {
    g_interrupted.store(true);
    throw;
  }
  g_interrupted.store(true);
  throw Interrupted();
}

Matrix3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Matrix3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Matrix3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Matrix3 rpy(double roll, double pitch, double yaw) { return rot_z(yaw) * rot_y(pitch) * rot_x(roll); }

Vector3 rpy_angles(const Matrix3& R) {
  // R = Rz(y) Ry(p) Rx(r): column 0 is (cy cp, sy cp, -sp), row 2 is (-sp, cp sr, cp cr); the hypot
  // keeps pitch accurate near +-pi/2, where asin(-R20) would lose half the digits.
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Pose operator*(const Pose& a, const Pose& b) {
  Pose out;
  out.R = a.R * b.R;
  out.p = a.R * b.p + a.p;
  return out;
}

bool is_rotation(const Matrix3& R) {
  return R.allFinite() && (R.transpose() * R - Matrix3::Identity()).norm() <= 1e-9 && R.determinant() >= 0;
}

std::string format_number(double v) {
  // std::to_chars without a precision is the shortest text that round-trips (C++17, GCC >= 11).
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_number(double v, int digits) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

std::string format_vector(const Vector3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
}

std::string format_matrix(const Matrix3& M) {
  std::string out = "[";
  for (int i = 0; i < 3; ++i) {
    if (i > 0) out += ", ";
    out += format_vector(M.row(i).transpose());
  }
  return out + "]";
}

}  // namespace tetraj
