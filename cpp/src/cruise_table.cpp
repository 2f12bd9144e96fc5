/// @file cruise_table.cpp
/// The closed-form cruise phase (see cruise_table.hpp): the per-interval cubics of the grid's
/// interpolation, their exact integrals and maxima, and the queries of one evaluation.
#include "cruise_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "tetraj/types.hpp"
#include "thread_pool.hpp"

namespace tetraj::detail {
namespace {

double horner(const double c[4], double u) { return ((c[3] * u + c[2]) * u + c[1]) * u + c[0]; }

// u0, u1 and the roots of p'(u) = c1 + 2 c2 u + 3 c3 u^2 strictly inside (u0, u1): up to 4 points.
int candidates(const double c[4], double u0, double u1, double pts[4]) {
  int count = 0;
  pts[count++] = u0;
  pts[count++] = u1;
  const double A = 3.0 * c[3], B = 2.0 * c[2], C = c[1];
  const double disc = B * B - 4.0 * A * C;
  if (disc >= 0.0) {
    // The stable pair of roots: q / A and C / q (no cancellation; A -> 0 sends q / A far away).
    const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
    const double roots[2] = {q / A, C / q};
    for (double r : roots)
      if (std::isfinite(r) && r > u0 && r < u1) pts[count++] = r;
  }
  return count;
}

// Signed extremes of the cubic over [0, 1].
void cubic_range(const double c[4], double& lo, double& hi) {
  double pts[4];
  const int count = candidates(c, 0.0, 1.0, pts);
  lo = hi = horner(c, pts[0]);
  for (int k = 1; k < count; ++k) {
    const double y = horner(c, pts[k]);
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
}

// Monomial coefficients in u of the cubic Lagrange interpolant through f[0..3] (nodes t = 0 ... 3),
// evaluated at t = d + u: Newton's forward differences, expanded, then shifted by d.
void interval_cubic(const double f[4], int d, double c[4]) {
  const double D1 = f[1] - f[0], D2 = f[2] - 2.0 * f[1] + f[0], D3 = f[3] - 3.0 * f[2] + 3.0 * f[1] - f[0];
  const double a0 = f[0], a1 = D1 - 0.5 * D2 + D3 / 3.0, a2 = 0.5 * (D2 - D3), a3 = D3 / 6.0;
  const double dd = d;
  c[0] = ((a3 * dd + a2) * dd + a1) * dd + a0;
  c[1] = (3.0 * a3 * dd + 2.0 * a2) * dd + a1;
  c[2] = 3.0 * a3 * dd + a2;
  c[3] = a3;
}

}  // namespace

namespace {
// The sparse-table level whose two windows of 2^j blocks cover a run of `count` >= 1 blocks: floor(log2
// count), by one bit scan (the loop it replaced was 1.5 % of an evaluation).
int level_of(int count) {
#if defined(__GNUC__)
  return 31 - __builtin_clz(static_cast<unsigned>(count));
#else
  int j = 0;
  while ((2 << j) <= count) ++j;
  return j;
#endif
}
}  // namespace

BlockMax::BlockMax(int blocks, int width, std::vector<double> level0, std::vector<int> tag0, ThreadPool* pool)
    : blocks_(blocks),
      width_(width),
      groups_((blocks + kGroup - 1) / kGroup),
      tagged_(!tag0.empty()),
      level0_(std::move(level0)),
      tag0_(std::move(tag0)) {
  prefix_.resize(level0_.size());
  suffix_.resize(level0_.size());
  if (tagged_) {
    prefix_tag_.resize(level0_.size());
    suffix_tag_.resize(level0_.size());
  }
  auto group = [&](int g, int) { tabulate_group(g); };
  if (pool)
    pool->run(groups_, group);
  else
    for (int g = 0; g < groups_; ++g) group(g, 0);
  tabulate_groups_sparse();
}

// Each block's maxima from group g's first block (prefix, the first of equal maxima) and to its last
// (suffix, the first of equal maxima too).
void BlockMax::tabulate_group(int g) {
  const std::size_t W = static_cast<std::size_t>(width_);
  const int b0 = g * kGroup, b1 = std::min(blocks_, b0 + kGroup) - 1;
  for (std::size_t c = 0; c < W; ++c) {
    double m = -INFINITY;
    int tag = 0;
    for (int b = b0; b <= b1; ++b) {
      const std::size_t x = static_cast<std::size_t>(b) * W + c;
      if (level0_[x] > m) {
        m = level0_[x];
        if (tagged_) tag = tag0_[x];
      }
      prefix_[x] = m;
      if (tagged_) prefix_tag_[x] = tag;
    }
    m = -INFINITY;
    for (int b = b1; b >= b0; --b) {
      const std::size_t x = static_cast<std::size_t>(b) * W + c;
      if (level0_[x] >= m) {  // >=: the first of equal maxima
        m = level0_[x];
        if (tagged_) tag = tag0_[x];
      }
      suffix_[x] = m;
      if (tagged_) suffix_tag_[x] = tag;
    }
  }
}

// Level 0 over the groups is each group's maximum (its first block's suffix); level j from level j - 1
// (the left one on ties).
void BlockMax::tabulate_groups_sparse() {
  const std::size_t W = static_cast<std::size_t>(width_), G = static_cast<std::size_t>(groups_);
  std::vector<double> v0(G * W);
  std::vector<int> t0(tagged_ ? G * W : 0);
  for (std::size_t g = 0; g < G; ++g)
    for (std::size_t c = 0; c < W; ++c) {
      v0[g * W + c] = suffix_[g * kGroup * W + c];
      if (tagged_) t0[g * W + c] = suffix_tag_[g * kGroup * W + c];
    }
  sparse_.assign(1, std::move(v0));
  sparse_tag_.assign(1, std::move(t0));
  for (int j = 1; (1 << j) <= groups_; ++j) {
    const std::vector<double>& pv = sparse_.back();
    const std::vector<int>& pt = sparse_tag_.back();
    const std::size_t half = static_cast<std::size_t>(1) << (j - 1), count = G + 1 - 2 * half;
    std::vector<double> val(count * W);
    std::vector<int> tag(tagged_ ? count * W : 0);
    for (std::size_t g = 0; g < count; ++g)
      for (std::size_t c = 0; c < W; ++c) {
        const std::size_t x = g * W + c, y = (g + half) * W + c;
        const bool right = pv[y] > pv[x];
        val[x] = right ? pv[y] : pv[x];
        if (tagged_) tag[x] = right ? pt[y] : pt[x];
      }
    sparse_.push_back(std::move(val));
    sparse_tag_.push_back(std::move(tag));
  }
}

double BlockMax::max(int lo, int hi, int col, int& tag) const {
  const std::size_t W = static_cast<std::size_t>(width_);
  double best = -INFINITY;
  tag = 0;
  auto take = [&](double v, const std::vector<int>& tags, std::size_t x) {
    if (v > best) {
      best = v;
      if (tagged_) tag = tags[x];
    }
  };
  const int glo = lo / kGroup, ghi = hi / kGroup;
  if (glo == ghi) {  // one group: block by block (at most kGroup)
    for (int b = lo; b <= hi; ++b) {
      const std::size_t x = static_cast<std::size_t>(b) * W + col;
      take(level0_[x], tag0_, x);
    }
    return best;
  }
  const std::size_t x = static_cast<std::size_t>(lo) * W + col, y = static_cast<std::size_t>(hi) * W + col;
  take(suffix_[x], suffix_tag_, x);
  if (ghi > glo + 1) {
    const int g0 = glo + 1, g1 = ghi - 1, j = level_of(g1 - g0 + 1);
    const std::vector<double>& v = sparse_[static_cast<std::size_t>(j)];
    const std::vector<int>& t = sparse_tag_[static_cast<std::size_t>(j)];
    const std::size_t p = static_cast<std::size_t>(g0) * W + col,
                      q = static_cast<std::size_t>(g1 - (1 << j) + 1) * W + col;
    take(v[p], t, p);
    take(v[q], t, q);
  }
  take(prefix_[y], prefix_tag_, y);
  return best;
}

void BlockMax::max(int lo, int hi, int c0, int w, double* out) const {
  const std::size_t W = static_cast<std::size_t>(width_);
  for (int c = 0; c < w; ++c) out[c] = -INFINITY;
  auto take = [&](const double* v) {
    for (int c = 0; c < w; ++c) out[c] = std::max(out[c], v[c]);
  };
  const int glo = lo / kGroup, ghi = hi / kGroup;
  if (glo == ghi) {
    for (int b = lo; b <= hi; ++b) take(&level0_[static_cast<std::size_t>(b) * W + c0]);
    return;
  }
  take(&suffix_[static_cast<std::size_t>(lo) * W + c0]);
  if (ghi > glo + 1) {
    const int g0 = glo + 1, g1 = ghi - 1, j = level_of(g1 - g0 + 1);
    const std::vector<double>& v = sparse_[static_cast<std::size_t>(j)];
    take(&v[static_cast<std::size_t>(g0) * W + c0]);
    take(&v[static_cast<std::size_t>(g1 - (1 << j) + 1) * W + c0]);
  }
  take(&prefix_[static_cast<std::size_t>(hi) * W + c0]);
}

std::size_t BlockMax::bytes() const {
  std::size_t d = level0_.size() + prefix_.size() + suffix_.size(),
              t = tag0_.size() + prefix_tag_.size() + suffix_tag_.size();
  for (const auto& v : sparse_) d += v.size();
  for (const auto& v : sparse_tag_) t += v.size();
  return d * sizeof(double) + t * sizeof(int);
}

CruisePeak cubic_abs_max(const double c[4], double u0, double u1) {
  double pts[4];
  const int count = candidates(c, u0, u1, pts);
  CruisePeak best{std::abs(horner(c, pts[0])), pts[0]};
  for (int k = 1; k < count; ++k) {
    const double y = std::abs(horner(c, pts[k]));
    if (y > best.value) best = {y, pts[k]};
  }
  return best;  // .s holds u here
}

CruiseTable::CruiseTable(int n, int np, const double* rows, const double* jerk_rows,
                         const std::vector<int>& offsets, const std::vector<double>& s0,
                         const std::vector<double>& h, const double* mu, ThreadPool* pool)
    : n_(n),
      np_(np),
      intervals_(offsets.back()),
      jerk_(jerk_rows != nullptr),
      rows_(rows),
      jerk_rows_(jerk_rows),
      s0_(s0),
      h_(h),
      mu_(mu, mu + n) {
  const int segments = static_cast<int>(offsets.size()) - 1;
  const std::size_t I = static_cast<std::size_t>(intervals_), N = static_cast<std::size_t>(n);
  segment_of_.assign(I, -1);  // the last node of each segment starts no interval
  first_.assign(offsets.begin(), offsets.end() - 1);
  m_.resize(static_cast<std::size_t>(segments));
  for (int seg = 0; seg < segments; ++seg) {
    const int f = offsets[static_cast<std::size_t>(seg)];
    const int m = offsets[static_cast<std::size_t>(seg) + 1] - f - 1;
    m_[static_cast<std::size_t>(seg)] = m;
    for (int kk = 0; kk < m; ++kk) segment_of_[static_cast<std::size_t>(f + kk)] = seg;
  }
  blocks_ = (intervals_ + kIntervals - 1) / kIntervals;
  col3_ = 3 * n_;
  const std::size_t B = static_cast<std::size_t>(blocks_), C = static_cast<std::size_t>(col3_);
  amax_.resize(I * C);
  aarg_.resize(I * C);  // (uninitialised: every entry is written below)
  ext_.resize(I * N * kExt);
  anti_.resize(I * 6 * 8);
  prefix_.resize((I + 1) * 6);
  const std::size_t SB = B * (kIntervals / kSpeedIntervals);  // (the last block's missing ones stay -1)
  std::vector<double> bext(B * N * kExt, 0.0), mx(SB * C, -1.0);
  std::vector<int> at(SB * C, 0);
  auto block = [&](int b, int) {
    check_interrupt();  // (a long path's table takes a while: Ctrl-C stops it here too)
    tabulate_block(b, bext, mx, at);
  };
  if (pool)
    pool->run(blocks_, block);
  else
    for (int b = 0; b < blocks_; ++b) block(b, 0);
  bounds_ = BlockMax(blocks_, n_ * kExt, std::move(bext), {}, pool);
  speed_ = BlockMax(static_cast<int>(SB), col3_, std::move(mx), std::move(at), pool);
  for (int e = 0; e < 6; ++e) prefix_[static_cast<std::size_t>(e)] = 0.0;
  for (std::size_t k = 0; k < I; ++k)  // in order: each interval's integral (in place) to the prefix sum
    for (std::size_t e = 0; e < 6; ++e) prefix_[(k + 1) * 6 + e] += prefix_[k * 6 + e];
}

void CruiseTable::tabulate_block(int b, std::vector<double>& bext, std::vector<double>& mx,
                                 std::vector<int>& at) {
  for (int k = b * kIntervals; k < std::min(intervals_, (b + 1) * kIntervals); ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    double* part = &prefix_[(kk + 1) * 6];
    if (segment_of_[kk] < 0) {
      clear_interval(k);
      for (int e = 0; e < 6; ++e) part[e] = 0.0;
      continue;
    }
    tabulate_interval(k);
    antiderivative(k, &anti_[kk * 6 * 8]);
    integrate(k, 0.0, 1.0, part);
  }
  tabulate_block_level0(b, bext, mx, at);
}

// The zero "interval" at the last node of a segment: no cubic, maxima and extremes 0.
void CruiseTable::clear_interval(int k) {
  const std::size_t kk = static_cast<std::size_t>(k), N = static_cast<std::size_t>(n_);
  std::fill_n(&amax_[kk * N * 3], N * 3, 0.0);
  std::fill_n(&aarg_[kk * N * 3], N * 3, 0.0);
  std::fill_n(&anti_[kk * 6 * 8], 6 * 8, 0.0);
  for (int i = 0; i < n_; ++i)
    for (int x = 0; x < kExt; ++x) ext(i, x)[k] = 0.0;
}

int CruiseTable::stencil(int k, std::size_t& node0) const {
  const std::size_t seg = static_cast<std::size_t>(segment_of_[static_cast<std::size_t>(k)]);
  const int first = first_[seg], m = m_[seg], kk = k - first;
  const int j0 = std::clamp(kk - 1, 0, m - 3);  // the stencil's first node (in the segment)
  node0 = static_cast<std::size_t>(first + j0);
  return kk - j0;
}

void CruiseTable::cubics(int k, int field, int i0, int count, double* c) const {
  std::size_t node0 = 0;
  const int d = stencil(k, node0);
  const int group[5] = {0, 1, 3, 4, -1};  // column group in the kernel table (g''' apart)
  const double* r[4];
  for (int q = 0; q < 4; ++q) {
    const std::size_t node = node0 + static_cast<std::size_t>(q);
    r[q] = (field == kG3 ? &jerk_rows_[node * np_] : &rows_[(node * 5 + group[field]) * np_]) + i0;
  }
  for (int i = 0; i < count; ++i) {
    const double v[4] = {r[0][i], r[1][i], r[2][i], r[3][i]};
    interval_cubic(v, d, &c[4 * i]);
  }
}

// Interval k's maxima of |g'|, |g''| (, |g'''|) and extremes of b, c, mu g' for every joint.
void CruiseTable::tabulate_interval(int k) {
  double g1[4 * kChunk], g2[4 * kChunk], cb[4 * kChunk], cc[4 * kChunk], g3[4 * kChunk];
  for (int i0 = 0; i0 < n_; i0 += kChunk) {
    const int count = std::min(kChunk, n_ - i0);
    cubics(k, kG1, i0, count, g1);
    cubics(k, kG2, i0, count, g2);
    cubics(k, kB, i0, count, cb);
    cubics(k, kC, i0, count, cc);
    if (jerk_) cubics(k, kG3, i0, count, g3);
    for (int j = 0; j < count; ++j) {
      const int i = i0 + j;
      const std::size_t a = (static_cast<std::size_t>(k) * n_ + i) * 3;
      const CruisePeak p1 = cubic_abs_max(&g1[4 * j], 0.0, 1.0), p2 = cubic_abs_max(&g2[4 * j], 0.0, 1.0);
      // (without the jerk table g''' is not tabulated: its maximum is 0 at u = 0)
      const CruisePeak p3 = jerk_ ? cubic_abs_max(&g3[4 * j], 0.0, 1.0) : CruisePeak{0.0, 0.0};
      amax_[a] = p1.value;
      amax_[a + 1] = p2.value;
      amax_[a + 2] = p3.value;
      aarg_[a] = p1.s;
      aarg_[a + 1] = p2.s;
      aarg_[a + 2] = p3.s;
      double g[4];
      for (int q = 0; q < 4; ++q) g[q] = mu_[static_cast<std::size_t>(i)] * g1[4 * j + q];
      double e[kExt];
      cubic_range(&cb[4 * j], e[1], e[0]);
      cubic_range(&cc[4 * j], e[3], e[2]);
      cubic_range(g, e[5], e[4]);
      for (int x = 0; x < kExt; ++x) ext(i, x)[k] = e[x];
    }
  }
}

// Level 0 of both block tables for block b of kIntervals intervals: the widest extremes of b, c,
// mu g' (bounds_, the minima negated) and the largest interval maximum of each |g^(p)| with its
// interval (speed_).
void CruiseTable::tabulate_block_level0(int b, std::vector<double>& bext, std::vector<double>& mx,
                                        std::vector<int>& at) const {
  const std::size_t N = static_cast<std::size_t>(n_), C = static_cast<std::size_t>(col3_);
  for (int i = 0; i < n_; ++i) {
    double* e = &bext[(static_cast<std::size_t>(b) * N + i) * kExt];
    for (int x = 0; x < kExt; ++x) e[x] = -INFINITY;
  }
  for (int k = b * kIntervals; k < std::min(intervals_, (b + 1) * kIntervals); ++k) {
    for (int i = 0; i < n_; ++i) {
      double* e = &bext[(static_cast<std::size_t>(b) * N + i) * kExt];
      for (int x = 0; x < kExt; x += 2) {
        e[x] = std::max(e[x], ext(i, x)[k]);
        e[x + 1] = std::max(e[x + 1], -ext(i, x + 1)[k]);
      }
    }
    const std::size_t sb = static_cast<std::size_t>(k / kSpeedIntervals);
    for (std::size_t c = 0; c < C; ++c)
      if (amax_[static_cast<std::size_t>(k) * C + c] > mx[sb * C + c]) {
        mx[sb * C + c] = amax_[static_cast<std::size_t>(k) * C + c];
        at[sb * C + c] = k;
      }
  }
}

double CruiseTable::range_max(int col, int lo, int hi, int& at) const {
  const std::size_t C = static_cast<std::size_t>(col3_);
  double best = -1.0;
  at = lo;
  auto take = [&](double v, int k) {
    if (v > best) {
      best = v;
      at = k;
    }
  };
  auto scan = [&](int k0, int k1) {  // interval by interval, from the left (at most kSpeedIntervals)
    for (int k = k0; k <= k1; ++k) take(amax_[static_cast<std::size_t>(k) * C + col], k);
  };
  const int blo = lo / kSpeedIntervals, bhi = hi / kSpeedIntervals;
  if (blo == bhi) {
    scan(lo, hi);
    return best;
  }
  scan(lo, (blo + 1) * kSpeedIntervals - 1);
  if (bhi > blo + 1) {
    int k = 0;
    const double m = speed_.max(blo + 1, bhi - 1, col, k);
    take(m, k);
  }
  scan(bhi * kSpeedIntervals, hi);
  return best;
}

// The antiderivatives in u (from 0, in arc length: times h) of bb, b mu g', bc, (mu g')^2, c mu g', cc
// summed over the joints on interval k: the products of its cubics, degree 6, integrated exactly; A: 6 x 8.
void CruiseTable::antiderivative(int k, double A[48]) const {
  double P[6][7] = {};
  double cb[4 * kChunk], cc[4 * kChunk], cg[4 * kChunk];
  for (int i = 0; i < n_; ++i) {
    const int j = i % kChunk;
    if (j == 0) {
      const int count = std::min(kChunk, n_ - i);
      cubics(k, kB, i, count, cb);
      cubics(k, kC, i, count, cc);
      cubics(k, kG1, i, count, cg);
    }
    const double *b = &cb[4 * j], *c = &cc[4 * j], *g1 = &cg[4 * j];
    const double mu = mu_[static_cast<std::size_t>(i)];
    const double g[4] = {mu * g1[0], mu * g1[1], mu * g1[2], mu * g1[3]};
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) {
        P[1][p + q] += b[p] * g[q];
        P[2][p + q] += b[p] * c[q];
        P[4][p + q] += c[p] * g[q];
      }
    for (int p = 0; p < 4; ++p) {  // the squares: each cross term once, doubled (exactly)
      P[0][2 * p] += b[p] * b[p];
      P[3][2 * p] += g[p] * g[p];
      P[5][2 * p] += c[p] * c[p];
      for (int q = p + 1; q < 4; ++q) {
        P[0][p + q] += 2.0 * (b[p] * b[q]);
        P[3][p + q] += 2.0 * (g[p] * g[q]);
        P[5][p + q] += 2.0 * (c[p] * c[q]);
      }
    }
  }
  const double h = h_[static_cast<std::size_t>(segment_of_[static_cast<std::size_t>(k)])];
  for (int e = 0; e < 6; ++e) {
    A[e * 8] = 0.0;
    for (int p = 0; p < 7; ++p) A[e * 8 + p + 1] = h * P[e][p] / (p + 1);
  }
}

// int over [u0, u1] of interval k of the six products (see antiderivative()).
void CruiseTable::integrate(int k, double u0, double u1, double out[6]) const {
  const double* A = &anti_[static_cast<std::size_t>(k) * 6 * 8];
  for (int e = 0; e < 6; ++e) {
    double f0 = A[e * 8 + 7], f1 = A[e * 8 + 7];
    for (int p = 6; p >= 0; --p) {
      f0 = f0 * u0 + A[e * 8 + p];
      f1 = f1 * u1 + A[e * 8 + p];
    }
    out[e] = f1 - f0;
  }
}

void CruiseTable::locate(int segment, double s, int& k, double& u) const {
  const std::size_t seg = static_cast<std::size_t>(segment);
  // (A NaN s, e.g. at an absurd t_f, keeps the index in range and stays NaN in u: the result is then
  // non-finite, hence infeasible; std::clamp would pass the NaN to the int cast, which is undefined.)
  const double r = (s - s0_[seg]) / h_[seg];
  const double x = r > 0.0 ? (r < m_[seg] ? r : static_cast<double>(m_[seg])) : 0.0;
  const int kk = std::min(static_cast<int>(x), m_[seg] - 1);
  k = first_[seg] + kk;
  u = std::isnan(r) ? r : x - kk;
}

CruiseRange CruiseTable::range(int segment_a, double s_a, int segment_b, double s_b, double v) const {
  CruiseRange R;
  R.segment_a = segment_a;
  R.segment_b = segment_b;
  R.s_a = s_a;
  R.s_b = s_b;
  R.v = v;
  locate(segment_a, s_a, R.ka, R.ua);
  locate(segment_b, s_b, R.kb, R.ub);
  return R;
}

CruisePeak CruiseTable::peak_at(double value, int k, double u, const CruiseRange& R) const {
  const int seg = segment_of_[static_cast<std::size_t>(k)];
  const std::size_t g = static_cast<std::size_t>(seg);
  const double s = s0_[g] + (k - first_[g] + u) * h_[g];
  return {value, std::clamp(s, R.s_a, R.s_b), seg};
}

double CruiseTable::energy(const CruiseRange& R) const {
  double I[6];
  if (R.ka == R.kb) {
    integrate(R.ka, R.ua, R.ub, I);
  } else {
    double head[6], tail[6];
    integrate(R.ka, R.ua, 1.0, head);
    integrate(R.kb, 0.0, R.ub, tail);
    for (int e = 0; e < 6; ++e)
      I[e] = head[e] + tail[e] +
             (prefix_[static_cast<std::size_t>(R.kb) * 6 + e] -
              prefix_[static_cast<std::size_t>(R.ka + 1) * 6 + e]);
  }
  const double v = R.v, v2 = v * v;
  return (v2 * v2 * I[0] + 2.0 * v2 * v * I[1] + v2 * (2.0 * I[2] + I[3]) + 2.0 * v * I[4] + I[5]) / v;
}

CruisePeak CruiseTable::speed_like(int r, int i, const CruiseRange& R, double best) const {
  const int f = r < 3 ? kG1 + r - 1 : kG3, col = i * 3 + (r - 1);
  const double scale = r == 1 ? R.v : r == 2 ? R.v * R.v : R.v * R.v * R.v;
  double top = best / scale;  // what |g^(p)| must beat
  CruisePeak found{0.0, 0.0};
  int found_k = -1;
  auto end_interval = [&](int k, double u0, double u1) {
    if (!(amax_[static_cast<std::size_t>(k) * col3_ + col] > top)) return;  // its part cannot win
    double c[4];
    cubics(k, f, i, 1, c);
    const CruisePeak pk = cubic_abs_max(c, u0, u1);
    if (pk.value > top) {
      top = pk.value;
      found = pk;
      found_k = k;
    }
  };
  if (R.kb > R.ka + 1) {
    int at = 0;
    const double m = range_max(col, R.ka + 1, R.kb - 1, at);
    if (m > top) {
      top = m;
      found = {m, aarg_[static_cast<std::size_t>(at) * col3_ + col]};
      found_k = at;
    }
  }
  if (R.ka == R.kb) {
    end_interval(R.ka, R.ua, R.ub);
  } else {
    end_interval(R.ka, R.ua, 1.0);
    end_interval(R.kb, 0.0, R.ub);
  }
  if (found_k < 0) return {0.0, R.s_a, R.segment_a};
  return peak_at(found.value * scale, found_k, found.s, R);
}

// Exact max |tau_i| over [u0, u1] of interval k at speed v; .s holds u.
CruisePeak CruiseTable::interval_torque(int k, int i, double u0, double u1, double v) const {
  std::size_t node0 = 0;
  const int d = stencil(k, node0);
  double f[3][4], cf[3][4];  // b, c, g' at the stencil's nodes; their cubics
  for (int q = 0; q < 4; ++q) {
    const double* row = &rows_[(node0 + static_cast<std::size_t>(q)) * 5 * np_ + i];
    f[0][q] = row[3 * np_];
    f[1][q] = row[4 * np_];
    f[2][q] = row[0];
  }
  for (int x = 0; x < 3; ++x) interval_cubic(f[x], d, cf[x]);
  const double *b = cf[0], *c = cf[1], *g = cf[2];
  const double v2 = v * v, mv = mu_[static_cast<std::size_t>(i)] * v;
  double t[4];
  for (int q = 0; q < 4; ++q) t[q] = b[q] * v2 + c[q] + mv * g[q];
  return cubic_abs_max(t, u0, u1);
}

namespace {
// Bound on |tau| from the extremes of b, c, mu g' (e = max b, min b, max c, min c, max mu g', min mu g';
// tau = b v^2 + c + (mu g') v, v > 0), a hair wider than the rounding of either side.
inline double torque_bound(double e0, double e1, double e2, double e3, double e4, double e5, double v) {
  const double v2 = v * v;
  const double hi = v2 * e0 + e2 + v * e4, lo = v2 * e1 + e3 + v * e5;
  return std::max(hi, -lo) * (1.0 + 1e-12);
}
bool lower(const CruiseSpan& a, const CruiseSpan& b) { return a.bound < b.bound; }
constexpr int kFanOut = 8;  // a run of up to this many blocks is split into its blocks
}  // namespace

double CruiseTable::span_bound(int i, int lo, int hi, double v) const {
  double e[kExt];
  bounds_.max(lo, hi, i * kExt, kExt, e);
  return torque_bound(e[0], -e[1], e[2], -e[3], e[4], -e[5], v);
}

std::size_t CruiseTable::bytes() const {
  const std::size_t ints = segment_of_.size() + first_.size() + m_.size();
  const std::size_t doubles = s0_.size() + h_.size() + mu_.size() + amax_.size() + aarg_.size() +
                              ext_.size() + anti_.size() + prefix_.size();
  return ints * sizeof(int) + doubles * sizeof(double) + speed_.bytes() + bounds_.bytes();
}

CruisePeak CruiseTable::torque(int i, const CruiseRange& R, double best, double cutoff,
                               std::vector<CruiseSpan>& heap) const {
  const double v = R.v;
  if (heap.capacity() < static_cast<std::size_t>(4 * blocks_ + 16))
    heap.reserve(static_cast<std::size_t>(4 * blocks_ + 16));  // more than the search can hold
  heap.clear();
  CruisePeak found{0.0, R.s_a, R.segment_a};
  double thr = std::max(best, cutoff);
  auto push = [&](int lo, int hi) {
    const double bd = span_bound(i, lo, hi, v);
    if (!(bd > thr)) return;
    heap.push_back({bd, lo, hi});
    std::push_heap(heap.begin(), heap.end(), lower);
  };
  push(R.ka / kIntervals, R.kb / kIntervals);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), lower);
    const CruiseSpan sp = heap.back();
    heap.pop_back();
    if (!(sp.bound > thr)) break;    // the highest bound left: nothing else can beat thr
    if (sp.hi - sp.lo >= kFanOut) {  // halve a long run
      const int mid = sp.lo + (sp.hi - sp.lo) / 2;
      push(sp.lo, mid);
      push(mid + 1, sp.hi);
      continue;
    }
    if (sp.lo < sp.hi) {  // a short one: its blocks at once (fewer bounds than halving down to them)
      for (int b = sp.lo; b <= sp.hi; ++b) push(b, b);
      continue;
    }
    // One block: the bounds of its intervals in one vectorisable pass, then the exact maxima.
    const int k0 = std::max(R.ka, sp.lo * kIntervals), k1 = std::min(R.kb, (sp.lo + 1) * kIntervals - 1);
    double bd[kIntervals];
    const double* e[kExt];
    for (int x = 0; x < kExt; ++x) e[x] = ext(i, x) + k0;
    for (int q = 0; q <= k1 - k0; ++q)
      bd[q] = torque_bound(e[0][q], e[1][q], e[2][q], e[3][q], e[4][q], e[5][q], v);
    for (int k = k0; k <= k1; ++k) {
      if (segment_of_[static_cast<std::size_t>(k)] < 0 || !(bd[k - k0] > thr)) continue;
      const CruisePeak pk = interval_torque(k, i, k == R.ka ? R.ua : 0.0, k == R.kb ? R.ub : 1.0, v);
      if (pk.value > found.value) {
        found = peak_at(pk.value, k, pk.s, R);
        thr = std::max(thr, found.value);
      }
    }
  }
  return found;
}

}  // namespace tetraj::detail
