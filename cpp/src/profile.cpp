#include "tetraj/profile.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "check.hpp"
#include "profile_kernel.hpp"
#include "quadrature.hpp"
#include "tetraj/types.hpp"

namespace tetraj {
namespace {
constexpr double kPi = 3.14159265358979323846;
std::string num(double v) { return detail::num(v, detail::kTimingDigits); }

// Profile::check, and the argument at fault ("x" when it is the combination t_u + 2 t_a < t_f or a
// non-finite value: the three make one point x = [t_f, t_u, t_a]).
std::string check_profile(double t_f, double t_u, double t_a, double s_e, const char*& field) {
  field = "x";
  if (!std::isfinite(t_f) || !std::isfinite(t_u) || !std::isfinite(t_a))
    return "x = [t_f, t_u, t_a] = [" + num(t_f) + ", " + num(t_u) + ", " + num(t_a) + "] must be finite";
  field = "t_f";
  if (!(t_f > 0)) return "t_f = " + num(t_f) + " s: expected > 0";
  field = "t_u";
  if (!(t_u >= 0)) return "t_u = " + num(t_u) + " s: expected >= 0";
  field = "t_a";
  if (!(t_a >= 0)) return "t_a = " + num(t_a) + " s: expected >= 0";
  field = "x";
  const double t_b = (t_f - t_u - 2 * t_a) / 4;
  if (!(t_b > 1e-12 * t_f))
    return "t_b = (t_f - t_u - 2 t_a)/4 = " + num(t_b) +
           " s: expected > 0 (need t_u + 2 t_a < t_f; got t_f = " + num(t_f) + ", t_u = " + num(t_u) +
           ", t_a = " + num(t_a) + ")";
  field = "s_e";
  if (!(s_e > 0) || !std::isfinite(s_e)) return "s_e = " + num(s_e) + " m: expected a path length > 0";
  field = "";
  return {};
}

// Out of line: the error's string building stays off the sampling path.
[[noreturn]] __attribute__((noinline)) void bad_panel_count(int intervals) {
  detail::fail("Profile.sample_phase_lobatto.intervals",
               "intervals = " + std::to_string(intervals) +
                   ": expected a positive multiple of 4 (4 samples per panel)");
}
}  // namespace

std::string Profile::check(double t_f, double t_u, double t_a, double s_e) {
  const char* field = "";
  return check_profile(t_f, t_u, t_a, s_e, field);
}

Profile::Profile(double t_f, double t_u, double t_a, double s_e) {
  const char* field = "";
  const std::string why = check_profile(t_f, t_u, t_a, s_e, field);
  if (!why.empty()) detail::fail(std::string("Profile.") + field, why);
  t_f_ = t_f;
  t_u_ = t_u;
  t_a_ = t_a;
  s_e_ = s_e;
  t_b_ = (t_f - t_u - 2 * t_a) / 4;
  a_ = s_e / ((t_a + t_b_) * (t_a + 2 * t_b_ + t_u));  // eq. (8)
  const double dur[7] = {t_b_, t_a, t_b_, t_u, t_b_, t_a, t_b_};
  // Acceleration at the start and end of each phase; transitions are raised cosines between them.
  const double a0[7] = {0, a_, a_, 0, 0, -a_, -a_};
  const double a1[7] = {a_, a_, 0, 0, -a_, -a_, 0};
  T_[0] = 0;
  s0_[0] = 0;
  v0_[0] = 0;
  for (int k = 0; k < 7; ++k) {
    const size_t i = static_cast<size_t>(k);
    acc0_[i] = a0[k];
    acc1_[i] = a1[k];
    T_[i + 1] = k < 6 ? T_[i] + dur[k] : t_f;  // the exact end despite round-off in the sum
    const ProfileState end = phase_end(k);
    s0_[i + 1] = end.s;
    v0_[i + 1] = end.sd;
  }
}

// at_phase(k, T_{k+1}), the end of phase k. A raised cosine ends where w tau = pi: cos = -1 and sin = 0
// there, without the sincos (at_phase's gives them to round-off), so sdd = a0 + d = acc1 and sddd = 0.
ProfileState Profile::phase_end(int k) const {
  const size_t i = static_cast<size_t>(k);
  const double a0 = acc0_[i], d = acc1_[i] - acc0_[i];
  if (d == 0.0) return at_phase(k, T_[i + 1]);
  const double tau = T_[i + 1] - T_[i], w = kPi / t_b_, m = a0 + 0.5 * d;
  ProfileState st;
  st.phase = k;
  st.sdd = m + 0.5 * d;
  st.sddd = 0.0;
  st.sd = v0_[i] + m * tau;
  st.s = s0_[i] + v0_[i] * tau + 0.5 * m * tau * tau - d / (w * w);
  return st;
}

int Profile::phase_index(double t) const {
  const auto it = std::upper_bound(T_.begin() + 1, T_.end() - 1, t);
  return static_cast<int>(it - T_.begin()) - 1;
}

ProfileState Profile::at_phase(int k, double t) const {
  // (a phase outside 0..6 would read past the per-phase arrays)
  if (k < 0 || k > 6)
    detail::fail("Profile.at_phase.phase", "phase = " + std::to_string(k) + ": expected 0..6");
  if (std::isnan(t)) detail::fail("Profile.at_phase.t", "t = nan: expected a time [s]");
  const size_t i = static_cast<size_t>(k);
  const double tau = t - T_[i];
  const double a0 = acc0_[i], d = acc1_[i] - acc0_[i];
  ProfileState st;
  st.phase = k;
  if (d == 0.0) {  // constant acceleration (holds and cruise)
    st.sdd = a0;
    st.sddd = 0.0;
    st.sd = v0_[i] + a0 * tau;
    st.s = s0_[i] + v0_[i] * tau + 0.5 * a0 * tau * tau;
  } else {  // sdd = a0 + d/2 (1 - cos(w tau)), w = pi / t_b
    const double w = kPi / t_b_;
    const double c = std::cos(w * tau), sn = std::sin(w * tau);
    const double m = a0 + 0.5 * d;
    st.sdd = m - 0.5 * d * c;
    st.sddd = 0.5 * d * w * sn;
    st.sd = v0_[i] + m * tau - 0.5 * d * sn / w;
    st.s = s0_[i] + v0_[i] * tau + 0.5 * m * tau * tau + 0.5 * d * (c - 1.0) / (w * w);
  }
  return st;
}

ProfileState Profile::at(double t) const {
  if (std::isnan(t)) detail::fail("Profile.at.t", "t = nan: expected a time [s] (clamped to [0, t_f])");
  t = std::clamp(t, 0.0, t_f_);
  return at_phase(phase_index(t), t);
}

double Profile::time_at(double s) const {
  if (std::isnan(s))
    detail::fail("Profile.time_at.s", "s = nan: expected an arc length [m] (clamped to [0, s_e])");
  if (s <= 0) return 0.0;
  if (s >= s_e_) return t_f_;
  // Phase whose s-range holds s, then Newton on s(t) - s (s' = sd > 0 inside (0, t_f)) kept inside a
  // shrinking bracket; a step that would leave the bracket is replaced by a bisection.
  int k = 0;
  while (k < 6 && s0_[static_cast<size_t>(k + 1)] <= s) ++k;
  double lo = T_[static_cast<size_t>(k)], hi = T_[static_cast<size_t>(k + 1)];
  // The start: the root of the phase's quadratic at its mean acceleration (exact in a hold or the
  // cruise, where Newton then only confirms it; ~4 steps fewer than from the middle), the middle when
  // that falls outside the phase.
  const size_t i = static_cast<size_t>(k);
  const double ds = s - s0_[i], v0 = v0_[i], mean = 0.5 * (acc0_[i] + acc1_[i]);
  double t = lo + 2.0 * ds / (v0 + std::sqrt(std::max(0.0, v0 * v0 + 2.0 * mean * ds)));
  if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const ProfileState st = at_phase(k, t);
    const double f = st.s - s;
    if (f == 0.0) return t;
    if (f < 0)
      lo = t;
    else
      hi = t;
    const double tn = st.sd > 0 ? t - f / st.sd : lo - 1.0;
    if (tn > lo && tn < hi) {
      if (std::abs(tn - t) <= 1e-15 * t_f_) return tn;
      t = tn;
    } else {
      t = 0.5 * (lo + hi);
    }
    if (hi - lo <= 1e-15 * t_f_) break;
  }
  return t;
}

// Inlined into the three sample_phase functions (a call per piece otherwise: ~200 instructions per
// evaluation).
__attribute__((always_inline)) inline void Profile::sample_impl(int phase, double t0, double t1,
                                                                int intervals, bool lobatto, double* s,
                                                                double* sd, double* sdd, double* sddd) const {
  const size_t i = static_cast<size_t>(phase);
  const double h = (t1 - t0) / intervals;
  const double a0 = acc0_[i], d = acc1_[i] - acc0_[i];
  const double v0 = v0_[i], p0 = s0_[i], T = T_[i];
  const double H = detail::lobatto_panel_width(t0, t1, intervals);
  if (lobatto && d == 0.0)
    detail::sample_constant_panels(intervals, t0, H, T, a0, v0, p0, s, sd, sdd, sddd);
  else if (lobatto)
    detail::sample_raised_cosine_panels(intervals, t0, H, T, kPi / t_b_, a0, d, v0, p0, s, sd, sdd, sddd);
  else if (d == 0.0)
    detail::sample_constant_phase(intervals, t0, h, T, a0, v0, p0, s, sd, sdd, sddd);
  else
    detail::sample_raised_cosine_phase(intervals, t0, h, T, kPi / t_b_, a0, d, v0, p0, s, sd, sdd, sddd);
  // The end sample: the phase's own end state (phase_end(), kept as the next phase's start) when the
  // piece ends with the phase (the usual case).
  const ProfileState end =
      t1 == T_[i + 1] ? ProfileState{s0_[i + 1], v0_[i + 1], acc1_[i], 0.0, phase} : at_phase(phase, t1);
  s[intervals] = end.s;
  sd[intervals] = end.sd;
  sdd[intervals] = end.sdd;
  if (sddd) sddd[intervals] = end.sddd;
}

void Profile::sample_phase(int phase, double t0, double t1, int intervals, double* s, double* sd,
                           double* sdd) const {
  sample_impl(phase, t0, t1, intervals, false, s, sd, sdd, nullptr);
}

void Profile::sample_phase(int phase, double t0, double t1, int intervals, double* s, double* sd, double* sdd,
                           double* sddd) const {
  sample_impl(phase, t0, t1, intervals, false, s, sd, sdd, sddd);
}

void Profile::sample_phase_lobatto(int phase, double t0, double t1, int intervals, double* s, double* sd,
                                   double* sdd, double* sddd) const {
  if (intervals < 4 || intervals % 4 != 0) bad_panel_count(intervals);
  sample_impl(phase, t0, t1, intervals, true, s, sd, sdd, sddd);
}

Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> Profile::evaluate(const Eigen::VectorXd& t) const {
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> out(t.size(), 4);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const ProfileState st = at(t(k));
    out.row(k) << st.s, st.sd, st.sdd, st.sddd;
  }
  return out;
}

}  // namespace tetraj
