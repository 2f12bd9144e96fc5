/// @file ik_branch.hpp
/// The IK branch of a path chosen automatically (no seed given): the branches at the path's start from
/// a deterministic multi-start, each followed along the whole path, the one inside the joint limits
/// with the best margin (or a named preference) kept, well-conditioned branches before ill-conditioned
/// ones; the others reported with why they were rejected.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tetraj/enum_names.hpp"
#include "tetraj/ik.hpp"
#include "tetraj/joint_path.hpp"

namespace tetraj {

/// One IK branch at the start of the path and how it fared along the path.
struct BranchCandidate {
  VectorX q_start;              ///< the IK solution at s = 0 [rad]
  bool elbow_up = false;        ///< the elbow label (see IkBranch)
  bool wrist_positive = false;  ///< the wrist label (see IkBranch)
  bool feasible = false;        ///< followed along the whole path inside the joint limits
  /// Smallest distance of any joint to its position limits along the path [rad] (inf: no limits);
  /// NaN when not feasible.
  double margin = 0.0;
  /// Smallest singular value of J along the path (NaN when not feasible): a branch with it below
  /// IkOptions::ill_conditioned_tol is kept only when every feasible branch is.
  double min_sigma = 0.0;
  int margin_joint = -1;  ///< the joint (0-based) at that distance (-1: no limits)
  std::string rejected;   ///< why it was not chosen (the PathError, or "margin ... < ..."); empty: chosen
  int joint = -1;         ///< joint of the PathError that rejected it (a joint limit), else -1
  double s = 0.0;         ///< where it failed along the path [m]
  int segment = 0;        ///< on which segment (0-based)
};

/// The automatic choice: the candidates in the order of their seeds and the chosen one.
struct BranchChoice {
  std::vector<BranchCandidate> candidates;
  int chosen = -1;  ///< index into candidates
  int starts = 0;   ///< IK starts tried at s = 0
  IkBranch preference = IkBranch::automatic;
};

namespace detail {
/// The multi-start seeds over the joint ranges (documented in docs/robots.md): for each joint, `per`
/// values at the centres of `per` equal parts of [q_min, q_max] ([-pi, pi] for an unlimited joint), 3 on
/// joints 1-3 and 2 on joints 4-6 (216 for a 6R arm), in lexicographic order.
std::vector<VectorX> branch_seeds(const RobotModel& robot);
}  // namespace detail

/// Choose the branch (see the file comment) by options.branch. Serial and deterministic: the thread
/// count of `options` only splits each followed path's derivatives, bit for bit the same. The JointPath
/// of the chosen branch is returned in `path_out` (built on `pool`).
/// @throws InputError ("JointPath.q_seed") for a robot other than 6 joints or a task other than pose.
/// @throws PathError when no branch at the start is reached (the start is out of reach), or no branch
///         is followed inside the limits / none matches the preference (naming every candidate's reason).
BranchChoice choose_ik_branch(const RobotModel& robot, const Path& path, const IkOptions& options,
                              std::unique_ptr<detail::ThreadPool>& pool,
                              std::shared_ptr<const JointPath>& path_out);

}  // namespace tetraj
