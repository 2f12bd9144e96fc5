#include "tetraj/urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include "check.hpp"

namespace tetraj {
namespace {

// field is where the mistake is: "UrdfOptions.<option>", "urdf.joints[<joint name>].<element>" or
// "urdf" (the document as a whole); the message reads "<field>: <detail>" like every other check.
using detail::fail;

std::string str(double v) { return detail::num(v); }

// urdfdom reports parse errors through console_bridge (to stderr by default). The library stays quiet:
// the messages are collected while parsing and put into the exception instead.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, const std::string& source) {
  // console_bridge's handler is process-global: one parse at a time.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string why = thrown;
    for (const std::string& m : handler.messages) why += (why.empty() ? "" : "; ") + m;
    fail("urdf", source + " is not a valid URDF" + (why.empty() ? std::string() : " (urdfdom: " + why + ")"));
  }
  return model;
}

Pose to_pose(const urdf::Pose& p) {
  Pose out;
  out.R = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
              .normalized()
              .toRotationMatrix();
  out.p = Vector3(p.position.x, p.position.y, p.position.z);
  return out;
}

Pose compose(const Pose& a, const Pose& b) { return Pose{a.R * b.R, a.R * b.p + a.p}; }

// Mass properties being accumulated in one frame: sum of m, m c, and inertias about that frame's origin.
struct Body {
  double mass = 0.0;
  Vector3 first = Vector3::Zero();  // sum m_k c_k
  Matrix3 about_origin = Matrix3::Zero();

  // Adds the <inertial> of a link whose frame is `T` in the accumulating frame.
  void add(const urdf::Inertial& in, const Pose& T) {
    const Pose F = compose(T, to_pose(in.origin));  // inertial frame in the accumulating frame
    Matrix3 Ic;
    Ic << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Matrix3 I = F.R * Ic * F.R.transpose();  // about the centre of mass, accumulating axes
    const Vector3& c = F.p;
    mass += in.mass;
    first += in.mass * c;
    about_origin +=
        I + in.mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());  // parallel axis
  }

  LinkInertia link() const {
    LinkInertia L;
    L.mass = mass;
    if (mass > 0) L.com = first / mass;
    L.inertia = about_origin - mass * (L.com.squaredNorm() * Matrix3::Identity() - L.com * L.com.transpose());
    L.inertia = 0.5 * (L.inertia + L.inertia.transpose());
    return L;
  }
};

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

// Adds `link` (frame T in the accumulating frame) and every link attached below it through fixed
// joints, except the child `skip` (the next link on the chain, accumulated on its own). Links behind
// a moving joint that is not on the chain go to `dropped` together with their subtrees.
void gather(const urdf::Link& link, const Pose& T, const std::string& skip, Body& body,
            std::vector<std::string>& dropped) {
  if (link.inertial) body.add(*link.inertial, T);
  for (const auto& child : link.child_links) {
    if (child->name == skip) continue;
    const urdf::Joint& j = *child->parent_joint;
    if (j.type == urdf::Joint::FIXED) {
      gather(*child, compose(T, to_pose(j.parent_to_joint_origin_transform)), "", body, dropped);
    } else {
      std::vector<const urdf::Link*> stack{child.get()};
      while (!stack.empty()) {
        const urdf::Link* l = stack.back();
        stack.pop_back();
        dropped.push_back(l->name);
        for (const auto& c : l->child_links) stack.push_back(c.get());
      }
    }
  }
}

std::string link_list(const urdf::ModelInterface& model) {
  std::vector<std::string> names;
  for (const auto& kv : model.links_) names.push_back(kv.first);
  std::string out;
  for (size_t i = 0; i < names.size() && i < 40; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > 40) out += ", ...";
  return out;
}

// The links from base_link down to tip_link.
std::vector<urdf::LinkConstSharedPtr> chain_links(const urdf::ModelInterface& model, const UrdfOptions& opt) {
  if (opt.base_link.empty())
    fail("UrdfOptions.base_link", "expected the name of a link, got an empty string");
  if (opt.tip_link.empty()) fail("UrdfOptions.tip_link", "expected the name of a link, got an empty string");
  const auto base = model.getLink(opt.base_link);
  if (!base)
    fail("UrdfOptions.base_link", "no link '" + opt.base_link + "' in robot '" + model.getName() +
                                      "' (links: " + link_list(model) + ")");
  const auto tip = model.getLink(opt.tip_link);
  if (!tip)
    fail("UrdfOptions.tip_link", "no link '" + opt.tip_link + "' in robot '" + model.getName() +
                                     "' (links: " + link_list(model) + ")");
  // Walking up from the tip.
  std::vector<urdf::LinkConstSharedPtr> path{tip};
  while (path.back() != base) {
    auto parent = path.back()->getParent();
    if (!parent)
      fail("UrdfOptions.tip_link",
           "'" + opt.tip_link + "' is not below base_link '" + opt.base_link +
               "' in the link tree (the chain must run from base_link down to tip_link; its root is '" +
               model.getRoot()->name + "')");
    path.push_back(parent);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// The JointLimits of a moving joint: <limit> and <dynamics>; what URDF does not give is +inf.
JointLimits joint_limits(const urdf::Joint& j, const UrdfOptions& opt, const std::string& jn,
                         const std::string& jf) {
  const double inf = std::numeric_limits<double>::infinity();
  JointLimits lim;
  if (j.limits) {
    lim.qd_max = j.limits->velocity;
    lim.tau_max = j.limits->effort;
    if (j.type == urdf::Joint::REVOLUTE) {
      if (!(j.limits->lower < j.limits->upper))
        fail(jf + ".limit", jn + ": <limit lower upper> = [" + str(j.limits->lower) + ", " +
                                str(j.limits->upper) +
                                "]: expected lower < upper (a joint that cannot move should be fixed)");
      lim.q_min = j.limits->lower;
      lim.q_max = j.limits->upper;
    }
  } else {
    lim.qd_max = inf;
    lim.tau_max = inf;
  }
  lim.qdd_max = inf;
  if (j.dynamics) {
    if (!(j.dynamics->damping >= 0))
      fail(jf + ".dynamics.damping",
           jn + ": <dynamics damping> = " + str(j.dynamics->damping) + ": expected >= 0 [N m s/rad]");
    lim.viscous = j.dynamics->damping;
    if (j.dynamics->friction != 0.0 && !opt.ignore_coulomb_friction)
      fail(jf + ".dynamics.friction",
           jn + ": <dynamics friction> = " + str(j.dynamics->friction) +
               " (Coulomb friction) is not modelled (tetraj has viscous friction only); set "
               "ignore_coulomb_friction "
               "to drop it");
  }
  return lim;
}

// The unit <axis> of a moving joint.
Vector3 joint_axis(const urdf::Joint& j, const std::string& jn, const std::string& jf) {
  const Vector3 axis(j.axis.x, j.axis.y, j.axis.z);
  if (!axis.allFinite() || axis.norm() < 1e-12)
    fail(jf + ".axis", jn + ": <axis> is zero (expected a nonzero direction)");
  return axis.normalized();
}

UrdfChain build(const urdf::ModelInterface& model, const UrdfOptions& opt) {
  const std::vector<urdf::LinkConstSharedPtr> path = chain_links(model, opt);
  UrdfChain out;
  RobotSpec& spec = out.spec;
  spec.name = model.getName();
  spec.tool = Pose{};

  // pending: fixed transform accumulated since the last moving joint (or the base).
  Pose pending;
  // Rigid body of the current moving link, in its joint frame; T_body = the current link in that frame.
  bool have_body = false;
  Body body;
  for (size_t k = 1; k < path.size(); ++k) {
    const urdf::Link& child = *path[k];
    const urdf::Joint& j = *child.parent_joint;
    const Pose origin = to_pose(j.parent_to_joint_origin_transform);
    const std::string jn = "joint '" + j.name + "'", jf = "urdf.joints[" + j.name + "]";
    if (j.mimic)
      fail(jf + ".mimic",
           jn + ": mimic joints are not supported on the chain (expected independent revolute joints)");
    const std::string next = k + 1 < path.size() ? path[k + 1]->name : std::string();
    if (j.type == urdf::Joint::FIXED) {
      pending = compose(pending, origin);
      // A link rigidly attached to the current moving link belongs to its body.
      if (have_body) gather(child, pending, next, body, out.dropped_links);
      continue;
    }
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS)
      fail(jf + ".type",
           jn + ": type " + type_name(j.type) +
               " is not supported (expected revolute, continuous or fixed joints between base_link and "
               "tip_link)");
    if (have_body) spec.links.push_back(body.link());
    body = Body{};
    have_body = true;

    JointFrame f;
    f.origin = compose(pending, origin);
    pending = Pose{};
    f.axis = joint_axis(j, jn, jf);
    spec.frames.push_back(f);
    spec.joints.push_back(joint_limits(j, opt, jn, jf));
    out.joint_names.push_back(j.name);
    out.link_names.push_back(child.name);
    gather(child, Pose{}, next, body, out.dropped_links);
  }
  if (!have_body)
    fail("UrdfOptions.base_link/tip_link", "no revolute or continuous joint between base_link '" +
                                               opt.base_link + "' and tip_link '" + opt.tip_link +
                                               "' (expected at least one)");
  spec.links.push_back(body.link());
  spec.tool = pending;
  return out;
}

}  // namespace

UrdfChain robot_from_urdf_string(const std::string& xml, const UrdfOptions& options) {
  const auto model = parse(xml, "the URDF text");
  return build(*model, options);
}

UrdfChain robot_from_urdf_file(const std::string& path, const UrdfOptions& options) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("robot_from_urdf_file.path", "cannot read the file '" + path + "'");
  std::ostringstream text;
  text << f.rdbuf();
  const auto model = parse(text.str(), "'" + path + "'");
  return build(*model, options);
}

}  // namespace tetraj
