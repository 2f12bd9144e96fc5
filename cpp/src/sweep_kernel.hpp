/// @file sweep_kernel.hpp (private)
/// The inner loop of the structured evaluation, on plain doubles: no Eigen or KDL type here, so that
/// this one translation unit may be compiled for several instruction sets (function multi-versioning)
/// without mixing differently compiled copies of Eigen's or KDL's inline functions.
#pragma once

#include <algorithm>
#include <cstddef>

#include "quadrature.hpp"

namespace tetraj::detail {

/// Samples per block of the per-block maxima and minima (the peak search reads only the blocks that
/// can hold a maximum).
constexpr int kBlock = 32;

/// One path segment's part of the padded coefficient table. Each node row holds, with `np` (the dof
/// rounded up to a multiple of 4, the padding zero) values per group: g', g'', a, b, c.
struct KernelSegment {
  const double* rows = nullptr;  ///< first node row of the segment; row stride 5 np
  double s0 = 0.0;               ///< arc length at the segment's first node [m]
  double inv_h = 0.0;            ///< 1 / node spacing [1/m]
  int intervals = 0;             ///< node intervals on the segment (>= 3)
  /// Jerk only: the segment's first row of the g''' table (row stride np), else nullptr.
  const double* jerk_rows = nullptr;
};

/// One smooth piece of the trajectory, sampled at `count` points (equally spaced, or at Gauss-Lobatto's
/// nodes), with the path state s, sd, sdd at each sample.
struct KernelPiece {
  const double* s = nullptr;
  const double* sd = nullptr;
  const double* sdd = nullptr;
  const double* sddd = nullptr;  ///< path jerk; read only with KernelSegment::jerk_rows
  int count = 0;
  /// The quadrature weights of the samples (piece_weights(): Simpson, or Gauss-Lobatto on the closed-form
  /// cruise's ramps; count - 1 a multiple of the rule's panel).
  QuadratureWeights weights{};
};

/// For every sample of the piece: g', g'', a, b, c by cubic Lagrange interpolation on the segment's
/// nodes (the same formula as JointPath::interpolate), then qd = g' sd, qdd = g'' sd^2 + g' sdd,
/// tau = a sdd + b sd^2 + c + mu qd. Writes |tau|, |qd|, |qdd| (3 np values per sample, in that order)
/// to `abs_out`; for each block of kBlock samples (the last one may be shorter) the column-wise maximum
/// and minimum of those values to `block_max`, `block_min` (3 np per block). Returns the Simpson (or
/// Gauss-Lobatto) sum of tau^T tau over the piece.
/// With segment.jerk_rows set (a separate instantiation; the default path is unchanged) also
/// qddd = g''' sd^3 + 3 g'' sd sdd + g' sddd: 4 np values per sample and per block (tau, qd, qdd, qddd).
/// @param np 4, 8 (fast paths) or any multiple of 4.
double sweep_piece(int np, const KernelSegment& segment, const double* mu, const KernelPiece& piece,
                   double* abs_out, double* block_max, double* block_min);

/// Column-wise maximum over `blocks` rows of C values (the per-block maxima) and the first row that
/// holds it: col_max[c], first_block[c] (as a double, exact for any realistic count).
void column_maxima(int blocks, int C, const double* block_max, double* col_max, double* first_block);

/// An upper bound on the reach of any bracket of three consecutive samples of column c, centred in block
/// b (the vertex of their parabola, between the first and the last of them, plus half their spread:
/// peaks.cpp): max + (max - min) over the block and its neighbours in the same piece (block_piece[b] names
/// each block's piece; blocks x C values each in block_max, block_min). The vertex exceeds the highest of
/// the three by at most r^2 / (4 (1 + r)) of their spread, r the ratio of the longer step to the shorter:
/// 1/8 at equal steps, 0.31 between Gauss-Lobatto's nodes (r = 1.90); with the half, 0.81 < 1. Per
/// column: the peak search locates few columns.
inline double block_reach(const double* block_max, const double* block_min, const int* block_piece,
                          int blocks, std::size_t C, int b, int c) {
  const std::size_t o = static_cast<std::size_t>(b) * C + static_cast<std::size_t>(c);
  const bool prev = b > 0 && block_piece[b - 1] == block_piece[b];
  const bool next = b + 1 < blocks && block_piece[b + 1] == block_piece[b];
  const std::size_t op = prev ? o - C : o, on = next ? o + C : o;
  const double hi = std::max(std::max(block_max[o], block_max[op]), block_max[on]);
  const double lo = std::min(std::min(block_min[o], block_min[op]), block_min[on]);
  return hi + (hi - lo);
}

/// Whether three consecutive samples y0, y1, y2 (>= 0) can make a bracket whose reach (the vertex of
/// their parabola, when it lies between the first and the last of them, plus half their spread) exceeds
/// `threshold`, or hold an end sample above it: false only when their highest sample plus twice their
/// spread stays below it. The vertex exceeds the highest sample by at most 0.31 of the spread (see
/// block_reach(); the same bound for a vertex in the first or last interval), so the reach by at most
/// 0.81 of it; the factor 2 and the relative 1e-12 leave room for the vertex's round-off.
inline bool triple_may_reach(double y0, double y1, double y2, double threshold) {
  const double hi = std::max(std::max(y0, y1), y2), lo = std::min(std::min(y0, y1), y2);
  return hi * (1.0 + 1e-12) + 2.0 * (hi - lo) > threshold;
}

/// Which instruction set sweep_piece() runs with on this machine ("avx512", "avx2+fma" or "baseline").
const char* sweep_kernel_isa();

/// Tests only: the versions of sweep_piece() (0: baseline SSE2, 1: AVX2 + FMA, 2: AVX-512), whether
/// this CPU can run one, and forcing one for the whole process (-1 or an unsupported one: automatic).
bool sweep_version_supported(int version);
void set_sweep_version(int version);

}  // namespace tetraj::detail
