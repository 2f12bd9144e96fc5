/// @file profile.hpp
/// The jerk-continuous 7-phase path-acceleration profile of the paper, eq. (6)-(7) and the path length s_e
/// that follows (7).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace tetraj {

/// Path state at one time.
struct ProfileState {
  double s = 0.0;     ///< path position [m]
  double sd = 0.0;    ///< path speed [m/s]
  double sdd = 0.0;   ///< path acceleration [m/s^2]
  double sddd = 0.0;  ///< path jerk [m/s^3]
  int phase = 0;      ///< 0..6
};

/// s(t) on [0, t_f] fixed by x = [t_f, t_u, t_a] and the path length s_e:
/// t_b = (t_f - t_u - 2 t_a)/4 (eq. 7), sdd_max = s_e / ((t_a + t_b)(t_a + 2 t_b + t_u)) (from s_e, after eq.
/// 7). Phases: raise 0 -> sdd_max (t_b), hold (t_a), lower to 0 (t_b), cruise (t_u), lower to -sdd_max (t_b),
/// hold (t_a), raise to 0 (t_b); each transition is a raised cosine.
class Profile {
 public:
  /// @throws InputError with the reason when x is invalid (see check()).
  Profile(double t_f, double t_u, double t_a, double s_e);
  /// Empty when valid, else the reason (non-finite, t_f <= 0, t_u < 0, t_a < 0, t_b <= 0, s_e <= 0).
  static std::string check(double t_f, double t_u, double t_a, double s_e);

  double t_f() const { return t_f_; }
  double t_u() const { return t_u_; }
  double t_a() const { return t_a_; }
  double t_b() const { return t_b_; }
  double s_e() const { return s_e_; }
  double sdd_max() const { return a_; }
  /// Cruise speed sdd_max (t_a + t_b) [m/s].
  double sd_max() const { return a_ * (t_a_ + t_b_); }
  /// Path length covered at the uniform speed: sd_max t_u [m].
  double uniform_length() const { return sd_max() * t_u_; }
  /// Share of the path covered at the uniform speed: uniform_length() / s_e (in [0, 1)).
  double uniform_share() const { return uniform_length() / s_e_; }
  /// Switching times t_0 = 0, t_1 ... t_7 = t_f.
  const std::array<double, 8>& switching_times() const { return T_; }
  /// State at t (clamped to [0, t_f]). @throws InputError for t = NaN.
  ProfileState at(double t) const;
  /// State at t, evaluated with the formulas of `phase` (one-sided limits at switching times).
  /// @throws InputError for a phase outside 0..6 or t = NaN.
  ProfileState at_phase(int phase, double t) const;
  /// Phase containing t: the last k with T[k] <= t (t_f -> 6).
  int phase_index(double t) const;
  /// Inverse of s(t): the time at which the path reaches s (clamped to [0, s_e]): Newton steps on the
  /// monotone s(t), safeguarded by bisection, to ~1e-15 relative. @throws InputError for s = NaN.
  double time_at(double s) const;
  /// s, sd, sdd at t_j = t0 + j (t1 - t0) / intervals, j = 0 ... intervals (the last one exactly t1),
  /// with the formulas of `phase`: the sampling of one smooth piece (3 arrays of intervals + 1).
  /// The raised cosine is advanced by rotations on four interleaved chains, re-anchored by sincos every
  /// 32 samples (at most 10 rotations from an exact angle: error ~1e-15 relative), instead of a sin and
  /// cos per sample; the loops are compiled per instruction set (cpp/src/profile_kernel.cpp), so two
  /// machines may differ in the last bits. The end sample is the phase's own end state when t1 ends it.
  /// The arrays must not overlap.
  void sample_phase(int phase, double t0, double t1, int intervals, double* s, double* sd, double* sdd) const;
  /// The same with the path jerk sddd as a 4th array (nullptr: not written).
  void sample_phase(int phase, double t0, double t1, int intervals, double* s, double* sd, double* sdd,
                    double* sddd) const;
  /// The same at the nodes of composite 5-point Gauss-Lobatto (the closed-form cruise's ramps): intervals / 4
  /// panels of width H = 4 (t1 - t0) / intervals (intervals a multiple of 4), sample j at
  /// t_j = t0 + (j / 4 + x_{j % 4}) H with x = 0, (1 - sqrt(3/7)) / 2, 1/2, (1 + sqrt(3/7)) / 2, the last
  /// one exactly t1. `sddd` may be nullptr. @throws InputError unless intervals is a positive
  /// multiple of 4.
  void sample_phase_lobatto(int phase, double t0, double t1, int intervals, double* s, double* sd,
                            double* sdd, double* sddd = nullptr) const;
  /// States at many times: rows [s, sd, sdd, sddd], one per entry of t.
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> evaluate(const Eigen::VectorXd& t) const;

 private:
  ProfileState phase_end(int k) const;
  void sample_impl(int phase, double t0, double t1, int intervals, bool lobatto, double* s, double* sd,
                   double* sdd, double* sddd) const;
  double t_f_, t_u_, t_a_, t_b_, s_e_, a_;
  std::array<double, 8> T_;
  std::array<double, 8> s0_, v0_;  // s and sd at the start of each phase (s0_[7], v0_[7]: at t_f)
  std::array<double, 7> acc0_, acc1_;
};

}  // namespace tetraj
