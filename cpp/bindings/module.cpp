#include "bind.hpp"
#include "tetraj/types.hpp"

namespace py = pybind11;
using namespace tetraj;

namespace {

Eigen::Matrix4d pose_matrix(const Pose& P) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = P.R;
  T.topRightCorner<3, 1>() = P.p;
  return T;
}

// Ctrl-C in the core's long loops (tetraj::check_interrupt): on Python's main thread (the only one
// that runs signal handlers), take the GIL and run them. A handler's exception (KeyboardInterrupt, or
// whatever a custom handler raises) is kept here while tetraj::Interrupted unwinds the core, and
// raised again by the translator below, which also clears the core's stop flag (pybind11 would
// bypass the translators for a py::error_already_set, leaving the flag set for the next call).
// Other threads never stop on their own: they stop when the main thread has seen the signal.
unsigned long main_thread_ident = 0;
PyObject* pending_type = nullptr;  // the handler's exception, owned (PyErr_Fetch), under the GIL
PyObject* pending_value = nullptr;
PyObject* pending_traceback = nullptr;

bool python_interrupt_check() {
  if (PyThread_get_thread_ident() != main_thread_ident) return false;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  Py_XDECREF(pending_type);
  Py_XDECREF(pending_value);
  Py_XDECREF(pending_traceback);
  PyErr_Fetch(&pending_type, &pending_value, &pending_traceback);
  return true;
}

// The exception a stopped call raises: the signal handler's, or KeyboardInterrupt.
void raise_interrupted() {
  if (pending_type) {
    PyErr_Restore(pending_type, pending_value, pending_traceback);  // steals the references
    pending_type = pending_value = pending_traceback = nullptr;
  } else {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
  }
}

void install_interrupt_check() {
  main_thread_ident =
      py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  set_interrupt_check(&python_interrupt_check);
}

// The exceptions of the module and the translator from the C++ ones.
void register_errors(py::module_& m) {
  // One hierarchy (docs/errors.md):
  //   Error(RuntimeError)              tetraj::Error: a well-formed request that cannot be carried out
  //   InputError(Error, ValueError)    tetraj::InputError / std::invalid_argument: bad input, named by field,
  //                                    value and expectation;
  //                                    .field (tetraj::InputError::field(), None for a plain
  //                                    std::invalid_argument) and .detail (the message without the field)
  //   PathError(Error, ValueError)     tetraj::PathError: the robot cannot follow the path; .s, .segment,
  //   .joint
  // The Python package adds ConfigError(InputError) for configuration files. Catching ValueError still
  // catches every bad input, catching Error every tetraj error.
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  auto subclass = [&m](const char* name, const char* doc) {
    py::tuple bases = py::make_tuple(error, py::reinterpret_borrow<py::object>(PyExc_ValueError));
    const std::string full = std::string("tetraj._core.") + name;
    PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
    if (!type) throw py::error_already_set();
    m.attr(name) = py::handle(type);  // the module holds a reference; `type` keeps ours for good
    return type;
  };
  // Raw pointers holding a reference that is never released: a static py::object would be decref'd
  // by a C++ static destructor after the interpreter has shut down.
  static PyObject* const input_error =
      subclass("InputError",
               "Bad input (a C++ tetraj::InputError or std::invalid_argument): the message names the "
               "field, the value and what was expected. Attributes: field (the C++ field path, e.g. "
               "'TimingBox.alpha2', or None) and detail (the message without the field).");
  // Class-level defaults, for an InputError raised from Python code.
  py::setattr(py::handle(input_error), "field", py::none());
  py::setattr(py::handle(input_error), "detail", py::none());
  static PyObject* const path_error =
      subclass("PathError",
               "The robot cannot follow the path; attributes s [m], segment and joint (0-based, -1: "
               "none) say where.");
  py::register_exception_translator([](std::exception_ptr p) {
    clear_interrupt();  // any exception ends the call; a stop request was for this call only
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Interrupted&) {
      raise_interrupted();
    } catch (const PathError& e) {
      py::object exc = py::handle(path_error)(e.what());
      exc.attr("s") = e.s;
      exc.attr("segment") = e.segment;
      exc.attr("joint") = e.joint;
      PyErr_SetObject(path_error, exc.ptr());
    } catch (const Error& e) {
      py::set_error(error, e.what());
    } catch (const InputError& e) {
      py::object exc = py::handle(input_error)(e.what());
      exc.attr("field") = e.field();
      exc.attr("detail") = e.detail();
      PyErr_SetObject(input_error, exc.ptr());
    } catch (const std::invalid_argument& e) {
      py::object exc = py::handle(input_error)(e.what());
      exc.attr("field") = py::none();
      exc.attr("detail") = e.what();
      PyErr_SetObject(input_error, exc.ptr());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "tetraj core (C++): robot, path, IK along the path, profile, evaluation and PSO. SI units, radians, "
      "modified D-H; trajectories are samples x joints.";
  m.attr("__version__") = TETRAJ_VERSION;

  register_errors(m);
  install_interrupt_check();

  m.def("rot_x", &rot_x, py::arg("angle"), "Rotation matrix about x by angle [rad], (3,3).");
  m.def("rot_y", &rot_y, py::arg("angle"), "Rotation matrix about y by angle [rad], (3,3).");
  m.def("rot_z", &rot_z, py::arg("angle"), "Rotation matrix about z by angle [rad], (3,3).");
  m.def("rpy", &rpy, py::arg("roll"), py::arg("pitch"), py::arg("yaw"),
        "Rotation Rz(yaw) Ry(pitch) Rx(roll) [rad], (3,3).");
  m.def(
      "rpy_angles",
      [](const py::handle& R) { return rpy_angles(tetraj::python::mat3_arg(R, "rpy_angles: R")); },
      py::arg("R"),
      "[roll, pitch, yaw] [rad] of a rotation R = rpy(roll, pitch, yaw) (pitch in [-pi/2, pi/2]).");

  py::class_<Pose> pose(m, "Pose", "Rigid transform: x_parent = R x_child + p.");
  tetraj::python::keyword_init(pose, {"R", "p"})
      .def("matrix", &pose_matrix, "Homogeneous transform (4,4).")
      .def(
          "__mul__", [](const Pose& a, const Pose& b) { return a * b; }, py::arg("other"),
          "Composition: (a * b) maps frame-b points into a's parent frame (R = a.R b.R, p = a.R b.p + a.p).");
  tetraj::python::def_matrix3(pose, "R", &Pose::R, "Rotation matrix (3,3) (default identity).");
  tetraj::python::def_vector3(pose, "p", &Pose::p, "Translation (3,) [m] (default 0).");

  tetraj::python::bind_robot(m);
  tetraj::python::bind_urdf(m);
  tetraj::python::bind_path(m);
  tetraj::python::bind_problem(m);
  tetraj::python::bind_pso(m);
  tetraj::python::bind_timing(m);
  tetraj::python::bind_topp(m);
  tetraj::python::bind_bound(m);
}
