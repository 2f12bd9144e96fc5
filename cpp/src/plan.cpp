/// @file plan.cpp
/// optimize(): the PSO of pso.cpp applied to a Problem, plus the dense verification of the result.
#include <cmath>
#include <string>
#include <vector>

#include "tetraj/pso.hpp"

namespace tetraj {

int verification_samples(const Problem& problem, int verify_factor, const std::string& field) {
  const int samples = problem.options().samples;
  if (verify_factor < 1 || verify_factor > kMaxVerifyFactor)
    throw InputError(field, "expected an integer 1 ... " + std::to_string(kMaxVerifyFactor) +
                                " (the verification grid has factor x samples intervals), got " +
                                std::to_string(verify_factor));
  if (static_cast<long long>(samples) * verify_factor > kMaxEvaluationSamples)
    throw InputError(field, "expected factor x samples = " + std::to_string(verify_factor) + " x " +
                                std::to_string(samples) + " <= " + format_count(kMaxEvaluationSamples) +
                                " intervals (factor <= " + std::to_string(kMaxEvaluationSamples / samples) +
                                "), got " + std::to_string(verify_factor));
  return verify_factor * samples;
}

PlanResult optimize(const Problem& problem, const PsoOptions& options, const PsoProgress& progress) {
  const int workers = pso_worker_count(options);  // validates options before anything is built
  if (!(options.t_a_margin > 0.0)) {
    // With margin 0 the box contains t_a = (t_f - t_u)/2, i.e. t_b = 0, which Profile rejects.
    throw std::invalid_argument(
        "PsoOptions.t_a_margin = 0: expected > 0 for optimize() (the profile needs t_b > 0)");
  }
  const int verify_samples = verification_samples(problem, options.verify_factor);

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

  const VectorX& limits = problem.limits();
  Objective objective;
  objective.num_constraints = static_cast<int>(problem.limits().size());
  objective.path_length = problem.path_length();  // for PsoOptions::cruise_speed
  objective.evaluate = [&](const Eigen::Vector3d& x, int worker, ObjectiveValue& out) {
    check_interrupt();  // a swarm of many particles: an iteration can last seconds
    Evaluation& e = evaluations[static_cast<std::size_t>(worker)];
    problem.evaluate(x[0], x[1], x[2], Mode::structured, workspaces[static_cast<std::size_t>(worker)], e);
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
      const double h = e.h[k] + options.limit_margin * limits[k];
      out.p[k] = h < 0.0 ? 0.0 : h;
      if (h > 0.0) violation += h / limits[k];
    }
    out.violation = std::isnan(e.violation) ? e.violation : violation;
  };

  PlanResult result;
  result.pso = pso_minimize(objective, options, progress);
  const Eigen::Vector3d& x = result.pso.x;
  workspaces[0].set_peak_refinement(0.0);  // every reported maximum is located exactly
  problem.evaluate(x[0], x[1], x[2], Mode::structured, workspaces[0], result.best);
  problem.evaluate(x[0], x[1], x[2], Mode::direct, workspaces[0], result.verification, verify_samples,
                   workers);
  result.feasible = result.pso.feasible && result.verification.feasible;
  return result;
}

}  // namespace tetraj
