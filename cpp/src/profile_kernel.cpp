/// @file profile_kernel.cpp
/// The sample loops of Profile::sample_phase (see profile_kernel.hpp), one version per instruction set
/// (multiversion.hpp): with AVX2 the formulas run 4 samples per instruction instead of SSE2's 2.
#include "profile_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "multiversion.hpp"
#include "quadrature.hpp"

namespace tetraj::detail {
namespace {

// 1 / k!, k = 0 ... 15.
constexpr double kInvFactorial[16] = {1.0,
                                      1.0,
                                      1.0 / 2.0,
                                      1.0 / 6.0,
                                      1.0 / 24.0,
                                      1.0 / 120.0,
                                      1.0 / 720.0,
                                      1.0 / 5040.0,
                                      1.0 / 40320.0,
                                      1.0 / 362880.0,
                                      1.0 / 3628800.0,
                                      1.0 / 39916800.0,
                                      1.0 / 479001600.0,
                                      1.0 / 6227020800.0,
                                      1.0 / 87178291200.0,
                                      1.0 / 1307674368000.0};

// tau_j = t_j - T of the samples into `tau`: at equal steps h from t0, or at the nodes of
// Gauss-Lobatto's panels of width H (the formula of detail::sample_time(); n a multiple of 4).
struct EqualSteps {
  double t0, h;
  void taus(int n, double T, double* __restrict tau) const {
    for (int j = 0; j < n; ++j) tau[j] = (t0 + j * h) - T;
  }
};
struct LobattoPanels {
  double t0, H;
  void taus(int n, double T, double* __restrict tau) const {
    for (int p = 0; p < n / 4; ++p)
      for (int k = 0; k < 4; ++k) tau[4 * p + k] = lobatto_node_time(t0, H, p, k) - T;
  }
};

// The states from tau (in s, overwritten).
__attribute__((always_inline)) inline void constant_phase(int n, double a0, double v0, double p0,
                                                          double* __restrict s, double* __restrict sd,
                                                          double* __restrict sdd, double* __restrict sddd) {
  for (int j = 0; j < n; ++j) {
    const double tau = s[j];
    sdd[j] = a0;
    sd[j] = v0 + a0 * tau;
    s[j] = p0 + v0 * tau + 0.5 * a0 * tau * tau;
  }
  if (sddd)
    for (int j = 0; j < n; ++j) sddd[j] = 0.0;
}

// The raised cosine's states from tau (in s) and cos and sin of w tau (in sdd and sd), overwritten.
__attribute__((always_inline)) inline void raised_cosine_states(int n, double w, double a0, double d,
                                                                double v0, double p0, double* __restrict s,
                                                                double* __restrict sd, double* __restrict sdd,
                                                                double* __restrict sddd) {
  const double m = a0 + 0.5 * d, hd = 0.5 * d, hd_w = hd / w, hd_w2 = hd / (w * w), hd_ww = hd * w;
  if (sddd)
    for (int j = 0; j < n; ++j) sddd[j] = hd_ww * sd[j];
  for (int j = 0; j < n; ++j) {
    const double tau = s[j];
    const double cj = sdd[j], snj = sd[j];
    sdd[j] = m - hd * cj;
    sd[j] = v0 + m * tau - hd_w * snj;
    s[j] = p0 + v0 * tau + 0.5 * m * tau * tau + hd_w2 * (cj - 1.0);
  }
}

// Rotate (c[from], s[from]) by the angle (rc, rs) into (c[to], s[to]).
__attribute__((always_inline)) inline void rotate(double* c, double* s, int from, int to, double rc,
                                                  double rs) {
  c[to] = c[from] * rc - s[from] * rs;
  s[to] = s[from] * rc + c[from] * rs;
}

// cos and sin of w tau at sample j0, exact (a piece that starts with its phase: 1 and 0 without a call).
__attribute__((always_inline)) inline void exact_angle(const double* tau, int j0, double w, double* c,
                                                       double* s) {
  const bool at_start = tau[j0] == 0.0;
  c[j0] = at_start ? 1.0 : std::cos(w * tau[j0]);
  s[j0] = at_start ? 0.0 : std::sin(w * tau[j0]);
}

constexpr int kExact = 32;  // samples between exact angles (a multiple of 4)

// cos x and sin x for |x| <= pi/4 (the panels' rotation angles: a piece of a raised-cosine phase has at
// least 2 panels, so w H <= pi/2) by their Taylor series to x^16 and x^17, whose remainders are below
// 3e-18 there: at most 1.1 ulp from libm's (10^6 random x), at a quarter of a sincos call's ~110
// instructions. Larger |x| goes to libm.
__attribute__((always_inline)) inline void small_angle(double x, double& c, double& s) {
  if (!(std::abs(x) <= 0.7853981633974483)) {
    c = std::cos(x);
    s = std::sin(x);
    return;
  }
  const double x2 = x * x;
  double pc = 1.0 / 20922789888000.0, ps = 1.0 / 355687428096000.0;  // 1/16!, 1/17!
  for (int k = 7; k >= 0; --k) {  // pc = sum (-1)^(j-k) x^(2(j-k)) / (2j)!, ps likewise with (2j+1)!
    pc = kInvFactorial[2 * k] - x2 * pc;
    ps = kInvFactorial[2 * k + 1] - x2 * ps;
  }
  c = pc;
  s = x * ps;
}

}  // namespace

TETRAJ_CLONES
void sample_constant_phase(int n, double t0, double h, double T, double a0, double v0, double p0, double* s,
                           double* sd, double* sdd, double* sddd) {
  EqualSteps{t0, h}.taus(n, T, s);
  constant_phase(n, a0, v0, p0, s, sd, sdd, sddd);
}

TETRAJ_CLONES
void sample_constant_panels(int n, double t0, double H, double T, double a0, double v0, double p0, double* s,
                            double* sd, double* sdd, double* sddd) {
  LobattoPanels{t0, H}.taus(n, T, s);
  constant_phase(n, a0, v0, p0, s, sd, sdd, sddd);
}

TETRAJ_CLONES
void sample_raised_cosine_phase(int n, double t0, double h, double T, double w, double a0, double d,
                                double v0, double p0, double* __restrict s, double* __restrict sd,
                                double* __restrict sdd, double* __restrict sddd) {
  // cos and sin of w tau into sdd and sd, which the formulas' pass then overwrites.
  EqualSteps{t0, h}.taus(n, T, s);
  const double ch = std::cos(w * h), sh = std::sin(w * h);
  const double c2 = ch * ch - sh * sh, s2 = 2.0 * ch * sh;  // rotations by 2 w h, 4 w h
  const double c4 = c2 * c2 - s2 * s2, s4 = 2.0 * c2 * s2;
  for (int j0 = 0; j0 < n; j0 += kExact) {
    const int j1 = std::min(n, j0 + kExact);
    exact_angle(s, j0, w, sdd, sd);
    for (int j = j0 + 1; j < std::min(j1, j0 + 4); ++j) rotate(sdd, sd, j - 1, j, ch, sh);
    for (int j = j0 + 4; j < j1; ++j) rotate(sdd, sd, j - 4, j, c4, s4);
  }
  raised_cosine_states(n, w, a0, d, v0, p0, s, sd, sdd, sddd);
}

TETRAJ_CLONES
void sample_raised_cosine_panels(int n, double t0, double H, double T, double w, double a0, double d,
                                 double v0, double p0, double* __restrict s, double* __restrict sd,
                                 double* __restrict sdd, double* __restrict sddd) {
  // The rotations from a panel's first node to its other three (by w H times kLobattoNode[1], 1/2 and
  // kLobattoNode[3] = 1 - kLobattoNode[1]) and to the next panel's (w H): from two small angles.
  LobattoPanels{t0, H}.taus(n, T, s);
  double ca, sa, ch, sh;
  small_angle(w * kLobattoNode[1] * H, ca, sa);
  small_angle(0.5 * w * H, ch, sh);
  const double c1 = ch * ch - sh * sh, s1 = 2.0 * ch * sh;      // w H
  const double cb = c1 * ca + s1 * sa, sb = s1 * ca - c1 * sa;  // w H (1 - kLobattoNode[1])
  const double rc[4] = {1.0, ca, ch, cb}, rs[4] = {0.0, sa, sh, sb};
  for (int j0 = 0; j0 < n; j0 += kExact) {
    const int j1 = std::min(n, j0 + kExact);
    exact_angle(s, j0, w, sdd, sd);
    for (int j = j0 + 1; j < std::min(j1, j0 + 4); ++j) rotate(sdd, sd, j0, j, rc[j - j0], rs[j - j0]);
    for (int j = j0 + 4; j < j1; ++j) rotate(sdd, sd, j - 4, j, c1, s1);
  }
  raised_cosine_states(n, w, a0, d, v0, p0, s, sd, sdd, sddd);
}

}  // namespace tetraj::detail
