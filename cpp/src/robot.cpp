#include "tetraj/robot.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntarrayvel.hpp>
#include <limits>
#include <stdexcept>

#include "check.hpp"
#include "kdl_convert.hpp"

namespace tetraj {
namespace {

using detail::expected;
using detail::fail;
using detail::num;

// field is relative to RobotSpec ("links[2].inertia"); "dh/frames" and "joints[i].q_min/q_max" name a
// pair of fields that only together are wrong.
// The InputError field of a RobotSpec field ("links[2].inertia" -> "RobotSpec.links[2].inertia").
std::string spec_field(const std::string& field) { return "RobotSpec." + field; }

void check_finite(double v, const std::string& field) {
  if (!std::isfinite(v)) fail(spec_field(field), expected("a finite number", num(v)));
}

void check_rotation(const Matrix3& R, const std::string& field) {
  if (!is_rotation(R))
    fail(spec_field(field), expected("a rotation matrix (orthonormal to 1e-9, det +1)", format_matrix(R)));
}

// Symmetric, positive semi-definite and physical (each principal moment at most the sum of the
// other two), each to a relative 1e-12.
void check_inertia(const Matrix3& I, const std::string& field) {
  if (!I.allFinite() || (I - I.transpose()).norm() > 1e-12 * (1 + I.norm()))
    fail(spec_field(field), expected("a symmetric 3x3 inertia [kg m^2]", format_matrix(I)));
  Eigen::SelfAdjointEigenSolver<Matrix3> eig(I);
  const Eigen::Vector3d e = eig.eigenvalues();
  const double tol = 1e-12 * (1 + e.cwiseAbs().maxCoeff());
  if (e.minCoeff() < -tol)
    fail(spec_field(field), expected("a positive semi-definite inertia [kg m^2]",
                                     format_matrix(I) + " (smallest eigenvalue " + num(e.minCoeff()) + ")"));
  if (e(0) + e(1) < e(2) - tol || e(0) + e(2) < e(1) - tol || e(1) + e(2) < e(0) - tol)
    fail(spec_field(field), expected("a physical inertia", "principal moments " + format_vector(e) +
                                                               " violating the triangle inequality"));
}

void check_payload(const LinkInertia& P) {
  if (!std::isfinite(P.mass) || P.mass < 0)
    fail(spec_field("payload.mass"), expected("a finite mass >= 0 [kg]", num(P.mass)));
  if (!P.com.allFinite())
    fail(spec_field("payload.com"),
         expected("finite coordinates in the tool frame [m]", format_vector(P.com)));
  check_inertia(P.inertia, "payload.inertia");
}

void validate(const RobotSpec& s) {
  if (!s.dh.empty() && !s.frames.empty())
    fail(spec_field("dh/frames"),
         expected(
             "exactly one of dh (D-H rows) and frames (general joints); the other empty",
             std::to_string(s.dh.size()) + " D-H rows and " + std::to_string(s.frames.size()) + " frames"));
  const bool general = s.dh.empty();
  const size_t n = general ? s.frames.size() : s.dh.size();
  if (n == 0)
    fail(spec_field("dh"), expected("at least one D-H row (or general joints in frames)", "0 rows"));
  const std::string per = general ? " (one per frame)" : " (one per D-H row)";
  if (s.links.size() != n)
    fail(spec_field("links"), expected(std::to_string(n) + per, std::to_string(s.links.size()) + " entries"));
  if (s.joints.size() != n)
    fail(spec_field("joints"),
         expected(std::to_string(n) + per, std::to_string(s.joints.size()) + " entries"));
  for (size_t i = 0; i < n; ++i) {
    const std::string k = "[" + std::to_string(i) + "]";
    if (general) {
      const JointFrame& f = s.frames[i];
      check_rotation(f.origin.R, "frames" + k + ".origin.R");
      if (!f.origin.p.allFinite())
        fail(spec_field("frames" + k + ".origin.p"), expected("finite [m]", "a non-finite vector"));
      if (!f.axis.allFinite() || std::abs(f.axis.norm() - 1.0) > 1e-9)
        fail(spec_field("frames" + k + ".axis"),
             expected("a unit vector (norm 1 to 1e-9)", format_vector(f.axis)));
    } else {
      check_finite(s.dh[i].alpha, "dh" + k + ".alpha");
      check_finite(s.dh[i].a, "dh" + k + ".a");
      check_finite(s.dh[i].d, "dh" + k + ".d");
      check_finite(s.dh[i].theta_offset, "dh" + k + ".theta_offset");
    }
    const LinkInertia& L = s.links[i];
    if (!std::isfinite(L.mass) || L.mass < 0)
      fail(spec_field("links" + k + ".mass"), expected("a finite mass >= 0 [kg]", num(L.mass)));
    if (!L.com.allFinite())
      fail(spec_field("links" + k + ".com"), expected("finite coordinates [m]", "a non-finite vector"));
    check_inertia(L.inertia, "links" + k + ".inertia");
    const JointLimits& J = s.joints[i];
    if (!(J.qd_max > 0)) fail(spec_field("joints" + k + ".qd_max"), expected("> 0 [rad/s]", num(J.qd_max)));
    if (!(J.qdd_max > 0))
      fail(spec_field("joints" + k + ".qdd_max"), expected("> 0 [rad/s^2]", num(J.qdd_max)));
    if (!(J.tau_max > 0)) fail(spec_field("joints" + k + ".tau_max"), expected("> 0 [N m]", num(J.tau_max)));
    if (!(J.jerk_max > 0))
      fail(spec_field("joints" + k + ".jerk_max"),
           expected("> 0 [rad/s^3] (+inf: no jerk limit)", num(J.jerk_max)));
    if (!std::isfinite(J.viscous) || J.viscous < 0)
      fail(spec_field("joints" + k + ".viscous"),
           expected("a finite number >= 0 [N m s/rad]", num(J.viscous)));
    if (std::isnan(J.q_min) || std::isnan(J.q_max) || !(J.q_min < J.q_max))
      fail(spec_field("joints" + k + ".q_min/q_max"),
           expected("q_min < q_max [rad]", "[" + num(J.q_min) + ", " + num(J.q_max) + "]"));
  }
  check_payload(s.payload);
  if (!s.gravity.allFinite()) fail(spec_field("gravity"), expected("finite [m/s^2]", "a non-finite vector"));
  check_rotation(s.tool.R, "tool.R");
  if (!s.tool.p.allFinite()) fail(spec_field("tool.p"), expected("finite [m]", "a non-finite vector"));
}

}  // namespace

RobotModel::RobotModel(RobotSpec spec) {
  validate(spec);
  spec_ = std::make_shared<const RobotSpec>(std::move(spec));
}

#define TETRAJ_LIMIT_VECTOR(NAME)                                                      \
  VectorX RobotModel::NAME() const {                                                   \
    VectorX v(dof());                                                                  \
    for (int i = 0; i < dof(); ++i) v(i) = spec_->joints[static_cast<size_t>(i)].NAME; \
    return v;                                                                          \
  }
TETRAJ_LIMIT_VECTOR(qd_max)
TETRAJ_LIMIT_VECTOR(qdd_max)
TETRAJ_LIMIT_VECTOR(tau_max)
TETRAJ_LIMIT_VECTOR(viscous)
TETRAJ_LIMIT_VECTOR(jerk_max)
#undef TETRAJ_LIMIT_VECTOR

bool RobotModel::has_jerk_limit() const {
  for (const JointLimits& J : spec_->joints)
    if (std::isfinite(J.jerk_max)) return true;
  return false;
}

namespace {
// Mass properties as KDL's RigidBodyInertia (mass, com, rotational inertia about the com).
KDL::RigidBodyInertia to_kdl_inertia(const LinkInertia& L) {
  const Matrix3& I = L.inertia;
  return KDL::RigidBodyInertia(L.mass, detail::to_kdl(L.com),
                               KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}
}  // namespace

// The chain lives in stable storage and the solvers, which keep a reference to it, are built after.
struct RobotSolver::Impl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacDotSolver> jacdot;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;  // the reference route only (kdl_fk_jacobian)
  std::unique_ptr<KDL::ChainIdSolver_RNE> id;     // the reference route only (kdl_rnea)
  KDL::JntArray q;
  KDL::JntArrayVel qv;
  VectorX mu;
  int n;
  // The same chain for fk_jacobian() in plain Eigen (KDL's FK + JntToJac cost ~8x more): joint i's
  // pose in link i-1 is F0_i Rot(axis_i, q_i), axis_i in F0_i's frame (z for D-H rows), then the tool.
  std::vector<Pose> f0;
  std::vector<Vector3> axis_local;
  Pose tool;
  // Per joint: the axis is z (every D-H row: the joint's rotation mixes two columns), and F0's rotation
  // is about x (1 and zeros in its first row and column: a D-H row without theta_offset), so that R F0.R
  // changes two columns only. The shortcuts skip only products by exact zeros and ones: they give the
  // values of the full products.
  std::vector<char> z_axis, x_rotation;
  // cos and sin of q_i as last used (bit-equal q_i reuses them): the IK's last FK and the RNEA at its
  // solution share them, as do the RNEA calls of one configuration.
  std::vector<double> ang_q, ang_c, ang_s;
  // Each link's mass, first moment m c and rotational inertia about its frame's origin (payload
  // included: KDL's RigidBodyInertia), for rnea() in Eigen; gravity in the base frame.
  std::vector<double> mass;
  std::vector<Vector3> moment;
  std::vector<Matrix3> inertia_o;
  Vector3 gravity;
  std::vector<Matrix3> rot;  // rnea()'s scratch: link rotations, forces and moments per link
  std::vector<Vector3> force, torque;
  std::vector<Vector3> force_a, torque_a, force_b, torque_b;  // path_terms()' other two right-hand sides

  explicit Impl(const RobotSpec& s) : n(s.dof()) {
    for (size_t i = 0; i < static_cast<size_t>(n); ++i) {
      const LinkInertia& L = s.links[i];
      // The joint rotates about the axis of F0 (the joint frame in the previous link frame), after F0's
      // rotation. Modified D-H: F0 = RotX(alpha) TransX(a) RotZ(offset) TransZ(d), axis z (Joint(RotZ)
      // would rotate before alpha and be wrong). General form (URDF): F0 = origin, axis given.
      KDL::Frame F0;
      KDL::Vector axis;
      if (s.dh.empty()) {
        F0 = detail::to_kdl(s.frames[i].origin);
        axis = F0.M * detail::to_kdl(s.frames[i].axis);
      } else {
        const DhRow& r = s.dh[i];
        F0 = KDL::Frame::DH_Craig1989(r.a, r.alpha, r.d, r.theta_offset);
        axis = F0.M.UnitZ();
      }
      f0.push_back(detail::from_kdl(F0));
      axis_local.push_back(s.dh.empty() ? s.frames[i].axis : Vector3::UnitZ());
      KDL::RigidBodyInertia inertia = to_kdl_inertia(L);
      // The payload is given in the tool frame: moved into the last link frame and added to that link.
      if (i + 1 == static_cast<size_t>(n) && s.payload.mass > 0)
        inertia = inertia + detail::to_kdl(s.tool) * to_kdl_inertia(s.payload);
      // KDL::Segment stores f_tip relative to joint.pose(0), so passing F0 gives pose(q) = F0 Rot(axis, q).
      chain.addSegment(KDL::Segment(KDL::Joint(F0.p, axis, KDL::Joint::RotAxis), F0, inertia));
      mass.push_back(inertia.getMass());
      moment.push_back(inertia.getMass() * detail::from_kdl(inertia.getCOG()));
      const KDL::RotationalInertia Io = inertia.getRotationalInertia();  // about the frame's origin
      Matrix3 I;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) I(r, c) = Io.data[3 * r + c];
      inertia_o.push_back(I);
    }
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), detail::to_kdl(s.tool)));
    tool = s.tool;
    gravity = s.gravity;
    for (size_t i = 0; i < static_cast<size_t>(n); ++i) {
      const Matrix3& F = f0[i].R;
      z_axis.push_back(axis_local[i] == Vector3::UnitZ());
      x_rotation.push_back(F(0, 0) == 1.0 && F(0, 1) == 0.0 && F(0, 2) == 0.0 && F(1, 0) == 0.0 &&
                           F(2, 0) == 0.0);
    }
    ang_q.assign(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
    ang_c.assign(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
    ang_s.assign(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
    rot.resize(static_cast<size_t>(n));
    for (std::vector<Vector3>* v : {&force, &torque, &force_a, &torque_a, &force_b, &torque_b})
      v->resize(static_cast<size_t>(n));
    fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain);
    jacdot = std::make_unique<KDL::ChainJntToJacDotSolver>(chain);
    jacdot->setHybridRepresentation();
    q.resize(n);
    qv.resize(n);
    mu.resize(n);
    for (int i = 0; i < n; ++i) mu(i) = s.joints[static_cast<size_t>(i)].viscous;
  }

  void check_size(const VectorX& src, const char* name) const {
    detail::require(src.size() == n, std::string("RobotSolver.") + name, [&] {
      return expected(std::to_string(n) + " values (one per joint)", std::to_string(src.size()));
    });
  }
  void set(KDL::JntArray& dst, const VectorX& src, const char* name) const {
    check_size(src, name);
    dst.data = src;
  }

  // cos and sin of every q_i into ang_c, ang_s (recomputed only where q_i differs bit for bit).
  void angles(const VectorX& q) {
    for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
      const double v = q(static_cast<Eigen::Index>(k));
      if (std::memcmp(&v, &ang_q[k], sizeof v) != 0) {
        ang_q[k] = v;
        ang_c[k] = std::cos(v);
        ang_s[k] = std::sin(v);
      }
    }
  }

  // Joint k's rotation Rot(axis_k, q_k) from its cos c and sin s: Eigen's AngleAxis formula.
  Matrix3 axis_rotation(size_t k, double c, double s) const {
    const Vector3& a = axis_local[k];
    const Vector3 sa = s * a, ca = (1.0 - c) * a;
    Matrix3 M;
    M(0, 1) = ca.x() * a.y() - sa.z();
    M(1, 0) = ca.x() * a.y() + sa.z();
    M(0, 2) = ca.x() * a.z() + sa.y();
    M(2, 0) = ca.x() * a.z() - sa.y();
    M(1, 2) = ca.y() * a.z() - sa.x();
    M(2, 1) = ca.y() * a.z() + sa.x();
    M.diagonal() = ca.cwiseProduct(a).array() + c;
    return M;
  }

  // Link k's rotation in link k-1: F0_k.R Rot(axis_k, q_k), from the cached cos and sin.
  Matrix3 link_rotation(size_t k) const {
    const Matrix3& F = f0[k].R;
    const double c = ang_c[k], s = ang_s[k];
    if (!z_axis[k]) return F * axis_rotation(k, c, s);
    Matrix3 R;  // F Rot(z, q): Rot(z, q) = [c -s 0; s c 0; 0 0 (1 - c) + c] (as axis_rotation gives it)
    R.col(0) = c * F.col(0) + s * F.col(1);
    R.col(1) = c * F.col(1) - s * F.col(0);
    R.col(2) = ((1.0 - c) + c) * F.col(2);
    return R;
  }

  // Recursive Newton-Euler in link frames: velocities and accelerations out (the base accelerates at
  // -gravity), forces and moments about each link origin back; tau_i = axis_i . n_i.
  void inverse_dynamics(const VectorX& q, const VectorX& qd, const VectorX& qdd, VectorX& tau) {
    check_size(q, "q");
    check_size(qd, "qd");
    check_size(qdd, "qdd");
    angles(q);
    std::vector<Matrix3>& R = rot;
    std::vector<Vector3>&f = force, &m = torque;
    Vector3 w = Vector3::Zero(), dw = Vector3::Zero(), a = -gravity;
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      R[k] = link_rotation(k);
      const Vector3& z = axis_local[k];
      a = R[k].transpose() * (a + dw.cross(f0[k].p) + w.cross(w.cross(f0[k].p)));
      const Vector3 w_in = R[k].transpose() * w;
      w = w_in + qd(i) * z;
      dw = R[k].transpose() * dw + qdd(i) * z + w_in.cross(qd(i) * z);
      const Vector3& h = moment[k];
      f[k] = mass[k] * a + dw.cross(h) + w.cross(w.cross(h));
      m[k] = inertia_o[k] * dw + w.cross(inertia_o[k] * w) + h.cross(a);
    }
    tau.resize(n);
    backward(f, m, tau);
  }

  // The three RNEA of the structured coefficients in one pass (RobotSolver::path_terms): the rotations
  // once; c with gravity alone (w = dw = 0), a = M g1 (w = 0, no gravity), b = M g2 + C(g1) g1 (no
  // gravity), each recursion with the terms its zeros leave.
  void path_terms(const VectorX& q, const VectorX& g1, const VectorX& g2, VectorX& a, VectorX& b,
                  VectorX& c) {
    check_size(q, "q");
    check_size(g1, "g1");
    check_size(g2, "g2");
    angles(q);
    std::vector<Matrix3>& R = rot;
    Vector3 lc = -gravity, la = Vector3::Zero(), dwa = Vector3::Zero();  // c: acceleration; a: its and dw
    Vector3 lb = Vector3::Zero(), w = Vector3::Zero(), dwb = Vector3::Zero();  // b
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      R[k] = link_rotation(k);
      const Matrix3 Rt = R[k].transpose();
      const Vector3 &z = axis_local[k], &p = f0[k].p, &h = moment[k];
      const Matrix3& I = inertia_o[k];
      lc = Rt * lc;
      la = Rt * (la + dwa.cross(p));
      dwa = Rt * dwa + g1(i) * z;
      lb = Rt * (lb + dwb.cross(p) + w.cross(w.cross(p)));
      const Vector3 w_in = Rt * w;
      w = w_in + g1(i) * z;
      dwb = Rt * dwb + g2(i) * z + w_in.cross(g1(i) * z);
      force[k] = mass[k] * lc;
      torque[k] = h.cross(lc);
      force_a[k] = mass[k] * la + dwa.cross(h);
      torque_a[k] = I * dwa + h.cross(la);
      force_b[k] = mass[k] * lb + dwb.cross(h) + w.cross(w.cross(h));
      torque_b[k] = I * dwb + w.cross(I * w) + h.cross(lb);
    }
    a.resize(n);
    b.resize(n);
    c.resize(n);
    backward(force, torque, c);
    backward(force_a, torque_a, a);
    backward(force_b, torque_b, b);
  }

  // The backward recursion of the RNEA from the links' own forces f and moments m (overwritten with the
  // totals), with the rotations of the forward pass in rot: tau_i = axis_i . m_i.
  void backward(std::vector<Vector3>& f, std::vector<Vector3>& m, VectorX& tau) const {
    for (int i = n - 1; i >= 0; --i) {
      const size_t k = static_cast<size_t>(i);
      if (i + 1 < n) {
        const Vector3 fc = rot[k + 1] * f[k + 1];
        f[k] += fc;
        m[k] += rot[k + 1] * m[k + 1] + f0[k + 1].p.cross(fc);
      }
      tau(i) = axis_local[k].dot(m[k]);
    }
  }

  // The tool pose at q and, when J is given, the geometric Jacobian (tool point, base frame) that KDL's
  // ChainJntToJacSolver returns: column i = [z_i x (p - o_i); z_i], o_i the origin of joint frame i.
  void forward(const VectorX& q, Pose& pose, Matrix6X* J) {
    check_size(q, "q");
    angles(q);
    Matrix3 R = Matrix3::Identity();
    Vector3 p = Vector3::Zero();
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      const Pose& F = f0[k];
      p += R * F.p;
      if (x_rotation[k]) {  // R F.R with F.R = [1 0 0; 0 c -s; 0 s c]: the first column stays
        const Vector3 y = R.col(1), z = R.col(2);
        R.col(1) = F.R(1, 1) * y + F.R(2, 1) * z;
        R.col(2) = F.R(1, 2) * y + F.R(2, 2) * z;
      } else {
        R = R * F.R;
      }
      const Vector3& a = axis_local[k];
      const double c = ang_c[k], sn = ang_s[k];
      if (z_axis[k]) {  // the D-H case: a rotation about z
        const Vector3 x = R.col(0), y = R.col(1);
        R.col(0) = c * x + sn * y;
        R.col(1) = c * y - sn * x;
      } else {
        R = R * axis_rotation(k, c, sn);
      }
      if (J) {
        J->block<3, 1>(3, i) = z_axis[k] ? Vector3(R.col(2)) : Vector3(R * a);
        J->block<3, 1>(0, i) = p;  // o_i for now; made z_i x (p_tool - o_i) below
      }
    }
    pose.p = p + R * tool.p;
    pose.R = R * tool.R;
    if (!J) return;
    for (int i = 0; i < n; ++i) {
      const Vector3 r = pose.p - J->block<3, 1>(0, i);
      J->block<3, 1>(0, i) = Vector3(J->block<3, 1>(3, i)).cross(r);
    }
  }
};

RobotSolver::RobotSolver(const RobotModel& model)
    : model_(model), impl_(std::make_unique<Impl>(model.spec())) {}
RobotSolver::~RobotSolver() = default;
RobotSolver::RobotSolver(RobotSolver&&) noexcept = default;
RobotSolver& RobotSolver::operator=(RobotSolver&&) noexcept = default;

Pose RobotSolver::fk(const VectorX& q) {
  Pose P;
  impl_->forward(q, P, nullptr);
  return P;
}

Pose RobotSolver::link_pose(const VectorX& q, int i) {
  detail::require(i >= 0 && i <= dof(), "RobotSolver.link_pose.i",
                  [&] { return expected("in [0, " + std::to_string(dof()) + "]", std::to_string(i)); });
  impl_->set(impl_->q, q, "q");
  KDL::Frame F = KDL::Frame::Identity();
  if (i > 0) impl_->fk->JntToCart(impl_->q, F, i);
  return detail::from_kdl(F);
}

Matrix6X RobotSolver::jacobian(const VectorX& q) {
  Pose P;
  Matrix6X J(6, dof());
  fk_jacobian(q, P, J);
  return J;
}

void RobotSolver::fk_jacobian(const VectorX& q, Pose& pose, Matrix6X& J) {
  J.resize(6, dof());
  impl_->forward(q, pose, &J);
}

Vector6 RobotSolver::jdot_qdot(const VectorX& q, const VectorX& qd) {
  impl_->set(impl_->qv.q, q, "q");
  impl_->set(impl_->qv.qdot, qd, "qd");
  KDL::Twist t;
  impl_->jacdot->JntToJacDot(impl_->qv, t);
  Vector6 out;
  out << t.vel.x(), t.vel.y(), t.vel.z(), t.rot.x(), t.rot.y(), t.rot.z();
  return out;
}

Matrix6X RobotSolver::jacobian_dot(const VectorX& q, const VectorX& qd) {
  impl_->set(impl_->qv.q, q, "q");
  impl_->set(impl_->qv.qdot, qd, "qd");
  KDL::Jacobian jd(static_cast<unsigned int>(dof()));
  impl_->jacdot->JntToJacDot(impl_->qv, jd);
  return jd.data;
}

void RobotSolver::kdl_fk_jacobian(const VectorX& q, Pose& pose, Matrix6X& J) {
  impl_->set(impl_->q, q, "q");
  KDL::Frame F;
  impl_->fk->JntToCart(impl_->q, F);
  KDL::Jacobian jk(static_cast<unsigned int>(dof()));
  if (!impl_->jac) impl_->jac = std::make_unique<KDL::ChainJntToJacSolver>(impl_->chain);
  impl_->jac->JntToJac(impl_->q, jk);
  pose = detail::from_kdl(F);
  J = jk.data;
}

void RobotSolver::kdl_rnea(const VectorX& q, const VectorX& qd, const VectorX& qdd, VectorX& tau) {
  const unsigned int n = static_cast<unsigned int>(dof());
  KDL::JntArray kq(n), kqd(n), kqdd(n), kt(n);
  impl_->set(kq, q, "q");
  impl_->set(kqd, qd, "qd");
  impl_->set(kqdd, qdd, "qdd");
  const KDL::Wrenches none(impl_->chain.getNrOfSegments(), KDL::Wrench::Zero());
  if (!impl_->id)
    impl_->id = std::make_unique<KDL::ChainIdSolver_RNE>(impl_->chain, detail::to_kdl(impl_->gravity));
  if (impl_->id->CartToJnt(kq, kqd, kqdd, none, kt) < 0)
    throw std::runtime_error("RobotSolver.kdl_rnea: KDL's ChainIdSolver_RNE failed");
  tau = kt.data;
}

void RobotSolver::rnea(const VectorX& q, const VectorX& qd, const VectorX& qdd, VectorX& tau) {
  impl_->inverse_dynamics(q, qd, qdd, tau);
}

void RobotSolver::path_terms(const VectorX& q, const VectorX& g1, const VectorX& g2, VectorX& a, VectorX& b,
                             VectorX& c) {
  impl_->path_terms(q, g1, g2, a, b, c);
}

VectorX RobotSolver::rnea(const VectorX& q, const VectorX& qd, const VectorX& qdd) {
  VectorX tau(dof());
  rnea(q, qd, qdd, tau);
  return tau;
}

VectorX RobotSolver::inverse_dynamics(const VectorX& q, const VectorX& qd, const VectorX& qdd) {
  // rnea() has no joint damping: the viscous term of eq. (1) is added here.
  VectorX tau = rnea(q, qd, qdd);
  tau += impl_->mu.cwiseProduct(qd);
  return tau;
}

VectorX RobotSolver::gravity_torque(const VectorX& q) {
  const VectorX z = VectorX::Zero(dof());
  return rnea(q, z, z);
}

MatrixX RobotSolver::mass_matrix(const VectorX& q) {
  const int n = dof();
  const VectorX z = VectorX::Zero(n);
  const VectorX g = rnea(q, z, z);
  MatrixX M(n, n);
  VectorX e = VectorX::Zero(n), col(n);
  for (int i = 0; i < n; ++i) {
    e.setZero();
    e(i) = 1.0;
    rnea(q, z, e, col);
    M.col(i) = col - g;
  }
  return 0.5 * (M + M.transpose());
}

}  // namespace tetraj
