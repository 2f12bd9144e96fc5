/// @file box.cpp
/// The search box of the swarm (TimingBox): its checks, the cruise speeds it allows and why an x lies
/// outside it. The box itself (clamping, reflecting, box fractions) is cpp/src/box.hpp.
#include "box.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "check.hpp"

namespace tetraj {

namespace {

using detail::expected;
using detail::num;
using detail::require;

// The computed bounds of box_violation's reasons (4.2 reads better than 4.2000000000000002).
constexpr int kBoxDigits = detail::kOptionDigits;

bool finite(double v) { return std::isfinite(v); }

std::string field(const char* name) { return std::string("TimingBox.") + name; }

void check_box_value(bool ok, const char* name, double value, const std::string& what) {
  require(ok, field(name), [&] { return expected(what, num(value)); });
}

void validate_modes(const TimingBox& o) {
  if (o.cruise_speed) {
    const double v = *o.cruise_speed;
    check_box_value(finite(v) && v > 0.0, "cruise_speed", v, "0 or NaN (free) or a finite speed > 0 [m/s]");
  }
  if (!o.total_time) return;
  const double T = *o.total_time;
  require(!o.cruise_speed, field("total_time"), [&] {
    return expected("at most one of cruise_speed and total_time (0 = free)",
                    num(T) + " with cruise_speed = " + num(*o.cruise_speed));
  });
  const double lo = detail::box_t_f_lo(o, o.alpha1);
  check_box_value(finite(T) && T >= lo && T <= o.t_max, "total_time", T,
                  "0 or NaN (free) or a time in the box, " + num(lo) +
                      " <= total_time <= t_max = " + num(o.t_max) + " [s] (pso.t_min, pso.t_max)");
}

}  // namespace

void validate(const TimingBox& o) {
  check_box_value(finite(o.t_min) && o.t_min > 0.0, "t_min", o.t_min, "finite and > 0 [s]");
  check_box_value(finite(o.t_max) && o.t_max > o.t_min, "t_max", o.t_max, "finite and > t_min [s]");
  check_box_value(o.alpha1 > 0.0 && o.alpha1 < 1.0, "alpha1", o.alpha1, "0 < alpha1 < alpha2 < 1");
  check_box_value(o.alpha2 > o.alpha1 && o.alpha2 < 1.0, "alpha2", o.alpha2,
                  "alpha1 = " + num(o.alpha1) + " < alpha2 < 1");
  check_box_value(finite(o.t_b_min) && o.t_b_min >= 0.0, "t_b_min", o.t_b_min, "finite and >= 0 [s]");
  check_box_value(!(o.t_b_min > 0.0) || 4.0 * o.t_b_min / (1.0 - o.alpha1) < o.t_max, "t_b_min", o.t_b_min,
                  "4 t_b_min / (1 - alpha1) < t_max (room for the transitions) [s]");
  check_box_value(o.t_a_margin >= 0.0 && o.t_a_margin < 1.0, "t_a_margin", o.t_a_margin,
                  "0 <= t_a_margin < 1");
  check_named(o.uniform);
  check_box_value(finite(o.seam_lead) && o.seam_lead >= 0.0, "seam_lead", o.seam_lead,
                  "finite and >= 0 [m] (the shorter lead, path.lead_in / path.lead_out)");
  validate_modes(o);
}

std::array<double, 2> uniform_shares(const TimingBox& o, double path_length) {
  if (o.uniform == UniformMode::shares) return {o.alpha1, o.alpha2};
  require(finite(path_length) && path_length > 0.0, "Objective.path_length", [&] {
    return expected("the path length s_e > 0 [m] (needed by mode.uniform = \"seam\")", num(path_length));
  });
  require(o.seam_lead > 0.0, "TimingBox.seam_lead", [&] {
    return expected(
        "a lead-in and a lead-out > 0 m for mode.uniform = \"seam\" (the ramps run on them: set "
        "path.lead_in and path.lead_out)",
        "a shorter lead of " + num(o.seam_lead) + " m");
  });
  const double L = o.seam_lead;
  const double c = std::max(0.0, (path_length - 2.0 * L) / (path_length + 2.0 * L));
  return {c, c + (1.0 - c) * o.alpha2};
}

double default_t_max(const TimingBox& box, double path_length) {
  TimingBox o = box;
  o.t_max = TimingBox{}.t_max;
  o.cruise_speed.reset();
  o.total_time.reset();
  validate(o);
  double t_max = o.t_max;
  if (box.total_time) {
    const double T = *box.total_time;
    check_box_value(finite(T) && T > 0.0, "total_time", T, "0 or NaN (free) or a finite time > 0 [s]");
    t_max = std::max(t_max, T);
  }
  if (box.cruise_speed) {
    const double v = *box.cruise_speed;
    check_box_value(finite(v) && v > 0.0, "cruise_speed", v, "0 or NaN (free) or a finite speed > 0 [m/s]");
    require(finite(path_length) && path_length > 0.0, "Objective.path_length", [&] {
      return expected("the path length s_e > 0 [m] (needed by TimingBox.cruise_speed)", num(path_length));
    });
    t_max = std::max(t_max, 2.0 * path_length / (v * (1.0 + uniform_shares(o, path_length)[0])));
  }
  return t_max;
}

std::array<double, 2> cruise_speed_range(const TimingBox& box, double path_length) {
  TimingBox o = box;
  o.cruise_speed.reset();
  o.total_time.reset();
  validate(o);
  require(finite(path_length) && path_length > 0.0, "cruise_speed_range.path_length",
          [&] { return expected("a length > 0 [m]", num(path_length)); });
  // t_f + t_u = S is feasible iff cruise_t_f_range(S) is not empty; the conditions are linear in S:
  // S >= t_f_lo (1 + a1), S <= t_max (1 + a2), and with t_b_min > 0
  // S >= 4 t_b_min (1 + a1) / (1 - a1), S <= 2 t_max - 4 t_b_min (a: uniform_shares()).
  const std::array<double, 2> a = uniform_shares(o, path_length);
  double S_lo = detail::box_t_f_lo(o, a[0]) * (1.0 + a[0]);
  double S_hi = o.t_max * (1.0 + a[1]);
  if (o.t_b_min > 0.0) {
    S_lo = std::max(S_lo, 4.0 * o.t_b_min * (1.0 + a[0]) / (1.0 - a[0]));
    S_hi = std::min(S_hi, 2.0 * o.t_max - 4.0 * o.t_b_min);
  }
  return {2.0 * path_length / S_hi, 2.0 * path_length / S_lo};
}

void detail::check_modes(const TimingBox& o, double path_length) {
  const std::array<double, 2> a = uniform_shares(o, path_length);  // checks mode seam's needs
  if (o.total_time && *o.total_time < box_t_f_lo(o, a[0]))
    check_box_value(false, "total_time", *o.total_time,
                    "a time in the box, " + num(box_t_f_lo(o, a[0])) +
                        " <= total_time <= t_max = " + num(o.t_max) + " [s]");
  if (!o.cruise_speed) return;
  require(finite(path_length) && path_length > 0.0, "Objective.path_length", [&] {
    return expected("the path length s_e > 0 [m] (needed by TimingBox.cruise_speed)", num(path_length));
  });
  const std::array<double, 2> r = cruise_t_f_range(o, 2.0 * path_length / *o.cruise_speed, a);
  if (r[0] <= r[1]) return;
  const std::array<double, 2> v = cruise_speed_range(o, path_length);
  check_box_value(false, "cruise_speed", *o.cruise_speed,
                  "a speed the box allows on this path (s_e = " + num(path_length) + " m): " + num(v[0]) +
                      " <= cruise_speed <= " + num(v[1]) +
                      " [m/s] (sd_max = 2 s_e / (t_f + t_u) with t_f <= t_max = " + num(o.t_max) + " s, " +
                      num(a[0]) + " t_f <= t_u <= " + num(a[1]) +
                      " t_f; a slower speed needs a larger pso.t_max)");
}

namespace {

// The reason of box_violation for a t_f outside [t_f_lo, t_max], or "".
std::string t_f_reason(const TimingBox& o, const detail::Box& box, double t_f, double rtol) {
  auto d = [](double v) { return num(v, kBoxDigits); };
  if (t_f < box.t_f_lo - rtol * box.t_f_lo) {
    const bool tb = box.t_f_lo > o.t_min;
    return "t_f = " + d(t_f) + " s is below the smallest t_f " + d(box.t_f_lo) + " s (" +
           (tb ? "4 t_b_min / (1 - alpha1), t_b_min = " : "t_min = ") + d(tb ? o.t_b_min : o.t_min) + " s)";
  }
  if (t_f > o.t_max + rtol * o.t_max) return "t_f = " + d(t_f) + " s is above t_max = " + d(o.t_max) + " s";
  return "";
}

// The reason for a t_u outside [t_u_lo(t_f), t_u_hi(t_f)], or "".
std::string t_u_reason(const TimingBox& o, const detail::Box& box, double t_f, double t_u, double rtol) {
  auto d = [](double v) { return num(v, kBoxDigits); };
  const double u_lo = box.t_u_lo(t_f), u_hi = box.t_u_hi(t_f);
  if (t_u < u_lo - rtol * t_f && o.uniform == UniformMode::seam)
    return "t_u = " + d(t_u) + " s is below c t_f = " + d(u_lo) +
           " s (mode.uniform = seam: c = " + d(box.alpha1) +
           " = (s_e - 2 L)/(s_e + 2 L), the ramps within the shorter lead L = " + d(o.seam_lead) +
           " m; t_u / t_f = " + d(t_u / t_f) + ")";
  if (t_u < u_lo - rtol * t_f)
    return "t_u = " + d(t_u) + " s is below alpha1 t_f = " + d(u_lo) + " s (alpha1 = " + d(o.alpha1) +
           ", t_u / t_f = " + d(t_u / t_f) + ")";
  if (!(t_u > u_hi + rtol * t_f)) return "";
  if (u_hi < box.alpha2 * t_f)
    return "t_u = " + d(t_u) + " s is above t_f - 4 t_b_min = " + d(u_hi) + " s (t_b_min = " + d(o.t_b_min) +
           " s)";
  if (o.uniform == UniformMode::seam)
    return "t_u = " + d(t_u) + " s is above (c + (1 - c) alpha2) t_f = " + d(u_hi) +
           " s (mode.uniform = seam, c = " + d(box.alpha1) + ", alpha2 = " + d(o.alpha2) +
           ", t_u / t_f = " + d(t_u / t_f) + ")";
  return "t_u = " + d(t_u) + " s is above alpha2 t_f = " + d(u_hi) + " s (alpha2 = " + d(o.alpha2) +
         ", t_u / t_f = " + d(t_u / t_f) + ")";
}

// The reason for a t_a outside [0, t_a_hi(t_f, t_u)], or "".
std::string t_a_reason(const TimingBox& o, const detail::Box& box, double t_f, double t_u, double t_a,
                       double rtol) {
  auto d = [](double v) { return num(v, kBoxDigits); };
  const double a_hi = box.t_a_hi(t_f, t_u);
  if (t_a < 0.0 - rtol * t_f) return "t_a = " + d(t_a) + " s is below 0 s";
  if (!(t_a > a_hi + rtol * t_f)) return "";
  const double margin_hi = (1.0 - o.t_a_margin) * (t_f - t_u) / 2.0;
  if (a_hi < margin_hi)
    return "t_a = " + d(t_a) + " s is above (t_f - t_u - 4 t_b_min)/2 = " + d(a_hi) +
           " s (t_b_min = " + d(o.t_b_min) + " s: t_b = " + d((t_f - t_u - 2.0 * t_a) / 4.0) + " s)";
  return "t_a = " + d(t_a) + " s is above (1 - t_a_margin)(t_f - t_u)/2 = " + d(a_hi) +
         " s (t_a_margin = " + d(o.t_a_margin) + ")";
}

}  // namespace

std::string box_violation(const TimingBox& o, double t_f, double t_u, double t_a, double rtol,
                          double path_length) {
  validate(o);
  require(rtol >= 0.0, "box_violation.rtol", [&] { return expected(">= 0", num(rtol)); });
  if (!(finite(t_f) && finite(t_u) && finite(t_a)))
    return "x = " + format_vector(Eigen::Vector3d(t_f, t_u, t_a)) + " is not finite";
  const detail::Box box(o, path_length);
  std::string reason = t_f_reason(o, box, t_f, rtol);
  if (reason.empty()) reason = t_u_reason(o, box, t_f, t_u, rtol);
  if (reason.empty()) reason = t_a_reason(o, box, t_f, t_u, t_a, rtol);
  return reason;
}

}  // namespace tetraj

namespace tetraj {

namespace {

bool near(double a, double b, double scale, double rtol) { return std::abs(a - b) <= rtol * scale; }

// The bound of t_u or t_a that x sits on, or an empty ActiveBound.
ActiveBound t_u_t_a_bound(const TimingBox& o, const detail::Box& box, double t_f, double t_u, double t_a,
                          double rtol) {
  const bool seam = o.uniform == UniformMode::seam;
  const double u_lo = box.t_u_lo(t_f), u_hi = box.t_u_hi(t_f);
  if (near(t_u, u_lo, t_f, rtol)) {
    if (seam) return {"t_u = c t_f (the ramps fill the shorter lead)", "path.lead_in, path.lead_out", u_lo};
    return {"t_u = alpha1 t_f", "pso.alpha1", u_lo};
  }
  if (near(t_u, u_hi, t_f, rtol)) {
    if (u_hi < box.alpha2 * t_f) return {"t_u = t_f - 4 t_b_min", "pso.t_b_min", u_hi};
    return {seam ? "t_u = (c + (1 - c) alpha2) t_f" : "t_u = alpha2 t_f", "pso.alpha2", u_hi};
  }
  const double a_hi = box.t_a_hi(t_f, t_u);
  if (t_a > 0.0 && near(t_a, a_hi, t_f, rtol)) {
    if (a_hi < (1.0 - o.t_a_margin) * (t_f - t_u) / 2.0) return {"t_b = t_b_min", "pso.t_b_min", a_hi};
    return {"t_a = (1 - t_a_margin)(t_f - t_u)/2", "pso.t_a_margin", a_hi};
  }
  return {};
}

}  // namespace

ActiveBound active_box_bound(const TimingBox& o, double t_f, double t_u, double t_a, double path_length,
                             double rtol) {
  validate(o);
  require(rtol >= 0.0, "active_box_bound.rtol", [&] { return expected(">= 0", num(rtol)); });
  if (!(finite(t_f) && finite(t_u) && finite(t_a))) return {};
  const detail::Box box(o, path_length);
  if (!o.total_time) {  // t_f is searched: its own bounds
    if (near(t_f, o.t_max, o.t_max, rtol)) return {"t_f = t_max", "pso.t_max", o.t_max};
    if (near(t_f, o.t_min, o.t_min, rtol)) return {"t_f = t_min", "pso.t_min", o.t_min};
  }
  return t_u_t_a_bound(o, box, t_f, t_u, t_a, rtol);
}

}  // namespace tetraj
