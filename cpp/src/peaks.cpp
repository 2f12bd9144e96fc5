/// @file peaks.cpp
/// The maxima of an evaluation: the largest sample of every (quantity, joint), then the peaks between
/// samples, located by successive parabolic interpolation.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cubic_stencil.hpp"
#include "eval_detail.hpp"
#include "kernel_tables.hpp"
#include "structured_formula.hpp"
#include "sweep_kernel.hpp"

namespace tetraj::detail {

namespace {

// The most steps of the peak refinement. Three left 1 in 400 random x of the paper's problem 1.4e-8
// from the dense maximum (and 3 in 400 with the closed-form cruise's ramps by Boole at half the
// density: 7.5e-8); six were enough there, but on the ramps' Gauss-Lobatto nodes a peak 63 ms into a
// jerk phase needed 9. A converged step ends it early (at the paper's x the same instruction count).
constexpr int kRefineSteps = 10;

}  // namespace

// The first block holding each column's maximum, then its first sample there, where it beats the
// closed-form cruise's maximum (cruise_maxima(), before; often the cruise holds every maximum).
void Evaluator::sampled_maxima() {
  fit(ws_.col_max, static_cast<std::size_t>(C_));
  fit(ws_.col_block, static_cast<std::size_t>(C_));
  column_maxima(blocks_, C_, ws_.block_max.data(), ws_.col_max.data(), ws_.col_block.data());
  for (int r = 0; r < Q_; ++r)
    for (int i = 0; i < n_; ++i) {
      const int c = r * np_ + i;
      const int best = static_cast<int>(ws_.col_block[static_cast<std::size_t>(c)]);
      const int p = ws_.block_piece[static_cast<std::size_t>(best)];
      const Piece& pc = ws_.pieces[static_cast<std::size_t>(p)];
      const double M = ws_.block_max[static_cast<std::size_t>(best) * C_ + c];
      if (have_cruise_ && !(M > out_.max_abs(r, i))) continue;
      make_resident(p);
      int j = (best - pc.first_block) * kBlock;
      while (j < pc.intervals && ws_.values[row_of(pc, j) * C_ + c] < M) ++j;
      out_.max_abs(r, i) = M;
      out_.at_t(r, i) = sample_time(pc, j);
      out_.at_s(r, i) = ws_.s[row_of(pc, j)];
      out_.at_segment(r, i) = pc.segment;
    }
}

// A local maximum of the samples (y0 <= y1 >= y2), or a peak inside the first or last interval of a
// piece (just after a switching time, where no sample is a local maximum: the off-centre vertex
// counts), is bracketed by three samples; the parabola through them estimates it, and the estimate plus
// half their spread (with_margin()) is the bracket's reach. The reach exceeds the highest of the three
// samples by less than their spread (block_reach()), so only blocks with max + (max - min) above the
// threshold are searched. The kBrackets highest reaches within 1e-3 of the maximum are located by
// successive parabolic interpolation (refine_bracket(): about kRefineSteps evaluations at most, until a
// step moves the value by less than 1e-11 relative in a narrow bracket; the error falls from O(h^3) to
// round-off for a smooth peak). Every maximum remains a value the trajectory takes at an evaluated time.
void Evaluator::refine_peaks() {
  ws_.have_q = false;  // direct mode: warm-start these IK solves from the nearest grid node
  const double* limits = P_.limits().data();
  const double ratio = ws_.refine_ratio;
  for (int r = 0; r < Q_; ++r)
    for (int i = 0; i < n_; ++i) {
      // A quantity at round-off level (a joint that does not move) is not worth locating; with a
      // refinement ratio set, neither is one that cannot come near its limit (the test here, not in
      // the call: most columns stop at it).
      const double lim = limits[r * n_ + i], M0 = out_.max_abs(r, i);
      if (M0 < 1e-9 * (std::isfinite(lim) ? lim : 1.0) || (ratio > 0.0 && !(M0 >= ratio * lim))) continue;
      refine_column(r, i);
    }
}

void Evaluator::refine_column(int r, int i) {
  const double M0 = out_.max_abs(r, i);
  ws_.brackets.assign(kBrackets, Bracket{});  // capacity kept: no allocation after the first call
  collect_brackets(r * np_ + i, (1.0 - 1e-3) * M0);
  for (Bracket& bk : ws_.brackets)
    if (bk.piece >= 0 && bk.estimate > (1.0 - 1e-3) * out_.max_abs(r, i)) refine_bracket(bk, r, i);
}

namespace {

// The vertex of the parabola through three samples (t[0] < t[1] < t[2]), when they bracket a peak: a
// local maximum (y[1] the highest), or an off-centre vertex inside the first interval of a piece
// (`first`: the triple starts the piece) or its last (`last`), where no sample is a local maximum (just
// after or before a switching time). The parabola y[1] + b u + c u^2 (u = t - t[1]) has its vertex at
// u = -b / (2c) when c < 0.
bool bracketed_vertex(const double t[3], const double y[3], bool first, bool last, double& peak) {
  const double h0 = t[1] - t[0], h2 = t[2] - t[1];
  const double c = ((y[2] - y[1]) * h0 + (y[0] - y[1]) * h2) / (h0 * h2 * (h0 + h2));
  if (!(c < 0.0)) return false;
  const double b = (y[2] - y[1]) / h2 - c * h2;
  const double u = -b / (2.0 * c);
  const bool centred = y[1] >= y[0] && y[1] >= y[2];
  const bool at_first = first && y[0] >= y[1] && u >= -h0;
  const bool at_last = last && y[2] >= y[1] && u <= h2;
  if (!(centred || at_first || at_last)) return false;
  peak = y[1] - b * b / (4.0 * c);
  return true;
}

// The bracket's reach: the vertex plus half the three samples' spread. The parabola is a model of the
// peak only at the scale of the samples; near a turn of the path acceleration it can fall short of the
// peak by more than the 1e-3 window of refine_column() (1.2e-3 below a qdd peak 58 ms into a phase,
// between Gauss-Lobatto nodes 51 ms apart), so a bracket is kept and located by its reach.
double with_margin(double peak, const double y[3]) {
  return peak + 0.5 * (std::max({y[0], y[1], y[2]}) - std::min({y[0], y[1], y[2]}));
}

}  // namespace

// The kBrackets highest parabola vertices above `threshold` in column c, into ws.brackets.
void Evaluator::collect_brackets(int c, double threshold) {
  for (int b = 0; b < blocks_; ++b) {
    if (!(block_reach(ws_.block_max.data(), ws_.block_min.data(), ws_.block_piece.data(), blocks_,
                      static_cast<std::size_t>(C_), b, c) > threshold))
      continue;
    const int p = ws_.block_piece[static_cast<std::size_t>(b)];
    const Piece& pc = ws_.pieces[static_cast<std::size_t>(p)];
    make_resident(p);
    const int j_begin = std::max(1, (b - pc.first_block) * kBlock);
    const int j_end = std::min(pc.intervals, (b - pc.first_block + 1) * kBlock);  // middle samples
    const double* col = &ws_.values[row_of(pc, 0) * C_ + c];
    const double step = piece_step(pc);
    // A window of three samples slides along the column (one load per sample: the bracket's writes
    // could alias the values for all the compiler knows). In registers: shifting the y array itself
    // instead, through memory, made the evaluation 8 % slower for 34 more instructions.
    double y0 = col[static_cast<std::size_t>(j_begin - 1) * C_],
           y1 = col[static_cast<std::size_t>(j_begin) * C_];
    double y2 = 0.0;
    for (int jm = j_begin; jm < j_end; ++jm, y0 = y1, y1 = y2) {
      y2 = col[static_cast<std::size_t>(jm + 1) * C_];
      const double y[3] = {y0, y1, y2};
      const bool first = jm == 1, last = jm == pc.intervals - 1;
      // Inside a piece only a local maximum of the samples brackets a peak (the cheap test that
      // rejects almost every sample).
      if ((y[1] < y[0] || y[1] < y[2]) && !first && !last) continue;
      // Most local maxima of a column are far below its peak: skip their sample times and the vertex's
      // four divisions when they cannot make a bracket above the threshold (nor hold an end sample above it).
      if (!triple_may_reach(y0, y1, y2, threshold)) continue;
      const double t[3] = {sample_time(pc, jm - 1, step), sample_time(pc, jm, step),
                           sample_time(pc, jm + 1, step)};
      double peak = 0.0;
      if (bracketed_vertex(t, y, first, last, peak)) {
        const double reach = with_margin(peak, y);
        if (reach > threshold) offer_bracket(reach, t, y, p);
      } else if (pc.lobatto && ((first && y[0] >= y[1] && y[0] > threshold) ||
                                (last && y[2] >= y[1] && y[2] > threshold))) {
        probe_end(c, p, first, threshold);
      }
    }
  }
}

// A piece by Gauss-Lobatto has a quarter of the sample density (build_pieces): a peak just inside its
// first or last interval (next to a switching time) can escape the end triple, whose parabola then puts
// the vertex outside the piece although the end sample is the highest. The end triple is taken again at
// a quarter of that interval, from two values computed here, and tested alike.
void Evaluator::probe_end(int c, int p, bool at_start, double threshold) {
  const Piece& pc = ws_.pieces[static_cast<std::size_t>(p)];
  const int r = c / np_, i = c % np_;
  const double h = 0.25 * (at_start ? sample_time(pc, 1) - pc.t0 : pc.t1 - sample_time(pc, pc.intervals - 1));
  const int j_end = at_start ? 0 : pc.intervals;
  const double y_end = ws_.values[row_of(pc, j_end) * C_ + static_cast<std::size_t>(c)];
  const double t[3] = {at_start ? pc.t0 : pc.t1 - 2.0 * h, at_start ? pc.t0 + h : pc.t1 - h,
                       at_start ? pc.t0 + 2.0 * h : pc.t1};
  double y[3];
  for (int a = 0; a < 3; ++a) y[a] = a == (at_start ? 0 : 2) ? y_end : value_at(r, i, pc, t[a]);
  double peak = 0.0;
  if (!bracketed_vertex(t, y, at_start, !at_start, peak)) return;
  const double reach = with_margin(peak, y);
  if (reach > threshold) offer_bracket(reach, t, y, p);
}

// Keeps the bracket if its estimate beats the lowest of the kept ones (which makes room).
void Evaluator::offer_bracket(double estimate, const double t[3], const double y[3], int piece) {
  Bracket* slot = &ws_.brackets[0];
  for (int q = 1; q < kBrackets; ++q)
    if (ws_.brackets[static_cast<std::size_t>(q)].estimate < slot->estimate)
      slot = &ws_.brackets[static_cast<std::size_t>(q)];
  if (!(estimate > slot->estimate)) return;
  slot->estimate = estimate;
  for (int a = 0; a < 3; ++a) {
    slot->t[a] = t[a];
    slot->y[a] = y[a];
  }
  slot->piece = piece;
}

namespace {

// The vertex of the parabola through three points in time order, or NaN when it has no maximum (flat,
// or convex).
double parabola_vertex(const double t[3], const double y[3]) {
  const double d10 = t[1] - t[0], d12 = t[1] - t[2];
  const double num = d10 * d10 * (y[1] - y[2]) - d12 * d12 * (y[1] - y[0]);
  const double den = d10 * (y[1] - y[2]) - d12 * (y[1] - y[0]);
  return den > 0.0 ? t[1] - 0.5 * num / den : std::numeric_limits<double>::quiet_NaN();
}

// Replace the lowest of three points (time order) by (tv, yv) when it is higher: keeps the three
// highest, in time order.
void keep_three_highest(double t[3], double y[3], double tv, double yv) {
  const int worst = static_cast<int>(std::min_element(y, y + 3) - y);
  t[worst] = tv;
  y[worst] = yv;
  for (int a = 0; a < 2; ++a)
    for (int q = 0; q < 2 - a; ++q)
      if (t[q] > t[q + 1]) {
        std::swap(t[q], t[q + 1]);
        std::swap(y[q], y[q + 1]);
      }
}

// A new point of a centred bracket (its middle point the highest): the bracket shrinks to the three
// points around the highest of the four, so that it stays centred (Brent's update).
void shrink_around_best(double t[3], double y[3], double tv, double yv) {
  const bool left = tv < t[1];
  if (yv >= y[1]) {  // the new middle point; the old one bounds the side it was on
    const int side = left ? 2 : 0;
    t[side] = t[1];
    y[side] = y[1];
    t[1] = tv;
    y[1] = yv;
  } else {  // the new bound on its side
    const int side = left ? 0 : 2;
    t[side] = tv;
    y[side] = yv;
  }
}

}  // namespace

// Up to kRefineSteps steps of successive parabolic interpolation on one bracket of quantity r, joint i:
// each step at the vertex of the parabola through the three highest points so far (`model`). A
// centred bracket (a local maximum of the samples) also keeps the bound on either side of the peak
// (`bk`, Brent's update): a step outside it, or with no vertex, halves its wider side instead (the
// three highest alone can lose a bound: 26 ms into a jerk phase, where the function is convex on one
// side, the next parabola opened upwards and the refinement stopped 1e-3 low; and bracketed parabolas
// alone crept up one side 63 ms into another). A bracket at a piece's end (its end sample the highest)
// is the model itself.
void Evaluator::refine_bracket(Bracket& bk, int r, int i) {
  const Piece& pc = ws_.pieces[static_cast<std::size_t>(bk.piece)];
  const double eps_t = 1e-12 * prof_.t_f();
  const bool centred = bk.y[1] >= bk.y[0] && bk.y[1] >= bk.y[2];
  double mt[3] = {bk.t[0], bk.t[1], bk.t[2]}, my[3] = {bk.y[0], bk.y[1], bk.y[2]};
  auto halve_wider_side = [&] {
    return 0.5 * (bk.t[1] + (bk.t[1] - bk.t[0] > bk.t[2] - bk.t[1] ? bk.t[0] : bk.t[2]));
  };
  for (int it = 0; it < kRefineSteps; ++it) {
    double tv = std::clamp(parabola_vertex(mt, my), pc.t0, pc.t1);
    if (std::abs(tv - mt[0]) < eps_t || std::abs(tv - mt[1]) < eps_t || std::abs(tv - mt[2]) < eps_t) break;
    if (!(tv > bk.t[0] + eps_t && tv < bk.t[2] - eps_t)) {  // no vertex, or outside the bracket
      if (!centred) break;
      tv = halve_wider_side();
    }
    double yv = value_at(r, i, pc, tv);
    const double best = *std::max_element(my, my + 3), worst = *std::min_element(my, my + 3);
    if (!centred && yv <= worst) break;
    // Converged: the step moved the value by less than 1e-11 relative (the next would move it far
    // less), in a narrow model (its second point within 1e-7 of the best).
    if (std::abs(yv - best) <= 1e-11 * yv) {
      if (my[0] + my[1] + my[2] - best - worst >= (1.0 - 1e-7) * best) break;
      // A wide model whose parabola put the vertex on its best point: the peak is not parabolic at
      // that scale (next to a switching time, where the path acceleration turns). Halve the bracket's
      // wider side instead.
      if (centred) {
        shrink_around_best(bk.t, bk.y, tv, yv);
        keep_three_highest(mt, my, tv, yv);
        tv = halve_wider_side();
      } else {
        const int top = static_cast<int>(std::max_element(my, my + 3) - my);
        const int a = (top + 1) % 3, b = (top + 2) % 3;
        tv = 0.5 * (mt[top] + mt[std::abs(mt[a] - mt[top]) > std::abs(mt[b] - mt[top]) ? a : b]);
      }
      yv = value_at(r, i, pc, tv);
      ++it;
      if (!centred && yv <= *std::min_element(my, my + 3)) break;
    }
    if (centred) shrink_around_best(bk.t, bk.y, tv, yv);
    if (yv > *std::min_element(my, my + 3)) keep_three_highest(mt, my, tv, yv);
  }
}

// |quantity r of joint i| at time t on the piece, raising the maxima it beats.
double Evaluator::value_at(int r, int i, const Piece& pc, double t) {
  if (mode_ == Mode::structured && r < 3) return structured_value(r, i, pc, t);
  ws_.have_q = false;  // direct mode: each refinement starts from the nearest grid node
  const ProfileState st = compute_sample(P_, mode_, ws_, prof_, t, pc.phase, pc.segment, /*need_q=*/false);
  if (jerk_) jerk_sample(P_, ws_, st, pc.segment);
  raise_maxima(t, st.s, pc.segment);
  const double* v[4] = {ws_.tau.data(), ws_.qd.data(), ws_.qdd.data(), ws_.qddd.data()};
  return std::abs(v[r][i]);
}

// Only the quantity being located: its joint's 2-4 coefficients from the kernel's node table (the
// interpolation of JointPath::interpolate), not all 5 n.
double Evaluator::structured_value(int r, int i, const Piece& pc, double t) {
  const ProfileState st = prof_.at_phase(pc.phase, t);
  const JointPath& jp = P_.joint_path();
  const std::size_t seg = static_cast<std::size_t>(pc.segment);
  const int first = jp.segment_offsets()[seg];
  const int m = jp.segment_offsets()[seg + 1] - first - 1;
  const double x =
      std::clamp((st.s - P_.path().boundaries()[seg]) / jp.spacing(pc.segment), 0.0, static_cast<double>(m));
  double w[4];
  const int j0 = cubic_stencil(x, m, w);
  const double* row =
      &P_.kernel_->rows[static_cast<std::size_t>(first + j0) * 5 * np_ + static_cast<std::size_t>(i)];
  auto coef = [&](int g) {
    double v = 0.0;
    for (int k = 0; k < 4; ++k) v += w[k] * row[static_cast<std::size_t>(k * 5 + g) * np_];
    return v;
  };
  const double g1 = coef(0), sd2 = st.sd * st.sd;
  double y;
  if (r == Quantity::qd)
    y = std::abs(joint_speed(g1, st.sd));
  else if (r == Quantity::qdd)
    y = std::abs(joint_acceleration(g1, coef(1), sd2, st.sdd));
  else
    y = std::abs(joint_torque(coef(2), coef(3), coef(4), ws_.mu(i), joint_speed(g1, st.sd), sd2, st.sdd));
  if (y > out_.max_abs(r, i)) {
    out_.max_abs(r, i) = y;
    out_.at_t(r, i) = t;
    out_.at_s(r, i) = st.s;
    out_.at_segment(r, i) = pc.segment;
  }
  return y;
}

// Every quantity of the sample in ws that beats its maximum so far becomes the maximum.
void Evaluator::raise_maxima(double t, double s, int segment) {
  const VectorX* v[4] = {&ws_.tau, &ws_.qd, &ws_.qdd, &ws_.qddd};
  for (int r = 0; r < Q_; ++r)
    for (int i = 0; i < n_; ++i) {
      const double y = std::abs((*v[r])(i));
      if (y > out_.max_abs(r, i)) {
        out_.max_abs(r, i) = y;
        out_.at_t(r, i) = t;
        out_.at_s(r, i) = s;
        out_.at_segment(r, i) = segment;
      }
    }
}

}  // namespace tetraj::detail
