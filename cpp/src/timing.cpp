/// @file timing.cpp
/// path_coefficients() and evaluate_timing(): the problem's structured dynamics along an arbitrary
/// timing given on an s-grid (e.g. TOPP-RA's time-optimal one).
#include "tetraj/timing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace tetraj {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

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

TimingEvaluation evaluate_timing(const Problem& problem, const VectorX& s, const VectorX& sd, int substeps) {
  const double s_e = problem.path_length();
  const Eigen::Index N1 = s.size();
  if (N1 < 2) throw std::invalid_argument("evaluate_timing: s has " + std::to_string(N1) + " gridpoints: expected >= 2");
  if (sd.size() != N1) {
    throw std::invalid_argument("evaluate_timing: sd has " + std::to_string(sd.size()) +
                                " entries: expected one per gridpoint (" + std::to_string(N1) + ")");
  }
  if (substeps < 2 || substeps % 2 != 0) {
    throw InputError("evaluate_timing", "substeps = " + std::to_string(substeps) + ": expected even and >= 2");
  }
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
      throw std::invalid_argument("evaluate_timing: sd[" + std::to_string(k - 1) + "] = sd[" + std::to_string(k) +
                                  "] = 0: the interval would take infinite time");
    }
  }

  const Path& path = problem.path();
  const JointPath& jp = problem.joint_path();
  const int n = problem.robot().dof();
  const VectorX mu = problem.robot().viscous();
  const VectorX& limits = problem.limits();
  std::vector<double> buf(static_cast<size_t>(6 * n));
  VectorX qd(n), qdd(n), tau(n);

  TimingEvaluation out;
  out.s = s;
  out.sd = sd;
  out.s[0] = 0.0;           // within 1e-9 s_e: the path's own ends
  out.s[N1 - 1] = s_e;
  out.sdd.resize(N1 - 1);
  out.t.resize(N1);
  out.t[0] = 0.0;
  out.max_abs.setZero(3, n);
  out.at_t.setZero(3, n);
  out.at_s.setZero(3, n);
  out.sd_max = sd.maxCoeff();
  double Je = 0.0;
  int count = 0;

  // One sample: state (s, sd, sdd) at time t on segment seg.
  auto sample = [&](int seg, double t, double ss, double v, double u, double weight) {
    jp.interpolate(seg, ss, buf.data(), 1);
    for (int i = 0; i < n; ++i) {
      const double g1 = buf[static_cast<size_t>(n + i)], g2 = buf[static_cast<size_t>(2 * n + i)];
      qd[i] = g1 * v;
      qdd[i] = g1 * u + g2 * v * v;
      tau[i] = buf[static_cast<size_t>(3 * n + i)] * u + buf[static_cast<size_t>(4 * n + i)] * v * v +
               buf[static_cast<size_t>(5 * n + i)] + mu[i] * qd[i];
    }
    Je += weight * tau.squaredNorm();
    ++count;
    const VectorX* vals[3] = {&tau, &qd, &qdd};
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < n; ++i) {
        const double y = std::abs((*vals[r])[i]);
        if (y > out.max_abs(r, i)) {
          out.max_abs(r, i) = y;
          out.at_t(r, i) = t;
          out.at_s(r, i) = ss;
        }
      }
  };

  const std::vector<double>& bounds = path.boundaries();
  std::vector<double> cuts;
  for (Eigen::Index k = 0; k + 1 < N1; ++k) {
    const double s0 = out.s[k], s1 = out.s[k + 1], v0 = sd[k], v1 = sd[k + 1];
    const double ds = s1 - s0;
    const double u = (v1 * v1 - v0 * v0) / (2.0 * ds);
    const double dt = 2.0 * ds / (v0 + v1);
    out.sdd[k] = u;
    const double t0 = out.t[k];
    out.t[k + 1] = t0 + dt;
    // Time after the start of the interval at which s is reached: s - s0 = v0 tau + u tau^2 / 2,
    // in the form without cancellation.
    auto tau_of = [&](double x) {
      const double d = x - s0;
      return 2.0 * d / (v0 + std::sqrt(std::max(0.0, v0 * v0 + 2.0 * u * d)));
    };
    cuts.assign(1, 0.0);
    for (size_t b = 1; b + 1 < bounds.size(); ++b)
      if (bounds[b] > s0 && bounds[b] < s1) cuts.push_back(tau_of(bounds[b]));
    cuts.push_back(dt);
    for (size_t p = 0; p + 1 < cuts.size(); ++p) {
      const double ta = cuts[p], tb = cuts[p + 1];
      if (!(tb > ta)) continue;
      const double sa = s0 + v0 * ta + 0.5 * u * ta * ta;
      const double sb = s0 + v0 * tb + 0.5 * u * tb * tb;
      const int seg = path.segment_index(0.5 * (sa + sb));
      const double h = (tb - ta) / substeps;
      for (int j = 0; j <= substeps; ++j) {
        const double tau_j = j == substeps ? tb : ta + j * h;
        const double w = (j == 0 || j == substeps) ? h / 3.0 : (j % 2 ? 4.0 * h / 3.0 : 2.0 * h / 3.0);
        const double ss = std::clamp(s0 + v0 * tau_j + 0.5 * u * tau_j * tau_j, s0, s1);
        sample(seg, t0 + tau_j, ss, v0 + u * tau_j, u, w);
      }
    }
  }

  out.t_f = out.t[N1 - 1];
  out.J_t = out.t_f;
  out.J_e = Je;
  out.J = problem.options().w1 * out.J_t + problem.options().w2 * out.J_e;
  out.samples = count;
  out.h.resize(3 * n);
  out.ratio.resize(3, n);
  out.binding = Binding{};
  out.binding.ratio = -1.0;
  double viol = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) {
      const double lim = limits[r * n + i];
      const double h = out.max_abs(r, i) - lim;
      out.h[r * n + i] = h;
      out.ratio(r, i) = out.max_abs(r, i) / lim;
      if (h > 0) viol += h / lim;
      if (out.ratio(r, i) > out.binding.ratio) {
        out.binding = Binding{r, i, out.ratio(r, i), out.at_t(r, i), out.at_s(r, i), path.segment_index(out.at_s(r, i))};
      }
    }
  out.violation = viol;
  out.feasible = !(viol > 0);
  return out;
}

}  // namespace tetraj
