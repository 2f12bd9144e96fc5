/// @file timing.cpp
/// path_coefficients() and evaluate_timing(): the problem's structured dynamics along an arbitrary
/// timing given on an s-grid (e.g. TOPP-RA's time-optimal one).
#include "tetraj/timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "check.hpp"
#include "limit_tally.hpp"
#include "quadrature.hpp"
#include "structured_formula.hpp"

namespace tetraj {
namespace {

std::string num(double v) { return detail::num(v, detail::kTimingDigits); }

// The segment whose formulas apply at s from the given side.
int segment_at(const Path& path, double s, Side side) {
  int k = path.segment_index(s);
  if (side == Side::left && k > 0 && s <= path.boundaries()[static_cast<size_t>(k)]) --k;
  return k;
}

}  // namespace

PathCoefficients path_coefficients(const Problem& problem, const VectorX& s, Side side) {
  const int n = problem.robot().dof();
  const double s_e = problem.path_length();
  PathCoefficients out;
  const Eigen::Index N = s.size();
  out.s = s;
  out.segment.resize(N);
  for (RowMatrixX* m : {&out.q, &out.dq, &out.ddq, &out.a, &out.b, &out.c}) m->resize(N, n);
  std::vector<double> buf(static_cast<size_t>(6 * n));
  for (Eigen::Index k = 0; k < N; ++k) {
    if ((k & 255) == 0) check_interrupt();
    if (!std::isfinite(s[k]) || s[k] < 0.0 || s[k] > s_e) {
      throw InputError("path_coefficients", "s[" + std::to_string(k) + "] = " + num(s[k]) +
                                                ": expected 0 <= s <= s_e = " + num(s_e) + " m");
    }
    const int seg = segment_at(problem.path(), s[k], side);
    problem.joint_path().interpolate(seg, s[k], buf.data());
    out.segment[k] = seg;
    RowMatrixX* blocks[6] = {&out.q, &out.dq, &out.ddq, &out.a, &out.b, &out.c};
    for (int b = 0; b < 6; ++b)
      for (int i = 0; i < n; ++i) (*blocks[b])(k, i) = buf[static_cast<size_t>(b * n + i)];
  }
  return out;
}

namespace {

// The checks of evaluate_timing()'s arguments.
void check_timing(const Problem& problem, const VectorX& s, const VectorX& sd, int substeps) {
  const double s_e = problem.path_length();
  const Eigen::Index N1 = s.size();
  if (N1 < 2)
    throw std::invalid_argument("evaluate_timing: s has " + std::to_string(N1) +
                                " gridpoints: expected >= 2");
  if (sd.size() != N1) {
    throw std::invalid_argument("evaluate_timing: sd has " + std::to_string(sd.size()) +
                                " entries: expected one per gridpoint (" + std::to_string(N1) + ")");
  }
  if (substeps < 2 || substeps % 2 != 0 || substeps > kMaxTimingSubsteps)
    throw InputError("evaluate_timing.substeps", "expected an even number 2 ... " +
                                                     std::to_string(kMaxTimingSubsteps) + ", got " +
                                                     std::to_string(substeps));
  const double total = static_cast<double>(N1 - 1) * (substeps + 1);
  if (total > kMaxTimingSamples)
    throw InputError("evaluate_timing.substeps",
                     "expected (gridpoints - 1) x (substeps + 1) <= " + format_count(kMaxTimingSamples) +
                         " samples, got " + std::to_string(N1) + " gridpoints x " + std::to_string(substeps) +
                         " substeps (" + format_number(total) + " samples)");
  const double tol = 1e-9 * s_e;
  if (!(std::abs(s[0]) <= tol)) throw InputError("evaluate_timing", "s[0] = " + num(s[0]) + ": expected 0 m");
  if (!(std::abs(s[N1 - 1] - s_e) <= tol)) {
    throw InputError("evaluate_timing", "s[" + std::to_string(N1 - 1) + "] = " + num(s[N1 - 1]) +
                                            ": expected the path length s_e = " + num(s_e) + " m");
  }
  for (Eigen::Index k = 0; k < N1; ++k) {
    if (!std::isfinite(s[k]) || (k > 0 && !(s[k] > s[k - 1]))) {
      throw InputError("evaluate_timing", "s[" + std::to_string(k) + "] = " + num(s[k]) +
                                              ": expected finite and strictly increasing");
    }
    if (!std::isfinite(sd[k]) || sd[k] < 0.0) {
      throw InputError("evaluate_timing", "sd[" + std::to_string(k) + "] = " + num(sd[k]) +
                                              ": expected a finite path speed >= 0 m/s");
    }
    if (k > 0 && !(sd[k] + sd[k - 1] > 0.0)) {
      throw std::invalid_argument("evaluate_timing: sd[" + std::to_string(k - 1) + "] = sd[" +
                                  std::to_string(k) + "] = 0: the interval would take infinite time");
    }
  }
}

// The samples of one timing: the structured dynamics at each, the Simpson sum and the maxima.
class TimingSweep {
 public:
  TimingSweep(const Problem& problem, TimingEvaluation& out)
      : jp_(problem.joint_path()),
        n_(problem.robot().dof()),
        mu_(problem.robot().viscous()),
        buf_(static_cast<size_t>(6 * n_)),
        qd_(n_),
        qdd_(n_),
        tau_(n_),
        out_(out) {}

  /// Interval k of the grid, cut at the segment boundaries inside it, `substeps` Simpson steps per cut.
  void interval(Eigen::Index k, int substeps);
  double J_e = 0.0;
  int count = 0;
  std::string overflow;  ///< the first sample whose torques are not finite ("": none)

 private:
  void sample(int seg, double t, double s, double sd, double sdd, double weight);

  const JointPath& jp_;
  int n_;
  VectorX mu_;
  std::vector<double> buf_, cuts_;
  VectorX qd_, qdd_, tau_;
  TimingEvaluation& out_;
};

void TimingSweep::interval(Eigen::Index k, int substeps) {
  const VectorX& sd = out_.sd;
  const double s0 = out_.s[k], s1 = out_.s[k + 1], v0 = sd[k], v1 = sd[k + 1];
  const double ds = s1 - s0;
  double u = (v1 * v1 - v0 * v0) / (2.0 * ds);
  if (!std::isfinite(u)) u = (v1 - v0) * ((v1 + v0) / (2.0 * ds));  // (sd^2 overflows, not sdd)
  const double dt = 2.0 * ds / (v0 + v1);
  out_.sdd[k] = u;
  const double t0 = out_.t[k];
  out_.t[k + 1] = t0 + dt;
  // Time after the start of the interval at which s is reached: s - s0 = v0 tau + u tau^2 / 2,
  // in the form without cancellation.
  auto tau_of = [&](double x) {
    const double d = x - s0;
    return 2.0 * d / (v0 + std::sqrt(std::max(0.0, v0 * v0 + 2.0 * u * d)));
  };
  const std::vector<double>& bounds = jp_.path().boundaries();
  cuts_.assign(1, 0.0);
  for (size_t b = 1; b + 1 < bounds.size(); ++b)
    if (bounds[b] > s0 && bounds[b] < s1) cuts_.push_back(tau_of(bounds[b]));
  cuts_.push_back(dt);
  for (size_t p = 0; p + 1 < cuts_.size(); ++p) {
    const double ta = cuts_[p], tb = cuts_[p + 1];
    if (!(tb > ta)) continue;
    const double sa = s0 + v0 * ta + 0.5 * u * ta * ta;
    const double sb = s0 + v0 * tb + 0.5 * u * tb * tb;
    const int seg = jp_.path().segment_index(0.5 * (sa + sb));
    const double h = (tb - ta) / substeps;
    const detail::QuadratureWeights simpson = detail::simpson_weights(h);
    for (int j = 0; j <= substeps; ++j) {
      const double tau_j = j == substeps ? tb : ta + j * h;
      const double ss = std::clamp(s0 + v0 * tau_j + 0.5 * u * tau_j * tau_j, s0, s1);
      sample(seg, t0 + tau_j, ss, v0 + u * tau_j, u, detail::quadrature_weight(j, substeps, simpson));
    }
  }
}

void TimingSweep::sample(int seg, double t, double s, double sd, double sdd, double weight) {
  const int n = n_;
  const double* b = buf_.data();
  jp_.interpolate(seg, s, buf_.data(), 1);
  const double sd2 = sd * sd;
  for (int i = 0; i < n; ++i) {
    const double g1 = b[n + i], g2 = b[2 * n + i];
    qd_[i] = detail::joint_speed(g1, sd);
    qdd_[i] = detail::joint_acceleration(g1, g2, sd2, sdd);
    tau_[i] = detail::joint_torque(b[3 * n + i], b[4 * n + i], b[5 * n + i], mu_[i], qd_[i], sd2, sdd);
  }
  const double e = tau_.squaredNorm();
  if (!std::isfinite(e) && overflow.empty())
    overflow = "the torques are not finite at s = " + num(s) + " m (sd = " + num(sd) +
               " m/s, sdd = " + num(sdd) + " m/s^2: sd^2 or the dynamics overflow)";
  J_e += weight * e;
  ++count;
  const VectorX* vals[3] = {&tau_, &qd_, &qdd_};
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) {
      const double y = std::abs((*vals[r])[i]);
      if (y > out_.max_abs(r, i)) {
        out_.max_abs(r, i) = y;
        out_.at_t(r, i) = t;
        out_.at_s(r, i) = s;
      }
    }
}

}  // namespace

TimingEvaluation evaluate_timing(const Problem& problem, const VectorX& s, const VectorX& sd, int substeps) {
  check_timing(problem, s, sd, substeps);
  const Eigen::Index N1 = s.size();
  const int n = problem.robot().dof();
  TimingEvaluation out;
  out.s = s;
  out.sd = sd;
  out.s[0] = 0.0;  // within 1e-9 s_e: the path's own ends
  out.s[N1 - 1] = problem.path_length();
  out.sdd.resize(N1 - 1);
  out.t.resize(N1);
  out.t[0] = 0.0;
  out.max_abs.setZero(3, n);
  out.at_t.setZero(3, n);
  out.at_s.setZero(3, n);
  out.sd_max = sd.maxCoeff();
  TimingSweep sweep(problem, out);
  for (Eigen::Index k = 0; k + 1 < N1; ++k) {
    check_interrupt();
    sweep.interval(k, substeps);
  }

  out.t_f = out.t[N1 - 1];
  out.J_t = out.t_f;
  out.J_e = sweep.overflow.empty() ? sweep.J_e : std::numeric_limits<double>::infinity();
  out.J = problem.options().w1 * out.J_t + problem.options().w2 * out.J_e;
  out.overflow = sweep.overflow;
  if (out.overflow.empty() && !std::isfinite(out.J))
    out.overflow =
        "J = w1 t_f + w2 J_e is not finite (t_f = " + num(out.t_f) + " s, J_e = " + num(out.J_e) + ")";
  if (!out.overflow.empty()) out.J = std::numeric_limits<double>::infinity();  // (never NaN: 0 x inf)
  out.samples = sweep.count;
  const Path& path = problem.path();
  const detail::LimitTally tally = detail::tally_limits(
      out.max_abs, out.at_t, out.at_s, problem.limits().head(3 * n),
      [&](int r, int i) { return path.segment_index(out.at_s(r, i)); }, out.h, out.ratio, out.binding);
  out.violation = tally.violation;
  // (a cost or a maximum that overflowed is no evidence of feasibility)
  out.feasible = tally.feasible() && out.overflow.empty() && out.max_abs.allFinite();
  return out;
}

}  // namespace tetraj
