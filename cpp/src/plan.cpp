/// @file plan.cpp
/// optimize() (plan.hpp): the PSO of pso.cpp applied to a Problem, plus the dense verification of the result.
#include "tetraj/plan.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "check.hpp"
#include "tetraj/profile.hpp"

namespace tetraj {

using detail::expected;
using detail::num;
using detail::require;

void validate(const PlanOptions& o) {
  validate(o.swarm);
  validate(o.box);
  require(o.verify_factor >= 1 && o.verify_factor <= kMaxVerifyFactor, "PlanOptions.verify_factor", [&] {
    return expected("an integer 1 ... " + std::to_string(kMaxVerifyFactor), std::to_string(o.verify_factor));
  });
  require(o.limit_margin >= 0.0 && o.limit_margin < 1.0, "PlanOptions.limit_margin",
          [&] { return expected("0 <= limit_margin < 1", num(o.limit_margin)); });
}

int verification_samples(const Problem& problem, int verify_factor, const std::string& field) {
  const int samples = problem.options().samples;
  require(verify_factor >= 1 && verify_factor <= kMaxVerifyFactor, field, [&] {
    return expected("an integer 1 ... " + std::to_string(kMaxVerifyFactor) +
                        " (the verification grid has factor x samples intervals)",
                    std::to_string(verify_factor));
  });
  require(static_cast<long long>(samples) * verify_factor <= kMaxEvaluationSamples, field, [&] {
    return expected("factor x samples = " + std::to_string(verify_factor) + " x " + std::to_string(samples) +
                        " <= " + format_count(kMaxEvaluationSamples) +
                        " intervals (factor <= " + std::to_string(kMaxEvaluationSamples / samples) + ")",
                    std::to_string(verify_factor));
  });
  return verify_factor * samples;
}

namespace {

// The objective of optimize(): the structured evaluation of x on the worker's workspace, its violations
// against the limits tightened by (1 - limit_margin).
void plan_objective(const Problem& problem, double limit_margin, const Eigen::Vector3d& x, EvalWorkspace& ws,
                    Evaluation& e, ObjectiveValue& out) {
  check_interrupt();  // a swarm of many particles: an iteration can last seconds
  const VectorX& limits = problem.limits();
  problem.evaluate(x[0], x[1], x[2], Mode::structured, ws, e);
  out.J = e.J;
  out.p.resize(e.h.size());  // no-op after the first call
  double violation = 0.0;
  for (Eigen::Index k = 0; k < e.h.size(); ++k) {
    // Against the tightened limit (1 - limit_margin) limit_k; written so that a NaN h stays NaN
    // (std::max(0, NaN) would hide it): the PSO reports it.
    if (std::isinf(limits[k]) && !std::isnan(e.h[k])) {  // no limit (e.g. a joint without a jerk limit)
      out.p[k] = 0.0;
      continue;
    }
    const double h = e.h[k] + limit_margin * limits[k];
    out.p[k] = h < 0.0 ? 0.0 : h;
    if (h > 0.0) violation += h / limits[k];
  }
  out.violation = std::isnan(e.violation) ? e.violation : violation;
}

}  // namespace

double seam_lead(const Path& path) { return std::min(path.seam_begin(), path.length() - path.seam_end()); }

TimingBox plan_box(const Problem& problem, const TimingBox& box) {
  TimingBox out = box;
  out.seam_lead = seam_lead(problem.path());
  return out;
}

SeamWindow seam_window(const Problem& problem, double t_f, double t_u, double t_a) {
  const Path& path = problem.path();
  const Profile profile(t_f, t_u, t_a, path.length());
  SeamWindow w;
  w.s_begin = path.seam_begin();
  w.s_end = path.seam_end();
  w.speed = profile.sd_max();
  w.ramp = profile.at(profile.switching_times()[3]).s;  // end of the acceleration: (s_e - sd_max t_u)/2
  w.lead_in = std::min(w.ramp, w.s_begin);
  w.lead_out = std::min(w.ramp, path.length() - w.s_end);
  const double lo = std::max(w.s_begin, w.ramp), hi = std::min(w.s_end, path.length() - w.ramp);
  const double seam = w.s_end - w.s_begin;
  w.share = seam > 0.0 ? std::clamp((hi - lo) / seam, 0.0, 1.0) : 0.0;
  w.t_on = profile.time_at(w.s_begin);
  w.t_off = profile.time_at(w.s_end);
  return w;
}

PlanResult optimize(const Problem& problem, const PlanOptions& options, const PsoProgress& progress) {
  validate(options);  // before anything is built
  const int workers = pso_worker_count(options.swarm);
  // With margin 0 the box contains t_a = (t_f - t_u)/2, i.e. t_b = 0, which Profile rejects.
  require(options.box.t_a_margin > 0.0, "TimingBox.t_a_margin",
          expected("> 0 for optimize() (the profile needs t_b > 0)", num(options.box.t_a_margin)));
  const int verify_samples = verification_samples(problem, options.verify_factor);
  PsoOptions swarm = options.swarm;
  if (!swarm.sigma) swarm.sigma = problem.options().sigma;  // the one source of sigma

  // One workspace and one Evaluation per worker: after each worker's first call the structured
  // evaluation reuses their buffers, so the swarm loop does not allocate.
  std::vector<EvalWorkspace> workspaces;
  workspaces.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) {
    workspaces.emplace_back(problem);
    // Quantities below 0.6 of their limit cannot reach it (see EvalWorkspace::set_peak_refinement).
    workspaces.back().set_peak_refinement(0.6);
  }
  std::vector<Evaluation> evaluations(static_cast<std::size_t>(workers));

  Objective objective;
  objective.num_constraints = static_cast<int>(problem.limits().size());
  objective.path_length = problem.path_length();  // for TimingBox::cruise_speed
  objective.evaluate = [&](const Eigen::Vector3d& x, int worker, ObjectiveValue& out) {
    const auto w = static_cast<std::size_t>(worker);
    plan_objective(problem, options.limit_margin, x, workspaces[w], evaluations[w], out);
  };

  PlanResult result;
  result.pso = pso_minimize(objective, swarm, plan_box(problem, options.box), progress);
  const Eigen::Vector3d& x = result.pso.x;
  // The other workers' buffers go before the verification sizes its own (all its samples at once).
  workspaces.erase(workspaces.begin() + 1, workspaces.end());
  workspaces[0].set_peak_refinement(0.0);  // every reported maximum is located exactly
  problem.evaluate(x[0], x[1], x[2], Mode::structured, workspaces[0], result.best);
  problem.evaluate(x[0], x[1], x[2], Mode::direct, workspaces[0], result.verification, verify_samples,
                   workers);
  result.feasible = result.pso.feasible && result.verification.feasible;
  return result;
}

}  // namespace tetraj
