#include "bind.hpp"
#include "tetraj/robot.hpp"

namespace tetraj::python {
namespace {

// The plain values of a robot: RobotSpec and its rows.
void bind_spec(py::module_& m) {
  py::class_<DhRow> dh(m, "DhRow",
                       "Modified (Craig) D-H row: RotX(alpha) TransX(a) RotZ(q + theta_offset) TransZ(d).");
  keyword_init(dh, {"alpha", "a", "d", "theta_offset"})
      .def_readwrite("alpha", &DhRow::alpha, "alpha_{i-1} [rad]")
      .def_readwrite("a", &DhRow::a, "a_{i-1} [m]")
      .def_readwrite("d", &DhRow::d, "d_i [m]")
      .def_readwrite("theta_offset", &DhRow::theta_offset, "added to q_i [rad]");

  py::class_<JointFrame> frame(
      m, "JointFrame",
      "General revolute joint (as in URDF): link frame i = link frame i-1 * origin * "
      "Rot(axis, q_i).");
  keyword_init(frame, {"origin", "axis"})
      .def_readwrite("origin", &JointFrame::origin, "Joint frame i in link frame i-1 (Pose).");
  def_vector3(frame, "axis", &JointFrame::axis, "Unit rotation axis in joint frame i, (3,).");

  py::class_<LinkInertia> link(m, "LinkInertia",
                               "Mass [kg], centre of mass in link frame i [m], inertia about it [kg m^2].");
  keyword_init(link, {"mass", "com", "inertia"}).def_readwrite("mass", &LinkInertia::mass, "[kg]");
  def_vector3(link, "com", &LinkInertia::com, "centre of mass (3,) in link frame i [m]");
  def_matrix3(link, "inertia", &LinkInertia::inertia,
              "(3,3) about the centre of mass, link frame axes [kg m^2]");

  py::class_<JointLimits> limits(m, "JointLimits",
                                 "Per-joint bounds |qd| [rad/s], |qdd| [rad/s^2], |tau| [N m], viscous mu "
                                 "[N m s/rad], position limits [rad], |q'''| [rad/s^3] (inf: none).");
  keyword_init(limits, {"qd_max", "qdd_max", "tau_max", "viscous", "q_min", "q_max", "jerk_max"})
      .def_readwrite("qd_max", &JointLimits::qd_max)
      .def_readwrite("qdd_max", &JointLimits::qdd_max)
      .def_readwrite("tau_max", &JointLimits::tau_max)
      .def_readwrite("viscous", &JointLimits::viscous)
      .def_readwrite("q_min", &JointLimits::q_min)
      .def_readwrite("q_max", &JointLimits::q_max)
      .def_readwrite("jerk_max", &JointLimits::jerk_max, "|q'''| bound [rad/s^3]; inf: no jerk limit");

  py::class_<RobotSpec> spec(
      m, "RobotSpec",
      "Everything that defines a robot (plain values; validated by RobotModel). Exactly one "
      "of dh (modified D-H rows) and frames (general joints) is non-empty.");
  keyword_init(spec)
      .def_readwrite("name", &RobotSpec::name)
      .def_readwrite("dh", &RobotSpec::dh)
      .def_readwrite("links", &RobotSpec::links)
      .def_readwrite("joints", &RobotSpec::joints)
      .def_readwrite("tool", &RobotSpec::tool, "Tool frame in the last link frame.")
      .def_readwrite("frames", &RobotSpec::frames, "General joints (JointFrame), or empty when dh is used.")
      .def_readwrite("payload", &RobotSpec::payload,
                     "Payload carried by the tool (LinkInertia in the TOOL frame; mass 0: none), composed "
                     "onto the last link.")
      .def_property_readonly("dof", &RobotSpec::dof, "Number of joints n.");
  def_vector3(spec, "gravity", &RobotSpec::gravity, "(3,) [m/s^2], base frame");
}

// The validated model and its KDL solver.
void bind_model_and_solver(py::module_& m) {
  py::class_<RobotModel>(m, "RobotModel", "Immutable, validated robot model.")
      .def(py::init<RobotSpec>(), py::arg("spec"), "Raises ValueError naming the bad field.")
      .def_property_readonly("dof", &RobotModel::dof)
      .def_property_readonly(
          "spec", [](const RobotModel& m) { return m.spec(); },
          "A copy of the validated RobotSpec (editing it leaves the immutable model unchanged).")
      .def("qd_max", &RobotModel::qd_max, "(n,) [rad/s]")
      .def("qdd_max", &RobotModel::qdd_max, "(n,) [rad/s^2]")
      .def("tau_max", &RobotModel::tau_max, "(n,) [N m]")
      .def("viscous", &RobotModel::viscous, "(n,) [N m s/rad]")
      .def("jerk_max", &RobotModel::jerk_max, "(n,) [rad/s^3] (inf: no limit)")
      .def_property_readonly("has_jerk_limit", &RobotModel::has_jerk_limit,
                             "some joint has a finite jerk_max");

  py::class_<RobotSolver>(m, "RobotSolver", "Kinematics and dynamics (KDL); one per thread.")
      .def(py::init<const RobotModel&>(), py::arg("model"))
      .def_property_readonly("dof", &RobotSolver::dof)
      .def(
          "fk", [](RobotSolver& r, const py::object& q) { return r.fk(vecx_arg(q, "fk: q")); }, py::arg("q"),
          "Tool pose in the base frame; q (n,) [rad].")
      .def(
          "link_pose",
          [](RobotSolver& r, const py::object& q, int i) {
            return r.link_pose(vecx_arg(q, "link_pose: q"), i);
          },
          py::arg("q"), py::arg("i"), "Pose of link frame i (0 = base).")
      .def(
          "jacobian",
          [](RobotSolver& r, const py::object& q) { return r.jacobian(vecx_arg(q, "jacobian: q")); },
          py::arg("q"), "Geometric Jacobian (6,n) [v; w], base frame, tool point.")
      .def(
          "jdot_qdot",
          [](RobotSolver& r, const py::object& q, const py::object& qd) {
            return r.jdot_qdot(vecx_arg(q, "jdot_qdot: q"), vecx_arg(qd, "jdot_qdot: qd"));
          },
          py::arg("q"), py::arg("qd"), "Jdot(q, qd) qd, (6,).")
      .def(
          "jacobian_dot",
          [](RobotSolver& r, const py::object& q, const py::object& qd) {
            return r.jacobian_dot(vecx_arg(q, "jacobian_dot: q"), vecx_arg(qd, "jacobian_dot: qd"));
          },
          py::arg("q"), py::arg("qd"), "The matrix Jdot(q, qd), (6,n).")
      .def(
          "rnea",
          [](RobotSolver& r, const py::object& q, const py::object& qd, const py::object& qdd) {
            return r.rnea(vecx_arg(q, "rnea: q"), vecx_arg(qd, "rnea: qd"), vecx_arg(qdd, "rnea: qdd"));
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), "M qdd + C qd + G (no friction), (n,) [N m].")
      .def(
          "inverse_dynamics",
          [](RobotSolver& r, const py::object& q, const py::object& qd, const py::object& qdd) {
            return r.inverse_dynamics(vecx_arg(q, "inverse_dynamics: q"),
                                      vecx_arg(qd, "inverse_dynamics: qd"),
                                      vecx_arg(qdd, "inverse_dynamics: qdd"));
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), "Eq. (1): rnea + mu qd, (n,) [N m].")
      .def(
          "gravity_torque",
          [](RobotSolver& r, const py::object& q) {
            return r.gravity_torque(vecx_arg(q, "gravity_torque: q"));
          },
          py::arg("q"), "G(q), the holding torque, (n,) [N m].")
      .def(
          "mass_matrix",
          [](RobotSolver& r, const py::object& q) { return r.mass_matrix(vecx_arg(q, "mass_matrix: q")); },
          py::arg("q"), "M(q), (n,n) [kg m^2].");
}

}  // namespace

void bind_robot(py::module_& m) {
  bind_spec(m);
  bind_model_and_solver(m);
}

}  // namespace tetraj::python
