/// @file pso.hpp
/// Parallel particle swarm optimisation of x = [t_f, t_u, t_a] (the paper's Section II-B).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tetraj/problem.hpp"

namespace tetraj {

/// What happens to a particle that leaves the coupled box
/// 0 < t_f <= t_max, alpha1 t_f <= t_u <= alpha2 t_f, 0 <= t_a <= (1 - margin)(t_f - t_u)/2.
enum class BoundHandling {
  clamp,     ///< project onto the box (t_f first, then t_u, then t_a); zero the clipped velocity
  reflect,   ///< mirror the position back into the box, reverse the velocity component
  fraction,  ///< search in box-fraction coordinates u in [0,1]^3 (t_f = u0 t_max, ...), clamp u
};

/// How limits enter the comparison of particles.
enum class ConstraintHandling {
  paper,              ///< F = J + sigma sum_k W_k p_k, W_k normalised over the swarm every iteration
  feasibility_first,  ///< feasible beats infeasible; feasible by J; infeasible by normalised violation
};

const char* to_string(BoundHandling);
const char* to_string(ConstraintHandling);
/// @throws std::invalid_argument naming the accepted values.
BoundHandling bound_handling_from_string(const std::string&);
ConstraintHandling constraint_handling_from_string(const std::string&);

/// PSO settings; defaults from the paper's Table III.
struct PsoOptions {
  int swarm_size = 50;            ///< m
  int iterations = 100;           ///< N
  double inertia = 0.7298;        ///< w
  double c1 = 1.4962;             ///< individual factor
  double c2 = 1.4962;             ///< social factor
  double pseudo_time = 0.55;      ///< p_t
  double t_max = 20.0;            ///< [s]
  double t_min = 1e-3;            ///< smallest t_f kept in the box [s] (the paper's 0 < t_f)
  double alpha1 = 0.1;            ///< t_u > alpha1 t_f
  double alpha2 = 0.8;            ///< t_u < alpha2 t_f
  double t_a_margin = 1e-3;       ///< keeps t_b > 0: t_a <= (1 - margin)(t_f - t_u)/2
  BoundHandling bounds = BoundHandling::clamp;
  ConstraintHandling constraints = ConstraintHandling::feasibility_first;
  std::uint64_t seed = 1;
  int threads = 0;                ///< 0: hardware concurrency
};

/// What an objective returns for one x.
struct ObjectiveValue {
  double J = 0.0;     ///< cost
  VectorX p;          ///< violations p_k = max(0, h_k), size = num_constraints (raw units)
  double violation = 0.0;  ///< sum_k p_k / limit_k (dimensionless); 0 iff feasible
};

/// A generic objective over the box: evaluate(x, worker, out) is called concurrently from
/// `threads` workers, each with its own worker index in [0, threads).
struct Objective {
  int num_constraints = 0;
  std::function<void(const Eigen::Vector3d& x, int worker, ObjectiveValue& out)> evaluate;
};

/// Result of one PSO run.
struct PsoResult {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  ///< the global best [t_f, t_u, t_a]
  double J = 0.0;
  double penalty = 0.0;     ///< eq. (11) at the final swarm weights (paper mode) or single-particle
  double fitness = 0.0;     ///< J + penalty
  double violation = 0.0;
  bool feasible = false;
  std::vector<double> history;          ///< global-best fitness after iteration 0..N (size N+1)
  std::vector<double> history_violation;///< global-best violation per iteration
  RowMatrixX history_x;                 ///< global best per iteration, (N+1) x 3
  int evaluations = 0;
  int threads = 1;
  std::uint64_t seed = 0;
};

/// Called on the calling thread after every iteration with (iteration, N, current best fitness).
/// Return false to stop early.
using PsoProgress = std::function<bool(int, int, double)>;

/// Run the PSO on a generic objective. Deterministic for a seed whatever the thread count.
/// @throws std::invalid_argument for bad options (naming the field).
PsoResult pso_minimize(const Objective& objective, const PsoOptions& options, const PsoProgress& progress = {});

/// Result of optimising a Problem, with the dense direct-mode verification of the best x.
struct PlanResult {
  PsoResult pso;
  Evaluation best;          ///< structured evaluation at pso.x (the optimiser's grid)
  Evaluation verification;  ///< direct mode, 10x denser grid
};

/// Optimise the timing of a Problem (structured mode, one EvalWorkspace per thread), then verify.
PlanResult optimize(const Problem& problem, const PsoOptions& options, const PsoProgress& progress = {});

}  // namespace tetraj
