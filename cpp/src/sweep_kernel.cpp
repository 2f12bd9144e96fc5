/// @file sweep_kernel.cpp
/// The structured evaluation's inner loop (see sweep_kernel.hpp). On x86-64 with GCC or Clang it is
/// compiled three times (baseline x86-64, AVX2 + FMA, AVX-512) and the loader picks the best one the
/// CPU supports (function multi-versioning through an ifunc). The default build stays portable: no
/// -march flag anywhere, and only this file, which includes no Eigen or KDL header, has clones.
/// Results are bit-identical for any thread count on one machine; two machines that run different
/// clones may differ in the last bits (FMA rounding).
#include "sweep_kernel.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // 32-byte vectors inside this file only, never across an ABI

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(TETRAJ_NO_MULTIVERSIONING) && \
    !defined(__SANITIZE_ADDRESS__)
#define TETRAJ_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define TETRAJ_HAVE_CLONES 1
#else
#define TETRAJ_CLONES
#define TETRAJ_HAVE_CLONES 0
#endif

namespace tetraj::detail {
namespace {

constexpr int kMaxNp = 32;

// Four doubles: GCC/Clang vector extensions, lowered to whatever the clone's instruction set has
// (two SSE2 registers, one AVX register, ...).
typedef double v4 __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));

inline v4 load(const double* p) {
  v4 x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
inline void store(double* p, v4 x) { std::memcpy(p, &x, sizeof x); }
inline v4 vabs(v4 x) {
  const v4i mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  v4i bits;
  std::memcpy(&bits, &x, sizeof x);
  bits &= mask;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}
inline v4 vmax(v4 a, v4 b) { return a > b ? a : b; }
inline v4 vmin(v4 a, v4 b) { return a < b ? a : b; }

// G: vectors of 4 per quantity (np = 4 G); G == 0: g_rt vectors.
template <int G>
__attribute__((always_inline)) inline double sweep_impl(int g_rt, const KernelSegment& seg, const double* mu_in,
                                                        const KernelPiece& pc, double* out, double* bmax,
                                                        double* bmin) {
  constexpr int kG = G > 0 ? G : kMaxNp / 4;
  const int g = G > 0 ? G : g_rt;
  const int np = 4 * g, W = 5 * np, C = 3 * np;
  const int m = seg.intervals;
  const double xmax = static_cast<double>(m);
  v4 mu[kG], acc[kG], v[5 * kG], mx[3 * kG], mn[3 * kG];
  for (int k = 0; k < kG; ++k) {
    mu[k] = k < g ? load(mu_in + 4 * k) : v4{0, 0, 0, 0};
    acc[k] = v4{0, 0, 0, 0};
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double h3 = pc.h / 3.0;
  const int last = pc.count - 1;
  for (int b0 = 0, blk = 0; b0 < pc.count; b0 += kBlock, ++blk) {
    for (int k = 0; k < 3 * g; ++k) {
      mx[k] = v4{0, 0, 0, 0};
      mn[k] = v4{inf, inf, inf, inf};
    }
    const int b1 = std::min(pc.count, b0 + kBlock);
    for (int j = b0; j < b1; ++j) {
      const double sd = pc.sd[j], sdd = pc.sdd[j], sd2 = sd * sd;
      // Cubic Lagrange on the 4 nodes that centre x, never crossing the segment's ends.
      const double x = std::clamp((pc.s[j] - seg.s0) * seg.inv_h, 0.0, xmax);
      const int j0 = std::clamp(static_cast<int>(x) - 1, 0, m - 3);
      const double t = x - j0;
      const double w0 = -(t - 1) * (t - 2) * (t - 3) / 6.0;
      const double w1 = t * (t - 2) * (t - 3) / 2.0;
      const double w2 = -t * (t - 1) * (t - 3) / 2.0;
      const double w3 = t * (t - 1) * (t - 2) / 6.0;
      const double* r0 = seg.rows + static_cast<std::size_t>(j0) * W;
      for (int k = 0; k < 5 * g; ++k)
        v[k] = w0 * load(r0 + 4 * k) + w1 * load(r0 + W + 4 * k) + w2 * load(r0 + 2 * W + 4 * k) +
               w3 * load(r0 + 3 * W + 4 * k);
      const double wgt = (j == 0 || j == last) ? h3 : ((j & 1) ? 4.0 * h3 : 2.0 * h3);
      double* row = out + static_cast<std::size_t>(j) * C;
      for (int k = 0; k < g; ++k) {
        const v4 g1 = v[k], g2 = v[g + k], a = v[2 * g + k], b = v[3 * g + k], c = v[4 * g + k];
        const v4 qd = g1 * sd;
        const v4 qdd = g2 * sd2 + g1 * sdd;
        const v4 tau = a * sdd + b * sd2 + c + mu[k] * qd;
        acc[k] += wgt * (tau * tau);
        const v4 o[3] = {vabs(tau), vabs(qd), vabs(qdd)};
        for (int r = 0; r < 3; ++r) {
          store(row + r * np + 4 * k, o[r]);
          mx[r * g + k] = vmax(mx[r * g + k], o[r]);
          mn[r * g + k] = vmin(mn[r * g + k], o[r]);
        }
      }
    }
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < g; ++k) {
        store(bmax + static_cast<std::size_t>(blk) * C + r * np + 4 * k, mx[r * g + k]);
        store(bmin + static_cast<std::size_t>(blk) * C + r * np + 4 * k, mn[r * g + k]);
      }
  }
  v4 total = acc[0];
  for (int k = 1; k < g; ++k) total += acc[k];
  return (total[0] + total[1]) + (total[2] + total[3]);
}

}  // namespace

TETRAJ_CLONES
double sweep_piece(int np, const KernelSegment& segment, const double* mu, const KernelPiece& piece, double* abs_out,
                   double* block_max, double* block_min) {
  switch (np) {
    case 8:
      return sweep_impl<2>(2, segment, mu, piece, abs_out, block_max, block_min);
    case 4:
      return sweep_impl<1>(1, segment, mu, piece, abs_out, block_max, block_min);
    default:
      return sweep_impl<0>(std::min(np, kMaxNp) / 4, segment, mu, piece, abs_out, block_max, block_min);
  }
}

const char* sweep_kernel_isa() {
#if TETRAJ_HAVE_CLONES
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return "avx512 (x86-64-v4)";
  if (__builtin_cpu_supports("x86-64-v3")) return "avx2+fma (x86-64-v3)";
  return "baseline (x86-64)";
#else
  return "baseline (no multi-versioning)";
#endif
}

}  // namespace tetraj::detail
