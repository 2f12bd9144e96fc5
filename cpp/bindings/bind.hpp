// Shared declarations of the binding files: one bind_<area>.cpp per public header.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace tetraj::python {
namespace py = pybind11;
void bind_robot(py::module_& m);
void bind_urdf(py::module_& m);
void bind_path(py::module_& m);
void bind_problem(py::module_& m);
void bind_pso(py::module_& m);
void bind_timing(py::module_& m);
void bind_topp(py::module_& m);

// ---- array arguments -------------------------------------------------------------------------
// Arguments that take arrays are declared as py::object and converted here, so that a wrong shape or
// dtype raises a ValueError naming the argument (std::invalid_argument -> _core.InputError) instead of
// pybind11's TypeError listing C++ signatures. Integer arrays are accepted and converted; booleans,
// strings, objects and complex numbers are refused. Values (finiteness, sizes that depend on the
// robot) are checked by the C++ core.

/// The argument as a C-contiguous float64 array, or std::invalid_argument naming `name`.
py::array_t<double, py::array::c_style | py::array::forcecast> real_array(const py::handle& obj, const std::string& name,
                                                                           const std::string& expected);
/// A (3,) vector.
Eigen::Vector3d vec3_arg(const py::handle& obj, const std::string& name);
/// A (k,) vector of any length (the core checks it against the robot).
Eigen::VectorXd vecx_arg(const py::handle& obj, const std::string& name);
/// A (3, 3) matrix.
Eigen::Matrix3d mat3_arg(const py::handle& obj, const std::string& name);
/// A (k, cols) matrix, row-major.
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows_arg(const py::handle& obj,
                                                                                 const std::string& name, int cols);
}  // namespace tetraj::python
