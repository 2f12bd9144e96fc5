/// @file eval_detail.hpp (private)
/// The evaluation of one timing x as a pipeline of named stages (Problem::evaluate in evaluate.cpp):
///   1. lay_out           split [0, t_f] into smooth pieces, size the sample and block buffers
///   2. cruise_maxima     the closed-form cruise's maxima (cruise_table.hpp)
///   3. sweep_structured  the sweep kernel over every piece (sweep_kernel.cpp), or
///      sweep_direct      IK + RNEA per sample, in chunks over detail::ThreadPool (direct_sweep.cpp)
///      sweep_cruise      the closed-form cruise's share of J_e (cruise_table.hpp)
///   4. sampled_maxima    the largest sample of every (quantity, joint), where it beats the cruise's
///                        (peaks.cpp)
///   5. refine_peaks      peaks between samples by successive parabolic interpolation (peaks.cpp)
///   6. finish            cost, constraint values, binding constraint and penalty (evaluate.cpp)
/// plus what Problem::sample* share with it: the pieces, one sample in either mode (problem.cpp).
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "cruise_table.hpp"
#include "quadrature.hpp"
#include "tetraj/problem.hpp"

namespace tetraj {
namespace detail {

/// The uniform-speed phase of the profile (sdd = 0): the one ProblemOptions::cruise applies to.
constexpr int kCruisePhase = 3;

/// A smooth stretch of the trajectory: one profile phase on one path segment.
struct Piece {
  double t0, t1;
  int phase, segment, intervals;
  int first = 0;        ///< index of the piece's first sample in the workspace's sample arrays
  int first_block = 0;  ///< index of its first block (of detail::kBlock samples)
  bool closed = false;  ///< the cruise in closed form (cruise_table.hpp): no samples
  /// Composite Gauss-Lobatto on the piece (intervals / 4 panels, the samples at kLobattoNode: the
  /// closed-form cruise's ramps, see build_pieces()), else composite Simpson (equal steps, intervals even).
  bool lobatto = false;
};

/// The quadrature weights of the piece's samples.
inline QuadratureWeights piece_weights(const Piece& pc) {
  return pc.lobatto ? lobatto_weights(lobatto_panel_width(pc.t0, pc.t1, pc.intervals))
                    : simpson_weights((pc.t1 - pc.t0) / pc.intervals);
}

/// How many separate peaks per (quantity, joint) are located precisely: at an optimum several peaks
/// of one quantity often sit at the same limit (the swarm balances them).
constexpr int kBrackets = 4;

/// Three consecutive samples of one piece around a peak of |value| that lies between samples.
struct Bracket {
  double estimate = -1.0;  ///< reach: the vertex of the parabola through the samples + half their spread
  double t[3] = {0, 0, 0}, y[3] = {0, 0, 0};
  int piece = -1;
};

}  // namespace detail

struct EvalWorkspace::Impl {
  explicit Impl(const Problem& p);
  const Problem* problem;
  RobotSolver solver;
  int n;
  int np;  // n rounded up to a multiple of 4: the width of one quantity in `values`
  std::vector<double> buf;
  VectorX q, qd, qdd, tau, mu;
  VectorX g1, g2;  // direct mode: g' and g'' at the previous sample (the IK seed's Taylor terms)
  double s_prev = 0.0;
  Matrix6X J;                // direct mode: the Jacobian at q
  VectorX qddd;              // joint jerk of the last sample (computed only when asked: jerk_sample())
  std::vector<double> jbuf;  // g', g'', g''' of one sample
  std::vector<std::pair<double, int>> breaks;  // build_pieces: time, the segment from it on (-1: the same)
  std::vector<detail::Piece> pieces;
  // The sampled trajectory of the last evaluation: path state per sample, |tau|, |qd|, |qdd| (and
  // |qddd| with a jerk limit) per sample (Q np columns), and per block of kBlock samples the column
  // maxima and minima.
  std::vector<double> s, sd, sdd, sddd, values, block_max, block_min, col_max, col_block;
  // The pieces whose samples s ... values hold: [res_first, res_end), from row res_base (the first
  // sample of res_first) on. Every piece, except in a long structured evaluation (Evaluator::lay_out).
  int res_first = 0, res_end = 0, res_base = 0;
  std::vector<detail::CruiseSpan> cruise_heap;  // the closed-form cruise's torque search
  std::vector<int> block_piece;
  std::vector<detail::Bracket>
      brackets;               // the kBrackets highest candidate peaks of the quantity being refined
  double refine_ratio = 0.0;  // see EvalWorkspace::set_peak_refinement()
  bool have_q = false;        // direct mode: q holds a warm start for the next sample
};

namespace detail {

/// Split [0, t_f] into ws.pieces at the profile's switching times and where the path crosses a
/// segment boundary, with at least `samples` intervals in all (an even number per piece, Simpson). With
/// `whole_cruise` (the closed-form cruise) the cruise stays one piece across segment boundaries, and
/// only the ramps' boundaries are looked up: the cost does not grow with the segments the cruise
/// crosses; the ramps' pieces take Gauss-Lobatto on a quarter of their share of `samples` (Piece::lobatto).
void build_pieces(const Profile& prof, const Path& path, int samples, EvalWorkspace::Impl& ws,
                  bool whole_cruise = false);

/// q (when need_q), qd, qdd, tau at time t on the given phase and segment into ws. Returns the path state.
/// Direct mode for a redundant robot (redundant_path.cpp): q from the grid's integrated g(s) (cubic
/// interpolation), projected onto the task, g' and g'' of the flow at it, RNEA; into ws.q, qd, qdd, tau.
void redundant_direct_sample(const Problem& P, EvalWorkspace::Impl& ws, const ProfileState& st, int segment);
ProfileState compute_sample(const Problem& P, Mode mode, EvalWorkspace::Impl& ws, const Profile& prof,
                            double t, int phase, int segment, bool need_q = true);

/// Joint jerk at the state st on `segment` into ws.qddd, from the grid's g', g'', g''' in both modes.
void jerk_sample(const Problem& P, EvalWorkspace::Impl& ws, const ProfileState& st, int segment);

/// Time of sample j of a piece (its end exactly at j = intervals): at equal steps, or at the nodes of
/// Gauss-Lobatto's panels (Profile::sample_phase_lobatto, the same formula).
/// With the piece's step (piece_step(): its panel width, or its equal step) computed once for many j:
/// a division fewer per sample time, the same bits.
inline double piece_step(const Piece& pc) {
  return pc.lobatto ? lobatto_panel_width(pc.t0, pc.t1, pc.intervals) : (pc.t1 - pc.t0) / pc.intervals;
}
inline double sample_time(const Piece& pc, int j, double step) {
  if (j == pc.intervals) return pc.t1;
  if (pc.lobatto) return lobatto_node_time(pc.t0, step, j >> 2, j & 3);
  return pc.t0 + j * step;
}
inline double sample_time(const Piece& pc, int j) { return sample_time(pc, j, piece_step(pc)); }

/// Grow v to at least `size`; buffers only grow, so a reused workspace does not allocate. The headroom
/// is capacity only: its pages stay untouched (not resident) until a later evaluation needs them.
template <class Vec>
void fit(Vec& v, std::size_t size) {
  if (v.size() >= size) return;
  if (v.capacity() < size) v.reserve(size + size / 4);
  v.resize(size);
}

/// A structured evaluation of more samples holds the samples of a window of its pieces at a time (at
/// least this many samples, or the largest piece): the block statistics stay for every piece, and a
/// piece's samples are swept again, the same bits, when the peak search needs them.
constexpr int kResidentSamples = 1 << 12;
/// Tests only: the window's least size for the whole process (n <= 0: kResidentSamples again).
void set_resident_samples(int n);

/// The stages of one Problem::evaluate() (see the file comment), on the caller's workspace and result.
class Evaluator {
 public:
  Evaluator(const Problem& problem, EvalWorkspace::Impl& ws, const Profile& prof, Mode mode, Evaluation& out);

  void lay_out(int samples);
  double sweep_structured();
  double sweep_direct(int threads);
  double sweep_cruise() const;
  void sampled_maxima();
  void cruise_maxima();
  void refine_peaks();
  void finish(double J_e);

 private:
  void cruise_range();
  double sweep_piece_at(const Piece& pc, std::size_t row);
  void make_resident(int p);
  /// The row of sample j of a resident piece in s ... values.
  std::size_t row_of(const Piece& pc, int j) const {
    return static_cast<std::size_t>(pc.first - ws_.res_base + j);
  }
  // peaks.cpp
  void refine_column(int r, int i);
  void collect_brackets(int c, double threshold);
  void probe_end(int c, int p, bool at_start, double threshold);
  void offer_bracket(double estimate, const double t[3], const double y[3], int piece);
  void refine_bracket(Bracket& bk, int r, int i);
  double value_at(int r, int i, const Piece& pc, double t);
  double structured_value(int r, int i, const Piece& pc, double t);
  void raise_maxima(double t, double s, int segment);

  const Problem& P_;
  EvalWorkspace::Impl& ws_;
  const Profile& prof_;
  Mode mode_;
  Evaluation& out_;
  int n_, np_, Q_, C_;
  bool jerk_;
  int total_ = 0, blocks_ = 0;  // samples and blocks of the laid-out pieces
  int window_ = 0;              // the most samples the buffers hold (total_ unless a window)
  bool have_cruise_ = false;    // a closed-form cruise: cruise_ and its times (set by lay_out)
  CruiseRange cruise_;
  double cruise_t0_ = 0.0, cruise_t1_ = 0.0;
};

}  // namespace detail
}  // namespace tetraj
