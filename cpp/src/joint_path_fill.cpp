// The IK grid of a 6-joint path (joint_path_build.hpp): a coarse chain by continuation in path order,
// and the nodes between its nodes filled on the workers, each stretch by continuation from its left
// chain node, and derived there.
#include <algorithm>
#include <exception>
#include <memory>
#include <utility>
#include <vector>

#include "check.hpp"
#include "ik_detail.hpp"
#include "joint_path_build.hpp"
#include "thread_pool.hpp"

namespace tetraj::detail {

namespace {

// Nodes from one node of the coarse chain to the next, and fills (chain nodes) per parallel round.
constexpr std::size_t kCoarseStride = 16;
constexpr std::size_t kFillsPerRound = 128;
// A fill's last node is the chain's solution there when the two agree to this [rad] (the IK's own
// tolerance puts two solutions of one branch ~1e-10 apart; another branch is > 0.1 rad away).
constexpr double kSameSolution = 1e-7;

}  // namespace

/// The continuation state: the last three solutions and the steps between them.
struct JointPathBuilder::Continuation {
  VectorX q_prev, q_prev2, q_prev3;
  double h_prev2 = 0.0, h_prev3 = 0.0;  // |s_prev - s_prev2|, |s_prev2 - s_prev3| (0: not known yet)
  /// A continuation from one solution (no steps known yet).
  static Continuation from(const VectorX& q) {
    Continuation c;
    c.q_prev = q;
    return c;
  }
  // The guess at `step` past the last solution: the parabola through the last three (error O(h^3)),
  // the secant while only two are known.
  VectorX guess(double step) const {
    if (step <= 0.0 || h_prev2 <= 0.0) return q_prev;
    const double a = h_prev2, b = h_prev3, x = step;
    if (b <= 0.0) return q_prev + (q_prev - q_prev2) * (x / a);
    const double l0 = (x + a) * (x + a + b) / (a * (a + b)), l1 = -x * (x + a + b) / (a * b),
                 l2 = x * (x + a) / ((a + b) * b);
    return l0 * q_prev + l1 * q_prev2 + l2 * q_prev3;
  }
  void push(const VectorX& q, double step) {
    if (step > 0.0) {
      q_prev3 = q_prev2;
      h_prev3 = h_prev2;
      q_prev2 = q_prev;
      h_prev2 = step;
    }
    q_prev = q;
  }
};

/// One fill: nodes from+1 ... to by continuation from node `from`; the IK's solution at `to` (a chain
/// node, which has the chain's own) and the fill's first error, if any.
struct JointPathBuilder::Fill {
  std::size_t from = 0, to = 0;
  IkResult end;
  std::exception_ptr error;
};

/// One round of the coarse chain: its nodes (at[0], the round's start, is solved) and the chain's
/// continuation, kept from round to round while the fills agree with the chain.
struct JointPathBuilder::Round {
  std::vector<std::size_t> at;
  Continuation chain;
};

// The IK at every node, and each node's derived quantities. The continuation in path order runs only on
// a coarse chain (every kCoarseStride-th node, each from the chain's last three); the nodes between two
// chain nodes are filled on the workers, each stretch by continuation from its left chain node. A fill
// must reach the chain's solution at its right end (the same branch); where it does not, its own is
// kept there and the chain starts again from it. Neither the chain nor a fill depends on the thread
// count, nor does the grid. The error thrown is the first in path order: a fill's counts only when
// every fill before it agreed with the chain.
void JointPathBuilder::solve_nodes(const VectorX& q_seed, ThreadPool& pool) {
  std::vector<std::unique_ptr<RobotSolver>> solvers(static_cast<std::size_t>(pool.size()));
  for (std::unique_ptr<RobotSolver>& sv : solvers) sv = std::make_unique<RobotSolver>(robot_);
  RobotSolver& own = *solvers[0];
  solve_first(own, q_seed);
  const std::size_t last = num_nodes() - 1;
  Round r;
  r.chain = Continuation::from(q_row(0));
  for (std::size_t start = 0; start < last;) {
    check_interrupt();
    r.at.assign(1, start);
    coarse_chain(own, r);
    if (r.at.size() == 1) {  // the chain cannot step from here: the continuation alone, one stride
      Fill f{start, std::min(last, start + kCoarseStride), {}, {}};
      fill(own, f, true);
      start = f.to;
      r.chain = Continuation::from(q_row(start));
      continue;
    }
    std::vector<Fill> fills(r.at.size() - 1);
    for (std::size_t g = 0; g < fills.size(); ++g) fills[g] = Fill{r.at[g], r.at[g + 1], {}, {}};
    auto body = [&](int g, int worker) {
      Fill& f = fills[static_cast<std::size_t>(g)];
      try {
        fill(*solvers[static_cast<std::size_t>(worker)], f, false);
      } catch (...) {
        f.error = std::current_exception();
      }
    };
    pool.run(static_cast<int>(fills.size()), body);
    start = settle(r, fills);
    if (start != r.at.back()) r.chain = Continuation::from(q_row(start));
  }
  Matrix6X J(6, robot_.dof());
  Pose P;
  JointPathNode scratch;
  own.fk_jacobian(q_row(last), P, J);
  derive_node(own, sample(last), J, last, scratch);
}

// Node 0 from the seed.
void JointPathBuilder::solve_first(RobotSolver& solver, const VectorX& q_seed) {
  const PathSample ps = sample(0);
  Matrix6X J(6, robot_.dof());
  const IkResult ik = solve_ik_with_jacobian(solver, Pose{ps.orientation.R, ps.point.p}, q_seed, options_, J);
  check_ik(ik, ps, 0, q_seed, true);
  check_limits(ik.q, ps, 0);
  keep(0, ik);
}

// The coarse chain from the round's start: every kCoarseStride-th node (and the last), each solved by
// the chain's continuation and kept as the node's solution (its fill checks it). It stops after
// kFillsPerRound nodes, at the path's end, or before a node where the IK fails or jumps from the chain's
// last node (the continuation alone goes on from there).
void JointPathBuilder::coarse_chain(RobotSolver& solver, Round& r) {
  const std::size_t last = num_nodes() - 1;
  Matrix6X J(6, robot_.dof());
  while (r.at.size() <= kFillsPerRound && r.at.back() < last) {
    const std::size_t idx = std::min(last, r.at.back() + kCoarseStride);
    const PathSample ps = sample(idx);
    const double step = ps.s - node_s_[r.at.back()];
    const IkResult ik = continue_ik(solver, ps, step, r.chain, J);
    if (!ik.converged || jumped(ik.q, r.chain.q_prev)) return;
    keep(idx, ik);
    r.chain.push(ik.q, step);
    r.at.push_back(idx);
  }
}

// Nodes f.from+1 ... f.to by continuation from node f.from (solved): each node's IK and its checks in
// path order (the first failure is the fill's PathError) and its solution kept, but node f.to's goes to
// f.end unless `end_is_kept`. The derived quantities of f.from and of the nodes before f.to (f.to's are
// the next fill's, or the path end's).
void JointPathBuilder::fill(RobotSolver& solver, Fill& f, bool end_is_kept) {
  Matrix6X J(6, robot_.dof());
  JointPathNode scratch;
  Pose P;
  Continuation c = Continuation::from(q_row(f.from));
  solver.fk_jacobian(c.q_prev, P, J);
  derive_node(solver, sample(f.from), J, f.from, scratch);
  for (std::size_t idx = f.from + 1; idx <= f.to; ++idx) {
    check_interrupt();
    const PathSample ps = sample(idx);
    const int k = node_segment_[idx];
    // (the first node of a segment repeats the last one of the previous segment: the same pose)
    const double step = k == node_segment_[idx - 1] ? h_[static_cast<std::size_t>(k)] : 0.0;
    IkResult ik = continue_ik(solver, ps, step, c, J);
    check_ik(ik, ps, k, c.q_prev, false);
    check_limits(ik.q, ps, k);
    c.push(ik.q, step);
    if (idx == f.to && !end_is_kept) {
      f.end = std::move(ik);
      return;
    }
    keep(idx, ik);
    if (idx < f.to) derive_node(solver, ps, J, idx, scratch);
  }
}

// After a round's fills, in path order: a fill that failed throws its error; the first whose last node
// is not the chain's solution there has its own kept instead, and the next round starts there (the
// chain's nodes after it, and the fills from them, are solved again). Returns the next round's start.
std::size_t JointPathBuilder::settle(const Round& r, std::vector<Fill>& fills) {
  for (Fill& f : fills) {
    if (f.error) std::rethrow_exception(f.error);
    if ((f.end.q - q_row(f.to)).cwiseAbs().maxCoeff() > kSameSolution) {
      keep(f.to, f.end);
      return f.to;
    }
  }
  return r.at.back();
}

// The IK at a node from the continuation's guess `step` past its last solution, or from that solution
// when the guess does not converge or leads to another branch (e.g. a long step after the short ones of
// a tiny corner blend extrapolates a parabola far out); J: the Jacobian at the solution.
IkResult JointPathBuilder::continue_ik(RobotSolver& solver, const PathSample& ps, double step,
                                       const Continuation& c, Matrix6X& J) const {
  const Pose target{ps.orientation.R, ps.point.p};
  IkResult ik = solve_ik_with_jacobian(solver, target, c.guess(step), options_, J);
  if (!ik.converged || jumped(ik.q, c.q_prev))
    ik = solve_ik_with_jacobian(solver, target, c.q_prev, options_, J);
  return ik;
}

// A solution kept as node idx's: its q (the first block of its table row), residual and iterations.
void JointPathBuilder::keep(std::size_t idx, const IkResult& ik) {
  q_row(idx) = ik.q;
  node_residual_[idx] = ik.residual;
  iterations_[idx] = ik.iterations;
}

}  // namespace tetraj::detail
