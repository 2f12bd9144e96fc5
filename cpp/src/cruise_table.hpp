/// @file cruise_table.hpp (private)
/// The closed-form cruise phase of the structured evaluation (ProblemOptions::cruise = "closed_form").
/// In the cruise sd = v and sdd = sddd = 0, so along the path
///   qd = g' v,  qdd = g'' v^2,  qddd = g''' v^3,  tau = b v^2 + c + mu g' v,
/// and J_e over the cruise [s_a, s_b] is (1/v) int tau^T tau ds, a polynomial in v whose coefficients are
/// differences of prefix integrals over the grid. On every node interval the grid's interpolation
/// (cubic_stencil(): one cubic Lagrange stencil per interval) makes g', g'', g''', b, c cubics in the
/// interval coordinate u in [0, 1]. Their coefficients are not stored: cubics() derives them from the
/// kernel table's node rows when a query needs them (the same operations as when the table was built,
/// so the same bits). The integrals (the antiderivatives of the degree-6 products, tabulated) and the
/// maxima (the roots of a quadratic) are those of the interpolated trajectory itself, to round-off,
/// whatever the sample count.
///   - the maxima of |qd|, |qdd|, |qddd| are v^p max |g^(p)|: per interval one line through the origin
///     in v^p, so the upper envelope over any range is v^p times the range's largest interval maximum.
///     The exact maximum of every interval (and where) is tabulated; BlockMax over blocks of
///     kSpeedIntervals intervals answers a range in O(1) reads, the ends scanned interval by interval;
///     the two end intervals are solved on their part of the range when their whole-interval maximum
///     could win;
///   - the maximum of |tau| depends on v: each block and interval has a bound from the extremes of b, c
///     and mu g' over it (tau = b v^2 + c + mu g' v, v > 0), and BlockMax gives the extremes of any run
///     of blocks in O(1) reads; a best-first search halves the runs whose bound can beat the best value
///     so far (or, in the swarm, reach `cutoff`) down to single blocks, whose intervals are solved
///     exactly. Its cost grows with the logarithm of the cruise's length, not with the length. The
///     bounds only skip: every maximum reported is an interval's exact one.
/// Memory (6 joints): ~1.26 kB per node interval, the block tables included (O(blocks), not
/// O(blocks log blocks)); 2.65 kB before the cubics were derived on demand (docs/performance.md). The
/// table points into the kernel table's rows, which must outlive it (KernelTables holds both).
#pragma once

#include <vector>

#include "tetraj/joint_path.hpp"  // detail::UninitVector

namespace tetraj::detail {

class ThreadPool;

/// Where a cruise maximum is: its value and arc length.
struct CruisePeak {
  double value = 0.0;
  double s = 0.0;
  int segment = 0;
};

/// The cruise: [s_a, s_b] from segment_a to segment_b at speed v, and its ends on the grid (interval k,
/// u in [0, 1]). The intervals between hold every segment in between whole (and the zero "intervals"
/// that start at each segment's last node), so that one range covers a cruise over many segments.
struct CruiseRange {
  int segment_a = 0, segment_b = 0;
  double s_a = 0.0, s_b = 0.0, v = 0.0;
  int ka = 0, kb = 0;
  double ua = 0.0, ub = 0.0;
};

/// A run of blocks lo ... hi of the torque search, with its bound (the search's heap holds these).
struct CruiseSpan {
  double bound = 0.0;
  int lo = 0, hi = 0;
};

/// Column maxima over any run of blocks lo ... hi in O(1) reads and O(blocks) memory, with the block
/// that holds each (the leftmost on ties) when tagged: per block its own maxima (level 0), the maxima
/// from its group's first block to it (prefix) and from it to its group's last (suffix), groups of
/// kGroup blocks, and a sparse table over the groups. Maxima are exact, so any structure gives the same
/// values; this one needs ~3 values a block where a sparse table over the blocks needs log2(blocks).
class BlockMax {
 public:
  static constexpr int kGroup = 16;
  BlockMax() = default;
  /// @param level0 blocks x width maxima, @param tag0 blocks x width tags (e.g. the interval that holds
  /// the maximum) or empty (untagged), @param pool the workers for the groups' prefix and suffix maxima
  /// (nullptr: the calling thread; each group's from its own blocks: the same table).
  BlockMax(int blocks, int width, std::vector<double> level0, std::vector<int> tag0, ThreadPool* pool);
  /// The maximum of column `col` over blocks lo ... hi, and its tag (tagged only).
  double max(int lo, int hi, int col, int& tag) const;
  /// The maxima of columns c0 ... c0 + w - 1 over blocks lo ... hi into out (untagged).
  void max(int lo, int hi, int c0, int w, double* out) const;
  /// Level 0: block b's own maxima (width columns).
  const double* block(int b) const { return &level0_[static_cast<std::size_t>(b) * width_]; }
  std::size_t bytes() const;

 private:
  void tabulate_group(int g);
  void tabulate_groups_sparse();
  int blocks_ = 0, width_ = 0, groups_ = 0;
  bool tagged_ = false;
  std::vector<double> level0_, prefix_, suffix_;  // blocks x width each
  std::vector<int> tag0_, prefix_tag_, suffix_tag_;
  std::vector<std::vector<double>> sparse_;  // level j: max over 2^j groups from g (groups x width)
  std::vector<std::vector<int>> sparse_tag_;
};

class CruiseTable {
 public:
  /// Node intervals per block of the maxima and bounds.
  static constexpr int kIntervals = 16;
  /// Node intervals per block of the speed-like maxima (the range ends are scanned interval by
  /// interval within their blocks).
  static constexpr int kSpeedIntervals = 4;

  /// @param rows the kernel table (nodes x 5 np: g', g'', a, b, c), @param jerk_rows g''' (nodes x np)
  /// or nullptr (both kept, not copied: they must outlive the table), @param offsets first node of each
  /// segment (+ total), @param s0, @param h the first arc length and the node spacing of each segment,
  /// @param mu viscous coefficients (n), @param pool the workers that tabulate the blocks of intervals
  /// and BlockMax's groups (nullptr: the calling thread alone). Each interval, block and group is
  /// tabulated from its own inputs and the prefix sums run in order: the table does not depend on the
  /// workers.
  CruiseTable(int n, int np, const double* rows, const double* jerk_rows, const std::vector<int>& offsets,
              const std::vector<double>& s0, const std::vector<double>& h, const double* mu,
              ThreadPool* pool = nullptr);

  /// The cruise from s_a on segment_a to s_b >= s_a on segment_b at speed v > 0.
  CruiseRange range(int segment_a, double s_a, int segment_b, double s_b, double v) const;
  /// int_{s_a}^{s_b} tau^T tau ds / v [N^2 m^2 s].
  double energy(const CruiseRange& R) const;
  /// max over the range of |g^(p)| of joint i times v^p (p = r = 1, 2, 3: qd, qdd, qddd), when it
  /// exceeds `best`; else value 0.
  CruisePeak speed_like(int r, int i, const CruiseRange& R, double best) const;
  /// max over the range of |tau_i|, searched only where it can exceed max(best, cutoff); value 0 when
  /// nothing there can. `heap` is the search's scratch (reserved on first use: no allocation later).
  CruisePeak torque(int i, const CruiseRange& R, double best, double cutoff,
                    std::vector<CruiseSpan>& heap) const;
  /// Node intervals (with the zero ones at segment ends) and the heap memory the table holds [B].
  int intervals() const { return intervals_; }
  std::size_t bytes() const;

 private:
  // The interval cubics of g', g'', b, c and (with the jerk table) g''' in u: cubic() computes them from
  // the kernel table's rows when asked (the same operations every time: the same coefficients).
  enum Field { kG1 = 0, kG2 = 1, kB = 2, kC = 3, kG3 = 4 };
  // Extremes of b, c and mu g' per interval and block: max, min each.
  static constexpr int kExt = 6;
  void locate(int segment, double s, int& k, double& u) const;
  CruisePeak peak_at(double value, int k, double u, const CruiseRange& R)
      const;  // arc length of (k, u)  // global interval (left node), u in [0, 1]
  // Interval maximum of |g^(p)| over intervals lo ... hi (the leftmost): the partial end blocks interval
  // by interval, the whole blocks between in the sparse table's two reads.
  double range_max(int col, int lo, int hi, int& at) const;
  // Bound on |tau_i| at speed v over blocks lo ... hi: the sparse table's extremes in two reads.
  double span_bound(int i, int lo, int hi, double v) const;
  // Monomial coefficients in u of `field` of joints i0 ... i0 + count - 1 on interval k (a real one:
  // segment_of_ >= 0) into c (4 a joint).
  void cubics(int k, int field, int i0, int count, double* c) const;
  // Interval k's stencil: its first node (node0) and the interval's place in it (returned, 0 ... 2).
  int stencil(int k, std::size_t& node0) const;
  static constexpr int kChunk = 8;  // joints a call to cubics() serves from a stack buffer
  double* ext(int i, int x) { return &ext_[(static_cast<std::size_t>(i) * kExt + x) * intervals_]; }
  const double* ext(int i, int x) const {
    return &ext_[(static_cast<std::size_t>(i) * kExt + x) * intervals_];
  }
  void tabulate_interval(int k);
  void clear_interval(int k);
  // All of block b that depends on its own intervals only: their maxima, extremes and integrals, the
  // block's level 0 of both block tables.
  void tabulate_block(int b, std::vector<double>& bext, std::vector<double>& mx, std::vector<int>& at);
  void tabulate_block_level0(int b, std::vector<double>& bext, std::vector<double>& mx,
                             std::vector<int>& at) const;
  void antiderivative(int k, double A[48]) const;
  void integrate(int k, double u0, double u1, double out[6]) const;
  CruisePeak interval_torque(int k, int i, double u0, double u1, double v) const;

  int n_ = 0, np_ = 0, intervals_ = 0, blocks_ = 0;
  bool jerk_ = false;
  const double* rows_ = nullptr;         // the kernel table (nodes x 5 np), not owned
  const double* jerk_rows_ = nullptr;    // g''' (nodes x np) or nullptr, not owned
  std::vector<int> segment_of_, first_;  // per interval: its segment; per segment: first node
  std::vector<double> s0_, h_;
  std::vector<int> m_;                // node intervals per segment
  std::vector<double> mu_;            // n
  UninitVector<double> amax_, aarg_;  // intervals x n x 3: max |g^(p)| on the interval and its u
  UninitVector<double> ext_;          // n x kExt x intervals (contiguous in the interval)
  int col3_ = 0;                      // 3 n: columns of amax_ (joint-major, then p)
  BlockMax speed_;   // per block and column of amax_ its maximum, tagged with the interval that holds it
  BlockMax bounds_;  // per block and joint the extremes of ext_: max b, -min b, max c, -min c, ... (n x kExt)
  UninitVector<double> anti_;    // intervals x 6 x 8: antiderivatives of the six products (antiderivative())
  UninitVector<double> prefix_;  // (intervals + 1) x 6: int over s of bb, b mu g', bc, (mu g')^2, c mu g', cc
};

/// Exact maximum of |c0 + c1 u + c2 u^2 + c3 u^3| over [u0, u1]: {value, u}.
CruisePeak cubic_abs_max(const double c[4], double u0, double u1);

}  // namespace tetraj::detail
