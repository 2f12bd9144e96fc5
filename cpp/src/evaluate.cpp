/// @file evaluate.cpp
/// Problem::evaluate(): the stages of eval_detail.hpp in order, the layout of the sample buffers,
/// the structured sweep over the kernel, and the final cost and constraint values.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "cruise_table.hpp"
#include "eval_detail.hpp"
#include "kernel_tables.hpp"
#include "limit_tally.hpp"
#include "sweep_kernel.hpp"

namespace tetraj {

void Problem::evaluate(double t_f, double t_u, double t_a, Mode mode, EvalWorkspace& wsp, Evaluation& out,
                       int samples, int threads) const {
  EvalWorkspace::Impl& ws = *wsp.impl_;
  if (ws.problem != this)
    throw std::invalid_argument("evaluate: the EvalWorkspace belongs to another Problem");
  if (samples < 0 || samples > kMaxEvaluationSamples)
    throw InputError("evaluate.samples", "expected 0 (use options.samples) ... " +
                                             format_count(kMaxEvaluationSamples) + ", got " +
                                             std::to_string(samples));
  if (threads < 1 || threads > 1024)
    throw InputError("evaluate.threads", "expected 1 ... 1024, got " + std::to_string(threads));
  const Profile prof(t_f, t_u, t_a, path_length());
  detail::Evaluator stages(*this, ws, prof, mode, out);
  stages.lay_out(samples > 0 ? std::max(samples, 16) : options_.samples);
  stages.cruise_maxima();
  const double J_e = mode == Mode::structured ? stages.sweep_structured() + stages.sweep_cruise()
                                              : stages.sweep_direct(threads);
  stages.sampled_maxima();
  stages.refine_peaks();
  stages.finish(J_e);
}

Evaluation Problem::evaluate(double t_f, double t_u, double t_a, Mode mode, int samples, int threads) const {
  EvalWorkspace ws(*this);
  Evaluation out;
  evaluate(t_f, t_u, t_a, mode, ws, out, samples, threads);
  return out;
}

namespace detail {
namespace {

int blocks_of(int count) { return (count + kBlock - 1) / kBlock; }
int samples_of(const Piece& pc) { return pc.closed ? 0 : pc.intervals + 1; }
std::atomic<int> g_resident_samples{kResidentSamples};

}  // namespace

void set_resident_samples(int n) { g_resident_samples.store(n > 0 ? n : kResidentSamples); }

Evaluator::Evaluator(const Problem& problem, EvalWorkspace::Impl& ws, const Profile& prof, Mode mode,
                     Evaluation& out)
    : P_(problem),
      ws_(ws),
      prof_(prof),
      mode_(mode),
      out_(out),
      n_(ws.n),
      np_(ws.np),
      Q_(problem.quantities()),
      C_(problem.quantities() * ws.np),
      jerk_(problem.quantities() == 4) {}

// The pieces, the sample and block offsets of each, the buffers (they only grow: no allocation once
// sized), and the result's fields that do not depend on the sweep.
void Evaluator::lay_out(int samples) {
  const bool closed = mode_ == Mode::structured && P_.kernel_->cruise;
  build_pieces(prof_, P_.path(), samples, ws_, closed);
  total_ = blocks_ = 0;
  int sized = 0, sized_blocks = 0;  // as if every piece were sampled: the buffers' size does not depend on x
  int largest = 0;
  for (Piece& pc : ws_.pieces) {
    pc.closed = closed && pc.phase == kCruisePhase;
    pc.first = total_;
    pc.first_block = blocks_;
    total_ += samples_of(pc);
    blocks_ += blocks_of(samples_of(pc));
    sized += pc.intervals + 1;
    sized_blocks += blocks_of(pc.intervals + 1);
    largest = std::max(largest, pc.intervals + 1);
  }
  // A long structured evaluation keeps a window of the samples (sweep_structured()); direct mode all.
  const int least = g_resident_samples.load(std::memory_order_relaxed);
  window_ = mode_ == Mode::structured && sized > least ? std::max(least, largest) : sized;
  ws_.res_first = ws_.res_base = 0;
  ws_.res_end = static_cast<int>(ws_.pieces.size());
  const std::size_t total = static_cast<std::size_t>(window_),
                    blocks = static_cast<std::size_t>(sized_blocks);
  fit(ws_.s, total);
  fit(ws_.sd, total);
  fit(ws_.sdd, total);
  if (jerk_) fit(ws_.sddd, total);
  fit(ws_.values, total * C_);
  fit(ws_.block_max, blocks * C_);
  fit(ws_.block_min, blocks * C_);
  fit(ws_.block_piece, blocks);
  for (const Piece& pc : ws_.pieces)
    for (int b = 0; b < blocks_of(samples_of(pc)); ++b)
      ws_.block_piece[static_cast<std::size_t>(pc.first_block + b)] =
          static_cast<int>(&pc - ws_.pieces.data());
  if (closed) cruise_range();

  out_.t_f = prof_.t_f();
  out_.t_u = prof_.t_u();
  out_.t_a = prof_.t_a();
  out_.t_b = prof_.t_b();
  out_.sdd_max = prof_.sdd_max();
  out_.sd_max = prof_.sd_max();
  out_.mode = mode_;
  out_.max_abs.setZero(Q_, n_);
  out_.at_t.setZero(Q_, n_);
  out_.at_s.setZero(Q_, n_);
  out_.at_segment.setZero(Q_, n_);
}

// One piece in the kernel, in chunks of kSweepChunk intervals with an interrupt check between them (a
// piece of a very large evaluation lasts ~1 us per sample). Chunks start at even multiples of kBlock
// and share their end sample with the next one: the end weights of the shared sample add up to its
// weight in the piece (Simpson 1 + 1 = 2, Gauss-Lobatto 9 + 9 = 18 at a panel's end: kBlock is a
// multiple of 4), and the next chunk rewrites the one-sample block the previous one ended with. An
// evaluation of up to kSweepChunk intervals per piece (the default 1000) is one call. `values`,
// `block_max`, `block_min`: the piece's first rows (C values each).
static double sweep_chunked(int np, const KernelSegment& ks, const double* mu, const KernelPiece& kp,
                            std::size_t C, double* values, double* block_max, double* block_min) {
  constexpr int kSweepChunk = 1024 * kBlock;
  // One chunk (every piece of the paper's evaluation): the piece as it is, not a copy. The copy, read
  // back by wider loads than the stores that had just built it, stalled on store forwarding: ~4 % of
  // a swarm evaluation (perf).
  if (kp.count - 1 <= kSweepChunk) return sweep_piece(np, ks, mu, kp, values, block_max, block_min);
  double J_e = 0.0;
  for (int j0 = 0;; j0 += kSweepChunk) {
    const int j1 = std::min(kp.count - 1, j0 + kSweepChunk);
    KernelPiece chunk = kp;
    chunk.s += j0;
    chunk.sd += j0;
    chunk.sdd += j0;
    if (chunk.sddd) chunk.sddd += j0;
    chunk.count = j1 - j0 + 1;
    const std::size_t b = static_cast<std::size_t>(j0 / kBlock) * C;
    J_e += sweep_piece(np, ks, mu, chunk, values + static_cast<std::size_t>(j0) * C, block_max + b,
                       block_min + b);
    if (j1 == kp.count - 1) return J_e;
    check_interrupt();
  }
}

// |tau|, |qd|, |qdd| (, |qddd|) at every sample of one piece into the sample buffers from `row` on, and
// its block statistics; returns the piece's Simpson (Gauss-Lobatto) sum of tau^T tau.
double Evaluator::sweep_piece_at(const Piece& pc, std::size_t row) {
  const JointPath& jp = P_.joint_path();
  const std::vector<int>& offsets = jp.segment_offsets();
  const std::size_t f = row;
  double* sddd = jerk_ ? &ws_.sddd[f] : nullptr;
  if (pc.lobatto)
    prof_.sample_phase_lobatto(pc.phase, pc.t0, pc.t1, pc.intervals, &ws_.s[f], &ws_.sd[f], &ws_.sdd[f],
                               sddd);
  else
    prof_.sample_phase(pc.phase, pc.t0, pc.t1, pc.intervals, &ws_.s[f], &ws_.sd[f], &ws_.sdd[f], sddd);
  KernelPiece kp;
  kp.s = &ws_.s[f];
  kp.sd = &ws_.sd[f];
  kp.sdd = &ws_.sdd[f];
  if (jerk_) kp.sddd = &ws_.sddd[f];
  kp.count = pc.intervals + 1;
  kp.weights = piece_weights(pc);
  const std::size_t seg = static_cast<std::size_t>(pc.segment);
  const std::size_t first_node = static_cast<std::size_t>(offsets[seg]);
  KernelSegment ks;
  ks.rows = &P_.kernel_->rows[first_node * 5 * np_];
  ks.s0 = P_.path().boundaries()[seg];
  ks.inv_h = 1.0 / jp.spacing(pc.segment);
  ks.intervals = offsets[seg + 1] - offsets[seg] - 1;
  if (jerk_) ks.jerk_rows = &P_.kernel_->jerk[first_node * np_];
  const std::size_t fb = static_cast<std::size_t>(pc.first_block) * C_;
  return sweep_chunked(np_, ks, P_.kernel_->mu.data(), kp, static_cast<std::size_t>(C_), &ws_.values[f * C_],
                       &ws_.block_max[fb], &ws_.block_min[fb]);
}

// Every sampled piece in the kernel; returns the Simpson (Gauss-Lobatto) sum of tau^T tau. The samples
// of more than window_ rows are kept a window at a time: a piece that would overflow the window starts
// the next one (the block statistics stay for all). Their sum is added piece by piece in path order
// either way: the same bits.
double Evaluator::sweep_structured() {
  double J_e = 0.0;
  // An interrupt check before the first piece and then every ~4096 samples (a check per piece, with its
  // clock read, was ~1 % of an evaluation of 7 short pieces); sweep_chunked() checks inside long ones.
  int unchecked = std::numeric_limits<int>::max();
  for (std::size_t p = 0; p < ws_.pieces.size(); ++p) {
    const Piece& pc = ws_.pieces[p];
    if (pc.closed) continue;  // sweep_cruise()
    if (unchecked >= 4096) {
      check_interrupt();
      unchecked = 0;
    }
    unchecked += pc.intervals + 1;
    if (pc.first + pc.intervals + 1 - ws_.res_base > window_) {
      ws_.res_first = static_cast<int>(p);
      ws_.res_base = pc.first;
    }
    J_e += sweep_piece_at(pc, row_of(pc, 0));
  }
  return J_e;
}

// Piece p's samples into the buffers (swept again unless they hold them already): the peak search
// reads them. The same kernel on the same piece: the same values as the sweep's.
void Evaluator::make_resident(int p) {
  if (p >= ws_.res_first && p < ws_.res_end) return;
  const Piece& pc = ws_.pieces[static_cast<std::size_t>(p)];
  ws_.res_first = p;
  ws_.res_end = p + 1;
  ws_.res_base = pc.first;
  sweep_piece_at(pc, 0);
}

// The closed-form cruise: the closed piece (the one cruise phase, across segment boundaries: see
// build_pieces) as one range of the table, from the segment it starts on to the one it ends on (from
// the left, at a boundary), into cruise_ (have_cruise_ false when there is none). Once per evaluation,
// by lay_out().
void Evaluator::cruise_range() {
  have_cruise_ = false;
  const Piece* pc = nullptr;
  for (const Piece& p : ws_.pieces)
    if (p.closed) pc = &p;
  if (!pc) return;
  cruise_t0_ = pc->t0;
  cruise_t1_ = pc->t1;
  const ProfileState a = prof_.at_phase(kCruisePhase, cruise_t0_),
                     b = prof_.at_phase(kCruisePhase, cruise_t1_);
  const Path& path = P_.path();
  const int seg_a = path.segment_index(a.s);
  int seg_b = path.segment_index(b.s);
  if (seg_b > seg_a && path.boundaries()[static_cast<std::size_t>(seg_b)] >= b.s) --seg_b;
  cruise_ = P_.kernel_->cruise->range(seg_a, a.s, seg_b, b.s, a.sd);
  have_cruise_ = true;
}

// The closed-form cruise's share of J_e: int tau^T tau ds / v between its ends.
double Evaluator::sweep_cruise() const { return have_cruise_ ? P_.kernel_->cruise->energy(cruise_) : 0.0; }

// The closed-form cruise's maxima, before the samples' (sampled_maxima raises them): |qd|, |qdd|
// (, |qddd|) exactly; |tau| exactly, or with a peak refinement ratio where it can reach that share of
// its limit (see EvalWorkspace::set_peak_refinement()).
void Evaluator::cruise_maxima() {
  if (!have_cruise_) return;
  const CruiseRange& R = cruise_;
  auto raise = [&](int r, int i, const CruisePeak& pk) {
    if (!(pk.value > out_.max_abs(r, i))) return;
    out_.max_abs(r, i) = pk.value;
    out_.at_s(r, i) = pk.s;
    out_.at_t(r, i) = std::clamp(cruise_t0_ + (pk.s - R.s_a) / R.v, cruise_t0_, cruise_t1_);
    out_.at_segment(r, i) = pk.segment;
  };
  for (int i = 0; i < n_; ++i) {
    for (int r = 1; r < Q_; ++r) raise(r, i, P_.kernel_->cruise->speed_like(r, i, R, out_.max_abs(r, i)));
    const double cutoff = ws_.refine_ratio > 0.0 ? ws_.refine_ratio * P_.limits()(i) : 0.0;
    raise(0, i, P_.kernel_->cruise->torque(i, R, out_.max_abs(0, i), cutoff, ws_.cruise_heap));
  }
}

// Cost, constraint values, binding constraint and penalty from the maxima.
void Evaluator::finish(double J_e) {
  out_.samples = total_;
  out_.J_t = out_.t_f;
  out_.J_e = J_e;
  out_.J = P_.options().w1 * out_.J_t + P_.options().w2 * out_.J_e;
  const LimitTally tally = tally_limits(
      out_.max_abs, out_.at_t, out_.at_s, P_.limits(), [&](int r, int i) { return out_.at_segment(r, i); },
      out_.h, out_.ratio, out_.binding);
  // Eq. (11) with W_k normalised over this evaluation alone: W_k = p_k / sum p.
  out_.penalty = tally.sum_p > 0 ? P_.options().sigma * tally.sum_p2 / tally.sum_p : 0.0;
  out_.violation = tally.violation;
  // (a cost that overflowed is no evidence of feasibility, and ranks last in the swarm)
  out_.feasible = tally.feasible() && std::isfinite(out_.J);
  out_.fitness =
      std::isfinite(out_.J + out_.penalty) ? out_.J + out_.penalty : std::numeric_limits<double>::infinity();
  const JointPathDiagnostics& diag = P_.joint_path().diagnostics();
  out_.min_sigma = diag.min_sigma;
  out_.min_sigma_s = diag.min_sigma_s;
  out_.min_sigma_segment = diag.min_sigma_segment;
  out_.ill_conditioned_nodes = diag.ill_conditioned_nodes;
}

}  // namespace detail
}  // namespace tetraj
