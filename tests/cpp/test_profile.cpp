// The profile of eq. (6)-(7) against the paper's formulas: eq. (7) and the s_e relation after it, sdd
// literally from eq. (6), s(t_f) = s_e, end conditions, one-sided continuity of the jerk, finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "tetraj/profile.hpp"
#include "tetraj/types.hpp"

namespace {

using tetraj::Profile;

const double kPi = 3.14159265358979323846;
const double kSe = 2 * (0.3 + 0.2) - 8 * 0.03 + 2 * kPi * 0.03;

// Eq. (6) as printed, with global t.
double sdd_eq6(double t, double t_f, double t_u, double t_a, double A) {
  const double tb = (t_f - t_u - 2 * t_a) / 4;
  const double T[8] = {
      0, tb, tb + t_a, 2 * tb + t_a, 2 * tb + t_a + t_u, 3 * tb + t_a + t_u, 3 * tb + 2 * t_a + t_u, t_f};
  if (t < T[1]) return A / 2 * (1 - std::cos(t / tb * kPi));
  if (t < T[2]) return A;
  if (t < T[3]) return A / 2 * (1 - std::cos((t - t_a) / tb * kPi));
  if (t < T[4]) return 0.0;
  if (t < T[5]) return -A / 2 * (1 - std::cos((t - t_a - t_u) / tb * kPi));
  if (t < T[6]) return -A;
  return -A / 2 * (1 - std::cos((t - 2 * t_a - t_u) / tb * kPi));
}

// Its time derivative in phase k (the phases of eq. (6) in order; 0 in the holds and the cruise).
double sddd_eq6(int k, double t, double t_u, double t_a, double A, double tb) {
  const double rate = A / 2 * kPi / tb;
  switch (k) {
    case 0:
      return rate * std::sin(t / tb * kPi);
    case 2:
      return rate * std::sin((t - t_a) / tb * kPi);
    case 4:
      return -rate * std::sin((t - t_a - t_u) / tb * kPi);
    case 6:
      return -rate * std::sin((t - 2 * t_a - t_u) / tb * kPi);
    default:
      return 0.0;
  }
}

using Case = std::tuple<double, double, double, double>;

class ProfileOracle : public ::testing::TestWithParam<Case> {
 protected:
  double t_f() const { return std::get<0>(GetParam()); }
  double t_u() const { return std::get<1>(GetParam()); }
  double t_a() const { return std::get<2>(GetParam()); }
  double s_e() const { return std::get<3>(GetParam()); }
  double t_b() const { return (t_f() - t_u() - 2 * t_a()) / 4; }
  double A() const { return s_e() / ((t_a() + t_b()) * (t_a() + 2 * t_b() + t_u())); }
  Profile make() const { return Profile(t_f(), t_u(), t_a(), s_e()); }
};

TEST_P(ProfileOracle, Eq7Eq8AndSwitchingTimes) {
  const Profile p = make();
  EXPECT_NEAR(p.t_b(), t_b(), 1e-15 * t_f());
  EXPECT_NEAR(p.sdd_max(), A(), 1e-13 * A());
  EXPECT_NEAR(p.sd_max(), A() * (t_a() + t_b()), 1e-13 * A() * t_f());
  const double d[7] = {t_b(), t_a(), t_b(), t_u(), t_b(), t_a(), t_b()};
  double T = 0;
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(p.switching_times()[k], T, 1e-14 * t_f()) << k;
    T += d[k];
  }
  EXPECT_NEAR(p.switching_times()[7], t_f(), 1e-14 * t_f());
}

TEST_P(ProfileOracle, SddIsEq6AndEndsAreAtRest) {
  const Profile p = make();
  for (int i = 0; i <= 1000; ++i) {
    const double t = t_f() * i / 1000.0;
    EXPECT_NEAR(p.at(t).sdd, sdd_eq6(t, t_f(), t_u(), t_a(), A()), 1e-12 * A()) << t;
  }
  const auto end = p.at(t_f());
  EXPECT_NEAR(end.s, s_e(), 1e-13 * s_e());
  EXPECT_NEAR(end.sd, 0.0, 1e-13 * A() * t_f());
  EXPECT_NEAR(end.sdd, 0.0, 1e-13 * A());
  const auto start = p.at(0.0);
  EXPECT_EQ(start.s, 0.0);
  EXPECT_EQ(start.sd, 0.0);
  EXPECT_NEAR(start.sdd, 0.0, 1e-15 * A());
  // cruise: sd = sdd_max (t_a + t_b) on [t3, t4]
  const double t_mid = 0.5 * (p.switching_times()[3] + p.switching_times()[4]);
  EXPECT_NEAR(p.at(t_mid).sd, A() * (t_a() + t_b()), 1e-13 * A() * t_f());
}

TEST_P(ProfileOracle, OneSidedLimitsAgreeAtSwitchingTimes) {
  const Profile p = make();
  const double jerk = A() * kPi / (2 * t_b());
  for (int k = 1; k < 7; ++k) {
    const double T = p.switching_times()[k];
    const auto lo = p.at_phase(k - 1, T), hi = p.at_phase(k, T);
    EXPECT_NEAR(lo.s, hi.s, 1e-13 * s_e()) << k;
    EXPECT_NEAR(lo.sd, hi.sd, 1e-13 * A() * t_f()) << k;
    EXPECT_NEAR(lo.sdd, hi.sdd, 1e-13 * A()) << k;
    EXPECT_NEAR(lo.sddd, hi.sddd, 1e-12 * jerk) << k;
    EXPECT_NEAR(hi.sddd, 0.0, 1e-12 * jerk) << k;
    EXPECT_EQ(lo.phase, k - 1);
    EXPECT_EQ(hi.phase, k);
  }
}

TEST_P(ProfileOracle, DerivativesByFiniteDifferences) {
  const Profile p = make();
  const double h = 1e-5 * t_f();
  for (int i = 1; i < 200; ++i) {
    const double t = t_f() * (i + 0.37) / 200.0;
    bool near = false;
    for (double T : p.switching_times()) near = near || std::abs(t - T) < 3 * h;
    if (near || t > t_f() - 3 * h) continue;
    auto d = [&](auto f) { return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h); };
    const auto st = p.at(t);
    EXPECT_NEAR(d([&](double x) { return p.at(x).s; }), st.sd, 1e-8 * A() * t_f());
    EXPECT_NEAR(d([&](double x) { return p.at(x).sd; }), st.sdd, 1e-8 * A());
    EXPECT_NEAR(d([&](double x) { return p.at(x).sdd; }), st.sddd, 1e-6 * A() / t_b());
  }
}

TEST_P(ProfileOracle, TimeAtInvertsS) {
  const Profile p = make();
  for (int i = 0; i <= 50; ++i) {
    const double s = s_e() * i / 50.0;
    EXPECT_NEAR(p.at(p.time_at(s)).s, s, 1e-13 * s_e());
  }
}

// sample_phase (the structured evaluation's samples: angles by rotation between exact ones) against eq. (6)
// for sdd and its derivative, and against at() (checked above against eq. (6)) for s and sd: whole phases
// and parts of them, at interval counts below, at and above the 32 between exact angles, not multiples of 4.
TEST_P(ProfileOracle, SamplePhaseIsEq6AtEverySample) {
  const Profile p = make();
  const double jerk = A() * kPi / (2 * t_b());
  for (int k = 0; k < 7; ++k) {
    const double T0 = p.switching_times()[k], T1 = p.switching_times()[k + 1];
    if (!(T1 > T0)) continue;  // t_u = 0 or t_a = 0: an empty phase
    for (const auto& [f0, f1] : {std::pair{0.0, 1.0}, std::pair{0.3, 0.9}})
      for (int intervals : {2, 7, 33, 130}) {
        const double t0 = T0 + f0 * (T1 - T0), t1 = f1 == 1.0 ? T1 : T0 + f1 * (T1 - T0);
        std::vector<double> s(intervals + 1), sd(intervals + 1), sdd(intervals + 1), sddd(intervals + 1);
        p.sample_phase(k, t0, t1, intervals, s.data(), sd.data(), sdd.data(), sddd.data());
        for (int j = 0; j <= intervals; ++j) {
          const double t = j == intervals ? t1 : t0 + j * (t1 - t0) / intervals;
          const double tt = std::min(t, std::nextafter(T1, 0.0));  // eq. (6) of this phase at its end
          const auto st = p.at_phase(k, t);
          EXPECT_NEAR(sdd[j], sdd_eq6(tt, t_f(), t_u(), t_a(), A()), 1e-12 * A()) << k << " " << j;
          EXPECT_NEAR(sddd[j], sddd_eq6(k, tt, t_u(), t_a(), A(), t_b()), 1e-11 * jerk) << k << " " << j;
          EXPECT_NEAR(s[j], st.s, 1e-14 * s_e()) << k << " " << j;
          EXPECT_NEAR(sd[j], st.sd, 1e-14 * A() * t_f()) << k << " " << j;
        }
      }
  }
}

// sample_phase_lobatto (the closed-form cruise's ramps: the nodes of 5-point Gauss-Lobatto panels,
// written out here) against eq. (6) and at() alike, on whole phases and parts, from 1 to 33 panels.
TEST_P(ProfileOracle, SamplePhaseLobattoIsEq6AtTheNodes) {
  const Profile p = make();
  const double jerk = A() * kPi / (2 * t_b());
  const double r = std::sqrt(3.0 / 7.0), node[4] = {0.0, 0.5 * (1.0 - r), 0.5, 0.5 * (1.0 + r)};
  for (int k = 0; k < 7; ++k) {
    const double T0 = p.switching_times()[k], T1 = p.switching_times()[k + 1];
    if (!(T1 > T0)) continue;
    for (const auto& [f0, f1] : {std::pair{0.0, 1.0}, std::pair{0.3, 0.9}})
      for (int panels : {1, 2, 9, 33}) {
        const int intervals = 4 * panels;
        const double t0 = T0 + f0 * (T1 - T0), t1 = f1 == 1.0 ? T1 : T0 + f1 * (T1 - T0);
        const double H = (t1 - t0) / panels;
        std::vector<double> s(intervals + 1), sd(intervals + 1), sdd(intervals + 1), sddd(intervals + 1);
        p.sample_phase_lobatto(k, t0, t1, intervals, s.data(), sd.data(), sdd.data(), sddd.data());
        std::vector<double> s2(intervals + 1), sd2(intervals + 1), sdd2(intervals + 1);
        p.sample_phase_lobatto(k, t0, t1, intervals, s2.data(), sd2.data(), sdd2.data());  // no sddd
        for (int j = 0; j <= intervals; ++j) {
          const double t = j == intervals ? t1 : t0 + (j / 4 + node[j % 4]) * H;
          const double tt = std::min(t, std::nextafter(T1, 0.0));
          const auto st = p.at_phase(k, t);
          const std::string where =
              std::to_string(k) + " " + std::to_string(panels) + " " + std::to_string(j);
          EXPECT_NEAR(sdd[j], sdd_eq6(tt, t_f(), t_u(), t_a(), A()), 1e-12 * A()) << where;
          EXPECT_NEAR(sddd[j], sddd_eq6(k, tt, t_u(), t_a(), A(), t_b()), 1e-11 * jerk) << where;
          EXPECT_NEAR(s[j], st.s, 1e-14 * s_e()) << where;
          EXPECT_NEAR(sd[j], st.sd, 1e-14 * A() * t_f()) << where;
          EXPECT_EQ(s2[j], s[j]) << where;
          EXPECT_EQ(sd2[j], sd[j]) << where;
          EXPECT_EQ(sdd2[j], sdd[j]) << where;
        }
      }
  }
}

TEST(Profile, SamplePhaseLobattoNeedsWholePanels) {
  const Profile p(10.498, 8.394, 0.568, kSe);
  std::vector<double> s(11), sd(11), sdd(11);
  for (int intervals : {0, 2, 6, 10}) {
    try {
      p.sample_phase_lobatto(0, 0.0, 0.1, intervals, s.data(), sd.data(), sdd.data());
      ADD_FAILURE() << intervals << ": no throw";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("intervals = " + std::to_string(intervals) +
                                           ": expected a positive multiple of 4"),
                std::string::npos)
          << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ProfileOracle,
                         ::testing::Values(Case{10.498, 8.394, 0.568, kSe}, Case{2.0, 1.2, 0.2, kSe},
                                           Case{5.0, 0.0, 0.0, 1.0}, Case{3.0, 1.0, 0.7, 0.3}));

TEST(Profile, InvalidXThrows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Profile(10.0, 8.0, 1.0, 1.0), std::invalid_argument);   // t_b = 0
  EXPECT_THROW(Profile(10.0, 8.0, 1.5, 1.0), std::invalid_argument);   // t_b < 0
  EXPECT_THROW(Profile(10.0, 8.0, -0.1, 1.0), std::invalid_argument);  // t_a < 0
  EXPECT_THROW(Profile(10.0, -1.0, 0.5, 1.0), std::invalid_argument);  // t_u < 0
  EXPECT_THROW(Profile(-1.0, 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Profile(nan, 8.0, 0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(Profile(10.0, 8.0, 0.5, 0.0), std::invalid_argument);  // s_e <= 0
  EXPECT_NE(Profile::check(10.0, 8.0, 1.0, 1.0).find("t_b"), std::string::npos);
  EXPECT_EQ(Profile::check(10.498, 8.394, 0.568, kSe), "");
  try {
    Profile(10.0, 8.0, 1.0, 1.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("t_b"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {
TEST(Profile, BadInputsNameTheArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Profile p(10.498, 8.394, 0.568, 0.9485);
  struct Case {
    const char* field;
    std::function<void()> f;
  };
  const Case cases[] = {
      {"Profile.x", [] { Profile(10.0, 8.0, 1.0, 1.0); }},
      {"Profile.x", [nan] { Profile(nan, 8.0, 0.5, 1.0); }},
      {"Profile.t_f", [] { Profile(-1.0, 0.0, 0.0, 1.0); }},
      {"Profile.t_u", [] { Profile(10.0, -1.0, 0.5, 1.0); }},
      {"Profile.t_a", [] { Profile(10.0, 8.0, -0.1, 1.0); }},
      {"Profile.s_e", [] { Profile(10.0, 8.0, 0.5, 0.0); }},
      {"Profile.at_phase.phase", [&p] { p.at_phase(7, 1.0); }},
      {"Profile.at_phase.t", [&p, nan] { p.at_phase(3, nan); }},
      {"Profile.at.t", [&p, nan] { p.at(nan); }},
      {"Profile.time_at.s", [&p, nan] { p.time_at(nan); }},
  };
  for (const Case& c : cases) {
    try {
      c.f();
      ADD_FAILURE() << "no exception for " << c.field;
    } catch (const tetraj::InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find(e.detail()), std::string::npos) << e.what();
    }
  }
  try {
    Profile(10.0, -1.0, 0.5, 1.0);
  } catch (const tetraj::InputError& e) {
    EXPECT_STREQ(e.what(), "Profile.t_u: t_u = -1 s: expected >= 0");
    EXPECT_EQ(e.detail(), "t_u = -1 s: expected >= 0");
  }
}

// A phase outside 0..6 would read past the per-phase tables, a NaN time would give a NaN state (or,
// in time_at, t = 0) without saying so: both are refused.
TEST(Profile, PhaseOutOfRangeAndNanTimesThrow) {
  const Profile p(10.498, 8.394, 0.568, 0.9485);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.at_phase(7, 1.0), std::invalid_argument);
  EXPECT_THROW(p.at_phase(-1, 1.0), std::invalid_argument);
  EXPECT_THROW(p.at_phase(3, nan), std::invalid_argument);
  EXPECT_THROW(p.at(nan), std::invalid_argument);
  EXPECT_THROW(p.time_at(nan), std::invalid_argument);
  EXPECT_NO_THROW(p.at_phase(6, p.t_f()));
  EXPECT_DOUBLE_EQ(p.at(1e9).s, p.s_e());  // beyond t_f: clamped, as documented
}
}  // namespace
