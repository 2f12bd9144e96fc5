#include "tetraj/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cubic_stencil.hpp"
#include "ik_detail.hpp"
#include "sweep_kernel.hpp"
#include "thread_pool.hpp"

namespace tetraj {

const char* quantity_name(int q) {
  switch (q) {
    case Quantity::tau:
      return "tau";
    case Quantity::qd:
      return "qd";
    case Quantity::qdd:
      return "qdd";
    case Quantity::qddd:
      return "qddd";
    default:
      return "?";
  }
}

const char* to_string(Mode m) { return m == Mode::direct ? "direct" : "structured"; }

Mode mode_from_string(const std::string& name) {
  if (name == "direct") return Mode::direct;
  if (name == "structured") return Mode::structured;
  throw InputError("mode", "expected \"structured\" or \"direct\", got \"" + name + "\"");
}

namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

// A smooth stretch of the trajectory: one profile phase on one path segment.
struct Piece {
  double t0, t1;
  int phase, segment, intervals;
  int first = 0;        // index of the piece's first sample in the workspace's sample arrays
  int first_block = 0;  // index of its first block (of detail::kBlock samples)
};

// How many separate peaks per (quantity, joint) are located precisely: at an optimum several peaks
// of one quantity often sit at the same limit (the swarm balances them).
constexpr int kBrackets = 4;

// Three consecutive samples of one piece around a peak of |value| that lies between samples.
struct Bracket {
  double estimate = -1.0;  // vertex value of the parabola through the three samples
  double t[3] = {0, 0, 0}, y[3] = {0, 0, 0};
  int piece = -1;
};

}  // namespace

struct EvalWorkspace::Impl {
  explicit Impl(const Problem& p)
      : problem(&p),
        solver(p.robot()),
        n(p.robot().dof()),
        np((n + 3) / 4 * 4),
        buf(static_cast<size_t>(6 * n)),
        q(n),
        qd(n),
        qdd(n),
        tau(n),
        mu(p.robot().viscous()),
        qddd(VectorX::Zero(n)),
        jbuf(static_cast<size_t>(3 * n)) {
    breaks.reserve(64 + 2 * static_cast<size_t>(p.path().num_segments()));
    pieces.reserve(breaks.capacity());
  }
  const Problem* problem;
  RobotSolver solver;
  int n;
  int np;  // n rounded up to a multiple of 4: the width of one quantity in `values`
  std::vector<double> buf;
  VectorX q, qd, qdd, tau, mu;
  VectorX g1, seed;  // direct mode: g' at the previous sample, and the predicted IK seed
  double s_prev = 0.0;
  Matrix6X J;        // direct mode: the Jacobian at q
  VectorX qddd;              // joint jerk of the last sample (computed only when asked: jerk_sample())
  std::vector<double> jbuf;  // g', g'', g''' of one sample
  std::vector<double> breaks;
  std::vector<Piece> pieces;
  // The sampled trajectory of the last evaluation: path state per sample, |tau|, |qd|, |qdd| (and
  // |qddd| with a jerk limit) per sample (Q np columns), and per block of kBlock samples the column
  // maxima and minima.
  std::vector<double> s, sd, sdd, sddd, values, block_max, block_min, col_max, col_block, reach;
  std::vector<int> block_piece;
  std::vector<Bracket> brackets;  // the kBrackets highest candidate peaks of the quantity being refined
  double refine_ratio = 0.0;      // see EvalWorkspace::set_peak_refinement()
  bool have_q = false;  // direct mode: q holds a warm start for the next sample
};

EvalWorkspace::EvalWorkspace(const Problem& problem) : impl_(std::make_unique<Impl>(problem)) {}
EvalWorkspace::~EvalWorkspace() = default;
EvalWorkspace::EvalWorkspace(EvalWorkspace&&) noexcept = default;
EvalWorkspace& EvalWorkspace::operator=(EvalWorkspace&&) noexcept = default;

void EvalWorkspace::set_peak_refinement(double min_ratio) {
  if (!(min_ratio >= 0.0 && min_ratio <= 1.0))
    throw InputError("EvalWorkspace.set_peak_refinement", "expected a ratio in [0, 1], got " +
                                std::to_string(min_ratio));
  impl_->refine_ratio = min_ratio;
}
double EvalWorkspace::peak_refinement() const { return impl_->refine_ratio; }

namespace {

// Split [0, t_f] at the profile's switching times and at the times the path crosses a segment
// boundary; tau is smooth inside each piece (g'' jumps at segment boundaries), so composite Simpson
// on each piece is 4th-order accurate.
void build_pieces(const Profile& prof, const Path& path, int samples, EvalWorkspace::Impl& ws) {
  std::vector<double>& br = ws.breaks;
  br.clear();
  for (double T : prof.switching_times()) br.push_back(T);
  for (int k = 1; k < path.num_segments(); ++k) br.push_back(prof.time_at(path.boundaries()[static_cast<size_t>(k)]));
  std::sort(br.begin(), br.end());
  const double t_f = prof.t_f();
  const double eps = 1e-12 * t_f;
  ws.pieces.clear();
  double prev = 0.0;
  for (double b : br) {
    if (b - prev <= eps) continue;
    const double mid = 0.5 * (prev + b);
    Piece pc;
    pc.t0 = prev;
    pc.t1 = b;
    pc.phase = prof.phase_index(mid);
    pc.segment = path.segment_index(prof.at_phase(pc.phase, mid).s);
    const int want = static_cast<int>(std::ceil(samples * (b - prev) / t_f - 1e-9));
    pc.intervals = std::max(2, want + (want % 2));
    ws.pieces.push_back(pc);
    prev = b;
  }
}

// q, qd, qdd, tau at time t on the given phase and segment. Returns the path state.
ProfileState compute_sample(const Problem& P, Mode mode, EvalWorkspace::Impl& ws, const Profile& prof, double t,
                            int phase, int segment, bool need_q = true) {
  const ProfileState st = prof.at_phase(phase, t);
  const int n = ws.n;
  const double sd = st.sd, sdd = st.sdd;
  if (mode == Mode::structured) {
    double* b = ws.buf.data();
    P.joint_path().interpolate(segment, st.s, b, need_q ? 0 : 1);
    if (need_q)
      for (int i = 0; i < n; ++i) ws.q(i) = b[i];
    for (int i = 0; i < n; ++i) {
      const double g1 = b[n + i], g2 = b[2 * n + i];
      ws.qd(i) = g1 * sd;
      ws.qdd(i) = g2 * sd * sd + g1 * sdd;
      ws.tau(i) = b[3 * n + i] * sdd + b[4 * n + i] * sd * sd + b[5 * n + i] + ws.mu(i) * ws.qd(i);
    }
    return st;
  }
  const PathSample ps = P.path().eval_on(segment, st.s);
  const Pose target{ps.orientation.R, ps.point.p};
  // Warm start: the previous sample's solution moved along its tangent g' (one Newton step then
  // usually suffices) when it is near (within a few grid nodes), else the nearest grid node, which
  // holds the branch of the path.
  if (ws.have_q && !(std::abs(st.s - ws.s_prev) <= 4.0 * P.options().ik.ds)) ws.have_q = false;
  if (ws.have_q) ws.seed = ws.q + ws.g1 * (st.s - ws.s_prev);
  // The prediction is often already within the IK tolerance; aim 100x below it (one more Newton
  // step, quadratic convergence) so that q(t) is smooth to well below the tolerance, and accept
  // what meets the tolerance itself.
  IkOptions ik_opt = P.options().ik;
  ik_opt.tolerance *= 1e-2;
  const VectorX& seed = ws.have_q ? ws.seed : P.joint_path().nearest_node(segment, st.s).q;
  IkResult ik = detail::solve_ik_with_jacobian(ws.solver, target, seed, ik_opt, ws.J);
  if (!(ik.residual <= P.options().ik.tolerance))
    ik = detail::solve_ik_with_jacobian(ws.solver, target, P.joint_path().nearest_node(segment, st.s).q, ik_opt, ws.J);
  ik.converged = ik.residual <= P.options().ik.tolerance;
  if (!ik.converged)
    throw PathError("IK failed at s=" + num(ps.s) + " m (segment " + std::to_string(segment) + ", t=" + num(t) +
                        " s): residual " + num(ik.residual),
                    ps.s, segment);
  ws.q = ik.q;
  ws.have_q = true;
  // The grid already vetted the Jacobian's conditioning; no SVD per sample. J is the IK's last one.
  const JointDerivatives d = detail::joint_derivatives_at(ws.solver, ws.q, ws.J, ps);
  ws.g1 = d.dq;
  ws.s_prev = st.s;
  ws.qd = d.dq * sd;
  ws.qdd = d.ddq * (sd * sd) + d.dq * sdd;
  ws.solver.rnea(ws.q, ws.qd, ws.qdd, ws.tau);
  ws.tau += ws.mu.cwiseProduct(ws.qd);
  return st;
}

// Joint jerk q''' = g''' sd^3 + 3 g'' sd sdd + g' sddd at the state st on `segment` into ws.qddd,
// from the grid's g', g'', g''' in both modes (direct mode has no g''' of its own).
void jerk_sample(const Problem& P, EvalWorkspace::Impl& ws, const ProfileState& st, int segment) {
  const int n = ws.n;
  double* b = ws.jbuf.data();
  P.joint_path().interpolate_jerk(segment, st.s, b);
  const double sd = st.sd, sd3 = sd * sd * sd, sdsdd3 = 3.0 * sd * st.sdd;
  for (int i = 0; i < n; ++i) ws.qddd(i) = b[2 * n + i] * sd3 + b[n + i] * sdsdd3 + b[i] * st.sddd;
}

// visit(piece, j, h, t, state, weight) for every sample j of every piece, in time order.
template <class Visit>
void sweep(const Problem& P, Mode mode, EvalWorkspace::Impl& ws, const Profile& prof, bool need_q, Visit&& visit) {
  ws.have_q = false;
  for (const Piece& pc : ws.pieces) {
    const double h = (pc.t1 - pc.t0) / pc.intervals;
    for (int j = 0; j <= pc.intervals; ++j) {
      const double t = j == pc.intervals ? pc.t1 : pc.t0 + j * h;
      const ProfileState st = compute_sample(P, mode, ws, prof, t, pc.phase, pc.segment, need_q);
      const double wgt = (j == 0 || j == pc.intervals) ? h / 3.0 : (j % 2 ? 4.0 * h / 3.0 : 2.0 * h / 3.0);
      visit(pc, j, h, t, st, wgt);
    }
  }
}

}  // namespace

Problem::Problem(const RobotModel& robot, const Path& path, const VectorX& q_seed, const ProblemOptions& options)
    : options_(options) {
  if (options.samples < 16 || options.samples > 1000000)
    throw InputError("ProblemOptions.samples", "expected 16 ... 1e6 quadrature intervals, got " +
                                std::to_string(options.samples));
  if (!(options.w1 >= 0) || !std::isfinite(options.w1))
    throw InputError("ProblemOptions.w1", "expected a finite weight >= 0, got " + num(options.w1));
  if (!(options.w2 >= 0) || !std::isfinite(options.w2))
    throw InputError("ProblemOptions.w2", "expected a finite weight >= 0, got " + num(options.w2));
  if (!(options.sigma >= 0) || !std::isfinite(options.sigma))
    throw InputError("ProblemOptions.sigma", "expected a finite penalty factor >= 0, got " + num(options.sigma));
  joint_path_ = std::make_shared<const JointPath>(robot, path, q_seed, options.ik);
  const int n = robot.dof();
  quantities_ = robot.has_jerk_limit() ? 4 : 3;
  limits_.resize(quantities_ * n);
  if (quantities_ == 4)
    limits_ << robot.tau_max(), robot.qd_max(), robot.qdd_max(), robot.jerk_max();
  else
    limits_ << robot.tau_max(), robot.qd_max(), robot.qdd_max();
  const int np = (n + 3) / 4 * 4;
  const std::vector<JointPathNode>& nodes = joint_path_->nodes();
  if (quantities_ == 4) {
    kernel_jerk_.assign(nodes.size() * static_cast<size_t>(np), 0.0);
    for (size_t k = 0; k < nodes.size(); ++k)
      for (int i = 0; i < n; ++i) kernel_jerk_[k * np + static_cast<size_t>(i)] = nodes[k].dddq(i);
  }
  kernel_table_.assign(nodes.size() * 5 * static_cast<size_t>(np), 0.0);
  for (size_t k = 0; k < nodes.size(); ++k) {
    const VectorX* parts[5] = {&nodes[k].dq, &nodes[k].ddq, &nodes[k].a, &nodes[k].b, &nodes[k].c};
    for (int g = 0; g < 5; ++g)
      for (int i = 0; i < n; ++i) kernel_table_[(k * 5 + static_cast<size_t>(g)) * np + static_cast<size_t>(i)] = (*parts[g])(i);
  }
  kernel_mu_.assign(static_cast<size_t>(np), 0.0);
  for (int i = 0; i < n; ++i) kernel_mu_[static_cast<size_t>(i)] = robot.viscous()(i);
}

double Problem::penalty(const VectorX& h, const VectorX& W, double sigma) {
  if (h.size() != W.size())
    throw std::invalid_argument("penalty: h and W expected the same size, got " + std::to_string(h.size()) + " and " +
                                std::to_string(W.size()));
  return sigma * W.dot(h.cwiseMax(0.0));
}

namespace {

// Column-wise maxima and minima of `count` rows of C values, per block of kBlock rows.
void block_stats(const double* rows, int count, int C, double* bmax, double* bmin) {
  for (int b0 = 0, blk = 0; b0 < count; b0 += detail::kBlock, ++blk) {
    double* mx = bmax + static_cast<size_t>(blk) * C;
    double* mn = bmin + static_cast<size_t>(blk) * C;
    for (int c = 0; c < C; ++c) {
      mx[c] = 0.0;
      mn[c] = std::numeric_limits<double>::infinity();
    }
    for (int j = b0; j < std::min(count, b0 + detail::kBlock); ++j)
      for (int c = 0; c < C; ++c) {
        mx[c] = std::max(mx[c], rows[static_cast<size_t>(j) * C + c]);
        mn[c] = std::min(mn[c], rows[static_cast<size_t>(j) * C + c]);
      }
  }
}

int blocks_of(int count) { return (count + detail::kBlock - 1) / detail::kBlock; }

double sample_time(const Piece& pc, int j) {
  return j == pc.intervals ? pc.t1 : pc.t0 + j * ((pc.t1 - pc.t0) / pc.intervals);
}

}  // namespace

void Problem::evaluate(double t_f, double t_u, double t_a, Mode mode, EvalWorkspace& wsp, Evaluation& out,
                       int samples, int threads) const {
  EvalWorkspace::Impl& ws = *wsp.impl_;
  if (ws.problem != this) throw std::invalid_argument("evaluate: the EvalWorkspace belongs to another Problem");
  if (samples < 0 || samples > 20000000)
    throw InputError("evaluate.samples", "expected 0 (use options.samples) ... 2e7, got " + std::to_string(samples));
  if (threads < 1 || threads > 1024)
    throw InputError("evaluate.threads", "expected 1 ... 1024, got " + std::to_string(threads));
  const int K = samples > 0 ? std::max(samples, 16) : options_.samples;
  const Profile prof(t_f, t_u, t_a, path_length());
  build_pieces(prof, path(), K, ws);
  const int n = ws.n, np = ws.np, Q = quantities_, C = Q * np;
  const bool jerk = Q == 4;
  // Sample and block offsets of each piece; the buffers only grow (no allocation once sized).
  int total = 0, blocks = 0;
  for (Piece& pc : ws.pieces) {
    pc.first = total;
    pc.first_block = blocks;
    total += pc.intervals + 1;
    blocks += blocks_of(pc.intervals + 1);
  }
  auto fit = [](auto& v, size_t size) {
    if (v.size() < size) v.resize(size + size / 4);
  };
  fit(ws.s, static_cast<size_t>(total));
  fit(ws.sd, static_cast<size_t>(total));
  fit(ws.sdd, static_cast<size_t>(total));
  if (jerk) fit(ws.sddd, static_cast<size_t>(total));
  fit(ws.values, static_cast<size_t>(total) * C);
  fit(ws.block_max, static_cast<size_t>(blocks) * C);
  fit(ws.block_min, static_cast<size_t>(blocks) * C);
  fit(ws.block_piece, static_cast<size_t>(blocks));
  for (const Piece& pc : ws.pieces)
    for (int b = 0; b < blocks_of(pc.intervals + 1); ++b)
      ws.block_piece[static_cast<size_t>(pc.first_block + b)] = static_cast<int>(&pc - ws.pieces.data());

  out.t_f = t_f;
  out.t_u = t_u;
  out.t_a = t_a;
  out.t_b = prof.t_b();
  out.sdd_max = prof.sdd_max();
  out.sd_max = prof.sd_max();
  out.mode = mode;
  out.max_abs.setZero(Q, n);
  out.at_t.setZero(Q, n);
  out.at_s.setZero(Q, n);
  out.at_segment.setZero(Q, n);

  // 1. The sweep: |tau|, |qd|, |qdd| (, |qddd|) at every sample, block statistics and the Simpson sum of
  // tau^T tau.
  double Je = 0.0;
  if (mode == Mode::structured) {
    for (const Piece& pc : ws.pieces) {
      const size_t f = static_cast<size_t>(pc.first);
      if (jerk)
        prof.sample_phase(pc.phase, pc.t0, pc.t1, pc.intervals, &ws.s[f], &ws.sd[f], &ws.sdd[f], &ws.sddd[f]);
      else
        prof.sample_phase(pc.phase, pc.t0, pc.t1, pc.intervals, &ws.s[f], &ws.sd[f], &ws.sdd[f]);
      detail::KernelPiece kp;
      kp.s = &ws.s[f];
      kp.sd = &ws.sd[f];
      kp.sdd = &ws.sdd[f];
      if (jerk) kp.sddd = &ws.sddd[f];
      kp.count = pc.intervals + 1;
      kp.h = (pc.t1 - pc.t0) / pc.intervals;
      const size_t seg = static_cast<size_t>(pc.segment);
      detail::KernelSegment ks;
      ks.rows = &kernel_table_[static_cast<size_t>(joint_path_->segment_offsets()[seg]) * 5 * np];
      ks.s0 = path().boundaries()[seg];
      ks.inv_h = 1.0 / joint_path_->spacing(pc.segment);
      ks.intervals = joint_path_->segment_offsets()[seg + 1] - joint_path_->segment_offsets()[seg] - 1;
      if (jerk) ks.jerk_rows = &kernel_jerk_[static_cast<size_t>(joint_path_->segment_offsets()[seg]) * np];
      Je += detail::sweep_piece(np, ks, kernel_mu_.data(), kp, &ws.values[f * C],
                                &ws.block_max[static_cast<size_t>(pc.first_block) * C],
                                &ws.block_min[static_cast<size_t>(pc.first_block) * C]);
    }
  } else {
    // Direct mode: chunks of kChunk samples, each started from the nearest grid node and then
    // warm-started sample to sample, shared out over the threads. Per-chunk sums are added
    // in chunk order, so the result does not depend on the thread count.
    constexpr int kChunk = 256;
    struct Chunk {
      int piece, j0, j1;
      double Je;
    };
    std::vector<Chunk> chunks;
    for (const Piece& pc : ws.pieces)
      for (int j0 = 0; j0 <= pc.intervals; j0 += kChunk)
        chunks.push_back(Chunk{static_cast<int>(&pc - ws.pieces.data()), j0, std::min(pc.intervals + 1, j0 + kChunk), 0.0});
    const int workers = std::max(1, std::min(threads, static_cast<int>(chunks.size())));
    // The pool shares the chunks out and rethrows the error of the earliest failing chunk, whatever
    // the thread count; worker 0 (the caller) uses ws, the others a workspace of their own.
    std::vector<std::unique_ptr<EvalWorkspace>> extra;
    for (int k = 1; k < workers; ++k) extra.push_back(std::make_unique<EvalWorkspace>(*this));
    auto body = [&](int c, int worker) {
      EvalWorkspace::Impl& w = worker == 0 ? ws : *extra[static_cast<size_t>(worker - 1)]->impl_;
      Chunk& ch = chunks[static_cast<size_t>(c)];
      const Piece& pc = ws.pieces[static_cast<size_t>(ch.piece)];
      const double h = (pc.t1 - pc.t0) / pc.intervals;
      w.have_q = false;
      for (int j = ch.j0; j < ch.j1; ++j) {
        const ProfileState st = compute_sample(*this, mode, w, prof, sample_time(pc, j), pc.phase, pc.segment, false);
        const size_t k = static_cast<size_t>(pc.first + j);
        ws.s[k] = st.s;
        double* row = &ws.values[k * C];
        std::fill(row, row + C, 0.0);
        for (int i = 0; i < n; ++i) {
          row[i] = std::abs(w.tau(i));
          row[np + i] = std::abs(w.qd(i));
          row[2 * np + i] = std::abs(w.qdd(i));
        }
        if (jerk) {
          jerk_sample(*this, w, st, pc.segment);
          for (int i = 0; i < n; ++i) row[3 * np + i] = std::abs(w.qddd(i));
        }
        const double wgt = (j == 0 || j == pc.intervals) ? h / 3.0 : (j % 2 ? 4.0 * h / 3.0 : 2.0 * h / 3.0);
        ch.Je += wgt * w.tau.squaredNorm();
      }
    };
    detail::ThreadPool pool(workers);
    pool.run(static_cast<int>(chunks.size()), body);
    for (const Chunk& ch : chunks) Je += ch.Je;
    for (const Piece& pc : ws.pieces)
      block_stats(&ws.values[static_cast<size_t>(pc.first) * C], pc.intervals + 1, C,
                  &ws.block_max[static_cast<size_t>(pc.first_block) * C],
                  &ws.block_min[static_cast<size_t>(pc.first_block) * C]);
  }

  // 2. The sampled maxima: the first block holding each column's maximum, then its first sample.
  fit(ws.col_max, static_cast<size_t>(C));
  fit(ws.col_block, static_cast<size_t>(C));
  detail::column_maxima(blocks, C, ws.block_max.data(), ws.col_max.data(), ws.col_block.data());
  for (int r = 0; r < Q; ++r)
    for (int i = 0; i < n; ++i) {
      const int c = r * np + i;
      const int best = static_cast<int>(ws.col_block[static_cast<size_t>(c)]);
      const Piece& pc = ws.pieces[static_cast<size_t>(ws.block_piece[static_cast<size_t>(best)])];
      const double M = ws.block_max[static_cast<size_t>(best) * C + c];
      int j = (best - pc.first_block) * detail::kBlock;
      while (j < pc.intervals && ws.values[static_cast<size_t>(pc.first + j) * C + c] < M) ++j;
      out.max_abs(r, i) = M;
      out.at_t(r, i) = sample_time(pc, j);
      out.at_s(r, i) = ws.s[static_cast<size_t>(pc.first + j)];
      out.at_segment(r, i) = pc.segment;
    }

  // 3. Peaks between samples. A local maximum of the samples (y0 <= y1 >= y2), or a peak inside the
  // first or last interval of a piece (just after a switching time, where no sample is a local
  // maximum: the off-centre vertex counts), is bracketed by three samples; the parabola through them
  // estimates it. The estimate exceeds the highest of the three samples by at most half their spread,
  // so only blocks with max + (max - min)/2 above the threshold are searched. The kBrackets highest
  // estimates within 1e-3 of the maximum are located by successive parabolic interpolation (three
  // evaluations at most; the error falls from O(h^3) to round-off for a smooth peak). Every maximum
  // remains a value the trajectory takes at an evaluated time.
  auto update_max = [&](double t, double s, int segment) {
    const VectorX* v[4] = {&ws.tau, &ws.qd, &ws.qdd, &ws.qddd};
    for (int r = 0; r < Q; ++r)
      for (int i = 0; i < n; ++i) {
        const double y = std::abs((*v[r])(i));
        if (y > out.max_abs(r, i)) {
          out.max_abs(r, i) = y;
          out.at_t(r, i) = t;
          out.at_s(r, i) = s;
          out.at_segment(r, i) = segment;
        }
      }
  };
  ws.have_q = false;  // direct mode: warm-start these IK solves from the nearest grid node
  const double eps_t = 1e-12 * t_f;
  bool have_reach = false;  // ws.reach computed (step 3 needs it only when some quantity is refined)
  for (int r = 0; r < Q; ++r)
    for (int i = 0; i < n; ++i) {
      const int c = r * np + i;
      const double lim = limits_(r * n + i);
      const double floor = 1e-9 * (std::isfinite(lim) ? lim : 1.0);
      const double M0 = out.max_abs(r, i);
      // A quantity at round-off level (a joint that does not move) is not worth locating; with a
      // refinement ratio set, neither is one that cannot come near its limit.
      if (M0 < floor || (ws.refine_ratio > 0.0 && !(M0 >= ws.refine_ratio * lim))) continue;
      const double thr = (1.0 - 1e-3) * M0;
      ws.brackets.assign(kBrackets, Bracket{});  // capacity kept: no allocation after the first call
      if (!have_reach) {  // once per evaluation, for every column at once
        fit(ws.reach, static_cast<size_t>(blocks) * C);
        detail::block_reach(blocks, C, ws.block_max.data(), ws.block_min.data(), ws.block_piece.data(),
                            ws.reach.data());
        have_reach = true;
      }
      for (int b = 0; b < blocks; ++b) {
        if (!(ws.reach[static_cast<size_t>(b) * C + c] > thr)) continue;
        const int p = ws.block_piece[static_cast<size_t>(b)];
        const Piece& pc = ws.pieces[static_cast<size_t>(p)];
        const int j_begin = std::max(1, (b - pc.first_block) * detail::kBlock);
        const int j_end = std::min(pc.intervals, (b - pc.first_block + 1) * detail::kBlock);  // middle samples
        const double* col = &ws.values[static_cast<size_t>(pc.first) * C + c];
        for (int jm = j_begin; jm < j_end; ++jm) {
          const double y0 = col[static_cast<size_t>(jm - 1) * C], y1 = col[static_cast<size_t>(jm) * C],
                       y2 = col[static_cast<size_t>(jm + 1) * C];
          // Inside a piece only a local maximum of the samples brackets a peak (the cheap test that
          // rejects almost every sample); the first and last triples also take an off-centre vertex.
          if ((y1 < y0 || y1 < y2) && jm != 1 && jm != pc.intervals - 1) continue;
          const double cc = y0 - 2.0 * y1 + y2;
          if (!(cc < 0.0)) continue;
          // Vertex at (y0 - y2) / (2c) intervals from the middle sample; with c < 0 it lies at or right
          // of the first sample iff y0 - y2 <= -2c, at or left of the last one iff y2 - y0 <= -2c.
          const bool centred = y1 >= y0 && y1 >= y2;
          const bool first = jm == 1 && y0 >= y1 && y0 - y2 <= -2.0 * cc;
          const bool last = jm == pc.intervals - 1 && y2 >= y1 && y2 - y0 <= -2.0 * cc;
          if (!(centred || first || last)) continue;
          const double peak = y1 - (y2 - y0) * (y2 - y0) / (8.0 * cc);
          if (!(peak > thr)) continue;
          Bracket* slot = &ws.brackets[0];  // the lowest of the kept peaks makes room
          for (int q = 1; q < kBrackets; ++q)
            if (ws.brackets[static_cast<size_t>(q)].estimate < slot->estimate) slot = &ws.brackets[static_cast<size_t>(q)];
          if (!(peak > slot->estimate)) continue;
          slot->estimate = peak;
          for (int a = 0; a < 3; ++a) {
            slot->t[a] = sample_time(pc, jm - 1 + a);
            slot->y[a] = col[static_cast<size_t>(jm - 1 + a) * C];
          }
          slot->piece = p;
        }
      }
      for (Bracket& bk : ws.brackets) {
        if (bk.piece < 0 || !(bk.estimate > (1.0 - 1e-3) * out.max_abs(r, i))) continue;
        const Piece& pc = ws.pieces[static_cast<size_t>(bk.piece)];
        for (int it = 0; it < 3; ++it) {
          const double d10 = bk.t[1] - bk.t[0], d12 = bk.t[1] - bk.t[2];
          const double num = d10 * d10 * (bk.y[1] - bk.y[2]) - d12 * d12 * (bk.y[1] - bk.y[0]);
          const double den = d10 * (bk.y[1] - bk.y[2]) - d12 * (bk.y[1] - bk.y[0]);
          if (!(std::abs(den) > 0.0)) break;
          const double tv = std::clamp(bk.t[1] - 0.5 * num / den, pc.t0, pc.t1);
          if (!std::isfinite(tv) || std::abs(tv - bk.t[0]) < eps_t || std::abs(tv - bk.t[1]) < eps_t ||
              std::abs(tv - bk.t[2]) < eps_t)
            break;
          double yv;
          if (mode == Mode::structured && r < 3) {
            // Only the quantity being located: its joint's 2-4 coefficients from the kernel's node
            // table (the formula of JointPath::interpolate), not all 5 n.
            const ProfileState st = prof.at_phase(pc.phase, tv);
            const size_t seg = static_cast<size_t>(pc.segment);
            const int first = joint_path_->segment_offsets()[seg];
            const int m = joint_path_->segment_offsets()[seg + 1] - first - 1;
            const double x = std::clamp((st.s - path().boundaries()[seg]) / joint_path_->spacing(pc.segment), 0.0,
                                        static_cast<double>(m));
            double w[4];
            const int j0 = detail::cubic_stencil(x, m, w);
            const double* row = &kernel_table_[static_cast<size_t>(first + j0) * 5 * np + static_cast<size_t>(i)];
            auto coef = [&](int g) {
              double v = 0.0;
              for (int k = 0; k < 4; ++k) v += w[k] * row[static_cast<size_t>(k * 5 + g) * np];
              return v;
            };
            const double g1 = coef(0);
            if (r == Quantity::qd) {
              yv = std::abs(g1 * st.sd);
            } else if (r == Quantity::qdd) {
              yv = std::abs(coef(1) * st.sd * st.sd + g1 * st.sdd);
            } else {
              yv = std::abs(coef(2) * st.sdd + coef(3) * st.sd * st.sd + coef(4) + ws.mu(i) * g1 * st.sd);
            }
            if (yv > out.max_abs(r, i)) {
              out.max_abs(r, i) = yv;
              out.at_t(r, i) = tv;
              out.at_s(r, i) = st.s;
              out.at_segment(r, i) = pc.segment;
            }
          } else {
            ws.have_q = false;  // direct mode: each refinement starts from the nearest grid node
            const ProfileState st = compute_sample(*this, mode, ws, prof, tv, pc.phase, pc.segment, /*need_q=*/false);
            if (jerk) jerk_sample(*this, ws, st, pc.segment);
            update_max(tv, st.s, pc.segment);
            const double* v[4] = {ws.tau.data(), ws.qd.data(), ws.qdd.data(), ws.qddd.data()};
            yv = std::abs(v[r][i]);
          }
          const double best = *std::max_element(bk.y, bk.y + 3);
          // Keep the three highest points, in time order.
          const int worst = static_cast<int>(std::min_element(bk.y, bk.y + 3) - bk.y);
          if (yv <= bk.y[worst]) break;
          // Converged: the step gained less than 1e-11 relative (the next would gain far less).
          if (yv - best <= 1e-11 * yv) break;
          bk.t[worst] = tv;
          bk.y[worst] = yv;
          for (int a = 0; a < 2; ++a)
            for (int q = 0; q < 2 - a; ++q)
              if (bk.t[q] > bk.t[q + 1]) {
                std::swap(bk.t[q], bk.t[q + 1]);
                std::swap(bk.y[q], bk.y[q + 1]);
              }
        }
      }
    }
  const int count = total;
  out.samples = count;
  out.J_t = t_f;
  out.J_e = Je;
  out.J = options_.w1 * out.J_t + options_.w2 * out.J_e;
  out.h.resize(Q * n);
  out.ratio.resize(Q, n);
  double sum_p = 0.0, sum_p2 = 0.0, viol = 0.0;
  out.binding = Binding{};
  out.binding.ratio = -1.0;
  for (int r = 0; r < Q; ++r)
    for (int i = 0; i < n; ++i) {
      const double lim = limits_(r * n + i);
      const double h = out.max_abs(r, i) - lim;
      out.h(r * n + i) = h;
      out.ratio(r, i) = out.max_abs(r, i) / lim;
      if (h > 0) {
        sum_p += h;
        sum_p2 += h * h;
        viol += h / lim;
      }
      if (out.ratio(r, i) > out.binding.ratio) {
        out.binding = Binding{r, i, out.ratio(r, i), out.at_t(r, i), out.at_s(r, i), out.at_segment(r, i)};
      }
    }
  // Eq. (11) with W_k normalised over this evaluation alone: W_k = p_k / sum p.
  out.penalty = sum_p > 0 ? options_.sigma * sum_p2 / sum_p : 0.0;
  out.violation = viol;
  out.feasible = !(sum_p > 0);
  out.fitness = out.J + out.penalty;
  const JointPathDiagnostics& diag = joint_path_->diagnostics();
  out.min_sigma = diag.min_sigma;
  out.min_sigma_s = diag.min_sigma_s;
  out.min_sigma_segment = diag.min_sigma_segment;
  out.ill_conditioned_nodes = diag.ill_conditioned_nodes;
}

Evaluation Problem::evaluate(double t_f, double t_u, double t_a, Mode mode, int samples, int threads) const {
  EvalWorkspace ws(*this);
  Evaluation out;
  evaluate(t_f, t_u, t_a, mode, ws, out, samples, threads);
  return out;
}

namespace {

void fill_row(Trajectory& tr, Eigen::Index k, double t, const ProfileState& st, int seg,
              EvalWorkspace::Impl& ws, const Problem& problem) {
  const Path& path = problem.path();
  jerk_sample(problem, ws, st, seg);
  tr.qddd.row(k) = ws.qddd.transpose();
  tr.t(k) = t;
  tr.s(k) = st.s;
  tr.sd(k) = st.sd;
  tr.sdd(k) = st.sdd;
  tr.sddd(k) = st.sddd;
  tr.segment(k) = seg;
  tr.q.row(k) = ws.q.transpose();
  tr.qd.row(k) = ws.qd.transpose();
  tr.qdd.row(k) = ws.qdd.transpose();
  tr.tau.row(k) = ws.tau.transpose();
  Pose P;
  Matrix6X J(6, ws.n);
  ws.solver.fk_jacobian(ws.q, P, J);
  tr.tool_position.row(k) = P.p.transpose();
  tr.path_position.row(k) = path.eval_on(seg, st.s).point.p.transpose();
  tr.tool_speed(k) = (J.topRows<3>() * ws.qd).norm();
}

void resize(Trajectory& tr, Eigen::Index K, int n) {
  tr.t.resize(K);
  tr.s.resize(K);
  tr.sd.resize(K);
  tr.sdd.resize(K);
  tr.sddd.resize(K);
  tr.segment.resize(K);
  tr.q.resize(K, n);
  tr.qd.resize(K, n);
  tr.qdd.resize(K, n);
  tr.tau.resize(K, n);
  tr.qddd.resize(K, n);
  tr.tool_position.resize(K, 3);
  tr.path_position.resize(K, 3);
  tr.tool_speed.resize(K);
}

}  // namespace

Trajectory Problem::sample(double t_f, double t_u, double t_a, double dt, Mode mode) const {
  const Profile prof(t_f, t_u, t_a, path_length());
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("sample.dt", "expected > 0 s, got " + num(dt));
  const double steps = std::floor(t_f / dt * (1 + 1e-12));
  if (steps > 2e6)
    throw std::invalid_argument("sample: dt = " + num(dt) + " s gives " + num(steps + 1) + " samples over t_f = " + num(t_f) +
                                " s; expected at most 2e6 (use a larger dt)");
  const Eigen::Index last = static_cast<Eigen::Index>(steps);
  const bool add_end = t_f - last * dt > 1e-9 * t_f;
  const Eigen::Index K = last + 1 + (add_end ? 1 : 0);
  EvalWorkspace wsp(*this);
  EvalWorkspace::Impl& ws = *wsp.impl_;
  Trajectory tr;
  resize(tr, K, ws.n);
  for (Eigen::Index k = 0; k < K; ++k) {
    const double t = k <= last ? std::min(k * dt, t_f) : t_f;
    const int phase = prof.phase_index(t);
    const int seg = path().segment_index(prof.at_phase(phase, t).s);
    const ProfileState st = compute_sample(*this, mode, ws, prof, t, phase, seg);
    fill_row(tr, k, t, st, seg, ws, *this);
  }
  return tr;
}

Trajectory Problem::sample_quadrature(double t_f, double t_u, double t_a, Mode mode, int samples) const {
  const Profile prof(t_f, t_u, t_a, path_length());
  if (samples < 0 || samples > 2000000)
    throw InputError("sample_quadrature.samples", "expected 0 (use options.samples) ... 2e6, got " +
                                std::to_string(samples));
  EvalWorkspace wsp(*this);
  EvalWorkspace::Impl& ws = *wsp.impl_;
  build_pieces(prof, path(), samples > 0 ? std::max(samples, 16) : options_.samples, ws);
  Eigen::Index K = 0;
  for (const Piece& pc : ws.pieces) K += pc.intervals + 1;
  Trajectory tr;
  resize(tr, K, ws.n);
  Eigen::Index k = 0;
  sweep(*this, mode, ws, prof, /*need_q=*/true, [&](const Piece& pc, int, double, double t, const ProfileState& st,
                                                    double) {
    fill_row(tr, k++, t, st, pc.segment, ws, *this);
  });
  return tr;
}

}  // namespace tetraj
