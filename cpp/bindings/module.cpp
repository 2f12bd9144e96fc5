#include "bind.hpp"
#include "tetraj/types.hpp"

namespace py = pybind11;
using namespace tetraj;

PYBIND11_MODULE(_core, m) {
  m.doc() = "tetraj core (C++): robot, path, IK along the path, profile, evaluation and PSO. SI units, radians, "
            "modified D-H; trajectories are samples x joints.";
  m.attr("__version__") = TETRAJ_VERSION;

  // tetraj::Error -> _core.Error (RuntimeError); tetraj::PathError -> _core.PathError(Error) carrying s,
  // segment and joint. std::invalid_argument becomes ValueError (pybind11's default).
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<PathError> path_error(m, "PathError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const PathError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(path_error.ptr())(e.what());
      exc.attr("s") = e.s;
      exc.attr("segment") = e.segment;
      exc.attr("joint") = e.joint;
      PyErr_SetObject(path_error.ptr(), exc.ptr());
    } catch (const Error& e) {
      py::set_error(error, e.what());
    }
  });

  m.def("rot_x", &rot_x, py::arg("angle"), "Rotation matrix about x by angle [rad], (3,3).");
  m.def("rot_y", &rot_y, py::arg("angle"), "Rotation matrix about y by angle [rad], (3,3).");
  m.def("rot_z", &rot_z, py::arg("angle"), "Rotation matrix about z by angle [rad], (3,3).");
  m.def("rpy", &rpy, py::arg("roll"), py::arg("pitch"), py::arg("yaw"),
        "Rotation Rz(yaw) Ry(pitch) Rx(roll) [rad], (3,3).");

  py::class_<Pose>(m, "Pose", "Rigid transform: x_parent = R x_child + p.")
      .def(py::init([](const Matrix3& R, const Vector3& p) { return Pose{R, p}; }),
           py::arg("R") = Matrix3::Identity(), py::arg("p") = Vector3::Zero())
      .def_readwrite("R", &Pose::R, "Rotation matrix (3,3).")
      .def_readwrite("p", &Pose::p, "Translation (3,) [m].")
      .def("matrix", [](const Pose& P) {
        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
        T.topLeftCorner<3, 3>() = P.R;
        T.topRightCorner<3, 1>() = P.p;
        return T;
      }, "Homogeneous transform (4,4).");

  tetraj::python::bind_robot(m);
  tetraj::python::bind_urdf(m);
  tetraj::python::bind_path(m);
  tetraj::python::bind_problem(m);
  tetraj::python::bind_pso(m);
  tetraj::python::bind_timing(m);
}
