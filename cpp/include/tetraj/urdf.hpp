/// @file urdf.hpp
/// A serial chain from a URDF robot description (parsed by urdfdom), as a general-form RobotSpec.
#pragma once

#include <string>
#include <vector>

#include "tetraj/robot.hpp"

namespace tetraj {

/// How robot_from_urdf reads a URDF.
struct UrdfOptions {
  std::string base_link;  ///< link that becomes the base frame (required)
  std::string tip_link;   ///< link whose frame becomes the tool frame (required; below base_link)
  /// tetraj models viscous friction only (eq. (1)). A joint with a nonzero `<dynamics friction>`
  /// (Coulomb) is refused unless this is true, in which case that friction is dropped.
  bool ignore_coulomb_friction = false;
};

/// A chain read from a URDF: the spec and where its parts came from.
struct UrdfChain {
  /// General-form spec (`frames`, not `dh`), one entry per moving joint between base_link and tip_link:
  /// frames[i].origin = the joint's `<origin>` with the fixed joints before it folded in, axis = its
  /// unit `<axis>`; links[i] = the rigid body moved by joint i (its child link plus every link attached
  /// to it through fixed joints, `<inertial>` origin and rotation applied), in joint frame i; joints[i]:
  /// `<limit velocity>` -> qd_max, `effort` -> tau_max, `lower`/`upper` -> q_min/q_max (none for a
  /// continuous joint), `<dynamics damping>` -> viscous, qdd_max = +inf (URDF has no acceleration limits);
  /// a velocity or effort of 0 (or a missing `<limit>`) is kept as given (0) or +inf respectively, so
  /// the caller must supply it before RobotModel accepts the spec. tool = the fixed joints after the
  /// last moving joint up to tip_link. name = the URDF robot name.
  RobotSpec spec;
  std::vector<std::string> joint_names;  ///< URDF names of the n moving joints, base to tip
  std::vector<std::string> link_names;   ///< URDF child link of each moving joint
  /// Links hanging off the chain behind a moving joint that is not on it (e.g. gripper fingers):
  /// their mass is NOT in the model.
  std::vector<std::string> dropped_links;
};

/// Read the chain base_link -> tip_link of a URDF file.
/// Joints on the chain must be revolute, continuous or fixed; prismatic, floating, planar and mimic
/// joints are refused.
/// @throws InputError naming the file or link/joint, the value and what was expected.
UrdfChain robot_from_urdf_file(const std::string& path, const UrdfOptions& options);

/// Same as robot_from_urdf_file, from the XML text of a URDF.
UrdfChain robot_from_urdf_string(const std::string& xml, const UrdfOptions& options);

}  // namespace tetraj
