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
}  // namespace tetraj::python
