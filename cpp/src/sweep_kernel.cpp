/// @file sweep_kernel.cpp
/// The structured evaluation's inner loop (see sweep_kernel.hpp). On x86-64 with GCC or Clang it is
/// compiled three times (baseline x86-64 with SSE2 vectors of 2 doubles, x86-64-v3 = AVX2 + FMA with
/// vectors of 4, x86-64-v4 = AVX-512 with vectors of 8), each with the vector width its instruction set
/// has natively (a wider GCC vector type on a narrower ISA is lowered piece by piece and runs ~12x
/// slower), and the best one the CPU supports is picked once at run time. The default build stays
/// portable: no -march flag anywhere, and only the files of multiversion.hpp, which include no Eigen or
/// KDL header, are compiled for other instruction sets. Results are bit-identical for any thread count
/// on one machine; two machines that run different versions may differ in the last bits (FMA rounding).
#include "sweep_kernel.hpp"

#include "cubic_stencil.hpp"
#include "multiversion.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // 32-byte vectors inside this file only, never across an ABI

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "structured_formula.hpp"  // after the pragma: its templates take those vectors

namespace tetraj::detail {
namespace {

constexpr int kMaxNp = 32;

// Vectors of 4 or 8 doubles: GCC/Clang vector extensions, lowered to whatever the clone's
// instruction set has (an 8-vector is one AVX-512 register, two AVX registers or four SSE2 ones).
typedef double v2 __attribute__((vector_size(16)));
typedef double v4 __attribute__((vector_size(32)));
typedef double v8 __attribute__((vector_size(64)));

template <class V>
__attribute__((always_inline)) inline V load(const double* p) {
  V x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
template <class V>
__attribute__((always_inline)) inline void store(double* p, V x) {
  std::memcpy(p, &x, sizeof x);
}
template <class V>
__attribute__((always_inline)) inline V vabs(V x) {
  // Clear the sign bits (one AND; a compare and a negation otherwise).
  typedef long long I __attribute__((vector_size(sizeof(V))));
  I bits;
  std::memcpy(&bits, &x, sizeof x);
  bits &= 0x7fffffffffffffffLL;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}
template <class V>
__attribute__((always_inline)) inline V vmax(V a, V b) {
  return a > b ? a : b;  // maxpd semantics: a NaN in `a` is ignored, as `if (a > max)` would
}
template <class V>
__attribute__((always_inline)) inline V vmin(V a, V b) {
  return a < b ? a : b;
}
template <class V>
__attribute__((always_inline)) inline V splat(double x) {
  V v;
  for (unsigned k = 0; k < sizeof(V) / sizeof(double); ++k) v[k] = x;
  return v;
}

// The per-sample inputs of one block, computed for the whole block first (vectorised across samples)
// so that the loads of the sample loop do not wait for them: the first of the 4 interpolation nodes
// that centre s and their cubic Lagrange weights (the formula of JointPath::interpolate, never
// crossing the segment's ends), the quadrature weight and the powers of the path state.
struct BlockInputs {
  int node[kBlock];
  double w[4][kBlock], wq[kBlock], sd1[kBlock], sd2[kBlock], sdd1[kBlock];
  double sd3[kBlock], sdsdd3[kBlock], sddd1[kBlock];  // jerk only
};

// Sample u of the block's inputs, one at a time (the tail of block_inputs()).
template <bool Jerk>
__attribute__((always_inline)) inline void sample_inputs(const KernelSegment& seg, const KernelPiece& pc,
                                                         int b0, int u, int m, double xmax,
                                                         const QuadratureWeights& wq, int last,
                                                         BlockInputs& in) {
  const int j = b0 + u;
  const double x = std::clamp((pc.s[j] - seg.s0) * seg.inv_h, 0.0, xmax);
  double wu[4];
  in.node[u] = cubic_stencil(x, m, wu);
  for (int k = 0; k < 4; ++k) in.w[k][u] = wu[k];
  in.wq[u] = quadrature_weight(j, last, wq);
  in.sd1[u] = pc.sd[j];
  in.sd2[u] = pc.sd[j] * pc.sd[j];
  in.sdd1[u] = pc.sdd[j];
  if constexpr (Jerk) {
    in.sd3[u] = in.sd2[u] * pc.sd[j];
    in.sdsdd3[u] = 3.0 * pc.sd[j] * pc.sdd[j];
    in.sddd1[u] = pc.sddd[j];
  }
}

// Samples u ... u + 3 at once: the operations of sample_inputs() and cubic_stencil() on vectors of 4
// (the weights by cubic_weights() itself), the same bits: the formulas are products and differences
// only, so no multiply-add is contracted in either.
template <bool Jerk>
__attribute__((always_inline)) inline void four_inputs(const KernelSegment& seg, const KernelPiece& pc,
                                                       int b0, int u, int m, double xmax,
                                                       const QuadratureWeights& wq, int last,
                                                       BlockInputs& in) {
  typedef int i4 __attribute__((vector_size(16)));
  typedef long long l4 __attribute__((vector_size(32)));
  const int j = b0 + u;
  const v4 zero = splat<v4>(0.0), top = splat<v4>(xmax), md = splat<v4>(static_cast<double>(m));
  v4 x = (load<v4>(pc.s + j) - seg.s0) * seg.inv_h;
  x = x < zero ? zero : (top < x ? top : x);          // std::clamp (a NaN stays NaN)
  const v4 xi = x > zero ? (x < md ? x : md) : zero;  // as cubic_stencil(): NaN -> 0
  i4 j0 = __builtin_convertvector(xi, i4) - 1;
  const i4 lo = {0, 0, 0, 0}, hi = {m - 3, m - 3, m - 3, m - 3};
  j0 = j0 < lo ? lo : j0;
  j0 = j0 > hi ? hi : j0;
  const v4 t = x - __builtin_convertvector(j0, v4);
  std::memcpy(in.node + u, &j0, sizeof j0);
  v4 w[4];
  cubic_weights(t, w);
  for (int k = 0; k < 4; ++k) store(in.w[k] + u, w[k]);
  const l4 jj = {j, j + 1, j + 2, j + 3};
  // quadrature_weight(): the weight of sample jj by its position, from the four weights in one vector
  static_assert(sizeof(QuadratureWeights) == sizeof(v4), "end, odd, two, four");
  v4 all;
  std::memcpy(&all, &wq, sizeof all);
  const l4 pick = (jj == 0) | (jj == last)
                      ? l4{0, 0, 0, 0}
                      : ((jj & 1) != 0 ? l4{1, 1, 1, 1} : ((jj & 2) != 0 ? l4{2, 2, 2, 2} : l4{3, 3, 3, 3}));
  store(in.wq + u, __builtin_shuffle(all, pick));
  const v4 sd = load<v4>(pc.sd + j), sdd = load<v4>(pc.sdd + j);
  store(in.sd1 + u, sd);
  store(in.sd2 + u, sd * sd);
  store(in.sdd1 + u, sdd);
  if constexpr (Jerk) {
    store(in.sd3 + u, (sd * sd) * sd);
    store(in.sdsdd3 + u, 3.0 * sd * sdd);
    store(in.sddd1 + u, load<v4>(pc.sddd + j));
  }
}

// m = seg.intervals, xmax = m, wq = the piece's quadrature weights, last = pc.count - 1: computed once per
// piece by the caller (the stores of the sample loop may alias pc and seg for all the compiler knows). Four
// samples at a time (the scalar version did not vectorise: ~1/3 of the kernel's instructions), the last ones
// of a short block one by one.
template <bool Jerk>
__attribute__((always_inline)) inline void block_inputs(const KernelSegment& seg, const KernelPiece& pc,
                                                        int b0, int nb, int m, double xmax,
                                                        const QuadratureWeights& wq, int last,
                                                        BlockInputs& in) {
  int u = 0;
  for (; u + 4 <= nb; u += 4) four_inputs<Jerk>(seg, pc, b0, u, m, xmax, wq, last, in);
  for (; u < nb; ++u) sample_inputs<Jerk>(seg, pc, b0, u, m, xmax, wq, last, in);
}

// The running sums of one piece and the statistics of the current block, per vector of L joints.
template <class V, int kG, int Q>
struct Accumulators {
  V mu[kG], acc[kG], mx[Q * kG], mn[Q * kG];
};

// Sample u of the block: interpolate g', g'', a, b, c (and g''') for every joint vector, the
// structured formulas, |values| to `row` and the quadrature sum (the block's maxima and minima:
// block_stats()).
template <class V, int kG, bool Cruise, bool Jerk>
__attribute__((always_inline)) inline void sweep_sample(const KernelSegment& seg, const BlockInputs& in,
                                                        int u, int g, double* row,
                                                        Accumulators<V, kG, Jerk ? 4 : 3>& s) {
  constexpr int L = sizeof(V) / sizeof(double);
  constexpr int Q = Jerk ? 4 : 3;
  const int np = L * g, W = 5 * np;
  const double* r0 = seg.rows + static_cast<std::size_t>(in.node[u]) * W;
  const double w0 = in.w[0][u], w1 = in.w[1][u], w2 = in.w[2][u], w3 = in.w[3][u];
  const double sd = in.sd1[u], sdd = in.sdd1[u], sdsq = in.sd2[u], wgt = in.wq[u];
  for (int k = 0; k < g; ++k) {
    V v[5];
    for (int q = 0; q < 5; ++q) {
      if (Cruise && q == 2) {
        v[q] = splat<V>(0.0);  // unused: a sdd = 0
        continue;
      }
      const double* p = r0 + q * np + L * k;
      v[q] = (w0 * load<V>(p) + w1 * load<V>(p + W)) + (w2 * load<V>(p + 2 * W) + w3 * load<V>(p + 3 * W));
    }
    const V qd = joint_speed(v[0], sd);
    const V qdd = joint_acceleration<Cruise>(v[0], v[1], sdsq, sdd);
    const V tau = joint_torque<Cruise>(v[2], v[3], v[4], s.mu[k], qd, sdsq, sdd);
    s.acc[k] += wgt * (tau * tau);
    V o[Q];
    o[0] = vabs(tau);
    o[1] = vabs(qd);
    o[2] = vabs(qdd);
    if constexpr (Jerk) {
      const double* p = seg.jerk_rows + static_cast<std::size_t>(in.node[u]) * np + L * k;
      const V g3 =
          (w0 * load<V>(p) + w1 * load<V>(p + np)) + (w2 * load<V>(p + 2 * np) + w3 * load<V>(p + 3 * np));
      o[Q - 1] = vabs(joint_jerk(v[0], v[1], g3, in.sd3[u], in.sdsdd3[u], in.sddd1[u]));
    }
    for (int r = 0; r < Q; ++r) store(row + r * np + L * k, o[r]);
  }
}

// The column maxima and minima of the block's nb rows (C = Q np values each), read back from `rows`
// while they are in L1: in the sample loop their 2 Q g accumulators do not fit the registers beside
// the interpolation's (the spills cost more than this pass).
template <class V, int kG, int Q>
__attribute__((always_inline)) inline void block_stats(const double* rows, int nb, int g,
                                                       Accumulators<V, kG, Q>& s) {
  constexpr int L = sizeof(V) / sizeof(double);
  const int np = L * g, C = Q * np;
  for (int u = 0; u < nb; ++u) {
    const double* row = rows + static_cast<std::size_t>(u) * C;
    for (int r = 0; r < Q; ++r)
      for (int k = 0; k < g; ++k) {
        const V o = load<V>(row + r * np + L * k);
        s.mx[r * g + k] = vmax(s.mx[r * g + k], o);
        s.mn[r * g + k] = vmin(s.mn[r * g + k], o);
      }
  }
}

// V: a vector of L doubles; G: vectors per quantity (np = L G), G == 0: g_rt of them. Cruise: the
// piece has sdd = 0 at every sample, so a (the coefficient of sdd) is not interpolated (see
// joint_torque). Jerk: also qddd from the g''' table (4 quantities instead of 3).
template <class V, int G, bool Cruise, bool Jerk>
__attribute__((always_inline)) inline double sweep_impl(int g_rt, const KernelSegment& seg,
                                                        const double* mu_in, const KernelPiece& pc,
                                                        double* out, double* bmax, double* bmin) {
  constexpr int L = sizeof(V) / sizeof(double);
  constexpr int kG = G > 0 ? G : kMaxNp / L;
  const int g = G > 0 ? G : g_rt;
  constexpr int Q = Jerk ? 4 : 3;
  const int np = L * g, C = Q * np;
  Accumulators<V, kG, Q> s;
  for (int k = 0; k < kG; ++k) {
    s.mu[k] = k < g ? load<V>(mu_in + L * k) : splat<V>(0.0);
    s.acc[k] = splat<V>(0.0);
  }
  const V zero = splat<V>(0.0), inf = splat<V>(std::numeric_limits<double>::infinity());
  const int m = seg.intervals;
  const double xmax = static_cast<double>(m);
  const QuadratureWeights& wq = pc.weights;
  const int last = pc.count - 1;
  for (int b0 = 0, blk = 0; b0 < pc.count; b0 += kBlock, ++blk) {
    for (int k = 0; k < Q * g; ++k) {
      s.mx[k] = zero;
      s.mn[k] = inf;
    }
    const int nb = std::min(pc.count, b0 + kBlock) - b0;
    BlockInputs in;
    block_inputs<Jerk>(seg, pc, b0, nb, m, xmax, wq, last, in);
    for (int u = 0; u < nb; ++u)
      sweep_sample<V, kG, Cruise, Jerk>(seg, in, u, g, out + static_cast<std::size_t>(b0 + u) * C, s);
    block_stats<V, kG, Q>(out + static_cast<std::size_t>(b0) * C, nb, g, s);
    for (int r = 0; r < Q; ++r)
      for (int k = 0; k < g; ++k) {
        store(bmax + static_cast<std::size_t>(blk) * C + r * np + L * k, s.mx[r * g + k]);
        store(bmin + static_cast<std::size_t>(blk) * C + r * np + L * k, s.mn[r * g + k]);
      }
  }
  V total = s.acc[0];
  for (int k = 1; k < g; ++k) total += s.acc[k];
  double sum = 0.0;
  for (int l = 0; l < L; ++l) sum += total[l];
  return sum;
}

// np = L G values per quantity in vectors V of L doubles.
template <class V, bool Cruise, bool Jerk>
__attribute__((always_inline)) inline double sweep_width(int np, const KernelSegment& segment,
                                                         const double* mu, const KernelPiece& piece,
                                                         double* abs_out, double* block_max,
                                                         double* block_min) {
  constexpr int L = sizeof(V) / sizeof(double);
  switch (np / L) {
    case 1:
      return sweep_impl<V, 1, Cruise, Jerk>(1, segment, mu, piece, abs_out, block_max, block_min);
    case 2:
      return sweep_impl<V, 2, Cruise, Jerk>(2, segment, mu, piece, abs_out, block_max, block_min);
    case 4:
      return sweep_impl<V, 4, Cruise, Jerk>(4, segment, mu, piece, abs_out, block_max, block_min);
    default:
      return sweep_impl<V, 0, Cruise, Jerk>(std::min(np, kMaxNp) / L, segment, mu, piece, abs_out, block_max,
                                            block_min);
  }
}

template <class V, bool Jerk>
__attribute__((always_inline)) inline double sweep_cruise(bool cruise, int np, const KernelSegment& segment,
                                                          const double* mu, const KernelPiece& piece,
                                                          double* abs_out, double* block_max,
                                                          double* block_min) {
  return cruise ? sweep_width<V, true, Jerk>(np, segment, mu, piece, abs_out, block_max, block_min)
                : sweep_width<V, false, Jerk>(np, segment, mu, piece, abs_out, block_max, block_min);
}

// Vw: the widest native vector (np a multiple of its width), Vn: one for np = 4.
template <class Vw, class Vn>
__attribute__((always_inline)) inline double sweep_isa(int np, const KernelSegment& segment, const double* mu,
                                                       const KernelPiece& piece, double* abs_out,
                                                       double* block_max, double* block_min) {
  bool cruise = true;  // sdd == 0 exactly at every sample (the uniform-speed phase)
  for (int j = 0; j < piece.count && cruise; ++j) cruise = piece.sdd[j] == 0.0;
  const bool wide = np % (sizeof(Vw) / sizeof(double)) == 0;
  if (segment.jerk_rows)
    return wide ? sweep_cruise<Vw, true>(cruise, np, segment, mu, piece, abs_out, block_max, block_min)
                : sweep_cruise<Vn, true>(cruise, np, segment, mu, piece, abs_out, block_max, block_min);
  return wide ? sweep_cruise<Vw, false>(cruise, np, segment, mu, piece, abs_out, block_max, block_min)
              : sweep_cruise<Vn, false>(cruise, np, segment, mu, piece, abs_out, block_max, block_min);
}

using SweepFn = double (*)(int, const KernelSegment&, const double*, const KernelPiece&, double*, double*,
                           double*);

double sweep_base(int np, const KernelSegment& segment, const double* mu, const KernelPiece& piece,
                  double* abs_out, double* block_max, double* block_min) {
  return sweep_isa<v2, v2>(np, segment, mu, piece, abs_out, block_max, block_min);
}
#if TETRAJ_HAVE_CLONES
TETRAJ_TARGET_V3 double sweep_v3(int np, const KernelSegment& segment, const double* mu,
                                 const KernelPiece& piece, double* abs_out, double* block_max,
                                 double* block_min) {
  return sweep_isa<v4, v4>(np, segment, mu, piece, abs_out, block_max, block_min);
}
TETRAJ_TARGET_V4 double sweep_v4(int np, const KernelSegment& segment, const double* mu,
                                 const KernelPiece& piece, double* abs_out, double* block_max,
                                 double* block_min) {
  return sweep_isa<v8, v4>(np, segment, mu, piece, abs_out, block_max, block_min);
}
#endif

struct Selected {
  SweepFn fn;
  const char* name;
};

Selected select_sweep() {
#if TETRAJ_HAVE_CLONES
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return {sweep_v4, "avx512 (x86-64-v4, 8 doubles per vector)"};
  if (__builtin_cpu_supports("x86-64-v3")) return {sweep_v3, "avx2+fma (x86-64-v3, 4 doubles per vector)"};
  return {sweep_base, "baseline (x86-64 SSE2, 2 doubles per vector)"};
#else
  return {sweep_base, "baseline (no per-ISA versions)"};
#endif
}

const Selected& automatic() {
  static const Selected s = select_sweep();  // thread-safe, once
  return s;
}

std::atomic<int> g_forced{-1};  // set_sweep_version(): tests only

Selected version(int v) {
  switch (v) {
#if TETRAJ_HAVE_CLONES
    case 2:
      return {sweep_v4, "avx512 (x86-64-v4, 8 doubles per vector)"};
    case 1:
      return {sweep_v3, "avx2+fma (x86-64-v3, 4 doubles per vector)"};
#endif
    default:
      return {sweep_base, "baseline (x86-64 SSE2, 2 doubles per vector)"};
  }
}

Selected selected() {
  const int v = g_forced.load(std::memory_order_relaxed);
  return v < 0 ? automatic() : version(v);
}

}  // namespace

double sweep_piece(int np, const KernelSegment& segment, const double* mu, const KernelPiece& piece,
                   double* abs_out, double* block_max, double* block_min) {
  return selected().fn(np, segment, mu, piece, abs_out, block_max, block_min);
}

TETRAJ_CLONES
void column_maxima(int blocks, int C, const double* block_max, double* col_max, double* first_block) {
  for (int c = 0; c < C; ++c) {
    col_max[c] = block_max[c];
    first_block[c] = 0.0;
  }
  for (int b = 1; b < blocks; ++b) {
    const double* row = block_max + static_cast<std::size_t>(b) * C;
    const double bd = static_cast<double>(b);
    for (int c = 0; c < C; ++c) {
      const bool higher = row[c] > col_max[c];
      first_block[c] = higher ? bd : first_block[c];
      col_max[c] = higher ? row[c] : col_max[c];
    }
  }
}

const char* sweep_kernel_isa() { return selected().name; }

bool sweep_version_supported(int v) {
  if (v == 0) return true;
#if TETRAJ_HAVE_CLONES
  __builtin_cpu_init();
  if (v == 1) return __builtin_cpu_supports("x86-64-v3");
  if (v == 2) return __builtin_cpu_supports("x86-64-v4");
#endif
  return false;
}

void set_sweep_version(int v) { g_forced.store(sweep_version_supported(v) ? v : -1); }

}  // namespace tetraj::detail
