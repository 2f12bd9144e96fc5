#include "tetraj/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "check.hpp"
#include "eval_detail.hpp"
#include "ik_detail.hpp"
#include "kernel_tables.hpp"
#include "structured_formula.hpp"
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

namespace {

using detail::expected;
using detail::kMessageDigits;
using detail::num;
using detail::require;

// The numbers of this file's messages: the option values and the s, t of a PathError.
constexpr int kDigits = detail::kOptionDigits;

}  // namespace

EvalWorkspace::Impl::Impl(const Problem& p)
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

EvalWorkspace::EvalWorkspace(const Problem& problem) : impl_(std::make_unique<Impl>(problem)) {}
EvalWorkspace::~EvalWorkspace() = default;
EvalWorkspace::EvalWorkspace(EvalWorkspace&&) noexcept = default;
EvalWorkspace& EvalWorkspace::operator=(EvalWorkspace&&) noexcept = default;

void EvalWorkspace::set_peak_refinement(double min_ratio) {
  require(min_ratio >= 0.0 && min_ratio <= 1.0, "EvalWorkspace.set_peak_refinement",
          [&] { return expected("a ratio in [0, 1]", num(min_ratio, kDigits)); });
  impl_->refine_ratio = min_ratio;
}
double EvalWorkspace::peak_refinement() const { return impl_->refine_ratio; }

namespace detail {

// Intervals of a ramp piece of the closed-form cruise, for `want` at the sample density: composite
// Gauss-Lobatto on a quarter as many samples, want / 16 panels of 4 (rounded up), at least 2. Against a
// dense reference its J_e errs less than Simpson on `want` (docs/performance.md, "The closed-form cruise"),
// at a quarter of the kernel's work.
namespace {
int lobatto_intervals(int want) { return 4 * std::max(2, (want + 15) / 16); }
}  // namespace

// Split [0, t_f] at the profile's switching times and at the times the path crosses a segment
// boundary; tau is smooth inside each piece (g'' jumps at segment boundaries), so composite Simpson
// (or Gauss-Lobatto) on each piece keeps its order: 4 (8).
void build_pieces(const Profile& prof, const Path& path, int samples, EvalWorkspace::Impl& ws,
                  bool whole_cruise) {
  // The breaks: the switching times (the segment goes on), the times of the segment boundaries (the next
  // segment from there), and with whole_cruise the cruise's end (its segment from there).
  std::vector<std::pair<double, int>>& br = ws.breaks;
  br.clear();
  for (double T : prof.switching_times()) br.emplace_back(T, -1);
  const std::vector<double>& bd = path.boundaries();  // bd[0] = 0 ... bd[segments] = s_e
  auto first_above = [&](double s) {
    return static_cast<int>(std::upper_bound(bd.begin() + 1, bd.end() - 1, s) - bd.begin());
  };
  // With whole_cruise only the ramps' boundaries: s < s(T_3) or s > s(T_4) (a binary search each side).
  const int n_seg = path.num_segments();
  const double T3 = prof.switching_times()[kCruisePhase], T4 = prof.switching_times()[kCruisePhase + 1];
  const int head =
      whole_cruise ? first_above(std::nextafter(prof.at_phase(kCruisePhase, T3).s, -1.0)) : n_seg;
  const int tail = whole_cruise ? first_above(prof.at_phase(kCruisePhase, T4).s) : n_seg;
  if (whole_cruise) br[kCruisePhase + 1].second = tail - 1;  // the segment that holds s(T_4)
  for (int k = 1; k < std::min(head, n_seg); ++k)
    br.emplace_back(prof.time_at(bd[static_cast<size_t>(k)]), k);
  for (int k = std::max(tail, head); k < n_seg; ++k)
    br.emplace_back(prof.time_at(bd[static_cast<size_t>(k)]), k);
  std::sort(br.begin(), br.end());  // at equal times a boundary (k >= 0) after a switching time (-1)
  const double t_f = prof.t_f();
  const double eps = 1e-12 * t_f;
  ws.pieces.clear();
  double prev = 0.0;
  int segment = 0;  // s(0) = 0
  for (const auto& [b, from] : br) {
    if (b - prev > eps) {  // (a shorter piece joins the next one)
      // Built in place: a copy on the stack, read back by wider loads than the stores that built it,
      // stalled on store forwarding (~1 % of a swarm evaluation).
      detail::Piece& pc = ws.pieces.emplace_back();
      pc.t0 = prev;
      pc.t1 = b;
      pc.phase = prof.phase_index(0.5 * (prev + b));
      pc.segment = segment;  // the closed cruise's: where it starts (cruise_range() finds both ends)
      const int want = static_cast<int>(std::ceil(samples * (b - prev) / t_f - 1e-9));
      pc.lobatto = whole_cruise && pc.phase != kCruisePhase;
      pc.intervals = pc.lobatto ? lobatto_intervals(want) : std::max(2, want + (want % 2));
      prev = b;
    }
    if (from >= 0) segment = from;
  }
}

namespace {

// Structured mode: q, g', g'', a, b, c interpolated on the grid, the formulas of structured_formula.hpp.
void structured_sample(const Problem& P, EvalWorkspace::Impl& ws, const ProfileState& st, int segment,
                       bool need_q) {
  const int n = ws.n;
  const double sd = st.sd, sdd = st.sdd, sd2 = sd * sd;
  double* b = ws.buf.data();
  P.joint_path().interpolate(segment, st.s, b, need_q ? 0 : 1);
  if (need_q)
    for (int i = 0; i < n; ++i) ws.q(i) = b[i];
  for (int i = 0; i < n; ++i) {
    const double g1 = b[n + i], g2 = b[2 * n + i];
    ws.qd(i) = joint_speed(g1, sd);
    ws.qdd(i) = joint_acceleration(g1, g2, sd2, sdd);
    ws.tau(i) = joint_torque(b[3 * n + i], b[4 * n + i], b[5 * n + i], ws.mu(i), ws.qd(i), sd2, sdd);
  }
}

// Warm start: the previous sample's solution moved along its Taylor polynomial q + g' ds + g'' ds^2/2
// when it is near (within a few grid nodes), else the nearest grid node, which holds the branch of the
// path. The IK refines ws.q in place.
void warm_start(const Problem& P, EvalWorkspace::Impl& ws, double s, int segment) {
  if (ws.have_q && !(std::abs(s - ws.s_prev) <= 4.0 * P.options().ik.ds)) ws.have_q = false;
  if (ws.have_q) {
    const double ds = s - ws.s_prev;
    ws.q += ws.g1 * ds + ws.g2 * (0.5 * ds * ds);
  } else {
    ws.q = P.joint_path().nearest_q(segment, s);
  }
}

// The IK of one direct sample into ws.q (and its last Jacobian into ws.J), or a PathError at s, t.
// The prediction is often already within the IK tolerance; aim 100x below it so that q(t) is smooth
// to well below the tolerance, and accept what meets the tolerance itself. The prediction's error is
// O(ds^3) (a median residual of 3e-9 on the paper's path, 1e-6 with the tangent alone), so one Newton
// step (quadratic convergence) usually reaches the aim: two FK per sample, the second giving the J
// of the derivatives (three with the tangent alone).
void solve_direct_ik(const Problem& P, EvalWorkspace::Impl& ws, const PathSample& ps, double t, int segment) {
  const IkOptions& ik = P.options().ik;
  const Pose target{ps.orientation.R, ps.point.p};
  warm_start(P, ws, ps.s, segment);
  const double aim = ik.tolerance * 1e-2;
  detail::IkStatus solved = detail::refine_ik(ws.solver, target, ws.q, ik, aim, ws.J);
  if (!(solved.residual <= ik.tolerance) && ws.have_q) {  // (from the node again would fail again)
    ws.q = P.joint_path().nearest_q(segment, ps.s);
    solved = detail::refine_ik(ws.solver, target, ws.q, ik, aim, ws.J);
  }
  if (!(solved.residual <= ik.tolerance)) {
    ws.have_q = false;  // ws.q holds the failed iterate
    throw PathError("IK failed at s=" + num(ps.s, kDigits) + " m (segment " + std::to_string(segment + 1) +
                        ", t=" + num(t, kDigits) + " s): residual " + num(solved.residual, kDigits),
                    ps.s, segment);
  }
  ws.have_q = true;
}

// Direct mode: the IK at the sample, the joint rates from its Jacobian, RNEA plus viscous friction.
void direct_sample(const Problem& P, EvalWorkspace::Impl& ws, const ProfileState& st, double t, int segment) {
  const PathSample ps = P.path().eval_on(segment, st.s);
  solve_direct_ik(P, ws, ps, t, segment);
  // The grid already vetted the Jacobian's conditioning; no SVD per sample. J is the IK's last one.
  const detail::Lu6 lu(ws.J);
  Vector6 dq, ddq;
  detail::joint_rates_at(ws.J, lu, ps, dq, ddq);
  ws.g1 = dq;
  ws.g2 = ddq;
  ws.s_prev = st.s;
  ws.qd = dq * st.sd;
  ws.qdd = ddq * (st.sd * st.sd) + dq * st.sdd;
  ws.solver.rnea(ws.q, ws.qd, ws.qdd, ws.tau);
  ws.tau += ws.mu.cwiseProduct(ws.qd);
}

}  // namespace

ProfileState compute_sample(const Problem& P, Mode mode, EvalWorkspace::Impl& ws, const Profile& prof,
                            double t, int phase, int segment, bool need_q) {
  const ProfileState st = prof.at_phase(phase, t);
  if (mode == Mode::structured)
    structured_sample(P, ws, st, segment, need_q);
  else if (P.joint_path().redundant())
    redundant_direct_sample(P, ws, st, segment);
  else
    direct_sample(P, ws, st, t, segment);
  return st;
}

// Direct mode has no g''' of its own: the grid's serves both modes.
void jerk_sample(const Problem& P, EvalWorkspace::Impl& ws, const ProfileState& st, int segment) {
  const int n = ws.n;
  double* b = ws.jbuf.data();
  P.joint_path().interpolate_jerk(segment, st.s, b);
  const double sd = st.sd, sd3 = sd * sd * sd, sdsdd3 = 3.0 * sd * st.sdd;
  for (int i = 0; i < n; ++i) ws.qddd(i) = joint_jerk(b[i], b[n + i], b[2 * n + i], sd3, sdsdd3, st.sddd);
}

}  // namespace detail

namespace {

void validate_options(const ProblemOptions& o) {
  require(o.samples >= 16 && o.samples <= kMaxQuadratureSamples, "ProblemOptions.samples", [&] {
    return expected("16 ... " + format_count(kMaxQuadratureSamples) + " quadrature intervals",
                    std::to_string(o.samples));
  });
  require(o.w1 >= 0 && std::isfinite(o.w1), "ProblemOptions.w1",
          [&] { return expected("a finite weight >= 0", num(o.w1, kDigits)); });
  require(o.w2 >= 0 && std::isfinite(o.w2), "ProblemOptions.w2",
          [&] { return expected("a finite weight >= 0", num(o.w2, kDigits)); });
  require(o.sigma >= 0 && std::isfinite(o.sigma), "ProblemOptions.sigma",
          [&] { return expected("a finite penalty factor >= 0", num(o.sigma, kDigits)); });
  check_named(o.cruise, "ProblemOptions.cruise");
}

// The joint path from the seed, or (empty seed) on the branch choose_ik_branch keeps, its choice in
// `branch`.
std::shared_ptr<const JointPath> solve_joint_path(const RobotModel& robot, const Path& path,
                                                  const VectorX& q_seed, const IkOptions& ik,
                                                  std::unique_ptr<detail::ThreadPool>& pool,
                                                  std::shared_ptr<const BranchChoice>& branch) {
  if (q_seed.size() == 0) {
    std::shared_ptr<const JointPath> chosen;
    branch = std::make_shared<const BranchChoice>(choose_ik_branch(robot, path, ik, pool, chosen));
    return chosen;
  }
  require(ik.branch == IkBranch::automatic, "IkOptions.branch", [&] {
    return expected("\"auto\" with a seed given (the seed selects the branch; remove one)",
                    std::string("\"") + to_string(ik.branch) + "\"");
  });
  return std::make_shared<const JointPath>(robot, path, q_seed, ik, pool);
}

}  // namespace

Problem::Problem(const RobotModel& robot, const Path& path, const VectorX& q_seed,
                 const ProblemOptions& options)
    : options_(options) {
  validate_options(options);
  std::unique_ptr<detail::ThreadPool> pool;  // the grid's workers, for the tables below too
  joint_path_ = solve_joint_path(robot, path, q_seed, options.ik, pool, branch_);
  const int n = robot.dof();
  quantities_ = robot.has_jerk_limit() ? 4 : 3;
  limits_.resize(quantities_ * n);
  if (quantities_ == 4)
    limits_ << robot.tau_max(), robot.qd_max(), robot.qdd_max(), robot.jerk_max();
  else
    limits_ << robot.tau_max(), robot.qd_max(), robot.qdd_max();
  kernel_ = detail::build_kernel_tables(*joint_path_, quantities_ == 4,
                                        options.cruise == CruiseMode::closed_form, *pool);
}

double Problem::penalty(const VectorX& h, const VectorX& W, double sigma) {
  if (h.size() != W.size())
    throw std::invalid_argument("penalty: h and W expected the same size, got " + std::to_string(h.size()) +
                                " and " + std::to_string(W.size()));
  return sigma * W.dot(h.cwiseMax(0.0));
}

namespace {

void fill_row(Trajectory& tr, Eigen::Index k, double t, const ProfileState& st, int seg,
              EvalWorkspace::Impl& ws, const Problem& problem) {
  const Path& path = problem.path();
  detail::jerk_sample(problem, ws, st, seg);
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

double trajectory_samples(double t_f, double dt, const std::string& field, int limit) {
  require(dt > 0 && std::isfinite(dt), field,
          [&] { return expected("a time step > 0 s", num(dt, kDigits)); });
  // t_k = k dt up to t_f, plus t_f when it is not on that grid: the samples of Problem::sample
  const double steps = std::floor(t_f / dt * (1 + 1e-12));
  const double count = steps + 1 + (t_f - steps * dt > 1e-9 * t_f ? 1 : 0);
  require(count <= limit, field, [&] {
    // the smallest step allowed puts t_f on the grid, the last of the samples; the bounds quoted are
    // 1e-9 inside it and printed with 10 digits, so that the step and rate quoted are allowed
    const double dt_min = t_f / (limit - 1);
    const int d = kMessageDigits;
    return expected("a time step giving at most " + format_count(limit) + " samples over t_f = " +
                        num(t_f, d) + " s (dt >= " + num(dt_min * (1 + 1e-9), kDigits) +
                        " s, a rate <= " + num(1.0 / dt_min * (1 - 1e-9), kDigits) + " Hz)",
                    "dt = " + num(dt, d) + " s (" + num(count, d) + " samples)");
  });
  return count;
}

Trajectory Problem::sample(double t_f, double t_u, double t_a, double dt, Mode mode) const {
  const Profile prof(t_f, t_u, t_a, path_length());  // x first, then dt (the order of the checks)
  trajectory_samples(t_f, dt);
  TrajectorySampler sampler(*this, t_f, t_u, t_a, dt, mode);
  return sampler.next(sampler.samples());
}

TrajectorySampler::TrajectorySampler(const Problem& problem, double t_f, double t_u, double t_a, double dt,
                                     Mode mode)
    : problem_(problem), profile_(t_f, t_u, t_a, problem.path_length()), dt_(dt), mode_(mode), ws_(problem) {
  trajectory_samples(t_f, dt, "sample.dt", kMaxExportSamples);
  last_ = static_cast<Eigen::Index>(std::floor(t_f / dt * (1 + 1e-12)));
  const bool add_end = t_f - last_ * dt > 1e-9 * t_f;
  samples_ = last_ + 1 + (add_end ? 1 : 0);
}

Trajectory TrajectorySampler::next(Eigen::Index count) {
  require(count >= 1, "TrajectorySampler.count",
          [&] { return expected("a block of >= 1 samples", std::to_string(count)); });
  const Eigen::Index K = std::min(count, samples_ - next_);
  EvalWorkspace::Impl& ws = *ws_.impl_;
  const Profile& prof = profile_;
  const double t_f = prof.t_f();
  Trajectory tr;
  resize(tr, K, ws.n);
  for (Eigen::Index r = 0; r < K; ++r, ++next_) {
    check_interrupt();
    const Eigen::Index k = next_;
    const double t = k <= last_ ? std::min(k * dt_, t_f) : t_f;
    const int phase = prof.phase_index(t);
    const int seg = problem_.path().segment_index(prof.at_phase(phase, t).s);
    const ProfileState st = detail::compute_sample(problem_, mode_, ws, prof, t, phase, seg);
    fill_row(tr, r, t, st, seg, ws, problem_);
  }
  return tr;
}

Trajectory Problem::sample_quadrature(double t_f, double t_u, double t_a, Mode mode, int samples) const {
  const Profile prof(t_f, t_u, t_a, path_length());
  require(samples >= 0 && samples <= kMaxTrajectorySamples, "sample_quadrature.samples", [&] {
    return expected("0 (use options.samples) ... " + format_count(kMaxTrajectorySamples),
                    std::to_string(samples));
  });
  EvalWorkspace wsp(*this);
  EvalWorkspace::Impl& ws = *wsp.impl_;
  detail::build_pieces(prof, path(), samples > 0 ? std::max(samples, 16) : options_.samples, ws);
  Eigen::Index K = 0;
  for (const detail::Piece& pc : ws.pieces) K += pc.intervals + 1;
  Trajectory tr;
  resize(tr, K, ws.n);
  Eigen::Index k = 0;
  ws.have_q = false;
  for (const detail::Piece& pc : ws.pieces)
    for (int j = 0; j <= pc.intervals; ++j) {
      check_interrupt();
      const double t = detail::sample_time(pc, j);
      const ProfileState st = detail::compute_sample(*this, mode, ws, prof, t, pc.phase, pc.segment);
      fill_row(tr, k++, t, st, pc.segment, ws, *this);
    }
  return tr;
}

}  // namespace tetraj
