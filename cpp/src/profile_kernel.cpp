/// @file profile_kernel.cpp
/// The sample loops of Profile::sample_phase (see profile_kernel.hpp), one version per instruction set
/// (multiversion.hpp): with AVX2 the formulas run 4 samples per instruction instead of SSE2's 2.
#include "profile_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "multiversion.hpp"

namespace tetraj::detail {

TETRAJ_CLONES
void sample_constant_phase(int n, double t0, double h, double T, double a0, double v0, double p0,
                           double* __restrict s, double* __restrict sd, double* __restrict sdd,
                           double* __restrict sddd) {
  for (int j = 0; j < n; ++j) {
    const double tau = (t0 + j * h) - T;
    sdd[j] = a0;
    sd[j] = v0 + a0 * tau;
    s[j] = p0 + v0 * tau + 0.5 * a0 * tau * tau;
  }
  if (sddd)
    for (int j = 0; j < n; ++j) sddd[j] = 0.0;
}

TETRAJ_CLONES
void sample_raised_cosine_phase(int n, double t0, double h, double T, double w, double a0, double d,
                                double v0, double p0, double* __restrict s, double* __restrict sd,
                                double* __restrict sdd, double* __restrict sddd) {
  // cos and sin of w tau into sdd and sd, which the formulas' pass then overwrites.
  constexpr int kExact = 32;
  const double ch = std::cos(w * h), sh = std::sin(w * h);
  const double c2 = ch * ch - sh * sh, s2 = 2.0 * ch * sh;  // rotations by 2 w h, 4 w h
  const double c4 = c2 * c2 - s2 * s2, s4 = 2.0 * c2 * s2;
  for (int j0 = 0; j0 < n; j0 += kExact) {
    const int j1 = std::min(n, j0 + kExact);
    const double tau = (t0 + j0 * h) - T;
    const bool at_start = tau == 0.0;  // a piece that starts with its phase: cos 1, sin 0 without a call
    sdd[j0] = at_start ? 1.0 : std::cos(w * tau);
    sd[j0] = at_start ? 0.0 : std::sin(w * tau);
    for (int j = j0 + 1; j < std::min(j1, j0 + 4); ++j) {
      sdd[j] = sdd[j - 1] * ch - sd[j - 1] * sh;
      sd[j] = sd[j - 1] * ch + sdd[j - 1] * sh;
    }
    for (int j = j0 + 4; j < j1; ++j) {
      sdd[j] = sdd[j - 4] * c4 - sd[j - 4] * s4;
      sd[j] = sd[j - 4] * c4 + sdd[j - 4] * s4;
    }
  }
  const double m = a0 + 0.5 * d, hd = 0.5 * d, hd_w = hd / w, hd_w2 = hd / (w * w), hd_ww = hd * w;
  if (sddd)
    for (int j = 0; j < n; ++j) sddd[j] = hd_ww * sd[j];
  for (int j = 0; j < n; ++j) {
    const double tau = (t0 + j * h) - T;
    const double cj = sdd[j], snj = sd[j];
    sdd[j] = m - hd * cj;
    sd[j] = v0 + m * tau - hd_w * snj;
    s[j] = p0 + v0 * tau + 0.5 * m * tau * tau + hd_w2 * (cj - 1.0);
  }
}

}  // namespace tetraj::detail
