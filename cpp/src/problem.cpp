#include "tetraj/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ik_detail.hpp"

namespace tetraj {

const char* quantity_name(int q) {
  switch (q) {
    case Quantity::tau:
      return "tau";
    case Quantity::qd:
      return "qd";
    case Quantity::qdd:
      return "qdd";
    default:
      return "?";
  }
}

const char* to_string(Mode m) { return m == Mode::direct ? "direct" : "structured"; }

Mode mode_from_string(const std::string& name) {
  if (name == "direct") return Mode::direct;
  if (name == "structured") return Mode::structured;
  throw std::invalid_argument("mode: expected \"structured\" or \"direct\", got \"" + name + "\"");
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
        buf(static_cast<size_t>(6 * n)),
        q(n),
        qd(n),
        qdd(n),
        tau(n),
        mu(p.robot().viscous()) {
    breaks.reserve(64 + 2 * static_cast<size_t>(p.path().num_segments()));
    pieces.reserve(breaks.capacity());
  }
  const Problem* problem;
  RobotSolver solver;
  int n;
  std::vector<double> buf;
  VectorX q, qd, qdd, tau, mu;
  std::vector<double> breaks;
  std::vector<Piece> pieces;
  Eigen::Matrix<double, 3, Eigen::Dynamic> y0, y1;  // |value| at the two previous samples of the piece
  std::vector<Bracket> brackets;  // per (quantity, joint): the kBrackets highest peaks between samples
  bool have_q = false;  // direct mode: q holds a warm start for the next sample
};

EvalWorkspace::EvalWorkspace(const Problem& problem) : impl_(std::make_unique<Impl>(problem)) {}
EvalWorkspace::~EvalWorkspace() = default;
EvalWorkspace::EvalWorkspace(EvalWorkspace&&) noexcept = default;
EvalWorkspace& EvalWorkspace::operator=(EvalWorkspace&&) noexcept = default;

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
  const VectorX& seed = ws.have_q ? ws.q : P.joint_path().nearest_node(segment, st.s).q;
  IkResult ik = solve_ik(ws.solver, target, seed, P.options().ik);
  if (!ik.converged) ik = solve_ik(ws.solver, target, P.joint_path().nearest_node(segment, st.s).q, P.options().ik);
  if (!ik.converged)
    throw PathError("IK failed at s=" + num(ps.s) + " m (segment " + std::to_string(segment) + ", t=" + num(t) +
                        " s): residual " + num(ik.residual),
                    ps.s, segment);
  ws.q = ik.q;
  ws.have_q = true;
  // The grid already vetted the Jacobian's conditioning; no SVD per sample.
  const JointDerivatives d = joint_derivatives(ws.solver, ws.q, ps, /*with_sigma=*/false);
  ws.qd = d.dq * sd;
  ws.qdd = d.ddq * (sd * sd) + d.dq * sdd;
  ws.solver.rnea(ws.q, ws.qd, ws.qdd, ws.tau);
  ws.tau += ws.mu.cwiseProduct(ws.qd);
  return st;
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
    throw std::invalid_argument("ProblemOptions.samples: expected 16 ... 1e6 quadrature intervals, got " +
                                std::to_string(options.samples));
  if (!(options.w1 >= 0) || !std::isfinite(options.w1))
    throw std::invalid_argument("ProblemOptions.w1: expected a finite weight >= 0, got " + num(options.w1));
  if (!(options.w2 >= 0) || !std::isfinite(options.w2))
    throw std::invalid_argument("ProblemOptions.w2: expected a finite weight >= 0, got " + num(options.w2));
  if (!(options.sigma >= 0) || !std::isfinite(options.sigma))
    throw std::invalid_argument("ProblemOptions.sigma: expected a finite penalty factor >= 0, got " + num(options.sigma));
  joint_path_ = std::make_shared<const JointPath>(robot, path, q_seed, options.ik);
  const int n = robot.dof();
  limits_.resize(3 * n);
  limits_ << robot.tau_max(), robot.qd_max(), robot.qdd_max();
}

double Problem::penalty(const VectorX& h, const VectorX& W, double sigma) {
  if (h.size() != W.size())
    throw std::invalid_argument("penalty: h and W expected the same size, got " + std::to_string(h.size()) + " and " +
                                std::to_string(W.size()));
  return sigma * W.dot(h.cwiseMax(0.0));
}

void Problem::evaluate(double t_f, double t_u, double t_a, Mode mode, EvalWorkspace& wsp, Evaluation& out,
                       int samples) const {
  EvalWorkspace::Impl& ws = *wsp.impl_;
  if (ws.problem != this) throw std::invalid_argument("evaluate: the EvalWorkspace belongs to another Problem");
  if (samples < 0 || samples > 20000000)
    throw std::invalid_argument("evaluate: samples expected 0 (use options.samples) ... 2e7, got " + std::to_string(samples));
  const int K = samples > 0 ? std::max(samples, 16) : options_.samples;
  const Profile prof(t_f, t_u, t_a, path_length());
  build_pieces(prof, path(), K, ws);
  const int n = ws.n;
  out.t_f = t_f;
  out.t_u = t_u;
  out.t_a = t_a;
  out.t_b = prof.t_b();
  out.sdd_max = prof.sdd_max();
  out.sd_max = prof.sd_max();
  out.mode = mode;
  out.max_abs.setZero(3, n);
  out.at_t.setZero(3, n);
  out.at_s.setZero(3, n);
  out.at_segment.setZero(3, n);
  double Je = 0.0;
  int count = 0;
  ws.y0.resize(3, n);
  ws.y1.resize(3, n);
  ws.brackets.assign(static_cast<size_t>(3 * n * kBrackets), Bracket{});  // no allocation once sized
  // Every maximum is a value the trajectory actually takes at an evaluated time.
  auto update_max = [&](int r, int i, double y, double t, double s, int segment) {
    if (y > out.max_abs(r, i)) {
      out.max_abs(r, i) = y;
      out.at_t(r, i) = t;
      out.at_s(r, i) = s;
      out.at_segment(r, i) = segment;
    }
  };
  sweep(*this, mode, ws, prof, /*need_q=*/false, [&](const Piece& pc, int j, double h, double t,
                                                     const ProfileState& st, double w) {
    Je += w * ws.tau.squaredNorm();
    ++count;
    // A peak between samples: the parabola through the last three samples of this (smooth) piece
    // brackets it; it is located precisely after the sweep. A peak inside the first or last interval
    // of a piece (e.g. just after a switching time) has no sampled local maximum: there the
    // off-centre vertex counts.
    const VectorX* v[3] = {&ws.tau, &ws.qd, &ws.qdd};
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < n; ++i) {
        const double y2 = std::abs((*v[r])(i));
        update_max(r, i, y2, t, st.s, pc.segment);
        if (j >= 2) {
          const double y0 = ws.y0(r, i), y1 = ws.y1(r, i);
          const double c = y0 - 2.0 * y1 + y2;
          const bool centred = y1 >= y0 && y1 >= y2;
          // Vertex at (y0 - y2) / (2c) intervals from the middle sample; with c < 0 it lies at or right
          // of the first sample iff y0 - y2 <= -2c, at or left of the last one iff y2 - y0 <= -2c.
          const bool first = j == 2 && y0 >= y1 && y0 - y2 <= -2.0 * c;
          const bool last = j == pc.intervals && y2 >= y1 && y2 - y0 <= -2.0 * c;
          if (c < 0.0 && (centred || first || last)) {
            const double peak = y1 - (y2 - y0) * (y2 - y0) / (8.0 * c);
            Bracket* slots = &ws.brackets[static_cast<size_t>((r * n + i) * kBrackets)];
            Bracket* b = slots;  // the lowest of the kept peaks makes room
            // (A peak 1e-3 below the maximum so far cannot be the maximum.)
            if (peak > (1.0 - 1e-3) * out.max_abs(r, i))
              for (int q = 1; q < kBrackets; ++q)
                if (slots[q].estimate < b->estimate) b = slots + q;
            if (peak > b->estimate && peak > (1.0 - 1e-3) * out.max_abs(r, i)) {
              b->estimate = peak;
              b->t[0] = t - 2.0 * h;
              b->t[1] = t - h;
              b->t[2] = t;
              b->y[0] = y0;
              b->y[1] = y1;
              b->y[2] = y2;
              b->piece = static_cast<int>(&pc - ws.pieces.data());
            }
          }
        }
        ws.y0(r, i) = j >= 1 ? ws.y1(r, i) : y2;
        ws.y1(r, i) = y2;
      }
  });
  // Locate each bracketed peak that could raise its maximum by successive parabolic interpolation
  // (three evaluations at most; the error falls from O(h^3) to round-off for a smooth peak).
  ws.have_q = false;  // direct mode: warm-start these IK solves from the nearest grid node
  for (int k = 0; k < 3 * n * kBrackets; ++k) {
    Bracket& b = ws.brackets[static_cast<size_t>(k)];
    const int r = k / (n * kBrackets), i = (k / kBrackets) % n;
    // Peaks whose rough estimate is within 1e-3 of the maximum so far may be the true maximum; a
    // quantity at round-off level (a joint that does not move) is not worth locating.
    const double lim = limits_(r * n + i);
    const double floor = 1e-9 * (std::isfinite(lim) ? lim : 1.0);
    if (b.piece < 0 || !(b.estimate > (1.0 - 1e-3) * out.max_abs(r, i)) || out.max_abs(r, i) < floor) continue;
    const Piece& pc = ws.pieces[static_cast<size_t>(b.piece)];
    const double eps = 1e-12 * t_f;
    for (int it = 0; it < 3; ++it) {
      const double d10 = b.t[1] - b.t[0], d12 = b.t[1] - b.t[2];
      const double num = d10 * d10 * (b.y[1] - b.y[2]) - d12 * d12 * (b.y[1] - b.y[0]);
      const double den = d10 * (b.y[1] - b.y[2]) - d12 * (b.y[1] - b.y[0]);
      if (!(std::abs(den) > 0.0)) break;
      const double tv = std::clamp(b.t[1] - 0.5 * num / den, pc.t0, pc.t1);
      if (!std::isfinite(tv) || std::abs(tv - b.t[0]) < eps || std::abs(tv - b.t[1]) < eps ||
          std::abs(tv - b.t[2]) < eps)
        break;
      const ProfileState st = compute_sample(*this, mode, ws, prof, tv, pc.phase, pc.segment, /*need_q=*/false);
      const VectorX* v[3] = {&ws.tau, &ws.qd, &ws.qdd};
      for (int rr = 0; rr < 3; ++rr)
        for (int ii = 0; ii < n; ++ii) update_max(rr, ii, std::abs((*v[rr])(ii)), tv, st.s, pc.segment);
      const double yv = std::abs((*v[r])(i));
      // Keep the three highest points, in time order.
      const int worst = static_cast<int>(std::min_element(b.y, b.y + 3) - b.y);
      if (yv <= b.y[worst]) break;
      b.t[worst] = tv;
      b.y[worst] = yv;
      for (int a = 0; a < 2; ++a)
        for (int c = 0; c < 2 - a; ++c)
          if (b.t[c] > b.t[c + 1]) {
            std::swap(b.t[c], b.t[c + 1]);
            std::swap(b.y[c], b.y[c + 1]);
          }
    }
  }
  out.samples = count;
  out.J_t = t_f;
  out.J_e = Je;
  out.J = options_.w1 * out.J_t + options_.w2 * out.J_e;
  out.h.resize(3 * n);
  out.ratio.resize(3, n);
  double sum_p = 0.0, sum_p2 = 0.0, viol = 0.0;
  out.binding = Binding{};
  out.binding.ratio = -1.0;
  for (int r = 0; r < 3; ++r)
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

Evaluation Problem::evaluate(double t_f, double t_u, double t_a, Mode mode, int samples) const {
  EvalWorkspace ws(*this);
  Evaluation out;
  evaluate(t_f, t_u, t_a, mode, ws, out, samples);
  return out;
}

namespace {

void fill_row(Trajectory& tr, Eigen::Index k, double t, const ProfileState& st, int seg, EvalWorkspace::Impl& ws,
              const Path& path) {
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
  tr.tool_position.resize(K, 3);
  tr.path_position.resize(K, 3);
  tr.tool_speed.resize(K);
}

}  // namespace

Trajectory Problem::sample(double t_f, double t_u, double t_a, double dt, Mode mode) const {
  const Profile prof(t_f, t_u, t_a, path_length());
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("sample: dt expected > 0 s, got " + num(dt));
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
    fill_row(tr, k, t, st, seg, ws, path());
  }
  return tr;
}

Trajectory Problem::sample_quadrature(double t_f, double t_u, double t_a, Mode mode, int samples) const {
  const Profile prof(t_f, t_u, t_a, path_length());
  if (samples < 0 || samples > 2000000)
    throw std::invalid_argument("sample_quadrature: samples expected 0 (use options.samples) ... 2e6, got " +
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
    fill_row(tr, k++, t, st, pc.segment, ws, path());
  });
  return tr;
}

}  // namespace tetraj
