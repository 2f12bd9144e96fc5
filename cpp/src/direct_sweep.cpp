/// @file direct_sweep.cpp
/// The sweep of direct mode: IK and RNEA at every sample, in chunks shared out over detail::ThreadPool.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "eval_detail.hpp"
#include "structured_formula.hpp"
#include "sweep_kernel.hpp"
#include "thread_pool.hpp"

namespace tetraj::detail {
namespace {

// Column-wise maxima and minima of `count` rows of C values, per block of kBlock rows.
void block_stats(const double* rows, int count, int C, double* bmax, double* bmin) {
  for (int b0 = 0, blk = 0; b0 < count; b0 += kBlock, ++blk) {
    double* mx = bmax + static_cast<std::size_t>(blk) * C;
    double* mn = bmin + static_cast<std::size_t>(blk) * C;
    for (int c = 0; c < C; ++c) {
      mx[c] = 0.0;
      mn[c] = std::numeric_limits<double>::infinity();
    }
    for (int j = b0; j < std::min(count, b0 + kBlock); ++j)
      for (int c = 0; c < C; ++c) {
        mx[c] = std::max(mx[c], rows[static_cast<std::size_t>(j) * C + c]);
        mn[c] = std::min(mn[c], rows[static_cast<std::size_t>(j) * C + c]);
      }
  }
}

// Samples per chunk: each chunk's IK starts from the nearest grid node, then warm-starts sample to sample.
constexpr int kChunk = 256;

struct Chunk {
  int piece, j0, j1;
  double J_e;  // the chunk's part of the quadrature sum
};

}  // namespace

// Per-chunk sums are added in chunk order, and the pool rethrows the error of the earliest failing
// chunk, so neither the result nor the error depends on the thread count. Worker 0 (the caller) uses
// the caller's workspace, the others one of their own.
double Evaluator::sweep_direct(int threads) {
  std::vector<Chunk> chunks;
  for (const Piece& pc : ws_.pieces)
    for (int j0 = 0; j0 <= pc.intervals; j0 += kChunk)
      chunks.push_back(
          Chunk{static_cast<int>(&pc - ws_.pieces.data()), j0, std::min(pc.intervals + 1, j0 + kChunk), 0.0});
  const int workers = std::max(1, std::min(threads, static_cast<int>(chunks.size())));
  std::vector<std::unique_ptr<EvalWorkspace::Impl>> extra;
  for (int k = 1; k < workers; ++k) extra.push_back(std::make_unique<EvalWorkspace::Impl>(P_));
  auto body = [&](int c, int worker) {
    EvalWorkspace::Impl& w = worker == 0 ? ws_ : *extra[static_cast<std::size_t>(worker - 1)];
    Chunk& ch = chunks[static_cast<std::size_t>(c)];
    const Piece& pc = ws_.pieces[static_cast<std::size_t>(ch.piece)];
    const QuadratureWeights weights = piece_weights(pc);
    w.have_q = false;
    for (int j = ch.j0; j < ch.j1; ++j) {
      check_interrupt();
      const ProfileState st =
          compute_sample(P_, mode_, w, prof_, sample_time(pc, j), pc.phase, pc.segment, false);
      const std::size_t k = static_cast<std::size_t>(pc.first + j);
      ws_.s[k] = st.s;
      double* row = &ws_.values[k * C_];
      std::fill(row, row + C_, 0.0);
      for (int i = 0; i < n_; ++i) {
        row[i] = std::abs(w.tau(i));
        row[np_ + i] = std::abs(w.qd(i));
        row[2 * np_ + i] = std::abs(w.qdd(i));
      }
      if (jerk_) {
        jerk_sample(P_, w, st, pc.segment);
        for (int i = 0; i < n_; ++i) row[3 * np_ + i] = std::abs(w.qddd(i));
      }
      ch.J_e += quadrature_weight(j, pc.intervals, weights) * w.tau.squaredNorm();
    }
  };
  ThreadPool pool(workers);
  pool.run(static_cast<int>(chunks.size()), body);
  double J_e = 0.0;
  for (const Chunk& ch : chunks) J_e += ch.J_e;
  for (const Piece& pc : ws_.pieces)
    block_stats(&ws_.values[static_cast<std::size_t>(pc.first) * C_], pc.intervals + 1, C_,
                &ws_.block_max[static_cast<std::size_t>(pc.first_block) * C_],
                &ws_.block_min[static_cast<std::size_t>(pc.first_block) * C_]);
  return J_e;
}

}  // namespace tetraj::detail
