// The automatic IK branch (ik_branch.hpp): a deterministic multi-start at the path's start, the
// distinct solutions followed along the whole path, the feasible one with the best joint-limit margin.
#include "tetraj/ik_branch.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "check.hpp"
#include "path_text.hpp"
#include "tetraj/joint_path.hpp"
#include "thread_pool.hpp"

namespace tetraj {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSameBranch = 1e-4;   // [rad]: two start solutions closer than this are one branch
constexpr int kStartIterations = 300;  // Newton iterations of a cold start (at least options'.max_iterations)

// The range a seed is spread over, and the middle a solution is wrapped to: the joint's limits, or
// [-pi, pi] for an unlimited joint.
void seed_range(const JointLimits& lim, double& lo, double& hi) {
  const bool limited = std::isfinite(lim.q_min) && std::isfinite(lim.q_max);
  lo = limited ? lim.q_min : -kPi;
  hi = limited ? lim.q_max : kPi;
}

// q shifted by whole turns per joint to lie nearest the middle of its seed range (a revolute joint's
// q and q + 2 pi k are the same pose: the one with the most room to both limits is kept).
VectorX wrapped(const VectorX& q, const RobotSpec& spec) {
  VectorX out = q;
  for (int i = 0; i < q.size(); ++i) {
    double lo = 0.0, hi = 0.0;
    seed_range(spec.joints[static_cast<size_t>(i)], lo, hi);
    const double mid = 0.5 * (lo + hi);
    out(i) = q(i) - 2.0 * kPi * std::round((q(i) - mid) / (2.0 * kPi));
  }
  return out;
}

// The elbow and wrist labels of a start configuration (IkBranch): geometric, from the link frames.
void label(RobotSolver& solver, BranchCandidate& c) {
  const Pose f2 = solver.link_pose(c.q_start, 2), f3 = solver.link_pose(c.q_start, 3);
  const Pose f4 = solver.link_pose(c.q_start, 4), f5 = solver.link_pose(c.q_start, 5);
  const Pose f6 = solver.link_pose(c.q_start, 6);
  const Vector3 d = f5.p - f2.p, e = f3.p - f2.p;
  const double dd = d.squaredNorm();
  const Vector3 e_perp = dd > 0.0 ? Vector3(e - (e.dot(d) / dd) * d) : e;
  c.elbow_up = e_perp.z() > 0.0;
  c.wrist_positive = f4.R.col(2).cross(f6.R.col(2)).dot(f5.R.col(2)) > 0.0;
}

// The distinct IK solutions at the path's start, in the order of the seeds that found them.
std::vector<BranchCandidate> start_branches(const RobotModel& robot, const Path& path,
                                            const IkOptions& options, int& starts) {
  RobotSolver solver(robot);
  const PathSample ps = path.eval_on(0, path.boundaries().front());
  const Pose target{ps.orientation.R, ps.point.p};
  IkOptions cold = options;
  cold.max_iterations = std::max(options.max_iterations, kStartIterations);
  std::vector<BranchCandidate> found;
  const std::vector<VectorX> seeds = detail::branch_seeds(robot);
  starts = static_cast<int>(seeds.size());
  for (const VectorX& seed : seeds) {
    check_interrupt();
    const IkResult ik = solve_ik(solver, target, seed, cold);
    if (!ik.converged) continue;
    const VectorX q = wrapped(ik.q, robot.spec());
    bool known = false;
    for (const BranchCandidate& c : found)
      known = known || (c.q_start - q).cwiseAbs().maxCoeff() < kSameBranch;
    if (known) continue;
    BranchCandidate c;
    c.q_start = q;
    label(solver, c);
    found.push_back(c);
  }
  return found;
}

// The smallest distance of any joint to its position limits over the followed path (inf: no limits).
double limit_margin(const JointPath& jp, const RobotSpec& spec, int& joint) {
  double margin = std::numeric_limits<double>::infinity();
  joint = -1;
  const JointPathDiagnostics& d = jp.diagnostics();
  for (int i = 0; i < d.q_min.size(); ++i) {
    const JointLimits& lim = spec.joints[static_cast<size_t>(i)];
    const double m = std::min(d.q_min(i) - lim.q_min, lim.q_max - d.q_max(i));
    if (m < margin) {
      margin = m;
      joint = i;
    }
  }
  return margin;
}

bool matches(const BranchCandidate& c, IkBranch preference) {
  switch (preference) {
    case IkBranch::elbow_up:
      return c.elbow_up;
    case IkBranch::elbow_down:
      return !c.elbow_up;
    case IkBranch::wrist_positive:
      return c.wrist_positive;
    case IkBranch::wrist_negative:
      return !c.wrist_positive;
    default:
      return true;
  }
}

std::string describe(const BranchCandidate& c, int index) {
  std::ostringstream o;
  o << "branch " << index + 1 << " (elbow " << (c.elbow_up ? "up" : "down") << ", wrist "
    << (c.wrist_positive ? "positive" : "negative") << ", q0=" << detail::vec(c.q_start, 6) << " rad)";
  return o.str();
}

// PathError: no candidate is feasible and matches; every candidate's reason in the message, the s,
// segment and joint of the one that got farthest.
[[noreturn]] void no_branch(const BranchChoice& choice) {
  std::ostringstream o;
  const bool none = choice.candidates.empty();
  o << (none ? "IK failed at the start of the path: no solution" : "no IK branch at the start of the path")
    << " from " << choice.starts << " starts over the joint ranges";
  if (!none)
    o << (choice.preference == IkBranch::automatic
              ? " follows the path inside the joint limits"
              : std::string(" is feasible and ") + to_string(choice.preference))
      << " (" << choice.candidates.size() << " branches found)";
  o << (none ? "; the pose is probably out of reach" : ":");
  size_t far = 0;
  for (size_t k = 0; k < choice.candidates.size(); ++k) {
    const BranchCandidate& c = choice.candidates[k];
    o << (k ? "; " : " ") << describe(c, static_cast<int>(k)) << ": " << c.rejected;
    if (c.s > choice.candidates[far].s) far = k;
  }
  if (none) throw PathError(o.str(), 0.0, 0);
  const BranchCandidate& f = choice.candidates[far];
  throw PathError(o.str(), f.s, f.segment, f.joint);
}

// Follow candidate c along the path: its margin, or why it fails; the best feasible path kept.
void follow(const RobotModel& robot, const Path& path, const IkOptions& options,
            std::unique_ptr<detail::ThreadPool>& pool, BranchCandidate& c,
            std::shared_ptr<const JointPath>& jp) {
  try {
    jp = std::make_shared<const JointPath>(robot, path, c.q_start, options, pool);
    c.feasible = true;
    c.margin = limit_margin(*jp, robot.spec(), c.margin_joint);
    c.min_sigma = jp->diagnostics().min_sigma;
  } catch (const PathError& e) {
    c.margin = c.min_sigma = std::numeric_limits<double>::quiet_NaN();
    c.rejected = e.what();
    c.joint = e.joint;
    c.s = e.s;
    c.segment = e.segment;
  }
}

// Whether feasible candidate c beats b: well-conditioned (sigma_min >= ill_conditioned_tol) first,
// then the larger joint-limit margin (a tie keeps b, the first found).
bool better(const BranchCandidate& c, const BranchCandidate& b, const IkOptions& options) {
  const bool cw = c.min_sigma >= options.ill_conditioned_tol, bw = b.min_sigma >= options.ill_conditioned_tol;
  return cw != bw ? cw : c.margin > b.margin;
}

// Why feasible candidate c lost to the chosen one.
std::string why_not(const BranchCandidate& c, const BranchCandidate& win, const IkOptions& options) {
  std::ostringstream o;
  if (c.min_sigma < options.ill_conditioned_tol && win.min_sigma >= options.ill_conditioned_tol)
    o << "passes near a singularity: smallest singular value of J " << detail::num(c.min_sigma, 4)
      << " < ik.ill_conditioned_tol " << detail::num(options.ill_conditioned_tol)
      << " (the chosen: " << detail::num(win.min_sigma, 4) << ")";
  else
    o << "smaller joint-limit margin " << detail::num(c.margin, 4) << " rad (joint " << c.margin_joint + 1
      << ") than the chosen " << detail::num(win.margin, 4) << " rad";
  return o.str();
}

}  // namespace

namespace detail {

std::vector<VectorX> branch_seeds(const RobotModel& robot) {
  const int n = robot.dof();
  std::vector<VectorX> seeds(1, VectorX::Zero(n));
  for (int i = 0; i < n; ++i) {
    const int per = i < 3 ? 3 : 2;
    double lo = 0.0, hi = 0.0;
    seed_range(robot.spec().joints[static_cast<size_t>(i)], lo, hi);
    std::vector<VectorX> next;
    for (const VectorX& s : seeds)
      for (int k = 0; k < per; ++k) {
        VectorX q = s;
        q(i) = lo + (k + 0.5) * (hi - lo) / per;
        next.push_back(q);
      }
    seeds.swap(next);
  }
  return seeds;
}

}  // namespace detail

BranchChoice choose_ik_branch(const RobotModel& robot, const Path& path, const IkOptions& options,
                              std::unique_ptr<detail::ThreadPool>& pool,
                              std::shared_ptr<const JointPath>& path_out) {
  detail::require(robot.dof() == 6 && options.task == IkTask::pose, "JointPath.q_seed", [&] {
    return "expected a seed of " + std::to_string(robot.dof()) +
           " values [rad] (the IK branch is chosen automatically only for a 6-joint robot and task pose)";
  });
  BranchChoice choice;
  choice.preference = options.branch;
  choice.candidates = start_branches(robot, path, options, choice.starts);
  for (BranchCandidate& c : choice.candidates) {
    std::shared_ptr<const JointPath> jp;
    follow(robot, path, options, pool, c, jp);
    if (!c.feasible) continue;
    if (!matches(c, options.branch)) {
      c.rejected = std::string("not ") + to_string(options.branch);
      continue;
    }
    if (choice.chosen < 0 || better(c, choice.candidates[static_cast<size_t>(choice.chosen)], options)) {
      choice.chosen = static_cast<int>(&c - choice.candidates.data());
      path_out = jp;
    }
  }
  if (choice.chosen < 0) no_branch(choice);
  const BranchCandidate& win = choice.candidates[static_cast<size_t>(choice.chosen)];
  for (BranchCandidate& c : choice.candidates)
    if (c.feasible && c.rejected.empty() && &c != &win) c.rejected = why_not(c, win, options);
  return choice;
}

}  // namespace tetraj
